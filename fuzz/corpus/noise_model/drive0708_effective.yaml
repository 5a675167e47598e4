# Noise model of the drive_0708 consumer MEMS IMU (LSM6DSO-class), from the
# effective noise that ../shared/data/drive_0708/README.md reports for this
# installation (engine-idle vibration: gyro ~2.5 deg/sqrt(h), accelerometer
# ~0.7 m/s/sqrt(h); datasheet 0.23 deg/sqrt(h), 0.04 m/s/sqrt(h)), with an
# assumed 1GMP bias of 0.01 deg/s and 0.02 m/s^2, Tc = 300 s (no static record
# long enough to identify it). White noise in SI: 2.5/60 deg/s/sqrt(Hz) and
# 0.7/60 m/s^2/sqrt(Hz). Used by data/config/drive0708_protocol_v1.yaml.
format: bridgenav_noise_model
version: 1
imu_name: drive0708_lsm6dso_effective
rate_hz: 100
gyro:
  x:
    white_noise_rad_per_s_per_sqrt_hz: 0.00072722052166430387
    gm_sigma_rad_per_s: 0.00017453292519943296
    gm_beta_per_s: 0.0033333333333333335
    method: datasheet
    lod: 0
  y:
    white_noise_rad_per_s_per_sqrt_hz: 0.00072722052166430387
    gm_sigma_rad_per_s: 0.00017453292519943296
    gm_beta_per_s: 0.0033333333333333335
    method: datasheet
    lod: 0
  z:
    white_noise_rad_per_s_per_sqrt_hz: 0.00072722052166430387
    gm_sigma_rad_per_s: 0.00017453292519943296
    gm_beta_per_s: 0.0033333333333333335
    method: datasheet
    lod: 0
accel:
  x:
    white_noise_mps2_per_sqrt_hz: 0.011666666666666665
    gm_sigma_mps2: 0.02
    gm_beta_per_s: 0.0033333333333333335
    method: datasheet
    lod: 0
  y:
    white_noise_mps2_per_sqrt_hz: 0.011666666666666665
    gm_sigma_mps2: 0.02
    gm_beta_per_s: 0.0033333333333333335
    method: datasheet
    lod: 0
  z:
    white_noise_mps2_per_sqrt_hz: 0.011666666666666665
    gm_sigma_mps2: 0.02
    gm_beta_per_s: 0.0033333333333333335
    method: datasheet
    lod: 0
