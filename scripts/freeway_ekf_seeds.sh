#!/usr/bin/env bash
# Per-outage horizontal RMSE of `bridgenav run` on the simulated freeway drive
# over seeds (docs/results.md). Usage: scripts/freeway_ekf_seeds.sh [solution] [seeds...]
# Default: ekf-rw, seeds 1..5, SCENARIO=freeway-v1 (the geometry docs/results.md and
# docs/filters.md were measured on; docs/simulator.md), RUN_CONFIG (default
# data/config/paper_filter.yaml: the paper's filter, GNSS error taken as white; "" =
# bridgenav's defaults). Needs a build (scripts/build.sh bridgenav).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BUILD_DIR:-build}/apps/bridgenav
SOL=${1:-ekf-rw}
shift || true
SEEDS=${*:-1 2 3 4 5}
SCENARIO=${SCENARIO:-freeway-v1}
RUN_CONFIG=${RUN_CONFIG-data/config/paper_filter.yaml}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
echo "| seed | outage 1 | outage 2 | outage 3 | outage 4 | outage 5 | outside |"
echo "|---|---:|---:|---:|---:|---:|---:|"
for s in $SEEDS; do
  "$BIN" simulate --scenario "$SCENARIO" --seed "$s" --out "$TMP/$s" --minloglevel=1 >/dev/null
  "$BIN" run --imu "$TMP/$s/imu.csv" --gnss "$TMP/$s/gnss.csv" \
    --noise_model "$TMP/$s/noise_model_true.yaml" --solution "$SOL" --init static --constraints none \
    ${RUN_CONFIG:+--run_config "$RUN_CONFIG"} \
    --out "$TMP/$s/nav.csv" --reference "$TMP/$s/reference.csv" --minloglevel=1 |
    awk -F'|' -v s="$s" '/^\| [0-9]+ \|/ {r[$2+0]=$5} /^\| outside/ {o=$5}
      END {printf "| %s |%s|%s|%s|%s|%s|%s|\n", s, r[1], r[2], r[3], r[4], r[5], o}'
done
