// Prior on the first node of a window from the filter's state and
// covariance (square-root information):
//   e = [Minus(x, xbar) (15: dr dv psi dg_g dg_a) | cg - cbar_g | ca - cbar_a]
//   r = S e,   S = L^-1 of P = L L^T (21 x 21),
// in the filter's augmented error state (filters/ins_gnss_filter.h: the
// 1GMP parts g in the node's bias blocks, the turn-on constants c in the
// window's cg, ca). Bias models without turn-on constants hold cg = ca = 0
// constant; their rows of P are then set to a unit variance, which costs
// nothing since those residuals stay 0.
//
// BLOCKS: lla [3], v [3], q [4], bg [3], ba [3], cg [3], ca [3].
#ifndef BRIDGENAV_FACTORS_PRIOR_FACTOR_H_
#define BRIDGENAV_FACTORS_PRIOR_FACTOR_H_

#include <Eigen/Core>

#include "core/status.h"
#include "factors/nav_blocks.h"

namespace bridgenav::factors {

constexpr int kPriorDim = 21;
using PriorMatrix = Eigen::Matrix<double, kPriorDim, kPriorDim>;

// e above, the node's deviation from the prior in the filter's augmented
// error state (shared with factors/gnss_error_factor.h).
template <typename T>
Eigen::Matrix<T, kPriorDim, 1> PriorError(const NavState<double>& xbar,
                                          const Eigen::Matrix<double, 6, 1>& cbar, const T* lla,
                                          const T* v, const T* q, const T* bg, const T* ba,
                                          const T* cg, const T* ca) {
  const NavState<T> x = NavFromBlocks<T>(lla, v, q, bg, ba);
  Eigen::Matrix<T, kPriorDim, 1> e;
  e.template head<15>() = Minus<T>(x, xbar.template Cast<T>());
  for (int k = 0; k < 3; ++k) {
    e[15 + k] = cg[k] - T(cbar[k]);
    e[18 + k] = ca[k] - T(cbar[3 + k]);
  }
  return e;
}

class NodePriorFactor {
 public:
  // xbar: the prior state with the 1GMP parts as biases; cbar: [cg | ca].
  // sqrt_info from PriorSqrtInformation.
  NodePriorFactor(const NavState<double>& xbar, const Eigen::Matrix<double, 6, 1>& cbar,
                  const PriorMatrix& sqrt_info)
      : xbar_(xbar), cbar_(cbar), S_(sqrt_info) {}

  template <typename T>
  bool operator()(const T* lla, const T* v, const T* q, const T* bg, const T* ba, const T* cg,
                  const T* ca, T* residual) const {
    Eigen::Map<Eigen::Matrix<T, kPriorDim, 1>> r(residual);
    r = S_.template cast<T>() * PriorError<T>(xbar_, cbar_, lla, v, q, bg, ba, cg, ca);
    return true;
  }

 private:
  NavState<double> xbar_;
  Eigen::Matrix<double, 6, 1> cbar_;
  PriorMatrix S_;
};

// S = L^-1 with P = L L^T, after symmetrising P; an error when P is not
// positive definite.
StatusOr<PriorMatrix> PriorSqrtInformation(const PriorMatrix& P);

}  // namespace bridgenav::factors

#endif  // BRIDGENAV_FACTORS_PRIOR_FACTOR_H_
