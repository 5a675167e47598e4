// libFuzzer target: generic IMU column CSV: the first 8 bytes choose the options
// (delimiter, time column or rate, units, header lines, GPS week, time tag, axis
// mapping).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/io/readers.h"
#include "fuzz/fuzz_util.h"

using namespace bridgenav;        // NOLINT: a fuzz target's one function
using namespace bridgenav::fuzz;  // NOLINT

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 8) return 0;
  io::ImuColumnsOptions opt;
  static const char kDelims[4] = {',', ';', '\t', ' '};
  opt.delimiter = kDelims[data[0] % 4];
  opt.header_lines = data[1] % 3;
  if (data[2] % 2 == 0) {
    opt.time_column = data[2] % 8;
    opt.time_unit_s = data[3] % 2 ? 1e-3 : 1.0;
    opt.gps_week = data[3] % 4 >= 2 ? 2000 : -1;
  } else {
    opt.rate_hz = 1.0 + data[3];
  }
  for (int i = 0; i < 3; ++i) {
    opt.gyro_columns[i] = (data[4] + i) % 8;
    opt.acc_columns[i] = (data[5] + i) % 8;
  }
  if (opt.header_lines > 0 && data[6] % 4 == 0) opt.gyro_column_names[0] = "gx";
  opt.gyro_unit = data[6] % 2 ? io::ImuColumnsOptions::GyroUnit::kDegPerS
                              : io::ImuColumnsOptions::GyroUnit::kRadPerS;
  opt.acc_unit = data[7] % 2 ? io::ImuColumnsOptions::AccUnit::kG
                             : io::ImuColumnsOptions::AccUnit::kMps2;
  opt.time_tag = data[7] % 4 >= 2 ? io::ImuColumnsOptions::TimeTag::kStart
                                  : io::ImuColumnsOptions::TimeTag::kEnd;
  static const char* kAxes[4] = {"", "y,x,-z", "-x,-y,z", "z,x,y"};
  if (kAxes[data[7] % 4][0] != '\0') {
    BRIDGENAV_FUZZ_CHECK(io::ParseImuAxes(kAxes[data[7] % 4], &opt.C_bs).ok(), "axes");
  }
  const std::string file = InputFile(data + 8, size - 8, "columns.csv");
  CheckRead(io::ReadImuColumnsCsv(file, opt), file, CheckImu);
  // The axis-mapping parser on the text itself.
  Eigen::Matrix3d C;
  const std::string text(reinterpret_cast<const char*>(data + 8),
                         std::min<size_t>(size - 8, 32));
  if (io::ParseImuAxes(text, &C).ok()) {
    BRIDGENAV_FUZZ_CHECK(std::abs(C.determinant() - 1.0) < 1e-12, "axes not a rotation");
  }
  return 0;
}
