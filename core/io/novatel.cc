// NovAtel SPAN ASCII logs INSPVAA (and its short form INSPVASA) and INSPVAXA
// (OEM6/OEM7 firmware reference manuals, "INSPVA", "INSPVAS", "INSPVAX").
//
// Frames (verified against the manuals and documented in docs/formats.md):
// SPAN reports the attitude of its vehicle/body frame x right, y forward,
// z up (the project's RFU) in the local level ENU frame: azimuth is a
// left-handed rotation about z (clockwise from north, 0..360 deg), pitch a
// right-handed rotation about x (nose up positive), roll a right-handed
// rotation about y (right side down positive), applied in the order
// azimuth, pitch, roll. That is exactly conventions.h:
//   C_nb = Rz(-azimuth) * Rx(pitch) * Ry(roll)   (AttitudeToCnb)
// so the three numbers are used as they are. They also equal the aerospace
// (NED/FRD, Z-Y-X) roll/pitch/yaw numbers: conjugating with RfuFromFrd()
// maps Rz(yaw) Ry(pitch) Rx(roll) to Rz(-yaw) Rx(pitch) Ry(roll).
// Heights: INSPVA gives the ellipsoidal height; INSPVAX gives the height
// above mean sea level plus the undulation (ellipsoidal = height + undulation).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/io/input_log.h"
#include "core/io/readers.h"
#include "core/io/text_util.h"
#include "core/rotation.h"
#include "core/time.h"
#include "core/units.h"

