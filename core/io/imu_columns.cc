// Generic IMU column CSV: any column layout, units, time convention and axis
// mapping, gzip transparent (`--format columns` of every IMU-reading
// subcommand; the ADIS16405 static record).
#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/imu_sequence.h"
#include "core/io/readers.h"
#include "core/io/text_util.h"
#include "core/time.h"
#include "core/units.h"

namespace bridgenav::io {

Status ImuColumnsOptions::Validate() const {
  const bool has_time = time_column >= 0 || !time_column_name.empty();
  if (has_time == (rate_hz > 0.0)) {
    return Status::Error("give either a time column or rate_hz > 0 (exactly one)");
  }
  if (has_time && !(time_unit_s > 0.0)) return Status::Error("time_unit_s must be > 0");
  if (gps_week < -1 || gps_week > 9999)
    return Status::Error("gps_week must be -1 or 0..9999");
  if (gps_week >= 0 && !has_time) {
    return Status::Error("gps_week needs a time column (seconds of week)");
  }
  bool uses_names = !time_column_name.empty();
  for (int i = 0; i < 3; ++i) {
    if (gyro_columns[i] < 0 && gyro_column_names[i].empty()) {
      return Status::Error("gyro column " + std::to_string(i) +
                           " not given (index or name)");
    }
    if (acc_columns[i] < 0 && acc_column_names[i].empty()) {
      return Status::Error("acc column " + std::to_string(i) +
                           " not given (index or name)");
    }
    uses_names =
        uses_names || !gyro_column_names[i].empty() || !acc_column_names[i].empty();
  }
  if (header_lines < 0) return Status::Error("header_lines must be >= 0");
  if (uses_names && header_lines == 0) {
    return Status::Error("columns given by name need a header line (header_lines >= 1)");
  }
  if (delimiter != ',' && delimiter != ';' && delimiter != '\t' && delimiter != ' ') {
    return Status::Error("delimiter must be ',', ';', tab or ' ' (blanks)");
  }
  const double orth = (C_bs * C_bs.transpose() - Eigen::Matrix3d::Identity()).norm();
  if (!(orth < 1e-6) || !(C_bs.determinant() > 0.0)) {
    return Status::Error("C_bs must be a rotation matrix (orthonormal, det +1)");
  }
  return Status::Ok();
}

Status ParseImuAxes(const std::string& text, Eigen::Matrix3d* C_bs) {
  std::vector<std::string_view> items;
  SplitDelimited(text, ',', &items);
  const std::string usage =
      "expected three signed sensor axes for body x,y,z (right, forward, up), e.g. "
      "y,x,-z "
      "for a forward-right-down sensor; got '" +
      text + "'";
  if (items.size() != 3) return Status::Error(usage);
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i) {
    std::string_view a = items[i];
    double sign = 1.0;
    if (!a.empty() && (a.front() == '-' || a.front() == '+')) {
      sign = a.front() == '-' ? -1.0 : 1.0;
      a.remove_prefix(1);
    }
    if (a.size() != 1 || a[0] < 'x' || a[0] > 'z') return Status::Error(usage);
    const int j = a[0] - 'x';
    if (C.col(j).any()) {
      return Status::Error("sensor axis " + std::string(a) + " used twice in '" + text +
                           "'");
    }
    C(i, j) = sign;
  }
  if (!(C.determinant() > 0.0)) {
    return Status::Error("'" + text +
                         "' is a mirror image (determinant -1), not a rotation: flip the "
                         "sign of one axis");
  }
  *C_bs = C;
  return Status::Ok();
}

StatusOr<ImuColumnsOptions> ImuColumnsPreset(const std::string& name) {
  ImuColumnsOptions opt;
  if (name == "adis16405") {
    for (int i = 0; i < 3; ++i) {
      opt.gyro_columns[i] = i;
      opt.acc_columns[i] = 3 + i;
    }
    opt.gyro_unit = ImuColumnsOptions::GyroUnit::kDegPerS;
    opt.acc_unit = ImuColumnsOptions::AccUnit::kG;
    opt.header_lines = 1;
    return opt;
  }
  return Status::Error("unknown IMU column preset '" + name + "' (adis16405)");
}

