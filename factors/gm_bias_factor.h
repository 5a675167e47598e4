// The 1GMP bias factor between consecutive bias states of one axis (the
// paper's eq. 22 discretised exactly over the node spacing dt):
//   r = (b_{k+1} - phi b_k) / (sigma sqrt(1 - phi^2)),   phi = exp(-beta dt),
// beta = exp(log_beta), sigma = exp(log_sigma): r is the normalised driving
// noise of the exact discrete 1GMP, N(0, 1) for the true parameters.
// The free sigma in the denominator (and beta, through 1 - phi^2) would run
// away to large values if this were the whole cost; the negative log
// likelihood also has the log-determinant sum_k log(sigma^2 (1 - phi_k^2)) /
// 2, which GmLogDetFactor adds explicitly (the choice of docs/smoother.md).
//
// Analytic Jacobians (tests/factors: ceres::GradientChecker):
//   dr/db_{k+1} = 1 / s,  dr/db_k = -phi / s,  s = sigma sqrt(1 - phi^2),
//   dr/dlog_beta = (-b_k / s + r phi / (1 - phi^2)) (-beta dt phi),
//   dr/dlog_sigma = -r.
// In the smoother beta and sigma are held fixed while it solves for the
// states, and re-estimated between solves by an EM step (ExpectedGmFactor
// below, docs/smoother.md).
//
// BLOCKS: b_k [3], b_{k+1} [3] (a node's bg or ba), log_beta [1],
// log_sigma [1]; `axis` selects the component.
#ifndef BRIDGENAV_FACTORS_GM_BIAS_FACTOR_H_
#define BRIDGENAV_FACTORS_GM_BIAS_FACTOR_H_

#include <cmath>
#include <vector>

#include <ceres/sized_cost_function.h>

namespace bridgenav::factors {

class GmBiasFactor final : public ceres::SizedCostFunction<1, 3, 3, 1, 1> {
 public:
  GmBiasFactor(int axis, double dt_s) : axis_(axis), dt_(dt_s) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  int axis_;
  double dt_;
};

// The log-determinant term of one axis' 1GMP likelihood over a window with
// node spacings dt_k (k = 1..N):
//   r = sqrt(C + sum_k log(sigma^2 (1 - phi_k^2))),   so r^2 / 2 is that
// term of the negative log likelihood up to the constant C / 2, which keeps
// r real for log_beta >= log_beta_min and log_sigma >= log_sigma_min (the
// smoother sets these as parameter bounds).
//   dr/dlog_sigma = N / r,
//   dr/dlog_beta  = sum_k beta dt_k phi_k^2 / (1 - phi_k^2) / r.
// BLOCKS: log_beta [1], log_sigma [1].
class GmLogDetFactor final : public ceres::SizedCostFunction<1, 1, 1> {
 public:
  GmLogDetFactor(std::vector<double> dt_s, double log_beta_min, double log_sigma_min);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
  double constant() const { return c_; }

 private:
  std::vector<double> dt_;
  double c_ = 0.0;
};

// The EM M-step form of GmBiasFactor for one transition: with the smoothed
// means m_k, m_{k+1} and the posterior (co)variances P_kk, P_k,k+1,
// P_k+1,k+1 of the bias states held fixed (the E-step), the expected
// squared residual is E[r^2] = E_k / s^2 with
//   E_k = (m_{k+1} - phi m_k)^2 + P_k+1,k+1 - 2 phi P_k,k+1 + phi^2 P_kk,
// and this factor's residual is sqrt(w E_k) / s (autodiff; w = 1 unless it
// stands for w transitions of a subsample). Together with
// GmLogDetFactor and the parameter priors, its cost is the negative expected
// complete-data log likelihood of (beta, sigma): the function an EM step
// maximises. Maximising the joint (states, sigma) likelihood instead lets
// sigma collapse (smoothed states are smoother than the truth).
// BLOCKS: log_beta [1], log_sigma [1].
class ExpectedGmFactor {
 public:
  // weight: the number of transitions this one stands for (the smoother
  // evaluates the E-step on a subsample of long windows).
  ExpectedGmFactor(double m0, double m1, double p00, double p01, double p11, double dt_s,
                   double weight = 1.0)
      : m0_(m0), m1_(m1), p00_(p00), p01_(p01), p11_(p11), dt_(dt_s), w_(weight) {}
  template <typename T>
  bool operator()(const T* log_beta, const T* log_sigma, T* residual) const {
    using std::exp;
    using std::expm1;
    using std::sqrt;
    const T beta_dt = exp(log_beta[0]) * T(dt_);
    const T phi = exp(-beta_dt);
    const T one_minus = -expm1(T(-2.0) * beta_dt);
    const T d = T(m1_) - phi * T(m0_);
    const T e = d * d + T(p11_) - T(2.0) * phi * T(p01_) + phi * phi * T(p00_);
    if (!(e > T(0.0))) return false;
    residual[0] = sqrt(T(w_) * e / one_minus) / exp(log_sigma[0]);
    return true;
  }

 private:
  double m0_, m1_, p00_, p01_, p11_, dt_, w_;
};

}  // namespace bridgenav::factors

#endif  // BRIDGENAV_FACTORS_GM_BIAS_FACTOR_H_
