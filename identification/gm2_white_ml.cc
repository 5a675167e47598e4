#include "identification/gm2_white_ml.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "core/units.h"
#include "identification/numerical_hessian.h"

namespace bridgenav::identification {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr int kMaxComponents = 2;

// Block constants of one component (header comment), at unit variance.
struct BlockConstants {
  double c = 0.0;     // measurement coefficient
  double f = 0.0;     // phi^m
  double qw = 0.0;    // Var w
  double ru = 0.0;    // Var u
  double g = 0.0;     // Cov(w, u)
};

BlockConstants ComputeBlockConstants(double beta_dt, int64_t m) {
  BlockConstants k;
  const long double phi = std::exp(-static_cast<long double>(beta_dt));
  const long double q = -std::expm1(-2.0L * beta_dt);  // 1 - phi^2
  long double s = 0.0L;    // S_j = sum_{l<j} phi^l
  long double p = 1.0L;    // phi^{j-1}
  long double sum_phi_k = 0.0L, sum_s2 = 0.0L, sum_ps = 0.0L;
  for (int64_t j = 1; j <= m; ++j) {
    s += p;                  // S_j
    sum_s2 += s * s;
    sum_ps += p * s;         // phi^{j-1} S_j
    p *= phi;                // phi^j
    sum_phi_k += p;          // sum_{k=1}^j phi^k
  }
  const long double mm = static_cast<long double>(m);
  k.c = static_cast<double>(sum_phi_k / mm);
  k.f = static_cast<double>(p);
  k.qw = static_cast<double>(-std::expm1(-2.0L * beta_dt * mm));
  k.ru = static_cast<double>(q * sum_s2 / (mm * mm));
  k.g = static_cast<double>(q * sum_ps / mm);
  return k;
}

struct Sums {
  bool ok = false;
  double q = 0.0, d = 0.0;
};

// Kalman filter over the block means; component variances `s2` (size
// n_comp), white per-sample variance v2.
Sums BlockKalman(const std::vector<double>& z, int n_comp, const double* beta, const double* s2,
                 double v2, double dt, int64_t m) {
  Sums out;
  std::array<BlockConstants, kMaxComponents> k;
  for (int i = 0; i < n_comp; ++i) {
    if (!(beta[i] > 0.0) || !(s2[i] >= 0.0) || !std::isfinite(beta[i]) || !std::isfinite(s2[i])) {
      return out;
    }
    k[i] = ComputeBlockConstants(beta[i] * dt, m);
  }
  if (!(v2 >= 0.0) || !std::isfinite(v2)) return out;
  Eigen::Vector2d c = Eigen::Vector2d::Zero(), g = Eigen::Vector2d::Zero();
  Eigen::Matrix2d f = Eigen::Matrix2d::Zero(), qw = Eigen::Matrix2d::Zero();
  double ru = v2 / static_cast<double>(m);
  for (int i = 0; i < n_comp; ++i) {
    c[i] = k[i].c;
    f(i, i) = k[i].f;
    qw(i, i) = s2[i] * k[i].qw;
    g[i] = s2[i] * k[i].g;
    ru += s2[i] * k[i].ru;
  }
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  Eigen::Matrix2d p = Eigen::Matrix2d::Zero();
  for (int i = 0; i < n_comp; ++i) p(i, i) = s2[i];
  double q = 0.0, d = 0.0;
  for (double zj : z) {
    const Eigen::Vector2d pc = p * c;
    const double s = c.dot(pc) + ru;
    if (!(s > 0.0)) return out;
    const double e = zj - c.dot(x);
    q += e * e / s;
    d += std::log(s);
    const Eigen::Vector2d cross = f * pc + g;  // Cov(x', z)
    x = f * x + cross * (e / s);
    p = f * p * f + qw - cross * cross.transpose() / s;
    p = 0.5 * (p + p.transpose());
  }
  out.ok = true;
  out.q = q;
  out.d = d;
  return out;
}

double Concentrated(const Sums& s, size_t n, double* scale = nullptr) {
  if (!s.ok || !(s.q > 0.0)) return kNegInf;
  const double nn = static_cast<double>(n);
  const double s2 = s.q / nn;
  if (scale != nullptr) *scale = s2;
  return -0.5 * (nn * std::log(2.0 * kPi) + nn * std::log(s2) + s.d + nn);
}

// Nelder-Mead maximisation (Lagarias et al. 1998 coefficients 1, 2, 1/2,
// 1/2) from x0 with initial steps `step`.
template <int D>
Eigen::Matrix<double, D, 1> NelderMeadMaximize(
    const std::function<double(const Eigen::Matrix<double, D, 1>&)>& f,
    const Eigen::Matrix<double, D, 1>& x0, const Eigen::Matrix<double, D, 1>& step,
    int max_evaluations, double* f_best) {
  using Vec = Eigen::Matrix<double, D, 1>;
  std::array<Vec, D + 1> v;
  std::array<double, D + 1> fv;
  v[0] = x0;
  fv[0] = f(x0);
  for (int i = 0; i < D; ++i) {
    v[i + 1] = x0;
    v[i + 1][i] += step[i];
    fv[i + 1] = f(v[i + 1]);
  }
  int evals = D + 1;
  auto finite = [](double x) { return std::isfinite(x) ? x : -1e300; };
  while (evals < max_evaluations) {
    std::array<int, D + 1> idx;
    for (int i = 0; i <= D; ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](int a, int b) { return finite(fv[a]) > finite(fv[b]); });
    const int best = idx[0], worst = idx[D], second = idx[D - 1];
    double size = 0.0;
    for (int i = 1; i <= D; ++i) size = std::max(size, (v[idx[i]] - v[best]).cwiseAbs().maxCoeff());
    if (size < 1e-6 && std::fabs(finite(fv[best]) - finite(fv[worst])) < 1e-9) break;
    Vec centroid = Vec::Zero();
    for (int i = 0; i < D; ++i) centroid += v[idx[i]];
    centroid /= D;
    const Vec xr = centroid + (centroid - v[worst]);
    const double fr = finite(f(xr));
    ++evals;
    if (fr > finite(fv[best])) {
      const Vec xe = centroid + 2.0 * (centroid - v[worst]);
      const double fe = finite(f(xe));
      ++evals;
      if (fe > fr) {
        v[worst] = xe;
        fv[worst] = fe;
      } else {
        v[worst] = xr;
        fv[worst] = fr;
      }
      continue;
    }
    if (fr > finite(fv[second])) {
      v[worst] = xr;
      fv[worst] = fr;
      continue;
    }
    const bool outside = fr > finite(fv[worst]);
    const Vec xc = outside ? Vec(centroid + 0.5 * (xr - centroid))
                           : Vec(centroid + 0.5 * (v[worst] - centroid));
    const double fc = finite(f(xc));
    ++evals;
    if (fc > (outside ? fr : finite(fv[worst]))) {
      v[worst] = xc;
      fv[worst] = fc;
      continue;
    }
    for (int i = 1; i <= D; ++i) {  // shrink toward the best
      v[idx[i]] = v[best] + 0.5 * (v[idx[i]] - v[best]);
      fv[idx[i]] = f(v[idx[i]]);
      ++evals;
    }
  }
  int best = 0;
  for (int i = 1; i <= D; ++i) {
    if (finite(fv[i]) > finite(fv[best])) best = i;
  }
  *f_best = fv[best];
  return v[best];
}

}  // namespace

