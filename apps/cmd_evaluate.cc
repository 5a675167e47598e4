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

namespace bridgenav::apps {
namespace {


Status ParseLeverArm(const std::string& text, Eigen::Vector3d* l_b) {
  std::vector<std::string_view> fields;
  io::SplitDelimited(text, ',', &fields);
  if (fields.size() != 3) {
    return Status::Error("--lever_arm_m: expected x,y,z [m], got '" + text + "'");
  }
  for (int k = 0; k < 3; ++k) {
    BRIDGENAV_RETURN_IF_ERROR(
        io::ParseDouble(fields[k], "--lever_arm_m", 0, "", &(*l_b)[k]));
  }
  return Status::Ok();
}

StatusOr<std::vector<TimeWindow>> Outages(double reference_start_t) {
  GnssData gnss;
  if (!FLAGS_gnss.empty()) {
    BRIDGENAV_ASSIGN_OR_RETURN(gnss, io::ReadGnssAnyFormat(FLAGS_gnss, FlagInputLog()));
  }
  if (FLAGS_outages.empty()) return DetectOutages(gnss, kMinOutageDurationS);  // none w/o GNSS
  BRIDGENAV_ASSIGN_OR_RETURN(const sim::OutageSchedule schedule,
                             sim::LoadOutageSchedule(FLAGS_outages));
  // Relative windows count from the first --gnss epoch, else the first reference epoch.
  return sim::AbsoluteWindows(
      schedule, gnss.samples.empty() ? reference_start_t : gnss.samples.front().t);
}

Status WriteIfRequested(const std::string& path, const std::string& content) {
  return path.empty() ? Status::Ok() : io::WriteFileAtomically(path, content);
}

Status Evaluate() {
  if (FLAGS_solution.empty() || FLAGS_reference.empty()) {
    return Status::Error("--solution and --reference are required");
  }
  evaluation::AlignmentOptions options;
  options.eval_rate_hz = FLAGS_eval_rate_hz;
  if (!FLAGS_lever_arm_m.empty()) {
    BRIDGENAV_RETURN_IF_ERROR(ParseLeverArm(FLAGS_lever_arm_m, &options.lever_arm_b_m));
  }
  BRIDGENAV_RETURN_IF_ERROR(options.Validate().WithContext("--eval_rate_hz"));
  BRIDGENAV_ASSIGN_OR_RETURN(const Trajectory solution,
                             io::ReadTrajectoryAnyFormat(FLAGS_solution, FlagInputLog()));
  BRIDGENAV_ASSIGN_OR_RETURN(
      const Trajectory reference,
      io::ReadTrajectoryAnyFormat(FLAGS_reference, FlagInputLog()));
  if (reference.empty()) return Status::Error(FLAGS_reference + ": no epochs");
  BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<TimeWindow> outages,
                             Outages(reference.front().state.t));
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
  BRIDGENAV_RETURN_IF_ERROR(WriteIfRequested(FLAGS_out_md, md));
  BRIDGENAV_RETURN_IF_ERROR(WriteIfRequested(FLAGS_out_json, evaluation::Json(report)));
  return WriteIfRequested(FLAGS_out_csv, evaluation::CsvTable(report));
}

int RunEvaluate() { return ExitCode("evaluate", Evaluate()); }

BRIDGENAV_SUBCOMMAND(Subcommand{
    "evaluate",
    "errors of a solution against a reference per GNSS outage (RMSE, max, end, recovery)",
    "bridgenav evaluate --solution traj.csv --reference reference.csv [--outages "
    "schedule.yaml | --gnss gnss.csv] [--lever_arm_m x,y,z] [--out_md F] [--out_json F] "
    "[--out_csv F] [--eval_rate_hz HZ]",
    "cmd_evaluate.cc",
    &RunEvaluate,
    {"solution", "reference", "gnss", "lever_arm_m", "outages", "eval_rate_hz", "strict_input"}});

}  // namespace
}  // namespace bridgenav::apps
