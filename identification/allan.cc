#include "identification/allan.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/units.h"

namespace bridgenav::identification {
namespace {

// Running sum S[k] = sum_{i<k} z[i] (k = 0..n) in anchored form:
// S[k] = anchor[k >> kAnchorShift] + r[k]. The sum itself is accumulated in
// long double; each anchor is S at the start of its block rounded to a
// multiple of 2^e with 2^e ~ max|S| 2^-30, so anchors have <= 31 significant
// bits and anchor2 - 2 anchor1 + anchor0 is EXACT in double. The residuals r
// are small (the excursion of S within a block), so the second difference
// (anchor part, exact) + (r2 - 2 r1 + r0) carries an error of eps |r| rather
// than the eps |S| of a plain cumsum (or N eps |S| of a naive running sum).
// One double array keeps the per-tau pass a plain, vectorisable loop.
constexpr int kAnchorShift = 12;  // blocks of 4096 samples
constexpr int64_t kAnchorBlock = int64_t{1} << kAnchorShift;

struct AnchoredCumsum {
  std::vector<double> r;       // n + 1 residuals
  std::vector<double> anchor;  // one per block
};

AnchoredCumsum Cumsum(const double* z, int64_t n, long double offset) {
  long double s = 0.0L;
  long double max_abs = 0.0L;
  for (int64_t i = 0; i < n; ++i) {
    s += z[i] - offset;
    max_abs = std::max(max_abs, std::fabs(s));
  }
  int e = 0;
  if (max_abs > 0.0L) e = std::ilogb(static_cast<double>(max_abs)) - 30;
  AnchoredCumsum c;
  c.r.resize(n + 1);
  c.anchor.resize(static_cast<size_t>(n / kAnchorBlock + 1));
  s = 0.0L;
  for (int64_t k = 0; k <= n; ++k) {
    if ((k & (kAnchorBlock - 1)) == 0) {
      c.anchor[k >> kAnchorShift] = std::ldexp(
          std::nearbyint(std::ldexp(static_cast<double>(s), -e)), e);
    }
    c.r[k] = static_cast<double>(s - c.anchor[k >> kAnchorShift]);
    if (k < n) s += z[k] - offset;
  }
  return c;
}

// sum_{k=0}^{count-1} (S[k+2m] - 2 S[k+m] + S[k])^2, in segments over which
// the three anchors are constant; four partial sums (pairwise-like, relative
// error ~1e-15 for 1e6 terms).
double SumSquaredSecondDifferences(const AnchoredCumsum& s, int64_t m,
                                   int64_t count) {
  const double* r = s.r.data();
  const double* a = s.anchor.data();
  double acc[4] = {0.0, 0.0, 0.0, 0.0};
  int64_t i = 0;
  while (i < count) {
    const int64_t to_boundary = std::min(
        {kAnchorBlock - (i & (kAnchorBlock - 1)),
         kAnchorBlock - ((i + m) & (kAnchorBlock - 1)),
         kAnchorBlock - ((i + 2 * m) & (kAnchorBlock - 1))});
    const int64_t end = std::min(count, i + to_boundary);
    const double c = a[(i + 2 * m) >> kAnchorShift] -
                     2.0 * a[(i + m) >> kAnchorShift] + a[i >> kAnchorShift];
    const double* r0 = r + i;
    const double* r1 = r + i + m;
    const double* r2 = r + i + 2 * m;
    const int64_t len = end - i;
    int64_t k = 0;
    for (; k + 4 <= len; k += 4) {
      for (int j = 0; j < 4; ++j) {
        const double d = c + (r2[k + j] - 2.0 * r1[k + j] + r0[k + j]);
        acc[j] += d * d;
      }
    }
    for (; k < len; ++k) {
      const double d = c + (r2[k] - 2.0 * r1[k] + r0[k]);
      acc[0] += d * d;
    }
    i = end;
  }
  return (acc[0] + acc[1]) + (acc[2] + acc[3]);
}

double NormalQuantile(double p) {
  // Newton on Phi(z) - p with Phi(z) = erfc(-z/sqrt(2))/2; start at 0, the
  // iteration is monotone for the concave/convex halves of Phi.
  double z = 0.0;
  for (int it = 0; it < 100; ++it) {
    const double cdf = 0.5 * std::erfc(-z / std::sqrt(2.0));
    const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2.0 * kPi);
    const double step = (cdf - p) / pdf;
    z -= step;
    if (std::fabs(step) < 1e-14 * (1.0 + std::fabs(z))) break;
  }
  return z;
}

}  // namespace

std::string AllanConventionName(AllanConvention convention) {
  switch (convention) {
    case AllanConvention::kAllantools:
      return "allantools";
    case AllanConvention::kMatlab:
      return "matlab";
    case AllanConvention::kMaximalOverlapSmac:
      return "smac_mo";
  }
  return "unknown";
}

StatusOr<AllanConvention> ParseAllanConvention(const std::string& name) {
  for (AllanConvention c :
       {AllanConvention::kAllantools, AllanConvention::kMatlab,
        AllanConvention::kMaximalOverlapSmac}) {
    if (AllanConventionName(c) == name) return c;
  }
  return Status::Error("unknown Allan convention '" + name +
                       "' (allantools, matlab, smac_mo)");
}

Status AllanOptions::Validate() const {
  if (!(confidence > 0.0 && confidence < 1.0)) {
    return Status::Error("AllanOptions.confidence must be in (0, 1)");
  }
  return Status::Ok();
}

std::vector<int64_t> OctaveClusterSizes(int64_t n_samples) {
  std::vector<int64_t> m;
  for (int64_t k = 1; 2 * k <= n_samples - 1; k *= 2) m.push_back(k);
  return m;
}

