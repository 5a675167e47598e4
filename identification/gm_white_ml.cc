#include "identification/gm_white_ml.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include <Eigen/Dense>

#include "core/noise_discretization.h"
#include "core/units.h"
#include "identification/golden_section.h"

namespace bridgenav::identification {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
// Bounds of log(sigma_v^2 / sigma^2): white noise from 1e-13 to 1e13 times
// the 1GMP variance.
constexpr double kLogRatioMin = -30.0;
constexpr double kLogRatioMax = 30.0;

// Innovations of the ARMA(1,1) (Brockwell & Davis 1991, eq. 5.2.7 with the
// transformed process W_1 = z_1, W_t = z_t - Phi z_{t-1}): returns
// Q = sum e_j^2 / v_j and D = sum log v_j with v_j the innovation variances.
struct InnovationSums {
  bool ok = false;
  double q = 0.0;
  double d = 0.0;
};

InnovationSums Innovations(const std::vector<double>& z, double gamma0,
                           double gamma1, double pole) {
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
  double zhat = 0.0;
  double q = 0.0, d = 0.0;
  const double log_sa2 = std::log(sa2);
  const size_t n = z.size();
  size_t j = 0;
  for (; j < n; ++j) {
    const double e = z[j] - zhat;
    q += e * e / r;
    d += std::log(r);
    // Prediction of z_{j+1}: Phi z_j + theta_{j,1} e_j, theta_{j,1} = theta / r.
    zhat = pole * z[j] + theta / r * e;
    const double r_next = 1.0 + th2 - th2 / r;
    if (std::fabs(r_next - 1.0) < 1e-15) {
      ++j;
      break;  // converged: r = 1 from here on
    }
    r = r_next;
  }
  for (; j < n; ++j) {  // steady state r = 1
    const double e = z[j] - zhat;
    q += e * e;
    zhat = pole * z[j] + theta * e;
  }
  s.ok = true;
  s.q = q / sa2;
  s.d = d + static_cast<double>(n) * log_sa2;
  return s;
}

// The likelihood machinery for one set of block means.
class BlockLikelihood {
 public:
  BlockLikelihood(std::vector<double> z, double dt, int64_t m)
      : z_(std::move(z)), dt_(dt), m_(m) {}

  // Innovation sums at unit GMP variance, ratio = sigma_v^2 / sigma^2.
  InnovationSums Sums(double log_beta, double log_ratio) const {
    const BlockMeanAutocovariance g = GmWhiteBlockMeanAutocovariance(
        1.0, std::exp(log_beta), std::exp(log_ratio), dt_, m_);
    return Innovations(z_, g.gamma0, g.gamma1, g.pole);
  }

  // Log-likelihood with sigma^2 concentrated out; *sigma2 gets its value.
  double Concentrated(double log_beta, double log_ratio,
                      double* sigma2 = nullptr) const {
    const InnovationSums s = Sums(log_beta, log_ratio);
    if (!s.ok || !(s.q > 0.0)) return kNegInf;
    const double n = static_cast<double>(z_.size());
    const double s2 = s.q / n;
    if (sigma2 != nullptr) *sigma2 = s2;
    return -0.5 * (n * std::log(2.0 * kPi) + n * std::log(s2) + s.d + n);
  }

  // Full log-likelihood in (log beta, log sigma^2, log sigma_v^2).
  double Full(double log_beta, double log_s2, double log_v2) const {
    const InnovationSums s = Sums(log_beta, log_v2 - log_s2);
    if (!s.ok) return kNegInf;
    const double n = static_cast<double>(z_.size());
    return -0.5 * (n * std::log(2.0 * kPi) + n * log_s2 + s.d +
                   s.q / std::exp(log_s2));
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
};

struct PassResult {
  double log_beta = 0.0;
  double log_ratio = 0.0;
  double sigma2 = 0.0;
  double loglik = kNegInf;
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
  if (!s.ok) return kNegInf;
  const double n = static_cast<double>(z.size());
  return -0.5 * (n * std::log(2.0 * kPi) + s.d + s.q);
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
    BlockLikelihood lik(BlockMeans(y, m, options.demean), dt_s, m);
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
  Eigen::Matrix3d hess = Eigen::Matrix3d::Zero();
  for (int i = 0; i < dim; ++i) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[i] = h;
    hess(i, i) = (f(x0 + e) - 2.0 * f0 + f(x0 - e)) / (h * h);
    for (int j = i + 1; j < dim; ++j) {
      Eigen::Vector3d e2 = Eigen::Vector3d::Zero();
      e2[j] = h;
      hess(i, j) = hess(j, i) = (f(x0 + e + e2) - f(x0 + e - e2) -
                                 f(x0 - e + e2) + f(x0 - e - e2)) /
                                (4.0 * h * h);
    }
  }
  const Eigen::MatrixXd info = -hess.topLeftCorner(dim, dim);
  Eigen::LDLT<Eigen::MatrixXd> ldlt(info);
  if (ldlt.info() == Eigen::Success && ldlt.isPositive()) {
    const Eigen::MatrixXd cov =
        ldlt.solve(Eigen::MatrixXd::Identity(dim, dim));
    out.beta_se = out.beta_per_s * std::sqrt(std::max(cov(0, 0), 0.0));
    out.sigma_se = 0.5 * out.sigma * std::sqrt(std::max(cov(1, 1), 0.0));
    if (with_white) {
      out.sigma_v_block_ml_se =
          0.5 * out.sigma_v_block_ml * std::sqrt(std::max(cov(2, 2), 0.0));
    }
  }
  return out;
}

}  // namespace bridgenav::identification