double GmSumWhiteBlockLogLikelihood(const std::vector<double>& z,
                                    const std::vector<GmComponent>& components,
                                    double sigma_v2, double dt_s, int64_t m) {
  const int n_comp = static_cast<int>(components.size());
  if (n_comp < 1 || n_comp > kMaxComponents || m < 1 || !(dt_s > 0.0)) return kNegInf;
  double beta[kMaxComponents], s2[kMaxComponents];
  for (int i = 0; i < n_comp; ++i) {
    beta[i] = components[i].beta_per_s;
    s2[i] = components[i].sigma2;
  }
  const Sums s = BlockKalman(z, n_comp, beta, s2, sigma_v2, dt_s, m);
  if (!s.ok) return kNegInf;
  const double n = static_cast<double>(z.size());
  return -0.5 * (n * std::log(2.0 * kPi) + s.d + s.q);
}

Status TwoGmWhiteMlOptions::Validate() const {
  if (target_blocks < 10 || min_blocks < 10) {
    return Status::Error("TwoGmWhiteMlOptions: need target_blocks, min_blocks >= 10");
  }
  if (max_evaluations < 50) {
    return Status::Error("TwoGmWhiteMlOptions.max_evaluations must be >= 50");
  }
  return Status::Ok();
}

StatusOr<TwoGmWhiteMlResult> FitTwoGaussMarkovWhiteMl(const std::vector<double>& y,
                                                     double dt_s,
                                                     const TwoGmWhiteMlOptions& options,
                                                     double beta_hint) {
  BRIDGENAV_RETURN_IF_ERROR(options.Validate());
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    return DataError("", 0, "dt_s", "sampling interval must be > 0");
  }
  const int64_t n_samples = static_cast<int64_t>(y.size());
  for (int64_t k = 0; k < n_samples; ++k) {
    if (!std::isfinite(y[k])) {
      return DataError("", 0, "y[" + std::to_string(k) + "]", "non-finite sample");
    }
  }
  const int64_t m = std::max<int64_t>(1, n_samples / options.target_blocks);
  const int64_t n_blocks = n_samples / m;
  if (n_blocks < options.min_blocks) {
    return DataError("", 0, "y",
                     std::to_string(n_blocks) + " blocks, fewer than " +
                         std::to_string(options.min_blocks));
  }
  std::vector<double> z(n_blocks, 0.0);
  long double total = 0.0L;
  for (int64_t j = 0; j < n_blocks; ++j) {
    long double s = 0.0L;
    for (int64_t i = 0; i < m; ++i) s += y[j * m + i];
    z[j] = static_cast<double>(s / m);
    total += z[j];
  }
  const double mean = static_cast<double>(total / n_blocks);
  double var = 0.0;
  for (double& v : z) {
    v -= mean;
    var += v * v;
  }
  var /= static_cast<double>(n_blocks);
  if (!(var > 0.0)) return Status::Error("two-component ML: constant series");
  const double record_s = static_cast<double>(n_samples) * dt_s;
  const double block_dt = static_cast<double>(m) * dt_s;
  // Betas live in [0.02 / T, 20 / (m dt)].
  const double lb_min = std::log(0.02 / record_s), lb_max = std::log(20.0 / block_dt);
  const double lr_min = -30.0, lr_max = 30.0;
  auto inside = [&](double lb) { return lb >= lb_min && lb <= lb_max; };

  // One component: (log beta, log v2/s2).
  auto one = [&](const Eigen::Vector2d& x) {
    if (!inside(x[0]) || x[1] < lr_min || x[1] > lr_max) return kNegInf;
    const double beta = std::exp(x[0]), s2 = 1.0;
    return Concentrated(BlockKalman(z, 1, &beta, &s2, std::exp(x[1]), dt_s, m), z.size());
  };
  const double lb_hint = beta_hint > 0.0 ? std::clamp(std::log(beta_hint), lb_min, lb_max)
                                         : std::log(10.0 / record_s);
  // White start: the block variance shared 1:1 (ratio 1 in block units).
  const double lr0 = std::log(static_cast<double>(m));
  double f1 = kNegInf;
  Eigen::Vector2d x1 = NelderMeadMaximize<2>(one, Eigen::Vector2d(lb_hint, lr0),
                                             Eigen::Vector2d(0.5, 2.0),
                                             options.max_evaluations, &f1);
  // Restart once from the optimum (Nelder-Mead can stall on a ridge).
  x1 = NelderMeadMaximize<2>(one, x1, Eigen::Vector2d(0.2, 0.5), options.max_evaluations, &f1);
  if (!std::isfinite(f1)) return Status::Error("two-component ML: one-component fit failed");

  // Two components: (log beta_1, log beta_2, log s2^2/s1^2, log v2/s1^2).
  using Vec4 = Eigen::Matrix<double, 4, 1>;
  auto two = [&](const Vec4& x) {
    if (!inside(x[0]) || !inside(x[1]) || x[2] < lr_min || x[2] > lr_max || x[3] < lr_min ||
        x[3] > lr_max) {
      return kNegInf;
    }
    const double beta[2] = {std::exp(x[0]), std::exp(x[1])};
    const double s2[2] = {1.0, std::exp(x[2])};
    return Concentrated(BlockKalman(z, 2, beta, s2, std::exp(x[3]), dt_s, m), z.size());
  };
  const double lb1 = x1[0];
  double f2 = kNegInf;
  Vec4 x2 = Vec4::Zero();
  const std::array<std::array<double, 2>, 3> spreads = {{{-1.0, 1.5}, {-0.3, 2.5}, {-2.0, 0.7}}};
  for (const auto& sp : spreads) {
    Vec4 start;
    start << std::clamp(lb1 + sp[0], lb_min, lb_max), std::clamp(lb1 + sp[1], lb_min, lb_max),
        std::log(0.3), x1[1];
    Vec4 step;
    step << 0.5, 0.5, 1.0, 0.5;
    double f = kNegInf;
    Vec4 x = NelderMeadMaximize<4>(two, start, step, options.max_evaluations, &f);
    x = NelderMeadMaximize<4>(two, x, 0.3 * step, options.max_evaluations, &f);
    if (f > f2) {
      f2 = f;
      x2 = x;
    }
  }

  TwoGmWhiteMlResult r;
  r.block_size = m;
  r.n_blocks = n_blocks;
  r.block_dt_s = block_dt;
  double scale1 = 0.0;
  {
    const double beta = std::exp(x1[0]), s2 = 1.0;
    Concentrated(BlockKalman(z, 1, &beta, &s2, std::exp(x1[1]), dt_s, m), z.size(), &scale1);
  }
  r.one = {scale1, std::exp(x1[0])};
  r.log_likelihood_one = f1;
  r.log_likelihood_two = std::max(f2, f1);  // nested: two is never below one
  if (std::isfinite(f2) && f2 >= f1) {
    double scale = 0.0;
    const double beta[2] = {std::exp(x2[0]), std::exp(x2[1])};
    const double s2[2] = {1.0, std::exp(x2[2])};
    Concentrated(BlockKalman(z, 2, beta, s2, std::exp(x2[3]), dt_s, m), z.size(), &scale);
    GmComponent a{scale, beta[0]}, b{scale * s2[1], beta[1]};
    if (a.beta_per_s > b.beta_per_s) std::swap(a, b);
    r.slow = a;
    r.fast = b;
    r.sigma_v = std::sqrt(scale * std::exp(x2[3]));
    // Observed information in log parameters (central differences).
    using Vec5 = Eigen::Matrix<double, 5, 1>;
    Vec5 theta;
    theta << std::log(a.beta_per_s), std::log(b.beta_per_s), std::log(a.sigma2),
        std::log(b.sigma2), std::log(r.sigma_v * r.sigma_v);
    auto loglik = [&](const Vec5& t) {
      return GmSumWhiteBlockLogLikelihood(
          z, {{std::exp(t[2]), std::exp(t[0])}, {std::exp(t[3]), std::exp(t[1])}},
          std::exp(t[4]), dt_s, m);
    };
    constexpr double h = 1e-3;
    const double l0 = loglik(theta);
    bool finite = std::isfinite(l0);
    Eigen::Matrix<double, 5, 5> info = Eigen::Matrix<double, 5, 5>::Zero();
    if (finite) {
      info = -CentralDifferenceHessian<5>(loglik, theta, l0, h);
      finite = info.allFinite();
    }
    // A white variance driven to its lower bound (the block means barely see
    // it) is not identified: its row of the information is ~0. It is then
    // held at the estimate (the intervals are conditional on it), as for a
    // parameter on the boundary.
    const int k = info(4, 4) > 1e-9 * info.diagonal().head<4>().maxCoeff() ? 5 : 4;
    if (finite) {
      const Eigen::MatrixXd sub = info.topLeftCorner(k, k);
      const Eigen::LLT<Eigen::MatrixXd> llt(sub);
      if (llt.info() == Eigen::Success) {
        const Eigen::MatrixXd cov = llt.solve(Eigen::MatrixXd::Identity(k, k));
        if (cov.diagonal().allFinite() && (cov.diagonal().array() > 0.0).all()) {
          r.has_intervals = true;
          r.se_log_beta_slow = std::sqrt(cov(0, 0));
          r.se_log_beta_fast = std::sqrt(cov(1, 1));
          r.se_log_sigma_slow = 0.5 * std::sqrt(cov(2, 2));
          r.se_log_sigma_fast = 0.5 * std::sqrt(cov(3, 3));
        }
      }
    }
  } else {
    r.slow = r.one;
    r.sigma_v = std::sqrt(scale1 * std::exp(x1[1]));
  }
  const double ln_n = std::log(static_cast<double>(n_blocks));
  r.lr_statistic = 2.0 * (r.log_likelihood_two - r.log_likelihood_one);
  r.bic_one = -2.0 * r.log_likelihood_one + 3.0 * ln_n;
  r.bic_two = -2.0 * r.log_likelihood_two + 5.0 * ln_n;
  r.two_selected = r.bic_two < r.bic_one && r.fast.sigma2 > 0.0;
  return r;
}

}  // namespace bridgenav::identification
