// Statistically sound estimator of a first-order Gauss-Markov process (1GMP)
// buried in white noise: exact Gaussian maximum likelihood of the ARMA(1,1)
// followed by block means.
//
// Model (one sensor axis, uniform rate 1/dt): y_k = mu + x_k + v_k, with x a
// sampled 1GMP, x_k = phi0 x_{k-1} + w_k, phi0 = exp(-beta dt), stationary
// variance sigma^2 (paper eqs. 11-12), and v white with variance sigma_v^2.
// Why not AR(1) on y (the paper's recipe): the white noise pulls the lag-1
// correlation of y far below phi0 (on the reference signal beta comes out
// 28 1/s instead of 0.2 1/s), and wavelet denoising adds correlation of its
// own. Averaging alone does not help either: the white part of block means
// shrinks only as 1/m. Modelling the white noise removes the bias.
//
// Block means z_j of m consecutive samples are EXACTLY an ARMA(1,1):
//   gamma_z(0) = sigma^2 V_m / m^2 + sigma_v^2 / m,
//   V_m = m + 2 sum_{d=1}^{m-1} (m - d) phi0^d,
//   gamma_z(h) = sigma^2 phi0 S_m^2 Phi^{h-1} / m^2 (h >= 1),
//   S_m = (1 - phi0^m) / (1 - phi0), Phi = phi0^m,
// (sums of the AR(1) autocovariance sigma^2 phi0^|i-k| over two blocks), so
// gamma(h) = Phi gamma(h-1) for h >= 2 (Brockwell & Davis 1991, sec. 3.3).
// Its exact likelihood is evaluated in O(n) by the innovations algorithm
// (Brockwell & Davis 1991, sec. 5.2 and eq. 5.2.7 for ARMA(1,1)). The scale
// sigma^2 is concentrated out analytically, the ratio sigma_v^2 / sigma^2
// maximised by golden section, and the pole profiled on a dense grid in
// log(beta) with golden-section refinement: generic optimisers stop early
// near the unit circle, where the profile is flat in Phi but not in log beta.
//
// Block size: m = N / target_blocks (>= 1); if the first fit gives
// beta m dt > max_pole_step, the fit is repeated with m chosen so that
// beta m dt = pole_step (bounded by max_blocks), because a block longer than
// the correlation time averages away what identifies beta.
//
// The white-noise level is reported twice: from the block-mean likelihood
// (consistent, imprecise: the white part of a block mean is only
// sigma_v^2 / m) and from the full-rate first differences,
// E[(y_{k+1} - y_k)^2] / 2 = sigma_v^2 + sigma^2 (1 - phi0) (precise; it
// assumes nothing faster than the white noise and the 1GMP is present).
//
// Full rate (issue 8). The exact likelihood of the full-rate series is
// evaluated in O(N) by a scalar Kalman filter (GmWhiteFullRateLogLikelihood:
// state x, stationary start, switch to the steady-state gain once the
// Riccati recursion has converged to rounding). With `full_rate` (opt-in,
// see the option) the block
// estimate is polished on it: Newton steps in (log beta, log sigma_v^2 /
// sigma^2) with sigma^2 concentrated out, accepted only if they raise the
// full-rate likelihood (so the result is never below the block estimate in
// full-rate likelihood). The white density of the result is then the
// full-rate ML value, its standard error from the full-rate curvature.
//
// Restricted likelihood (issue 8, `restricted`, default on). With the mean
// subtracted the likelihood treats the record's own mean as known and beta
// comes out too large by O(4 / (beta T)) (+25-40% at 12-24 correlation
// times). The restricted likelihood of the contrasts (Harville 1974),
//   l_R = l(theta; y) with mu at its GLS value - 1/2 log(1' Sigma^-1 1),
// integrates the mean out; both recursions (block innovations and the
// full-rate Kalman filter) also run on the all-ones series to get
// 1' Sigma^-1 1 and 1' Sigma^-1 y in the same O(N) pass.
//
// Uncertainties (issue 8). beta and sigma get 95% profile-likelihood
// intervals {theta : 2 (l_max - l_p(theta)) <= 3.8415} of the block-mean
// likelihood (the profile of log beta is skewed with 12-24 correlation
// times: the curvature alone understates the upper side); the white density
// a Wald interval in log (its profile is quadratic to O(N^-1/2)). Record
// length: `correlation_times` = beta T, and the asymptotic Cramer-Rao bound
// of sd(beta)/beta at the estimate, with the white noise (Whittle Fisher
// information of the exact discrete spectrum, GmWhiteAsymptoticInformation)
// and without it, sqrt(2 / (beta T)).
#ifndef BRIDGENAV_IDENTIFICATION_GM_WHITE_ML_H_
#define BRIDGENAV_IDENTIFICATION_GM_WHITE_ML_H_

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/status.h"

