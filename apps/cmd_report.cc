// bridgenav report: one self-contained HTML page (inline SVG) of one or more
// solutions against a reference, with the GNSS epochs and outages, the
// filter internals of `run --debug_out`, and a noise model
// (docs/report.md). Thin: the page is built by report/.
#include <gflags/gflags.h>

#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "apps/common_flags.h"
#include "apps/subcommand.h"
#include "core/io/atomic_file.h"
#include "core/io/readers.h"
#include "core/io/text_util.h"
#include "core/noise_model.h"
#include "identification/pipeline.h"
#include "report/csv_table.h"
#include "report/html_document.h"
#include "report/navigation_report.h"
#include "report/noise_report.h"

DEFINE_string(names, "",
              "report: legend names of the --solution files, comma-separated in their order "
              "(default: the file names)");
DEFINE_string(debug_dirs, "",
              "report: `run --debug_out` directories of the --solution files, comma-separated "
              "in their order (an empty entry: none)");
DEFINE_string(allan_curves, "",
              "report: identify's Allan CSV (<table stem>_allan.csv), drawn with --noise_model");
DEFINE_string(title, "bridgenav report", "report: page title");

namespace bridgenav::apps {
namespace {

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  if (text.empty()) return out;
  std::vector<std::string_view> fields;
  io::SplitDelimited(text, ',', &fields);
  for (std::string_view f : fields) out.emplace_back(f);
  return out;
}

// Every --solution value in command-line order: the flag may be repeated
// (gflags keeps only the last) and each value may be a comma list.
std::vector<std::string> SolutionFiles() {
  std::vector<std::string> files;
  const std::vector<std::string>& argv = gflags::GetArgvs();
  for (size_t i = 1; i < argv.size(); ++i) {
    std::string value;
    for (const char* prefix : {"--solution=", "-solution="}) {
      if (argv[i].rfind(prefix, 0) == 0) value = argv[i].substr(std::string(prefix).size());
    }
    if ((argv[i] == "--solution" || argv[i] == "-solution") && i + 1 < argv.size()) {
      value = argv[++i];
    }
    for (const std::string& f : SplitList(value)) files.push_back(f);
  }
  // From --config (not on the command line): the flag's value.
  if (files.empty()) files = SplitList(FLAGS_solution);
  return files;
}

std::string BaseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

Status Report() {
  if (FLAGS_out.empty()) return Status::Error("--out report.html is required");
  const std::vector<std::string> files = SolutionFiles();
  if (files.empty() && FLAGS_noise_model.empty()) {
    return Status::Error("nothing to report: give --solution and --reference, and/or "
                         "--noise_model");
  }
  if (!files.empty() && FLAGS_reference.empty()) {
    return Status::Error("--solution needs --reference (the errors are against it)");
  }
  const std::vector<std::string> names = SplitList(FLAGS_names);
  const std::vector<std::string> debug = SplitList(FLAGS_debug_dirs);
  if (!names.empty() && names.size() != files.size()) {
    return identification::FieldError(
        "names", std::to_string(names.size()) + " names for " + std::to_string(files.size()) +
                     " --solution files");
  }
  if (debug.size() > files.size()) {
    return identification::FieldError(
        "debug_dirs", std::to_string(debug.size()) + " directories for " +
                          std::to_string(files.size()) + " --solution files");
  }
  if (!FLAGS_allan_curves.empty() && FLAGS_noise_model.empty()) {
    return identification::FieldError("allan_curves", "needs --noise_model");
  }
  report::HtmlDocument doc(FLAGS_title);
  if (!files.empty()) {
    report::NavigationReportInput in;
    in.alignment.eval_rate_hz = FLAGS_eval_rate_hz;
    if (!FLAGS_lever_arm_m.empty()) {
      BRIDGENAV_RETURN_IF_ERROR(ParseLeverArmFlag(FLAGS_lever_arm_m, &in.alignment.lever_arm_b_m));
    }
    BRIDGENAV_RETURN_IF_ERROR(in.alignment.Validate().WithContext("--eval_rate_hz"));
    BRIDGENAV_ASSIGN_OR_RETURN(in.reference,
                               io::ReadTrajectoryAnyFormat(FLAGS_reference, FlagInputLog()));
    if (in.reference.size() < 2) {
      return Status::Error(FLAGS_reference + ": the reference needs at least 2 epochs");
    }
    in.reference_name = BaseName(FLAGS_reference);
    BRIDGENAV_ASSIGN_OR_RETURN(in.outages,
                               OutagesFromFlags(in.reference.front().state.t, &in.gnss));
    for (size_t k = 0; k < files.size(); ++k) {
      report::ReportSolution s;
      s.name = names.empty() ? BaseName(files[k]) : names[k];
      BRIDGENAV_ASSIGN_OR_RETURN(s.trajectory,
                                 io::ReadTrajectoryAnyFormat(files[k], FlagInputLog()));
      if (k < debug.size()) s.debug_dir = debug[k];
      in.solutions.push_back(std::move(s));
    }
    BRIDGENAV_RETURN_IF_ERROR(report::AppendNavigationSections(in, &doc));
  }
  if (!FLAGS_noise_model.empty()) {
    BRIDGENAV_ASSIGN_OR_RETURN(const ImuNoiseModel model, ReadNoiseModel(FLAGS_noise_model));
    std::optional<report::CsvTable> curves;
    if (!FLAGS_allan_curves.empty()) {
      BRIDGENAV_ASSIGN_OR_RETURN(curves, report::CsvTable::Read(FLAGS_allan_curves));
    }
    BRIDGENAV_RETURN_IF_ERROR(report::AppendNoiseModelSections(
        model, BaseName(FLAGS_noise_model), curves ? &*curves : nullptr, &doc));
  }
  BRIDGENAV_RETURN_IF_ERROR(io::WriteFileAtomically(FLAGS_out, doc.Html()));
  std::fprintf(stderr, "bridgenav report: wrote %s\n", FLAGS_out.c_str());
  return Status::Ok();
}

int RunReport() { return ExitCode("report", Report()); }

BRIDGENAV_SUBCOMMAND(Subcommand{
    "report",
    "one self-contained HTML page with plots: maps, errors, outages, NEES, filter "
    "internals, noise model",
    "bridgenav report --solution A.csv [--solution B.csv ...] --reference ref.csv "
    "[--gnss gnss.csv] [--outages schedule.yaml] [--names a,b] [--debug_dirs dA,dB] "
    "[--noise_model model.yaml [--allan_curves table2_allan.csv]] [--lever_arm_m x,y,z] "
    "--out report.html",
    "cmd_report.cc",
    &RunReport,
    {"solution", "reference", "gnss", "outages", "noise_model", "out", "lever_arm_m",
     "eval_rate_hz"}});

}  // namespace
}  // namespace bridgenav::apps
