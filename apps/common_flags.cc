#include "apps/common_flags.h"

#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "core/io/imu_input.h"
#include "core/io/readers.h"
#include "core/io/text_util.h"
#include "core/run_config.h"
#include "sim/outages.h"

DEFINE_string(out, "", "Output file or directory (meaning per subcommand)");
DEFINE_string(config, "",
              "YAML file of flag values for this subcommand (keys = flag names, which carry their "
              "units; sequences join with commas; the command line wins; unknown keys are errors)");
DEFINE_int32(seed, 1, "Random seed (same input + same seed = same output)");
DEFINE_string(
    imu, "",
    "IMU file (format per --format; project CSV by default, see docs/formats.md) "
    "[imu.file]");
DEFINE_string(gnss, "", "GNSS solution file by extension: .pos RTKLIB, .nmea NMEA 0183, else project CSV");
DEFINE_string(reference, "",
              "Reference trajectory by extension: .pos RTKLIB, .nav KF-GINS truth, .asc/.log/.gps "
              "NovAtel SPAN INSPVA(X)A, else project CSV");
DEFINE_int32(kfgins_gnss_columns, 0,
             "KF-GINS gnss.txt layout: 13 (with velocity, KF-GINS order), 7 (position only) or "
             "0 = 13 when every epoch has a velocity, else 7");
// The IMU input flags: every IMU-reading subcommand takes them, and each is
// the run-config key in brackets (core/run_config.h, ApplyFlatSettings); the
// defaults are the schema's.
DEFINE_string(
    format, "",
    "Format of --imu: csv (project CSV, default) | kfgins (--gps_week) | drive0708 "
    "(--tag) | columns (any column CSV: --columns_*, --gps_week, --imu_time_tag, "
    "--imu_axes) | adis16405 [imu.format]");
DEFINE_string(
    tag, "",
    "drive0708 IMU: RTKLIB .tag time-tag file (default: <imu>.tag) [imu.tag_file]");
DEFINE_int32(
    gps_week, -1,
    "GPS week of seconds-of-week time stamps: --format kfgins (required), or --format "
    "columns whose time column is seconds of week (-1 = absolute GPS seconds) "
    "[imu.gps_week]");
DEFINE_double(
    rate, 0.0,
    "Sample rate of the IMU record [Hz]; required by --format columns/adis16405 "
    "without a time column, else checked against the time stamps (1 %) [imu.rate_hz]");
DEFINE_string(columns_gyro, "0,1,2",
              "--format columns: 0-based gyro x,y,z columns [imu.columns_gyro]");
DEFINE_string(columns_acc, "3,4,5",
              "--format columns: 0-based accelerometer x,y,z columns [imu.columns_acc]");
DEFINE_string(columns_gyro_unit, "dps",
              "--format columns: gyro unit dps | rad_per_s [imu.columns_gyro_unit]");
DEFINE_string(columns_acc_unit, "g",
              "--format columns: accelerometer unit g | mps2 [imu.columns_acc_unit]");
DEFINE_int32(columns_header_lines, 1,
             "--format columns: lines before the data [imu.columns_header_lines]");
DEFINE_int32(columns_time, -1,
             "--format columns: 0-based time column, -1 = none (rows at --rate) "
             "[imu.columns_time]");
DEFINE_double(columns_time_unit_s, 1.0,
              "--format columns: seconds per unit of the time column (0.001 for ms) "
              "[imu.columns_time_unit_s]");
DEFINE_string(columns_delimiter, ",",
              "--format columns: field delimiter , | ; | tab | space "
              "[imu.columns_delimiter]");
DEFINE_string(
    imu_time_tag, "end",
    "--format columns/adis16405: the time stamp names the end (end, the project's "
    "convention) or the start (start) of the sample's interval [imu.time_tag]");
DEFINE_string(
    imu_axes, "",
    "--format columns/adis16405: sensor axis and sign for body x,y,z (right, forward, "
    "up), e.g. y,x,-z for a forward-right-down IMU; empty = the sensor is RFU "
    "[imu.axes]");
DEFINE_string(solution, "",
              "run: estimator fs (FIS-SOEKF) | soekf | soekf-gm | ekf | ekf-rw "
              "[filter.solution]; evaluate: the solution trajectory file (formats as --reference)");
DEFINE_string(lever_arm_m, "",
              "Lever arm x,y,z in the body frame right,forward,up [m]; run: GNSS antenna from "
              "the IMU [sensor.lever_arm_m]; evaluate: reference point from the solution point");
DEFINE_string(outages, "",
              "GNSS outage schedule YAML (docs/simulator.md, the outages.yaml of simulate); "
              "relative windows count from the first --gnss epoch (evaluate without --gnss: the "
              "first reference epoch); run: its epochs are cut from the GNSS input and its "
              "windows give the per-outage table [gnss.outages_file]; evaluate: the windows "
              "of the per-outage metrics");
