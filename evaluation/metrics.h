// Accuracy metrics of an aligned solution (evaluation/alignment.h): per GNSS
// outage (the paper's Figures 11 and 15), outside all outages and over all
// epochs; position NEES and 95% bound coverage; Monte Carlo summaries over
// runs and the improvement of one solution over another. Every formula is
// written out in docs/evaluation.md. SI inside (heading errors in rad).
#ifndef BRIDGENAV_EVALUATION_METRICS_H_
#define BRIDGENAV_EVALUATION_METRICS_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/outages.h"
#include "core/status.h"
#include "core/types.h"
#include "evaluation/alignment.h"

namespace bridgenav::evaluation {

// The metrics of one set of epochs (an outage window, the time outside all
// outages, or everything). NaN where undefined (no epochs, no attitude, no
// standard deviations, never recovered, not an outage).
enum Metric : int {
  kRmseH,  // horizontal RMSE sqrt(mean(dE^2 + dN^2)) [m]
  kMaxH,   // maximum horizontal error [m]
  kEndH,   // horizontal error at the last epoch inside the window [m] (outages only)
  kRmseV,  // vertical RMSE sqrt(mean(dU^2)) [m]
  kMaxV,   // maximum |dU| [m]
  kRmseHeading,  // heading RMSE over epochs with attitude [rad]
  kRecovery,     // recovery time after the window end [s] (outages only)
  kNeesPos,      // mean 3-dof position NEES over epochs with finite, positive pos_std
  kShareIn95,    // share of those epochs inside the 95% horizontal ellipse, in [0, 1]
  kNumMetrics,
};
using MetricValues = std::array<double, kNumMetrics>;

// Name with the unit of the report outputs ("rmse_h_m", "rmse_heading_deg",
// ...) and the factor from the SI value to that unit (180/pi for heading).
const char* MetricName(Metric metric);
double MetricReportScale(Metric metric);

struct MetricsOptions {
  // Recovery: the first epoch at or after the outage end from which the
  // horizontal error stays below recovery_threshold_m for recovery_hold_s.
  double recovery_threshold_m = 5.0;
  double recovery_hold_s = 5.0;

  Status Validate() const;
};

struct WindowMetrics {
  TimeWindow window;        // GPS time; for "outside"/"all": the aligned span
  int64_t epochs = 0;       // aligned epochs in the window
  int64_t nees_epochs = 0;  // of them with finite, positive pos_std
  MetricValues values;      // all NaN by default

  WindowMetrics() { values.fill(kNaN); }
  double operator[](Metric m) const { return values[m]; }
};

struct EvaluationReport {
  double reference_start_t =
      kNaN;  // first reference epoch [s] (tables are relative to it)
  std::vector<WindowMetrics> outages;  // one per outage window, in the given order
  WindowMetrics outside;               // epochs outside every outage window
  WindowMetrics all;                   // every aligned epoch
  // Alignment counters (Alignment).
  int64_t solution_epochs = 0;
  int64_t outside_reference = 0;
  int64_t thinned = 0;
  int64_t skipped_reference_gap = 0;
};

// Metrics of `alignment` for each window of `outages` (GPS time, half-open
// [start, end)). The recovery search of a window stops at the start of the
// next outage that begins after the window end (NaN if not recovered by
// then, or if the aligned epochs end first).
StatusOr<EvaluationReport> Evaluate(const Alignment& alignment,
                                    const std::vector<TimeWindow>& outages,
                                    const MetricsOptions& options = {});

// ---- Monte Carlo ---------------------------------------------------------------
// Mean of the finite values and two 95% intervals: the Student-t interval of
// the mean, mean -+ t(0.975, n-1) s / sqrt(n) (s the sample standard
// deviation), and the empirical 2.5% / 97.5% percentiles of the values
// (linear interpolation between order statistics, R type 7). n = number of
// finite values; t-interval NaN for n < 2, everything NaN for n = 0.
struct Interval {
  int n = 0;
  double mean = kNaN;
  double t_lo = kNaN, t_hi = kNaN;  // t-interval of the mean
  double p_lo = kNaN, p_hi = kNaN;  // 2.5% / 97.5% percentiles
};
Interval SummarizeValues(const std::vector<double>& values);

// Quantile of Student's t distribution with `dof` > 0 degrees of freedom,
// p in (0, 1).
double StudentTQuantile(double p, double dof);

struct WindowSummary {
  TimeWindow window;  // of the first run
  std::array<Interval, kNumMetrics> metrics;
};
struct MonteCarloSummary {
  int runs = 0;
  double reference_start_t = kNaN;  // of the first run
  std::vector<WindowSummary> outages;
  WindowSummary outside;
  WindowSummary all;
};
// Every metric over the runs. The runs must have the same number of
// outages (window i of every run is the same outage).
StatusOr<MonteCarloSummary> Summarize(const std::vector<EvaluationReport>& runs);

// 1 - a / b per metric (a's relative reduction of b's error, e.g. a
// solution over the `soekf` baseline): for the error metrics kRmseH, kMaxH,
// kEndH, kRmseV, kMaxV, kRmseHeading and kRecovery; NaN for kNeesPos and
// kShareIn95 (consistency, not error size) and where b is 0 or either is NaN.
struct ImprovementReport {
  std::vector<MetricValues> outages;
  MetricValues outside;
  MetricValues all;
};
StatusOr<ImprovementReport> Improvement(const EvaluationReport& a,
                                        const EvaluationReport& b);

}  // namespace bridgenav::evaluation

#endif  // BRIDGENAV_EVALUATION_METRICS_H_
