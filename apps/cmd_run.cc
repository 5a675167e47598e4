// bridgenav run: the navigation pipeline (online filter + outage smoother)
// on one drive, configured by a nested YAML (--run_config, core/run_config.h,
// docs/configuration.md) and flat flags that win over it. Thin: the
// configuration logic lives in core/run_config. --solution and --lever_arm_m
// are common flags (apps/common_flags.cc), shared with `evaluate`.
#include <gflags/gflags.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "apps/common_flags.h"
#include "apps/subcommand.h"
#include "core/conventions.h"
#include "core/imu_source.h"
#include "core/io/atomic_file.h"
#include "core/io/imu_input.h"
#include "core/io/readers.h"
#include "core/noise_model.h"
#include "core/outages.h"
#include "core/run_config.h"
#include "core/sensor_setup.h"
#include "core/time.h"
#include "core/units.h"
#include "evaluation/alignment.h"
#include "evaluation/metrics.h"
#include "evaluation/report.h"
#include "estimation/smoothed_navigation.h"
#include "filters/navigation.h"
#include "report/progress.h"
#include "sim/outages.h"

DEFINE_bool(print_config, false,
            "Print the effective configuration as YAML to stdout and exit 0");
DEFINE_string(
    imu_format, "",
    "IMU format, the same as --format (kept for older flat configs): csv | kfgins "
    "| drive0708 | columns | adis16405 [imu.format]");
DEFINE_string(init, "", "Initialisation: auto | static | moving | reference [init.mode]");
DEFINE_string(mounting_rpy_deg, "",
              "IMU mounting roll,pitch,yaw of the sensor in the body frame [deg] "
              "[sensor.mounting_rpy_deg]");
DEFINE_string(output_rate_hz, "",
              "Output trajectory rate [Hz]; 0 = IMU rate [output.rate_hz]");
DEFINE_string(debug_out, "", "Directory for debug outputs [output.debug_out]");
DEFINE_string(backend, "",
              "filter | outage-smoother (the filter, and a Ceres window over each GNSS "
              "outage) | full-smoother (offline, the whole drive) | rts (the filter + an RTS pass, "
              "the baseline) [smoother.backend]");

DEFINE_string(constraints, "",
              "Land-vehicle constraints: auto (the default: nhc,zupt,zaru, plus odo with "
              "--odometer) | nhc,zupt,zaru,odo (any subset) | none (docs/constraints.md) "
              "[constraints.enabled]");
DEFINE_string(odometer, "",
              "Odometer / wheel-speed CSV (docs/formats.md, odometer.csv), for the odo "
              "constraint [constraints.odometer_file]");