DEFINE_string(run_config, "",
              "Nested run-configuration YAML (docs/configuration.md); run: the flags win over "
              "it; compare: the filter settings of every solution");
DEFINE_string(noise_model, "",
              "IMU noise-model YAML written by `bridgenav identify`; run: the filter's model "
              "[noise.model_file]; report: its Allan deviation, terms and autocorrelation");
DEFINE_string(report, "",
              "Also write a self-contained HTML page with plots to this file (identify: Allan "
              "deviation, autocovariance, Table 2; compare: the Figure-11 panels); "
              "docs/report.md");
DEFINE_double(eval_rate_hz, 10.0, "Evaluation rate [Hz]; 0 = every solution epoch");
DEFINE_string(scenario, "freeway",
              "Scenario: freeway | freeway-v1 | downtown | static (compare: freeway | freeway-v1 | "
              "downtown); freeway-v1 is the first freeway geometry (docs/simulator.md)");

DEFINE_bool(
    strict_input, false,
    "Treat skipped input (a wrong checksum or CRC, a truncated last line, line noise, "
    "dropped duplicate or out-of-order IMU rows) as an error instead of a warning");

namespace bridgenav::apps {

io::InputLog* FlagInputLog() {
  static io::InputLog* const log = [] {
    auto* l = new io::InputLog(FLAGS_strict_input);
    l->set_listener([](const std::string& m) { std::cerr << "warning: " << m << "\n"; });
    return l;
  }();
  return log;
}

StatusOr<RunConfig::Imu> ImuSettingsFromFlags() {
  std::map<std::string, std::string> flat;
  std::vector<const char*> names = {"imu"};
  names.insert(names.end(), ImuInputFlagNames().begin(), ImuInputFlagNames().end());
  for (const char* name : names) {
    gflags::CommandLineFlagInfo info;
    if (gflags::GetCommandLineFlagInfo(name, &info) && !info.is_default) {
      flat[name] = info.current_value;
    }
  }
  RunConfig config;
  BRIDGENAV_RETURN_IF_ERROR(ApplyFlatSettings(flat, &config));
  return config.imu;
}

Status ImuFlagsNeedImu(const std::string& why) {
  for (const char* name : ImuInputFlagNames()) {
    gflags::CommandLineFlagInfo info;
    if (gflags::GetCommandLineFlagInfo(name, &info) && !info.is_default) {
      return Status::Error(std::string("field '") + name + "': describes " + why +
                           ": needs --imu");
    }
  }
  return Status::Ok();
}

StatusOr<ImuData> ReadImuFromFlags() {
  BRIDGENAV_ASSIGN_OR_RETURN(const RunConfig::Imu imu, ImuSettingsFromFlags());
  return io::ReadImuInput(imu, ImuFieldNames::kFlags, FlagInputLog());
}

StatusOr<std::unique_ptr<ImuSource>> OpenImuFromFlags(ImuData* held, io::InputLog* log) {
  BRIDGENAV_ASSIGN_OR_RETURN(const RunConfig::Imu imu, ImuSettingsFromFlags());
  return io::OpenImuInput(imu, ImuFieldNames::kFlags, held,
                          log != nullptr ? log : FlagInputLog());
}

void PrintInputSummary() {
  for (const std::string& line : FlagInputLog()->Summary()) {
    std::cerr << "warning: " << line << "\n";
  }
}

Status ParseLeverArmFlag(const std::string& text, Eigen::Vector3d* l_b) {
  std::vector<std::string_view> fields;
  io::SplitDelimited(text, ',', &fields);
  if (fields.size() != 3) {
    return Status::Error("--lever_arm_m: expected x,y,z [m], got '" + text + "'");
  }
  for (int k = 0; k < 3; ++k) {
    BRIDGENAV_RETURN_IF_ERROR(io::ParseDouble(fields[k], "--lever_arm_m", 0, "", &(*l_b)[k]));
  }
  return Status::Ok();
}

StatusOr<std::vector<TimeWindow>> OutagesFromFlags(double reference_start_t, GnssData* gnss) {
  if (!FLAGS_gnss.empty()) {
    BRIDGENAV_ASSIGN_OR_RETURN(*gnss, io::ReadGnssAnyFormat(FLAGS_gnss, FlagInputLog()));
  }
  if (FLAGS_outages.empty()) return DetectOutages(*gnss, kMinOutageDurationS);  // none w/o GNSS
  BRIDGENAV_ASSIGN_OR_RETURN(const sim::OutageSchedule schedule,
                             sim::LoadOutageSchedule(FLAGS_outages));
  // Relative windows count from the first --gnss epoch, else the first reference epoch.
  return sim::AbsoluteWindows(
      schedule, gnss->samples.empty() ? reference_start_t : gnss->samples.front().t);
}

int Fail(const char* subcommand, const Status& status) {
  std::cerr << "bridgenav " << subcommand << ": " << status.message() << "\n";
  return 1;
}

}  // namespace bridgenav::apps