namespace bridgenav::identification {

struct GmWhiteMlOptions {
  int64_t target_blocks = 4000;   // first pass: m = max(1, N / target_blocks)
  int64_t min_blocks = 200;       // refuse records shorter than this
  int64_t max_blocks = 50000;     // cap of the refined pass (speed)
  double max_pole_step = 0.2;     // refine when beta m dt exceeds this
  double pole_step = 0.05;        // target beta m dt of the refined pass
  // log-beta profile range; <= 0: [0.2 / T, 5 / (m dt)] with T = N dt.
  double beta_min_per_s = 0.0;
  double beta_max_per_s = 0.0;
  int grid_points = 48;
  bool demean = true;  // remove the turn-on bias (mu) before blocking
  // Polish on the exact full-rate likelihood. Off by default: on the
  // issue-8 Monte Carlo it changes nothing (block means of m = N/4000 keep
  // the information about beta), and on a record with quantisation (not
  // white at full rate) it biased 2 sigma^2 beta by -18% (docs/
  // identification.md, section 9, issue 8).
  bool full_rate = false;
  // Restricted (REML) likelihood: the mean (turn-on bias) is integrated out
  // instead of subtracted, which removes most of the small-sample bias of
  // beta with few correlation times (header comment).
  bool restricted = true;
  bool intervals = true;   // 95% profile-likelihood intervals of beta, sigma
  Status Validate() const;
};

// A two-sided interval; `*_at_bound` = the profile did not fall below the
// threshold inside the search range, so that end is the range's (a bound,
// not an estimate).
struct LikelihoodInterval {
  double lo = 0.0, hi = 0.0;
  bool lo_at_bound = false, hi_at_bound = false;
};

struct GmWhiteMlResult {
  double beta_per_s = 0.0;     // 1 / Tc
  double tc_s = 0.0;
  double sigma = 0.0;          // steady-state std of the 1GMP [u]
  double sigma_w = 0.0;        // driving-noise std at dt: sigma sqrt(1 - phi0^2)
                               // (DiscretizeGaussMarkov, core/noise_discretization.h)
  double sigma_v = 0.0;        // white std per sample, full-rate estimate [u]
  double white_density = 0.0;  // sigma_v sqrt(dt) [u / sqrt(Hz)]
  double sigma_v_block_ml = 0.0;  // white std per sample from the block ML
  // 1-sigma standard errors from the observed information (numerical
  // Hessian of the exact log-likelihood in log beta, log sigma^2,
  // log sigma_v^2).
  double beta_se = 0.0;
  double sigma_se = 0.0;
  double sigma_v_block_ml_se = 0.0;
  int64_t block_size = 0;
  int64_t n_blocks = 0;
  double block_dt_s = 0.0;
  double pole = 0.0;              // Phi = exp(-beta m dt)
  double log_likelihood = 0.0;    // of the block means
  bool beta_at_range_edge = false;  // maximum on the profile boundary
  double mean = 0.0;              // removed mean (turn-on bias) [u]
  // Issue 8. 95% intervals (header comment). Zero when not computed.
  LikelihoodInterval beta_ci95;           // [1/s]
  LikelihoodInterval sigma_ci95;          // [u]
  LikelihoodInterval white_density_ci95;  // [u / sqrt(Hz)]
  double white_density_se = 0.0;
  // sd of log(beta) for a log-normal prior: (ln hi - ln lo) / (2 * 1.95996)
  // of beta_ci95 (falls back to beta_se / beta without intervals).
  double log_beta_sd = 0.0;
  // The 1GMP's driving-noise PSD q = 2 beta sigma^2 [u^2 / s] (the filters'
  // Q) and how well the record fixed it, from the observed information
  // above: sd of ln q = sqrt(V11 + V22 + 2 V12) in (ln beta, ln sigma^2),
  // its 95% Wald interval in log, and the correlation of ln beta and
  // ln sigma. The errors of beta and sigma are strongly anti-correlated
  // (a record of 15-30 correlation times tells q far better than beta:
  // docs/identification.md, section 9). Zero when not computed.
  double gm_psd = 0.0;
  double log_psd_sd = 0.0;
  LikelihoodInterval psd_ci95;
  double log_beta_log_sigma_corr = 0.0;
  double correlation_times = 0.0;  // beta T, T = N dt
  double beta_crb_rel = 0.0;       // asymptotic CRB of sd(beta)/beta, with white noise
  double beta_crb_rel_noise_free = 0.0;  // sqrt(2 / (beta T))
  bool full_rate_polished = false;  // the full-rate polish moved the estimate
  double log_likelihood_full_rate = 0.0;  // at the result (0 without full_rate)
};

// Fits the model to one axis `y` sampled at dt_s. Errors: dt_s <= 0,
// non-finite samples, fewer than min_blocks blocks, bad options.
StatusOr<GmWhiteMlResult> FitGaussMarkovWhiteMl(
    const std::vector<double>& y, double dt_s,
    const GmWhiteMlOptions& options = GmWhiteMlOptions());

// Autocovariances of block means of m samples of 1GMP(sigma2, beta) + white
// (sigma_v2) at dt (header comment): gamma(0), gamma(1) and the pole Phi.
struct BlockMeanAutocovariance {
  double gamma0 = 0.0;
  double gamma1 = 0.0;
  double pole = 0.0;
};
BlockMeanAutocovariance GmWhiteBlockMeanAutocovariance(double sigma2,
                                                       double beta_per_s,
                                                       double sigma_v2,
                                                       double dt_s, int64_t m);

// Exact Gaussian log-likelihood of the zero-mean full-rate series y = x + v
// (x a stationary 1GMP of variance sigma2 and rate beta at dt, v white of
// variance sigma_v2) by the scalar Kalman filter, O(N). -inf for
// non-positive or non-finite parameters.
double GmWhiteFullRateLogLikelihood(const std::vector<double>& y, double sigma2,
                                    double beta_per_s, double sigma_v2, double dt_s);

// Restricted (REML) log-likelihood of block means z of m samples (the mean
// of z unknown and integrated out):
//   -1/2 [(n-1) log 2pi + log det G + log(1' G^-1 1) + z' P z],
//   P = G^-1 - G^-1 1 (1' G^-1 1)^-1 1' G^-1,
// G the ARMA(1,1) covariance of GmWhiteBlockMeanAutocovariance; O(n).
double GmWhiteBlockRestrictedLogLikelihood(const std::vector<double>& z, double sigma2,
                                           double beta_per_s, double sigma_v2, double dt_s,
                                           int64_t m);

// Asymptotic (Whittle) Fisher information of N full-rate samples in
// (log beta, log sigma^2, log sigma_v^2):
//   I_jk = N / (2 pi) int_0^pi d_j log S(w) d_k log S(w) dw,
//   S(w) = sigma^2 (1 - phi0^2) / |1 - phi0 e^{-iw}|^2 + sigma_v^2,
// the exact spectrum of the sampled model; sigma_v2 = 0 gives the 2 x 2
// noise-free block (the third row and column are then zero).
Eigen::Matrix3d GmWhiteAsymptoticInformation(double sigma2, double beta_per_s,
                                             double sigma_v2, double dt_s, int64_t n);

// Exact Gaussian log-likelihood of a zero-mean ARMA(1,1) series z with
// autocovariances gamma0, gamma1 and gamma(h) = pole gamma(h-1), h >= 2.
// Returns -inf for an inadmissible (non positive-definite) set.
double Arma11ExactLogLikelihood(const std::vector<double>& z, double gamma0,
                                double gamma1, double pole);

}  // namespace bridgenav::identification

#endif  // BRIDGENAV_IDENTIFICATION_GM_WHITE_ML_H_
