# Pure kernels shared by the LAMMPS plugin and the analyzer: C++17 + Eigen, templated on
# the dimension, no LAMMPS, no PETSc, no MPI, no I/O.
add_library(jamvib_core INTERFACE)
add_library(jamvib::core ALIAS jamvib_core)
target_include_directories(jamvib_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jamvib_core INTERFACE Eigen3::Eigen)
target_compile_features(jamvib_core INTERFACE cxx_std_17)
