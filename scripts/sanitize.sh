#!/usr/bin/env bash
# Builds the library, the CLI and every test with AddressSanitizer and
# UndefinedBehaviorSanitizer (clang-14), with assert(), Eigen's eigen_assert
# (bounds and dimension checks) and libstdc++'s _GLIBCXX_ASSERTIONS on (no
# NDEBUG), into build-san/ and runs the test suite there. Any sanitizer
# report fails the test that triggered it (halt_on_error) and is kept in
# build-san/sanitizer-logs/. Usage:
#   scripts/sanitize.sh                 # the unit tests (-LE statistical)
#   scripts/sanitize.sh -L statistical  # ctest arguments replace the default
# docs/reliability.md, "Sanitizers", has the last run's figures.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
BUILD_DIR=${BUILD_DIR:-build-san}
JOBS=${JOBS:-$(nproc)}
SAN="-fsanitize=address,undefined -fno-omit-frame-pointer"
mkdir -p "$BUILD_DIR"
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER=clang++-14 -DBRIDGENAV_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS="$SAN -g1 -D_GLIBCXX_ASSERTIONS" -DCMAKE_CXX_FLAGS_RELEASE="-O2" \
  -DCMAKE_EXE_LINKER_FLAGS="$SAN" \
  -DCMAKE_SHARED_LINKER_FLAGS="$SAN" > "$BUILD_DIR/configure.log" ||
  { cat "$BUILD_DIR/configure.log"; exit 1; }
cmake --build "$BUILD_DIR" -j "$JOBS"
LOGS="$PWD/$BUILD_DIR/sanitizer-logs"
rm -rf "$LOGS" && mkdir -p "$LOGS"
export ASAN_OPTIONS="detect_leaks=1:log_path=$LOGS/asan"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$LOGS/ubsan"
ARGS=("$@")
[ ${#ARGS[@]} -eq 0 ] && ARGS=(-LE statistical)
status=0
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" --timeout 3000 "${ARGS[@]}" || status=1
if compgen -G "$LOGS/*" > /dev/null; then
  echo "sanitizer reports:"
  grep -h "SUMMARY:" "$LOGS"/* | sort | uniq -c
  status=1
else
  echo "no sanitizer report"
fi
exit $status
