// GNSS position-error states in a smoother window: the filter's model of a
// standalone receiver's time-correlated position error
// (filters/ins_gnss_filter.h, GnssErrorStates): per ENU axis k the fix's
// error is s_k (g_k + w_k), g a 1GMP of sigma_k and correlation time tc_k, w
// white of white_k, s_k = reported std / sqrt(sigma_k^2 + white_k^2). Every
// node of the window carries g [3] (gap nodes too, so the factors below
// touch one node or two consecutive ones and the window stays a chain,
// estimation/chain_covariance.h).
//
// Position factor (replaces GnssPositionFactor at a fix):
//   r_k = (d_k + s_k g_k) / (s_k white_k),
//   d = AntennaOffsetFromFix(lla_gnss, lla, q, l_ba_b) (factors/gnss_factor.h),
// so the fix is the antenna plus s g plus white noise, as the filter's H.
//   BLOCKS: lla [3], q [4], g [3].
// Gauss-Markov factor between consecutive nodes dt apart:
//   r_k = (g_j,k - phi_k g_i,k) / (sigma_k sqrt(1 - phi_k^2)),
//   phi_k = exp(-dt / tc_k)   (the exact discretisation, the filter's).
//   BLOCKS: g_i [3], g_j [3].
// Prior on node 0's g, conditional on the node prior of
// factors/prior_factor.h (e21, the same deviation): with the filter's joint
// covariance [P21 Pg^T; Pg Pgg] of [e21 | g],
//   K = Pg P21^-1,  Pc = Pgg - K Pg^T = Lc Lc^T,
//   r = Lc^-1 (g - gbar - K e21),
// so the NodePriorFactor and this factor together are the filter's joint
// Gaussian on the 24 states (the marginal times the conditional).
//   BLOCKS: lla [3], v [3], q [4], bg [3], ba [3], cg [3], ca [3], g [3].
// Node prior after a filter that takes the GNSS error as white
// (NodePriorOfWhiteFilterFactor): such a filter follows the fixes, so its
// position estimate carries the receiver's correlated error. Its state is
// then taken as an estimate of node 0 with the position shifted by s g_0:
//   r = S21 (e21 + [s g_0; 0]),   S21 from the filter's P (as NodePriorFactor),
// with g_0 ~ N(0, sigma^2) (GnssErrorPriorFactor with K = 0). Without the
// shift the filter's position, accurate to its (white-noise) P, would pin
// node 0 to the fixes' correlated error.
//   BLOCKS: lla [3], v [3], q [4], bg [3], ba [3], cg [3], ca [3], g [3].
#ifndef BRIDGENAV_FACTORS_GNSS_ERROR_FACTOR_H_
#define BRIDGENAV_FACTORS_GNSS_ERROR_FACTOR_H_

#include <cmath>

#include <Eigen/Core>

#include "core/status.h"
#include "factors/gnss_factor.h"
#include "factors/nav_blocks.h"
#include "factors/prior_factor.h"

namespace bridgenav::factors {

class GnssErrorPositionFactor {
 public:
  // scale: s per axis; white_std_m: s_k white_k (the white part's std).
  GnssErrorPositionFactor(const Eigen::Vector3d& lla_gnss, const Eigen::Vector3d& scale,
                          const Eigen::Vector3d& white_std_m, const Eigen::Vector3d& lever_arm_b_m)
      : lla_(lla_gnss), s_(scale), inv_std_(white_std_m.cwiseInverse()), lever_(lever_arm_b_m) {}

  template <typename T>
  bool operator()(const T* lla, const T* q, const T* g, T* residual) const {
    const Vec3<T> d = AntennaOffsetFromFix<T>(lla_, lla, q, lever_);
    for (int k = 0; k < 3; ++k) residual[k] = (d[k] + T(s_[k]) * g[k]) * T(inv_std_[k]);
    return true;
  }

