// First-order Gauss-Markov process (1GMP), the bias and GNSS error model of
// the simulator. Continuous model (eq. 22 of the paper):
//   d b / dt = -beta b + w,  beta = 1 / Tc,  stationary variance sigma^2.
// Exact discretisation over any step dt (Maybeck 1979, sec. 4.9; Gelb 1974,
// table 4.3-1):
//   b_{k+1} = phi b_k + w_k,  phi = exp(-dt / Tc),
//   var(w_k) = sigma^2 (1 - phi^2),
// started from the stationary distribution b_0 ~ N(0, sigma^2). This is the
// one place where the simulator draws a coloured noise; the discretisation
// itself is core/noise_discretization.h.
#ifndef BRIDGENAV_SIM_GAUSS_MARKOV_H_
#define BRIDGENAV_SIM_GAUSS_MARKOV_H_

#include <random>

#include "sim/random.h"

namespace bridgenav::sim {

// Transition factor phi and driving-noise standard deviation of one step.
struct GaussMarkovStep {
  double phi = 1.0;
  double w_std = 0.0;
};
// sigma >= 0 [unit], tc_s > 0 [s], dt_s >= 0 [s].
GaussMarkovStep DiscretiseGaussMarkov(double sigma, double tc_s, double dt_s);

class GaussMarkovProcess {
 public:
  // sigma = 0 gives the zero process; tc_s must be > 0.
  GaussMarkovProcess(double sigma, double tc_s);
  // Draws the stationary initial value.
  void Reset(std::mt19937_64* rng);
  // Advances by dt_s and returns the new value.
  double Step(double dt_s, std::mt19937_64* rng);
  double value() const { return value_; }
  double sigma() const { return sigma_; }
  double tc_s() const { return tc_s_; }

 private:
  double sigma_;
  double tc_s_;
  double value_ = 0.0;
  // Cache of the last step (IMU data are nearly always regularly sampled).
  double cached_dt_s_ = -1.0;
  GaussMarkovStep cached_step_;
  Normal normal_;
};

}  // namespace bridgenav::sim

#endif  // BRIDGENAV_SIM_GAUSS_MARKOV_H_
