// NMEA 0183 reader: GGA, RMC, VTG, GSA, GSV, GST from any talker (GP, GN,
// GL, GA, GB, BD, ...). Policy (docs/formats.md): a '$' line with a wrong or
// missing checksum is skipped and counted; other sentence types and non-NMEA
// lines are skipped and counted; a sentence with a valid checksum but an
// unparseable field is an error with file:line:field. UTC times are placed on
// the GPS time line with the leap-second table.
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/readers.h"
#include "core/io/text_util.h"
#include "core/time.h"
#include "core/units.h"

namespace bridgenav::io {
namespace {

constexpr double kKnotToMps = 1852.0 / 3600.0;  // international knot
constexpr double kKmhToMps = 1.0 / 3.6;

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// Checks "$<body>*HH" (NMEA 0183: XOR of the characters between '$' and '*')
// and returns the body.
bool VerifyChecksum(std::string_view line, std::string_view* body) {
  line = Trim(line);
  if (line.size() < 4 || line.front() != '$') return false;
  const size_t star = line.rfind('*');
  if (star == std::string_view::npos || star + 3 != line.size()) return false;
  const int hi = HexValue(line[star + 1]), lo = HexValue(line[star + 2]);
  if (hi < 0 || lo < 0) return false;
  unsigned char x = 0;
  for (size_t i = 1; i < star; ++i) x ^= static_cast<unsigned char>(line[i]);
  if (x != hi * 16 + lo) return false;
  *body = line.substr(1, star - 1);
  return true;
}

// The names of the fields of each sentence (NMEA 0183 v4.10; u-blox 7
// receiver description), index 1 = the first field after the address, for
// messages such as "field 'GGA altitude'" instead of "GGA field 9".
std::string FieldName(const std::string& type, size_t i) {
  static const std::map<std::string, std::vector<const char*>> kNames = {
      {"GGA",
       {"", "utc_time", "latitude", "lat_hemisphere", "longitude", "lon_hemisphere",
        "fix_quality", "satellites_used", "hdop", "altitude", "altitude_unit",
        "geoid_separation", "separation_unit", "dgps_age", "dgps_station"}},
      {"RMC",
       {"", "utc_time", "status", "latitude", "lat_hemisphere", "longitude",
        "lon_hemisphere", "speed_knots", "course_deg", "date", "magnetic_variation",
        "variation_hemisphere", "mode"}},
      {"VTG",
       {"", "course_true_deg", "course_true_flag", "course_magnetic_deg",
        "course_magnetic_flag", "speed_knots", "speed_knots_unit", "speed_kmh",
        "speed_kmh_unit", "mode"}},
      {"GSA",
       {"", "selection_mode", "fix_type", "prn_1", "prn_2", "prn_3", "prn_4", "prn_5",
        "prn_6", "prn_7", "prn_8", "prn_9", "prn_10", "prn_11", "prn_12", "pdop", "hdop",
        "vdop", "system_id"}},
      {"GSV", {"", "message_count", "message_number", "satellites_in_view"}},
      {"GST",
       {"", "utc_time", "range_rms", "semi_major_std", "semi_minor_std",
        "orientation_deg", "latitude_std", "longitude_std", "altitude_std"}},
  };
  const auto it = kNames.find(type);
  if (it != kNames.end() && i < it->second.size() && it->second[i][0] != '\0') {
    return type + " " + it->second[i];
  }
  return type + " field " + std::to_string(i);  // GSV satellite blocks, unknown types
}

// Field parsers: empty fields are "absent" (return false in *present).
class Sentence {
 public:
  Sentence(std::string_view body, const std::string& path, int line)
      : path_(path), line_(line) {
    SplitDelimited(body, ',', &f_);
    type_ = f_[0].size() >= 5 ? std::string(f_[0].substr(f_[0].size() - 3)) : "";
    talker_ = f_[0].size() >= 5 ? std::string(f_[0].substr(0, f_[0].size() - 3)) : "";
  }
  const std::string& type() const { return type_; }
  const std::string& talker() const { return talker_; }
  size_t size() const { return f_.size(); }
  std::string_view field(size_t i) const {
    return i < f_.size() ? f_[i] : std::string_view();
  }
  std::string Name(size_t i) const { return FieldName(type_, i); }

