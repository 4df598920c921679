# The analyzer: a library (PETSc/SLEPc solves, readers, fits, writers) and the jamvib CLI,
# which only parses arguments and calls the library.
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(LAPACK REQUIRED)  # Debian's liblapack.so.3 alternative, OpenBLAS by cmake/install-deps.sh

add_library(jamvib_analyzer
  src/petsc_session.cpp
  src/alpha_law.cpp
  src/alpha_estimator.cpp
  src/contact_network.cpp
  src/checkpoint.cpp
  src/dense_eigensolver.cpp
  src/eigensolver.cpp
  src/dynamical_matrix.cpp
  src/frames.cpp
  src/jamming.cpp
  src/kpm.cpp
  src/nonaffine.cpp
  src/output.cpp
  src/per_atom_dump.cpp
  src/states.cpp
  src/structure.cpp
  src/summary.cpp
  src/modes_methods.cpp
  src/modes_work.cpp
  src/vibrations.cpp
  src/vibrations_output.cpp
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
  src/cli/sq.cpp
  src/cli/states.cpp
  src/cli/structure.cpp
  src/cli/summary.cpp
)
target_link_libraries(jamvib PRIVATE jamvib::analyzer CLI11::CLI11)
install(TARGETS jamvib RUNTIME DESTINATION bin)
