// Discretisation of the continuous stochastic sensor-error models, written
// once for the simulator, the identification and the estimators.
//
// First-order Gauss-Markov process (1GMP, eq. 22 of the paper):
//   d b / dt = -beta b + w,  beta = 1 / Tc,  stationary variance sigma^2.
// Exact discretisation over a step dt (Maybeck 1979, sec. 4.9; Gelb 1974,
// table 4.3-1; eq. 12 of the paper solved for the driving noise):
//   b_{k+1} = phi b_k + w_k,  phi = exp(-beta dt),
//   Qd = var(w_k) = sigma^2 (1 - phi^2) = -sigma^2 expm1(-2 beta dt).
// beta = 0 with sigma > 0 has no stationary variance; use the random walk
// below instead (a 1GMP with beta -> 0 and sigma^2 2 beta -> q).
//
// White noise of two-sided PSD density^2 (density in unit/sqrt(Hz), e.g. the
// angle random walk in rad/s/sqrt(Hz) = rad/sqrt(s)):
//   - integrated over dt (an IMU increment): variance density^2 dt;
//   - averaged over dt (a rate sample at 1/dt Hz): variance density^2 / dt.
// Random walk with density q (unit/s/sqrt(Hz)): variance q^2 dt per step.
#ifndef BRIDGENAV_CORE_NOISE_DISCRETIZATION_H_
#define BRIDGENAV_CORE_NOISE_DISCRETIZATION_H_

#include <cmath>

namespace bridgenav {

struct GaussMarkovDiscrete {
  double phi = 1.0;  // transition factor exp(-beta dt)
  double qd = 0.0;   // driving-noise variance sigma^2 (1 - phi^2) [unit^2]
};

// sigma >= 0 [unit], beta_per_s >= 0 [1/s], dt_s >= 0 [s]. beta = 0 gives
// phi = 1, qd = 0 (a constant).
inline GaussMarkovDiscrete DiscretizeGaussMarkov(double sigma, double beta_per_s,
                                                 double dt_s) {
  GaussMarkovDiscrete d;
  d.phi = std::exp(-beta_per_s * dt_s);
  // 1 - phi^2 = -expm1(-2 beta dt), accurate for dt << Tc.
  d.qd = sigma * sigma * -std::expm1(-2.0 * beta_per_s * dt_s);
  return d;
}

// Variance of white noise integrated over dt (an increment) [unit^2 s^2].
inline double WhiteNoiseIncrementVariance(double density, double dt_s) {
  return density * density * dt_s;
}

// Variance of white noise averaged over dt (one rate sample) [unit^2].
inline double WhiteNoiseSampleVariance(double density, double dt_s) {
  return density * density / dt_s;
}

// Variance of one step of a random walk of density q [unit^2].
inline double RandomWalkStepVariance(double q_density, double dt_s) {
  return q_density * q_density * dt_s;
}

}  // namespace bridgenav

#endif  // BRIDGENAV_CORE_NOISE_DISCRETIZATION_H_
