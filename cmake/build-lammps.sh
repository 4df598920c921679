#!/usr/bin/env bash
# Builds a host LAMMPS that jamvib's plugin is loaded into, from Debian's own source
# package of that release, with PLUGIN and the packages our peers live in.
#
#   cmake/build-lammps.sh [--version 20220106|20250204|20260704] [--print-prefix] [--download-only]
#
# --download-only fetches and checks the source tarball into the cache and stops: it needs
# apt and sha256sum only, so install-deps.sh runs it while apt installs the compilers.
#
# The default is 20250204 (LAMMPS 4Feb2025, trixie's source), the release jamvib's default
# build and the main job use. The others are the oldest and newest releases the plugin is
# tested against: 20220106 (LAMMPS 29Sep2021 update 2, bookworm's source) and 20260704
# (LAMMPS 4Jul2026, forky's and sid's source).
#
# Installs into a cache prefix outside any source tree, keyed by the release and a hash of
# its recipe, so later builds and CI on the same machine reuse it. Prints the prefix on
# stdout when asked with --print-prefix; otherwise it is quiet when the build is present.
#
# Environment:
#   JAMVIB_CACHE  cache root (default: ${XDG_CACHE_HOME:-$HOME/.cache}/jamvib)
#   JAMVIB_JOBS   parallel build jobs (default: nproc)
#   CXX           the C++ compiler (default: g++)
#   JAMVIB_APT_ETC  where the machine's apt sources are read from (default: /etc/apt)
set -euo pipefail

die() { echo "build-lammps: $*" >&2; exit 1; }
say() { echo "build-lammps: $*" >&2; }

release=20250204
print_prefix=no
download_only=no
while [ $# -gt 0 ]; do
  case "$1" in
    --print-prefix) print_prefix=yes ;;
    --download-only) download_only=yes ;;
    --version) [ $# -ge 2 ] || die "--version needs a release: 20220106, 20250204 or 20260704"; release=$2; shift ;;
    --version=*) release=${1#--version=} ;;
    *) die "unknown argument '$1' (expected --version 20220106|20250204|20260704, --print-prefix, --download-only)" ;;
  esac
  shift
done

# Each release: Debian's source package version, the suites whose source index has it, the
# name the cache prefix carries, and the flags only that release needs.
release_flags=()
case "$release" in
  20220106)  # bookworm's source: the 29Sep2021 stable release, update 2
    lammps_version=20220106.git7586adbb6a+ds1-2; source_suites="bookworm"; lammps_name=29Sep2021
    # LAMMPS_EXCEPTIONS: off by default in this release. KSPACE: this
    # release's PHONON (dynamical_matrix, the peer of jamvib's matrix) refuses to build without.
    release_flags=(-DLAMMPS_EXCEPTIONS=on -DPKG_KSPACE=on) ;;
  20250204)
    lammps_version=20250204+dfsg.1-2; source_suites="trixie"; lammps_name=4Feb2025 ;;
  20260704)
    lammps_version=20260704+dfsg-2; source_suites="forky sid"; lammps_name=4Jul2026 ;;
  *) die "no recipe for LAMMPS release '$release' (expected 20220106, 20250204 or 20260704: the releases in Debian's archive)" ;;
esac

# What defines the build; its hash names the cache prefix, so changing any of it
# rebuilds, and editing anything else in this script does not.
lammps_cmake_flags=(
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_STANDARD=17 -DLAMMPS_SIZES=smallbig
  -DBUILD_SHARED_LIBS=on -DBUILD_MPI=on -DBUILD_OMP=off -DBUILD_TOOLS=off -DBUILD_DOC=off
  "-DCMAKE_INSTALL_RPATH=\$ORIGIN/../lib"
  -DWITH_JPEG=off -DWITH_PNG=off -DWITH_FFMPEG=off -DWITH_CURL=off -DDOWNLOAD_POTENTIALS=off
  -DPKG_PLUGIN=on -DPKG_GRANULAR=on -DPKG_EXTRA-FIX=on -DPKG_EXTRA-COMPUTE=on
  -DPKG_EXTRA-PAIR=on -DPKG_PHONON=on -DPKG_COMPRESS=on
  ${release_flags[@]+"${release_flags[@]}"}
)
cache="${JAMVIB_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/jamvib}"
recipe=$(printf '%s\n' "$lammps_version" "${lammps_cmake_flags[@]}" | sha256sum | cut -c1-12)
prefix="$cache/lammps-$lammps_name-$recipe"

