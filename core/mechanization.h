// Strapdown INS mechanization on WGS-84 in the local-level ENU frame,
// templated on the scalar type so that one implementation serves the filters
// (double, Jacobians and Hessians by automatic differentiation) and the Ceres
// factors (ceres::Jet).
//
// One step integrates the IMU increments of (t_{k-1}, t_k] (Savage 1998;
// Shin 2005, ch. 2; KF-GINS insmech.cpp uses the same structure):
//   attitude:  q_nb(k) = Exp(-zeta) * q_nb(k-1) * Exp(phi)
//              phi  = dtheta_k + 1/12 dtheta_{k-1} x dtheta_k   (coning)
//              zeta = (w_ie_n + w_en_n) * dt                    (frame rotation;
//              for the attitude at the mean of the two states, see
//              AttitudeFrameRotation)
//   velocity:  v(k) = v(k-1) + (I - 1/2 [zeta x]) C_nb(k-1) dv_sf
//                    + (g_n - (2 w_ie_n + w_en_n) x v_mid) dt,
//              v_mid = (v(k-1) + v(k)) / 2 (trapezoidal Coriolis: linear in
//              v(k), solved in closed form; with v(k-1) alone the Coriolis
//              term is only first order in dt: against the independent ECEF
//              reference of tests/core/mechanization_reference_test.cc the
//              vertical error of a 10-minute drive at 200 Hz went from
//              0.97 mm to 0.37 mm)
//              dv_sf = dvel_k + 1/2 dtheta_k x dvel_k
//                    + 1/12 (dtheta_{k-1} x dvel_k + dvel_{k-1} x dtheta_k)
//                                         (rotation and sculling correction)
//   position:  trapezoidal in velocity with radii at the mid-point.
// Earth and transport rates and gravity of the velocity update are evaluated
// at the mid-point position predicted from the previous state; the velocity
// (trapezoidal Coriolis) is linear in v(k) and solved in closed form; the
// attitude uses the mean of the two updated states. So the step is explicit in
// (state_{k-1}, increments) and can be inverted exactly (InverseStrapdownStep,
// used by the simulator to build an ideal IMU that reproduces the truth).
//
// Irregular sampling: the previous increments enter the second-order terms
// scaled to the current interval (rate continuity), so drop-outs and
// duplicates do not corrupt the coning/sculling corrections. At the first
// step pass a zero previous increment (or the current one: the cross terms
// then vanish).
#ifndef BRIDGENAV_CORE_MECHANIZATION_H_
#define BRIDGENAV_CORE_MECHANIZATION_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "core/earth.h"
#include "core/nav_state.h"
#include "core/rotation.h"

