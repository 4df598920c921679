# The analyzer: a library (PETSc/SLEPc solves, readers, fits, writers) and the jamvib CLI,
# which only parses arguments and calls the library.
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(LAPACK REQUIRED)  # Debian's liblapack.so.3 alternative, OpenBLAS by cmake/install-deps.sh

add_library(jamvib_analyzer
  src/parallel/petsc_session.cpp
  src/parallel/interruption.cpp
  src/cycle/alpha_law.cpp
  src/vibrations/alpha_estimator.cpp
  src/structure/contact_network.cpp
  src/io/checkpoint.cpp
  src/vibrations/dense_eigensolver.cpp
  src/vibrations/eigensolver.cpp
  src/vibrations/dynamical_matrix.cpp
  src/io/frames.cpp
  src/cycle/jamming.cpp
  src/mechanics/moduli.cpp
  src/vibrations/kpm.cpp
  src/structure/nonaffine.cpp
  src/io/output.cpp
  src/io/tables.cpp
  src/io/per_atom_dump.cpp
  src/cycle/states.cpp
  src/structure/structure.cpp
  src/structure/structure_factor.cpp
  src/cycle/summary.cpp
  src/vibrations/modes_methods.cpp
  src/vibrations/modes_work.cpp
  src/vibrations/vibrations.cpp
  src/vibrations/vibrations_output.cpp
)
add_library(jamvib::analyzer ALIAS jamvib_analyzer)
target_include_directories(jamvib_analyzer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jamvib_analyzer PUBLIC jamvib::core PkgConfig::SLEPC PkgConfig::PETSC MPI::MPI_CXX
                                             nlohmann_json::nlohmann_json
                                      PRIVATE ZLIB::ZLIB LAPACK::LAPACK ${CMAKE_DL_LIBS})
target_compile_definitions(jamvib_analyzer PUBLIC JAMVIB_VERSION="${PROJECT_VERSION}")

add_executable(jamvib
  src/main.cpp
  src/cli/alpha.cpp
  src/cli/chi.cpp
  src/cli/common.cpp
  src/cli/info.cpp
  src/cli/jamming.cpp
  src/cli/modes.cpp
  src/cli/moduli.cpp
  src/cli/sq.cpp
  src/cli/states.cpp
  src/cli/structure.cpp
  src/cli/summary.cpp
)
target_link_libraries(jamvib PRIVATE jamvib::analyzer CLI11::CLI11)
install(TARGETS jamvib RUNTIME DESTINATION bin)
