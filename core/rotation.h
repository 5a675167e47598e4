// Rotation helpers, templated on the scalar so that the same code serves the
// filters (double) and the Ceres factors (ceres::Jet). Conventions: see
// conventions.h (C_ab maps b into a; Hamilton quaternions).
#ifndef BRIDGENAV_CORE_ROTATION_H_
#define BRIDGENAV_CORE_ROTATION_H_

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace bridgenav {

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

// [v x]: Skew(v) * w = v.cross(w).
template <typename T>
Mat3<T> Skew(const Vec3<T>& v) {
  Mat3<T> m;
  m << T(0), -v.z(), v.y(),  //
      v.z(), T(0), -v.x(),   //
      -v.y(), v.x(), T(0);
  return m;
}

// Rotation vector -> unit quaternion (exponential map). Exact for any angle;
// the small-angle branch keeps derivatives finite at zero (as in
// ceres::AngleAxisToQuaternion).
template <typename T>
Eigen::Quaternion<T> QuaternionExp(const Vec3<T>& rv) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T theta_sq = rv.squaredNorm();
  T k, w;
  if (theta_sq > T(0)) {
    const T theta = sqrt(theta_sq);
    const T half = T(0.5) * theta;
    k = sin(half) / theta;
    w = cos(half);
  } else {
    k = T(0.5);
    w = T(1);
  }
  return Eigen::Quaternion<T>(w, k * rv.x(), k * rv.y(), k * rv.z());
}

// Unit quaternion -> rotation vector with angle in [0, pi] (logarithm map).
template <typename T>
Vec3<T> QuaternionLog(const Eigen::Quaternion<T>& q_in) {
  using std::atan2;
  using std::sqrt;
  // Choose the hemisphere with w >= 0 so the angle is at most pi.
  Eigen::Quaternion<T> q = q_in;
  if (q.w() < T(0)) q.coeffs() = -q.coeffs();
  const Vec3<T> v = q.vec();
  const T s_sq = v.squaredNorm();
  if (s_sq > T(0)) {
    const T s = sqrt(s_sq);
    const T angle = T(2) * atan2(s, q.w());
    return v * (angle / s);
  }
  return v * (T(2) / q.w());
}

template <typename T>
Mat3<T> RotationExp(const Vec3<T>& rv) {
  return QuaternionExp(rv).toRotationMatrix();
}

// Right Jacobian of SO(3) and its inverse (Chirikjian 2011, eqs. 10.86 and
// 10.90; Forster et al. 2017, eqs. 8-9):
//   Exp(phi + d) ~= Exp(phi) Exp(Jr(phi) d),
//   Log(Exp(phi) Exp(d)) ~= phi + JrInv(phi) d.
// The left Jacobian is Jl(phi) = Jr(-phi). Series branches below 1e-4 rad
// keep full double precision.
Eigen::Matrix3d SO3RightJacobian(const Eigen::Vector3d& phi);
Eigen::Matrix3d SO3RightJacobianInverse(const Eigen::Vector3d& phi);

// Active rotations about the coordinate axes.
Eigen::Matrix3d RotX(double a);
Eigen::Matrix3d RotY(double a);
Eigen::Matrix3d RotZ(double a);

// Vehicle attitude in ENU/RFU (conventions.h):
// C_nb = Rz(-heading) * Rx(pitch) * Ry(roll).
Eigen::Matrix3d AttitudeToCnb(double roll, double pitch, double heading);
// Returns (roll, pitch, heading) with heading in [0, 2 pi).
Eigen::Vector3d CnbToAttitude(const Eigen::Matrix3d& C_nb);
Eigen::Quaterniond AttitudeToQnb(double roll, double pitch, double heading);
Eigen::Vector3d QnbToAttitude(const Eigen::Quaterniond& q_nb);

// Aerospace attitude of a forward-right-down body in a north-east-down frame
// (KF-GINS, NovAtel SPAN, Groves): C_ned_frd = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d EulerZyxToDcm(double roll, double pitch, double yaw);
Eigen::Vector3d DcmToEulerZyx(const Eigen::Matrix3d& C);  // (roll, pitch, yaw)

// Groves' Euler_to_CTM: the passive ZYX matrix C_beta_alpha that maps alpha
// vectors into beta; equals EulerZyxToDcm(...).transpose().
Eigen::Matrix3d GrovesEulerToCtm(double roll, double pitch, double yaw);

// Attitude conversions between the project's ENU/RFU convention and the
// aerospace NED/FRD one (same physical attitude).
// roll/pitch/heading are identical numbers in both conventions by
// construction; these helpers convert whole matrices.
Eigen::Matrix3d CnbFromCnedFrd(const Eigen::Matrix3d& C_ned_frd);
Eigen::Matrix3d CnedFrdFromCnb(const Eigen::Matrix3d& C_nb);

// Wraps an angle to (-pi, pi].
double WrapPi(double a);

}  // namespace bridgenav

#endif  // BRIDGENAV_CORE_ROTATION_H_
