#!/usr/bin/env bash
# The main job on the bundled default data: installs the packages, builds
# bridgenav, simulates the paper-shaped `freeway` drive (data/profiles/*.yaml:
# micro-iBB-like IMU, u-blox-7-like GNSS, five outages), checks simulator and
# mechanization against each other (free-inertial with the ideal IMU), runs
# the hybrid FIS-SOEKF (`fs`) with the true noise model, the land-vehicle
# constraints (run's default `auto`: NHC, ZUPT, ZARU, and the simulated
# odometer) and prints its per-outage errors against the reference, then the
# same filter without constraints, and finally `bridgenav compare`
# for one seed: a simulated 2-hour static log, identification by every
# method, and `fs` with each identified 1GMP beside the SOEKF and EKF
# baselines (the paper's Figure 11 for one drive), with the Ceres outage
# smoother's rows (+smoother) in the same table; at the end the HTML report
# of the fs run (out/report.html) and of the comparison (compare.html).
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
echo "== hybrid FIS-SOEKF (fs, static alignment, true noise model) on the simulated MEMS IMU, GNSS and odometer, with the land-vehicle constraints (run's default)"
"$BIN" run --imu "$OUT/imu.csv" --gnss "$OUT/gnss.csv" --noise_model "$OUT/noise_model_true.yaml" \
  --odometer "$OUT/odometer.csv" \
  --solution fs --init static --lever_arm_m 0,0.5,1.2 --reference "$OUT/reference.csv" \
  --out "$OUT/nav_fs.csv" --debug_out "$OUT/debug_fs" --minloglevel=2
echo
echo "== the same filter without constraints (--constraints none: IMU + GNSS only, as in the paper; the receiver's correlated error still as filter states, which --run_config data/config/paper_filter.yaml turns off)"
"$BIN" run --imu "$OUT/imu.csv" --gnss "$OUT/gnss.csv" --noise_model "$OUT/noise_model_true.yaml" \
  --constraints none \
  --solution fs --init static --lever_arm_m 0,0.5,1.2 --reference "$OUT/reference.csv" \
  --out "$OUT/nav_fs_unconstrained.csv" --minloglevel=2
echo
echo "== bridgenav compare, seed $SEED: static log -> identification -> fs per method, the baselines, and the Ceres outage smoother after fs and ekf-rw (+smoother rows) next to the RTS baseline (+rts)"
"$BIN" compare --scenario freeway --seeds 1 --first_seed "$SEED" \
  --solutions soekf,fs-acf6,fs-burg6,fs-ml,fs-true,soekf-gm-true,ekf-true,ekf-rw-true,fs-ml+smoother,fs-true+smoother,ekf-rw-true+smoother,ekf-rw-true+rts \
  --out "$OUT/compare" --report "$OUT/compare.html" --minloglevel=2
echo
echo "== bridgenav report: the fs run as one self-contained HTML page (docs/report.md)"
REPORT=${REPORT:-out/report.html}
"$BIN" report --solution "$OUT/nav_fs.csv" --names "FS (true noise)" --debug_dirs "$OUT/debug_fs" \
  --reference "$OUT/reference.csv" --gnss "$OUT/gnss.csv" --noise_model "$OUT/noise_model_true.yaml" \
  --title "bridgenav demo: freeway, seed $SEED" --out "$REPORT"
echo
echo "outputs in $OUT (imu.csv, gnss.csv, odometer.csv, reference.csv, profiles, noise_model_true.yaml, scenario.yaml, outages.yaml, nav_fs.csv (constrained), nav_fs_unconstrained.csv, debug_fs/ (with stationary.csv), compare/, compare.html)"
echo "report: $REPORT (open it in a browser; no network needed)"