  Status Require(size_t n) const {
    if (f_.size() < n) {
      return DataError(path_, line_, type_,
                       "expected at least " + std::to_string(n - 1) + " fields, found " +
                           std::to_string(f_.size() - 1));
    }
    return Status::Ok();
  }
  Status Double(size_t i, double* out, bool* present) const {
    *present = !field(i).empty();
    if (!*present) return Status::Ok();
    return ParseDouble(field(i), path_, line_, Name(i), out);
  }
  Status Int(size_t i, int* out, bool* present) const {
    double v = 0;
    BRIDGENAV_RETURN_IF_ERROR(Double(i, &v, present));
    if (*present) {
      if (v != std::floor(v)) return Error(i, "must be an integer");
      if (std::abs(v) > 1e6) return Error(i, "integer out of range");
      *out = static_cast<int>(v);
    }
    return Status::Ok();
  }
  // hhmmss.ss -> seconds of the UTC day.
  Status TimeOfDay(size_t i, double* tod, bool* present) const {
    *present = !field(i).empty();
    if (!*present) return Status::Ok();
    const std::string_view t = field(i);
    double v = 0;
    BRIDGENAV_RETURN_IF_ERROR(ParseDouble(t, path_, line_, Name(i), &v));
    // Range first: casting 1e19 to int is undefined (found by fuzz_nmea).
    if (!(v >= 0.0 && v < 240000.0)) {
      return Error(i, "UTC time must be hhmmss[.ss], got '" + std::string(t) + "'");
    }
    const int hh = static_cast<int>(v / 10000), mm = static_cast<int>(v / 100) % 100;
    const double ss = v - hh * 10000 - mm * 100;
    if (t.size() < 6 || hh > 23 || mm > 59 || !(ss >= 0 && ss < 61)) {
      return Error(i, "UTC time must be hhmmss[.ss], got '" + std::string(t) + "'");
    }
    *tod = hh * 3600.0 + mm * 60.0 + ss;
    return Status::Ok();
  }
  // (d)ddmm.mmmm + hemisphere -> degrees.
  Status Angle(size_t i, char pos_hemi, char neg_hemi, double max_deg, double* deg,
               bool* present) const {
    *present = !field(i).empty();
    if (!*present) return Status::Ok();
    double v = 0;
    BRIDGENAV_RETURN_IF_ERROR(ParseDouble(field(i), path_, line_, Name(i), &v));
    const double d = std::floor(v / 100.0);
    const double m = v - 100.0 * d;
    if (v < 0 || m >= 60.0 || d > max_deg) {
      return Error(i, "must be (d)ddmm.mmmm, got '" + std::string(field(i)) + "'");
    }
    const std::string_view h = field(i + 1);
    if (h.size() != 1 || (h[0] != pos_hemi && h[0] != neg_hemi)) {
      return Error(i + 1,
                   std::string("hemisphere must be ") + pos_hemi + " or " + neg_hemi);
    }
    *deg = (d + m / 60.0) * (h[0] == neg_hemi ? -1.0 : 1.0);
    return Status::Ok();
  }
  Status Error(size_t i, const std::string& what) const {
    return DataError(path_, line_, Name(i), what);
  }

