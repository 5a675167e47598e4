// GNSS position and velocity factors at a node, with the antenna lever arm
// (the measurement model of filters/gnss_measurement.h):
//   position: r = W_p CurvilinearOffset(lla_gnss, lla_a),
//             lla_a = ApplyCurvilinearOffset(lla, C_nb l_ba_b)
//             (the offset of the predicted antenna from the fix, ENU m);
//   velocity: r = W_v (v + C_nb (w_nb_b x l_ba_b) - v_gnss),
//             w_nb_b = w_ib_b - C_nb^T w_in_n.
// W = diag(1 / sigma) from the receiver's standard deviations (or the
// documented fallback, filters/gnss_measurement.h). The bias-corrected body
// rate w_ib_b and w_in_n are taken at the linearization point (constants of
// the factor): their dependence on the gyro bias and the position enters the
// lever-arm term only, below 1 mm/s for a 1 m lever arm. The robust loss
// (Huber / Cauchy on the whitened residual) is the problem builder's.
//
// BLOCKS: position lla [3], q [4]; velocity v [3], q [4].
#ifndef BRIDGENAV_FACTORS_GNSS_FACTOR_H_
#define BRIDGENAV_FACTORS_GNSS_FACTOR_H_

#include <Eigen/Core>

#include "factors/nav_blocks.h"

namespace bridgenav::factors {

// The predicted antenna's offset from the fix lla_gnss, ENU [m].
template <typename T>
Vec3<T> AntennaOffsetFromFix(const Eigen::Vector3d& lla_gnss, const T* lla, const T* q,
                             const Eigen::Vector3d& lever_arm_b_m) {
  const Eigen::Quaternion<T> q_nb(q[3], q[0], q[1], q[2]);
  const Vec3<T> offset = q_nb * lever_arm_b_m.cast<T>();
  const Vec3<T> lla_a = ApplyCurvilinearOffset<T>(Vec3<T>(lla[0], lla[1], lla[2]), offset);
  return CurvilinearOffset<T>(lla_gnss.cast<T>(), lla_a);
}

class GnssPositionFactor {
 public:
  GnssPositionFactor(const Eigen::Vector3d& lla_gnss, const Eigen::Vector3d& std_enu_m,
                     const Eigen::Vector3d& lever_arm_b_m)
      : lla_(lla_gnss), inv_std_(std_enu_m.cwiseInverse()), lever_(lever_arm_b_m) {}

  template <typename T>
  bool operator()(const T* lla, const T* q, T* residual) const {
    const Vec3<T> d = AntennaOffsetFromFix<T>(lla_, lla, q, lever_);
    for (int k = 0; k < 3; ++k) residual[k] = d[k] * T(inv_std_[k]);
    return true;
  }

 private:
  Eigen::Vector3d lla_, inv_std_, lever_;
};

class GnssVelocityFactor {
 public:
  GnssVelocityFactor(const Eigen::Vector3d& v_gnss, const Eigen::Vector3d& std_enu_mps,
                     const Eigen::Vector3d& lever_arm_b_m, const Eigen::Vector3d& w_ib_b,
                     const Eigen::Vector3d& w_in_n)
      : v_(v_gnss), inv_std_(std_enu_mps.cwiseInverse()), lever_(lever_arm_b_m),
        w_ib_(w_ib_b), w_in_(w_in_n) {}

  template <typename T>
  bool operator()(const T* v, const T* q, T* residual) const {
    const Eigen::Quaternion<T> q_nb(q[3], q[0], q[1], q[2]);
    const Vec3<T> w_nb = w_ib_.cast<T>() - q_nb.conjugate() * w_in_.cast<T>();
    const Vec3<T> v_a = Vec3<T>(v[0], v[1], v[2]) + q_nb * w_nb.cross(lever_.cast<T>());
    for (int k = 0; k < 3; ++k) residual[k] = (v_a[k] - T(v_[k])) * T(inv_std_[k]);
    return true;
  }

 private:
  Eigen::Vector3d v_, inv_std_, lever_, w_ib_, w_in_;
};

}  // namespace bridgenav::factors

#endif  // BRIDGENAV_FACTORS_GNSS_FACTOR_H_
