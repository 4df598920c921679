#!/usr/bin/env bash
# A bounded fuzz run of the dump parser: builds the `fuzz` preset (clang, libFuzzer, ASan,
# UBSan), seeds a corpus from tests/fuzz/seeds (and the suite's LAMMPS dumps when built),
# fuzzes for SECONDS (default 60) and prints the corpus size and executions per second.
# Exits non-zero when libFuzzer finds a crash, a sanitizer report or a leak; the
# reproducer is left in build-fuzz/findings/.
#   tests/fuzz/run.sh [SECONDS]
set -euo pipefail
seconds=${1:-60}
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
command -v clang++ >/dev/null || { echo "fuzz: clang++ is missing (cmake/install-deps.sh installs it)" >&2; exit 1; }
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)" >/dev/null
corpus=build-fuzz/corpus findings=build-fuzz/findings
mkdir -p "$corpus" "$findings"
cp tests/fuzz/seeds/* "$corpus/"
# The test suite's own LAMMPS dumps, when a build has made them (read up to -max_len).
for dump in $(ls build/tests/packings/*.dump 2>/dev/null | head -4); do cp "$dump" "$corpus/packing.$(basename "$dump")"; done
log=build-fuzz/fuzz.log
status=0
ASAN_OPTIONS=detect_leaks=1 build-fuzz/tests/fuzz/fuzz_dump_reader "$corpus" -dict=tests/fuzz/dump.dict \
  -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
  -artifact_prefix="$findings/" >"$log" 2>&1 || status=$?
execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
echo "fuzz: ${seconds} s, ${execs:-?} executions (${rate:-?}/s), corpus $(ls "$corpus" | wc -l) inputs"
if [ "$status" -ne 0 ]; then
  echo "fuzz: libFuzzer found a failure (exit $status); reproducers in $findings/:" >&2
  ls "$findings" >&2
  tail -40 "$log" >&2
  exit 1
fi
