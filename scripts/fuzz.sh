#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang-14 with ASan + UBSan, CMake
# option BRIDGENAV_FUZZ) into build-fuzz/ and runs every target (or the ones
# named) for SECONDS each (default 60) on its committed seed corpus
# fuzz/corpus/<target>/. New inputs go to build-fuzz/corpus/<target>/ (the
# committed corpus is not modified), crashes, leaks, timeouts and sanitizer
# reports to build-fuzz/artifacts/<target>/. Prints one line per target
# (executions, seconds, corpus size) and exits 1 on any finding.
#   scripts/fuzz.sh [seconds] [target...]
#   FUZZ_RUNS=1000000 scripts/fuzz.sh 3600   # stop each at 1e6 executions (time cap 3600 s)
#   FUZZ_NO_BUILD=1: use the existing build (parallel runners on one build dir)
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET=${1:-60}
shift || true
BUILD_DIR=${FUZZ_BUILD_DIR:-build-fuzz}
JOBS=${JOBS:-$(nproc)}
mkdir -p "$BUILD_DIR"
if [ -z "${FUZZ_NO_BUILD:-}" ]; then
bash scripts/setup.sh > /dev/null
CC=clang-14 CXX=clang++-14 cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DBRIDGENAV_FUZZ=ON > "$BUILD_DIR/configure.log" || { cat "$BUILD_DIR/configure.log"; exit 1; }
cmake --build "$BUILD_DIR" -j "$JOBS" > "$BUILD_DIR/build.log" || { tail -50 "$BUILD_DIR/build.log"; exit 1; }
fi

targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in fuzz/fuzz_*.cc; do t=$(basename "$f" .cc); targets+=("${t#fuzz_}"); done
fi
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
runs_flag=()
[ -n "${FUZZ_RUNS:-}" ] && runs_flag=(-runs="$FUZZ_RUNS")
failed=0
printf '%-18s %12s %8s %8s %s\n' target executions seconds corpus result
for t in "${targets[@]}"; do
  bin="$BUILD_DIR/fuzz/fuzz_$t"
  seeds="fuzz/corpus/$t"
  work="$BUILD_DIR/corpus/$t"
  art="$BUILD_DIR/artifacts/$t"
  log="$BUILD_DIR/fuzz_$t.log"
  mkdir -p "$work" "$art"
  start=$(date +%s.%N)
  rc=0
  "$bin" -max_total_time="$SECONDS_PER_TARGET" "${runs_flag[@]}" -timeout=10 -rss_limit_mb=2048 \
    -max_len=8192 -print_final_stats=1 -artifact_prefix="$art/" "$work" "$seeds" > "$log" 2>&1 || rc=$?
  end=$(date +%s.%N)
  # -a: a log can hold binary bytes (inputs echoed by the fuzzer).
  execs=$(grep -a -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || echo 0)
  result=ok
  # slow-unit-* files are inputs that took > 10 s once (on a loaded machine, a
  # stall); a real hang is a timeout-* artifact and a non-zero exit.
  slow=$(ls "$art" | grep -c '^slow-unit-' || true)
  [ "$slow" -gt 0 ] && result="ok ($slow slow unit(s) in $art: replay with $bin FILE)"
  if [ $rc -ne 0 ] || ls "$art" | grep -v '^slow-unit-' | grep -q .; then
    result="FINDING (exit $rc, see $log and $art)"
    failed=1
  fi
  printf '%-18s %12s %8.0f %8s %s\n' "$t" "$execs" "$(echo "$end - $start" | bc)" \
    "$(ls "$work" | wc -l)" "$result"
done
exit $failed
