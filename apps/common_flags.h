// Flags shared by several subcommands (defined in common_flags.cc; a
// subcommand lists the ones it accepts in Subcommand::common_flags) and the
// subcommands' common error exit.
#ifndef BRIDGENAV_APPS_COMMON_FLAGS_H_
#define BRIDGENAV_APPS_COMMON_FLAGS_H_

#include <gflags/gflags.h>

#include <memory>
#include <string>
#include <utility>

#include <vector>

#include <Eigen/Core>

#include "core/imu_source.h"
#include "core/outages.h"
#include "core/io/input_log.h"
#include "core/run_config.h"
#include "core/status.h"
#include "core/types.h"

DECLARE_string(out);
DECLARE_string(config);
DECLARE_int32(seed);
DECLARE_string(imu);
DECLARE_string(gnss);
DECLARE_string(reference);
DECLARE_string(format);
DECLARE_int32(kfgins_gnss_columns);
DECLARE_string(solution);
DECLARE_string(lever_arm_m);
DECLARE_string(outages);
DECLARE_string(run_config);
DECLARE_string(noise_model);
DECLARE_string(report);
DECLARE_double(eval_rate_hz);
DECLARE_string(scenario);
DECLARE_bool(strict_input);
// IMU input (ReadImuFromFlags).
DECLARE_string(tag);
DECLARE_int32(gps_week);
DECLARE_double(rate);
DECLARE_string(columns_gyro);
DECLARE_string(columns_acc);
DECLARE_string(columns_gyro_unit);
DECLARE_string(columns_acc_unit);
DECLARE_int32(columns_header_lines);
DECLARE_int32(columns_time);
DECLARE_double(columns_time_unit_s);
DECLARE_string(columns_delimiter);
DECLARE_string(imu_time_tag);
DECLARE_string(imu_axes);

namespace bridgenav::apps {

// The log every reader of the subcommand reports skipped input to: strict
// under --strict_input (a skip is an error); otherwise each of the first few
// skips per file and cause is printed to stderr as it happens,
// "warning: file:line: ...", and PrintInputSummary() prints the totals.
io::InputLog* FlagInputLog();
// The common flag names of IMU input (--imu, ImuInputFlagNames() of
// core/run_config.h, --strict_input): a subcommand that reads --imu lists
// these in Subcommand::common_flags.
#define BRIDGENAV_IMU_INPUT_FLAGS                                                      \
  "imu", "format", "tag", "gps_week", "rate", "columns_gyro", "columns_acc",           \
      "columns_gyro_unit", "columns_acc_unit", "columns_header_lines", "columns_time", \
      "columns_time_unit_s", "columns_delimiter", "imu_time_tag", "imu_axes",          \
      "strict_input"

// The IMU input flags that were given (--imu, --format, --rate, --gps_week,
// --tag, --columns_*, --imu_time_tag, --imu_axes) on the defaults of the
// run-config imu section (core/run_config.h): the one description of the
// IMU input that every subcommand reads.
StatusOr<RunConfig::Imu> ImuSettingsFromFlags();
// An error "field 'format': describes <why>: needs --imu" when an IMU input
// flag (ImuInputFlagNames) was given without --imu (it would be ignored).
Status ImuFlagsNeedImu(const std::string& why);
// Reads --imu as ImuSettingsFromFlags() describes (io::ReadImuInput),
// reporting skips to FlagInputLog(); errors about the settings name the flag
// as the field, errors in the file name file, line and field.
StatusOr<ImuData> ReadImuFromFlags();
// The same as a pull-style source (io::OpenImuInput): the project CSV
// streams (memory does not grow with the record); the other formats are
// read whole into *held, which must outlive the source (a second call with
// the same *held replays it).
// Skips go to `log` (FlagInputLog() when null; a second pass over the same
// file passes a quiet log so as not to warn twice).
StatusOr<std::unique_ptr<ImuSource>> OpenImuFromFlags(ImuData* held,
                                                      io::InputLog* log = nullptr);

// --lever_arm_m x,y,z [m] into *l_b (error names the flag).
Status ParseLeverArmFlag(const std::string& text, Eigen::Vector3d* l_b);
// The outage windows of an evaluation (`evaluate`, `report`), GPS time:
// --outages' schedule (relative windows from the first --gnss epoch, else
// from reference_start_t), or without a schedule the outages detected in
// --gnss (none without it). --gnss is read into *gnss when given.
StatusOr<std::vector<TimeWindow>> OutagesFromFlags(double reference_start_t, GnssData* gnss);

// "warning: <file>: skipped N line(s): ..." per file with skips (stderr);
// main() calls it after the subcommand.
void PrintInputSummary();

// `result` with its error prefixed by "file: ", unless the message already
// starts with it (an error of the file's own reader, raised while streaming).
template <typename T>
StatusOr<T> InFile(StatusOr<T> result, const std::string& file) {
  if (result.ok() || result.status().message().rfind(file + ":", 0) == 0) return result;
  return std::move(result).WithContext(file);
}

// Reports a failed subcommand: prints "bridgenav <subcommand>: <message>"
// to stderr and returns 1, the exit code of a subcommand that failed on its
// input or configuration.
int Fail(const char* subcommand, const Status& status);
// 0 for OK, else Fail(subcommand, status): the exit code of a subcommand
// whose body returns a Status.
inline int ExitCode(const char* subcommand, const Status& status) {
  return status.ok() ? 0 : Fail(subcommand, status);
}

}  // namespace bridgenav::apps

#endif  // BRIDGENAV_APPS_COMMON_FLAGS_H_
