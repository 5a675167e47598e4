#!/usr/bin/env bash
# clang-tidy-14 over the library, the CLI and the benchmark sources (not the
# tests or the fuzz targets), with the bug-finding checks below, from a
# non-unity configuration in build-tidy/ (configured only, nothing is built).
# Prints the warnings grouped by check; the full output is build-tidy/tidy.log.
# docs/reliability.md, "Static analysis", has the last run's findings.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
BUILD_DIR=${BUILD_DIR:-build-tidy}
JOBS=${JOBS:-$(nproc)}
mkdir -p "$BUILD_DIR"
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER=clang++-14 -DBRIDGENAV_UNITY_BUILD=OFF \
  -DBRIDGENAV_BUILD_TESTS=OFF -DCMAKE_EXPORT_COMPILE_COMMANDS=ON > "$BUILD_DIR/configure.log" ||
  { cat "$BUILD_DIR/configure.log"; exit 1; }
CHECKS='-*,bugprone-*,-bugprone-easily-swappable-parameters,-bugprone-narrowing-conversions'
CHECKS+=',-bugprone-implicit-widening-of-multiplication-result,-bugprone-exception-escape'
CHECKS+=',clang-analyzer-core.*,clang-analyzer-cplusplus.*,clang-analyzer-deadcode.DeadStores'
CHECKS+=',performance-unnecessary-copy-initialization,performance-for-range-copy'
CHECKS+=',performance-move-const-arg,misc-redundant-expression,misc-unused-using-decls'
python3 - "$BUILD_DIR/compile_commands.json" "$PWD" > "$BUILD_DIR/tidy_files.txt" <<'EOF'
import json, sys
root = sys.argv[2] + "/"
for e in json.load(open(sys.argv[1])):
    f = e["file"]
    if f.startswith(root) and "/fuzz/" not in f:
        print(f)
EOF
xargs -P "$JOBS" -n 1 clang-tidy-14 -p "$BUILD_DIR" --quiet --checks="$CHECKS" \
  --header-filter="$PWD/(core|filters|estimation|factors|identification|evaluation|sim|report|compare|apps)/" \
  < "$BUILD_DIR/tidy_files.txt" > "$BUILD_DIR/tidy.log" 2> "$BUILD_DIR/tidy.err" || true
echo "$(wc -l < "$BUILD_DIR/tidy_files.txt") files; warnings by check:"
grep "warning:" "$BUILD_DIR/tidy.log" | sort -u | sed 's/.*\[\(.*\)\]$/\1/' | sort | uniq -c | sort -rn
