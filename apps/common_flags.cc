#include "apps/common_flags.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>

#include "core/io/readers.h"

DEFINE_string(out, "", "Output file or directory (meaning per subcommand)");
DEFINE_string(config, "",
              "YAML file of flag values for this subcommand (keys = flag names, which carry their "
              "units; sequences join with commas; the command line wins; unknown keys are errors)");
DEFINE_int32(seed, 1, "Random seed (same input + same seed = same output)");
DEFINE_string(imu, "", "IMU file (format per --format; project CSV by default, see docs/formats.md)");
DEFINE_string(gnss, "", "GNSS solution file by extension: .pos RTKLIB, .nmea NMEA 0183, else project CSV");
DEFINE_string(reference, "",
              "Reference trajectory by extension: .pos RTKLIB, .nav KF-GINS truth, .asc/.log/.gps "
              "NovAtel SPAN INSPVA(X)A, else project CSV");
DEFINE_int32(kfgins_gnss_columns, 0,
             "KF-GINS gnss.txt layout: 13 (with velocity, KF-GINS order), 7 (position only) or "
             "0 = 13 when every epoch has a velocity, else 7");
DEFINE_string(
    format, "",
    "Format of --imu: csv (project CSV, default) | kfgins (--gps_week) | drive0708 "
    "(--tag) | columns (any column CSV: --columns_*, --imu_time_tag, --imu_axes) | "
    "adis16405");
DEFINE_string(tag, "", "drive0708 IMU: RTKLIB .tag time-tag file (default: <imu>.tag)");
DEFINE_int32(
    gps_week, -1,
    "GPS week of seconds-of-week time stamps: --format kfgins, or --format columns "
    "whose time column is seconds of week (-1 = absolute GPS seconds)");
DEFINE_double(
    rate, 0.0,
    "Sample rate of the IMU record [Hz]; required for --format columns/adis16405 "
    "without a time column, else checked against the time stamps (1 %)");
DEFINE_string(columns_gyro, "0,1,2", "--format columns: 0-based gyro x,y,z columns");
DEFINE_string(columns_acc, "3,4,5",
              "--format columns: 0-based accelerometer x,y,z columns");
DEFINE_string(columns_gyro_unit, "dps", "--format columns: gyro unit dps | rad_per_s");
DEFINE_string(columns_acc_unit, "g", "--format columns: accelerometer unit g | mps2");
DEFINE_int32(columns_header_lines, 1, "--format columns: lines before the data");
DEFINE_int32(columns_time, -1,
             "--format columns: 0-based time column, -1 = none (rows at --rate)");
DEFINE_double(columns_time_unit_s, 1.0,
              "--format columns: seconds per unit of the time column (0.001 for ms)");
DEFINE_string(columns_delimiter, ",",
              "--format columns: field delimiter , | ; | tab | space");
DEFINE_string(
    imu_time_tag, "end",
    "--format columns: the time stamp names the end (end, the project's convention) "
    "or the start (start) of the sample's interval");
DEFINE_string(
    imu_axes, "",
    "--format columns: sensor axis and sign for body x,y,z (right, forward, up), "
    "e.g. y,x,-z for a forward-right-down IMU; empty = the sensor is RFU");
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
DEFINE_double(eval_rate_hz, 10.0, "Evaluation rate [Hz]; 0 = every solution epoch");
DEFINE_string(scenario, "freeway",
              "Scenario: freeway | downtown | static (compare: freeway | downtown)");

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

namespace {

Status FlagError(const std::string& flag, const std::string& what) {
  return Status::Error("field '" + flag + "': " + what);
}

Status ParseThreeInts(const std::string& flag, const std::string& text, int out[3]) {
  std::istringstream in(text);
  std::string item;
  int i = 0;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (i >= 3 || item.empty() || *end != '\0' || v < 0 || v > 10000) {
      return FlagError(flag,
                       "expected three non-negative column indices, got '" + text + "'");
    }
    out[i++] = static_cast<int>(v);
  }
  if (i != 3) return FlagError(flag, "expected three column indices, got '" + text + "'");
  return Status::Ok();
}

// --format columns: the layout of the --columns_* flags.
StatusOr<io::ImuColumnsOptions> ColumnsFromFlags() {
  io::ImuColumnsOptions opt;
  BRIDGENAV_RETURN_IF_ERROR(
      ParseThreeInts("columns_gyro", FLAGS_columns_gyro, opt.gyro_columns));
  BRIDGENAV_RETURN_IF_ERROR(
      ParseThreeInts("columns_acc", FLAGS_columns_acc, opt.acc_columns));
  if (FLAGS_columns_gyro_unit == "dps") {
    opt.gyro_unit = io::ImuColumnsOptions::GyroUnit::kDegPerS;
  } else if (FLAGS_columns_gyro_unit == "rad_per_s") {
    opt.gyro_unit = io::ImuColumnsOptions::GyroUnit::kRadPerS;
  } else {
    return FlagError("columns_gyro_unit", "expected dps or rad_per_s");
  }
  if (FLAGS_columns_acc_unit == "g") {
    opt.acc_unit = io::ImuColumnsOptions::AccUnit::kG;
  } else if (FLAGS_columns_acc_unit == "mps2") {
    opt.acc_unit = io::ImuColumnsOptions::AccUnit::kMps2;
  } else {
    return FlagError("columns_acc_unit", "expected g or mps2");
  }
  const std::string& d = FLAGS_columns_delimiter;
  if (d == "," || d == ";") {
    opt.delimiter = d[0];
  } else if (d == "tab") {
    opt.delimiter = '\t';
  } else if (d == "space") {
    opt.delimiter = ' ';
  } else {
    return FlagError("columns_delimiter", "expected , ; tab or space, got '" + d + "'");
  }
  opt.header_lines = FLAGS_columns_header_lines;
  opt.time_column = FLAGS_columns_time;
  opt.time_unit_s = FLAGS_columns_time_unit_s;
  return opt;
}

