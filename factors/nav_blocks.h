// Parameter blocks of a smoother node and their manifolds. A node is the
// navigation state of core/nav_state.h split into Ceres parameter blocks:
//   lla [3]  latitude, longitude [rad], ellipsoidal height [m]   LlaManifold
//   v   [3]  v_eb_n, ENU [m/s]                                  Euclidean
//   q   [4]  q_nb, Eigen storage [x y z w]                      AttitudeManifold
//   bg  [3]  gyro bias state [rad/s] (the 1GMP part g, or the total bias
//            for random-walk and constant bias models)           Euclidean
//   ba  [3]  accelerometer bias state [m/s^2]                   Euclidean
// and per window the turn-on constants cg [3], ca [3] (the filter's c,
// filters/ins_gnss_filter.h): the IMU is corrected by the total bias c + g.
//
// The tangent spaces are those of the error state (nav_state.h): Plus on lla
// moves by a curvilinear ENU offset in metres, Plus on q by the attitude
// error psi (q_new = Exp(-psi) q). So every Jacobian, step norm and
// ceres::Covariance block is in the filter's error-state units (m, m/s,
// rad), and a smoother covariance compares directly with the filter's P.
#ifndef BRIDGENAV_FACTORS_NAV_BLOCKS_H_
#define BRIDGENAV_FACTORS_NAV_BLOCKS_H_

#include <ceres/autodiff_manifold.h>
#include <ceres/manifold.h>

#include "core/nav_state.h"

namespace bridgenav::factors {

// lla with the curvilinear ENU offset [m] as tangent (nav_state.h).
struct LlaPlusMinus {
  template <typename T>
  bool Plus(const T* x, const T* delta, T* x_plus_delta) const {
    const Vec3<T> lla(x[0], x[1], x[2]);
    const Vec3<T> y = ApplyCurvilinearOffset<T>(lla, Vec3<T>(delta[0], delta[1], delta[2]));
    for (int i = 0; i < 3; ++i) x_plus_delta[i] = y[i];
    return true;
  }
  template <typename T>
  bool Minus(const T* y, const T* x, T* y_minus_x) const {
    const Vec3<T> d = CurvilinearOffset<T>(Vec3<T>(x[0], x[1], x[2]), Vec3<T>(y[0], y[1], y[2]));
    for (int i = 0; i < 3; ++i) y_minus_x[i] = d[i];
    return true;
  }
};

// q_nb [x y z w] with the attitude error psi as tangent: Plus(q, psi) =
// Exp(-psi) q, Minus(y, x) = Log(x conj(y)) (nav_state.h).
struct AttitudePlusMinus {
  template <typename T>
  bool Plus(const T* x, const T* delta, T* x_plus_delta) const {
    const Eigen::Quaternion<T> q(x[3], x[0], x[1], x[2]);
    const Vec3<T> minus_psi(-delta[0], -delta[1], -delta[2]);
    Eigen::Quaternion<T> y = QuaternionExp(minus_psi) * q;
    y.normalize();
    x_plus_delta[0] = y.x();
    x_plus_delta[1] = y.y();
    x_plus_delta[2] = y.z();
    x_plus_delta[3] = y.w();
    return true;
  }
  template <typename T>
  bool Minus(const T* y, const T* x, T* y_minus_x) const {
    const Eigen::Quaternion<T> qy(y[3], y[0], y[1], y[2]);
    const Eigen::Quaternion<T> qx(x[3], x[0], x[1], x[2]);
    const Vec3<T> psi = QuaternionLog(Eigen::Quaternion<T>(qx * qy.conjugate()));
    for (int i = 0; i < 3; ++i) y_minus_x[i] = psi[i];
    return true;
  }
};

using LlaManifold = ceres::AutoDiffManifold<LlaPlusMinus, 3, 3>;
using AttitudeManifold = ceres::AutoDiffManifold<AttitudePlusMinus, 4, 3>;

// The state of a node from its blocks (biases bg + cg, ba + ca: pass zero
// constants where there are none).
template <typename T>
NavState<T> NavFromBlocks(const T* lla, const T* v, const T* q, const T* bg, const T* ba) {
  NavState<T> s;
  s.lla = Vec3<T>(lla[0], lla[1], lla[2]);
  s.v_n = Vec3<T>(v[0], v[1], v[2]);
  s.q_nb = Eigen::Quaternion<T>(q[3], q[0], q[1], q[2]);
  s.bg = Vec3<T>(bg[0], bg[1], bg[2]);
  s.ba = Vec3<T>(ba[0], ba[1], ba[2]);
  return s;
}

// Storage of one node's blocks (estimation/ owns the nodes; factors only
// read the layout).
struct NodeBlocks {
  double t = 0.0;
  double lla[3] = {0, 0, 0};
  double v[3] = {0, 0, 0};
  double q[4] = {0, 0, 0, 1};
  double bg[3] = {0, 0, 0};
  double ba[3] = {0, 0, 0};
};

// Writes state s into node blocks (biases as given).
inline void SetNodeBlocks(const NavState<double>& s, NodeBlocks* n) {
  n->t = s.t;
  for (int i = 0; i < 3; ++i) {
    n->lla[i] = s.lla[i];
    n->v[i] = s.v_n[i];
    n->bg[i] = s.bg[i];
    n->ba[i] = s.ba[i];
  }
  n->q[0] = s.q_nb.x();
  n->q[1] = s.q_nb.y();
  n->q[2] = s.q_nb.z();
  n->q[3] = s.q_nb.w();
}

// The node's state with the turn-on constants added to its biases.
inline NavState<double> NodeState(const NodeBlocks& n, const double* cg, const double* ca) {
  const double bg[3] = {n.bg[0] + cg[0], n.bg[1] + cg[1], n.bg[2] + cg[2]};
  const double ba[3] = {n.ba[0] + ca[0], n.ba[1] + ca[1], n.ba[2] + ca[2]};
  NavState<double> s = NavFromBlocks<double>(n.lla, n.v, n.q, bg, ba);
  s.t = n.t;
  return s;
}

}  // namespace bridgenav::factors

#endif  // BRIDGENAV_FACTORS_NAV_BLOCKS_H_
