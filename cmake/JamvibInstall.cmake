# What `cmake --install <build> [--prefix P]` lays out besides the targets (the analyzer in
# P/bin, the plugin in P/lib/jamvib, the Python package in P/lib/python3.X/site-packages,
# installed by their own folders):
#   P/bin/jamvib-env.sh        sets PATH, LAMMPS_PLUGIN_PATH, PYTHONPATH, LD_LIBRARY_PATH and
#                              JAMVIB_LMP for this build's LAMMPS (cmake/jamvib-env.sh.in)
#   P/share/jamvib/inputs/     the protocol's LAMMPS inputs, the figures and the main job,
#                              which runs from there (inputs/main.sh finds P from its place)
#   P/share/doc/jamvib/        README.md, docs/ and CITATION.cff
# The default prefix is the configure preset's installDir, ~/.local: Python's user site is
# ~/.local/lib/python3.X/site-packages, and Debian's ~/.profile puts ~/.local/bin on PATH
# when it exists at login (jamvib-env.sh does it at once).

if(NOT DEFINED JAMVIB_PYTHON_INSTALL_DIR)  # no Python package in this build
  set(JAMVIB_PYTHON_INSTALL_DIR "lib/python3/site-packages")
endif()
set(JAMVIB_ENV_LAMMPS_BINARY "")
set(JAMVIB_ENV_LAMMPS_LIBDIR "")
set(JAMVIB_ENV_LAMMPS_PYTHON "")
if(JAMVIB_BUILD_PLUGIN)
  set(JAMVIB_ENV_LAMMPS_BINARY "${LAMMPS_BINARY}")
  if(LAMMPS_LIBRARY)
    get_filename_component(JAMVIB_ENV_LAMMPS_LIBDIR "${LAMMPS_LIBRARY}" DIRECTORY)
  endif()
  # LAMMPS's Python module beside its src/ (python/lammps), as the host build keeps it.
  get_filename_component(_jamvib_lammps_python "${LAMMPS_SOURCE_DIR}/../python" ABSOLUTE)
  if(EXISTS "${_jamvib_lammps_python}/lammps/__init__.py")
    set(JAMVIB_ENV_LAMMPS_PYTHON "${_jamvib_lammps_python}")
  endif()
endif()
# The LAMMPS settings now; the prefix when installing (--prefix may differ from the configured one).
set(JAMVIB_ENV_PREFIX "@JAMVIB_ENV_PREFIX@")
configure_file(${PROJECT_SOURCE_DIR}/cmake/jamvib-env.sh.in ${PROJECT_BINARY_DIR}/jamvib-env.sh.in @ONLY)
install(CODE "set(JAMVIB_ENV_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
  configure_file(\"${PROJECT_BINARY_DIR}/jamvib-env.sh.in\" \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/bin/jamvib-env.sh\" @ONLY)
  message(STATUS \"Installing: \$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/bin/jamvib-env.sh\")")

install(PROGRAMS ${PROJECT_SOURCE_DIR}/inputs/main.sh DESTINATION share/jamvib/inputs)
install(FILES ${PROJECT_SOURCE_DIR}/inputs/protocol.lmp ${PROJECT_SOURCE_DIR}/inputs/quench.lmp
              ${PROJECT_SOURCE_DIR}/inputs/figures.py ${PROJECT_SOURCE_DIR}/inputs/results_page.py
              ${PROJECT_SOURCE_DIR}/inputs/cluster.sbatch
        DESTINATION share/jamvib/inputs)
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/CITATION.cff DESTINATION share/doc/jamvib)
# The pages and the style and method references they link, at the same relative places.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION share/doc/jamvib/docs)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/lammps-plugin/doc/ DESTINATION share/doc/jamvib/lammps-plugin/doc)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/analyzer/doc/ DESTINATION share/doc/jamvib/analyzer/doc)