// --imu_axes and --imu_time_tag describe a foreign layout: the other formats
// define their axes and time convention themselves.
Status CheckColumnsOnlyFlags(const std::string& format) {
  if (format == "columns" || format == "adis16405") return Status::Ok();
  if (!FLAGS_imu_axes.empty()) {
    return FlagError("imu_axes", "applies to --format columns only (format '" + format +
                                     "' has its own fixed axes)");
  }
  if (FLAGS_imu_time_tag != "end") {
    return FlagError("imu_time_tag", "applies to --format columns only (format '" +
                                         format + "' tags the end of the interval)");
  }
  return Status::Ok();
}

StatusOr<ImuData> ReadImuFile(const std::string& format) {
  io::InputLog* log = FlagInputLog();
  BRIDGENAV_RETURN_IF_ERROR(CheckColumnsOnlyFlags(format));
  if (format == "csv") return io::ReadImuCsv(FLAGS_imu, log);
  if (format == "kfgins") {
    if (FLAGS_gps_week < 0)
      return FlagError("gps_week", "required (>= 0) by --format kfgins");
    return io::ReadKfGinsImu(FLAGS_imu, FLAGS_gps_week, log);
  }
  if (format == "drive0708") {
    return io::ReadDrive0708Imu(FLAGS_imu,
                                FLAGS_tag.empty() ? FLAGS_imu + ".tag" : FLAGS_tag,
                                io::DefaultDrive0708Options(), log);
  }
  io::ImuColumnsOptions opt;
  if (format == "columns") {
    BRIDGENAV_ASSIGN_OR_RETURN(opt, ColumnsFromFlags());
  } else if (format == "adis16405") {
    BRIDGENAV_ASSIGN_OR_RETURN(opt, io::ImuColumnsPreset(format));
  } else {
    return FlagError("format", "unknown IMU format '" + format +
                                   "' (csv | kfgins | drive0708 | columns | adis16405)");
  }
  const bool has_time = opt.time_column >= 0 || !opt.time_column_name.empty();
  if (!has_time) {
    if (!(FLAGS_rate > 0.0)) {
      return FlagError("rate", "--rate HZ is required when the file has no time column");
    }
    opt.rate_hz = FLAGS_rate;
  }
  opt.gps_week = FLAGS_gps_week;
  if (FLAGS_imu_time_tag == "start") {
    opt.time_tag = io::ImuColumnsOptions::TimeTag::kStart;
  } else if (FLAGS_imu_time_tag != "end") {
    return FlagError("imu_time_tag",
                     "expected end or start, got '" + FLAGS_imu_time_tag + "'");
  }
  if (!FLAGS_imu_axes.empty()) {
    BRIDGENAV_RETURN_IF_ERROR(
        io::ParseImuAxes(FLAGS_imu_axes, &opt.C_bs).WithContext("field 'imu_axes'"));
  }
  const Status valid = opt.Validate();
  if (!valid.ok())
    return FlagError("format", "--format " + format + ": " + valid.message());
  return io::ReadImuColumnsCsv(FLAGS_imu, opt, log);
}

}  // namespace

StatusOr<ImuData> ReadImuFromFlags() {
  if (FLAGS_imu.empty()) return FlagError("imu", "--imu FILE is required");
  if (FLAGS_rate < 0.0 || !std::isfinite(FLAGS_rate)) {
    return FlagError("rate", "must be a positive rate in Hz");
  }
  const std::string format = FLAGS_format.empty() ? "csv" : FLAGS_format;
  BRIDGENAV_ASSIGN_OR_RETURN(ImuData imu, ReadImuFile(format));
  if (FLAGS_rate > 0.0 && imu.stats.nominal_dt > 0.0) {
    const double dt_flag = 1.0 / FLAGS_rate;
    if (std::abs(imu.stats.nominal_dt - dt_flag) > 0.01 * dt_flag) {
      char buf[160];
      std::snprintf(buf, sizeof(buf),
                    "--rate %.6g Hz disagrees with the record's %.6g Hz", FLAGS_rate,
                    1.0 / imu.stats.nominal_dt);
      return DataError(FLAGS_imu, 0, "rate", buf);
    }
  }
  return imu;
}

StatusOr<std::unique_ptr<ImuSource>> OpenImuFromFlags(ImuData* held, io::InputLog* log) {
  if (FLAGS_format.empty() || FLAGS_format == "csv") {
    if (FLAGS_imu.empty()) return FlagError("imu", "--imu FILE is required");
    BRIDGENAV_RETURN_IF_ERROR(CheckColumnsOnlyFlags("csv"));
    return io::OpenImuCsvStream(FLAGS_imu, log != nullptr ? log : FlagInputLog());
  }
  if (!held->samples.empty()) {  // read before: replay
    return std::unique_ptr<ImuSource>(std::make_unique<VectorImuSource>(held->samples));
  }
  BRIDGENAV_ASSIGN_OR_RETURN(*held, ReadImuFromFlags());
  return std::unique_ptr<ImuSource>(std::make_unique<VectorImuSource>(held->samples));
}

void PrintInputSummary() {
  for (const std::string& line : FlagInputLog()->Summary()) {
    std::cerr << "warning: " << line << "\n";
  }
}

int Fail(const char* subcommand, const Status& status) {
  std::cerr << "bridgenav " << subcommand << ": " << status.message() << "\n";
  return 1;
}

}  // namespace bridgenav::apps