std::vector<int64_t> DenseClusterSizes(int64_t n_samples, int per_decade) {
  std::vector<int64_t> m;
  const int64_t m_max = (n_samples - 1) / 2;
  if (m_max < 1 || per_decade < 1) return m;
  const double decades = std::log10(static_cast<double>(m_max));
  const int count = static_cast<int>(std::floor(decades * per_decade)) + 1;
  for (int i = 0; i < count; ++i) {
    const int64_t v =
        std::llround(std::pow(10.0, static_cast<double>(i) / per_decade));
    if (v <= m_max && (m.empty() || v > m.back())) m.push_back(v);
  }
  if (m.back() != m_max) m.push_back(m_max);
  return m;
}

std::vector<int64_t> ClusterSizesForTaus(const std::vector<double>& taus_s,
                                         double dt_s, int64_t n_samples) {
  std::vector<int64_t> m;
  for (double tau : taus_s) {
    const int64_t v = std::max<int64_t>(1, std::llround(tau / dt_s));
    if (2 * v <= n_samples - 1) m.push_back(v);
  }
  std::sort(m.begin(), m.end());
  m.erase(std::unique(m.begin(), m.end()), m.end());
  return m;
}

double AllanEdf(AllanEdfModel model, int64_t n_samples, int64_t m) {
  const double n = static_cast<double>(n_samples);
  const double md = static_cast<double>(m);
  switch (model) {
    case AllanEdfModel::kIeee952:
      return std::max(1.0, n / md - 1.0);
    case AllanEdfModel::kWhiteNoiseOverlapping: {
      // Howe, Allan & Barnes 1981 (NIST SP 1065, Table 12, white FM).
      const double edf = (3.0 * (n - 1.0) / (2.0 * md) - 2.0 * (n - 2.0) / n) *
                         4.0 * md * md / (4.0 * md * md + 5.0);
      return std::max(1.0, edf);
    }
  }
  return 1.0;
}

double ChiSquareQuantile(double p, double dof) {
  CHECK(p > 0.0 && p < 1.0) << "probability " << p;
  CHECK(dof > 0.0) << "dof " << dof;
  const double z = NormalQuantile(p);
  const double a = 2.0 / (9.0 * dof);
  const double c = 1.0 - a + z * std::sqrt(a);
  return dof * std::max(c, 0.0) * std::max(c, 0.0) * std::max(c, 0.0);
}

StatusOr<std::vector<AllanPoint>> OverlappingAllanVariance(
    const std::vector<double>& y, double dt_s,
    const std::vector<int64_t>& cluster_sizes, const AllanOptions& options) {
  BRIDGENAV_RETURN_IF_ERROR(options.Validate());
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    return DataError("", 0, "dt_s", "sampling interval must be > 0");
  }
  const int64_t n_all = static_cast<int64_t>(y.size());
  if (n_all < 3) return DataError("", 0, "y", "need at least 3 samples");
  for (int64_t k = 0; k < n_all; ++k) {
    if (!std::isfinite(y[k])) {
      return DataError("", 0, "y[" + std::to_string(k) + "]",
                       "non-finite sample");
    }
  }
  // MATLAB's allanvar equals allantools on y[1:].
  const int64_t skip =
      options.convention == AllanConvention::kMatlab ? 1 : 0;
  const double* z = y.data() + skip;
  const int64_t n = n_all - skip;
  long double mean = 0.0L;
  for (int64_t k = 0; k < n; ++k) mean += z[k];
  mean /= static_cast<long double>(n);
  const AnchoredCumsum s = Cumsum(z, n, mean);

  std::vector<AllanPoint> curve;
  curve.reserve(cluster_sizes.size());
  for (int64_t m : cluster_sizes) {
    if (m < 1 || 2 * m > n_all - 1) {
      return DataError("", 0, "cluster_sizes",
                       "m = " + std::to_string(m) + " outside [1, (N-1)/2] " +
                           "for N = " + std::to_string(n_all));
    }
    AllanPoint p;
    p.m = m;
    p.tau_s = static_cast<double>(m) * dt_s;
    double divisor_terms = 0.0;
    switch (options.convention) {
      case AllanConvention::kAllantools:
      case AllanConvention::kMatlab:
        p.n_terms = n + 1 - 2 * m;
        divisor_terms = static_cast<double>(p.n_terms);
        break;
      case AllanConvention::kMaximalOverlapSmac:
        p.n_terms = n - 2 * m;
        divisor_terms = static_cast<double>(n - 2 * m + 1);
        break;
    }
    const double sum = SumSquaredSecondDifferences(s, m, p.n_terms);
    const double md = static_cast<double>(m);
    // x = dt S, so (dx)^2 / (2 tau^2) = (dS)^2 / (2 m^2).
    p.avar = sum / (2.0 * md * md * divisor_terms);
    p.adev = std::sqrt(p.avar);
    p.clusters = static_cast<double>(n_all) / md;
    p.adev_rel_sigma = 1.0 / std::sqrt(2.0 * std::max(p.clusters - 1.0, 1.0));
    p.edf = AllanEdf(options.edf_model, n_all, m);
    const double tail = 0.5 * (1.0 - options.confidence);
    p.avar_lo = p.avar * p.edf / ChiSquareQuantile(1.0 - tail, p.edf);
    const double chi_lo = ChiSquareQuantile(tail, p.edf);
    p.avar_hi = chi_lo > 0.0 ? p.avar * p.edf / chi_lo
                             : std::numeric_limits<double>::infinity();
    curve.push_back(p);
  }
  return curve;
}

}  // namespace bridgenav::identification
