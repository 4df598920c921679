#!/usr/bin/env bash
# Installs everything jamvib needs on Debian bookworm: the toolchain, Open MPI, PETSc,
# SLEPc, Eigen, OpenBLAS (selected as the system BLAS/LAPACK), GoogleTest, the analyzer's
# libraries, the plotting stack, ASE and MDAnalysis (the tests that read the per-atom dumps with
# them), pybind11, pytest and mpi4py (the Python package jamvib and its
# tests), GNU time (the benchmarks' peak memory), clang with libFuzzer
# (the dump-parser fuzz target), chromium (the end-to-end test opens the results page in it,
# headless), and then the host LAMMPS (cmake/build-lammps.sh).
# Idempotent and quiet when everything is already present. Run as root (or with sudo).
set -euo pipefail

die() { echo "install-deps: $*" >&2; exit 1; }
here=$(cd "$(dirname "$0")" && pwd)

packages=(
  build-essential g++ cmake pkg-config git xz-utils ca-certificates
  libopenmpi-dev openmpi-bin
  libpetsc-real-dev libslepc-real-dev
  libeigen3-dev libopenblas-dev
  libgtest-dev libgmock-dev zlib1g-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev
  python3-numpy python3-scipy python3-matplotlib
  python3-ase python3-mdanalysis
  python3-dev pybind11-dev python3-pytest python3-mpi4py
  time
  clang libclang-rt-14-dev
  chromium
)

[ -r /etc/os-release ] || die "cannot read /etc/os-release; this installer targets Debian bookworm"
. /etc/os-release
[ "${ID:-}" = debian ] || die "this installer targets Debian (found ID=${ID:-unknown}); install the packages listed in cmake/install-deps.sh by hand"

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

SUDO=""
if [ "$(id -u)" != 0 ]; then
  command -v sudo >/dev/null || die "not root and no sudo: cannot install ${missing[*]:-packages}"
  SUDO=sudo
fi

# The host LAMMPS's source downloads while apt installs (it needs apt and sha256sum only, and
# a private apt state of its own): on a fresh machine the two overlap.
lammps_prefix=$("$here/build-lammps.sh" --print-prefix)
download_pid=""
if [ ! -f "$lammps_prefix/.complete" ]; then
  download_log=$(mktemp)
  "$here/build-lammps.sh" --download-only >"$download_log" 2>&1 &
  download_pid=$!
fi

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${#missing[@]} Debian packages: ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq >/dev/null || die "apt-get update failed (no network to the Debian archive?)"
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null \
    || die "apt-get install failed for: ${missing[*]}"
fi

# Debian's default BLAS/LAPACK alternative may be the reference implementation; select
# OpenBLAS explicitly so PETSc, SLEPc and every LAPACK call run on it.
arch=$(dpkg-architecture -qDEB_HOST_MULTIARCH 2>/dev/null || gcc -print-multiarch)
for lib in libblas.so.3 liblapack.so.3; do
  alt="$lib-$arch"
  target="/usr/lib/$arch/openblas-pthread/$lib"
  [ -e "$target" ] || die "OpenBLAS $target is missing after installing libopenblas-dev"
  current=$(update-alternatives --query "$alt" 2>/dev/null | sed -n 's/^Value: //p')
  if [ "$current" != "$target" ]; then
    $SUDO update-alternatives --set "$alt" "$target" >/dev/null || die "cannot select $target for $alt"
  fi
done

command -v mpicxx >/dev/null || die "mpicxx not found after installing libopenmpi-dev"
pkg-config --exists slepc || pkg-config --exists SLEPc || die "pkg-config cannot find SLEPc"

# A failed download is retried (and reported) by the build itself.
if [ -n "$download_pid" ]; then
  wait "$download_pid" || cat "$download_log" >&2
  rm -f "$download_log"
fi
"$here/build-lammps.sh"
