# warning: Gyr x 1GMP (gm_white_ml): beta 0.00182 1/s, 95% interval [9.32e-05, 0.00414] 1/s: the 7200 s record holds 13.1 correlation times (Cramer-Rao bound of sd(beta)/beta 46 %); its driving PSD 2 beta sigma^2 (the filters' Q) is known to a factor 1.91 (95%)
# warning: Gyr y 1GMP (gm_white_ml): beta 0.00545 1/s, 95% interval [0.00247, 0.00927] 1/s: the 7200 s record holds 39.2 correlation times (Cramer-Rao bound of sd(beta)/beta 30 %); its driving PSD 2 beta sigma^2 (the filters' Q) is known to a factor 1.56 (95%)
# warning: Gyr z 1GMP (gm_white_ml): beta 0.0128 1/s, 95% interval [0.00659, 0.0221] 1/s: the 7200 s record holds 92.3 correlation times (Cramer-Rao bound of sd(beta)/beta 27 %); its driving PSD 2 beta sigma^2 (the filters' Q) is known to a factor 1.86 (95%)
# warning: Acc x 1GMP (gm2_white_ml): beta 0.00177 1/s, 95% interval [0.000565, 0.00558] 1/s: the 7200 s record holds 12.8 correlation times
# warning: Acc y 1GMP (gm2_white_ml): the 7200 s record holds only 8.02 correlation times (Tc 897.529 s); beta is uncertain by about 50 % (sqrt(2 / (beta T)), AR(1) asymptotics); use a record of at least 10 Tc = 8975.29 s
# warning: Acc y 1GMP (gm2_white_ml): beta 0.00111 1/s, 95% interval [0.00031, 0.004] 1/s: the 7200 s record holds 8.02 correlation times
# warning: Acc z 1GMP (gm_white_ml): beta 0.00789 1/s, 95% interval [0.0048, 0.0111] 1/s: the 7200 s record holds 56.8 correlation times (Cramer-Rao bound of sd(beta)/beta 19 %); its driving PSD 2 beta sigma^2 (the filters' Q) is known to a factor 1.11 (95%)
# bridgenav IMU noise model (core/noise_model.h): SI units, white noise as PSD^(1/2), 1GMP sigma = steady-state std, beta = 1/Tc.
# The filters and the smoother use only 'used_by_filters' (white noise + one 1GMP per axis) and 'second_gm' (a second 1GMP,
# filter states or folded in). 'informative' terms (e.g. Allan B, K, Q) overlap the 1GMP and are
# never added to it.
format: bridgenav_noise_model
version: 2
imu_name: "imu"
rate_hz: 200
axes: sensor  # the IMU record's own axes; run maps them through the mounting
gyro:
  x:
    used_by_filters:
      white_noise_rad_per_s_per_sqrt_hz: 0.00052386946548572705
      gm_sigma_rad_per_s: 0.00019592354972403742
      gm_beta_per_s: 0.0018248882894159417
    method: "gm_white_ml"
    lod: 0
    uncertainty:
      source: "gm_white_ml"
      gm_beta_per_s_se: 0.00097620270089767629
      gm_beta_per_s_ci95: [9.3238912269758342e-05, 0.0041449889562379574]
      gm_sigma_rad_per_s_se: 4.1738871729672516e-05
      gm_sigma_rad_per_s_ci95: [0.00014244506423084422, 0.00077238158907924864]
      white_noise_rad_per_s_per_sqrt_hz_se: 3.7807022114801239e-07
      white_noise_rad_per_s_per_sqrt_hz_ci95: [0.00052312898529012616, 0.00052461099381847099]
      gm_log_beta_sd: 0.96799999514219404
      record_correlation_times: 13.13919568379478
      gm_beta_crb_rel: 0.45846984199366353
      gm_log_psd_sd: 0.33105302643695311
      gm_log_beta_log_sigma_corr: -0.7855755256544279
  y:
    used_by_filters:
      white_noise_rad_per_s_per_sqrt_hz: 0.00052381376266951178
      gm_sigma_rad_per_s: 0.00020243848959903112
      gm_beta_per_s: 0.0054480666817814227
    method: "gm_white_ml"
    lod: 0
    uncertainty:
      source: "gm_white_ml"
      gm_beta_per_s_se: 0.0017007878926096039
      gm_beta_per_s_ci95: [0.0024658231090854857, 0.0092696494707802807]
      gm_sigma_rad_per_s_se: 2.4498072980817456e-05
      gm_sigma_rad_per_s_ci95: [0.00016487468337102727, 0.0002786997613194512]
      white_noise_rad_per_s_per_sqrt_hz_se: 3.7803002110309172e-07
      white_noise_rad_per_s_per_sqrt_hz_ci95: [0.00052307336120885339, 0.00052455521215586526]
      gm_log_beta_sd: 0.33781740526009957
      record_correlation_times: 39.226080108826245
      gm_beta_crb_rel: 0.29558439391174268
      gm_log_psd_sd: 0.22692364236576276
      gm_log_beta_log_sigma_corr: -0.69180341226996811
  z:
    used_by_filters:
      white_noise_rad_per_s_per_sqrt_hz: 0.0005229544920650679
      gm_sigma_rad_per_s: 0.00013592085176431911
      gm_beta_per_s: 0.01282162637659128
    method: "gm_white_ml"
    lod: 0
    uncertainty:
      source: "gm_white_ml"
      gm_beta_per_s_se: 0.0038303803976035577
      gm_beta_per_s_ci95: [0.0065857833496355735, 0.022082495837184718]
      gm_sigma_rad_per_s_se: 1.2666184079121358e-05
      gm_sigma_rad_per_s_ci95: [0.00011328521182888261, 0.00016540538250680217]
      white_noise_rad_per_s_per_sqrt_hz_se: 3.7740989595961372e-07
      white_noise_rad_per_s_per_sqrt_hz_ci95: [0.00052221530516816475, 0.00052369472526847169]
      gm_log_beta_sd: 0.30864647841662141
      record_correlation_times: 92.315709911457219
      gm_beta_crb_rel: 0.27002687849615609
      gm_log_psd_sd: 0.3174145202130626
      gm_log_beta_log_sigma_corr: -0.20862407192650356
