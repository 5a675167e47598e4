#include "identification/gm_white_ml.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include <Eigen/Dense>

#include "core/noise_discretization.h"
#include "core/noise_model.h"
#include "core/units.h"
#include "identification/golden_section.h"
#include "identification/numerical_hessian.h"

namespace bridgenav::identification {
namespace {

constexpr double kNoLikelihood = -std::numeric_limits<double>::infinity();
// Bounds of log(sigma_v^2 / sigma^2): white noise from 1e-13 to 1e13 times
// the 1GMP variance.
constexpr double kLogRatioMin = -30.0;
constexpr double kLogRatioMax = 30.0;

// Innovations of the ARMA(1,1) (Brockwell & Davis 1991, eq. 5.2.7 with the
// transformed process W_1 = z_1, W_t = z_t - Phi z_{t-1}): returns
// Q = sum e_j^2 / v_j and D = sum log v_j with v_j the innovation variances.
// With `restricted` the same linear recursion also runs on the all-ones
// series (innovations e1_j): Q1 = sum e1_j^2 / v_j = 1' R^-1 1 and
// C = sum e_j e1_j / v_j = 1' R^-1 z, for the restricted likelihood.
struct InnovationSums {
  bool ok = false;
  bool restricted = false;
  double q = 0.0;
  double d = 0.0;
  double q1 = 0.0;
  double c = 0.0;
};

InnovationSums Innovations(const std::vector<double>& z, double gamma0,
                           double gamma1, double pole, bool restricted = false) {
  InnovationSums s;
  // W_t = z_t - Phi z_{t-1} is MA(1): Gamma0 = sa2 (1 + theta^2),
  // Gamma1 = sa2 theta.
  const double g0 = gamma0 * (1.0 + pole * pole) - 2.0 * pole * gamma1;
  const double g1 = gamma1 - pole * gamma0;
  if (!(gamma0 > 0.0) || !(g0 > 0.0)) return s;
  const double rho = g1 / g0;
  if (std::fabs(rho) > 0.5) return s;  // not positive definite
  // Invertible root |theta| <= 1 of theta / (1 + theta^2) = rho, written
  // as 2 rho / (1 + sqrt(1 - 4 rho^2)) to avoid 0/0 at rho = 0.
  const double theta = 2.0 * rho / (1.0 + std::sqrt(1.0 - 4.0 * rho * rho));
  const double sa2 = g0 / (1.0 + theta * theta);
  const double th2 = theta * theta;
  double r = gamma0 / sa2;  // v_0 / sa2
  double zhat = 0.0, ohat = 0.0;
  double q = 0.0, d = 0.0, q1 = 0.0, c = 0.0;
  const double log_sa2 = std::log(sa2);
  const size_t n = z.size();
  size_t j = 0;
  for (; j < n; ++j) {
    const double e = z[j] - zhat;
    q += e * e / r;
    d += std::log(r);
    // Prediction of z_{j+1}: Phi z_j + theta_{j,1} e_j, theta_{j,1} = theta / r.
    zhat = pole * z[j] + theta / r * e;
    if (restricted) {
      const double e1 = 1.0 - ohat;
      q1 += e1 * e1 / r;
      c += e * e1 / r;
      ohat = pole + theta / r * e1;
    }
    const double r_next = 1.0 + th2 - th2 / r;
    if (std::fabs(r_next - 1.0) < 1e-15) {
      ++j;
      break;  // converged: r = 1 from here on
    }
    r = r_next;
  }
  if (restricted) {
    for (; j < n; ++j) {  // steady state r = 1
      const double e = z[j] - zhat;
      const double e1 = 1.0 - ohat;
      q += e * e;
      q1 += e1 * e1;
      c += e * e1;
      zhat = pole * z[j] + theta * e;
      ohat = pole + theta * e1;
    }
  } else {
    for (; j < n; ++j) {  // steady state r = 1
      const double e = z[j] - zhat;
      q += e * e;
      zhat = pole * z[j] + theta * e;
    }
  }
  s.ok = true;
  s.restricted = restricted;
  s.q = q / sa2;
  s.q1 = q1 / sa2;
  s.c = c / sa2;
  s.d = d + static_cast<double>(n) * log_sa2;
  return s;
}

// Log-likelihood of n observations from innovation sums at scale
// sigma^2 = e^log_s2. Restricted (REML, Harville 1974): the likelihood of
// the contrasts free of the unknown mean,
//   -1/2 [(n-1) log 2pi + (n-1) log s2 + D + log Q1 + (Q - C^2/Q1) / s2].
double LogLikFromSums(const InnovationSums& s, size_t n_obs, double log_s2) {
  if (!s.ok) return kNoLikelihood;
  const double n = static_cast<double>(n_obs);
  if (!s.restricted) {
    return -0.5 * (n * std::log(2.0 * kPi) + n * log_s2 + s.d + s.q / std::exp(log_s2));
  }
  if (!(s.q1 > 0.0)) return kNoLikelihood;
  const double qp = s.q - s.c * s.c / s.q1;
  return -0.5 * ((n - 1.0) * (std::log(2.0 * kPi) + log_s2) + s.d + std::log(s.q1) +
                 qp / std::exp(log_s2));
}

// Same with sigma^2 concentrated out; *sigma2 gets it.
double ConcentratedFromSums(const InnovationSums& s, size_t n_obs, double* sigma2) {
  if (!s.ok) return kNoLikelihood;
  const double n = static_cast<double>(n_obs);
  double dof = n, qp = s.q, extra = 0.0;
  if (s.restricted) {
    if (!(s.q1 > 0.0)) return kNoLikelihood;
    dof = n - 1.0;
    qp = s.q - s.c * s.c / s.q1;
    extra = std::log(s.q1);
  }
  if (!(qp > 0.0) || !(dof > 0.0)) return kNoLikelihood;
  const double s2 = qp / dof;
  if (sigma2 != nullptr) *sigma2 = s2;
  return -0.5 * (dof * std::log(2.0 * kPi) + dof * std::log(s2) + s.d + extra + dof);
}

// The likelihood machinery for one set of block means.
class BlockLikelihood {
 public:
  BlockLikelihood(std::vector<double> z, double dt, int64_t m, bool restricted)
      : z_(std::move(z)), dt_(dt), m_(m), restricted_(restricted) {}

