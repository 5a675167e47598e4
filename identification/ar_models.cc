#include "identification/ar_models.h"

#include <cmath>
#include <string>
#include <utility>

#include <Eigen/Dense>

#include "identification/series_ops.h"

namespace bridgenav::identification {
namespace {

using LongVector = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
using LongMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;

Status CheckSeries(const std::vector<double>& x, int order) {
  if (order < 1) return Status::Error("AR fit: order must be >= 1, got " + std::to_string(order));
  const size_t min_n = 2 * static_cast<size_t>(order) + 2;
  if (x.size() < min_n) {
    return Status::Error("AR fit: order " + std::to_string(order) + " needs at least " +
                         std::to_string(min_n) + " samples, got " + std::to_string(x.size()));
  }
  for (size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      return Status::Error("AR fit: sample " + std::to_string(i) + " is not finite");
    }
  }
  return Status::Ok();
}

// Sums s_d = sum_{n=0}^{N-1-d} z[n] z[n+d], d = 0..max_lag (accurate Dot).
std::vector<long double> LagSums(const std::vector<double>& z, int max_lag) {
  std::vector<long double> s(max_lag + 1, 0.0L);
  for (int d = 0; d <= max_lag; ++d) s[d] = Dot(z.data(), z.data() + d, z.size() - d);
  return s;
}

// Sum of z[m] z[m+d] for m in [m0, m1] (empty if m1 < m0).
long double PartialLagSum(const std::vector<double>& z, int d, long m0, long m1) {
  long double acc = 0.0L;
  for (long m = m0; m <= m1; ++m) acc += static_cast<long double>(z[m]) * z[m + d];
  return acc;
}

StatusOr<ArModel> FitYuleWalker(const std::vector<double>& z, int order, bool unbiased) {
  const std::vector<long double> s = LagSums(z, order);
  const long double n = static_cast<long double>(z.size());
  std::vector<double> r(order + 1);
  std::vector<long double> r_long(order + 1);
  for (int k = 0; k <= order; ++k) {
    r_long[k] = s[k] / (unbiased ? n - k : n);
    r[k] = static_cast<double>(r_long[k]);
  }
  StatusOr<LevinsonResult> lev = LevinsonDurbin(r);
  if (!lev.ok()) return lev.status().WithContext("Yule-Walker");
  ArModel model;
  model.method = unbiased ? ArMethod::kYuleWalkerUnbiased : ArMethod::kYuleWalker;
  model.a = lev->a;
  model.reflection = lev->reflection;
  model.n = static_cast<int>(z.size());
  // statsmodels yule_walker: sigma2 = r_0 - sum_k a_k r_k.
  long double sigma2 = r_long[0];
  for (int k = 1; k <= order; ++k) sigma2 -= static_cast<long double>(model.a[k - 1]) * r_long[k];
  model.noise_variance = static_cast<double>(sigma2);
  return model;
}

// Per-thread work arrays of the series length. Fitting the axes x LODs x
// methods of one record then touches no fresh memory after the first fit
// (first touch of a page costs ~8 ms per MB on the project machine, more than
// a whole AR(1) fit of 1.44 M samples). Contents never outlive one call.
std::vector<double>& WorkArray(int which) {
  thread_local std::vector<double> arrays[2];
  return arrays[which];
}

// Works in place on the demeaned series z, which becomes the forward error
// array (z is a work array of FitAr).
StatusOr<ArModel> FitBurg(std::vector<double>& z, int order, BurgNoiseVariance conv) {
  const long n = static_cast<long>(z.size());
  const long double r0 = static_cast<long double>(Dot(z.data(), z.data(), n)) / n;
  // f[i], b[i]: forward / backward prediction errors of the current order at
  // sample i (valid for i >= order).
  std::vector<double>& f = z;
  std::vector<double>& b = WorkArray(1);
  b.assign(f.begin(), f.end());
  std::vector<long double> a;  // current coefficients
  ArModel model;
  model.method = ArMethod::kBurg;
  model.n = static_cast<int>(n);
  long double prod = 1.0L;
  for (int m = 1; m <= order; ++m) {
    // Pairs (f[i], b[i-1]), i = m..N-1 (Kay 1988, eq. 7.38).
    const size_t len = n - m;
    const double* fm = f.data() + m;
    const double* bm = b.data() + m - 1;
    const long double num = Dot(fm, bm, len);
    const long double den = static_cast<long double>(Dot(fm, fm, len)) + Dot(bm, bm, len);
    if (!(den > 0.0L)) {
      return Status::Error("Burg: zero prediction error energy at stage " + std::to_string(m));
    }
    const long double k = 2.0L * num / den;
    const double kd = static_cast<double>(k);
    // Descending in place: b[i] is overwritten only after f[i+1] has used it.
    for (long i = n - 1; i >= m; --i) {
      const double fi = f[i];
      f[i] = fi - kd * b[i - 1];
      b[i] = b[i - 1] - kd * fi;
    }
    // Levinson update of the coefficients (Kay 1988, eq. 7.39).
    std::vector<long double> next(m);
    for (int j = 1; j < m; ++j) next[j - 1] = a[j - 1] - k * a[m - j - 1];
    next[m - 1] = k;
    a.swap(next);
    model.reflection.push_back(kd);
    prod *= 1.0L - k * k;
  }
  if (conv == BurgNoiseVariance::kReflectionProduct) {
    model.noise_variance = static_cast<double>(r0 * prod);
  } else {
    const size_t len = n - order;
    const long double energy = static_cast<long double>(Dot(f.data() + order, f.data() + order, len)) +
                               Dot(b.data() + order, b.data() + order, len);
    model.noise_variance = static_cast<double>(energy / (2.0L * len));
  }
  for (const long double v : a) model.a.push_back(static_cast<double>(v));
  return model;
}

StatusOr<ArModel> FitModifiedCovariance(const std::vector<double>& z, int p) {
  const long n = static_cast<long>(z.size());
  const std::vector<long double> s = LagSums(z, p);
  // C(i, j) = C_f(i, j) + C_b(i, j), 0 <= i <= j <= p, from the full lag sums
  // s_d (d = j - i) minus the end terms outside each range:
  //   C_f(i,j) = sum_{n=p}^{N-1}   z[n-i] z[n-j] = sum_{m=p-j}^{N-1-j} z[m] z[m+d]
  //   C_b(i,j) = sum_{n=0}^{N-1-p} z[n+i] z[n+j] = sum_{m=i}^{N-1-p+i} z[m] z[m+d]
  LongMatrix c(p + 1, p + 1);
  for (int i = 0; i <= p; ++i) {
    for (int j = i; j <= p; ++j) {
      const int d = j - i;
      const long double cf = s[d] - PartialLagSum(z, d, 0, p - j - 1) -
                             PartialLagSum(z, d, n - j, n - 1 - d);
      const long double cb = s[d] - PartialLagSum(z, d, 0, i - 1) -
                             PartialLagSum(z, d, n - p + i, n - 1 - d);
      c(i, j) = c(j, i) = cf + cb;
    }
  }
  const LongMatrix lhs = c.block(1, 1, p, p);
  const LongVector rhs = c.block(1, 0, p, 1);
  Eigen::LDLT<LongMatrix> ldlt(lhs);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() ||
      !(ldlt.vectorD().minCoeff() > 0.0L)) {
    return Status::Error("modified covariance: singular normal equations");
  }
  const LongVector a = ldlt.solve(rhs);
  ArModel model;
  model.method = ArMethod::kModifiedCovariance;
  model.n = static_cast<int>(n);
  for (int k = 0; k < p; ++k) model.a.push_back(static_cast<double>(a(k)));
  // Forward + backward residual energy, summed directly (no cancellation of
  // the expanded quadratic form).
  long double energy = 0.0L;
  for (long t = p; t < n; ++t) {
    double ef = z[t], eb = z[t - p];
    for (int k = 1; k <= p; ++k) {
      ef -= model.a[k - 1] * z[t - k];
      eb -= model.a[k - 1] * z[t - p + k];
    }
    energy += static_cast<long double>(ef) * ef + static_cast<long double>(eb) * eb;
  }
  model.noise_variance = static_cast<double>(energy / (2.0L * (n - p)));
  return model;
}

}  // namespace

