#include "evaluation/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/io/text_util.h"

namespace bridgenav::evaluation {
namespace {

// Chi-square quantile with 2 degrees of freedom at 0.95, -2 ln(0.05): the
// 95% ellipse of a 2-D Gaussian is (dE/sE)^2 + (dN/sN)^2 <= this.
const double kChi2TwoDof95 = -2.0 * std::log(0.05);
// Hold-time comparisons tolerate the round-off of GPS seconds [s].
constexpr double kHoldToleranceS = 1e-6;

struct Accumulator {
  int64_t n = 0;
  double sum_h2 = 0.0, max_h = 0.0, sum_v2 = 0.0, max_v = 0.0, last_h = kNaN;
  int64_t n_heading = 0;
  double sum_heading2 = 0.0;
  int64_t n_nees = 0, in_95 = 0;
  double sum_nees = 0.0;

  void Add(const AlignedEpoch& e) {
    const double h = e.horizontal_error();
    const double v = e.vertical_error();
    ++n;
    sum_h2 += h * h;
    max_h = std::max(max_h, h);
    sum_v2 += v * v;
    max_v = std::max(max_v, std::abs(v));
    last_h = h;
    if (std::isfinite(e.att_error.z())) {
      ++n_heading;
      sum_heading2 += e.att_error.z() * e.att_error.z();
    }
    if (e.pos_std.allFinite() && (e.pos_std.array() > 0.0).all()) {
      const Eigen::Vector3d z = e.pos_error.cwiseQuotient(e.pos_std);
      ++n_nees;
      sum_nees += z.squaredNorm();
      if (z.head<2>().squaredNorm() <= kChi2TwoDof95) ++in_95;
    }
  }

  WindowMetrics Finish(const TimeWindow& window, bool is_outage) const {
    WindowMetrics m;
    m.window = window;
    m.epochs = n;
    m.nees_epochs = n_nees;
    if (n == 0) return m;
    const double dn = static_cast<double>(n);
    m.values[kRmseH] = std::sqrt(sum_h2 / dn);
    m.values[kMaxH] = max_h;
    m.values[kRmseV] = std::sqrt(sum_v2 / dn);
    m.values[kMaxV] = max_v;
    if (is_outage) m.values[kEndH] = last_h;
    if (n_heading > 0) {
      m.values[kRmseHeading] = std::sqrt(sum_heading2 / static_cast<double>(n_heading));
    }
    if (n_nees > 0) {
      m.values[kNeesPos] = sum_nees / static_cast<double>(n_nees);
      m.values[kShareIn95] = static_cast<double>(in_95) / static_cast<double>(n_nees);
    }
    return m;
  }
};

// First index of `epochs` at or after time t.
size_t FirstAtOrAfter(const std::vector<AlignedEpoch>& epochs, double t) {
  return static_cast<size_t>(
      std::lower_bound(epochs.begin(), epochs.end(), t,
                       [](const AlignedEpoch& e, double x) { return e.t < x; }) -
      epochs.begin());
}

double RecoveryTime(const std::vector<AlignedEpoch>& epochs, const TimeWindow& window,
                    double stop_t, const MetricsOptions& options) {
  double candidate = kNaN;
  for (size_t i = FirstAtOrAfter(epochs, window.end); i < epochs.size(); ++i) {
    const double t = epochs[i].t;
    if (t >= stop_t) break;
    if (epochs[i].horizontal_error() < options.recovery_threshold_m) {
      if (std::isnan(candidate)) candidate = t;
      if (t - candidate >= options.recovery_hold_s - kHoldToleranceS)
        return candidate - window.end;
    } else {
      candidate = kNaN;
    }
  }
  return kNaN;
}

// Regularised incomplete beta I_x(a, b) by its continued fraction (modified
// Lentz), Numerical Recipes 3rd ed., section 6.4.
double IncompleteBeta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  if (x > (a + 1.0) / (a + b + 2.0)) return 1.0 - IncompleteBeta(b, a, 1.0 - x);
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                           a * std::log(x) + b * std::log1p(-x);
  constexpr double kTiny = 1e-300;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double f = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    double num = m * (b - m) * x / ((a + m2 - 1.0) * (a + m2));
    for (int step = 0; step < 2; ++step) {
      d = 1.0 + num * d;
      if (std::abs(d) < kTiny) d = kTiny;
      c = 1.0 + num / c;
      if (std::abs(c) < kTiny) c = kTiny;
      d = 1.0 / d;
      const double delta = c * d;
      f *= delta;
      if (step == 1 && std::abs(delta - 1.0) < 1e-15) return std::exp(log_front) * f / a;
      num = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1.0));
    }
  }
  return std::exp(log_front) * f / a;
}

