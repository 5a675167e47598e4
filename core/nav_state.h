// The one navigation state of bridgenav and its error-state arithmetic,
// shared by the EKF correction, the SOEKF and the Ceres factors (in the
// spirit of a Ceres manifold, or GTSAM's NavState retract/localCoordinates).
//
// STATE
//   t     GPS time [s] (not estimated; carried for bookkeeping)
//   lla   geodetic latitude, longitude [rad], ellipsoidal height [m]
//   v_n   v_eb_n, ENU [m/s]
//   q_nb  body (RFU) to navigation (ENU) rotation, Hamilton unit quaternion
//   bg    gyro bias [rad/s], body frame
//   ba    accelerometer bias [m/s^2], body frame
//
// ERROR STATE (conventions.h, eq. 21 of the paper; errors = estimate - truth)
//   dx = [dr (3) | dv (3) | psi (3) | dbg (3) | dba (3)]
// Minus(y, x) is the error of y (the estimate) with respect to x (the truth);
// Plus(x, dx) is the state whose error with respect to x is dx:
//   dr  = curvilinear ENU offset of y from x, scaled at x:
//           dE = (lon_y - lon_x) (R_N(lat_x) + h_x) cos(lat_x),
//           dN = (lat_y - lat_x) (R_M(lat_x) + h_x),
//           dU = h_y - h_x
//         (the INS position error of Shin 2005, eq. 3.33, and KF-GINS; it
//         differs from the tangent-plane ENU vector by ~d^2 / R: 0.16 m at
//         1 km);
//   dv  = v_y - v_x;
//   psi = Log(q_x * conj(q_y)), i.e. q_x = Exp(psi) q_y and
//         C_nb_y = Exp(-psi) C_nb_x ~= (I - [psi x]) C_nb_x;
//   dbg = bg_y - bg_x,  dba = ba_y - ba_x.
// Minus(Plus(x, d), x) == d exactly (to round-off); Plus(x, Minus(y, x)) == y
// up to the longitude wrap. Closed-loop feedback of an estimated error dx is
// x_corrected = Plus(x_hat, -dx) (r -= dr, v -= dv, C = Exp(psi) C_hat, ...).
//
// JACOBIANS (double; tangent space on both sides, perturbations by Plus):
//   MinusJacobians: J_y = d Minus(Plus(y, e), x) / de,
//                   J_x = d Minus(y, Plus(x, e)) / de            at e = 0;
//   PlusJacobians:  J_x = d Minus(Plus(Plus(x, e), d), Plus(x, d)) / de,
//                   J_d = d Minus(Plus(x, d + e), Plus(x, d)) / de.
// Attitude blocks: J_y = JrInv(psi), J_x = -JrInv(-psi) for Minus;
// J_x = Exp(psi)^T (= C(Exp(-psi))), J_d = Jr(psi) for Plus (rotation.h).
#ifndef BRIDGENAV_CORE_NAV_STATE_H_
#define BRIDGENAV_CORE_NAV_STATE_H_

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/conventions.h"
#include "core/earth.h"
#include "core/rotation.h"

namespace bridgenav {

template <typename T>
struct NavState {
  double t = 0.0;
  Vec3<T> lla = Vec3<T>::Zero();
  Vec3<T> v_n = Vec3<T>::Zero();
  Eigen::Quaternion<T> q_nb = Eigen::Quaternion<T>::Identity();
  Vec3<T> bg = Vec3<T>::Zero();
  Vec3<T> ba = Vec3<T>::Zero();