if [ "$print_prefix" = yes ]; then echo "$prefix"; exit 0; fi

if [ -f "$prefix/.complete" ] && "$prefix/bin/lmp" -h >/dev/null 2>&1; then
  exit 0
fi

tools=(sha256sum apt-get apt-cache)
[ "$download_only" = yes ] || tools+=(cmake make "${CXX:-g++}" mpicxx xz)
for tool in "${tools[@]}"; do
  command -v "$tool" >/dev/null || die "missing '$tool' (a C++ compiler, CMake, MPI, xz and apt are needed): run cmake/install-deps.sh first"
done

apt_dir="$cache/apt/$release"
mkdir -p "$cache/download" "$apt_dir/lists/partial" "$apt_dir/cache/archives/partial"

# A private apt configuration that knows only Debian's source indexes of $source_suites,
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
  local uri suite
  uri=$(archive_uri)
  [ -n "$uri" ] || die "no Debian bookworm archive found in $apt_etc/sources.list or $apt_etc/sources.list.d/debian.sources to derive a deb-src entry from"
  : > "$apt_dir/sources.list"
  for suite in $source_suites; do printf 'deb-src %s %s main\n' "$uri" "$suite" >> "$apt_dir/sources.list"; done
  apt_opts=(-o "Dir::Etc::SourceList=$apt_dir/sources.list" -o "Dir::Etc::SourceParts=/nonexistent"
            -o "Dir::State::Lists=$apt_dir/lists" -o "Dir::Cache=$apt_dir/cache"
            -o "Dir::Cache::pkgcache=" -o "Dir::Cache::srcpkgcache=" -o "APT::Sandbox::User=root")
  say "reading Debian's source index of $source_suites"
  apt-get "${apt_opts[@]}" update -qq >"$apt_dir/update.log" 2>&1 \
    || die "cannot read the source index of $source_suites from $uri (see $apt_dir/update.log)"
}

expected_sha=""
tarball=""
lookup_checksum() {
  local record line
  # showsrc takes a package name, not name=version: pick the record of our version.
  record=$(apt-cache "${apt_opts[@]}" showsrc lammps 2>/dev/null \
             | awk -v v="$lammps_version" 'BEGIN{RS=""} index($0, "\nVersion: " v "\n") {print; exit}')
  [ -n "$record" ] || die "the source index of $source_suites has no lammps $lammps_version"
  # The upstream tarball: .tar.xz up to 2025, .tar.gz since (4Jul2026 in Debian).
  line=$(printf '%s\n' "$record" | awk '/^Checksums-Sha256:/{f=1;next} /^[^ ]/{f=0} f && $3 ~ /\.orig\.tar\.(xz|gz)$/ {print $1, $3; exit}')
  [ -n "$line" ] || die "the source index lists no SHA-256 for the lammps $lammps_version orig tarball"
  expected_sha=${line%% *}
  tarball="$cache/download/${line#* }"
}

fetch_source
lookup_checksum
if [ ! -f "$tarball" ] || [ "$(sha256sum "$tarball" | cut -d' ' -f1)" != "$expected_sha" ]; then
  rm -f "$tarball"
  say "downloading lammps $lammps_version source ($(basename "$tarball"))"
  # apt-get exits non-zero when the .dsc is missing from the archive even though the
  # tarballs arrived, so its exit code is not trusted: the checksum below decides.
  (cd "$cache/download" && apt-get "${apt_opts[@]}" source --download-only -qq "lammps=$lammps_version" \
     >"$cache/download/source-$release.log" 2>&1) || true
  [ -f "$tarball" ] || die "download of $(basename "$tarball") failed (see $cache/download/source-$release.log)"