namespace bridgenav {

// IMU increments over one interval of length dt (body frame).
template <typename T>
struct ImuIncrement {
  Vec3<T> dtheta = Vec3<T>::Zero();  // [rad]
  Vec3<T> dvel = Vec3<T>::Zero();    // [m/s]
  double dt = 0.0;                   // [s]
};

// Earth-model quantities at the mid-point of a step.
template <typename T>
struct MidpointEarth {
  Vec3<T> w_ie_n, w_en_n;
  Vec3<T> g_n;  // [0, 0, -gamma]
  Vec3<T> zeta;  // (w_ie_n + w_en_n) dt
};

template <typename T>
MidpointEarth<T> ComputeMidpointEarth(const NavState<T>& prev, double dt) {
  T r_m, r_n;
  RadiiOfCurvature(prev.lla.x(), &r_m, &r_n);
  const T half_dt(0.5 * dt);
  const T h_mid = prev.lla.z() + half_dt * prev.v_n.z();
  const T lat_mid = prev.lla.x() + half_dt * prev.v_n.y() / (r_m + prev.lla.z());
  RadiiOfCurvature(lat_mid, &r_m, &r_n);
  MidpointEarth<T> e;
  e.w_ie_n = EarthRateEnu(lat_mid);
  e.w_en_n = TransportRateEnu(lat_mid, h_mid, prev.v_n, r_m, r_n);
  e.g_n = Vec3<T>(T(0), T(0), -NormalGravity(lat_mid, h_mid));
  e.zeta = (e.w_ie_n + e.w_en_n) * T(dt);
  return e;
}

// Navigation-frame rotation over the step for the attitude update, with the
// Earth and transport rates at the true mid-point of the step (mean of the
// two positions and velocities, both known once velocity and position are
// updated): zeta_att = (w_ie_n + w_en_n)(mid) dt. With the previous
// velocity instead, the transport rate lags by a dt / (2 R) and tilts the
// attitude at first order in dt (1e-8 rad, 1.3 cm after 10 minutes at
// 200 Hz against the independent ECEF reference).
template <typename T>
Vec3<T> AttitudeFrameRotation(const NavState<T>& prev, const NavState<T>& next, double dt) {
  const T lat_mid = T(0.5) * (prev.lla.x() + next.lla.x());
  const T h_mid = T(0.5) * (prev.lla.z() + next.lla.z());
  const Vec3<T> v_mid = T(0.5) * (prev.v_n + next.v_n);
  T r_m, r_n;
  RadiiOfCurvature(lat_mid, &r_m, &r_n);
  return (EarthRateEnu(lat_mid) + TransportRateEnu(lat_mid, h_mid, v_mid, r_m, r_n)) * T(dt);
}

// Position update: trapezoidal velocity, radii at the mid-point. The
// simulator builds truth positions with this same function.
template <typename T>
Vec3<T> PropagatePosition(const Vec3<T>& lla_prev, const Vec3<T>& v_prev,
                          const Vec3<T>& v_cur, double dt) {
  using std::cos;
  const Vec3<T> v_mean = T(0.5) * (v_prev + v_cur);
  Vec3<T> lla;
  lla.z() = lla_prev.z() + v_mean.z() * T(dt);
  const T h_mid = T(0.5) * (lla_prev.z() + lla.z());
  T r_m, r_n;
  RadiiOfCurvature(lla_prev.x(), &r_m, &r_n);
  // Predict the latitude, then evaluate the radii at the mid-point.
  const T lat_pred = lla_prev.x() + v_mean.y() * T(dt) / (r_m + h_mid);
  const T lat_mid = T(0.5) * (lla_prev.x() + lat_pred);
  RadiiOfCurvature(lat_mid, &r_m, &r_n);
  lla.x() = lla_prev.x() + v_mean.y() * T(dt) / (r_m + h_mid);
  const T lat_mid2 = T(0.5) * (lla_prev.x() + lla.x());
  RadiiOfCurvature(lat_mid2, &r_m, &r_n);
  lla.y() = lla_prev.y() + v_mean.x() * T(dt) / ((r_n + h_mid) * cos(lat_mid2));
  return lla;
}

// Previous increments scaled to the current interval (see header comment).
template <typename T>
void ScaledPrevious(const ImuIncrement<T>& prev, const ImuIncrement<T>& cur,
                    Vec3<T>* dtheta_prev, Vec3<T>* dvel_prev) {
  if (prev.dt > 0.0 && cur.dt > 0.0) {
    const T s(cur.dt / prev.dt);
    *dtheta_prev = prev.dtheta * s;
    *dvel_prev = prev.dvel * s;
  } else {
    dtheta_prev->setZero();
    dvel_prev->setZero();
  }
}

// One mechanization step from prev (at t_{k-1}) with the increments of
// (t_{k-1}, t_k]; imu_prev holds the increments of the interval before. The
// increments are used as given (already bias-corrected, see NavStep); next
// gets t = prev.t + dt and prev's biases.
template <typename T>
void StrapdownStep(const NavState<T>& prev, const ImuIncrement<T>& imu_prev,
                   const ImuIncrement<T>& imu, NavState<T>* next) {
  const double dt = imu.dt;
  const MidpointEarth<T> e = ComputeMidpointEarth(prev, dt);
  Vec3<T> dtheta_prev, dvel_prev;
  ScaledPrevious(imu_prev, imu, &dtheta_prev, &dvel_prev);

  // Velocity: specific-force increment with rotation and sculling terms.
  const Vec3<T> dv_sf = imu.dvel + T(0.5) * imu.dtheta.cross(imu.dvel) +
                        T(1.0 / 12.0) * (dtheta_prev.cross(imu.dvel) +
                                         dvel_prev.cross(imu.dtheta));
  const Vec3<T> dv_f = prev.q_nb * dv_sf;
  const Vec3<T> dv_f_n = dv_f - T(0.5) * e.zeta.cross(dv_f);
  // (I + [a x]) v(k) = rhs with a = 1/2 (2 w_ie + w_en) dt; the inverse of
  // I + [a x] is (I - [a x] + a a^T) / (1 + |a|^2).
  const Vec3<T> coriolis = T(2) * e.w_ie_n + e.w_en_n;
  const Vec3<T> a = coriolis * T(0.5 * dt);
  const Vec3<T> rhs = prev.v_n + dv_f_n + e.g_n * T(dt) - a.cross(prev.v_n);
  next->v_n = (rhs - a.cross(rhs) + a * a.dot(rhs)) / (T(1) + a.squaredNorm());

  // Position.
  next->lla = PropagatePosition(prev.lla, prev.v_n, next->v_n, dt);

  // Attitude: body rotation with coning, then navigation-frame rotation.
  const Vec3<T> phi = imu.dtheta + T(1.0 / 12.0) * dtheta_prev.cross(imu.dtheta);
  const Vec3<T> minus_zeta = -AttitudeFrameRotation(prev, *next, dt);
  next->q_nb = (QuaternionExp(minus_zeta) * prev.q_nb * QuaternionExp(phi));
  next->q_nb.normalize();
  next->t = prev.t + dt;
  next->bg = prev.bg;
  next->ba = prev.ba;
}

// Bias-corrected increments: dtheta - bg dt, dvel - ba dt (the IMU
// measurement model of conventions.h).
template <typename T>
ImuIncrement<T> CorrectIncrement(const ImuIncrement<T>& raw, const Vec3<T>& bg,
                                 const Vec3<T>& ba) {
  ImuIncrement<T> c;
  c.dt = raw.dt;
  c.dtheta = raw.dtheta - bg * T(raw.dt);
  c.dvel = raw.dvel - ba * T(raw.dt);
  return c;
}

// 1GMP mean decay factors exp(-beta dt) per axis of the gyro and accel bias
// (eq. 22 of the paper); beta = 0 keeps the bias constant (random walk).
struct BiasDecay {
  Eigen::Vector3d gyro_beta_per_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_beta_per_s = Eigen::Vector3d::Zero();
};

// The full navigation step, the function whose linearization is the error-
// state model (core/error_state_model.h): corrects the raw increments with
// prev's biases, mechanizes, and propagates the bias means
// b(k) = exp(-beta dt) b(k-1). imu_prev_corrected is the previous interval's
// corrected increment (coning/sculling history). Returns the corrected
// increment of this interval through *corrected (may be nullptr).
template <typename T>
void NavStep(const NavState<T>& prev, const ImuIncrement<T>& imu_prev_corrected,
             const ImuIncrement<T>& raw, const BiasDecay& decay, NavState<T>* next,
             ImuIncrement<T>* corrected = nullptr) {
  const ImuIncrement<T> c = CorrectIncrement(raw, prev.bg, prev.ba);
  StrapdownStep(prev, imu_prev_corrected, c, next);
  for (int i = 0; i < 3; ++i) {
    next->bg[i] = prev.bg[i] * T(std::exp(-decay.gyro_beta_per_s[i] * raw.dt));
    next->ba[i] = prev.ba[i] * T(std::exp(-decay.accel_beta_per_s[i] * raw.dt));
  }
  if (corrected != nullptr) *corrected = c;
}

// Exact inverse of StrapdownStep: the increments that take prev to next.
// next.lla must equal PropagatePosition(prev.lla, prev.v_n, next.v_n, dt)
// (the position is not an independent input of the step). Double only.
inline ImuIncrement<double> InverseStrapdownStep(
    const NavState<double>& prev, const ImuIncrement<double>& imu_prev,
    const NavState<double>& next, double dt) {
  const MidpointEarth<double> e = ComputeMidpointEarth(prev, dt);
  ImuIncrement<double> imu;
  imu.dt = dt;
  Eigen::Vector3d dtheta_prev, dvel_prev;
  // ScaledPrevious only reads imu.dt, which is set.
  ScaledPrevious(imu_prev, imu, &dtheta_prev, &dvel_prev);

  // Attitude: Exp(phi) = (Exp(-zeta) q_prev)^-1 q_next, then undo coning.
  const Eigen::Vector3d minus_zeta = -AttitudeFrameRotation(prev, next, dt);
  const Eigen::Quaterniond q_bb =
      (QuaternionExp(minus_zeta) * prev.q_nb).conjugate() * next.q_nb;
  const Eigen::Vector3d phi = QuaternionLog(q_bb);
  const Eigen::Matrix3d A_coning =
      Eigen::Matrix3d::Identity() + (1.0 / 12.0) * Skew(dtheta_prev);
  imu.dtheta = A_coning.partialPivLu().solve(phi);

  // Velocity: remove gravity/Coriolis, undo the frame rotation, then the
  // rotation and sculling terms (linear in dvel_k).
  const Eigen::Vector3d dv_gcor =
      (e.g_n - (2.0 * e.w_ie_n + e.w_en_n).cross(0.5 * (prev.v_n + next.v_n))) * dt;
  const Eigen::Vector3d dv_f_n = next.v_n - prev.v_n - dv_gcor;
  const Eigen::Matrix3d A_frame =
      Eigen::Matrix3d::Identity() - 0.5 * Skew(e.zeta);
  const Eigen::Vector3d dv_f = A_frame.partialPivLu().solve(dv_f_n);
  const Eigen::Vector3d dv_sf = prev.q_nb.conjugate() * dv_f;
  const Eigen::Matrix3d A_scul = Eigen::Matrix3d::Identity() +
                                 0.5 * Skew(imu.dtheta) +
                                 (1.0 / 12.0) * Skew(dtheta_prev);
  imu.dvel = A_scul.partialPivLu().solve(
      dv_sf - (1.0 / 12.0) * dvel_prev.cross(imu.dtheta));
  return imu;
}

}  // namespace bridgenav

#endif  // BRIDGENAV_CORE_MECHANIZATION_H_