 private:
  Eigen::Vector3d lla_, s_, inv_std_, lever_;
};

class GnssErrorGmFactor {
 public:
  GnssErrorGmFactor(double dt, const Eigen::Vector3d& correlation_time_s,
                    const Eigen::Vector3d& sigma_m) {
    for (int k = 0; k < 3; ++k) {
      phi_[k] = std::exp(-dt / correlation_time_s[k]);
      inv_std_[k] = 1.0 / (sigma_m[k] * std::sqrt(-std::expm1(-2.0 * dt / correlation_time_s[k])));
    }
  }

  template <typename T>
  bool operator()(const T* gi, const T* gj, T* residual) const {
    for (int k = 0; k < 3; ++k) residual[k] = (gj[k] - T(phi_[k]) * gi[k]) * T(inv_std_[k]);
    return true;
  }

 private:
  Eigen::Vector3d phi_, inv_std_;
};

using GnssErrorJointCovariance = Eigen::Matrix<double, kPriorDim + 3, kPriorDim + 3>;

class GnssErrorPriorFactor {
 public:
  // xbar, cbar as NodePriorFactor's; gbar the filter's g estimate.
  GnssErrorPriorFactor(const NavState<double>& xbar, const Eigen::Matrix<double, 6, 1>& cbar,
                       const Eigen::Vector3d& gbar, const Eigen::Matrix<double, 3, kPriorDim>& K,
                       const Eigen::Matrix3d& sqrt_info)
      : xbar_(xbar), cbar_(cbar), gbar_(gbar), K_(K), S_(sqrt_info) {}

  template <typename T>
  bool operator()(const T* lla, const T* v, const T* q, const T* bg, const T* ba, const T* cg,
                  const T* ca, const T* g, T* residual) const {
    const Eigen::Matrix<T, kPriorDim, 1> e = PriorError<T>(xbar_, cbar_, lla, v, q, bg, ba, cg, ca);
    const Vec3<T> dg = Vec3<T>(g[0], g[1], g[2]) - gbar_.cast<T>() - K_.cast<T>() * e;
    Eigen::Map<Vec3<T>> r(residual);
    r = S_.cast<T>() * dg;
    return true;
  }

  // K and Lc^-1 from the joint covariance of [e21 | g] (symmetrised) and
  // the node prior's S21 = PriorSqrtInformation(P21) (so P21^-1 = S21^T
  // S21); an error when Pc is not positive definite.
  static Status Conditional(const GnssErrorJointCovariance& P, const PriorMatrix& S21,
                            Eigen::Matrix<double, 3, kPriorDim>* K, Eigen::Matrix3d* sqrt_info);

 private:
  NavState<double> xbar_;
  Eigen::Matrix<double, 6, 1> cbar_;
  Eigen::Vector3d gbar_;
  Eigen::Matrix<double, 3, kPriorDim> K_;
  Eigen::Matrix3d S_;
};

class NodePriorOfWhiteFilterFactor {
 public:
  // xbar, cbar, sqrt_info as NodePriorFactor's; scale: s at node 0's fix.
  NodePriorOfWhiteFilterFactor(const NavState<double>& xbar,
                               const Eigen::Matrix<double, 6, 1>& cbar,
                               const PriorMatrix& sqrt_info, const Eigen::Vector3d& scale)
      : xbar_(xbar), cbar_(cbar), S_(sqrt_info), s_(scale) {}

  template <typename T>
  bool operator()(const T* lla, const T* v, const T* q, const T* bg, const T* ba, const T* cg,
                  const T* ca, const T* g, T* residual) const {
    Eigen::Matrix<T, kPriorDim, 1> e = PriorError<T>(xbar_, cbar_, lla, v, q, bg, ba, cg, ca);
    for (int k = 0; k < 3; ++k) e[k] += T(s_[k]) * g[k];
    Eigen::Map<Eigen::Matrix<T, kPriorDim, 1>> r(residual);
    r = S_.template cast<T>() * e;
    return true;
  }

 private:
  NavState<double> xbar_;
  Eigen::Matrix<double, 6, 1> cbar_;
  PriorMatrix S_;
  Eigen::Vector3d s_;
};

}  // namespace bridgenav::factors

#endif  // BRIDGENAV_FACTORS_GNSS_ERROR_FACTOR_H_
