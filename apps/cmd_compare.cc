// bridgenav compare: the paper's solution comparison (Figures 11 and 15) over
// seeds of a simulated scenario, or once on user data. Thin: the per-drive
// work is compare/compare.h, the aggregation and the tables
// evaluation/comparison.h (docs/evaluation.md, section 5).
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "apps/common_flags.h"
#include "apps/subcommand.h"
#include "compare/compare.h"
#include "core/io/atomic_file.h"
#include "core/io/text_util.h"
#include "evaluation/comparison.h"
#include "identification/heap_tuning.h"
#include "report/comparison_report.h"
#include "report/html_document.h"
#include "report/progress.h"

DEFINE_int32(seeds, 1, "Number of seeds (simulated scenarios)");
DEFINE_int32(first_seed, 1,
             "First seed; the seeds are first_seed .. first_seed + seeds - 1");
DEFINE_string(
    solutions, "all",
    "Solutions: all, or a comma list of soekf, fs-acf2, fs-acf6, fs-mcov2/6/8, "
    "fs-yw2/6/8, fs-burg2/6/8, fs-ml, soekf-gm-true, ekf-true, ekf-rw-true, fs-true "
    "(or their table names, e.g. 'FS(BURG-ARP6)')");
DEFINE_int32(threads, 2,
             "Worker threads (solutions in parallel; identification over axes)");
DEFINE_double(static_duration_s, 7200.0,
              "Length of the simulated static log for the identification [s]");
DECLARE_string(odometer);  // apps/cmd_run.cc: user data for the +odo rows
DEFINE_string(static_imu, "",
              "User data: static IMU record for the identification, read with the same "
              "--format settings as --imu");
DEFINE_string(
    true_noise_model, "",
    "User data: noise model for the *-true baselines (else they are reported failed)");

DEFINE_string(
    interval, "t",
    "95% interval in the Markdown tables: t (t-interval of the mean) | percentile "
    "(2.5/97.5% of the seeds); CSV and JSON carry both");

namespace bridgenav::apps {
namespace {

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Commits the --report page (when opened) and says so.
Status CommitReport(io::AtomicFileWriter* file) {
  if (FLAGS_report.empty()) return Status::Ok();
  BRIDGENAV_RETURN_IF_ERROR(file->Commit());
  std::fprintf(stderr, "bridgenav compare: wrote %s\n", FLAGS_report.c_str());
  return Status::Ok();
}

Status Compare() {
  identification::KeepFreedMemoryInHeap();  // as `identify`
                                            // (identification/heap_tuning.h)
  const bool user_data = !FLAGS_imu.empty();
  gflags::CommandLineFlagInfo scenario_flag;
  gflags::GetCommandLineFlagInfo("scenario", &scenario_flag);
  if (user_data && !scenario_flag.is_default) {
    return Status::Error(
        "--scenario and --imu exclude each other (simulated or user data)");
  }
  // The IMU input flags describe the user's records (--imu, --static_imu).
  RunConfig::Imu imu_layout;
  if (user_data) {
    BRIDGENAV_ASSIGN_OR_RETURN(imu_layout, ImuSettingsFromFlags());
  } else {
    BRIDGENAV_RETURN_IF_ERROR(ImuFlagsNeedImu("the user's IMU records"));
  }
  if (!user_data && FLAGS_scenario != "freeway" && FLAGS_scenario != "freeway-v1" &&
      FLAGS_scenario != "downtown") {
    return identification::FieldError(
        "scenario", "expected freeway, freeway-v1 or downtown, got '" + FLAGS_scenario + "'");
  }
  if (FLAGS_interval != "t" && FLAGS_interval != "percentile") {
    return identification::FieldError(
        "interval", "expected t or percentile, got '" + FLAGS_interval + "'");
  }
  const evaluation::IntervalKind interval = FLAGS_interval == "t"
                                                ? evaluation::IntervalKind::kTMean
                                                : evaluation::IntervalKind::kPercentile;
  if (FLAGS_seeds < 1 || FLAGS_first_seed < 0) {
    return identification::FieldError("seeds", "need --seeds >= 1 and --first_seed >= 0");
  }
  BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<compare::SolutionSpec> solutions,
                             compare::ParseSolutionList(FLAGS_solutions));
  compare::CompareOptions options;
  if (!FLAGS_run_config.empty()) {
    BRIDGENAV_ASSIGN_OR_RETURN(options.config, ReadRunConfig(FLAGS_run_config));
  }
  if (!FLAGS_lever_arm_m.empty()) {
    BRIDGENAV_RETURN_IF_ERROR(
        ApplyFlatSettings({{"lever_arm_m", FLAGS_lever_arm_m}}, &options.config));
  }
  options.alignment.eval_rate_hz = FLAGS_eval_rate_hz;
  options.threads = FLAGS_threads;
  std::optional<compare::SimulationSetup> setup;
  if (!user_data) {
    BRIDGENAV_ASSIGN_OR_RETURN(sim::Scenario scenario,
                               sim::ScenarioByName(FLAGS_scenario, 0, 0));
    setup.emplace(std::move(scenario));
    setup->static_duration_s = FLAGS_static_duration_s;
    options.config = compare::SimulationRunConfig(options.config, *setup);
  }
  BRIDGENAV_RETURN_IF_ERROR(options.Validate());
  LOG(INFO) << "solutions: " << FLAGS_solutions << "; effective run configuration:\n"
            << RunConfigToYaml(options.config);
  // Every output appears together after the last seed, or none (a bad --out
  // fails here, before the work).
  io::StagedDirectory staged;
  if (!FLAGS_out.empty()) BRIDGENAV_RETURN_IF_ERROR(staged.Open(FLAGS_out));
  io::AtomicFileWriter report_file;  // --report: opened now, a bad path fails before the work
  if (!FLAGS_report.empty()) BRIDGENAV_RETURN_IF_ERROR(report_file.Open(FLAGS_report));

