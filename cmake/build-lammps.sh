#!/usr/bin/env bash
# Builds the host LAMMPS that jamvib's plugin is loaded into: LAMMPS 4Feb2025 from
# Debian's own source package, with PLUGIN and the packages our peers live in.
#
# Installs into a cache prefix outside any source tree, keyed by a hash of this recipe,
# so later builds and CI on the same machine reuse it. Prints the prefix on stdout when
# asked with --print-prefix; otherwise it is quiet when the build is already present.
#
# Environment:
#   JAMVIB_CACHE  cache root (default: ${XDG_CACHE_HOME:-$HOME/.cache}/jamvib)
#   JAMVIB_JOBS   parallel build jobs (default: nproc)
#   CXX           the C++ compiler (default: g++)
#   JAMVIB_APT_ETC  where the machine's apt sources are read from (default: /etc/apt)
set -euo pipefail

die() { echo "build-lammps: $*" >&2; exit 1; }
say() { echo "build-lammps: $*" >&2; }

lammps_version=20250204+dfsg.1-2        # Debian's source package (the trixie release)
lammps_dir=lammps-4Feb2025              # what its .orig tarball unpacks to
source_suite=trixie

# What defines the build; its hash names the cache prefix, so changing any of it
# rebuilds, and editing anything else in this script does not.
lammps_cmake_flags=(
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_STANDARD=17 -DLAMMPS_SIZES=smallbig
  -DBUILD_SHARED_LIBS=on -DBUILD_MPI=on -DBUILD_OMP=off -DBUILD_TOOLS=off -DBUILD_DOC=off
  "-DCMAKE_INSTALL_RPATH=\$ORIGIN/../lib"
  -DWITH_JPEG=off -DWITH_PNG=off -DWITH_FFMPEG=off -DWITH_CURL=off -DDOWNLOAD_POTENTIALS=off
  -DPKG_PLUGIN=on -DPKG_GRANULAR=on -DPKG_EXTRA-FIX=on -DPKG_EXTRA-COMPUTE=on
  -DPKG_EXTRA-PAIR=on -DPKG_PHONON=on -DPKG_COMPRESS=on
)
cache="${JAMVIB_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/jamvib}"
recipe=$(printf '%s\n' "$lammps_version" "${lammps_cmake_flags[@]}" | sha256sum | cut -c1-12)
prefix="$cache/lammps-4Feb2025-$recipe"

if [ "${1:-}" = "--print-prefix" ]; then echo "$prefix"; exit 0; fi

if [ -f "$prefix/.complete" ] && "$prefix/bin/lmp" -h >/dev/null 2>&1; then
  exit 0
fi

for tool in cmake make "${CXX:-g++}" mpicxx xz sha256sum apt-get apt-cache; do
  command -v "$tool" >/dev/null || die "missing '$tool' (a C++ compiler, CMake, MPI, xz and apt are needed): run cmake/install-deps.sh first"
done

mkdir -p "$cache/download" "$cache/apt/lists/partial" "$cache/apt/cache/archives/partial"
tarball="$cache/download/lammps_${lammps_version%-*}.orig.tar.xz"

# A private apt configuration that knows only Debian's source index for $source_suite,
# derived from the archive this machine already uses, so the system's apt setup is left
# untouched and no archive host is written anywhere in the repository.
apt_etc="${JAMVIB_APT_ETC:-/etc/apt}"
archive_uri() {
  local uri=""
  if [ -r "$apt_etc/sources.list.d/debian.sources" ]; then
    uri=$(awk 'BEGIN{RS=""} /Suites:[^\n]*bookworm( |\n|$)/ && !/security/ {
                 if (match($0, /URIs:[ \t]*[^ \t\n]+/)) { s=substr($0,RSTART,RLENGTH); sub(/URIs:[ \t]*/,"",s); print s; exit } }' \
            "$apt_etc/sources.list.d/debian.sources")
  fi
  if [ -z "$uri" ] && [ -r "$apt_etc/sources.list" ]; then
    uri=$(awk '$1=="deb" && $3 ~ /^bookworm$/ {print $2; exit}' "$apt_etc/sources.list")
  fi
  echo "$uri"
}

apt_opts=()
fetch_source() {
  local uri
  uri=$(archive_uri)
  [ -n "$uri" ] || die "no Debian bookworm archive found in $apt_etc/sources.list or $apt_etc/sources.list.d/debian.sources to derive a deb-src entry from"
  printf 'deb-src %s %s main\n' "$uri" "$source_suite" > "$cache/apt/sources.list"
  apt_opts=(-o "Dir::Etc::SourceList=$cache/apt/sources.list" -o "Dir::Etc::SourceParts=/nonexistent"
            -o "Dir::State::Lists=$cache/apt/lists" -o "Dir::Cache=$cache/apt/cache"
            -o "Dir::Cache::pkgcache=" -o "Dir::Cache::srcpkgcache=" -o "APT::Sandbox::User=root")
  say "reading Debian's $source_suite source index"
  apt-get "${apt_opts[@]}" update -qq >"$cache/apt/update.log" 2>&1 \
    || die "cannot read the $source_suite source index from $uri (see $cache/apt/update.log)"
}

