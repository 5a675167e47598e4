// Two coloured components (issue 8): "white + 1GMP + 1GMP" by exact
// maximum likelihood of block means, and the choice between one and two
// components per axis by BIC.
//
// Model (one axis, rate 1/dt): y_k = mu + x1_k + x2_k + v_k with x1, x2
// independent sampled 1GMPs (phi_i = exp(-beta_i dt), variances s_i^2) and v
// white (sigma_v^2). Block means z_j of m samples are then ARMA(2,2); their
// exact likelihood is evaluated in O(n) by a Kalman filter whose state is
// the value of each 1GMP at the last sample of a block. Over one block of m
// samples that follows state x (one component, q = s^2 (1 - phi^2) the
// driving-noise variance at dt, S_j = sum_{l<j} phi^l):
//   block mean  z = c x + u,          c = (1/m) sum_{k=1}^m phi^k,
//   next state  x' = phi^m x + w,     Var w = s^2 (1 - phi^{2m}),
//   Var u = (q / m^2) sum_{j=1}^m S_j^2,
//   Cov(w, u) = (q / m) sum_{j=1}^m phi^{j-1} S_j,
// (sums of the driving noises over the block), so the filter has
// correlated process and measurement noise; the white part adds
// sigma_v^2 / m to Var u. With one component the same filter is the
// ARMA(1,1) likelihood of gm_white_ml.h (tested to rounding).
//
// Fit: the overall scale is concentrated out; log beta_1, log beta_2,
// log(s_2^2 / s_1^2) and log(sigma_v^2 / s_1^2) by Nelder-Mead from three
// starts spread around the one-component beta. Component 1 is the slower
// one (beta_1 < beta_2).
//
// Selection: BIC = -2 l + k ln n (n blocks; k = 3 for white + 1GMP, 5 for
// white + 2 x 1GMP), both likelihoods of the same block means; two
// components when BIC_2 < BIC_1. The likelihood-ratio statistic
// 2 (l_2 - l_1) is reported beside it (no chi-square p-value: under one
// component the second beta is not identified, so the classical reference
// distribution does not hold).
#ifndef BRIDGENAV_IDENTIFICATION_GM2_WHITE_ML_H_
#define BRIDGENAV_IDENTIFICATION_GM2_WHITE_ML_H_

#include <cstdint>
#include <vector>

#include "core/status.h"

namespace bridgenav::identification {

struct GmComponent {
  double sigma2 = 0.0;  // steady-state variance [u^2]
  double beta_per_s = 0.0;
};

// Exact Gaussian log-likelihood of zero-mean block means z (m samples per
// block at dt) of the sum of `components` (1 or 2) independent 1GMPs plus
// white noise of per-sample variance sigma_v2. -inf for invalid parameters.
double GmSumWhiteBlockLogLikelihood(const std::vector<double>& z,
                                    const std::vector<GmComponent>& components,
                                    double sigma_v2, double dt_s, int64_t m);

struct TwoGmWhiteMlOptions {
  int64_t target_blocks = 4000;  // m = max(1, N / target_blocks)
  int64_t min_blocks = 200;
  int max_evaluations = 1500;    // per Nelder-Mead start
  Status Validate() const;
};

struct TwoGmWhiteMlResult {
  GmComponent slow, fast;        // slow.beta < fast.beta
  double sigma_v = 0.0;          // white std per sample (block ML) [u]
  double log_likelihood_two = 0.0;
  double log_likelihood_one = 0.0;  // white + one 1GMP, same block means
  GmComponent one;                  // that one-component fit
  double lr_statistic = 0.0;        // 2 (l_two - l_one)
  double bic_one = 0.0, bic_two = 0.0;
  bool two_selected = false;        // bic_two < bic_one
  int64_t block_size = 0, n_blocks = 0;
  double block_dt_s = 0.0;
  // Standard errors of ln beta and ln sigma of each component of the
  // two-component fit (Wald, from the observed information: the numerical
  // Hessian of the exact block log-likelihood in (ln beta_slow, ln beta_fast,
  // ln s_slow^2, ln s_fast^2, ln sigma_v^2) at the optimum, inverted; a
  // white variance at its lower bound, where the block means do not see it,
  // is held fixed). 0 when the two-component fit did not improve on one
  // component or that Hessian is not negative definite (has_intervals
  // false). 95% interval of beta: beta exp(+-1.96 se). Coverage measured in
  // gm2_white_ml_stat_test.cc: the fast beta and both sigmas near nominal,
  // the slow beta's interval too narrow where the components trade variance.
  bool has_intervals = false;
  double se_log_beta_slow = 0.0, se_log_beta_fast = 0.0;
  double se_log_sigma_slow = 0.0, se_log_sigma_fast = 0.0;
};

// Fits one and two components to `y` at dt_s (demeaned first) and selects.
// `beta_hint` (> 0: e.g. the gm_white_ml beta) centres the starts; <= 0
// uses the one-component fit's. Errors: dt_s <= 0, non-finite samples,
// fewer than min_blocks blocks.
StatusOr<TwoGmWhiteMlResult> FitTwoGaussMarkovWhiteMl(
    const std::vector<double>& y, double dt_s,
    const TwoGmWhiteMlOptions& options = TwoGmWhiteMlOptions(), double beta_hint = 0.0);

}  // namespace bridgenav::identification

#endif  // BRIDGENAV_IDENTIFICATION_GM2_WHITE_ML_H_
