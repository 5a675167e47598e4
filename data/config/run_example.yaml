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
  error_states: auto      # GNSS position error as 3 1GMP states (docs/filters.md) instead of white: true | false (the paper's filter) | auto (= true)
  error_gm_sigma_enu_m: [1.5, 1.5, 3]          # its correlated part, 1-sigma E/N/U [m] (at the nominal std)
  error_gm_correlation_time_s: [60, 60, 60]    # its correlation time E/N/U [s]
  error_white_sigma_enu_m: [0.7, 0.7, 1.4]     # the white part, 1-sigma E/N/U [m]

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
  divergence_count_after_gap: 1 # the same after divergence_gap_s without an accepted update
  divergence_gap_s: 10          # [s]
  divergence_inflation_max: 100 # after a gap: inflate P by NIS/dim up to this and update; 0 = reset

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
  backend: filter         # filter | outage-smoother | full-smoother | rts (--backend)
  t_pre_s: 30             # window before the outage start [s]
  t_post_s: 30            # window after GNSS returns [s]
  node_spacing_s: 1       # node spacing inside the gap [s]
  linear_solver: sparse_normal_cholesky   # sparse_normal_cholesky | dense_schur
  max_iterations: 50
  max_solver_time_s: 60   # per window, a guard (a window takes < 1 s) [s]
  num_threads: 1
  robust_loss: huber      # none | huber | cauchy (GNSS factors)
  loss_scale: 2           # on the whitened residual [sigma]
  min_outage_s: 3         # a gap between valid fixes longer than this is an outage [s]
  max_relinearizations: 5 # re-propagate the IMU segments and solve again, at most
  estimate_stochastic: true  # refine the 1GMP beta and sigma per axis
  log_beta_prior_sd: 0.5  # prior 1-sigma of log(beta) (identification's uncertainty)
  log_sigma_prior_sd: 0.5 # prior 1-sigma of log(sigma)
  joint_stochastic_prior: true  # identification's joint width of ln beta, ln sigma where the model has it
  ar_weight: 1            # weight of the AR(1) noise-fit residuals (0 = off)
  compute_covariance: true  # std columns from ceres::Covariance
  summary_file: ""        # per-window summary CSV; "" = none
  gnss_error_states: auto # GNSS position-error 1GMP as window states (auto: unless gnss.error_states is false)
  white_filter_prior_shift: true # after a filter without GNSS error states: its state shifted by s g_0
  reinit_filter: false    # outage-smoother: the filter continues from each window's end state
  fis_r_scales: false     # GNSS factors' white variances times the filter's FIS mu at each epoch
  fis_q_scales: false     # IMU segments' white-noise PSDs times the filter's FIS eta over each interval

constraints:              # land-vehicle constraints (docs/constraints.md)
  enabled: auto           # auto (nhc,zupt,zaru + odo with an odometer) | nhc,zupt,zaru,odo | none
  nhc_interval_s: 1       # NHC spacing in GNSS outages (and the ZUPT spacing) [s]
  nhc_std_mps: 0.2        # NHC lateral/vertical sigma in GNSS outages [m/s]
  nhc_aided_interval_s: 0.1  # NHC spacing while GNSS aids the filter [s] (0 = nhc_interval_s)
  nhc_aided_std_mps: 0.03    # NHC sigma while GNSS aids the filter [m/s] (0 = nhc_std_mps)
  nhc_smoother_std_mps: 0.05 # the smoothers' NHC factor sigma [m/s] (0 = nhc_std_mps)
  nhc_lever_arm_m: [0, 0, 0]  # IMU -> rear axle, body RFU [m]
  zupt_window_s: 0.5      # stationary-detector window [s]
  zupt_threshold_scale: 1 # on the detector's chi-square threshold
  zupt_std_mps: 0.02      # ZUPT sigma [m/s]
  zupt_max_speed_mps: 1   # rest also needs the filter's (and GNSS) speed below this [m/s]
  zaru_std_scale: 3       # ZARU sigma over the window mean's white-noise sigma
  auto_mounting: false    # estimate pitch/heading of the body in the vehicle frame
  auto_mounting_s: 120    # straight driving used for it [s]
  mounting_states: true   # residual mounting pitch/heading as filter states
  mounting_sigma0_deg: 1  # their initial sigma [deg]
  odometer_file: ""       # odometer CSV (docs/formats.md; --odometer)
  odo_std_mps: 0.05       # odometer sigma when the file has none [m/s]
  odo_lever_arm_m: [0, 0, 0]  # IMU -> measuring wheel, body RFU [m]
  odo_distance_per_tick_m: 0  # for a ticks file; 0 = the file has speeds [m]
  odo_scale_sigma0: 0.02  # initial sigma of the odometer scale-factor state

output:
  file: ""                # trajectory CSV (required by `run`; --out)
  rate_hz: 0              # [Hz]; 0 = IMU rate (--output_rate_hz)
  debug_out: ""           # directory for debug files; "" = none (--debug_out)
  write_std: true         # write the 1-sigma columns
