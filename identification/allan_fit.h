// Noise terms from an Allan variance curve: weighted non-negative least
// squares fit of the IEEE 952 model, the classic slope-line readings, and
// conversions to the physical units of datasheets.
//
// AVAR model of a rate sensor (IEEE Std 952-1997, Annex C, Table C.2;
// El-Sheimy, Hou & Niu 2008, IEEE TIM 57(1), Table 1), tau = averaging time:
//   quantisation         3 Q^2 / tau^2              Q [u s]
//   white (ARW / VRW)    N^2 / tau                  N [u sqrt(s)] = u/sqrt(Hz)
//   bias instability     (2 ln 2 / pi) B^2          B [u] (flat asymptote)
//   rate random walk     K^2 tau / 3                K [u / sqrt(s)]
//   1GMP (sigma, Tc)     (sigma^2 Tc^2 / tau^2) (2 tau/Tc - 3 + 4 e^{-tau/Tc}
//                         - e^{-2 tau/Tc})          sigma [u], Tc [s]
// where u is the unit of the rate series (rad/s for gyros, m/s^2 for
// accelerometers when the curve was computed in SI). The 1GMP line is the
// exact AVAR of a process with autocovariance sigma^2 exp(-|t|/Tc):
// AVAR = Var(ybar) - Cov(ybar_1, ybar_2) with Var(ybar) = 2 sigma^2 (tau Tc -
// Tc^2 (1 - e^{-tau/Tc})) / tau^2 (IEEE 952 eq. C.25 in sigma^2 = q_c Tc / 2
// form); its limits are the random walk line 2 sigma^2 tau / (3 Tc) for tau
// << Tc and the white line 2 sigma^2 Tc / tau for tau >> Tc.
#ifndef BRIDGENAV_IDENTIFICATION_ALLAN_FIT_H_
#define BRIDGENAV_IDENTIFICATION_ALLAN_FIT_H_

#include <string>
#include <vector>

#include "core/noise_model.h"
#include "core/status.h"
#include "identification/allan.h"