accel:
  x:
    used_by_filters:
      white_noise_mps2_per_sqrt_hz: 0.0022681178674927422
      gm_sigma_mps2: 0.0052210261623396557
      gm_beta_per_s: 0.0017743007249290538
    method: "gm2_white_ml"
    lod: 0
    uncertainty:
      source: "gm2_white_ml"
      gm_beta_per_s_se: 0.0010364744245233641
      gm_beta_per_s_ci95: [0.00056466368491749747, 0.0055752532818605779]
      gm_sigma_mps2_se: 0.0011885494921544414
      gm_sigma_mps2_ci95: [0.0033418167250605624, 0.0081569746130650371]
      white_noise_mps2_per_sqrt_hz_se: 1.6368730766884183e-06
      white_noise_mps2_per_sqrt_hz_ci95: [0.0022649119231252656, 0.0022713283498200319]
      gm_log_beta_sd: 0.58415938739178952
      record_correlation_times: 12.774965219489189
    second_gm:
      gm_sigma_mps2: 0.0047611647136898633
      gm_beta_per_s: 0.074376622765242442
  y:
    used_by_filters:
      white_noise_mps2_per_sqrt_hz: 0.0022676210989078017
      gm_sigma_mps2: 0.0086889130638120923
      gm_beta_per_s: 0.0011141701768112593
    method: "gm2_white_ml"
    lod: 0
    uncertainty:
      source: "gm2_white_ml"
      gm_beta_per_s_se: 0.00072717830402840703
      gm_beta_per_s_ci95: [0.00031002968358664911, 0.0040040526717780717]
      gm_sigma_mps2_se: 0.0021720987766276787
      gm_sigma_mps2_ci95: [0.005323260892799153, 0.01418251176315828]
      white_noise_mps2_per_sqrt_hz_se: 1.636514564843118e-06
      white_noise_mps2_per_sqrt_hz_ci95: [0.0022644158567139069, 0.0022708308780675949]
      gm_log_beta_sd: 0.65266358691235304
      record_correlation_times: 8.0220252730410664
    second_gm:
      gm_sigma_mps2: 0.0047778071544341064
      gm_beta_per_s: 0.037590024787166929
  z:
    used_by_filters:
      white_noise_mps2_per_sqrt_hz: 0.0022674744285415614
      gm_sigma_mps2: 0.0092884480042294479
      gm_beta_per_s: 0.0078917899472627073
    method: "gm_white_ml"
    lod: 0
    uncertainty:
      source: "gm_white_ml"
      gm_beta_per_s_se: 0.001592154186365263
      gm_beta_per_s_ci95: [0.0048006952168583262, 0.011053477962641924]
      gm_sigma_mps2_se: 0.00090257798713068525
      gm_sigma_mps2_ci95: [0.0079048563617548466, 0.011822055919891104]
      white_noise_mps2_per_sqrt_hz_se: 1.6364087146238291e-06
      white_noise_mps2_per_sqrt_hz_ci95: [0.002264269393663627, 0.0022706840000919415]
      gm_log_beta_sd: 0.21275502726028536
      record_correlation_times: 56.820887620291494
      gm_beta_crb_rel: 0.19345880443288285
      gm_log_psd_sd: 0.052692773863120511
      gm_log_beta_log_sigma_corr: -0.96529191881776377