const char* ArMethodName(ArMethod method) {
  switch (method) {
    case ArMethod::kYuleWalker: return "yw";
    case ArMethod::kYuleWalkerUnbiased: return "yw_unbiased";
    case ArMethod::kBurg: return "burg";
    case ArMethod::kModifiedCovariance: return "mcov";
  }
  return "unknown";
}

StatusOr<ArMethod> ParseArMethod(const std::string& name) {
  for (const ArMethod m : {ArMethod::kYuleWalker, ArMethod::kYuleWalkerUnbiased, ArMethod::kBurg,
                           ArMethod::kModifiedCovariance}) {
    if (name == ArMethodName(m)) return m;
  }
  return Status::Error("unknown AR method '" + name + "' (expected yw, yw_unbiased, burg, mcov)");
}

StatusOr<LevinsonResult> LevinsonDurbin(const std::vector<double>& r) {
  if (r.size() < 2) return Status::Error("Levinson-Durbin: need r_0 and at least r_1");
  if (!(r[0] > 0.0)) return Status::Error("Levinson-Durbin: r_0 must be positive");
  const int p = static_cast<int>(r.size()) - 1;
  std::vector<long double> a;
  LevinsonResult out;
  long double err = r[0];
  out.error_variance.push_back(r[0]);
  for (int m = 1; m <= p; ++m) {
    long double acc = r[m];
    for (int j = 1; j < m; ++j) acc -= a[j - 1] * r[m - j];
    const long double k = acc / err;
    if (!(std::abs(k) < 1.0L)) {
      return Status::Error("Levinson-Durbin: autocovariance not positive definite (|k_" +
                           std::to_string(m) + "| >= 1)");
    }
    std::vector<long double> next(m);
    for (int j = 1; j < m; ++j) next[j - 1] = a[j - 1] - k * a[m - j - 1];
    next[m - 1] = k;
    a.swap(next);
    err *= 1.0L - k * k;
    out.reflection.push_back(static_cast<double>(k));
    out.error_variance.push_back(static_cast<double>(err));
  }
  for (const long double v : a) out.a.push_back(static_cast<double>(v));
  return out;
}

