#include "factors/gm_bias_factor.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace bridgenav::factors {

bool GmBiasFactor::Evaluate(double const* const* p, double* r, double** J) const {
  const double b0 = p[0][axis_];
  const double b1 = p[1][axis_];
  const double beta = std::exp(p[2][0]);
  const double sigma = std::exp(p[3][0]);
  const double phi = std::exp(-beta * dt_);
  const double one_minus = -std::expm1(-2.0 * beta * dt_);  // 1 - phi^2, accurately
  if (!(one_minus > 0.0) || !std::isfinite(sigma)) return false;
  const double s = sigma * std::sqrt(one_minus);
  r[0] = (b1 - phi * b0) / s;
  if (J == nullptr) return true;
  if (J[0] != nullptr) {
    std::fill(J[0], J[0] + 3, 0.0);
    J[0][axis_] = -phi / s;
  }
  if (J[1] != nullptr) {
    std::fill(J[1], J[1] + 3, 0.0);
    J[1][axis_] = 1.0 / s;
  }
  if (J[2] != nullptr) {
    const double dr_dphi = -b0 / s + r[0] * phi / one_minus;
    J[2][0] = dr_dphi * (-beta * dt_ * phi);
  }
  if (J[3] != nullptr) J[3][0] = -r[0];
  return true;
}

GmLogDetFactor::GmLogDetFactor(std::vector<double> dt_s, double log_beta_min,
                               double log_sigma_min)
    : dt_(std::move(dt_s)) {
  // The smallest value of the sum over the bounded region (it grows with both
  // parameters), with a margin of 1 per term.
  const double beta_min = std::exp(log_beta_min);
  double lowest = 0.0;
  for (double dt : dt_) {
    lowest += 2.0 * log_sigma_min + std::log(-std::expm1(-2.0 * beta_min * dt));
  }
  c_ = -lowest + static_cast<double>(dt_.size());
}

bool GmLogDetFactor::Evaluate(double const* const* p, double* r, double** J) const {
  const double log_sigma = p[1][0];
  const double beta = std::exp(p[0][0]);
  double u = c_;
  double du_dlb = 0.0;
  for (double dt : dt_) {
    const double one_minus = -std::expm1(-2.0 * beta * dt);
    if (!(one_minus > 0.0)) return false;
    u += 2.0 * log_sigma + std::log(one_minus);
    du_dlb += 2.0 * beta * dt * (1.0 - one_minus) / one_minus;
  }
  if (!(u > 0.0)) return false;  // outside the bounds C was made for
  r[0] = std::sqrt(u);
  if (J == nullptr) return true;
  const double n = static_cast<double>(dt_.size());
  if (J[0] != nullptr) J[0][0] = du_dlb / (2.0 * r[0]);
  if (J[1] != nullptr) J[1][0] = 2.0 * n / (2.0 * r[0]);
  return true;
}

}  // namespace bridgenav::factors
