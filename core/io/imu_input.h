// The one IMU input path of every subcommand that reads an IMU record
// (convert, run, identify, freeins, compare): the record a RunConfig::Imu
// describes (core/run_config.h; the flags of apps/common_flags.h fill the
// same struct), read by the reader of its format with the same validation
// and the same error messages everywhere (docs/formats.md).
#ifndef BRIDGENAV_CORE_IO_IMU_INPUT_H_
#define BRIDGENAV_CORE_IO_IMU_INPUT_H_

#include <memory>

#include "core/imu_source.h"
#include "core/io/input_log.h"
#include "core/io/readers.h"
#include "core/run_config.h"
#include "core/status.h"
#include "core/types.h"

namespace bridgenav::io {

// The column layout of format columns (the columns_* keys, gps_week,
// time_tag, axes, rate_hz) or adis16405 (its preset with gps_week, time_tag,
// axes, rate_hz). Checks ValidateImuSettings and CheckImuInput; errors name
// the field as `names` says.
StatusOr<ImuColumnsOptions> ImuColumnsOptionsOf(const RunConfig::Imu& imu,
                                                ImuFieldNames names);

// Reads the whole record, skips reported to `log` (may be null). With
// rate_hz > 0 and time stamps in the file, the record's nominal rate must
// agree within 1 %, else an error "file: field 'rate' (or 'imu.rate_hz'):
// ...".
StatusOr<ImuData> ReadImuInput(const RunConfig::Imu& imu, ImuFieldNames names,
                               InputLog* log);

// The same as a pull-style source: the project CSV streams (memory does not
// grow with the record; rate_hz > 0 is checked against the median interval
// of its first 201 samples); the other formats are read whole into *held,
// which must outlive the source, and a later call with the same *held
// replays it. `log` must outlive the source.
StatusOr<std::unique_ptr<ImuSource>> OpenImuInput(const RunConfig::Imu& imu,
                                                  ImuFieldNames names, ImuData* held,
                                                  InputLog* log);

}  // namespace bridgenav::io

#endif  // BRIDGENAV_CORE_IO_IMU_INPUT_H_
