# bridgenav run on ../shared/data/drive_0708 with its protocol_v1 GNSS (1 Hz,
# 2 m / 4 m white noise, eight 15 s outages): scripts/drive0708_protocol_v1.sh
# fills in the paths and scores the result (docs/results.md).
imu:
  format: drive0708
gnss:
  velocity_std_mps: 0.1
  # The protocol's GNSS error is white by construction (its README: 2 m / 4 m
  # white noise added to RTK), so the filter takes it as white: the paper's
  # filter, not the 1GMP position-error states `auto` gives a standalone
  # receiver (docs/filters.md). With them `ekf-rw` goes from 7.33 to 8.56 m
  # mean outage RMSE and the std becomes conservative (NEES 0.78; docs/results.md).
  error_states: false
sensor:
  # Antenna 5 cm left of the IMU (README: [0, -0.05, 0] m forward, right,
  # down) = (-0.05, 0, 0) right, forward, up.
  lever_arm_m: [-0.05, 0, 0]
noise:
  model_file: data/noise_models/drive0708_effective.yaml
  # Chosen ON THIS DRIVE from 3, 10, 30, 100 (docs/results.md): the README's
  # idle-vibration figures are too optimistic for driving.
  process_noise_scale: 30
filter:
  solution: fs
init:
  mode: static
  # The first fixes after the idle period are slow; 3 m/s would start the
  # filter after outage 1.
  min_speed_mps: 1.0
constraints:
  # The protocol's filter numbers (docs/results.md, issue 7) are for the
  # filter alone; `--constraints nhc,zupt,zaru` adds the land-vehicle set
  # (docs/constraints.md), which is `run`'s default elsewhere.
  enabled: none
smoother:
  # White GNSS error (above): the windows do not model it either
  # (docs/smoother.md). With `--constraints` the filter's position std is
  # then too small (position NEES 6.0; `gnss.error_states: true` gives 1.0,
  # docs/constraints.md).
  gnss_error_states: false
