# jamvibplugin.so: a MODULE library named *plugin.so so that LAMMPS_PLUGIN_PATH
# auto-loads it; compiled against the LAMMPS headers and integer sizes it is loaded into.
add_library(jamvibplugin MODULE
  jamvibplugin.cpp
  fix_deform_cosine.cpp
  compute_contactorder_atom.cpp
  compute_nonaffine_atom.cpp
  species_selector.cpp
  lammps_support.cpp
)
target_link_libraries(jamvibplugin PRIVATE jamvib::core jamvib_lammps)
set_target_properties(jamvibplugin PROPERTIES PREFIX "" SUFFIX ".so"
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
if(LAMMPS_LIBRARY)
  get_filename_component(_jamvib_lammps_libdir "${LAMMPS_LIBRARY}" DIRECTORY)
  set_target_properties(jamvibplugin PROPERTIES INSTALL_RPATH "${_jamvib_lammps_libdir}")
endif()
# P/lib/jamvib: the folder P/bin/jamvib-env.sh puts in LAMMPS_PLUGIN_PATH.
install(TARGETS jamvibplugin LIBRARY DESTINATION lib/jamvib)
