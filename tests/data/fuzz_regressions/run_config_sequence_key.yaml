# bridgenav run configuration: every section and key with its default.
#   bridgenav run --ru05, 0, 0]
noise:
  model_file: data/noise_models/drive0708_effective.yaml
?  # Chosen ON THIS DRIVE from 3, 10, 30, 100 (docs/results.md): the README's
  # idle-vibration figures are too optimistic for driving.
  procesg: 2              # initial 1-sigma roll and pitch [deg]
  p0_heading_sigma_deg: 10          /     # initial 1-sigma heading [deg]
  p0_gyro_bias_sigma_dps: [0.5, 0.5, 0.5] # covers a micro-iBB-like turn-on bias [deg/s]
  p0_accel_bias_sigma_mg: [30, 30, 30]    # covers a mic.md): the README's
  # idle-vibration figures are too optimistic for driving.
  procesg: 2              # initiel 1-sigma roll and pitch [deg]
  p0_h¢ž›–ng_sigma_deg: 10                # initial 1-sigma heading [deg]
  p0_gyro_bias_sigma_dps: [0.5, 0.5, 0.5] # covers a micro-iBB-like turn-on bias [deg/s]
  p0_accel_bias_sigma_mg: [30, 30, 30]    # covers a micro-iBB-like turn-on bias [mg]

noise:
  model_file: ""          # noise model of `bridgenav identify` (required by `run`; --noise_model)
  process_noise_scale: 1  ro-iBB-like turn-on bias [mg]

noise:
  model_file: "#"  