expected_sha=""
lookup_checksum() {
  local record
  # showsrc takes a package name, not name=version: pick the record of our version.
  record=$(apt-cache "${apt_opts[@]}" showsrc lammps 2>/dev/null \
             | awk -v v="$lammps_version" 'BEGIN{RS=""} index($0, "\nVersion: " v "\n") {print; exit}')
  [ -n "$record" ] || die "apt's $source_suite source index has no lammps $lammps_version"
  expected_sha=$(printf '%s\n' "$record" | awk '/^Checksums-Sha256:/{f=1;next} /^[^ ]/{f=0} f && $3 ~ /\.orig\.tar\.xz$/ {print $1; exit}')
  [ -n "$expected_sha" ] || die "apt's source index lists no SHA-256 for the lammps $lammps_version orig tarball"
}

fetch_source
lookup_checksum
if [ ! -f "$tarball" ] || [ "$(sha256sum "$tarball" | cut -d' ' -f1)" != "$expected_sha" ]; then
  rm -f "$tarball"
  say "downloading lammps $lammps_version source (about 132 MB)"
  # apt-get exits non-zero when the .dsc is missing from the archive even though the
  # tarballs arrived, so its exit code is not trusted: the checksum below decides.
  (cd "$cache/download" && apt-get "${apt_opts[@]}" source --download-only -qq "lammps=$lammps_version" \
     >"$cache/download/source.log" 2>&1) || true
  [ -f "$tarball" ] || die "download of $(basename "$tarball") failed (see $cache/download/source.log)"
fi
actual_sha=$(sha256sum "$tarball" | cut -d' ' -f1)
[ "$actual_sha" = "$expected_sha" ] \
  || die "checksum mismatch for $tarball: got $actual_sha, apt's source index lists $expected_sha"

# Earlier recipes' builds are of no further use: drop them with this one's leftovers.
rm -rf "$prefix" "$cache"/build-* "$cache"/lammps-4Feb2025-*
mkdir -p "$prefix"
say "unpacking LAMMPS source"
tar -xJf "$tarball" -C "$prefix"
[ -d "$prefix/$lammps_dir/src" ] || die "$tarball did not unpack to $lammps_dir/src"
ln -s "$lammps_dir" "$prefix/lammps"

jobs="${JAMVIB_JOBS:-$(nproc)}"
say "configuring LAMMPS (log: $cache/build-$recipe/configure.log)"
mkdir -p "$cache/build-$recipe"
cmake -S "$prefix/$lammps_dir/cmake" -B "$cache/build-$recipe" \
  -DCMAKE_INSTALL_PREFIX="$prefix" "${lammps_cmake_flags[@]}" \
  >"$cache/build-$recipe/configure.log" 2>&1 || die "LAMMPS configure failed (see $cache/build-$recipe/configure.log)"
say "building LAMMPS with $jobs jobs (about 7 minutes on 2 cores; log: $cache/build-$recipe/build.log)"
cmake --build "$cache/build-$recipe" -j "$jobs" >"$cache/build-$recipe/build.log" 2>&1 \
  || die "LAMMPS build failed (see $cache/build-$recipe/build.log)"
cmake --install "$cache/build-$recipe" >"$cache/build-$recipe/install.log" 2>&1 \
  || die "LAMMPS install failed (see $cache/build-$recipe/install.log)"

# The installed lmp must load its own liblammps, not a system liblammps0 (Debian's 2021 one).
lib_used=$(readlink -f "$(ldd "$prefix/bin/lmp" | awk '/liblammps/ {print $3}')")
[ "$lib_used" = "$(readlink -f "$prefix/lib/liblammps.so.0")" ] || die "installed lmp resolves liblammps to '$lib_used', not $prefix/lib"
# Captured first: with pipefail, `lmp -h | grep -q` fails whenever grep exits before lmp
# has written its whole help text (lmp then dies of SIGPIPE).
help_text=$("$prefix/bin/lmp" -h 2>/dev/null) || die "installed lmp -h failed"
grep -qw "PLUGIN" <<<"$help_text" || die "installed lmp does not report the PLUGIN package"
cp "$cache/build-$recipe/CMakeCache.txt" "$prefix/CMakeCache.lammps.txt"
rm -rf "$cache/build-$recipe"
touch "$prefix/.complete"
say "LAMMPS installed in $prefix"
