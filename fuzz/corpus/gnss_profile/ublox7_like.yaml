# u-blox-7-like standalone GNSS error profile. Model and equations:
# docs/simulator.md. ENU axes; every key carries its unit; unknown keys are
# errors. This file equals bridgenav::sim::Ublox7LikeProfile() (a test checks it).
name: ublox7_like
rate_hz: 1
gm_sigma_enu_m: [1.5, 1.5, 3.0]          # time-correlated 1GMP part
gm_correlation_time_s: [60, 60, 60]
white_sigma_enu_m: [0.7, 0.7, 1.4]
velocity_sigma_enu_mps: [0.1, 0.1, 0.2]
outlier_probability: 0.002               # per epoch: multipath jump starts
outlier_magnitude_m: 15                  # horizontal; half of it vertically
outlier_duration_s: 3
lever_arm_rfu_m: [0.0, 0.5, 1.2]         # antenna in the body frame (right, forward, up)
min_satellites_for_fix: 4
inflation_4_sats: 3.0                    # error x3 with 4 satellites
inflation_5_sats: 2.0                    # error x2 with 5 satellites
