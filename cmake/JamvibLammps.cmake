# Locates the LAMMPS that jamvibplugin.so is built against and loaded into.
#
# By default: the host LAMMPS that cmake/build-lammps.sh installed into its cache prefix.
# A user's own LAMMPS: -DLAMMPS_SOURCE_DIR=/path/to/lammps/src, and optionally
# -DLAMMPS_LIBRARY=/path/to/liblammps.so and -DLAMMPS_BINARY=/path/to/lmp (for the tests).
# Without LAMMPS_LIBRARY the plugin is left unlinked and resolves LAMMPS's symbols from the
# process it is loaded into, as LAMMPS's own plugin examples do.
# LAMMPS_SIZES must match the LAMMPS build (its CMake option of the same name).

execute_process(COMMAND bash ${PROJECT_SOURCE_DIR}/cmake/build-lammps.sh --print-prefix
                OUTPUT_VARIABLE _jamvib_host_prefix OUTPUT_STRIP_TRAILING_WHITESPACE)

set(LAMMPS_SOURCE_DIR "${_jamvib_host_prefix}/lammps/src" CACHE PATH "LAMMPS src/ directory the plugin compiles against")
set(LAMMPS_SIZES "smallbig" CACHE STRING "LAMMPS integer sizes of the LAMMPS build: smallbig, bigbig or smallsmall")
set_property(CACHE LAMMPS_SIZES PROPERTY STRINGS smallbig bigbig smallsmall)

if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/lammpsplugin.h")
  message(FATAL_ERROR "jamvib: no LAMMPS source with PLUGIN support at LAMMPS_SOURCE_DIR='${LAMMPS_SOURCE_DIR}' "
                      "(expected lammpsplugin.h there). Run cmake/install-deps.sh to build the host LAMMPS, "
                      "or pass -DLAMMPS_SOURCE_DIR=/path/to/your/lammps/src.")
endif()
if(NOT LAMMPS_SIZES MATCHES "^(smallbig|bigbig|smallsmall)$")
  message(FATAL_ERROR "jamvib: LAMMPS_SIZES='${LAMMPS_SIZES}' is not one of smallbig, bigbig, smallsmall")
endif()

if(LAMMPS_SOURCE_DIR STREQUAL "${_jamvib_host_prefix}/lammps/src")
  set(_jamvib_default_library "${_jamvib_host_prefix}/lib/liblammps.so")
  set(_jamvib_default_binary "${_jamvib_host_prefix}/bin/lmp")
else()
  set(_jamvib_default_library "")
  set(_jamvib_default_binary "")
endif()
set(LAMMPS_LIBRARY "${_jamvib_default_library}" CACHE FILEPATH "liblammps.so the plugin links to (empty: unlinked)")
set(LAMMPS_BINARY "${_jamvib_default_binary}" CACHE FILEPATH "lmp executable the plugin tests load the plugin into")

add_library(jamvib_lammps INTERFACE)
target_include_directories(jamvib_lammps SYSTEM INTERFACE ${LAMMPS_SOURCE_DIR})
string(TOUPPER "${LAMMPS_SIZES}" _jamvib_sizes)
target_compile_definitions(jamvib_lammps INTERFACE LAMMPS_${_jamvib_sizes})
target_link_libraries(jamvib_lammps INTERFACE MPI::MPI_CXX)
if(LAMMPS_LIBRARY)
  if(NOT EXISTS "${LAMMPS_LIBRARY}")
    message(FATAL_ERROR "jamvib: LAMMPS_LIBRARY='${LAMMPS_LIBRARY}' does not exist")
  endif()
  target_link_libraries(jamvib_lammps INTERFACE ${LAMMPS_LIBRARY})
endif()
message(STATUS "jamvib: LAMMPS headers ${LAMMPS_SOURCE_DIR} (${LAMMPS_SIZES}), library '${LAMMPS_LIBRARY}', lmp '${LAMMPS_BINARY}'")
