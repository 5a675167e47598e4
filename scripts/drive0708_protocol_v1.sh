#!/usr/bin/env bash
# bridgenav run on the real drive ../shared/data/drive_0708 with its
# protocol_v1 GNSS input (1 Hz, noisy, eight 15 s outages), scored against the
# RTK track at the antenna as the protocol's README says (docs/results.md).
# Usage: scripts/drive0708_protocol_v1.sh [extra run flags...]
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${BUILD_DIR:-build}/apps/bridgenav
D=${DRIVE0708_DIR:-../shared/data/drive_0708}
OUT=${OUT:-out/drive0708_v1}
mkdir -p "$OUT"
"$BIN" run --run_config data/config/drive0708_protocol_v1.yaml \
  --imu "$D/imu_1934.csv" \
  --gnss "$D/protocol_v1/gnss_1hz_noisy_outages.pos" --out "$OUT/nav.csv" --minloglevel=1 "$@"
"$BIN" evaluate --solution "$OUT/nav.csv" --reference "$D/gnss_1934_sf.pos" \
  --outages "$D/protocol_v1/outages.yaml" --lever_arm_m -0.05,0,0 \
  --out_json "$OUT/eval.json" --minloglevel=1