StatusOr<ArModel> FitAr(const std::vector<double>& x, int order, ArMethod method,
                        const ArOptions& options) {
  BRIDGENAV_RETURN_IF_ERROR(CheckSeries(x, order));
  std::vector<double>& z = WorkArray(0);
  z.resize(x.size());
  const double mean = Mean(x);
  for (size_t i = 0; i < x.size(); ++i) z[i] = x[i] - mean;
  bool constant = true;
  for (const double v : z) constant = constant && v == 0.0;
  if (constant) return Status::Error("AR fit: the series is constant");
  switch (method) {
    case ArMethod::kYuleWalker: return FitYuleWalker(z, order, false);
    case ArMethod::kYuleWalkerUnbiased: return FitYuleWalker(z, order, true);
    case ArMethod::kBurg: return FitBurg(z, order, options.burg_noise_variance);
    case ArMethod::kModifiedCovariance: return FitModifiedCovariance(z, order);
  }
  return Status::Error("AR fit: unknown method");
}

StatusOr<OrderSelection> SelectArOrder(const std::vector<double>& x, int max_order,
                                       ArMethod method, OrderCriterion criterion,
                                       const ArOptions& options) {
  BRIDGENAV_RETURN_IF_ERROR(CheckSeries(x, max_order));
  const double n = static_cast<double>(x.size());
  OrderSelection sel;
  long double r0 = 0.0L;
  const double mean = Mean(x);
  for (const double v : x) r0 += static_cast<long double>(v - mean) * (v - mean);
  sel.noise_variance.push_back(static_cast<double>(r0 / x.size()));
  for (int p = 1; p <= max_order; ++p) {
    StatusOr<ArModel> fit = FitAr(x, p, method, options);
    if (!fit.ok()) return fit.status().WithContext("order selection, p = " + std::to_string(p));
    if (!(fit->noise_variance > 0.0)) {
      return Status::Error("order selection: zero noise variance at p = " + std::to_string(p) +
                           " (the series is exactly predictable; AIC/BIC undefined)");
    }
    sel.noise_variance.push_back(fit->noise_variance);
  }
  for (int p = 0; p <= max_order; ++p) {
    const double penalty = criterion == OrderCriterion::kAic ? 2.0 * p : p * std::log(n);
    sel.criterion.push_back(n * std::log(sel.noise_variance[p]) + penalty);
    if (sel.criterion[p] < sel.criterion[sel.best_order]) sel.best_order = p;
  }
  return sel;
}

StatusOr<GaussMarkovParams> GaussMarkovFromAr1(const ArModel& ar1, double dt_s) {
  if (ar1.order() != 1) {
    return Status::Error("1GMP from AR: needs an AR(1) fit, got order " +
                         std::to_string(ar1.order()));
  }
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    return Status::Error("1GMP from AR: dt_s must be positive and finite");
  }
  const double a1 = ar1.a[0];
  if (!(a1 > 0.0 && a1 < 1.0)) {
    return Status::Error("1GMP from AR: a_1 = " + std::to_string(a1) +
                         " outside (0, 1): the series is not a first-order Gauss-Markov process "
                         "at this sample interval");
  }
  GaussMarkovParams gm;
  gm.a1 = a1;
  gm.dt_s = dt_s;
  gm.beta_per_s = -std::log(a1) / dt_s;                       // eq. 17
  gm.tc_s = 1.0 / gm.beta_per_s;
  gm.driving_noise_variance = ar1.noise_variance;             // sigma_w^2 of eq. 12
  // (1 - a1)(1 + a1): 1 - a1 is exact for a1 in [0.5, 1] (Sterbenz).
  gm.sigma2 = ar1.noise_variance / ((1.0 - a1) * (1.0 + a1));  // eq. 12
  gm.qc = 2.0 * gm.beta_per_s * gm.sigma2;
  return gm;
}

StatusOr<GaussMarkovParams> GaussMarkovByAr1(const std::vector<double>& x, double dt_s,
                                             ArMethod method, const ArOptions& options) {
  BRIDGENAV_ASSIGN_OR_RETURN(const ArModel fit, FitAr(x, 1, method, options));
  return GaussMarkovFromAr1(fit, dt_s);
}

}  // namespace bridgenav::identification
