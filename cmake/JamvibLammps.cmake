# Locates the LAMMPS that jamvibplugin.so is built against and loaded into.
#
# By default: the host LAMMPS that cmake/build-lammps.sh installed into its cache prefix,
# of the release JAMVIB_LAMMPS_RELEASE (20250204; 20220106 and 20260704 are the other
# releases the plugin is tested against: cmake/build-lammps.sh --version builds them).
# A user's own LAMMPS: -DLAMMPS_SOURCE_DIR=/path/to/lammps/src, and optionally
# -DLAMMPS_LIBRARY=/path/to/liblammps.so and -DLAMMPS_BINARY=/path/to/lmp (for the tests).
# Without LAMMPS_LIBRARY the plugin is left unlinked and resolves LAMMPS's symbols from the
# process it is loaded into, as LAMMPS's own plugin examples do.
# LAMMPS_SIZES must match the LAMMPS build (its CMake option of the same name).

set(JAMVIB_LAMMPS_RELEASE "20250204" CACHE STRING "Release of the host LAMMPS from cmake/build-lammps.sh --version")
set_property(CACHE JAMVIB_LAMMPS_RELEASE PROPERTY STRINGS 20220106 20250204 20260704)
execute_process(COMMAND bash ${PROJECT_SOURCE_DIR}/cmake/build-lammps.sh --version ${JAMVIB_LAMMPS_RELEASE} --print-prefix
                OUTPUT_VARIABLE _jamvib_host_prefix OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE _jamvib_host_status)
if(NOT _jamvib_host_status EQUAL 0)
  message(FATAL_ERROR "jamvib: JAMVIB_LAMMPS_RELEASE='${JAMVIB_LAMMPS_RELEASE}' is not a release cmake/build-lammps.sh builds")
endif()

set(LAMMPS_SOURCE_DIR "${_jamvib_host_prefix}/lammps/src" CACHE PATH "LAMMPS src/ directory the plugin compiles against")
set(LAMMPS_SIZES "smallbig" CACHE STRING "LAMMPS integer sizes of the LAMMPS build: smallbig, bigbig or smallsmall")
set_property(CACHE LAMMPS_SIZES PROPERTY STRINGS smallbig bigbig smallsmall)

if(NOT EXISTS "${LAMMPS_SOURCE_DIR}/lammpsplugin.h")
  message(FATAL_ERROR "jamvib: no LAMMPS source with PLUGIN support at LAMMPS_SOURCE_DIR='${LAMMPS_SOURCE_DIR}' "
                      "(expected lammpsplugin.h there). Run cmake/install-deps.sh to build the host LAMMPS "
                      "(or cmake/build-lammps.sh --version ${JAMVIB_LAMMPS_RELEASE} for another release), "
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

# What the LAMMPS at LAMMPS_SOURCE_DIR offers, for lammps-plugin/lammps_compat.h: each
# check compiles a use of one function or member against its headers (headers themselves
# are detected there with __has_include). Cached per source directory.
include(CheckCXXSourceCompiles)
function(_jamvib_lammps_feature name headers code)
  set(_source "")
  foreach(_header IN LISTS headers)
    string(APPEND _source "#include \"${_header}\"\n")
  endforeach()
  string(APPEND _source "using namespace LAMMPS_NS;\n${code}\nint main() { return 0; }\n")
  # Keyed by the source folder and its version.h: a LAMMPS updated in place is checked again.
  file(READ "${LAMMPS_SOURCE_DIR}/version.h" _version)
  string(MD5 _key "${LAMMPS_SOURCE_DIR}${_version}")
  set(CMAKE_REQUIRED_INCLUDES ${LAMMPS_SOURCE_DIR})
  set(CMAKE_REQUIRED_DEFINITIONS -DLAMMPS_${_jamvib_sizes})
  set(CMAKE_REQUIRED_LIBRARIES MPI::MPI_CXX)
  set(CMAKE_REQUIRED_QUIET ON)
  set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)    # compiled, not linked: no liblammps needed
  check_cxx_source_compiles("${_source}" JAMVIB_LAMMPS_${name}_${_key})
  if(JAMVIB_LAMMPS_${name}_${_key})
    set(_value 1)
  else()
    set(_value 0)
  endif()
  target_compile_definitions(jamvib_lammps INTERFACE JAMVIB_LAMMPS_HAS_${name}=${_value})
  set(_jamvib_lammps_features "${_jamvib_lammps_features} ${name}=${_value}" PARENT_SCOPE)
endfunction()
set(_jamvib_lammps_features "")
_jamvib_lammps_feature(MISSING_CMD_ARGS "utils.h;error.h"
  "void f(Error *e) { utils::missing_cmd_args(\"f\", 1, \"c\", e); }")
_jamvib_lammps_feature(UTILS_LOGICAL "utils.h"
  "int f(LAMMPS *l) { return utils::logical(\"f\", 1, std::string(\"yes\"), false, l); }")
_jamvib_lammps_feature(GET_FIX_BY_ID "modify.h"
  "Fix *f(Modify *m) { return m->get_fix_by_id(\"id\"); }")
_jamvib_lammps_feature(GET_COMPUTE_BY_ID "modify.h"
  "Compute *f(Modify *m) { return m->get_compute_by_id(\"id\"); }")
_jamvib_lammps_feature(ADD_REQUEST "neighbor.h;neigh_request.h;compute.h"
  "void f(Neighbor *n, Compute *k) { n->add_request(k, NeighConst::REQ_OCCASIONAL)->set_cutoff(1.0); }")
_jamvib_lammps_feature(FORWARD_COMM_COMPUTE "comm.h;compute.h"
  "void f(Comm *c, Compute *k) { c->forward_comm(k); }")
_jamvib_lammps_feature(UPDATE_DOMAIN "fix_deform.h"
  "struct Child : FixDeform { using FixDeform::FixDeform; void f() { update_domain(); } };")
message(STATUS "jamvib: LAMMPS features for lammps_compat.h:${_jamvib_lammps_features}")
