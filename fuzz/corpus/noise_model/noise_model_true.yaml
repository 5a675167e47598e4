# bridgenav IMU noise model: SI units, white noise as PSD^(1/2), 1GMP sigma = steady-state std, beta = 1/Tc
format: bridgenav_noise_model
version: 1
imu_name: "micro_ibb_like"
rate_hz: 200
gyro:
  x:
    white_noise_rad_per_s_per_sqrt_hz: 0.00052359877559829881
    gm_sigma_rad_per_s: 0.00020353861818090535
    gm_beta_per_s: 0.00079662605435801314
    quantization_rad: 2.2042700607013066e-07
    method: "truth_moment_matched"
    lod: 0
  y:
    white_noise_rad_per_s_per_sqrt_hz: 0.00052359877559829881
    gm_sigma_rad_per_s: 0.00023416049103469088
    gm_beta_per_s: 0.0015455950540958266
    quantization_rad: 2.2042700607013066e-07
    method: "truth_moment_matched"
    lod: 0
  z:
    white_noise_rad_per_s_per_sqrt_hz: 0.00052359877559829881
    gm_sigma_rad_per_s: 0.00017453292519943296
    gm_beta_per_s: 0.0010224948875255623
    quantization_rad: 2.2042700607013066e-07
    method: "truth_moment_matched"
    lod: 0
accel:
  x:
    white_noise_mps2_per_sqrt_hz: 0.0021574629999999997
    gm_sigma_mps2: 0.010964168015774156
    gm_beta_per_s: 0.00048007681228996632
    quantization_mps: 2.8309360086742219e-05
    method: "truth_moment_matched"
    lod: 0
  y:
    white_noise_mps2_per_sqrt_hz: 0.0021574629999999997
    gm_sigma_mps2: 0.012748644999999999
    gm_beta_per_s: 0.00050911281819551138
    quantization_mps: 2.8309360086742219e-05
    method: "truth_moment_matched"
    lod: 0
  z:
    white_noise_mps2_per_sqrt_hz: 0.0021574629999999997
    gm_sigma_mps2: 0.015505675108045118
    gm_beta_per_s: 0.0010055304172951231
    quantization_mps: 2.8309360086742219e-05
    method: "truth_moment_matched"
    lod: 0
