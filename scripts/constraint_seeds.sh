#!/usr/bin/env bash
# Mean outage horizontal RMSE of `bridgenav run` per constraint set over
# simulated seeds (docs/constraints.md): the same drive, noise model and
# solution, with each --constraints list in turn; the simulator's odometer.csv
# feeds `odo`. Usage: scripts/constraint_seeds.sh [scenario] [solution] [seeds...]
# Defaults: freeway, fs, seeds 1..5; LISTS overrides the constraint lists,
# RUN_ARGS adds flags to every run (e.g. RUN_ARGS="--config my.yaml").
# Needs a build (scripts/build.sh bridgenav).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BUILD_DIR:-build}/apps/bridgenav
SCENARIO=${1:-freeway}
SOL=${2:-fs}
shift 2 || shift $# || true
SEEDS=${*:-1 2 3 4 5}
LISTS=${LISTS:-"none nhc,zupt,zaru nhc,zupt,zaru,odo"}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
echo "| seed | $(echo $LISTS | sed 's/ / | /g') |"
echo "|---|$(for l in $LISTS; do printf -- '---:|'; done)"
for s in $SEEDS; do
  "$BIN" simulate --scenario "$SCENARIO" --seed "$s" --out "$TMP/$s" --minloglevel=1 >/dev/null
  row="| $s |"
  for l in $LISTS; do
    mean=$("$BIN" run --imu "$TMP/$s/imu.csv" --gnss "$TMP/$s/gnss.csv" \
      --noise_model "$TMP/$s/noise_model_true.yaml" --solution "$SOL" --init static \
      --constraints "$l" --odometer "$TMP/$s/odometer.csv" \
      --out "$TMP/$s/nav.csv" --reference "$TMP/$s/reference.csv" --minloglevel=1 ${RUN_ARGS:-} 2>/dev/null |
      awk -F'|' '/^\| [0-9]+ \|/ {sum += $5; n++} END {printf "%.2f", sum / n}')
    row="$row $mean |"
  done
  echo "$row"
done
