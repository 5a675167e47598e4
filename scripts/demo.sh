#!/usr/bin/env bash
# The main job on the bundled default data: installs the packages, builds
# bridgenav, simulates the paper-shaped `freeway` drive (data/profiles/*.yaml:
# micro-iBB-like IMU, u-blox-7-like GNSS, five outages) and runs free-inertial
# navigation from the true initial state, printing the horizontal drift at the
# outage times: first with the ideal IMU (proves simulator and mechanization
# agree), then with the simulated MEMS IMU (shows why aiding and stochastic
# modelling are needed), then the GPS/INS filter with its per-outage errors.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh bridgenav
BIN=${BUILD_DIR:-build}/apps/bridgenav
OUT=${OUT:-out/freeway}
SEED=${SEED:-1}
"$BIN" simulate --scenario freeway --seed "$SEED" --out "$OUT" --ideal_imu \
  --imu_profile data/profiles/micro_ibb_like.yaml --gnss_profile data/profiles/ublox7_like.yaml \
  --minloglevel=1
echo
echo "== ideal IMU (zero error): drift must stay at round-off level"
"$BIN" freeins --imu "$OUT/imu_ideal.csv" --reference "$OUT/reference.csv" --gnss "$OUT/gnss.csv" --minloglevel=1
echo
echo "== micro-iBB-like MEMS IMU (turn-on bias up to 0.5 deg/s, no aiding, no bias estimation)"
"$BIN" freeins --imu "$OUT/imu.csv" --reference "$OUT/reference.csv" --gnss "$OUT/gnss.csv" --minloglevel=1
echo
echo "== GPS/INS filter (ekf-rw, static alignment) on the same MEMS IMU with the simulated GNSS"
"$BIN" run --imu "$OUT/imu.csv" --gnss "$OUT/gnss.csv" --noise_model "$OUT/noise_model_true.yaml" \
  --solution ekf-rw --init static --reference "$OUT/reference.csv" --out "$OUT/nav_ekf_rw.csv" \
  --minloglevel=1
echo
echo "outputs in $OUT (imu.csv, gnss.csv, reference.csv, profiles, noise_model_true.yaml, scenario.yaml, outages.yaml)"
