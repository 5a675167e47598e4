#include "sim/gauss_markov.h"

#include <cmath>

#include <glog/logging.h>

#include "core/noise_discretization.h"

namespace bridgenav::sim {

GaussMarkovStep DiscretiseGaussMarkov(double sigma, double tc_s, double dt_s) {
  CHECK_GE(sigma, 0.0) << "1GMP sigma must be >= 0";
  CHECK_GT(tc_s, 0.0) << "1GMP correlation time must be > 0";
  CHECK_GE(dt_s, 0.0) << "1GMP step must be >= 0";
  const GaussMarkovDiscrete d = DiscretizeGaussMarkov(sigma, 1.0 / tc_s, dt_s);
  GaussMarkovStep s;
  s.phi = d.phi;
  s.w_std = std::sqrt(d.qd);
  return s;
}

GaussMarkovProcess::GaussMarkovProcess(double sigma, double tc_s)
    : sigma_(sigma), tc_s_(tc_s) {
  CHECK_GE(sigma, 0.0);
  CHECK_GT(tc_s, 0.0);
}

void GaussMarkovProcess::Reset(std::mt19937_64* rng) {
  normal_.reset();
  value_ = sigma_ > 0.0 ? sigma_ * normal_(*rng) : 0.0;
}

double GaussMarkovProcess::Step(double dt_s, std::mt19937_64* rng) {
  if (sigma_ == 0.0) return value_ = 0.0;
  if (dt_s != cached_dt_s_) {
    cached_step_ = DiscretiseGaussMarkov(sigma_, tc_s_, dt_s);
    cached_dt_s_ = dt_s;
  }
  value_ = cached_step_.phi * value_ + cached_step_.w_std * normal_(*rng);
  return value_;
}

}  // namespace bridgenav::sim
