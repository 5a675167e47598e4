// Monte Carlo comparison of several navigation solutions over the same seeds
// (the paper's Figures 11 and 15 over N runs, `bridgenav compare`): per
// solution and outage the mean and 95% interval of the horizontal RMSE and
// maximum, the same for the mean over the outages and for the epochs outside
// every outage, and the improvement of each solution over a baseline
// (`soekf` in the paper) paired by seed. A solution that failed on a seed
// (an error, not a number) is counted and reported with its message, never
// averaged. Definitions: docs/evaluation.md, section 5.
#ifndef BRIDGENAV_EVALUATION_COMPARISON_H_
#define BRIDGENAV_EVALUATION_COMPARISON_H_

#include <array>
#include <string>
#include <vector>

#include "core/status.h"
#include "evaluation/metrics.h"
#include "evaluation/report.h"

namespace bridgenav::evaluation {

// One solution on one seed: its evaluation, or why it has none.
struct SolutionRun {
  bool ok = false;
  std::string error;        // when !ok
  EvaluationReport report;  // when ok
};

// One solution over the seeds; runs[i] is seed i of the comparison (the
// same seed index for every solution).
struct SolutionRuns {
  std::string name;  // "FS(BURG-ARP6)", "EKF(true)", ...
  std::vector<SolutionRun> runs;
};

// Mean over the outages of one metric of a run (e.g. the horizontal RMSE):
// NaN when there is no outage or any outage's value is NaN.
double MeanOverOutages(const EvaluationReport& report, Metric metric);

// The metrics aggregated over the seeds (CSV and JSON carry all of them, in
// the report units of MetricName: heading in degrees); the Markdown tables
// show the first two, the horizontal RMSE and maximum.
constexpr std::array<Metric, 6> kComparisonMetrics = {kRmseH, kMaxH,        kEndH,
                                                      kRmseV, kRmseHeading, kRecovery};

// One table cell: a metric of one window over the successful runs, and the
// improvement over the baseline.
struct ComparisonCell {
  Interval value;  // mean and 95% intervals over the runs (SummarizeValues)
  // Paired by seed over the seeds where both the solution and the baseline
  // succeeded and both values are finite: d_i = 1 - a_i / b_i (b_i > 0),
  // its mean and 95% intervals (0.45 = 45% lower than the baseline).
  Interval improvement;
  // 1 - mean(a) / mean(b) over the same paired seeds (the ratio of the mean
  // errors; NaN without pairs).
  double improvement_of_means = kNaN;
};

// Rows of a solution: one per outage, then the mean over the outages, then
// the epochs outside every outage; each with kComparisonMetrics.
struct SolutionSummary {
  std::string name;
  int runs = 0;    // seeds
  int failed = 0;  // seeds without an evaluation
  std::string
      first_error;  // "seed S: message" ("run k: ..." without seeds) of the first failure
  std::vector<std::array<ComparisonCell, kComparisonMetrics.size()>> rows;
  // Every metric of every window over the successful runs (empty outages
  // and runs = 0 when every run failed).
  MonteCarloSummary summary;
};

struct ComparisonSummary {
  int seeds = 0;
  std::string baseline;  // name of the baseline solution ("" = none)
  bool baseline_found = false;
  std::vector<TimeWindow> outages;         // GPS time, of the first successful run
  double reference_start_t = kNaN;         // of the first successful run
  std::vector<SolutionSummary> solutions;  // input order
  // Row index of the mean over the outages and of the outside row.
  size_t mean_row() const { return outages.size(); }
  size_t outside_row() const { return outages.size() + 1; }
};

// Errors: solutions with different numbers of seeds, or successful runs
// with different numbers of outages. `baseline` may name no solution (then
// every improvement is NaN and baseline_found is false). `seeds` labels the
// runs in messages (same length as the runs; empty: "run 1", "run 2", ...).
StatusOr<ComparisonSummary> SummarizeComparison(
    const std::vector<SolutionRuns>& solutions, const std::string& baseline,
    const std::vector<int>& seeds = {});

// Markdown, rows = solutions, columns = outages ("#k (D s)"), the mean over
// the outages and "outside": (1) horizontal RMSE and (2) maximum horizontal
// error, cells "mean [lo, hi]" in metres, (3) the improvement of the RMSE
// over the baseline in percent, "mean [lo, hi]" of the paired d_i. A failed
// solution shows "failed (k/N)" when every run failed, else its numbers over
// the successful runs and a note; the failures are listed with their message
// under the tables. `title` heads the section (e.g. "freeway, seeds 1-20").
std::string ComparisonMarkdown(const ComparisonSummary& summary, const std::string& title,
                               IntervalKind kind = IntervalKind::kTMean);

// Long CSV, one row per solution, window and metric:
// solution,window,start_s,duration_s,metric,runs,failed,n,mean,t_lo,t_hi,p_lo,p_hi,
// improvement_n,improvement_mean,improvement_t_lo,improvement_t_hi,
// improvement_p_lo,improvement_p_hi,improvement_of_means.
// window = 1..n, "mean_outages", "outside"; start_s after the first
// reference epoch; shortest round-trip numbers, NaN empty.
std::string ComparisonCsv(const ComparisonSummary& summary);

// Per seed and solution, the raw numbers behind the summary:
// seed,solution,status,error,window,rmse_h_m,max_h_m,end_h_m,rmse_v_m,
// rmse_heading_deg,recovery_s; status ok (a row per outage, mean_outages and
// outside) or failed (one row, the message in error). `seeds` labels the
// runs (same length as each solution's runs).
std::string RunsCsv(const std::vector<SolutionRuns>& solutions,
                    const std::vector<int>& seeds);

// The summary as one JSON object: seeds, baseline, outages (start_s,
// duration_s, label), solutions with runs, failed, first_error and per row
// (window) rmse_h_m and max_h_m {n, mean, t_lo, t_hi, p_lo, p_hi,
// improvement {...}, improvement_of_means}. `extra` is inserted verbatim as
// further members of the top-level object (e.g. "\"scenario\": \"freeway\""),
// or empty.
std::string ComparisonJson(const ComparisonSummary& summary,
                           const std::string& extra = "");

}  // namespace bridgenav::evaluation

#endif  // BRIDGENAV_EVALUATION_COMPARISON_H_
