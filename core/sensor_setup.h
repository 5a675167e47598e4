// How the sensors sit on the vehicle and how well the initial state is known:
// the inputs the filters (SPEC section 4) and the smoother (section 5) share
// besides the IMU noise model. Frames and the error state: conventions.h.
//
// Members (SI inside, as everywhere in the library):
//   l_ba_b             GNSS antenna lever arm: vector from the IMU (body
//                      origin) to the antenna phase centre, resolved in the
//                      body frame b (right-forward-up) [m]. The GNSS position
//                      is r_antenna = r_imu + C_nb * l_ba_b.
//   C_bs               IMU mounting: maps vectors in the sensor frame s into
//                      the body frame b (w_b = C_bs * w_s). Built from
//                      mounting roll/pitch/yaw with MountingFromRpy below.
//   imu_time_offset_s  added to every IMU time stamp to get GPS time
//                      (t_gps = t_imu + imu_time_offset_s) [s].
//   Initial error-state uncertainty P0, 1-sigma per block, all >= 0 except
//   where noted (> 0 required so that P0 is positive definite):
//   p0_pos_sigma       position error dr, East/North/Up [m] (> 0).
//   p0_vel_sigma       velocity error dv, East/North/Up [m/s] (> 0).
//   p0_roll_pitch_sigma  levelling error, roll and pitch [rad] (> 0): goes on
//                      psi_E and psi_N. One value for both because the split
//                      of roll/pitch onto East/North depends on the heading;
//                      an isotropic level block is heading independent.
//   p0_heading_sigma   heading error [rad] (> 0): goes on psi_U.
//   p0_gyro_bias_sigma gyro bias error dbg, body x/y/z [rad/s] (> 0).
//   p0_accel_bias_sigma  accelerometer bias error dba, body x/y/z [m/s^2] (> 0).
// The bias sigmas must cover the sensor's turn-on (run-to-run) bias, not only
// its in-run 1GMP sigma: for a micro-iBB-like MEMS IMU the turn-on gyro bias
// reaches 0.5 deg/s (8.7e-3 rad/s) and the accelerometer bias 30 mg
// (0.294 m/s^2); the defaults are those values. A static alignment removes
// most of the gyro bias, but the filter must not be overconfident before it.
#ifndef BRIDGENAV_CORE_SENSOR_SETUP_H_
#define BRIDGENAV_CORE_SENSOR_SETUP_H_

#include <Eigen/Core>

#include "core/conventions.h"
#include "core/status.h"
#include "core/units.h"

namespace bridgenav {

struct SensorSetup {
  Eigen::Vector3d l_ba_b = Eigen::Vector3d::Zero();
  Eigen::Matrix3d C_bs = Eigen::Matrix3d::Identity();
  double imu_time_offset_s = 0.0;

  Eigen::Vector3d p0_pos_sigma{5.0, 5.0, 10.0};
  Eigen::Vector3d p0_vel_sigma{0.5, 0.5, 0.5};
  double p0_roll_pitch_sigma = DegToRad(2.0);
  double p0_heading_sigma = DegToRad(10.0);
  Eigen::Vector3d p0_gyro_bias_sigma = Eigen::Vector3d::Constant(DegToRad(0.5));
  Eigen::Vector3d p0_accel_bias_sigma = Eigen::Vector3d::Constant(MilliGToMps2(30.0));

  // Finite values, positive sigmas, C_bs a rotation (orthonormal, det +1).
  Status Validate() const;
};

// IMU mounting from roll/pitch/yaw of the sensor frame relative to the body,
// with the project's vehicle-attitude convention (conventions.h, ATTITUDE):
// C_bs = Rz(-yaw) * Rx(pitch) * Ry(roll) = AttitudeToCnb(roll, pitch, yaw),
// i.e. yaw clockwise seen from above, pitch nose (sensor y) up, roll right
// side down [rad].
Eigen::Matrix3d MountingFromRpy(double roll, double pitch, double yaw);

// Diagonal P0 in the error-state order of conventions.h (kPos, kVel, kAtt,
// kBg, kBa): sigma^2 of each block; roll/pitch sigma on psi_E and psi_N,
// heading sigma on psi_U.
Eigen::Matrix<double, kErrorStateDim, kErrorStateDim> InitialCovariance(
    const SensorSetup& setup);

}  // namespace bridgenav

#endif  // BRIDGENAV_CORE_SENSOR_SETUP_H_
