# micro-iBB-like MEMS IMU error profile (LSM303DLHC accelerometer + L3GD20
# gyro, 200 Hz), the sensor of the paper. Model and equations:
# docs/simulator.md. Every key carries its unit; unknown keys are errors.
# This file equals bridgenav::sim::MicroIbbLikeProfile() (a test checks it).
name: micro_ibb_like
sample_rate_hz: 200
quantization_mode: accumulated      # none | rounding | accumulated
turn_on_bias_distribution: uniform  # uniform in [-max, max] | normal (sigma = max/3, clipped)
gyro:
  white_noise_dps_per_sqrt_hz: 0.03     # L3GD20 rate noise density
  quantization_mdps_per_lsb: 8.75       # +-250 dps range
  turn_on_bias_max_dps: 0.5
  # 1GMP bias: correlation times from Table 2 (ACF column) of the paper.
  gm_sigma_dps: [0.010, 0.012, 0.008]
  gm_correlation_time_s: [1700, 800, 1500]
  # Second, shorter coloured component (the ACF is not a pure exponential).
  gm2_sigma_dps: [0.006, 0.006, 0.006]
  gm2_correlation_time_s: [20, 35, 50]
  scale_factor_ppm: [0, 0, 0]
  misalignment_mrad: [0, 0, 0, 0, 0, 0]  # m_xy, m_xz, m_yx, m_yz, m_zx, m_zy
accel:
  white_noise_ug_per_sqrt_hz: 220       # LSM303DLHC
  quantization_mg_per_lsb: 2            # +-4 g, 12 bit
  turn_on_bias_max_mg: 30
  gm_sigma_mg: [1.0, 1.2, 1.5]
  gm_correlation_time_s: [2600, 2300, 1100]
  gm2_sigma_mg: [0.5, 0.5, 0.5]
  gm2_correlation_time_s: [15, 30, 45]
  scale_factor_ppm: [0, 0, 0]
  misalignment_mrad: [0, 0, 0, 0, 0, 0]
# Optional vehicle dynamics of the truth (sim/vehicle.h, docs/simulator.md):
# all off here, the non-holonomic body. Car-like values when on: sideslip
# 0.1-0.3 deg per m/s^2, pitch gradient ~0.15 deg per m/s^2, vibration
# 0.01-0.05 deg and 0.05-0.3 m/s^2 at 10-20 Hz.
vehicle:
  sideslip_deg_per_mps2: 0
  pitch_deg_per_mps2: 0
  vibration_roll_deg: 0
  vibration_pitch_deg: 0
  vibration_vertical_mps2: 0
  vibration_frequency_hz: [10, 20]
  vibration_full_speed_mps: 5       # vibration ramps from 0 at standstill
# Wheel-speed sensor at the rear axle (odometer.csv); no section = no odometer.
odometer:
  rate_hz: 10
  distance_per_tick_m: 0.02         # ~100 ticks per revolution of a 2 m wheel
  scale_factor_percent: 0.3         # fixed (not drawn from the seed)
  white_noise_mps: 0.02
  lever_arm_rfu_m: [0, 0, 0]        # IMU -> rear-axle centre, body RFU
