// Non-holonomic constraint factor at a node (the filter's NHC of
// filters/constraints.h as a smoother factor; docs/constraints.md):
//   r = (1 / sigma) S C_m(m) C_vb (C_bn v_n + w_nb_b x l),  S = vehicle rows x (right), z (up),
// C_vb the base mounting of the filter's vehicle frame (a constant of the
// factor), C_m(m) = Rz(-m_yaw) Rx(m_pitch) = AttitudeToCnb(0, m_pitch,
// m_yaw) the residual mounting of the window's vehicle block m = (m_pitch,
// m_yaw, k) (k, the odometer scale factor, is not used here), l the lever
// arm from the IMU to the rear axle (body RFU) and w_nb_b the node's body
// rate relative to the navigation frame, taken at the linearization point
// (a constant of the factor, like the GNSS velocity factor's; its bias
// dependence is below 1 mm/s per metre of lever arm). The constraint holds
// exactly for a car without sideslip; sigma (the filter's
// constraints.nhc_std_mps) absorbs slip and suspension motion.
//
// BLOCKS: v [3], q [4], vehicle [3].
#ifndef BRIDGENAV_FACTORS_NHC_FACTOR_H_
#define BRIDGENAV_FACTORS_NHC_FACTOR_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "factors/nav_blocks.h"

namespace bridgenav::factors {

// The velocity of the point at lever_b in the vehicle frame:
// C_m(vehicle) C_vb (C_bn v + w x l) (header comment).
template <typename T>
Vec3<T> VehicleFrameVelocity(const T* v, const T* q, const T* vehicle,
                             const Eigen::Matrix3d& C_vb, const Eigen::Vector3d& w_nb,
                             const Eigen::Vector3d& lever_b) {
  const Eigen::Quaternion<T> q_nb(q[3], q[0], q[1], q[2]);
  const Eigen::Matrix<T, 3, 3> C_m =
      (Eigen::AngleAxis<T>(-vehicle[1], Vec3<T>::UnitZ()) *
       Eigen::AngleAxis<T>(vehicle[0], Vec3<T>::UnitX()))
          .toRotationMatrix();
  return C_m * (C_vb.cast<T>() * (q_nb.conjugate() * Vec3<T>(v[0], v[1], v[2]) +
                                  w_nb.cast<T>().cross(lever_b.cast<T>())));
}

class NhcFactor {
 public:
  NhcFactor(double std_mps, const Eigen::Vector3d& lever_b_m, const Eigen::Vector3d& w_nb_b,
            const Eigen::Matrix3d& C_vb = Eigen::Matrix3d::Identity())
      : inv_std_(1.0 / std_mps), lever_(lever_b_m), w_nb_(w_nb_b), C_vb_(C_vb) {}

  template <typename T>
  bool operator()(const T* v, const T* q, const T* vehicle, T* residual) const {
    const Vec3<T> v_v = VehicleFrameVelocity(v, q, vehicle, C_vb_, w_nb_, lever_);
    residual[0] = v_v[0] * T(inv_std_);
    residual[1] = v_v[2] * T(inv_std_);
    return true;
  }

 private:
  double inv_std_;
  Eigen::Vector3d lever_, w_nb_;
  Eigen::Matrix3d C_vb_;
};

}  // namespace bridgenav::factors

#endif  // BRIDGENAV_FACTORS_NHC_FACTOR_H_