namespace bridgenav::io {
namespace {

// NovAtel's 32-bit CRC (reflected polynomial 0xEDB88320, initial value 0,
// no final complement), over the characters between '#'/'%' and '*'
// (firmware reference manual, "32-Bit CRC").
uint32_t NovatelCrc32(std::string_view data) {
  uint32_t crc = 0;
  for (unsigned char c : data) {
    uint32_t v = (crc ^ c) & 0xFFu;
    for (int j = 0; j < 8; ++j) v = (v & 1u) ? (v >> 1) ^ 0xEDB88320u : v >> 1;
    crc = ((crc >> 8) & 0x00FFFFFFu) ^ v;
  }
  return crc;
}

enum class CrcCheck { kOk, kMissing, kWrong };

// A record ends in '*' and 8 hex digits; without them it was cut mid-line
// (or the CRC is missing).
CrcCheck VerifyCrc(std::string_view line, std::string_view* content) {
  const size_t star = line.rfind('*');
  if (star == std::string_view::npos || star + 9 != line.size())
    return CrcCheck::kMissing;
  uint32_t expected = 0;
  for (size_t i = star + 1; i < line.size(); ++i) {
    const char c = line[i];
    int v = -1;
    if (c >= '0' && c <= '9') v = c - '0';
    if (c >= 'a' && c <= 'f') v = c - 'a' + 10;
    if (c >= 'A' && c <= 'F') v = c - 'A' + 10;
    if (v < 0) return CrcCheck::kMissing;
    expected = (expected << 4) | static_cast<uint32_t>(v);
  }
  *content = line.substr(1, star - 1);
  return NovatelCrc32(*content) == expected ? CrcCheck::kOk : CrcCheck::kWrong;
}

// A log name as NovAtel prints it (upper-case letters, digits, '_'); a
// '#'/'%' line without one is line noise, not another log.
bool IsLogName(std::string_view name) {
  if (name.empty() || name.size() > 32) return false;
  for (char c : name) {
    if (!((c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

// INS status strings with a usable navigation solution.
bool IsNavigating(std::string_view status) {
  return status == "INS_SOLUTION_GOOD" || status == "INS_SOLUTION_FREE" ||
         status == "INS_ALIGNMENT_COMPLETE" || status == "INS_HIGH_VARIANCE" ||
         status == "INS_BAD_GPS_AGREEMENT";
}

struct Record {
  TrajectoryPoint point;
  bool extended = false;  // INSPVAX (has standard deviations)
  int line = 0;
};

class Fields {
 public:
  Fields(std::string_view body, const std::string& path, int line, std::string log)
      : path_(path), line_(line), log_(std::move(log)) {
    SplitDelimited(body, ',', &f_);
  }
  size_t size() const { return f_.size(); }
  std::string_view operator[](size_t i) const { return f_[i]; }
  Status Double(size_t i, const char* name, double* out) const {
    return ParseDouble(f_[i], path_, line_, log_ + " " + name, out);
  }
  Status Positive(size_t i, const char* name, double* out) const {
    return ParsePositive(f_[i], path_, line_, log_ + " " + name, out);
  }
  std::string Name(const char* name) const { return log_ + " " + name; }
  Status Expect(size_t n) const {
    if (f_.size() != n) {
      return DataError(path_, line_, log_,
                       "expected " + std::to_string(n) +
                           " fields after the header, found " +
                           std::to_string(f_.size()));
    }
    return Status::Ok();
  }

 private:
  const std::string& path_;
  int line_;
  std::string log_;
  std::vector<std::string_view> f_;
};

// Position, velocity, attitude in the common INSPVA/INSPVAX order starting at `i`:
// lat lon height [undulation] vn ve vu roll pitch azimuth.
Status ParsePva(const Fields& f, size_t i, bool with_undulation, const std::string& path,
                int line, TrajectoryPoint* p) {
  double lat_deg, lon_deg, h, und = 0.0;
  BRIDGENAV_RETURN_IF_ERROR(f.Double(i, "latitude", &lat_deg));
  BRIDGENAV_RETURN_IF_ERROR(f.Double(i + 1, "longitude", &lon_deg));
  BRIDGENAV_RETURN_IF_ERROR(CheckLatLonDeg(path, line, lat_deg, lon_deg));
  BRIDGENAV_RETURN_IF_ERROR(f.Double(i + 2, "height", &h));
  i += 3;
  if (with_undulation) BRIDGENAV_RETURN_IF_ERROR(f.Double(i++, "undulation", &und));
  Eigen::Vector3d v_neu, att_deg;
  BRIDGENAV_RETURN_IF_ERROR(f.Double(i, "north_velocity", &v_neu[0]));
  BRIDGENAV_RETURN_IF_ERROR(f.Double(i + 1, "east_velocity", &v_neu[1]));
  BRIDGENAV_RETURN_IF_ERROR(f.Double(i + 2, "up_velocity", &v_neu[2]));
  BRIDGENAV_RETURN_IF_ERROR(f.Double(i + 3, "roll", &att_deg[0]));
  BRIDGENAV_RETURN_IF_ERROR(f.Double(i + 4, "pitch", &att_deg[1]));
  BRIDGENAV_RETURN_IF_ERROR(f.Double(i + 5, "azimuth", &att_deg[2]));
  BRIDGENAV_RETURN_IF_ERROR(CheckHeight(path, line, f.Name("height"), h + und));
  p->state.lla = Eigen::Vector3d(DegToRad(lat_deg), DegToRad(lon_deg), h + und);
  p->state.v_n = Eigen::Vector3d(v_neu[1], v_neu[0], v_neu[2]);
  p->state.q_nb =
      AttitudeToQnb(DegToRad(att_deg[0]), DegToRad(att_deg[1]), DegToRad(att_deg[2]));
  p->has_attitude = true;
  p->has_velocity = true;
  p->source = SolutionSource::kReference;
  return Status::Ok();
}

}  // namespace

StatusOr<Trajectory> ReadNovatelInspva(const std::string& path,
                                       NovatelReadStats* stats_out, InputLog* log_in) {
  NovatelReadStats stats;
  InputLog local;
  InputLog& log = LogOr(log_in, &local);
  LineReader reader;
  BRIDGENAV_RETURN_IF_ERROR(reader.Open(path));
  std::vector<Record> plain, extended;
  std::string line;
  while (reader.Next(&line)) {
    const std::string_view t = Trim(line);
    const int ln = reader.line_number();
    if (t.empty()) continue;
    const bool long_header = t.front() == '#';
    const bool short_header = t.front() == '%';
    const size_t semi = t.find(';');
    const std::string_view name = t.substr(1, t.find_first_of(",;") - 1);
    if ((!long_header && !short_header) || !IsLogName(name)) {
      // Line noise between records, console output, binary data.
      ++stats.non_novatel_lines;
      BRIDGENAV_RETURN_IF_ERROR(
          log.Skip(path, ln, "", "not a NovAtel ASCII log line", Excerpt(t)));
      continue;
    }
    const bool wanted = (long_header && (name == "INSPVAA" || name == "INSPVAXA")) ||
                        (short_header && name == "INSPVASA");
    if (!wanted) {
      ++stats.other_logs;
      continue;
    }
    std::string_view content;
    const CrcCheck crc =
        semi == std::string_view::npos ? CrcCheck::kMissing : VerifyCrc(t, &content);
    if (crc == CrcCheck::kMissing) {
      ++stats.truncated;
      BRIDGENAV_RETURN_IF_ERROR(log.Skip(path, ln, std::string(name) + " crc",
                                         "record without '*' and CRC (cut mid-line?)"));
      continue;
    }
    if (crc == CrcCheck::kWrong) {
      ++stats.bad_crc;
      BRIDGENAV_RETURN_IF_ERROR(log.Skip(path, ln, std::string(name) + " crc",
                                         "wrong CRC",
                                         std::string(t.substr(t.rfind('*')))));
      continue;
    }
    const std::string log(name);
    const size_t semi_c = content.find(';');
    const Fields header(content.substr(0, semi_c), path, ln, log + " header");
    const Fields body(content.substr(semi_c + 1), path, ln, log);
    Record rec;
    rec.line = ln;
    auto week_sow = [&](const Fields& f, size_t i) -> Status {
      double week, sow;
      BRIDGENAV_RETURN_IF_ERROR(f.Double(i, "week", &week));
      BRIDGENAV_RETURN_IF_ERROR(f.Double(i + 1, "seconds", &sow));
      if (week < 0 || week > 9999 || week != std::floor(week) || sow < 0 ||
          sow >= kSecondsPerWeek) {
        return DataError(path, ln, log + " week",
                         "GPS week/seconds out of range: " + std::string(f[i]) + " " +
                             std::string(f[i + 1]));
      }
      rec.point.state.t = GpsSecondsFromWeek(static_cast<int>(week), sow);
      return Status::Ok();
    };
    if (name == "INSPVAA" || name == "INSPVASA") {
      // Body: week seconds lat lon height vn ve vu roll pitch azimuth status.
      BRIDGENAV_RETURN_IF_ERROR(body.Expect(12));
      if (!IsNavigating(body[11])) {
        ++stats.not_navigating;
        continue;
      }
      BRIDGENAV_RETURN_IF_ERROR(week_sow(body, 0));
      BRIDGENAV_RETURN_IF_ERROR(ParsePva(body, 2, false, path, ln, &rec.point));
      plain.push_back(rec);
    } else {
      // Header: port seq idle time_status week seconds rx_status reserved sw.
      if (header.size() < 7) {
        return DataError(
            path, ln, log + " header",
            "expected at least 7 header fields, found " + std::to_string(header.size()));
      }
      if (header[4] == "UNKNOWN") {
        ++stats.unknown_time;
        continue;
      }
      // Body: ins_status pos_type lat lon height undulation vn ve vu roll
      // pitch azimuth, 9 std (lat lon height vn ve vu roll pitch azimuth),
      // ext_sol_status time_since_update.
      BRIDGENAV_RETURN_IF_ERROR(body.Expect(23));
      if (!IsNavigating(body[0])) {
        ++stats.not_navigating;
        continue;
      }
      BRIDGENAV_RETURN_IF_ERROR(week_sow(header, 5));
      BRIDGENAV_RETURN_IF_ERROR(ParsePva(body, 2, true, path, ln, &rec.point));
      double sd[9];
      static const char* kStd[9] = {"latitude_std",  "longitude_std", "height_std",
                                    "north_vel_std", "east_vel_std",  "up_vel_std",
                                    "roll_std",      "pitch_std",     "azimuth_std"};
      for (int k = 0; k < 9; ++k)
        BRIDGENAV_RETURN_IF_ERROR(body.Positive(12 + k, kStd[k], &sd[k]));
      rec.point.pos_std = Eigen::Vector3d(sd[1], sd[0], sd[2]);  // E, N, U
      rec.point.vel_std = Eigen::Vector3d(sd[4], sd[3], sd[5]);
      rec.point.att_std = Eigen::Vector3d(sd[6], sd[7], sd[8]) * kDegToRad;
      rec.extended = true;
      extended.push_back(rec);
    }
    ++stats.records_used;
  }
  BRIDGENAV_RETURN_IF_ERROR(reader.status());

  // Each log on its own must run forward in time.
  for (const auto* list : {&plain, &extended}) {
    for (size_t k = 1; k < list->size(); ++k) {
      const Record& r = (*list)[k];
      BRIDGENAV_RETURN_IF_ERROR(CheckTimeIncreasing(
          path, r.line, "time", false, (*list)[k - 1].point.state.t, r.point.state.t));
    }
  }
  // Merge the two logs by time; at equal times INSPVAX (with deviations) wins.
  std::vector<Record> all;
  all.reserve(plain.size() + extended.size());
  std::merge(plain.begin(), plain.end(), extended.begin(), extended.end(),
             std::back_inserter(all), [](const Record& a, const Record& b) {
               return a.point.state.t < b.point.state.t;
             });
  Trajectory traj;
  traj.reserve(all.size());
  for (Record& r : all) {
    if (!traj.empty() && traj.back().state.t == r.point.state.t) {
      ++stats.duplicates_merged;
      if (r.extended) traj.back() = std::move(r.point);
      continue;
    }
    traj.push_back(std::move(r.point));
  }
  if (stats_out != nullptr) *stats_out = stats;
  if (traj.empty()) {
    return DataError(
        path, 0, "",
        "no usable INSPVAA/INSPVASA/INSPVAXA record (" + std::to_string(stats.bad_crc) +
            " wrong CRC, " + std::to_string(stats.truncated) + " without CRC, " +
            std::to_string(stats.non_novatel_lines) + " non-NovAtel lines, " +
            std::to_string(stats.not_navigating) + " not navigating)");
  }
  return traj;
}

}  // namespace bridgenav::io
