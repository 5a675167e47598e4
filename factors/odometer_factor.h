// Odometer factor at a node (the filter's odometer measurement of
// filters/constraints.h as a smoother factor; docs/constraints.md):
//   r = ((1 + k) e_y^T C_m(m) C_vb (C_bn v_n + w_nb_b x l) - y) / sigma,
// y the odometer's forward speed at the node time (the samples' interval
// means, time-stamped at their midpoints, interpolated linearly to the node:
// estimation/window_smoother.cc), (m_pitch, m_yaw, k) the window's vehicle
// block (residual mounting and odometer scale-factor error; prior from the
// filter: VehiclePriorFactor), C_vb, C_m and w_nb_b as in the NHC factor
// (factors/nhc_factor.h), l the lever arm from the IMU to the measuring
// wheel (body RFU).
//
// BLOCKS: v [3], q [4], vehicle [3].
#ifndef BRIDGENAV_FACTORS_ODOMETER_FACTOR_H_
#define BRIDGENAV_FACTORS_ODOMETER_FACTOR_H_

#include <Eigen/Core>

#include "factors/nav_blocks.h"
#include "factors/nhc_factor.h"

namespace bridgenav::factors {

class OdometerFactor {
 public:
  OdometerFactor(double speed_mps, double std_mps, const Eigen::Vector3d& lever_b_m,
                 const Eigen::Vector3d& w_nb_b, const Eigen::Matrix3d& C_vb)
      : speed_(speed_mps), inv_std_(1.0 / std_mps), lever_(lever_b_m), w_nb_(w_nb_b),
        C_vb_(C_vb) {}

  template <typename T>
  bool operator()(const T* v, const T* q, const T* vehicle, T* residual) const {
    const Vec3<T> v_v = VehicleFrameVelocity(v, q, vehicle, C_vb_, w_nb_, lever_);
    residual[0] = ((T(1.0) + vehicle[2]) * v_v[1] - T(speed_)) * T(inv_std_);
    return true;
  }

 private:
  double speed_, inv_std_;
  Eigen::Vector3d lever_, w_nb_;
  Eigen::Matrix3d C_vb_;
};

// Prior on the window's vehicle block from the filter: r = W (x - x0), W
// the inverse Cholesky factor of the filter's covariance of the states it
// estimates; rows of the others are zero (the window holds them constant).
class VehiclePriorFactor {
 public:
  VehiclePriorFactor(const Eigen::Vector3d& mean, const Eigen::Matrix3d& sqrt_information)
      : mean_(mean), W_(sqrt_information) {}
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    const Vec3<T> d(x[0] - T(mean_[0]), x[1] - T(mean_[1]), x[2] - T(mean_[2]));
    const Vec3<T> r = W_.cast<T>() * d;
    for (int i = 0; i < 3; ++i) residual[i] = r[i];
    return true;
  }

 private:
  Eigen::Vector3d mean_;
  Eigen::Matrix3d W_;
};

}  // namespace bridgenav::factors

#endif  // BRIDGENAV_FACTORS_ODOMETER_FACTOR_H_