  // Innovation sums at unit GMP variance, ratio = sigma_v^2 / sigma^2.
  InnovationSums Sums(double log_beta, double log_ratio) const {
    const BlockMeanAutocovariance g = GmWhiteBlockMeanAutocovariance(
        1.0, std::exp(log_beta), std::exp(log_ratio), dt_, m_);
    return Innovations(z_, g.gamma0, g.gamma1, g.pole, restricted_);
  }

  // Log-likelihood with sigma^2 concentrated out; *sigma2 gets its value.
  double Concentrated(double log_beta, double log_ratio,
                      double* sigma2 = nullptr) const {
    return ConcentratedFromSums(Sums(log_beta, log_ratio), z_.size(), sigma2);
  }

  // Full log-likelihood in (log beta, log sigma^2, log sigma_v^2).
  double Full(double log_beta, double log_s2, double log_v2) const {
    return LogLikFromSums(Sums(log_beta, log_v2 - log_s2), z_.size(), log_s2);
  }

  // Maximum over log_ratio, warm-started near `guess`.
  GoldenSectionResult ProfileRatio(double log_beta, double guess) const {
    auto f = [&](double lr) { return Concentrated(log_beta, lr); };
    const double lo = std::max(kLogRatioMin, guess - 3.0);
    const double hi = std::min(kLogRatioMax, guess + 3.0);
    GoldenSectionResult g = GoldenSectionMaximize(f, lo, hi, 1e-5);
    const bool at_edge = (g.x - lo < 1e-3 && lo > kLogRatioMin) ||
                         (hi - g.x < 1e-3 && hi < kLogRatioMax);
    if (at_edge) g = GoldenSectionMaximize(f, kLogRatioMin, kLogRatioMax, 1e-5);
    return g;
  }

  size_t size() const { return z_.size(); }