  std::vector<evaluation::SolutionRuns> runs(solutions.size());
  for (size_t k = 0; k < solutions.size(); ++k) runs[k].name = solutions[k].name;
  std::vector<int> seeds;
  std::vector<std::vector<std::optional<ImuNoiseModel>>> models;  // per seed
  std::vector<std::vector<std::vector<compare::SmootherWindowRow>>> windows;  // per seed
  std::optional<ImuNoiseModel> true_noise;
  const int n = user_data ? 1 : FLAGS_seeds;
  // Progress: per seed the data, the identification (when needed) and each solution.
  const int steps_per_seed =
      1 + (compare::NeedsIdentification(solutions) ? 1 : 0) + static_cast<int>(solutions.size());
  report::Progress progress("bridgenav compare", static_cast<double>(n * steps_per_seed));
  options.on_step_done = [&progress](const std::string& step) { progress.Step(step); };
  for (int i = 0; i < n; ++i) {
    const int seed = FLAGS_first_seed + i;  // simulated scenarios only
    const auto t0 = std::chrono::steady_clock::now();
    compare::DriveData drive;
    if (user_data) {
      BRIDGENAV_ASSIGN_OR_RETURN(
          drive,
          compare::LoadDrive({FLAGS_imu, FLAGS_gnss, FLAGS_reference, FLAGS_static_imu,
                              FLAGS_outages, FLAGS_true_noise_model, FLAGS_odometer},
                             imu_layout, ImuFieldNames::kFlags, FlagInputLog()));
    } else {
      drive = compare::SimulateDrive(*setup, static_cast<uint64_t>(seed),
                                     compare::NeedsIdentification(solutions));
    }
    const double t_data = Since(t0);
    progress.Step(user_data ? "data read" : "seed " + std::to_string(seed) + " simulated");
    BRIDGENAV_ASSIGN_OR_RETURN(const compare::DriveResult r,
                               compare::CompareOnDrive(drive, solutions, options));
    for (size_t k = 0; k < solutions.size(); ++k) runs[k].runs.push_back(r.runs[k]);
    models.push_back(r.noise_models);
    windows.push_back(r.windows);
    true_noise = drive.true_noise;
    if (!user_data) seeds.push_back(seed);
    char line[160];
    std::snprintf(line, sizeof(line),
                  "bridgenav compare: %s %d/%d: data %.1f s, identify + %zu solutions %.1f s",
                  user_data ? "drive" : "seed", i + 1, n, t_data, solutions.size(),
                  Since(t0) - t_data);
    progress.Message(line);
  }
  progress.Finish();
  BRIDGENAV_ASSIGN_OR_RETURN(
      const evaluation::ComparisonSummary summary,
      evaluation::SummarizeComparison(runs, compare::kBaselineName, seeds));
  const std::string what = user_data ? FLAGS_imu
                                     : FLAGS_scenario + ", seeds " +
                                           std::to_string(FLAGS_first_seed) + "-" +
                                           std::to_string(FLAGS_first_seed + n - 1);
  std::string md = evaluation::ComparisonMarkdown(summary, what, interval);
  const std::string ratio_md = compare::SmootherRatioMarkdown(solutions, runs, seeds);
  if (!ratio_md.empty()) md += "\n" + ratio_md;
  const std::string beta_md = compare::SmootherBetaMarkdown(solutions, windows, true_noise);
  if (!beta_md.empty()) md += "\n" + beta_md;
  std::cout << md << std::flush;
  if (!FLAGS_report.empty()) {
    report::HtmlDocument doc("bridgenav compare: " + what);
    report::AppendComparisonSections(summary, what, interval, &doc);
    if (!ratio_md.empty()) doc.Markdown(ratio_md);
    if (!beta_md.empty()) doc.Markdown(beta_md);
    report_file.stream() << doc.Html();
  }
  if (FLAGS_out.empty()) return CommitReport(&report_file);
  const std::string extra = "\"data\": " + evaluation::JsonString(what);
  BRIDGENAV_RETURN_IF_ERROR(io::WriteFileAtomically(staged.Path("compare.md"), md));
  BRIDGENAV_RETURN_IF_ERROR(io::WriteFileAtomically(staged.Path("summary.csv"),
                                                    evaluation::ComparisonCsv(summary)));
  BRIDGENAV_RETURN_IF_ERROR(
      io::WriteFileAtomically(staged.Path("runs.csv"), evaluation::RunsCsv(runs, seeds)));
  BRIDGENAV_RETURN_IF_ERROR(io::WriteFileAtomically(
      staged.Path("compare.json"), evaluation::ComparisonJson(summary, extra)));
  BRIDGENAV_RETURN_IF_ERROR(
      io::WriteFileAtomically(staged.Path("noise_models.csv"),
                              compare::NoiseModelsCsv(solutions, seeds, models)));
  BRIDGENAV_RETURN_IF_ERROR(io::WriteFileAtomically(
      staged.Path("smoother_windows.csv"),
      compare::SmootherWindowsCsv(solutions, user_data ? std::vector<int>{0} : seeds, windows,
                                  true_noise)));
  BRIDGENAV_RETURN_IF_ERROR(staged.CommitAll());
  BRIDGENAV_RETURN_IF_ERROR(CommitReport(&report_file));
  std::fprintf(stderr,
               "bridgenav compare: wrote compare.md, summary.csv, runs.csv, "
               "compare.json, noise_models.csv, smoother_windows.csv in %s\n",
               FLAGS_out.c_str());
  return Status::Ok();
}

int RunCompare() { return ExitCode("compare", Compare()); }

BRIDGENAV_SUBCOMMAND(Subcommand{
    "compare",
    "the paper's twelve solutions and the baselines over "
    "seeds: per-outage tables with intervals",
    "bridgenav compare --scenario freeway|freeway-v1|downtown --seeds N "
    "[--first_seed S] [--solutions "
    "list] [--out DIR] [--report compare.html] [--threads 2] [--run_config run.yaml] "
    "| --imu F [--format F ...] --gnss F --reference F "
    "--static_imu F [--outages S.yaml] [--true_noise_model "
    "nm.yaml] [--lever_arm_m x,y,z]",
    "cmd_compare.cc",
    &RunCompare,
    {BRIDGENAV_IMU_INPUT_FLAGS, "out", "scenario", "run_config", "gnss", "reference",
     "outages", "lever_arm_m", "eval_rate_hz", "report"}});

}  // namespace
}  // namespace bridgenav::apps