 private:
  const std::string& path_;
  int line_;
  std::vector<std::string_view> f_;
  std::string type_, talker_;
};

struct Date {
  int y = 0, m = 0, d = 0;
  bool valid() const { return y > 0; }
};

// Epoch under construction.
struct Pending {
  int line = 0;       // line of the epoch's first sentence
  double tod = -1.0;  // UTC seconds of day
  Date date;          // from RMC of this epoch
  NmeaEpoch e;
  bool has_gga = false, has_rmc_pos = false;
  double rmc_lat = 0, rmc_lon = 0;
  std::map<std::string, int> in_view;  // per talker
};

Date ShiftDate(Date d, int days) {
  const CalendarTime c = CalendarFromGpsSeconds(
      GpsSecondsFromCalendar({d.y, d.m, d.d, 12, 0, 0.0}) + days * kSecondsPerDay);
  return Date{c.year, c.month, c.day};
}

// NMEA GGA quality -> GnssSample::quality: 0 invalid, 1 GPS, 2 DGPS, 3 PPS -> 1,
// 4 RTK fixed, 5 RTK float, 6 dead reckoning, 7 manual / 8 simulator -> 0 (no
// measured fix).
int QualityFromGga(int q) {
  switch (q) {
    case 1:
    case 3:
      return 1;
    case 2:
      return 2;
    case 4:
      return 4;
    case 5:
      return 5;
    case 6:
      return 6;
    default:
      return 0;
  }
}

}  // namespace

StatusOr<std::vector<NmeaEpoch>> ReadNmeaEpochs(const std::string& path,
                                                double date_hint_gps,
                                                NmeaReadStats* stats_out,
                                                InputLog* log_in) {
  NmeaReadStats stats;
  InputLog local;
  InputLog& log = LogOr(log_in, &local);
  LineReader reader;
  BRIDGENAV_RETURN_IF_ERROR(reader.Open(path));
  std::vector<Pending> epochs;
  std::string line;
  auto current = [&]() -> Pending* { return epochs.empty() ? nullptr : &epochs.back(); };
  // Starts a new epoch unless the last one has the same time of day.
  auto epoch_at = [&](double tod) -> Pending* {
    if (epochs.empty() || epochs.back().tod != tod) {
      epochs.emplace_back();
      epochs.back().tod = tod;
      epochs.back().line = reader.line_number();
    }
    return &epochs.back();
  };
  while (reader.Next(&line)) {
    ++stats.lines;
    const std::string_view t = Trim(line);
    if (t.empty()) continue;
    if (t.front() != '$') {
      ++stats.non_nmea_lines;
      BRIDGENAV_RETURN_IF_ERROR(log.Skip(path, reader.line_number(), "",
                                         "not an NMEA sentence (no '$')", Excerpt(t)));
      continue;
    }
    std::string_view body;
    if (!VerifyChecksum(t, &body)) {
      ++stats.bad_checksum;
      BRIDGENAV_RETURN_IF_ERROR(log.Skip(path, reader.line_number(), "checksum",
                                         "wrong or missing checksum", Excerpt(t)));
      continue;
    }
    const Sentence s(body, path, reader.line_number());
    const int ln = reader.line_number();
    bool p1 = false, p2 = false, p3 = false;
    if (s.type() == "GGA") {
      BRIDGENAV_RETURN_IF_ERROR(s.Require(15));
      double tod = 0.0;
      BRIDGENAV_RETURN_IF_ERROR(s.TimeOfDay(1, &tod, &p1));
      if (!p1) return s.Error(1, "GGA without UTC time");
      Pending* ep = epoch_at(tod);
      int q = 0, ns = -1;
      BRIDGENAV_RETURN_IF_ERROR(s.Int(6, &q, &p1));
      BRIDGENAV_RETURN_IF_ERROR(s.Int(7, &ns, &p2));
      if (p2) {
        if (ns < 0) return s.Error(7, "satellite count must be >= 0");
        ep->e.sats_used_gga = ns;
      }
      double hdop = kNaN;
      bool has_hdop = false;
      BRIDGENAV_RETURN_IF_ERROR(s.Double(8, &hdop, &has_hdop));
      double lat, lon, alt, sep = 0.0;
      BRIDGENAV_RETURN_IF_ERROR(s.Angle(2, 'N', 'S', 90, &lat, &p1));
      BRIDGENAV_RETURN_IF_ERROR(s.Angle(4, 'E', 'W', 180, &lon, &p2));
      BRIDGENAV_RETURN_IF_ERROR(s.Double(9, &alt, &p3));
      bool p_sep = false;
      BRIDGENAV_RETURN_IF_ERROR(s.Double(11, &sep, &p_sep));
      const int quality = QualityFromGga(q);
      if (quality > 0 && has_hdop && !(hdop > 0.0)) {
        // HDOP feeds R when the receiver reports no accuracy (GST): a fix
        // with HDOP <= 0 is a broken line, not "unknown" (leave it empty).
        return s.Error(8, "HDOP of a fix must be > 0, got " + std::string(s.field(8)));
      }
      if (has_hdop) ep->e.sample.hdop = hdop;
      if (quality > 0 && p1 && p2 && p3) {
        if (!s.field(10).empty() && s.field(10) != "M")
          return s.Error(10, "altitude unit must be M");
        // Ellipsoidal height = altitude above the geoid (MSL) + geoid separation.
        BRIDGENAV_RETURN_IF_ERROR(CheckHeight(path, ln, s.Name(9), alt + sep));
        ep->e.sample.lla = Eigen::Vector3d(DegToRad(lat), DegToRad(lon), alt + sep);
        ep->e.sample.quality = quality;
        ep->has_gga = true;
      }
      ++stats.sentences_used;
    } else if (s.type() == "RMC") {
      BRIDGENAV_RETURN_IF_ERROR(s.Require(10));
      double tod = 0.0;
      BRIDGENAV_RETURN_IF_ERROR(s.TimeOfDay(1, &tod, &p1));
      if (!p1) return s.Error(1, "RMC without UTC time");
      Pending* ep = epoch_at(tod);
      const std::string_view date = s.field(9);
      if (!date.empty()) {
        int64_t v = 0;
        BRIDGENAV_RETURN_IF_ERROR(ParseInt(date, path, ln, s.Name(9), &v));
        const int dd = static_cast<int>(v / 10000), mo = static_cast<int>(v / 100 % 100);
        const int yy = static_cast<int>(v % 100);
        if (date.size() != 6 || dd < 1 || dd > 31 || mo < 1 || mo > 12) {
          return s.Error(9, "date must be ddmmyy, got '" + std::string(date) + "'");
        }
        // Two-digit year: 1980-2079 (the GPS era).
        ep->date = Date{yy < 80 ? 2000 + yy : 1900 + yy, mo, dd};
      }
      if (s.field(2) == "A") {
        double lat, lon;
        BRIDGENAV_RETURN_IF_ERROR(s.Angle(3, 'N', 'S', 90, &lat, &p1));
        BRIDGENAV_RETURN_IF_ERROR(s.Angle(5, 'E', 'W', 180, &lon, &p2));
        if (p1 && p2) {
          ep->has_rmc_pos = true;
          ep->rmc_lat = lat;
          ep->rmc_lon = lon;
        }
        double knots, course = 0.0;
        BRIDGENAV_RETURN_IF_ERROR(s.Double(7, &knots, &p1));
        BRIDGENAV_RETURN_IF_ERROR(s.Double(8, &course, &p2));
        if (p1) {
          if (knots < 0) return s.Error(7, "speed must be >= 0");
          ep->e.has_horizontal_velocity = true;
          ep->e.speed_mps = knots * kKnotToMps;
          ep->e.course_rad = p2 ? DegToRad(course) : 0.0;
        }
      } else if (s.field(2) != "V") {
        return s.Error(2, "status must be A or V");
      }
      ++stats.sentences_used;
    } else if (s.type() == "VTG") {
      BRIDGENAV_RETURN_IF_ERROR(s.Require(9));
      Pending* ep = current();
      double course = 0.0, knots = 0.0, kmh = 0.0;
      BRIDGENAV_RETURN_IF_ERROR(s.Double(1, &course, &p1));
      BRIDGENAV_RETURN_IF_ERROR(s.Double(5, &knots, &p2));
      BRIDGENAV_RETURN_IF_ERROR(s.Double(7, &kmh, &p3));
      // NMEA 2.3+ mode indicator (field 9): N = not valid.
      const bool valid = s.field(9) != "N";
      if (ep != nullptr && valid && (p2 || p3) && !ep->e.has_horizontal_velocity) {
        ep->e.has_horizontal_velocity = true;
        ep->e.speed_mps = p3 ? kmh * kKmhToMps : knots * kKnotToMps;
        ep->e.course_rad = p1 ? DegToRad(course) : 0.0;
      }
      ++stats.sentences_used;
    } else if (s.type() == "GSA") {
      BRIDGENAV_RETURN_IF_ERROR(s.Require(18));
      Pending* ep = current();
      int fix = -1;
      BRIDGENAV_RETURN_IF_ERROR(s.Int(2, &fix, &p1));
      if (p1 && (fix < 1 || fix > 3)) return s.Error(2, "fix type must be 1, 2 or 3");
      int used = 0;
      for (size_t i = 3; i < 15; ++i) used += s.field(i).empty() ? 0 : 1;
      if (ep != nullptr) {
        ep->e.sats_used_gsa = (ep->e.sats_used_gsa < 0 ? 0 : ep->e.sats_used_gsa) + used;
        if (p1) ep->e.fix_type_gsa = std::max(ep->e.fix_type_gsa, fix);
      }
      ++stats.sentences_used;
    } else if (s.type() == "GSV") {
      BRIDGENAV_RETURN_IF_ERROR(s.Require(4));
      Pending* ep = current();
      int total = 0, index = 0, in_view = 0;
      BRIDGENAV_RETURN_IF_ERROR(s.Int(1, &total, &p1));
      BRIDGENAV_RETURN_IF_ERROR(s.Int(2, &index, &p2));
      BRIDGENAV_RETURN_IF_ERROR(s.Int(3, &in_view, &p3));
      if (!p1 || !p2 || !p3 || index < 1 || index > total || in_view < 0) {
        return s.Error(1,
                       "GSV needs message count, message number and satellites in view");
      }
      // NMEA 4.10 adds a signal id: one GSV group per talker and signal; the
      // satellites in view are the maximum over the groups of a talker.
      if (ep != nullptr) {
        int& v = ep->in_view[s.talker()];
        v = std::max(v, in_view);
      }
      ++stats.sentences_used;
    } else if (s.type() == "GST") {
      BRIDGENAV_RETURN_IF_ERROR(s.Require(9));
      double tod = 0.0;
      BRIDGENAV_RETURN_IF_ERROR(s.TimeOfDay(1, &tod, &p1));
      if (!p1) return s.Error(1, "GST without UTC time");
      Pending* ep = epoch_at(tod);
      double sd_lat, sd_lon, sd_alt;
      BRIDGENAV_RETURN_IF_ERROR(s.Double(6, &sd_lat, &p1));
      BRIDGENAV_RETURN_IF_ERROR(s.Double(7, &sd_lon, &p2));
      BRIDGENAV_RETURN_IF_ERROR(s.Double(8, &sd_alt, &p3));
      if (p1 && p2 && p3) {
        if (!(sd_lat > 0 && sd_lon > 0 && sd_alt > 0)) {
          return s.Error(6, "standard deviations must be > 0");
        }
        ep->e.sample.pos_std = Eigen::Vector3d(sd_lon, sd_lat, sd_alt);  // E, N, U
      }
      ++stats.sentences_used;
    } else {
      ++stats.other_sentences;
    }
  }
  BRIDGENAV_RETURN_IF_ERROR(reader.status());

  // Dates: each epoch takes the date of the last RMC at or before it; a UTC
  // time-of-day that decreases by more than 12 h is a midnight rollover.
  // Epochs before the first RMC are dated backwards from it; without any RMC
  // the date of `date_hint_gps` is used.
  int first_dated = -1;
  for (size_t k = 0; k < epochs.size(); ++k) {
    if (epochs[k].date.valid()) {
      first_dated = static_cast<int>(k);
      break;
    }
  }
  Date seed;
  size_t seed_index = 0;
  if (first_dated >= 0) {
    seed = epochs[first_dated].date;
    seed_index = static_cast<size_t>(first_dated);
  } else if (!epochs.empty()) {
    if (date_hint_gps < 0) {
      return DataError(
          path, 0, "RMC",
          "no RMC sentence with a date and no date hint: cannot place UTC times "
          "on the GPS time line");
    }
    const CalendarTime c = CalendarFromGpsSeconds(date_hint_gps);
    seed = Date{c.year, c.month, c.day};
  }
  for (int k = static_cast<int>(seed_index) - 1; k >= 0; --k) {
    Date d = epochs[k + 1].date;
    if (epochs[k].tod - epochs[k + 1].tod > 43200.0) d = ShiftDate(d, -1);
    epochs[k].date = d;
  }
  for (size_t k = seed_index; k < epochs.size(); ++k) {
    if (k == seed_index) {
      if (!epochs[k].date.valid()) epochs[k].date = seed;
      continue;
    }
    if (!epochs[k].date.valid()) {
      Date d = epochs[k - 1].date;
      if (epochs[k - 1].tod - epochs[k].tod > 43200.0) d = ShiftDate(d, 1);
      epochs[k].date = d;
    }
  }

  std::vector<NmeaEpoch> out;
  out.reserve(epochs.size());
  for (Pending& p : epochs) {
    NmeaEpoch& e = p.e;
    const int hh = static_cast<int>(p.tod / 3600.0);
    const int mm = static_cast<int>((p.tod - hh * 3600.0) / 60.0);
    e.sample.t = GpsSecondsFromUtcCalendar(
        {p.date.y, p.date.m, p.date.d, hh, mm, p.tod - hh * 3600.0 - mm * 60.0});
    if (!out.empty() && !(e.sample.t > out.back().sample.t)) {
      return DataError(path, p.line, "time",
                       "epoch at " + FormatGpst(e.sample.t) +
                           " GPST is not after the previous " +
                           FormatGpst(out.back().sample.t) + " (time must increase)");
    }
    if (!p.has_gga && p.has_rmc_pos) {
      // RMC alone gives no height: not a navigation fix; the horizontal
      // position is kept with h = NaN.
      e.sample.lla = Eigen::Vector3d(DegToRad(p.rmc_lat), DegToRad(p.rmc_lon), kNaN);
    }
    e.has_fix = p.has_gga;
    if (!e.has_fix) e.sample.quality = 0;
    if (!p.in_view.empty()) {
      e.sats_in_view_gsv = 0;
      for (const auto& [talker, n] : p.in_view) e.sats_in_view_gsv += n;
    }
    e.sample.num_satellites = e.sats_used_gsa >= 0 ? e.sats_used_gsa : e.sats_used_gga;
    e.sample.has_velocity = false;
    ++stats.epochs;
    if (!e.has_fix) ++stats.epochs_without_fix;
    out.push_back(e);
  }
  if (stats_out != nullptr) *stats_out = stats;
  return out;
}

StatusOr<GnssData> ReadNmea(const std::string& path, double date_hint_gps,
                            InputLog* log) {
  NmeaReadStats stats;
  BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<NmeaEpoch> epochs,
                             ReadNmeaEpochs(path, date_hint_gps, &stats, log));
  GnssData data;
  for (const NmeaEpoch& e : epochs) {
    if (e.has_fix) data.samples.push_back(e.sample);
  }
  if (data.samples.empty()) {
    return DataError(path, 0, "",
                     "no GGA position fix in " + std::to_string(stats.lines) +
                         " lines (" + std::to_string(stats.bad_checksum) +
                         " with a bad checksum)");
  }
  return data;
}

}  // namespace bridgenav::io
