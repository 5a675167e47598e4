#include "core/sensor_setup.h"

#include <Eigen/LU>
#include <cmath>
#include <string>

#include "core/rotation.h"

namespace bridgenav {
namespace {

Status CheckPositive(const Eigen::Vector3d& v, const std::string& name) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(v[i]) || !(v[i] > 0.0)) {
      return Status::Error("SensorSetup::" + name + " must be finite and > 0, got " +
                           std::to_string(v[i]));
    }
  }
  return Status::Ok();
}

}  // namespace

Status SensorSetup::Validate() const {
  if (!l_ba_b.allFinite()) return Status::Error("SensorSetup::l_ba_b is not finite");
  if (!std::isfinite(imu_time_offset_s)) {
    return Status::Error("SensorSetup::imu_time_offset_s is not finite");
  }
  if (!C_bs.allFinite() ||
      !(C_bs * C_bs.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-9) ||
      !(std::abs(C_bs.determinant() - 1.0) < 1e-9)) {
    return Status::Error("SensorSetup::C_bs is not a rotation matrix");
  }
  BRIDGENAV_RETURN_IF_ERROR(CheckPositive(p0_pos_sigma, "p0_pos_sigma"));
  BRIDGENAV_RETURN_IF_ERROR(CheckPositive(p0_vel_sigma, "p0_vel_sigma"));
  BRIDGENAV_RETURN_IF_ERROR(CheckPositive(
      Eigen::Vector3d(p0_roll_pitch_sigma, p0_roll_pitch_sigma, p0_heading_sigma),
      "p0_roll_pitch_sigma/p0_heading_sigma"));
  BRIDGENAV_RETURN_IF_ERROR(CheckPositive(p0_gyro_bias_sigma, "p0_gyro_bias_sigma"));
  BRIDGENAV_RETURN_IF_ERROR(CheckPositive(p0_accel_bias_sigma, "p0_accel_bias_sigma"));
  return Status::Ok();
}

Eigen::Matrix3d MountingFromRpy(double roll, double pitch, double yaw) {
  return AttitudeToCnb(roll, pitch, yaw);
}

Eigen::Matrix<double, kErrorStateDim, kErrorStateDim> InitialCovariance(
    const SensorSetup& setup) {
  Eigen::Matrix<double, kErrorStateDim, 1> sigma;
  sigma.segment<3>(kPos) = setup.p0_pos_sigma;
  sigma.segment<3>(kVel) = setup.p0_vel_sigma;
  sigma.segment<3>(kAtt) << setup.p0_roll_pitch_sigma, setup.p0_roll_pitch_sigma,
      setup.p0_heading_sigma;
  sigma.segment<3>(kBg) = setup.p0_gyro_bias_sigma;
  sigma.segment<3>(kBa) = setup.p0_accel_bias_sigma;
  return sigma.cwiseAbs2().asDiagonal();
}

}  // namespace bridgenav
