name: x
gyro_bias_typo_dph: 3