namespace bridgenav::apps {
namespace {

// Defaults < --run_config < flat flags (from --config or the command line).
StatusOr<RunConfig> EffectiveConfig() {
  RunConfig config;
  if (!FLAGS_run_config.empty()) {
    BRIDGENAV_ASSIGN_OR_RETURN(config, ReadRunConfig(FLAGS_run_config));
  }
  std::map<std::string, std::string> flat;
  for (const char* name : FlatSettingNames()) {
    gflags::CommandLineFlagInfo info;
    if (gflags::GetCommandLineFlagInfo(name, &info) && !info.is_default) {
      flat[name] = info.current_value;
    }
  }
  BRIDGENAV_RETURN_IF_ERROR(ApplyFlatSettings(flat, &config));
  BRIDGENAV_RETURN_IF_ERROR(config.Validate());
  return config;
}

// --debug_out: one row per GNSS epoch offered to the filter.
class GnssEpochCsv {
 public:
  Status Open(const std::string& dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) return Status::Error(dir + ": cannot create the debug directory: " + ec.message());
    BRIDGENAV_RETURN_IF_ERROR(out_.Open(dir + "/gnss_epochs.csv"));
    std::ostream& o = out_.stream();
    o << "# bridgenav run --debug_out: one row per GNSS epoch; innovation z = measured - "
         "predicted (ENU m, m/s), S = its predicted covariance diagonal, mu = R scales, "
         "eta = Q scale (FIS); bg, ba = total bias estimates after the update (body axes) "
         "with their 1-sigma std_*\n";
    o << "t_s,dim,accepted,reset,nis,gate";
    for (const char* n : {"z", "S", "mu"}) {
      for (const char* a : {"e", "n", "u", "ve", "vn", "vu"}) o << "," << n << "_" << a;
    }
    o << ",eta";
    for (const char* pre : {"", "std_"}) {
      for (const char* b : {"bg", "ba"}) {
        for (const char* a : {"x", "y", "z"}) {
          o << "," << pre << b << "_" << a << (b[1] == 'g' ? "_rad_per_s" : "_mps2");
        }
      }
    }
    o << "\n";
    return Status::Ok();
  }
  Status Append(const filters::GnssEpochRecord& r) {
    std::ostream& o = out_.stream();
    const filters::UpdateReport& u = *r.report;
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.3f", r.sample->t);
    o << buf << "," << u.dim << "," << (u.accepted ? 1 : 0) << "," << (u.reset ? 1 : 0) << ","
      << u.nis << "," << u.gate;
    for (int i = 0; i < 6; ++i) o << "," << (i < u.dim ? u.z[i] : std::nan(""));
    for (int i = 0; i < 6; ++i) o << "," << (i < u.dim ? u.S(i, i) : std::nan(""));
    for (int i = 0; i < 6; ++i) o << "," << (i < r.mu.size() ? r.mu[i] : std::nan(""));
    o << "," << r.eta;
    Eigen::Matrix<double, 6, 1> bias = Eigen::Matrix<double, 6, 1>::Constant(std::nan(""));
    Eigen::Matrix<double, 6, 1> bias_std = bias;
    if (r.filter != nullptr) {
      const NavState<double> x = r.filter->state();
      bias << x.bg, x.ba;
      bias_std = r.filter->covariance().diagonal().segment<6>(kBg).cwiseMax(0.0).cwiseSqrt();
    }
    for (int i = 0; i < 6; ++i) o << "," << bias[i];
    for (int i = 0; i < 6; ++i) o << "," << bias_std[i];
    o << "\n";
    return Status::Ok();
  }
  Status Commit() { return out_.Commit(); }

 private:
  io::AtomicFileWriter out_;
};

// The smoother's per-window summary CSV, and with --debug_out the Ceres
// report of every window.
class WindowSummaryFiles {
 public:
  Status Open(const std::string& csv_path, const std::string& debug_dir) {
    debug_dir_ = debug_dir;
    if (!csv_path.empty()) {
      BRIDGENAV_RETURN_IF_ERROR(csv_.Open(csv_path));
      csv_.stream() << estimation::WindowSummaryCsvHeader();
      csv_open_ = true;
    }
    if (!debug_dir.empty()) {
      BRIDGENAV_RETURN_IF_ERROR(debug_csv_.Open(debug_dir + "/smoother_windows.csv"));
      debug_csv_.stream() << estimation::WindowSummaryCsvHeader();
      BRIDGENAV_RETURN_IF_ERROR(reports_.Open(debug_dir + "/smoother_reports.txt"));
    }
    return Status::Ok();
  }
  Status Append(const estimation::WindowResult& r) {
    const std::string row = estimation::WindowSummaryCsvRow(index_, r);
    if (csv_open_) csv_.stream() << row;
    if (!debug_dir_.empty()) {
      debug_csv_.stream() << row;
      reports_.stream() << "=== window " << index_ << ": " << (r.ok ? "smoother" : "filter-fallback")
                        << (r.reason.empty() ? "" : " (" + r.reason + ")") << "\n"
                        << r.full_report << "\n";
    }
    ++index_;
    return Status::Ok();
  }
  Status Commit() {
    if (csv_open_) BRIDGENAV_RETURN_IF_ERROR(csv_.Commit());
    if (!debug_dir_.empty()) {
      BRIDGENAV_RETURN_IF_ERROR(debug_csv_.Commit());
      BRIDGENAV_RETURN_IF_ERROR(reports_.Commit());
    }
    return Status::Ok();
  }

