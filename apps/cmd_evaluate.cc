// bridgenav evaluate: a solution against a reference per GNSS outage; Markdown to
// stdout, files on request. Thin: the work is in evaluation/ (docs/evaluation.md).
#include <gflags/gflags.h>

#include <Eigen/Core>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/common_flags.h"
#include "apps/subcommand.h"
#include "core/io/atomic_file.h"
#include "core/io/readers.h"
#include "core/io/text_util.h"
#include "core/outages.h"
#include "evaluation/alignment.h"
#include "evaluation/metrics.h"
#include "evaluation/report.h"
#include "sim/outages.h"

DEFINE_string(out_md, "", "Write the Markdown table to this file");
DEFINE_string(out_json, "", "Write the report as JSON to this file");
DEFINE_string(out_csv, "", "Write the report as CSV to this file");
DEFINE_string(out_errors, "",
              "Write every evaluated epoch's errors and the solution's 1-sigma as CSV to this "
              "file (a time series; docs/evaluation.md)");

namespace bridgenav::apps {
namespace {


// Writes make()'s text to path; make runs only when a path was given (the
// error series has a row per evaluated epoch).
template <typename Make>
Status WriteIfRequested(const std::string& path, const Make& make) {
  return path.empty() ? Status::Ok() : io::WriteFileAtomically(path, make());
}

Status Evaluate() {
  if (FLAGS_solution.empty() || FLAGS_reference.empty()) {
    return Status::Error("--solution and --reference are required");
  }
  evaluation::AlignmentOptions options;
  options.eval_rate_hz = FLAGS_eval_rate_hz;
  if (!FLAGS_lever_arm_m.empty()) {
    BRIDGENAV_RETURN_IF_ERROR(ParseLeverArmFlag(FLAGS_lever_arm_m, &options.lever_arm_b_m));
  }
  BRIDGENAV_RETURN_IF_ERROR(options.Validate().WithContext("--eval_rate_hz"));
  BRIDGENAV_ASSIGN_OR_RETURN(const Trajectory solution,
                             io::ReadTrajectoryAnyFormat(FLAGS_solution, FlagInputLog()));
  BRIDGENAV_ASSIGN_OR_RETURN(
      const Trajectory reference,
      io::ReadTrajectoryAnyFormat(FLAGS_reference, FlagInputLog()));
  if (reference.empty()) return Status::Error(FLAGS_reference + ": no epochs");
  GnssData gnss;
  BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<TimeWindow> outages,
                             OutagesFromFlags(reference.front().state.t, &gnss));
  BRIDGENAV_ASSIGN_OR_RETURN(
      const evaluation::Alignment alignment,
      evaluation::AlignToReference(solution, reference, options)
          .WithContext(FLAGS_solution + " against " + FLAGS_reference));
  if (alignment.epochs.empty()) {
    return Status::Error(FLAGS_solution + ": no epoch inside the reference's time span");
  }
  BRIDGENAV_ASSIGN_OR_RETURN(const evaluation::EvaluationReport report,
                             evaluation::Evaluate(alignment, outages));
  const std::string md = evaluation::MarkdownTable(report);
  auto ll = [](int64_t v) { return static_cast<long long>(v); };
  std::printf(
      "%zu epochs evaluated of %lld (outside the reference %lld, thinned %lld, in "
      "reference gaps %lld), %zu outages\n\n%s",
      alignment.epochs.size(), ll(report.solution_epochs), ll(report.outside_reference),
      ll(report.thinned), ll(report.skipped_reference_gap), outages.size(), md.c_str());
  BRIDGENAV_RETURN_IF_ERROR(WriteIfRequested(FLAGS_out_md, [&] { return md; }));
  BRIDGENAV_RETURN_IF_ERROR(
      WriteIfRequested(FLAGS_out_json, [&] { return evaluation::Json(report); }));
  BRIDGENAV_RETURN_IF_ERROR(
      WriteIfRequested(FLAGS_out_csv, [&] { return evaluation::CsvTable(report); }));
  return WriteIfRequested(FLAGS_out_errors,
                          [&] { return evaluation::ErrorSeriesCsv(alignment, outages); });
}

int RunEvaluate() { return ExitCode("evaluate", Evaluate()); }

BRIDGENAV_SUBCOMMAND(Subcommand{
    "evaluate",
    "errors of a solution against a reference per GNSS outage (RMSE, max, end, recovery)",
    "bridgenav evaluate --solution traj.csv --reference reference.csv [--outages "
    "schedule.yaml | --gnss gnss.csv] [--lever_arm_m x,y,z] [--out_md F] [--out_json F] "
    "[--out_csv F] [--out_errors F] [--eval_rate_hz HZ]",
    "cmd_evaluate.cc",
    &RunEvaluate,
    {"solution", "reference", "gnss", "lever_arm_m", "outages", "eval_rate_hz", "strict_input"}});

}  // namespace
}  // namespace bridgenav::apps