fi
actual_sha=$(sha256sum "$tarball" | cut -d' ' -f1)
[ "$actual_sha" = "$expected_sha" ] \
  || die "checksum mismatch for $tarball: got $actual_sha, apt's source index lists $expected_sha"
if [ "$download_only" = yes ]; then
  say "lammps $lammps_version source in $tarball"
  exit 0
fi

# Earlier recipes' builds of this release are of no further use: drop them with this
# one's leftovers (other releases' builds stay).
build_dir="$cache/build-$lammps_name-$recipe"
rm -rf "$prefix" "$cache/build-$lammps_name-"* "$cache/lammps-$lammps_name-"*
mkdir -p "$prefix/unpack"
say "unpacking LAMMPS source"
tar -xaf "$tarball" -C "$prefix/unpack"
# The tarball holds lammps-<date>/ (up to 2025) or the tree itself (4Jul2026 in Debian).
if [ -d "$prefix/unpack/src" ] && [ -d "$prefix/unpack/cmake" ]; then
  source_root="$prefix/unpack"
else
  source_root=$(find "$prefix/unpack" -mindepth 1 -maxdepth 1 -type d)
  [ "$(printf '%s\n' "$source_root" | wc -l)" = 1 ] && [ -d "$source_root/src" ] && [ -d "$source_root/cmake" ] \
    || die "$tarball unpacked to neither a LAMMPS tree nor one folder holding one"
fi
lammps_dir="lammps-$lammps_name"
mv "$source_root" "$prefix/$lammps_dir.tmp" && rm -rf "$prefix/unpack" && mv "$prefix/$lammps_dir.tmp" "$prefix/$lammps_dir"
[ -f "$prefix/$lammps_dir/src/lammpsplugin.h" ] || die "the LAMMPS source of $release has no src/lammpsplugin.h (no PLUGIN package)"
ln -s "$lammps_dir" "$prefix/lammps"

jobs="${JAMVIB_JOBS:-$(nproc)}"
say "configuring LAMMPS (log: $build_dir/configure.log)"
mkdir -p "$build_dir"
cmake -S "$prefix/$lammps_dir/cmake" -B "$build_dir" \
  -DCMAKE_INSTALL_PREFIX="$prefix" "${lammps_cmake_flags[@]}" \
  >"$build_dir/configure.log" 2>&1 || die "LAMMPS configure failed (see $build_dir/configure.log)"
say "building LAMMPS with $jobs jobs (about 7 minutes on 2 cores; log: $build_dir/build.log)"
cmake --build "$build_dir" -j "$jobs" >"$build_dir/build.log" 2>&1 \
  || die "LAMMPS build failed (see $build_dir/build.log)"
cmake --install "$build_dir" >"$build_dir/install.log" 2>&1 \
  || die "LAMMPS install failed (see $build_dir/install.log)"

# The installed lmp must load its own liblammps, not a system liblammps0 (Debian's 2021 one).
lib_used=$(readlink -f "$(ldd "$prefix/bin/lmp" | awk '/liblammps/ {print $3}')")
[ "$lib_used" = "$(readlink -f "$prefix/lib/liblammps.so.0")" ] || die "installed lmp resolves liblammps to '$lib_used', not $prefix/lib"
# Captured first: with pipefail, `lmp -h | grep -q` fails whenever grep exits before lmp
# has written its whole help text (lmp then dies of SIGPIPE).
help_text=$("$prefix/bin/lmp" -h 2>/dev/null) || die "installed lmp -h failed"
grep -qw "PLUGIN" <<<"$help_text" || die "installed lmp does not report the PLUGIN package"
cp "$build_dir/CMakeCache.txt" "$prefix/CMakeCache.lammps.txt"
rm -rf "$build_dir"
touch "$prefix/.complete"
say "LAMMPS installed in $prefix"