// P(T <= t) for Student's t with dof degrees of freedom.
double StudentTCdf(double t, double dof) {
  const double tail = 0.5 * IncompleteBeta(0.5 * dof, 0.5, dof / (dof + t * t));
  return t >= 0.0 ? 1.0 - tail : tail;
}

Status CheckSameOutages(size_t a, size_t b, const std::string& what) {
  if (a == b) return Status::Ok();
  return Status::Error(what + ": " + std::to_string(a) + " outages against " +
                       std::to_string(b) +
                       " (evaluate every run with the same outage windows)");
}

WindowSummary SummarizeWindow(const std::vector<const WindowMetrics*>& windows) {
  WindowSummary s;
  s.window = windows.front()->window;
  std::vector<double> values(windows.size());
  for (int m = 0; m < kNumMetrics; ++m) {
    for (size_t r = 0; r < windows.size(); ++r) values[r] = windows[r]->values[m];
    s.metrics[m] = SummarizeValues(values);
  }
  return s;
}

MetricValues RelativeReduction(const MetricValues& a, const MetricValues& b) {
  MetricValues out;
  out.fill(kNaN);
  for (const Metric m : {kRmseH, kMaxH, kEndH, kRmseV, kMaxV, kRmseHeading, kRecovery}) {
    if (std::isfinite(a[m]) && std::isfinite(b[m]) && b[m] != 0.0)
      out[m] = 1.0 - a[m] / b[m];
  }
  return out;
}

}  // namespace

const char* MetricName(Metric metric) {
  switch (metric) {
    case kRmseH:
      return "rmse_h_m";
    case kMaxH:
      return "max_h_m";
    case kEndH:
      return "end_h_m";
    case kRmseV:
      return "rmse_v_m";
    case kMaxV:
      return "max_v_m";
    case kRmseHeading:
      return "rmse_heading_deg";
    case kRecovery:
      return "recovery_s";
    case kNeesPos:
      return "nees_pos";
    case kShareIn95:
      return "share_in_95";
    case kNumMetrics:
      break;
  }
  return "?";
}

double MetricReportScale(Metric metric) {
  return metric == kRmseHeading ? 180.0 / M_PI : 1.0;
}

Status MetricsOptions::Validate() const {
  if (!(recovery_threshold_m > 0.0) || !std::isfinite(recovery_threshold_m)) {
    return Status::Error("recovery_threshold_m must be finite and > 0, got " +
                         io::FormatDouble(recovery_threshold_m));
  }
  if (!(recovery_hold_s >= 0.0) || !std::isfinite(recovery_hold_s)) {
    return Status::Error("recovery_hold_s must be finite and >= 0, got " +
                         io::FormatDouble(recovery_hold_s));
  }
  return Status::Ok();
}

StatusOr<EvaluationReport> Evaluate(const Alignment& alignment,
                                    const std::vector<TimeWindow>& outages,
                                    const MetricsOptions& options) {
  BRIDGENAV_RETURN_IF_ERROR(options.Validate());
  for (size_t i = 0; i < outages.size(); ++i) {
    if (!(outages[i].end > outages[i].start)) {
      return Status::Error("outage " + std::to_string(i + 1) +
                           ": end must be after start");
    }
  }
  const std::vector<AlignedEpoch>& epochs = alignment.epochs;
  EvaluationReport report;
  report.reference_start_t = alignment.reference_start_t;
  report.solution_epochs = alignment.solution_epochs;
  report.outside_reference = alignment.outside_reference;
  report.thinned = alignment.thinned;
  report.skipped_reference_gap = alignment.skipped_reference_gap;

  for (const TimeWindow& w : outages) {
    Accumulator acc;
    for (size_t i = FirstAtOrAfter(epochs, w.start);
         i < epochs.size() && w.Contains(epochs[i].t); ++i) {
      acc.Add(epochs[i]);
    }
    WindowMetrics m = acc.Finish(w, /*is_outage=*/true);
    double stop_t = std::numeric_limits<double>::infinity();
    for (const TimeWindow& other : outages) {
      if (other.start >= w.end) stop_t = std::min(stop_t, other.start);
    }
    m.values[kRecovery] = RecoveryTime(epochs, w, stop_t, options);
    report.outages.push_back(m);
  }

  Accumulator outside, all;
  for (const AlignedEpoch& e : epochs) {
    all.Add(e);
    if (std::none_of(outages.begin(), outages.end(),
                     [&](const TimeWindow& w) { return w.Contains(e.t); })) {
      outside.Add(e);
    }
  }
  TimeWindow span;
  if (!epochs.empty()) span = {epochs.front().t, epochs.back().t, ""};
  span.label = "outside outages";
  report.outside = outside.Finish(span, /*is_outage=*/false);
  span.label = "all epochs";
  report.all = all.Finish(span, /*is_outage=*/false);
  return report;
}