 private:
  std::string debug_dir_;
  bool csv_open_ = false;
  io::AtomicFileWriter csv_, debug_csv_, reports_;
  int index_ = 0;
};

Status Run() {
  BRIDGENAV_ASSIGN_OR_RETURN(const RunConfig config, EffectiveConfig());
  if (FLAGS_print_config) {
    std::cout << RunConfigToYaml(config);
    return Status::Ok();
  }
  BRIDGENAV_RETURN_IF_ERROR(CheckRunInputs(config));
  BRIDGENAV_ASSIGN_OR_RETURN(const ImuNoiseModel noise, ReadNoiseModel(config.noise.model_file));
  BRIDGENAV_ASSIGN_OR_RETURN(filters::NavigationOptions options,
                             filters::NavigationOptionsFromConfig(config, noise));
  GnssEpochCsv debug;
  if (!config.output.debug_out.empty()) {
    BRIDGENAV_RETURN_IF_ERROR(debug.Open(config.output.debug_out));
    options.on_gnss_epoch = [&debug](const filters::GnssEpochRecord& r) { return debug.Append(r); };
  }
  BRIDGENAV_ASSIGN_OR_RETURN(GnssData gnss,
                             io::ReadGnssAnyFormat(config.gnss.file, FlagInputLog()));
  std::vector<OdometerSample> odometer;
  if (!config.constraints.odometer_file.empty()) {
    io::OdometerReadOptions read;
    read.distance_per_tick_m = config.constraints.odo_distance_per_tick_m;
    BRIDGENAV_ASSIGN_OR_RETURN(
        odometer, io::ReadOdometerCsv(config.constraints.odometer_file, read, FlagInputLog()));
    options.odometer = &odometer;
    if (!options.constraints.odo) {
      std::cerr << "warning: " << config.constraints.odometer_file
                << ": the odo constraint is off (--constraints ...,odo); the odometer is not "
                   "used\n";
    }
  }
  // The schedule's epochs cut before the filter sees them; the per-outage
  // table's windows: the schedule's and the record's own.
  BRIDGENAV_ASSIGN_OR_RETURN(
      const sim::CutOutages cut,
      sim::CutScheduledOutages(config.gnss.outages_file, kMinOutageDurationS, &gnss));
  if (cut.cut) {
    std::printf("%s: %d GNSS epochs cut in %zu outage windows, %d kept\n",
                config.gnss.outages_file.c_str(), cut.report.removed, cut.scheduled,
                cut.report.kept);
  }
  Trajectory reference;
  if (!config.init.reference_file.empty()) {
    BRIDGENAV_ASSIGN_OR_RETURN(
        reference,
        io::ReadTrajectoryAnyFormat(config.init.reference_file, FlagInputLog()));
  }
  // The project CSV streams; the other formats are read whole (their readers
  // need the record for the sequence policy).
  ImuData held;
  BRIDGENAV_ASSIGN_OR_RETURN(
      const std::unique_ptr<ImuSource> raw,
      io::OpenImuInput(config.imu, ImuFieldNames::kSchema, &held, FlagInputLog()));
  const SensorSetup sensor = MakeSensorSetup(config.sensor);
  MountedImuSource imu(raw.get(), sensor.C_bs, sensor.imu_time_offset_s);
  io::TrajectoryCsvWriter writer;
  BRIDGENAV_RETURN_IF_ERROR(writer.Open(config.output.file));
  estimation::SmoothedNavigationOptions smoothed =
      estimation::SmoothedOptionsFromConfig(config, options);
  WindowSummaryFiles windows;
  if (SolvesWindows(config.smoother.backend)) {
    BRIDGENAV_RETURN_IF_ERROR(
        windows.Open(config.smoother.summary_file, config.output.debug_out));
    smoothed.on_window = [&windows](const estimation::WindowResult& r) {
      return windows.Append(r);
    };
  }
  // Progress over the GNSS record's span (the IMU's is known only at its end).
  const double t_first_fix = gnss.samples.empty() ? 0.0 : gnss.samples.front().t;
  const double span_s = gnss.samples.empty() ? 1.0 : gnss.samples.back().t - t_first_fix;
  report::Progress progress("bridgenav run (GNSS span, s)", std::max(span_s, 1.0));
  BRIDGENAV_ASSIGN_OR_RETURN(
      const estimation::SmoothedNavigationSummary run,
      InFile(estimation::RunSmoothedNavigation(
                 smoothed, &imu, gnss.samples, reference.empty() ? nullptr : &reference,
                 [&writer, &progress, t_first_fix](const TrajectoryPoint& p) {
                   progress.Update(p.state.t - t_first_fix);
                   return writer.Append(p);
                 }),
             config.imu.file));
  progress.Finish();
  const filters::NavigationSummary& s = run.nav;
  BRIDGENAV_RETURN_IF_ERROR(writer.Commit());
  if (!config.output.debug_out.empty()) {
    BRIDGENAV_RETURN_IF_ERROR(debug.Commit());
    if (options.constraints.any()) {
      // The stationary intervals the detector found (ZUPT/ZARU applied there).
      io::AtomicFileWriter stationary;
      BRIDGENAV_RETURN_IF_ERROR(stationary.Open(config.output.debug_out + "/stationary.csv"));
      stationary.stream() << "# bridgenav run --debug_out: stationary intervals of the "
                             "detector (docs/constraints.md), GPS time\n"
                             "t_start_gps_s,t_end_gps_s,duration_s\n";
      char line[96];
      for (const auto& [t0, t1] : s.constraints.stationary) {
        std::snprintf(line, sizeof(line), "%.3f,%.3f,%.3f\n", t0, t1, t1 - t0);
        stationary.stream() << line;
      }
      BRIDGENAV_RETURN_IF_ERROR(stationary.Commit());
    }
  }
  if (SolvesWindows(config.smoother.backend)) BRIDGENAV_RETURN_IF_ERROR(windows.Commit());
  std::printf("%s: %s\n", ToString(config.filter.solution), s.init.description.c_str());
  if (options.filter.second_gm_states) {
    int axes = 0;
    for (int i = 0; i < 3; ++i) {
      axes += options.filter.noise.gyro[i].second_gm.has_value() +
              options.filter.noise.accel[i].second_gm.has_value();
    }
    std::printf("bias: the noise model's second 1GMP as filter states on %d of 6 axes "
                "(filter.second_gm_states)\n",
                axes);
  }
  std::printf("%.1f s navigated, %lld GNSS epochs, %lld GNSS updates, %lld rejected by the "
              "gate, %lld IMU gaps bridged -> %s (%lld epochs)\n",
              s.t_end - s.t_start, static_cast<long long>(s.filter.gnss_epochs),
              static_cast<long long>(s.filter.updates),
              static_cast<long long>(s.filter.rejected),
              static_cast<long long>(s.imu.gaps_bridged), config.output.file.c_str(),
              static_cast<long long>(writer.written()));
  if (options.constraints.any()) {
    const filters::ConstraintStats& c = s.constraints;
    std::printf("constraints %s: NHC %lld updates (%lld gated out), ZUPT %lld (%lld), ZARU "
                "%lld (%lld), odometer %lld (%lld); %zu stationary interval(s), %.1f s at rest\n",
                filters::ConstraintListName(options.constraints).c_str(),
                static_cast<long long>(c.nhc_updates), static_cast<long long>(c.nhc_rejected),
                static_cast<long long>(c.zupt_updates), static_cast<long long>(c.zupt_rejected),
                static_cast<long long>(c.zaru_updates), static_cast<long long>(c.zaru_rejected),
                static_cast<long long>(c.odo_updates), static_cast<long long>(c.odo_rejected),
                c.stationary.size(), c.stationary_s());
    if (options.filter.vehicle.mounting) {
      std::printf("residual mounting (filter states, at the end): pitch %.3f +- %.3f deg, "
                  "heading %.3f +- %.3f deg on top of the %s mounting\n",
                  RadToDeg(c.vehicle.mount_pitch), RadToDeg(c.vehicle_std[0]),
                  RadToDeg(c.vehicle.mount_yaw), RadToDeg(c.vehicle_std[1]),
                  options.constraints.auto_mounting ? "automatic" : "configured");
    }
    if (options.filter.vehicle.odometer_scale) {
      std::printf("odometer scale-factor error (at the end): %+.3f +- %.3f %%\n",
                  100.0 * c.vehicle.odo_scale, 100.0 * c.vehicle_std[2]);
    }
    if (options.constraints.auto_mounting) {
      if (c.mounting_t > 0.0) {
        std::printf("auto mounting at %s: body pitch %.2f +- %.2f deg, heading %.2f +- %.2f deg "
                    "in the vehicle frame (--mounting_rpy_deg 0,%.2f,%.2f applies it)\n",
                    FormatGpst(c.mounting_t).c_str(), RadToDeg(c.mounting_pitch),
                    RadToDeg(c.mounting_pitch_std), RadToDeg(c.mounting_yaw),
                    RadToDeg(c.mounting_yaw_std), RadToDeg(c.mounting_pitch),
                    RadToDeg(c.mounting_yaw));
      } else {
        std::cerr << "warning: auto mounting: not enough straight driving above 5 m/s ("
                  << options.constraints.auto_mounting_s << " s needed); no NHC applied\n";
      }
    }
  }
  if (config.smoother.backend == Backend::kRts) {
    std::printf("rts: %lld node(s), %d restart(s) at filter re-initialisations, %lld points "
                "smoothed (source=smoother)\n",
                static_cast<long long>(run.rts_nodes), run.rts_restarts,
                static_cast<long long>(run.smoothed_points));
  }
  if (SolvesWindows(config.smoother.backend)) {
    std::printf("%s: %d window(s), %d smoothed, %d kept the filter's segment "
                "(source=filter-fallback), %.2f s in the smoother\n",
                ToString(config.smoother.backend), run.windows, run.smoothed, run.fallbacks,
                run.solve_time_s);
    if (config.smoother.reinit_filter && config.smoother.backend == Backend::kOutageSmoother) {
      std::printf("outage-smoother: the filter continued from %d window end state(s) "
                  "(smoother.reinit_filter)\n",
                  run.reinits);
    }
    if (run.fallbacks > 0) {
      std::cerr << "warning: " << run.fallbacks << " smoother window(s) failed or were "
                << "rejected; the filter's output stands there (source=filter-fallback; "
                << "reasons in the window summary)\n";
    }
  }
  if (s.filter.resets > 0) {
    std::cerr << "warning: " << config.gnss.file << ": the filter diverged " << s.filter.resets
              << " time(s) (fixes rejected by the gate in a row) and was re-initialised from "
                 "the GNSS fix ("
              << s.filter.inflations
              << " of them after an outage by inflating its covariance, "
                 "filter.divergence_inflation_max); those output epochs have "
                 "source=filter-reset\n";
  }
  if (!reference.empty()) {
    // Per-outage errors against the reference.
    BRIDGENAV_ASSIGN_OR_RETURN(const Trajectory solution, io::ReadTrajectoryCsv(config.output.file));
    BRIDGENAV_ASSIGN_OR_RETURN(const evaluation::Alignment aligned,
                               evaluation::AlignToReference(solution, reference));
    BRIDGENAV_ASSIGN_OR_RETURN(const evaluation::EvaluationReport report,
                               evaluation::Evaluate(aligned, cut.outages));
    std::cout << evaluation::MarkdownTable(report);
  }
  return Status::Ok();
}

int RunRun() { return ExitCode("run", Run()); }

BRIDGENAV_SUBCOMMAND(Subcommand{
    "run",
    "navigate one drive: online filter (EKF/SOEKF/FIS) with the outage smoother",
    "bridgenav run [--run_config run.yaml] --imu imu.csv [--format F ...] "
    "--gnss gnss.pos --noise_model noise_model.yaml --out traj.csv [--solution fs] "
    "[--lever_arm_m x,y,z] "
    "[--outages schedule.yaml] [--reference ref.csv] [--backend filter|outage-smoother|"
    "full-smoother|rts] [--print_config]",
    "cmd_run.cc",
    &RunRun,
    {BRIDGENAV_IMU_INPUT_FLAGS, "gnss", "reference", "out", "solution", "lever_arm_m",
     "outages", "run_config", "noise_model"}});

}  // namespace
}  // namespace bridgenav::apps
