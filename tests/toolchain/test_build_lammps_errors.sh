#!/usr/bin/env bash
# cmake/build-lammps.sh stops with one clear closing line on a broken environment: no compiler,
# no apt source to derive the deb-src entry from, a tarball whose SHA-256 differs from
# the one apt's source index lists. apt-get and apt-cache are stubbed, so nothing is
# downloaded and the real cache is untouched.
set -u
script="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0

expect_failure() {  # name, expected text, command...
  local name=$1 expected=$2; shift 2
  local output status
  output=$("$@" 2>&1); status=$?
  if [ $status -eq 0 ]; then
    echo "FAIL $name: exited 0"; failures=$((failures + 1))
  elif ! tail -n 1 <<<"$output" | grep -q -- "$expected"; then  # progress lines may precede it
    echo "FAIL $name: expected a last line with '$expected', got: $output"; failures=$((failures + 1))
  else
    echo "ok   $name: $(tail -n 1 <<<"$output")"
  fi
}

export JAMVIB_CACHE="$work/cache"
expect_failure "missing compiler" "missing '/nonexistent/c++'" env CXX=/nonexistent/c++ bash "$script"

mkdir -p "$work/etc-empty"
expect_failure "no apt source" "no Debian bookworm archive found" env JAMVIB_APT_ETC="$work/etc-empty" bash "$script"

# Stubs: an index listing one checksum, a "download" delivering other bytes.
mkdir -p "$work/stubs" "$work/etc/sources.list.d"
printf 'Types: deb\nURIs: http://archive.invalid/debian\nSuites: bookworm\nComponents: main\n' \
  > "$work/etc/sources.list.d/debian.sources"
cat > "$work/stubs/apt-get" <<'STUB'
#!/usr/bin/env bash
for arg in "$@"; do [ "$arg" = source ] && echo "not the real tarball" > lammps_20250204+dfsg.1.orig.tar.xz; done
exit 0
STUB
cat > "$work/stubs/apt-cache" <<'STUB'
#!/usr/bin/env bash
printf 'Package: lammps\nVersion: 20250204+dfsg.1-2\nChecksums-Sha256:\n 0000000000000000000000000000000000000000000000000000000000000000 132367436 lammps_20250204+dfsg.1.orig.tar.xz\n\n'
STUB
chmod +x "$work/stubs/apt-get" "$work/stubs/apt-cache"
expect_failure "checksum mismatch" "checksum mismatch" \
  env PATH="$work/stubs:$PATH" JAMVIB_APT_ETC="$work/etc" bash "$script"

[ $failures -eq 0 ] && echo "3 passed, 0 failed" || { echo "$((3 - failures)) passed, $failures failed"; exit 1; }
