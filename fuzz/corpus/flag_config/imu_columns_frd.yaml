imu: frd.csv
format: columns
columns_time: 0
columns_gyro: [1, 2, 3]
columns_acc: [4, 5, 6]
columns_gyro_unit: rad_per_s
columns_acc_unit: mps2
gps_week: 2370
imu_time_tag: start
imu_axes: y,x,-z
