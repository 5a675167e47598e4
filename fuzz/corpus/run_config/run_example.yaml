# bridgenav run configuration: every section and key with its default.
#   bridgenav run --run_config data/config/run_example.yaml --print_config
# Schema, units and precedence: docs/configuration.md. Every section and key
# is optional; unknown keys are errors. Relative paths are relative to the
# current directory. Flags on the command line (or in a flat --config file)
# win over this file.

imu:
  file: ""                # IMU record (required by `run`; --imu)
  format: csv             # csv | kfgins | drive0708 | columns | adis16405 (docs/formats.md; --format)
  rate_hz: 0              # IMU rate [Hz]: required by columns without a time column; else 0 = from the time stamps, > 0 = checked (--rate)
  gps_week: -1            # kfgins: GPS week of its seconds-of-week (required); columns: time column is seconds of this week (--gps_week)
  tag_file: ""            # drive0708 only: RTKLIB .tag time-tag file (--tag)
  columns_gyro: [0, 1, 2] # columns: 0-based gyro x, y, z columns (--columns_gyro)
  columns_acc: [3, 4, 5]  # columns: 0-based accelerometer x, y, z columns
  columns_gyro_unit: dps  # columns: dps | rad_per_s
  columns_acc_unit: g     # columns: g | mps2
  columns_header_lines: 1 # columns: lines before the data
  columns_time: -1        # columns: 0-based time column; -1 = none (rate_hz)
  columns_time_unit_s: 1  # columns: seconds per unit of the time column
  columns_delimiter: ","  # columns: "," | ";" | tab | space
  time_tag: end           # columns/adis16405: stamp at the end | start of the interval (--imu_time_tag)
  axes: ""                # columns/adis16405: sensor axis per body x,y,z (RFU), "y,x,-z" for FRD (--imu_axes)

gnss:
  file: ""                # .pos RTKLIB | .nmea NMEA 0183 | else project CSV (--gnss)
  position_std_source: fixed  # when the file has no std: fixed | hdop (horizontal HDOP x uere_m, docs/configuration.md)
  position_std_m: 5       # horizontal 1-sigma of the fixed fallback [m]
  uere_m: 3               # user equivalent range error for hdop [m]
  vertical_std_ratio: 1.5 # vertical sigma = ratio x horizontal sigma
  velocity_std_mps: 0.2   # velocity 1-sigma fallback per axis [m/s]
  outages_file: ""        # outage schedule YAML (outages.yaml of simulate): cut before the filter (--outages)

sensor:
  lever_arm_m: [0, 0, 0]        # IMU -> GNSS antenna, body right/forward/up [m] (--lever_arm_m)
  mounting_rpy_deg: [0, 0, 0]   # IMU (sensor) roll/pitch/yaw in the body frame [deg]
  imu_time_offset_s: 0          # t_gps = t_imu + offset [s]
  p0_pos_sigma_enu_m: [5, 5, 10]          # initial 1-sigma position E/N/U [m]
  p0_vel_sigma_enu_mps: [0.5, 0.5, 0.5]   # initial 1-sigma velocity E/N/U [m/s]
  p0_roll_pitch_sigma_deg: 2              # initial 1-sigma roll and pitch [deg]
  p0_heading_sigma_deg: 10                # initial 1-sigma heading [deg]
  p0_gyro_bias_sigma_dps: [0.5, 0.5, 0.5] # covers a micro-iBB-like turn-on bias [deg/s]
  p0_accel_bias_sigma_mg: [30, 30, 30]    # covers a micro-iBB-like turn-on bias [mg]

noise:
  model_file: ""          # noise model of `bridgenav identify` (required by `run`; --noise_model)
  process_noise_scale: 1  # multiplies the process-noise PSDs (> 0)

filter:
  solution: fs            # fs | soekf | soekf-gm | ekf | ekf-rw (--solution)
  gating_probability: 0.999     # chi-square innovation gate, (0, 1]; 1 = no gating
  covariance_interval_s: 0.1    # covariance propagation interval [s]; 0 = every IMU sample (10x slower, build/bench/filter_bench)
  divergence_nis_threshold: 100 # NIS above which an epoch counts as divergent
  divergence_count: 10          # consecutive divergent epochs before a reset
  divergence_count_after_gap: 2 # the same after divergence_gap_s without an accepted update
  divergence_gap_s: 10          # [s]

fis:
  window_epochs: 20       # D, innovation window [epochs] (>= 2)
  rule_file: "data/fis/fis_soekf.fll"  # fuzzylite FLL rule base
  mu_min: 0.1             # bounds of the measurement-noise scale mu (0 < min <= 1 <= max)
  mu_max: 10
  eta_min: 0.1            # bounds of the process-noise scale eta
  eta_max: 10

init:
  mode: auto              # auto | static | moving | reference (--init)
  static_duration_s: 10   # coarse-alignment window at standstill [s]
  min_speed_mps: 3        # GNSS speed above which its course gives the heading [m/s]
  reference_file: ""      # reference trajectory (required by mode reference; --reference)

smoother:
  enabled: true
  t_pre_s: 30             # window before the outage start [s]
  t_post_s: 30            # window after GNSS returns [s]
  node_spacing_s: 1       # node spacing inside the gap [s]
  linear_solver: sparse_normal_cholesky   # sparse_normal_cholesky | dense_schur
  max_iterations: 50
  max_solver_time_s: 10   # [s]
  num_threads: 1
  robust_loss: huber      # none | huber | cauchy (GNSS factors)
  loss_scale: 2           # on the whitened residual [sigma]

output:
  file: ""                # trajectory CSV (required by `run`; --out)
  rate_hz: 0              # [Hz]; 0 = IMU rate (--output_rate_hz)
  debug_out: ""           # directory for debug files; "" = none (--debug_out)
  write_std: true         # write the 1-sigma columns