 private:
  std::vector<double> z_;
  double dt_;
  int64_t m_;
  bool restricted_;
};

struct PassResult {
  double log_beta = 0.0;
  double log_ratio = 0.0;
  double sigma2 = 0.0;
  double loglik = kNoLikelihood;
  bool at_edge = false;
};

PassResult ProfileFit(const BlockLikelihood& lik, double log_beta_lo,
                      double log_beta_hi, int grid_points) {
  PassResult best;
  int best_i = 0;
  double guess = 0.0;
  std::vector<double> ratio_at(grid_points);
  const double step = (log_beta_hi - log_beta_lo) / (grid_points - 1);
  for (int i = 0; i < grid_points; ++i) {
    const double lb = log_beta_lo + i * step;
    const GoldenSectionResult g = lik.ProfileRatio(lb, guess);
    guess = g.x;
    ratio_at[i] = g.x;
    if (g.f > best.loglik) {
      best.loglik = g.f;
      best.log_beta = lb;
      best.log_ratio = g.x;
      best_i = i;
    }
  }
  best.at_edge = best_i == 0 || best_i == grid_points - 1;
  const double a = log_beta_lo + std::max(best_i - 1, 0) * step;
  const double b = log_beta_lo + std::min(best_i + 1, grid_points - 1) * step;
  double ratio_guess = ratio_at[best_i];
  auto profile = [&](double lb) {
    const GoldenSectionResult g = lik.ProfileRatio(lb, ratio_guess);
    return g.f;
  };
  const GoldenSectionResult outer = GoldenSectionMaximize(profile, a, b, 1e-6);
  if (outer.f >= best.loglik) {
    best.log_beta = outer.x;
    best.log_ratio = lik.ProfileRatio(outer.x, ratio_guess).x;
  }
  best.loglik = lik.Concentrated(best.log_beta, best.log_ratio, &best.sigma2);
  return best;
}

// Means of consecutive blocks of m samples (the remainder is dropped),
// demeaned over the blocks used when `demean`.
std::vector<double> BlockMeans(const std::vector<double>& y, int64_t m,
                               bool demean) {
  const int64_t n = static_cast<int64_t>(y.size()) / m;
  std::vector<double> z(n);
  for (int64_t j = 0; j < n; ++j) {
    double s = 0.0;
    const double* p = y.data() + j * m;
    for (int64_t i = 0; i < m; ++i) s += p[i];
    z[j] = s / static_cast<double>(m);
  }
  double zm = 0.0;
  for (double v : z) zm += v;
  zm /= static_cast<double>(n);
  if (demean) {
    for (double& v : z) v -= zm;
  }
  return z;
}

// 0.95 quantile of chi-square with 1 degree of freedom (1.959963984540054^2).
constexpr double kChi2One95 = 3.841458820694124;

// Kalman-filter innovation sums of the full-rate model at unit 1GMP
// variance: x_k = phi x_{k-1} + w_k (Var w = 1 - phi^2), y_k = x_k + v_k
// (Var v = r), x_0 ~ N(0, 1). Q = sum e_k^2 / s_k and D = sum log s_k with
// s_k the innovation variances. Once the prior variance p has converged to
// rounding (relative 1e-15) the steady-state gain is used: the recursion
// y -> xhat is then one fused multiply-add per sample.
InnovationSums KalmanSums(const std::vector<double>& y, double beta_dt, double r,
                          bool restricted = false) {
  InnovationSums s;
  if (!(beta_dt > 0.0) || !(r >= 0.0) || !std::isfinite(beta_dt) || !std::isfinite(r)) {
    return s;
  }
  const double phi = std::exp(-beta_dt);
  const double qproc = -std::expm1(-2.0 * beta_dt);  // 1 - phi^2, no cancellation
  const size_t n = y.size();
  double p = 1.0, xp = 0.0, q = 0.0, d = 0.0;
  double op = 0.0, q1 = 0.0, c = 0.0;  // the all-ones series (restricted)
  // sum log s_k in blocks of 16 products (one log per block).
  double prod = 1.0;
  int in_prod = 0;
  size_t k = 0;
  for (; k < n; ++k) {
    const double sk = p + r;
    if (!(sk > 0.0)) return s;
    const double e = y[k] - xp;
    q += e * e / sk;
    prod *= sk;
    if (++in_prod == 16) {
      d += std::log(prod);
      prod = 1.0;
      in_prod = 0;
    }
    const double gain = p / sk;
    xp = phi * (xp + gain * e);
    if (restricted) {
      const double e1 = 1.0 - op;
      q1 += e1 * e1 / sk;
      c += e * e1 / sk;
      op = phi * (op + gain * e1);
    }
    const double p_next = phi * phi * p * r / sk + qproc;
    const bool converged = std::fabs(p_next - p) <= 1e-15 * p;
    p = p_next;
    if (converged) {
      ++k;
      break;
    }
  }
  d += std::log(prod);
  if (k < n) {
    const double sk = p + r;
    const double gain = p / sk;
    const double a = phi * (1.0 - gain), b = phi * gain;
    d += static_cast<double>(n - k) * std::log(sk);
    if (restricted) {
      double o = op, qq = 0.0, s1 = 0.0, sc = 0.0;
      for (; k < n; ++k) {
        const double e = y[k] - xp;
        const double e1 = 1.0 - o;
        xp = a * xp + b * y[k];
        o = a * o + b;
        qq += e * e;
        s1 += e1 * e1;
        sc += e * e1;
      }
      q += qq / sk;
      q1 += s1 / sk;
      c += sc / sk;
    } else {
      // Two accumulators: the sum is not one long dependency chain.
      double qa = 0.0, qb = 0.0;
      for (; k + 1 < n; k += 2) {
        const double e0 = y[k] - xp;
        xp = a * xp + b * y[k];
        const double e1 = y[k + 1] - xp;
        xp = a * xp + b * y[k + 1];
        qa += e0 * e0;
        qb += e1 * e1;
      }
      for (; k < n; ++k) {
        const double e = y[k] - xp;
        xp = a * xp + b * y[k];
        qa += e * e;
      }
      q += (qa + qb) / sk;
    }
  }
  s.ok = true;
  s.restricted = restricted;
  s.q = q;
  s.d = d;
  s.q1 = q1;
  s.c = c;
  return s;
}

// Newton ascent of a smooth function of two variables with central
// differences (steps h) and step halving; each accepted step raises f.
// Stops when the step is below `tol` in both coordinates. Returns the best
// point found (x0 if nothing better).
struct Newton2Result {
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  double f = kNoLikelihood;
  Eigen::Matrix2d hessian = Eigen::Matrix2d::Zero();
  bool hessian_ok = false;  // negative definite at the returned point
  int evaluations = 0;
};

Newton2Result NewtonMaximize2(const std::function<double(const Eigen::Vector2d&)>& f,
                              const Eigen::Vector2d& x0, const Eigen::Vector2d& h,
                              const Eigen::Vector2d& tol, int max_iterations) {
  Newton2Result r;
  r.x = x0;
  r.f = f(x0);
  r.evaluations = 1;
  if (!std::isfinite(r.f)) return r;
  for (int it = 0; it < max_iterations; ++it) {
    Eigen::Vector2d g;
    Eigen::Matrix2d hs;
    double fp[2], fm[2];
    for (int i = 0; i < 2; ++i) {
      Eigen::Vector2d e = Eigen::Vector2d::Zero();
      e[i] = h[i];
      fp[i] = f(r.x + e);
      fm[i] = f(r.x - e);
      g[i] = (fp[i] - fm[i]) / (2.0 * h[i]);
      hs(i, i) = (fp[i] - 2.0 * r.f + fm[i]) / (h[i] * h[i]);
    }
    const double fpp = f(r.x + h);
    const double fmm = f(r.x - h);
    r.evaluations += 6;
    hs(0, 1) = hs(1, 0) =
        (fpp + fmm - fp[0] - fm[0] - fp[1] - fm[1] + 2.0 * r.f) / (2.0 * h[0] * h[1]);
    if (!g.allFinite() || !hs.allFinite()) break;
    r.hessian = hs;
    r.hessian_ok = hs(0, 0) < 0.0 && hs.determinant() > 0.0;
    Eigen::Vector2d step;
    if (r.hessian_ok) {
      step = -hs.ldlt().solve(g);
    } else {
      // Not concave here: a gradient step scaled by the difference steps.
      step = Eigen::Vector2d(g[0] * h[0] * h[0], g[1] * h[1] * h[1]);
      const double len = std::max(std::fabs(step[0]) / h[0], std::fabs(step[1]) / h[1]);
      if (len > 0.0) step *= 4.0 / len;
    }
    bool accepted = false;
    for (int half = 0; half < 8 && !accepted; ++half, step *= 0.5) {
      const double fn = f(r.x + step);
      ++r.evaluations;
      if (fn > r.f) {
        r.x += step;
        r.f = fn;
        accepted = true;
      }
    }
    if (!accepted) break;
    if (std::fabs(step[0]) < tol[0] && std::fabs(step[1]) < tol[1]) break;
  }
  return r;
}

// One end of a likelihood interval: the point on the ray from x_hat in
// direction `dir` (+1 / -1) where the profile falls to `threshold`, found by
// stepping with `step` then bisection. `bound` limits the search; reaching
// it sets *at_bound and returns it.
double IntervalEnd(const std::function<double(double)>& profile, double x_hat, double dir,
                   double step, double bound, double threshold, bool* at_bound) {
  *at_bound = false;
  double inside = x_hat;
  double outside = x_hat;
  bool found = false;
  for (int k = 1; k <= 60; ++k) {
    double x = x_hat + dir * step * k;
    if ((x - bound) * dir >= 0.0) x = bound;
    if (profile(x) < threshold) {
      outside = x;
      found = true;
      break;
    }
    inside = x;
    if (x == bound) break;
  }
  if (!found) {
    *at_bound = true;
    return inside;
  }
  for (int it = 0; it < 14; ++it) {
    const double mid = 0.5 * (inside + outside);
    (profile(mid) < threshold ? outside : inside) = mid;
  }
  return 0.5 * (inside + outside);
}

// log S(w) of the full-rate model (GmWhiteAsymptoticInformation), stable
// for beta dt << 1: |1 - phi e^{-iw}|^2 = (1 - phi)^2 + 4 phi sin^2(w/2).
double LogSpectrum(double log_beta, double log_s2, double sigma_v2, double dt, double w) {
  const double bdt = std::exp(log_beta) * dt;
  const double phi = std::exp(-bdt);
  const double one_minus_phi = -std::expm1(-bdt);
  const double sn = std::sin(0.5 * w);
  const double den = one_minus_phi * one_minus_phi + 4.0 * phi * sn * sn;
  return std::log(std::exp(log_s2) * -std::expm1(-2.0 * bdt) / den + sigma_v2);
}

}  // namespace

BlockMeanAutocovariance GmWhiteBlockMeanAutocovariance(double sigma2,
                                                       double beta_per_s,
                                                       double sigma_v2,
                                                       double dt_s,
                                                       int64_t m) {
  const long double phi0 = std::exp(-beta_per_s * dt_s);
  // V_m = m + 2 sum_{d=1}^{m-1} (m - d) phi0^d, summed directly in long
  // double (the closed form cancels badly for beta m dt << 1).
  long double v = static_cast<long double>(m);
  long double p = 1.0L;
  long double s_m = 1.0L;  // sum_{k=0}^{m-1} phi0^k
  for (int64_t d = 1; d < m; ++d) {
    p *= phi0;
    v += 2.0L * static_cast<long double>(m - d) * p;
    s_m += p;
  }
  const long double pole = p * phi0;  // phi0^m
  const long double mm = static_cast<long double>(m) * m;
  BlockMeanAutocovariance g;
  g.gamma0 = static_cast<double>(sigma2 * v / mm + sigma_v2 / m);
  g.gamma1 = static_cast<double>(sigma2 * phi0 * s_m * s_m / mm);
  g.pole = static_cast<double>(pole);
  return g;
}

double Arma11ExactLogLikelihood(const std::vector<double>& z, double gamma0,
                                double gamma1, double pole) {
  const InnovationSums s = Innovations(z, gamma0, gamma1, pole);
  if (!s.ok) return kNoLikelihood;
  const double n = static_cast<double>(z.size());
  return -0.5 * (n * std::log(2.0 * kPi) + s.d + s.q);
}

double GmWhiteFullRateLogLikelihood(const std::vector<double>& y, double sigma2,
                                    double beta_per_s, double sigma_v2, double dt_s) {
  if (!(sigma2 > 0.0) || !(sigma_v2 >= 0.0) || !std::isfinite(sigma2)) return kNoLikelihood;
  const InnovationSums s = KalmanSums(y, beta_per_s * dt_s, sigma_v2 / sigma2);
  return LogLikFromSums(s, y.size(), std::log(sigma2));
}

double GmWhiteBlockRestrictedLogLikelihood(const std::vector<double>& z, double sigma2,
                                           double beta_per_s, double sigma_v2, double dt_s,
                                           int64_t m) {
  if (!(sigma2 > 0.0) || !(beta_per_s > 0.0) || !(sigma_v2 >= 0.0) || m < 1) return kNoLikelihood;
  const BlockMeanAutocovariance g =
      GmWhiteBlockMeanAutocovariance(sigma2, beta_per_s, sigma_v2, dt_s, m);
  // Sums at the given scale: LogLikFromSums with log_s2 = 0.
  return LogLikFromSums(Innovations(z, g.gamma0, g.gamma1, g.pole, true), z.size(), 0.0);
}

Eigen::Matrix3d GmWhiteAsymptoticInformation(double sigma2, double beta_per_s,
                                             double sigma_v2, double dt_s, int64_t n) {
  const double lb = std::log(beta_per_s), ls2 = std::log(sigma2);
  const int dim = sigma_v2 > 0.0 ? 3 : 2;
  // Gradient of log S in (log beta, log sigma^2, log sigma_v^2).
  auto grad = [&](double w) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    const double h = 1e-4;
    g[0] = (LogSpectrum(lb + h, ls2, sigma_v2, dt_s, w) -
            LogSpectrum(lb - h, ls2, sigma_v2, dt_s, w)) / (2.0 * h);
    const double log_s = LogSpectrum(lb, ls2, sigma_v2, dt_s, w);
    const double white_share = sigma_v2 / std::exp(log_s);
    g[1] = 1.0 - white_share;  // sigma^2 g(w) / S
    if (dim == 3) g[2] = white_share;
    return g;
  };
  // Simpson's rule in u = log w over [w_lo, pi], w_lo = 1e-3 beta dt (the
  // integrand is bounded; [0, w_lo] is added as a rectangle).
  const double w_lo = 1e-3 * std::min(beta_per_s * dt_s, 1.0);
  const double u0 = std::log(w_lo), u1 = std::log(kPi);
  const int intervals = 4000;  // even
  const double du = (u1 - u0) / intervals;
  Eigen::Matrix3d acc = Eigen::Matrix3d::Zero();
  for (int i = 0; i <= intervals; ++i) {
    const double w = std::exp(u0 + i * du);
    const Eigen::Vector3d g = grad(w);
    const double c = (i == 0 || i == intervals) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    acc += c * w * (g * g.transpose());
  }
  acc *= du / 3.0;
  const Eigen::Vector3d g_lo = grad(w_lo);
  acc += w_lo * (g_lo * g_lo.transpose());
  return static_cast<double>(n) / (2.0 * kPi) * acc;
}