StatusOr<ImuData> ReadImuColumnsCsv(const std::string& path, const ImuColumnsOptions& opt,
                                    InputLog* log) {
  BRIDGENAV_RETURN_IF_ERROR(opt.Validate().WithContext(path + ": IMU column options"));
  LineReader reader;
  BRIDGENAV_RETURN_IF_ERROR(reader.Open(path));
  std::string line;
  std::vector<std::string_view> fields;
  auto split = [&](const std::string& l) {
    if (opt.delimiter == ' ') {
      SplitWhitespace(l, &fields);
    } else {
      SplitDelimited(l, opt.delimiter, &fields);
    }
  };
  // Resolve the columns: index, or name looked up in the header line.
  int time_col = opt.time_column;
  int cols[6] = {opt.gyro_columns[0], opt.gyro_columns[1], opt.gyro_columns[2],
                 opt.acc_columns[0],  opt.acc_columns[1],  opt.acc_columns[2]};
  const std::string names[6] = {opt.gyro_column_names[0], opt.gyro_column_names[1],
                                opt.gyro_column_names[2], opt.acc_column_names[0],
                                opt.acc_column_names[1],  opt.acc_column_names[2]};
  for (int k = 0; k < opt.header_lines; ++k) {
    if (!reader.Next(&line)) {
      BRIDGENAV_RETURN_IF_ERROR(reader.status());
      return DataError(
          path, k + 1, "",
          "file ends inside the " + std::to_string(opt.header_lines) + " header line(s)");
    }
  }
  if (opt.header_lines > 0) {
    split(line);
    auto find = [&](const std::string& name, int* col) -> Status {
      if (name.empty()) return Status::Ok();
      for (size_t i = 0; i < fields.size(); ++i) {
        if (fields[i] == name) {
          *col = static_cast<int>(i);
          return Status::Ok();
        }
      }
      return DataError(path, reader.line_number(), name,
                       "column not found in the header");
    };
    BRIDGENAV_RETURN_IF_ERROR(find(opt.time_column_name, &time_col));
    for (int i = 0; i < 6; ++i) BRIDGENAV_RETURN_IF_ERROR(find(names[i], &cols[i]));
  }
  static const char* kAxis[6] = {"gyro_x", "gyro_y", "gyro_z", "acc_x", "acc_y", "acc_z"};
  const double gyro_scale =
      opt.gyro_unit == ImuColumnsOptions::GyroUnit::kDegPerS ? kDegToRad : 1.0;
  const double acc_scale =
      opt.acc_unit == ImuColumnsOptions::AccUnit::kG ? kStandardGravity : 1.0;
  int needed = time_col + 1;
  for (int c : cols) needed = std::max(needed, c + 1);

  std::vector<RawImuRow> rows;
  ImuSequenceStats stats;
  int num_fields = -1;
  int64_t k = 0;
  while (reader.Next(&line)) {
    if (IsBlankOrComment(line)) continue;
    const int ln = reader.line_number();
    if (!reader.last_line_terminated()) {
      BRIDGENAV_RETURN_IF_ERROR(SkipTruncatedLastLine(log, path, ln, line));
      ++stats.partial_lines_skipped;
      break;
    }
    split(line);
    if (num_fields < 0) {
      num_fields = static_cast<int>(fields.size());
      if (num_fields < needed) {
        return DataError(path, ln, "",
                         "row has " + std::to_string(num_fields) +
                             " fields; the column options need " +
                             std::to_string(needed));
      }
    } else if (static_cast<int>(fields.size()) != num_fields) {
      return DataError(path, ln, "",
                       "expected " + std::to_string(num_fields) +
                           " fields (as the first row), found " +
                           std::to_string(fields.size()));
    }
    RawImuRow r;
    r.line = ln;
    double v[6];
    for (int i = 0; i < 6; ++i) {
      BRIDGENAV_RETURN_IF_ERROR(ParseDouble(fields[cols[i]], path, ln, kAxis[i], &v[i]));
    }
    if (time_col >= 0) {
      double t;
      BRIDGENAV_RETURN_IF_ERROR(ParseDouble(fields[time_col], path, ln, "time", &t));
      r.t = t * opt.time_unit_s;
      if (opt.gps_week >= 0) {
        if (r.t < 0.0 || r.t >= 2.0 * kSecondsPerWeek) {
          return DataError(path, ln, "time",
                           "seconds of week " + FormatDouble(r.t) +
                               " outside [0, 1209600) s (is the column GPS seconds of "
                               "week?)");
        }
        r.t = GpsSecondsFromWeek(opt.gps_week, r.t);
      }
    } else {
      r.t = opt.t0_s + static_cast<double>(k) / opt.rate_hz;
    }
    r.gyro = opt.C_bs * (Eigen::Vector3d(v[0], v[1], v[2]) * gyro_scale);
    r.acc = opt.C_bs * (Eigen::Vector3d(v[3], v[4], v[5]) * acc_scale);
    rows.push_back(r);
    ++k;
  }
  BRIDGENAV_RETURN_IF_ERROR(reader.status());
  stats.rows_read = k;
  if (opt.time_tag == ImuColumnsOptions::TimeTag::kStart) {
    // A start-tagged sample covers [t, t + dt): its end is one nominal
    // interval later (also after a gap, where t_{k+1} - t_k is not its dt).
    const double nominal = NominalImuInterval(rows);
    for (RawImuRow& r : rows) r.t += nominal;
  }
  return BuildImuSequence(rows, ImuRowKind::kRate, path, stats, log);
}

}  // namespace bridgenav::io
