#!/usr/bin/env bash
# The paper's solution comparison (Figures 11 and 15) on the simulated freeway and
# downtown drives over 20 seeds (issue 7): `bridgenav compare` writes compare.md,
# summary.csv, runs.csv and compare.json into OUT/compare_freeway-v1/ and
# OUT/compare_downtown/ (OUT defaults to out; docs/evaluation.md, section 5).
# Usage: scripts/compare_paper.sh [seeds] [first_seed]   (default 20 seeds from 1)
# Environment: THREADS (default 2), BUILD_DIR (default build), SCENARIOS (default
# "freeway-v1 downtown": docs/results.md was measured on freeway-v1, the first freeway
# geometry, docs/simulator.md), RUN_CONFIG (default data/config/paper_filter.yaml: the
# paper's filter, which takes the GNSS error as white; "" = bridgenav's defaults, with the
# GNSS position-error states), OUT (default out: writes OUT/compare_<scenario>/). Needs a
# build (scripts/build.sh bridgenav).
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BUILD_DIR:-build}/apps/bridgenav
SEEDS=${1:-20}
FIRST=${2:-1}
THREADS=${THREADS:-2}
RUN_CONFIG=${RUN_CONFIG-data/config/paper_filter.yaml}
OUT=${OUT:-out}
for scenario in ${SCENARIOS:-freeway-v1 downtown}; do
  echo "== $scenario: $SEEDS seeds from $FIRST, $THREADS threads" >&2
  start=$(date +%s)
  "$BIN" compare --scenario "$scenario" --seeds "$SEEDS" --first_seed "$FIRST" \
    --threads "$THREADS" --out "$OUT/compare_$scenario" --minloglevel=2 \
    ${RUN_CONFIG:+--run_config "$RUN_CONFIG"}
  echo "== $scenario: $(( $(date +%s) - start )) s -> $OUT/compare_$scenario/" >&2
done
