# The Python package jamvib: a pybind11 extension (_jamvib) over the analyzer and core
# libraries, and the package's Python files, laid out as an importable package in
# <build>/python/jamvib (PYTHONPATH=<build>/python) and installed beside the other
# site packages of the prefix.
pybind11_add_module(jamvib_python MODULE NO_EXTRAS  # no LTO: a link of minutes on 2 cores
  src/cycle.cpp
  src/errors.cpp
  src/frame.cpp
  src/mechanics.cpp
  src/module.cpp
  src/structure.cpp
  src/vibrations.cpp
)
target_link_libraries(jamvib_python PRIVATE jamvib::analyzer)
set(JAMVIB_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/jamvib)
set_target_properties(jamvib_python PROPERTIES OUTPUT_NAME _jamvib LIBRARY_OUTPUT_DIRECTORY ${JAMVIB_PYTHON_PACKAGE_DIR})

set(_jamvib_python_files jamvib/__init__.py jamvib/_lammps.py)
foreach(file IN LISTS _jamvib_python_files)
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/python/${file}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${file}
                             ${PROJECT_BINARY_DIR}/python/${file}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  list(APPEND _jamvib_python_outputs ${PROJECT_BINARY_DIR}/python/${file})
endforeach()
add_custom_target(jamvib_python_files ALL DEPENDS ${_jamvib_python_outputs})
add_dependencies(jamvib_python jamvib_python_files)

# lib/python3.X/site-packages under the prefix: Python's user site for the default prefix
# ~/.local; elsewhere (Debian's python3 reads /usr/local/lib/python3/dist-packages, not
# site-packages) P/bin/jamvib-env.sh puts it on PYTHONPATH.
set(JAMVIB_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Where cmake --install puts the jamvib package, relative to the prefix")
install(TARGETS jamvib_python LIBRARY DESTINATION ${JAMVIB_PYTHON_INSTALL_DIR}/jamvib)
install(FILES ${_jamvib_python_files} DESTINATION ${JAMVIB_PYTHON_INSTALL_DIR}/jamvib)