namespace bridgenav::identification {

// Exact AVAR of a first-order Gauss-Markov process (see header comment).
double GaussMarkovAvar(double sigma, double tc_s, double tau_s);

struct AllanFitOptions {
  bool fit_quantization = true;
  bool fit_white = true;
  bool fit_bias_instability = true;
  bool fit_rate_random_walk = true;
  bool fit_gauss_markov = false;
  // Profile range of Tc; <= 0 selects [3 tau_min, 10 tau_max] of the curve
  // (a 1GMP with Tc below the shortest tau is indistinguishable from white
  // noise, 2 sigma^2 Tc / tau, and would trade places with N).
  double gm_tc_min_s = 0.0;
  double gm_tc_max_s = 0.0;
  int gm_grid_points = 48;  // log-spaced, then golden-section refinement
  // Points with fewer clusters K = N/m are ignored (too few degrees of
  // freedom for a Gaussian residual).
  double min_clusters = 4.0;
  // Weights 1/var(AVAR_i), var = model_i^2 * 2 / edf_i; re-weighted with the
  // model (not the noisy estimate, which would bias the fit low) this many
  // times.
  int reweight_iterations = 3;
  AllanEdfModel edf_model = AllanEdfModel::kIeee952;
  // Issue 8 (robust fit; DefaultAllanFit of the pipeline turns all three on):
  // * decorrelate_dense: the chi-square of each point is multiplied by
  //   min(1, its spacing in octaves), (log2 tau_{i+1} - log2 tau_{i-1}) / 2:
  //   points closer than an octave share most of their second differences,
  //   so a dense curve counts as about as many independent points as an
  //   octave curve. Used for the weights of the term selection and for the
  //   reported uncertainties (which are otherwise too small by
  //   ~sqrt(points per octave)).
  // * select_terms: forward selection by significance. The model starts
  //   from the white term (and the 1GMP when fit_gauss_markov); each other
  //   enabled term (Q, B, K) enters only if it lowers the chi-square by more
  //   than select_chi2 and its coefficient is more than select_z standard
  //   errors from zero; afterwards any term with a coefficient below
  //   select_z standard errors leaves again.
  // * Physical constraint with the 1GMP: its Tc is limited to tau_max / 2
  //   of the usable curve (the hump of its ADEV is at 1.89 Tc and must be
  //   inside the curve to be seen), and B, which describes the same flat
  //   region, is not fitted beside it unless significant.
  bool decorrelate_dense = false;
  bool select_terms = false;
  double select_chi2 = 10.83;  // chi-square(1) at 0.999
  double select_z = 2.0;
  Status Validate() const;
};

// Fitted terms in the unit u of the series the curve was computed from.
// *_sigma are 1-sigma uncertainties from the weighted normal equations
// (points taken as independent, so optimistic on dense curves); a term that
// was disabled or that the NNLS put at its bound 0 has value and sigma 0.
struct AllanNoiseTerms {
  double quantization = 0.0, quantization_sigma = 0.0;           // Q [u s]
  double white = 0.0, white_sigma = 0.0;                         // N [u sqrt(s)]
  double bias_instability = 0.0, bias_instability_sigma = 0.0;   // B [u]
  double rate_random_walk = 0.0, rate_random_walk_sigma = 0.0;   // K [u/sqrt(s)]
  double gm_sigma = 0.0, gm_sigma_sigma = 0.0;                   // [u]
  double gm_tc_s = 0.0, gm_tc_sigma_s = 0.0;                     // [s]
  double chi2 = 0.0;   // weighted residual sum of squares at the optimum
  int points_used = 0;
};

// Model AVAR of the fitted terms at tau.
double AllanModelAvar(const AllanNoiseTerms& terms, double tau_s);

// AVAR at tau of the terms of a noise-model axis that the filters use
// (core/noise_model.h): white N^2 / tau plus the 1GMP (GaussMarkovAvar). The
// informative terms are left out, as the filters leave them out.
double NoiseModelAvar(const AxisNoiseModel& axis, double tau_s);

// Weighted NNLS fit of the enabled terms to `curve` (profile search over Tc
// when fit_gauss_markov). Errors: too few usable points, bad options.
StatusOr<AllanNoiseTerms> FitAllanNoiseTerms(
    const std::vector<AllanPoint>& curve,
    const AllanFitOptions& options = AllanFitOptions());

// Slope-line readings as in the MATLAB "Inertial sensor noise analysis using
// Allan variance" example: local log-log slopes between consecutive points;
// the point whose slope is closest to -1/2 gives N = ADEV sqrt(tau) (the
// -1/2 line at tau = 1 s), slope 0 gives B = ADEV / sqrt(2 ln 2 / pi), slope
// +1/2 gives K = ADEV sqrt(3 / tau) (the +1/2 line at tau = 3 s). The 1GMP
// reading of IEEE 952 Fig. C.5: Tc = tau_max / 1.89, sigma = ADEV_max / 0.618
// at the ADEV maximum (meaningful only when a hump is present).
struct AllanSlopeReadings {
  double white = 0.0, white_tau_s = 0.0;
  double bias_instability = 0.0, bias_instability_tau_s = 0.0;
  double rate_random_walk = 0.0, rate_random_walk_tau_s = 0.0;
  double adev_max = 0.0, adev_max_tau_s = 0.0;
  double gm_tc_s = 0.0, gm_sigma = 0.0;
};
StatusOr<AllanSlopeReadings> ReadAllanSlopes(
    const std::vector<AllanPoint>& curve);

// Datasheet units. Gyro terms from a curve in rad/s.
struct GyroNoiseTermsPhysical {
  double quantization_deg = 0.0;                  // Q
  double arw_deg_per_sqrt_h = 0.0;                // N
  double bias_instability_deg_per_h = 0.0;        // B
  double rrw_deg_per_h_per_sqrt_h = 0.0;          // K
  double gm_sigma_deg_per_h = 0.0;
  double gm_tc_s = 0.0;
};
GyroNoiseTermsPhysical GyroTermsToPhysical(const AllanNoiseTerms& t);

// Accelerometer terms from a curve in m/s^2.
struct AccelNoiseTermsPhysical {
  double quantization_m_per_s = 0.0;              // Q
  double vrw_m_per_s_per_sqrt_h = 0.0;            // N
  double bias_instability_ug = 0.0;               // B [micro-g]
  double rrw_m_per_s_per_h_per_sqrt_h = 0.0;      // K
  double gm_sigma_ug = 0.0;
  double gm_tc_s = 0.0;
};
AccelNoiseTermsPhysical AccelTermsToPhysical(const AllanNoiseTerms& t);

}  // namespace bridgenav::identification

#endif  // BRIDGENAV_IDENTIFICATION_ALLAN_FIT_H_