  template <typename U>
  NavState<U> Cast() const {
    NavState<U> s;
    s.t = t;
    s.lla = lla.template cast<U>();
    s.v_n = v_n.template cast<U>();
    s.q_nb = q_nb.template cast<U>();
    s.bg = bg.template cast<U>();
    s.ba = ba.template cast<U>();
    return s;
  }
};

template <typename T>
using ErrorVector = Eigen::Matrix<T, kErrorStateDim, 1>;
using ErrorState = ErrorVector<double>;
using ErrorStateMatrix = Eigen::Matrix<double, kErrorStateDim, kErrorStateDim>;

// Scale factors of the curvilinear ENU offset at lla: metres per radian of
// longitude (R_N + h) cos(lat) and of latitude R_M + h.
template <typename T>
void CurvilinearScales(const Vec3<T>& lla, T* east_per_rad, T* north_per_rad) {
  using std::cos;
  T r_m, r_n;
  RadiiOfCurvature(lla.x(), &r_m, &r_n);
  *east_per_rad = (r_n + lla.z()) * cos(lla.x());
  *north_per_rad = r_m + lla.z();
}

// Curvilinear ENU offset of lla_to from lla_from, scaled at lla_from [m].
// The longitude difference is wrapped to (-pi, pi].
template <typename T>
Vec3<T> CurvilinearOffset(const Vec3<T>& lla_from, const Vec3<T>& lla_to) {
  T s_e, s_n;
  CurvilinearScales(lla_from, &s_e, &s_n);
  T dlon = lla_to.y() - lla_from.y();
  if (dlon > T(M_PI)) dlon -= T(2.0 * M_PI);
  if (dlon <= T(-M_PI)) dlon += T(2.0 * M_PI);
  return Vec3<T>(dlon * s_e, (lla_to.x() - lla_from.x()) * s_n, lla_to.z() - lla_from.z());
}

// Inverse of CurvilinearOffset: the point at offset d_enu [m] from lla.
template <typename T>
Vec3<T> ApplyCurvilinearOffset(const Vec3<T>& lla, const Vec3<T>& d_enu) {
  T s_e, s_n;
  CurvilinearScales(lla, &s_e, &s_n);
  return Vec3<T>(lla.x() + d_enu.y() / s_n, lla.y() + d_enu.x() / s_e, lla.z() + d_enu.z());
}

// x "plus" the error dx: the state whose error with respect to x is dx.
template <typename T>
NavState<T> Plus(const NavState<T>& x, const ErrorVector<T>& dx) {
  NavState<T> y;
  y.t = x.t;
  y.lla = ApplyCurvilinearOffset<T>(x.lla, dx.template segment<3>(kPos));
  y.v_n = x.v_n + dx.template segment<3>(kVel);
  const Vec3<T> minus_psi = -dx.template segment<3>(kAtt);
  y.q_nb = QuaternionExp(minus_psi) * x.q_nb;
  y.q_nb.normalize();
  y.bg = x.bg + dx.template segment<3>(kBg);
  y.ba = x.ba + dx.template segment<3>(kBa);
  return y;
}

// The error of y (estimate) with respect to x (truth).
template <typename T>
ErrorVector<T> Minus(const NavState<T>& y, const NavState<T>& x) {
  ErrorVector<T> d;
  d.template segment<3>(kPos) = CurvilinearOffset<T>(x.lla, y.lla);
  d.template segment<3>(kVel) = y.v_n - x.v_n;
  d.template segment<3>(kAtt) = QuaternionLog(Eigen::Quaternion<T>(x.q_nb * y.q_nb.conjugate()));
  d.template segment<3>(kBg) = y.bg - x.bg;
  d.template segment<3>(kBa) = y.ba - x.ba;
  return d;
}

// Jacobians of Minus and Plus in the tangent space (see the header comment).
// Any output may be nullptr.
void MinusJacobians(const NavState<double>& y, const NavState<double>& x,
                    ErrorStateMatrix* J_y, ErrorStateMatrix* J_x);
void PlusJacobians(const NavState<double>& x, const ErrorState& dx, ErrorStateMatrix* J_x,
                   ErrorStateMatrix* J_dx);

}  // namespace bridgenav

#endif  // BRIDGENAV_CORE_NAV_STATE_H_