double StudentTQuantile(double p, double dof) {
  CHECK(p > 0.0 && p < 1.0) << "p = " << p;
  CHECK(dof > 0.0) << "dof = " << dof;
  if (p < 0.5) return -StudentTQuantile(1.0 - p, dof);
  double lo = 0.0, hi = 1.0;
  while (StudentTCdf(hi, dof) < p) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (StudentTCdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Interval SummarizeValues(const std::vector<double>& values) {
  std::vector<double> x;
  for (const double v : values) {
    if (std::isfinite(v)) x.push_back(v);
  }
  Interval out;
  out.n = static_cast<int>(x.size());
  if (x.empty()) return out;
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double sum = 0.0;
  for (const double v : x) sum += v;
  out.mean = sum / n;
  auto percentile = [&](double p) {
    const double h = (n - 1.0) * p;
    const auto k = static_cast<size_t>(std::floor(h));
    if (k + 1 >= x.size()) return x.back();
    return x[k] + (h - static_cast<double>(k)) * (x[k + 1] - x[k]);
  };
  out.p_lo = percentile(0.025);
  out.p_hi = percentile(0.975);
  if (x.size() >= 2) {
    double ss = 0.0;
    for (const double v : x) ss += (v - out.mean) * (v - out.mean);
    const double half = StudentTQuantile(0.975, n - 1.0) * std::sqrt(ss / (n - 1.0) / n);
    out.t_lo = out.mean - half;
    out.t_hi = out.mean + half;
  }
  return out;
}

StatusOr<MonteCarloSummary> Summarize(const std::vector<EvaluationReport>& runs) {
  if (runs.empty()) return Status::Error("Monte Carlo summary: no runs");
  MonteCarloSummary s;
  s.runs = static_cast<int>(runs.size());
  s.reference_start_t = runs.front().reference_start_t;
  for (size_t r = 1; r < runs.size(); ++r) {
    BRIDGENAV_RETURN_IF_ERROR(CheckSameOutages(
        runs[r].outages.size(), runs[0].outages.size(), "run " + std::to_string(r + 1)));
  }
  std::vector<const WindowMetrics*> windows(runs.size());
  for (size_t k = 0; k < runs[0].outages.size(); ++k) {
    for (size_t r = 0; r < runs.size(); ++r) windows[r] = &runs[r].outages[k];
    s.outages.push_back(SummarizeWindow(windows));
  }
  for (size_t r = 0; r < runs.size(); ++r) windows[r] = &runs[r].outside;
  s.outside = SummarizeWindow(windows);
  for (size_t r = 0; r < runs.size(); ++r) windows[r] = &runs[r].all;
  s.all = SummarizeWindow(windows);
  return s;
}

StatusOr<ImprovementReport> Improvement(const EvaluationReport& a,
                                        const EvaluationReport& b) {
  BRIDGENAV_RETURN_IF_ERROR(
      CheckSameOutages(a.outages.size(), b.outages.size(), "improvement"));
  ImprovementReport out;
  for (size_t k = 0; k < a.outages.size(); ++k) {
    out.outages.push_back(RelativeReduction(a.outages[k].values, b.outages[k].values));
  }
  out.outside = RelativeReduction(a.outside.values, b.outside.values);
  out.all = RelativeReduction(a.all.values, b.all.values);
  return out;
}

}  // namespace bridgenav::evaluation
