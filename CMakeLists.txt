cmake_minimum_required(VERSION 3.25)
project(jamvib VERSION 0.1.0 DESCRIPTION "Jamming and vibrations of soft-disc packings" LANGUAGES C CXX)

if(PROJECT_SOURCE_DIR STREQUAL PROJECT_BINARY_DIR)
  message(FATAL_ERROR "jamvib: in-source builds are not supported; use a build directory (cmake --preset default)")
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(JAMVIB_BUILD_PLUGIN   "Build the LAMMPS plugin jamvibplugin.so" ON)
option(JAMVIB_BUILD_ANALYZER "Build the jamvib analyzer (needs PETSc and SLEPc)" ON)
option(JAMVIB_BUILD_TESTS    "Build the GoogleTest suites" ON)
option(JAMVIB_FUZZ           "Build the dump-reader fuzz target (clang, libFuzzer; preset fuzz)" OFF)
option(JAMVIB_SANITIZE       "Build everything with AddressSanitizer and UBSan (preset sanitize)" OFF)
option(JAMVIB_BUILD_PYTHON   "Build the Python package jamvib (python/; needs the analyzer, pybind11 and numpy)" ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

set(MPI_CXX_SKIP_MPICXX TRUE)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Installed programs keep the run paths of the libraries they link outside the build (PETSc's
# and SLEPc's folders, the host LAMMPS's lib/), as the build tree has them (set before any
# target: it is each target's default).
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)

add_compile_options(-Wall -Wextra)
if(JAMVIB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(core)
if(JAMVIB_BUILD_PLUGIN)
  include(JamvibLammps)
  add_subdirectory(lammps-plugin)
endif()
if(JAMVIB_BUILD_ANALYZER)
  include(JamvibPetsc)
  add_subdirectory(analyzer)
endif()
# The Python package, when asked and possible. Not under the sanitizers: an ASan-instrumented
# extension cannot be loaded into an uninstrumented python3 (the ASan runtime must come first
# in the process), nor under the fuzz preset, which builds the dump parser alone.
set(JAMVIB_PYTHON OFF)
if(JAMVIB_BUILD_PYTHON AND JAMVIB_BUILD_ANALYZER AND NOT JAMVIB_SANITIZE AND NOT JAMVIB_FUZZ)
  include(JamvibPython)
  if(JAMVIB_PYTHON_FOUND)
    set(JAMVIB_PYTHON ON)
    add_subdirectory(python)
  endif()
endif()
# `products`: what a user runs (the analyzer, the plugin, the Python package), without the
# test suites; the build workflow builds this, the test workflow everything.
add_custom_target(products)
if(JAMVIB_BUILD_PLUGIN)
  add_dependencies(products jamvibplugin)
endif()
if(JAMVIB_BUILD_ANALYZER)
  add_dependencies(products jamvib)
endif()
if(JAMVIB_PYTHON)
  add_dependencies(products jamvib_python)
endif()
include(JamvibInstall)
if(JAMVIB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(JAMVIB_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
