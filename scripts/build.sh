#!/usr/bin/env bash
# Configures and builds bridgenav (Release) into ./build. Usage: scripts/build.sh [targets...]
# A new build directory gets clang-14 (installed by setup.sh) unless CXX names
# another compiler: with the unity build it compiles the CLI in about half of
# GCC's time, and the outputs are the same (README, "Building"). An existing
# build directory keeps the compiler it was configured with.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}
mkdir -p "$BUILD_DIR"
COMPILER=()
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ] && [ -z "${CXX:-}" ] && command -v clang++-14 > /dev/null; then
  COMPILER=(-DCMAKE_CXX_COMPILER=clang++-14)
fi
# Configure every time (cheap): new folders with a CMakeLists.txt are picked up.
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release "${COMPILER[@]}" > "$BUILD_DIR/configure.log" || { cat "$BUILD_DIR/configure.log"; exit 1; }
if [ $# -gt 0 ]; then
  cmake --build "$BUILD_DIR" -j "$JOBS" --target "$@"
else
  cmake --build "$BUILD_DIR" -j "$JOBS"
fi