Status GmWhiteMlOptions::Validate() const {
  if (target_blocks < 10 || min_blocks < 10 || max_blocks < target_blocks) {
    return Status::Error(
        "GmWhiteMlOptions: need target_blocks, min_blocks >= 10 and "
        "max_blocks >= target_blocks");
  }
  if (!(pole_step > 0.0) || !(max_pole_step >= pole_step)) {
    return Status::Error("GmWhiteMlOptions: need 0 < pole_step <= max_pole_step");
  }
  if (grid_points < 5) {
    return Status::Error("GmWhiteMlOptions.grid_points must be >= 5");
  }
  if (beta_min_per_s > 0.0 && beta_max_per_s > 0.0 &&
      beta_max_per_s <= beta_min_per_s) {
    return Status::Error("GmWhiteMlOptions: beta_max_per_s must exceed beta_min_per_s");
  }
  return Status::Ok();
}

StatusOr<GmWhiteMlResult> FitGaussMarkovWhiteMl(
    const std::vector<double>& y, double dt_s,
    const GmWhiteMlOptions& options) {
  BRIDGENAV_RETURN_IF_ERROR(options.Validate());
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    return DataError("", 0, "dt_s", "sampling interval must be > 0");
  }
  const int64_t n_samples = static_cast<int64_t>(y.size());
  long double sum = 0.0L;
  for (int64_t k = 0; k < n_samples; ++k) {
    if (!std::isfinite(y[k])) {
      return DataError("", 0, "y[" + std::to_string(k) + "]",
                       "non-finite sample");
    }
    sum += y[k];
  }
  if (n_samples < options.min_blocks) {
    return DataError("", 0, "y",
                     std::to_string(n_samples) + " samples, fewer than " +
                         std::to_string(options.min_blocks) + " blocks");
  }
  GmWhiteMlResult out;
  out.mean = options.demean ? static_cast<double>(sum / n_samples) : 0.0;
  const double record_s = static_cast<double>(n_samples) * dt_s;

  auto run_pass = [&](int64_t m, double lb_lo, double lb_hi, int grid,
                      PassResult* pass) -> BlockLikelihood {
    BlockLikelihood lik(BlockMeans(y, m, options.demean), dt_s, m, options.restricted);
    *pass = ProfileFit(lik, lb_lo, lb_hi, grid);
    return lik;
  };
  int64_t m = std::max<int64_t>(1, n_samples / options.target_blocks);
  auto default_range = [&](int64_t mb, double* lo, double* hi) {
    *lo = std::log(options.beta_min_per_s > 0.0 ? options.beta_min_per_s
                                                : 0.2 / record_s);
    *hi = std::log(options.beta_max_per_s > 0.0
                       ? options.beta_max_per_s
                       : 5.0 / (static_cast<double>(mb) * dt_s));
  };
  double lo = 0.0, hi = 0.0;
  default_range(m, &lo, &hi);
  PassResult pass;
  BlockLikelihood lik = run_pass(m, lo, hi, options.grid_points, &pass);
  const double beta1 = std::exp(pass.log_beta);
  if (beta1 * static_cast<double>(m) * dt_s > options.max_pole_step && m > 1) {
    int64_t m2 = std::max<int64_t>(
        1, static_cast<int64_t>(options.pole_step / (beta1 * dt_s)));
    m2 = std::max<int64_t>(
        m2, (n_samples + options.max_blocks - 1) / options.max_blocks);
    if (m2 < m) {
      m = m2;
      double lo2 = 0.0, hi2 = 0.0;
      default_range(m, &lo2, &hi2);
      lo2 = std::max(lo2, pass.log_beta - std::log(5.0));
      hi2 = std::min(hi2, pass.log_beta + std::log(5.0));
      lik = run_pass(m, lo2, hi2, std::max(9, options.grid_points / 2), &pass);
      // The narrowed range's edges are not the prior range's edges.
      pass.at_edge = pass.at_edge &&
                     (std::fabs(pass.log_beta - lo) < 0.5 ||
                      std::fabs(pass.log_beta - hi) < 0.5);
    }
  }
  if (!std::isfinite(pass.loglik)) {
    return Status::Error("GM + white ML: likelihood not finite (degenerate "
                         "series?)");
  }
  out.block_size = m;
  out.n_blocks = static_cast<int64_t>(lik.size());
  out.block_dt_s = static_cast<double>(m) * dt_s;
  out.beta_per_s = std::exp(pass.log_beta);
  out.tc_s = 1.0 / out.beta_per_s;
  out.sigma = std::sqrt(pass.sigma2);
  const GaussMarkovDiscrete discrete =
      DiscretizeGaussMarkov(out.sigma, out.beta_per_s, dt_s);
  const double phi0 = discrete.phi;
  out.sigma_w = std::sqrt(discrete.qd);
  const double v2_block = pass.sigma2 * std::exp(pass.log_ratio);
  out.sigma_v_block_ml = std::sqrt(v2_block);
  out.pole = std::exp(-out.beta_per_s * out.block_dt_s);
  out.log_likelihood = pass.loglik;
  out.beta_at_range_edge = pass.at_edge;

  // Full-rate white level: E[(y_{k+1} - y_k)^2] / 2 = sigma_v^2 +
  // sigma^2 (1 - phi0).
  long double d2 = 0.0L;
  for (int64_t k = 1; k < n_samples; ++k) {
    const double d = y[k] - y[k - 1];
    d2 += static_cast<long double>(d) * d;
  }
  const double half_d2 = static_cast<double>(d2 / (2.0L * (n_samples - 1)));
  out.sigma_v = std::sqrt(std::max(0.0, half_d2 - pass.sigma2 * (1.0 - phi0)));
  out.white_density = out.sigma_v * std::sqrt(dt_s);

  // Observed information in (log beta, log sigma^2, log sigma_v^2); the
  // white coordinate is dropped when the white part is negligible.
  const bool with_white = pass.log_ratio > kLogRatioMin + 1.0;
  const int dim = with_white ? 3 : 2;
  Eigen::Vector3d x0(pass.log_beta, std::log(pass.sigma2), std::log(v2_block));
  auto f = [&](const Eigen::Vector3d& x) { return lik.Full(x[0], x[1], x[2]); };
  const double h = 0.02;
  const double f0 = f(x0);
  const Eigen::Matrix3d hess = CentralDifferenceHessian<3>(f, x0, f0, h, dim);
  const Eigen::MatrixXd info = -hess.topLeftCorner(dim, dim);
  Eigen::LDLT<Eigen::MatrixXd> ldlt(info);
  double var_log_psd = 0.0;
  if (ldlt.info() == Eigen::Success && ldlt.isPositive()) {
    const Eigen::MatrixXd cov =
        ldlt.solve(Eigen::MatrixXd::Identity(dim, dim));
    out.beta_se = out.beta_per_s * std::sqrt(std::max(cov(0, 0), 0.0));
    out.sigma_se = 0.5 * out.sigma * std::sqrt(std::max(cov(1, 1), 0.0));
    // ln q = ln 2 + ln beta + ln sigma^2.
    var_log_psd = std::max(cov(0, 0) + cov(1, 1) + 2.0 * cov(0, 1), 0.0);
    if (cov(0, 0) > 0.0 && cov(1, 1) > 0.0) {
      out.log_beta_log_sigma_corr =
          std::clamp(cov(0, 1) / std::sqrt(cov(0, 0) * cov(1, 1)), -1.0, 1.0);
    }
    if (with_white) {
      out.sigma_v_block_ml_se =
          0.5 * out.sigma_v_block_ml * std::sqrt(std::max(cov(2, 2), 0.0));
    }
  }

  // Full-rate polish (header comment).
  if (options.full_rate) {
    std::vector<double> yc(y.begin(), y.end());
    if (options.demean) {
      for (double& v : yc) v -= out.mean;
    }
    const size_t n = yc.size();
    auto full = [&](const Eigen::Vector2d& x) {
      if (!(x[1] >= kLogRatioMin && x[1] <= kLogRatioMax) || !std::isfinite(x[0])) {
        return kNoLikelihood;
      }
      return ConcentratedFromSums(
          KalmanSums(yc, std::exp(x[0]) * dt_s, std::exp(x[1]), options.restricted), n,
                                  nullptr);
    };
    // Start: the block beta, and the white level of the first differences
    // (precise) unless it is zero.
    const double v2_start = out.sigma_v > 0.0 ? out.sigma_v * out.sigma_v : v2_block;
    Eigen::Vector2d x0(pass.log_beta,
                       std::clamp(std::log(v2_start / pass.sigma2), kLogRatioMin, kLogRatioMax));
    const Newton2Result nr = NewtonMaximize2(full, x0, Eigen::Vector2d(0.02, 0.004),
                                             Eigen::Vector2d(1e-4, 1e-5), 10);
    if (std::isfinite(nr.f)) {
      double s2 = 0.0;
      ConcentratedFromSums(
          KalmanSums(yc, std::exp(nr.x[0]) * dt_s, std::exp(nr.x[1]), options.restricted), n,
          &s2);
      out.full_rate_polished = true;
      out.log_likelihood_full_rate = nr.f;
      out.beta_per_s = std::exp(nr.x[0]);
      out.tc_s = 1.0 / out.beta_per_s;
      out.sigma = std::sqrt(s2);
      out.sigma_v = std::sqrt(s2 * std::exp(nr.x[1]));
      out.white_density = out.sigma_v * std::sqrt(dt_s);
      const GaussMarkovDiscrete dd = DiscretizeGaussMarkov(out.sigma, out.beta_per_s, dt_s);
      out.sigma_w = std::sqrt(dd.qd);
      out.pole = std::exp(-out.beta_per_s * out.block_dt_s);
    }
  }

  // The driving PSD at the final estimate (after the polish, if any) with
  // the block likelihood's width, as for beta_se.
  out.gm_psd = 2.0 * out.beta_per_s * out.sigma * out.sigma;
  if (var_log_psd > 0.0) {
    out.log_psd_sd = std::sqrt(var_log_psd);
    out.psd_ci95.lo = out.gm_psd * std::exp(-kZ975 * out.log_psd_sd);
    out.psd_ci95.hi = out.gm_psd * std::exp(kZ975 * out.log_psd_sd);
  }

  // Record length and the asymptotic Cramer-Rao bounds at the estimate.
  out.correlation_times = out.beta_per_s * record_s;
  out.beta_crb_rel_noise_free = std::sqrt(2.0 / out.correlation_times);
  {
    const double v2 = out.sigma_v * out.sigma_v;
    const Eigen::Matrix3d info = GmWhiteAsymptoticInformation(
        out.sigma * out.sigma, out.beta_per_s, v2, dt_s, n_samples);
    const int d = v2 > 0.0 ? 3 : 2;
    const Eigen::MatrixXd inf = info.topLeftCorner(d, d);
    Eigen::LDLT<Eigen::MatrixXd> l(inf);
    if (l.info() == Eigen::Success && l.isPositive()) {
      const Eigen::MatrixXd c = l.solve(Eigen::MatrixXd::Identity(d, d));
      out.beta_crb_rel = std::sqrt(std::max(c(0, 0), 0.0));
      if (d == 3) {
        // log density = log(sigma_v^2) / 2 + const. Without the full-rate
        // fit the density is the first-difference one, whose variance is
        // 3/2 of the bound: Var(d_k^2 / 2) = 2 sigma_v^4 plus twice the
        // lag-1 covariance sigma_v^4 / 2 (d_k = y_{k+1} - y_k of white noise).
        const double var_log_v2 =
            out.full_rate_polished ? std::max(c(2, 2), 0.0)
                                   : std::max(c(2, 2), 3.0 / static_cast<double>(n_samples));
        const double sd_log = 0.5 * std::sqrt(var_log_v2);
        out.white_density_se = out.white_density * sd_log;
        out.white_density_ci95.lo = out.white_density * std::exp(-kZ975 * sd_log);
        out.white_density_ci95.hi = out.white_density * std::exp(kZ975 * sd_log);
      }
    }
  }

  // 95% profile-likelihood intervals of beta and sigma (block likelihood).
  if (options.intervals) {
    const double threshold = pass.loglik - 0.5 * kChi2One95;
    const double lb_bound_lo = std::log(0.02 / record_s);
    const double lb_bound_hi = std::log(20.0 / out.block_dt_s);
    double ratio_guess = pass.log_ratio;
    auto beta_profile = [&](double lb) {
      const GoldenSectionResult g = lik.ProfileRatio(lb, ratio_guess);
      ratio_guess = g.x;
      return g.f;
    };
    const double sd_lb = out.beta_se > 0.0 ? out.beta_se / std::exp(pass.log_beta) : 0.3;
    const double step_lb = std::clamp(sd_lb, 0.05, 1.0);
    bool at = false;
    const double lb_hi = IntervalEnd(beta_profile, pass.log_beta, +1.0, step_lb,
                                     std::max(lb_bound_hi, pass.log_beta), threshold, &at);
    out.beta_ci95.hi_at_bound = at;
    ratio_guess = pass.log_ratio;
    const double lb_lo = IntervalEnd(beta_profile, pass.log_beta, -1.0, step_lb,
                                     std::min(lb_bound_lo, pass.log_beta), threshold, &at);
    out.beta_ci95.lo_at_bound = at;
    out.beta_ci95.lo = std::exp(lb_lo);
    out.beta_ci95.hi = std::exp(lb_hi);

    // sigma: maximise over (log beta, log ratio) at fixed log sigma^2.
    Eigen::Vector2d warm(pass.log_beta, pass.log_ratio);
    auto sigma_profile = [&](double ls2) {
      auto f = [&](const Eigen::Vector2d& x) {
        if (!(x[1] >= kLogRatioMin && x[1] <= kLogRatioMax)) return kNoLikelihood;
        return LogLikFromSums(lik.Sums(x[0], x[1]), lik.size(), ls2);
      };
      const Newton2Result r = NewtonMaximize2(f, warm, Eigen::Vector2d(0.02, 0.05),
                                              Eigen::Vector2d(1e-4, 1e-3), 12);
      warm = r.x;
      return r.f;
    };
    const double ls2_hat = std::log(pass.sigma2);
    const double sd_ls2 = out.sigma_se > 0.0 ? 2.0 * out.sigma_se / std::sqrt(pass.sigma2) : 0.3;
    const double step_ls2 = std::clamp(sd_ls2, 0.02, 1.0);
    const double ls2_hi = IntervalEnd(sigma_profile, ls2_hat, +1.0, step_ls2, ls2_hat + 10.0,
                                      threshold, &at);
    out.sigma_ci95.hi_at_bound = at;
    warm = Eigen::Vector2d(pass.log_beta, pass.log_ratio);
    const double ls2_lo = IntervalEnd(sigma_profile, ls2_hat, -1.0, step_ls2, ls2_hat - 10.0,
                                      threshold, &at);
    out.sigma_ci95.lo_at_bound = at;
    out.sigma_ci95.lo = std::exp(0.5 * ls2_lo);
    out.sigma_ci95.hi = std::exp(0.5 * ls2_hi);
    // The intervals are of the block likelihood; the point estimate may be
    // the full-rate one, a little apart: the interval always holds it.
    out.beta_ci95.lo = std::min(out.beta_ci95.lo, out.beta_per_s);
    out.beta_ci95.hi = std::max(out.beta_ci95.hi, out.beta_per_s);
    out.sigma_ci95.lo = std::min(out.sigma_ci95.lo, out.sigma);
    out.sigma_ci95.hi = std::max(out.sigma_ci95.hi, out.sigma);
    out.log_beta_sd = (std::log(out.beta_ci95.hi) - std::log(out.beta_ci95.lo)) / (2.0 * kZ975);
  } else {
    out.log_beta_sd = out.beta_se / out.beta_per_s;
  }
  return out;
}

}  // namespace bridgenav::identification
