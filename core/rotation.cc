#include "core/rotation.h"

#include <algorithm>

#include "core/conventions.h"
#include "core/units.h"

namespace bridgenav {

Eigen::Matrix3d SO3RightJacobian(const Eigen::Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const Eigen::Matrix3d K = Skew(phi);
  double a, b;  // (1 - cos t) / t^2, (t - sin t) / t^3
  if (t2 < 1e-8) {
    a = 0.5 - t2 / 24.0;
    b = 1.0 / 6.0 - t2 / 120.0;
  } else {
    const double t = std::sqrt(t2);
    a = (1.0 - std::cos(t)) / t2;
    b = (t - std::sin(t)) / (t2 * t);
  }
  return Eigen::Matrix3d::Identity() - a * K + b * K * K;
}

Eigen::Matrix3d SO3RightJacobianInverse(const Eigen::Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const Eigen::Matrix3d K = Skew(phi);
  double c;  // 1 / t^2 - (1 + cos t) / (2 t sin t)
  if (t2 < 1e-8) {
    c = 1.0 / 12.0 + t2 / 720.0;
  } else {
    const double t = std::sqrt(t2);
    c = 1.0 / t2 - (1.0 + std::cos(t)) / (2.0 * t * std::sin(t));
  }
  return Eigen::Matrix3d::Identity() + 0.5 * K + c * K * K;
}

Eigen::Matrix3d RotX(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d RotY(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d RotZ(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::Matrix3d AttitudeToCnb(double roll, double pitch, double heading) {
  return RotZ(-heading) * RotX(pitch) * RotY(roll);
}

Eigen::Vector3d CnbToAttitude(const Eigen::Matrix3d& C) {
  // C(2,1) = sin(pitch); C(2,0) = -cos(pitch) sin(roll);
  // C(2,2) = cos(pitch) cos(roll); C(0,1) = sin(h) cos(p); C(1,1) = cos(h) cos(p).
  const double pitch = std::asin(std::clamp(C(2, 1), -1.0, 1.0));
  double roll, heading;
  if (std::fabs(C(2, 1)) < 1.0 - 1e-12) {
    roll = std::atan2(-C(2, 0), C(2, 2));
    heading = std::atan2(C(0, 1), C(1, 1));
  } else {
    // Gimbal lock (vertical nose): put the whole rotation into heading.
    roll = 0.0;
    heading = std::atan2(-C(1, 0), C(0, 0));
  }
  if (heading < 0) heading += 2.0 * kPi;
  if (heading >= 2.0 * kPi) heading -= 2.0 * kPi;
  return Eigen::Vector3d(roll, pitch, heading);
}

Eigen::Quaterniond AttitudeToQnb(double roll, double pitch, double heading) {
  return Eigen::Quaterniond(AttitudeToCnb(roll, pitch, heading)).normalized();
}

Eigen::Vector3d QnbToAttitude(const Eigen::Quaterniond& q_nb) {
  return CnbToAttitude(q_nb.normalized().toRotationMatrix());
}

Eigen::Matrix3d EulerZyxToDcm(double roll, double pitch, double yaw) {
  return RotZ(yaw) * RotY(pitch) * RotX(roll);
}

Eigen::Vector3d DcmToEulerZyx(const Eigen::Matrix3d& C) {
  const double pitch = -std::asin(std::clamp(C(2, 0), -1.0, 1.0));
  double roll, yaw;
  if (std::fabs(C(2, 0)) < 1.0 - 1e-12) {
    roll = std::atan2(C(2, 1), C(2, 2));
    yaw = std::atan2(C(1, 0), C(0, 0));
  } else {
    roll = 0.0;
    yaw = std::atan2(-C(0, 1), C(1, 1));
  }
  return Eigen::Vector3d(roll, pitch, yaw);
}

Eigen::Matrix3d GrovesEulerToCtm(double roll, double pitch, double yaw) {
  return EulerZyxToDcm(roll, pitch, yaw).transpose();
}

Eigen::Matrix3d CnbFromCnedFrd(const Eigen::Matrix3d& C_ned_frd) {
  // C_enu_rfu = C_enu_ned * C_ned_frd * C_frd_rfu.
  return EnuFromNed() * C_ned_frd * RfuFromFrd().transpose();
}

Eigen::Matrix3d CnedFrdFromCnb(const Eigen::Matrix3d& C_nb) {
  return EnuFromNed().transpose() * C_nb * RfuFromFrd();
}

double WrapPi(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0) a += 2.0 * kPi;
  return a - kPi;
}

}  // namespace bridgenav
