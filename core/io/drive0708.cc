// drive_0708 (rtklibexplorer/GNSS_IMU): IMU CSV "ax,ay,az [g], gx,gy,gz
// [deg/s], counter [ms]" without header, and its RTKLIB .tag time-tag file.
// Layout and time mapping from /work/shared/data/drive_0708/README.md.
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "core/conventions.h"
#include "core/io/imu_sequence.h"
#include "core/io/readers.h"
#include "core/io/text_util.h"
#include "core/rotation.h"
#include "core/time.h"
#include "core/units.h"

namespace bridgenav::io {
namespace {

constexpr int kTagHeaderBytes = 60;

struct TimeTag {
  double start_gps = 0.0;  // GPS time of the log start [s]
  double span_s = 0.0;     // ms counter of the last record / 1000 [s]
  int64_t records = 0;
};

template <typename T>
T LoadLittleEndian(const unsigned char* p) {
  // The .tag file is little-endian; assemble bytes explicitly (host-independent).
  uint64_t v = 0;
  for (size_t i = 0; i < sizeof(T); ++i) v |= static_cast<uint64_t>(p[i]) << (8 * i);
  T out;
  if constexpr (sizeof(T) == 4) {
    const uint32_t v32 = static_cast<uint32_t>(v);
    std::memcpy(&out, &v32, 4);
  } else {
    std::memcpy(&out, &v, 8);
  }
  return out;
}

// RTKLIB time-tag file: 60-byte ASCII header "TIMETAG RTKLIB ...", uint32
// tick_f, uint32 time (GPST seconds, 1970 epoch), float64 fraction, then
// records (uint32 ms since start, uint32 byte offset).
StatusOr<TimeTag> ReadTimeTag(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open for reading");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
  constexpr size_t kFixed = kTagHeaderBytes + 4 + 4 + 8;
  if (bytes.size() < kFixed + 8) {
    return DataError(path, 0, "",
                     "time-tag file too short (" + std::to_string(bytes.size()) +
                         " bytes; need a header and at least one record)");
  }
  if (std::memcmp(bytes.data(), "TIMETAG", 7) != 0) {
    return DataError(path, 0, "header",
                     "not an RTKLIB time-tag file (no 'TIMETAG' magic)");
  }
  if ((bytes.size() - kFixed) % 8 != 0) {
    return DataError(path, 0, "",
                     "record area is not a multiple of 8 bytes (truncated file?)");
  }
  const uint32_t time_s = LoadLittleEndian<uint32_t>(&bytes[kTagHeaderBytes + 4]);
  const double frac = LoadLittleEndian<double>(&bytes[kTagHeaderBytes + 8]);
  if (!(frac >= 0.0 && frac < 1.0)) {
    return DataError(path, 0, "time_fraction",
                     "must be in [0, 1), got " + FormatDouble(frac));
  }
  TimeTag tag;
  tag.start_gps = GpsSecondsFromGpstUnixStyle(static_cast<double>(time_s) + frac);
  tag.records = static_cast<int64_t>((bytes.size() - kFixed) / 8);
  uint32_t prev_ms = 0;
  for (int64_t k = 0; k < tag.records; ++k) {
    const uint32_t ms = LoadLittleEndian<uint32_t>(&bytes[kFixed + 8 * k]);
    if (ms < prev_ms) {
      return DataError(path, 0, "record " + std::to_string(k),
                       "tick counter goes backwards (" + std::to_string(ms) + " < " +
                           std::to_string(prev_ms) + " ms)");
    }
    prev_ms = ms;
  }
  tag.span_s = prev_ms / 1000.0;
  if (!(tag.span_s > 0.0)) return DataError(path, 0, "", "time-tag span is zero");
  return tag;
}

}  // namespace

Drive0708Options DefaultDrive0708Options() {
  Drive0708Options o;
  // README: mounting [180, 0, 180] deg + residual [0, -6.79, 5.35] deg SUMMED
  // into one Euler triple (the original author's convention).
  o.mount_euler = Eigen::Vector3d(180.0, -6.79, 185.35) * kDegToRad;
  o.logging_delay_s = -0.125;
  return o;
}

StatusOr<ImuData> ReadDrive0708Imu(const std::string& csv_path,
                                   const std::string& tag_path,
                                   const Drive0708Options& options, InputLog* log) {
  BRIDGENAV_ASSIGN_OR_RETURN(const TimeTag tag, ReadTimeTag(tag_path));

  // f_b(RFU) = C_rfu_frd * C_bs * f_s, with C_bs = Euler_to_CTM of the summed
  // angles (Groves 2013, eq. 2.22; README "Geometry").
  const Eigen::Matrix3d C_bs =
      RfuFromFrd() * GrovesEulerToCtm(options.mount_euler[0], options.mount_euler[1],
                                      options.mount_euler[2]);
  static const char* kNames[] = {"ax_g", "ay_g", "az_g", "gx_dps", "gy_dps", "gz_dps"};

  // A last line without a newline (the logger stopped mid-line) is skipped
  // and reported by TextRows, even when what is left of it parses: cut inside
  // the counter, "5486" would end the record 50 s early.
  InputLog local;
  InputLog& skips = LogOr(log, &local);
  TextRows rows("#", /*also_commas=*/true, &skips);
  BRIDGENAV_RETURN_IF_ERROR(rows.Open(csv_path));
  std::vector<RawImuRow> raw;
  ImuSequenceStats stats;
  Status st;
  // A malformed line is tolerated only as the first or the last line of the
  // file (the logger starts/stops mid-line); anywhere else it is an error.
  Status pending;  // error of the previous line, fatal unless it was the last
  int pending_line = 0;
  std::string pending_text;
  bool first_line = true;
  while (rows.Next(&st)) {
    if (!pending.ok()) return pending;
    Status row_status = rows.ExpectColumns(
        {7}, "drive_0708 IMU (ax ay az [g], gx gy gz [deg/s], t [ms])");
    double v[7] = {0};
    for (int i = 0; i < 7 && row_status.ok(); ++i) {
      row_status = rows.Double(i, i < 6 ? kNames[i] : "t_ms", &v[i]);
    }
    const bool is_first = first_line;
    first_line = false;
    if (!row_status.ok()) {
      if (is_first) {
        ++stats.partial_lines_skipped;
        BRIDGENAV_RETURN_IF_ERROR(skips.Skip(
            csv_path, rows.line(), "", "malformed first line (logger started mid-line)",
            Excerpt(rows.text())));
      } else {
        pending = row_status;  // fatal unless no further line follows
        pending_line = rows.line();
        pending_text = rows.text();
      }
      continue;
    }
    RawImuRow r;
    r.line = rows.line();
    r.t = v[6];
    r.acc = C_bs * Eigen::Vector3d(GToMps2(v[0]), GToMps2(v[1]), GToMps2(v[2]));
    r.gyro = C_bs * Eigen::Vector3d(DegToRad(v[3]), DegToRad(v[4]), DegToRad(v[5]));
    raw.push_back(r);
    ++stats.rows_read;
  }
  BRIDGENAV_RETURN_IF_ERROR(st);
  if (rows.skipped_truncated_line()) ++stats.partial_lines_skipped;
  if (!pending.ok()) {  // the bad line was the last one
    ++stats.partial_lines_skipped;
    BRIDGENAV_RETURN_IF_ERROR(skips.Skip(csv_path, pending_line, "",
                                         "malformed last line (logger stopped mid-line)",
                                         Excerpt(pending_text)));
  }
  if (raw.size() < 2) {
    return DataError(csv_path, 0, "", "fewer than two IMU rows");
  }
  // Map the counter linearly onto [start, start + span] (README; the
  // counter's rate differs from GPS time by ~2.6e-4), then add the logging delay.
  const double c0 = raw.front().t;
  const double c1 = raw.back().t;
  if (!(c1 > c0)) {
    return DataError(csv_path, raw.back().line, "t_ms",
                     "counter does not advance over the file");
  }
  const double scale = tag.span_s / (c1 - c0);
  for (RawImuRow& r : raw) {
    r.t = tag.start_gps + (r.t - c0) * scale + options.logging_delay_s;
  }
  return BuildImuSequence(raw, ImuRowKind::kRate, csv_path, stats, &skips);
}

}  // namespace bridgenav::io
