// Non-holonomic constraint factor at a node (the filter's NHC of
// filters/constraints.h as a smoother factor; docs/constraints.md):
//   r = (1 / sigma) S (C_bn v_n + w_nb_b x l),  S = body rows x (right), z (up),
// l the lever arm from the IMU to the rear axle (body RFU) and w_nb_b the
// node's body rate relative to the navigation frame, taken at the
// linearization point (a constant of the factor, like the GNSS velocity
// factor's; its bias dependence is below 1 mm/s per metre of lever arm).
// The constraint holds exactly for a car without sideslip; sigma (the
// filter's constraints.nhc_std_mps) absorbs slip and suspension motion.
//
// BLOCKS: v [3], q [4].
#ifndef BRIDGENAV_FACTORS_NHC_FACTOR_H_
#define BRIDGENAV_FACTORS_NHC_FACTOR_H_

#include <Eigen/Core>

#include "factors/nav_blocks.h"

namespace bridgenav::factors {

class NhcFactor {
 public:
  NhcFactor(double std_mps, const Eigen::Vector3d& lever_b_m, const Eigen::Vector3d& w_nb_b)
      : inv_std_(1.0 / std_mps), lever_(lever_b_m), w_nb_(w_nb_b) {}

  template <typename T>
  bool operator()(const T* v, const T* q, T* residual) const {
    const Eigen::Quaternion<T> q_nb(q[3], q[0], q[1], q[2]);
    const Vec3<T> v_b = q_nb.conjugate() * Vec3<T>(v[0], v[1], v[2]) +
                        w_nb_.cast<T>().cross(lever_.cast<T>());
    residual[0] = v_b[0] * T(inv_std_);
    residual[1] = v_b[2] * T(inv_std_);
    return true;
  }

 private:
  double inv_std_;
  Eigen::Vector3d lever_, w_nb_;
};

}  // namespace bridgenav::factors

#endif  // BRIDGENAV_FACTORS_NHC_FACTOR_H_
