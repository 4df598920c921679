# PETSc and SLEPc through pkg-config (Debian: libpetsc-real-dev, libslepc-real-dev).
# Another installation: PKG_CONFIG_PATH=$PETSC_DIR/$PETSC_ARCH/lib/pkgconfig:$SLEPC_DIR/$PETSC_ARCH/lib/pkgconfig
find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET petsc)
pkg_check_modules(SLEPC REQUIRED IMPORTED_TARGET slepc)
message(STATUS "jamvib: PETSc ${PETSC_VERSION}, SLEPc ${SLEPC_VERSION}")
