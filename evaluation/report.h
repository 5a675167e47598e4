// Output of evaluation reports: Markdown tables (one solution; several
// solutions side by side as in the paper's Figure 11; Monte Carlo with 95%
// intervals), CSV and JSON. Times in the tables are seconds after the first
// reference epoch; units as in MetricName (heading in degrees). Formats:
// docs/evaluation.md.
#ifndef BRIDGENAV_EVALUATION_REPORT_H_
#define BRIDGENAV_EVALUATION_REPORT_H_

#include <string>
#include <vector>

#include "core/status.h"
#include "evaluation/metrics.h"

namespace bridgenav::evaluation {

// | # | start_s | duration_s | rmse_h_m | max_h_m | end_h_m | rmse_v_m |
// rmse_heading_deg | recovery_s |, one row per outage and an "outside" row
// (epochs outside every outage; start_s and duration_s of the aligned span),
// followed by one line with the position NEES and the 95% coverage over all
// epochs. Undefined values print as "-".
std::string MarkdownTable(const EvaluationReport& report);

// Header and one row per outage ("1", "2", ...), then rows "outside" and
// "all": window,label,start_s,end_s,duration_s,epochs,nees_epochs and every
// metric (MetricName). Numbers in shortest round-trip form, NaN empty.
std::string CsvTable(const EvaluationReport& report);

// The aligned epochs as a time series (evaluate --out_errors): a comment
// line, a header, one row per evaluated epoch: t_gps_s, t_s (after the first
// reference epoch), outage (the 1-based index of the outage window holding
// t, 0 outside every one), the errors (solution minus reference: err_e_m,
// err_n_m, err_u_m, err_h_m, err_ve_mps, err_vn_mps, err_vu_mps,
// err_roll_deg, err_pitch_deg, err_heading_deg) and the solution's 1-sigma
// (std_e_m ... std_heading_deg, the same order without err_h_m). Numbers in
// shortest round-trip form, unknown values empty.
std::string ErrorSeriesCsv(const Alignment& alignment, const std::vector<TimeWindow>& outages);

// The report as one JSON object: reference_start_gps_s, alignment counters,
// "outages" (array), "outside" and "all" objects with the CSV's fields.
// Numbers with 17 significant digits, NaN and infinities as null.
std::string Json(const EvaluationReport& report);

// JSON building blocks: a quoted, escaped string ('"', '\\', control
// characters as \b \f \n \r \t or \u00XX; other bytes, UTF-8 included, as
// they are) and a number ("%.17g", null when not finite).
std::string JsonString(const std::string& text);
std::string JsonNumber(double value);

struct NamedReport {
  std::string name;  // column title ("soekf", "fs", ...)
  EvaluationReport report;
};
// Figure-11 style: rows = outages (plus "outside"), columns = solutions,
// cells "rmse_h / max_h" [m]. Every report must have the same outages;
// start_s and duration_s come from the first.
StatusOr<std::string> ComparisonMarkdown(const std::vector<NamedReport>& reports);

// Which 95% interval a Monte Carlo table shows (metrics.h, Interval).
enum class IntervalKind {
  kTMean,       // t-interval of the mean
  kPercentile,  // 2.5% / 97.5% empirical percentiles of the runs
};
// MarkdownTable's columns with cells "mean [lo, hi]"; the title line states
// the number of runs and the interval.
std::string MonteCarloMarkdown(const MonteCarloSummary& summary,
                               IntervalKind kind = IntervalKind::kTMean);

struct NamedSummary {
  std::string name;
  MonteCarloSummary summary;
};
// ComparisonMarkdown over Monte Carlo summaries: cells
// "rmse_h mean [lo, hi] / max_h mean [lo, hi]" [m].
StatusOr<std::string> MonteCarloComparisonMarkdown(
    const std::vector<NamedSummary>& summaries, IntervalKind kind = IntervalKind::kTMean);

}  // namespace bridgenav::evaluation

#endif  // BRIDGENAV_EVALUATION_REPORT_H_
