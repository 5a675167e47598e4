// Zero-angular-rate factor at a node the stationary detector marks as at
// rest (the filter's ZARU of filters/constraints.h as a smoother factor;
// docs/constraints.md): over the detector window before the node the mean
// raw gyro rate, corrected by the node's total gyro bias c_g + b_g, is the
// Earth rate seen in the body frame:
//   r = (w_mean - c_g - b_g - C_bn w_ie_n) / sigma,
// w_ie_n = (0, W cos lat, W sin lat) ENU at the node's latitude (a constant
// of the factor: 1e-11 rad/s per metre), sigma the filter's ZARU sigma (the
// window mean's white-noise sigma times zaru_std_scale). It makes the gyro
// bias, and so the heading drift after a stop, observable where the ZUPT
// alone (velocity) does not.
// BLOCKS: q [4], bg [3], cg [3].
#ifndef BRIDGENAV_FACTORS_ZARU_FACTOR_H_
#define BRIDGENAV_FACTORS_ZARU_FACTOR_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "factors/nav_blocks.h"

namespace bridgenav::factors {

class ZaruFactor {
 public:
  ZaruFactor(const Eigen::Vector3d& mean_rate_b, const Eigen::Vector3d& w_ie_n, double std_radps)
      : w_(mean_rate_b), w_ie_n_(w_ie_n), inv_std_(1.0 / std_radps) {}

  template <typename T>
  bool operator()(const T* q, const T* bg, const T* cg, T* residual) const {
    const Eigen::Quaternion<T> q_nb(q[3], q[0], q[1], q[2]);
    const Vec3<T> w_ie_b = q_nb.conjugate() * w_ie_n_.cast<T>();
    for (int k = 0; k < 3; ++k) {
      residual[k] = (T(w_[k]) - bg[k] - cg[k] - w_ie_b[k]) * T(inv_std_);
    }
    return true;
  }

 private:
  Eigen::Vector3d w_, w_ie_n_;
  double inv_std_;
};

}  // namespace bridgenav::factors

#endif  // BRIDGENAV_FACTORS_ZARU_FACTOR_H_
