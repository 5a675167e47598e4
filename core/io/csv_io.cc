// The project's own CSV formats (docs/formats.md): IMU (increment or rate
// form), GNSS and trajectory. Header line required, comma separated, '#'
// comment lines and blank lines allowed, columns found by name.
#include <cmath>
#include <initializer_list>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/atomic_file.h"
#include "core/io/imu_sequence.h"
#include "core/io/readers.h"
#include "core/io/text_util.h"
#include "core/rotation.h"
#include "core/units.h"

namespace bridgenav::io {
namespace {

// A headered CSV file: the first non-comment line names the columns; every
// data row must have the same number of fields.
class HeaderedCsv {
 public:
  // Opens the file and reads the header. `known` lists every accepted column
  // name; an unknown name is an error (a typo must not silently drop data),
  // `required` must all be present.
  // A truncated last line is reported to `log` (may be null).
  Status Open(const std::string& path, const std::vector<std::string>& known,
              const std::vector<std::string>& required, InputLog* log) {
    log_ = log;
    BRIDGENAV_RETURN_IF_ERROR(reader_.Open(path));
    std::string line;
    while (reader_.Next(&line)) {
      if (IsBlankOrComment(line)) continue;
      for (const char c : line) {
        const unsigned char u = static_cast<unsigned char>(c);
        if ((u < 0x20 && c != '\t' && c != '\r') || u >= 0x7f) {
          return DataError(path, reader_.line_number(), "",
                           "header line is not text (binary data?): " + Excerpt(line));
        }
      }
      std::vector<std::string_view> names;
      SplitDelimited(line, ',', &names);
      header_line_ = reader_.line_number();
      for (size_t i = 0; i < names.size(); ++i) {
        const std::string name(names[i]);
        bool ok = false;
        for (const auto& k : known) ok = ok || k == name;
        if (!ok) {
          std::string list;
          for (const auto& k : known) list += (list.empty() ? "" : ",") + k;
          return DataError(path, header_line_, name,
                           "unknown column in header (accepted: " + list + ")");
        }
        if (index_.count(name)) {
          return DataError(path, header_line_, name, "column appears twice in header");
        }
        index_[name] = static_cast<int>(i);
      }
      num_columns_ = static_cast<int>(names.size());
      for (const auto& r : required) {
        if (!index_.count(r)) {
          return DataError(path, header_line_, r, "required column missing from header");
        }
      }
      return Status::Ok();
    }
    BRIDGENAV_RETURN_IF_ERROR(reader_.status());
    return DataError(path, 0, "", "no header line (file empty or only comments)");
  }

  // Next data row; false at end (check *status). A data line that ends the
  // file without a newline is skipped and reported (kTruncatedLastLine): cut
  // inside its last field it would still parse ("0.0012" as "0.").
  bool Next(Status* status) {
    while (reader_.Next(&line_)) {
      if (IsBlankOrComment(line_)) continue;
      if (!reader_.last_line_terminated()) {
        skipped_truncated_ = true;
        *status = SkipTruncatedLastLine(log_, path(), line(), line_);
        return false;
      }
      SplitDelimited(line_, ',', &fields_);
      if (static_cast<int>(fields_.size()) != num_columns_) {
        *status = DataError(path(), line(), "",
                            "expected " + std::to_string(num_columns_) +
                                " comma-separated fields (as in the header), found " +
                                std::to_string(fields_.size()));
        return false;
      }
      return true;
    }
    *status = reader_.status();
    return false;
  }

  bool Has(const std::string& name) const { return index_.count(name) > 0; }
  // Field text of a column (empty view if the column is absent).
  std::string_view Field(const std::string& name) const {
    const auto it = index_.find(name);
    return it == index_.end() ? std::string_view() : fields_[it->second];
  }
  Status Double(const std::string& name, double* out) const {
    return ParseDouble(Field(name), path(), line(), name, out);
  }
  // Three columns that are either all empty/absent (returns false in *present)
  // or all numbers.
  Status OptionalTriple(const std::string names[3], Eigen::Vector3d* out,
                        bool* present) const {
    int n_empty = 0;
    for (int i = 0; i < 3; ++i) n_empty += Field(names[i]).empty() ? 1 : 0;
    if (n_empty == 3) {
      *present = false;
      return Status::Ok();
    }
    for (int i = 0; i < 3; ++i) {
      if (Field(names[i]).empty()) {
        return DataError(path(), line(), names[i],
                         "empty while the other two of the triple are given");
      }
      BRIDGENAV_RETURN_IF_ERROR(Double(names[i], &(*out)[i]));
    }
    *present = true;
    return Status::Ok();
  }
  // Three standard deviations, each empty (NaN, unknown) or > 0.
  Status OptionalStd(const std::string names[3], Eigen::Vector3d* out) const {
    for (int i = 0; i < 3; ++i) {
      if (Field(names[i]).empty()) {
        (*out)[i] = kNaN;
      } else {
        BRIDGENAV_RETURN_IF_ERROR(
            ParsePositive(Field(names[i]), path(), line(), names[i], &(*out)[i]));
      }
    }
    return Status::Ok();
  }
  const std::string& path() const { return reader_.path(); }
  int line() const { return reader_.line_number(); }
  bool skipped_truncated_line() const { return skipped_truncated_; }

 private:
  InputLog* log_ = nullptr;
  bool skipped_truncated_ = false;
  LineReader reader_;
  std::map<std::string, int> index_;
  int num_columns_ = 0;
  int header_line_ = 0;
  std::string line_;
  std::vector<std::string_view> fields_;
};

const std::string kImuIncTime = "t_gps_s";
const std::string kImuIncColumns[] = {"dtheta_x_rad", "dtheta_y_rad", "dtheta_z_rad",
                                      "dvel_x_mps",   "dvel_y_mps",   "dvel_z_mps"};
const std::string kImuRateColumns[] = {"gyro_x_radps", "gyro_y_radps", "gyro_z_radps",
                                       "acc_x_mps2",   "acc_y_mps2",   "acc_z_mps2"};

const std::string kGnssPosStd[3] = {"std_e_m", "std_n_m", "std_u_m"};
const std::string kGnssVel[3] = {"ve_mps", "vn_mps", "vu_mps"};
const std::string kGnssVelStd[3] = {"std_ve_mps", "std_vn_mps", "std_vu_mps"};
const std::string kAtt[3] = {"roll_deg", "pitch_deg", "heading_deg"};
const std::string kAttStd[3] = {"std_roll_deg", "std_pitch_deg", "std_heading_deg"};

std::string Join(std::initializer_list<std::string> parts) {
  std::string s;
  for (const auto& p : parts) s += (s.empty() ? "" : ",") + p;
  return s;
}

// The columns GNSS and trajectory rows share: t_gps_s (strictly after
// *prev_t unless prev_t is null), lat_deg, lon_deg, h_m -> lla in radians.
Status ReadTimeAndPosition(HeaderedCsv* csv, const double* prev_t, double* t,
                           Eigen::Vector3d* lla) {
  double lat_deg, lon_deg;
  BRIDGENAV_RETURN_IF_ERROR(csv->Double("t_gps_s", t));
  BRIDGENAV_RETURN_IF_ERROR(CheckTimeIncreasing(csv->path(), csv->line(), "t_gps_s",
                                                prev_t == nullptr,
                                                prev_t ? *prev_t : 0.0, *t));
  BRIDGENAV_RETURN_IF_ERROR(csv->Double("lat_deg", &lat_deg));
  BRIDGENAV_RETURN_IF_ERROR(csv->Double("lon_deg", &lon_deg));
  BRIDGENAV_RETURN_IF_ERROR(CheckLatLonDeg(csv->path(), csv->line(), lat_deg, lon_deg));
  BRIDGENAV_RETURN_IF_ERROR(csv->Double("h_m", &(*lla)[2]));
  BRIDGENAV_RETURN_IF_ERROR(CheckHeight(csv->path(), csv->line(), "h_m", (*lla)[2]));
  (*lla)[0] = DegToRad(lat_deg);
  (*lla)[1] = DegToRad(lon_deg);
  return Status::Ok();
}

}  // namespace

// ---- IMU ----------------------------------------------------------------------

namespace {

// Rows of a project IMU CSV, read one at a time (batch and streaming
// readers share it).
class ImuCsvRows {
 public:
  Status Open(const std::string& path, InputLog* log) {
    path_ = path;
    std::vector<std::string> known = {kImuIncTime, "dt_s"};
    for (const auto& c : kImuIncColumns) known.push_back(c);
    for (const auto& c : kImuRateColumns) known.push_back(c);
    BRIDGENAV_RETURN_IF_ERROR(csv_.Open(path, known, {kImuIncTime}, log));
    bool has_inc = true, has_rate = true;
    for (const auto& c : kImuIncColumns) has_inc = has_inc && csv_.Has(c);
    for (const auto& c : kImuRateColumns) has_rate = has_rate && csv_.Has(c);
    if (has_inc == has_rate) {
      return DataError(
          path, 0, "",
          "header must hold exactly one IMU form: increments (dt_s,dtheta_x_rad,"
          "...,dvel_z_mps) or rates (gyro_x_radps,...,acc_z_mps2)");
    }
    if (has_inc && !csv_.Has("dt_s")) {
      return DataError(path, 0, "dt_s", "increment form needs a dt_s column");
    }
    kind_ = has_inc ? ImuRowKind::kIncrement : ImuRowKind::kRate;
    cols_ = has_inc ? kImuIncColumns : kImuRateColumns;
    return Status::Ok();
  }

  // Next row into *r: true; false at the end (then check *st).
  bool Next(RawImuRow* r, Status* st) {
    if (!csv_.Next(st)) return false;
    r->line = csv_.line();
    r->dt = kNaN;
    *st = Parse(r);
    if (!st->ok()) return false;
    ++rows_read_;
    return true;
  }

  ImuRowKind kind() const { return kind_; }
  int64_t rows_read() const { return rows_read_; }
  int64_t partial_lines_skipped() const { return csv_.skipped_truncated_line() ? 1 : 0; }
  const std::string& path() const { return path_; }

 private:
  Status Parse(RawImuRow* r) {
    BRIDGENAV_RETURN_IF_ERROR(csv_.Double(kImuIncTime, &r->t));
    for (int i = 0; i < 3; ++i) {
      BRIDGENAV_RETURN_IF_ERROR(csv_.Double(cols_[i], &r->gyro[i]));
      BRIDGENAV_RETURN_IF_ERROR(csv_.Double(cols_[3 + i], &r->acc[i]));
    }
    // Increment rows need their interval; rate rows may carry it (optional).
    if (kind_ == ImuRowKind::kIncrement || (csv_.Has("dt_s") && !csv_.Field("dt_s").empty())) {
      BRIDGENAV_RETURN_IF_ERROR(
          ParsePositive(csv_.Field("dt_s"), path_, csv_.line(), "dt_s", &r->dt));
    }
    return Status::Ok();
  }

  HeaderedCsv csv_;
  std::string path_;
  ImuRowKind kind_ = ImuRowKind::kIncrement;
  const std::string* cols_ = nullptr;
  int64_t rows_read_ = 0;
};

// Streaming reader: the nominal dt comes from a look-ahead window of
// kLookahead rows, then rows are read and sequenced one at a time.
class ImuCsvStream final : public ImuSource {
 public:
  static constexpr size_t kLookahead = 201;

  Status Open(const std::string& path, InputLog* log) {
    BRIDGENAV_RETURN_IF_ERROR(rows_.Open(path, log));
    Status st;
    RawImuRow r;
    while (lookahead_.size() < kLookahead && rows_.Next(&r, &st)) lookahead_.push_back(r);
    BRIDGENAV_RETURN_IF_ERROR(st);
    const double nominal = NominalImuInterval(lookahead_);
    if (!(nominal > 0.0)) {
      return DataError(path, 0, "",
                       "fewer than two IMU samples with increasing time: no sampling interval");
    }
    sequencer_ =
        std::make_unique<ImuSequencer>(rows_.kind(), path, nominal, &stats_, log);
    return Status::Ok();
  }

  StatusOr<bool> Next(ImuSample* sample) override {
    RawImuRow r;
    while (true) {
      if (next_ < lookahead_.size()) {
        r = lookahead_[next_++];
      } else {
        Status st;
        if (!rows_.Next(&r, &st)) {
          if (!st.ok()) return st;
          return false;
        }
      }
      BRIDGENAV_ASSIGN_OR_RETURN(const bool produced, sequencer_->Add(r, sample));
      if (produced) return true;
    }
  }

 private:
  ImuCsvRows rows_;
  std::vector<RawImuRow> lookahead_;
  size_t next_ = 0;
  ImuSequenceStats stats_;
  std::unique_ptr<ImuSequencer> sequencer_;
};

}  // namespace

StatusOr<ImuData> ReadImuCsv(const std::string& path, InputLog* log) {
  ImuCsvRows reader;
  BRIDGENAV_RETURN_IF_ERROR(reader.Open(path, log));
  std::vector<RawImuRow> rows;
  RawImuRow r;
  Status st;
  while (reader.Next(&r, &st)) rows.push_back(r);
  BRIDGENAV_RETURN_IF_ERROR(st);
  ImuSequenceStats stats;
  stats.rows_read = reader.rows_read();
  stats.partial_lines_skipped = reader.partial_lines_skipped();
  return BuildImuSequence(rows, reader.kind(), path, stats, log);
}

StatusOr<std::unique_ptr<ImuSource>> OpenImuCsvStream(const std::string& path,
                                                      InputLog* log) {
  auto stream = std::make_unique<ImuCsvStream>();
  BRIDGENAV_RETURN_IF_ERROR(stream->Open(path, log));
  return std::unique_ptr<ImuSource>(std::move(stream));
}

Status WriteImuCsv(const std::string& path, const std::vector<ImuSample>& samples) {
  BRIDGENAV_RETURN_IF_ERROR(CheckImuForWriting(path, samples));
  AtomicFileWriter w;
  BRIDGENAV_RETURN_IF_ERROR(w.Open(path));
  std::ostream& o = w.stream();
  o << "# bridgenav IMU increments over (t - dt, t], body frame RFU, GPS time "
       "(docs/formats.md)\n";
  o << Join({kImuIncTime, "dt_s"});
  for (const auto& c : kImuIncColumns) o << ',' << c;
  o << '\n';
  for (const ImuSample& s : samples) {
    o << FormatDouble(s.t) << ',' << FormatDouble(s.dt);
    for (int i = 0; i < 3; ++i) o << ',' << FormatDouble(s.dtheta[i]);
    for (int i = 0; i < 3; ++i) o << ',' << FormatDouble(s.dvel[i]);
    o << '\n';
  }
  return w.Commit();
}

// ---- GNSS -----------------------------------------------------------------------

StatusOr<GnssData> ReadGnssCsv(const std::string& path, InputLog* log) {
  std::vector<std::string> known = {"t_gps_s", "lat_deg",  "lon_deg", "h_m",
                                    "num_sats", "quality", "hdop"};
  for (const auto* group : {kGnssPosStd, kGnssVel, kGnssVelStd}) {
    for (int i = 0; i < 3; ++i) known.push_back(group[i]);
  }
  HeaderedCsv csv;
  BRIDGENAV_RETURN_IF_ERROR(
      csv.Open(path, known, {"t_gps_s", "lat_deg", "lon_deg", "h_m"}, log));
  GnssData data;
  Status st;
  while (csv.Next(&st)) {
    GnssSample s;
    BRIDGENAV_RETURN_IF_ERROR(ReadTimeAndPosition(
        &csv, data.samples.empty() ? nullptr : &data.samples.back().t, &s.t, &s.lla));
    BRIDGENAV_RETURN_IF_ERROR(csv.OptionalStd(kGnssPosStd, &s.pos_std));
    BRIDGENAV_RETURN_IF_ERROR(csv.OptionalTriple(kGnssVel, &s.v_n, &s.has_velocity));
    BRIDGENAV_RETURN_IF_ERROR(csv.OptionalStd(kGnssVelStd, &s.vel_std));
    if (!s.has_velocity) {
      s.v_n.setZero();
      if (!s.vel_std.array().isNaN().all()) {
        return DataError(path, csv.line(), "std_ve_mps",
                         "velocity standard deviations given without a velocity");
      }
    }
    int64_t v = 0;
    if (!csv.Field("num_sats").empty()) {
      BRIDGENAV_RETURN_IF_ERROR(
          ParseInt(csv.Field("num_sats"), path, csv.line(), "num_sats", &v));
      if (v < 0 || v > 200)
        return DataError(path, csv.line(), "num_sats", "outside [0, 200]");
      s.num_satellites = static_cast<int>(v);
    }
    if (!csv.Field("quality").empty()) {
      BRIDGENAV_RETURN_IF_ERROR(
          ParseInt(csv.Field("quality"), path, csv.line(), "quality", &v));
      if (v < 0 || v > 6 || v == 3) {
        return DataError(
            path, csv.line(), "quality",
            "must be 0 none, 1 single, 2 DGNSS, 4 RTK fixed, 5 RTK float or 6 DR");
      }
      s.quality = static_cast<int>(v);
    }
    if (!csv.Field("hdop").empty()) {
      BRIDGENAV_RETURN_IF_ERROR(
          ParseDouble(csv.Field("hdop"), path, csv.line(), "hdop", &s.hdop));
      if (!(s.hdop > 0.0)) return DataError(path, csv.line(), "hdop", "must be > 0");
    }
    data.samples.push_back(s);
  }
  BRIDGENAV_RETURN_IF_ERROR(st);
  return data;
}

Status WriteGnssCsv(const std::string& path, const std::vector<GnssSample>& samples) {
  BRIDGENAV_RETURN_IF_ERROR(CheckGnssForWriting(path, samples));
  AtomicFileWriter w;
  BRIDGENAV_RETURN_IF_ERROR(w.Open(path));
  std::ostream& o = w.stream();
  o << "# bridgenav GNSS solutions, WGS-84 ellipsoidal height, ENU std/velocity, GPS "
       "time "
       "(docs/formats.md)\n";
  o << "t_gps_s,lat_deg,lon_deg,h_m";
  for (const auto* group : {kGnssPosStd, kGnssVel, kGnssVelStd}) {
    for (int i = 0; i < 3; ++i) o << ',' << group[i];
  }
  // The optional hdop column only when some sample has one (NMEA input), so
  // that files without it stay as they were.
  bool any_hdop = false;
  for (const GnssSample& s : samples) any_hdop = any_hdop || std::isfinite(s.hdop);
  o << ",num_sats,quality" << (any_hdop ? ",hdop" : "") << "\n";
  for (const GnssSample& s : samples) {
    o << FormatDouble(s.t) << ',' << FormatDouble(RadToDeg(s.lla[0])) << ','
      << FormatDouble(RadToDeg(s.lla[1])) << ',' << FormatDouble(s.lla[2]);
    for (int i = 0; i < 3; ++i) o << ',' << FormatDouble(s.pos_std[i]);
    for (int i = 0; i < 3; ++i)
      o << ',' << (s.has_velocity ? FormatDouble(s.v_n[i]) : "");
    for (int i = 0; i < 3; ++i)
      o << ',' << (s.has_velocity ? FormatDouble(s.vel_std[i]) : "");
    o << ',';
    if (s.num_satellites >= 0) o << s.num_satellites;
    o << ',' << s.quality;
    if (any_hdop) o << ',' << FormatDouble(s.hdop);
    o << '\n';
  }
  return w.Commit();
}

// ---- Odometer ---------------------------------------------------------------------

StatusOr<std::vector<OdometerSample>> ReadOdometerCsv(const std::string& path,
                                                      const OdometerReadOptions& options,
                                                      InputLog* log) {
  HeaderedCsv csv;
  BRIDGENAV_RETURN_IF_ERROR(
      csv.Open(path, {"t_gps_s", "speed_mps", "ticks", "std_mps"}, {"t_gps_s"}, log));
  const bool speed_form = csv.Has("speed_mps");
  if (speed_form == csv.Has("ticks")) {
    return DataError(path, 0, "", "header must hold exactly one of speed_mps or ticks");
  }
  const double d = options.distance_per_tick_m;
  if (!speed_form && !(d > 0.0 && std::isfinite(d))) {
    return DataError(path, 0, "ticks",
                     "a ticks file needs the distance per tick (> 0 m; e.g. "
                     "odometer.distance_per_tick_m)");
  }
  // Tick counts beyond 2^53 would lose integer precision as doubles (and
  // their difference could overflow): refused.
  constexpr int64_t kMaxTicks = int64_t{1} << 53;
  std::vector<OdometerSample> out;
  Status st;
  bool have_prev = false;
  double prev_t = 0.0;
  int64_t prev_ticks = 0;
  while (csv.Next(&st)) {
    double t;
    BRIDGENAV_RETURN_IF_ERROR(csv.Double("t_gps_s", &t));
    BRIDGENAV_RETURN_IF_ERROR(
        CheckTimeIncreasing(path, csv.line(), "t_gps_s", !have_prev, prev_t, t));
    OdometerSample s;
    s.t = t;
    if (!csv.Field("std_mps").empty()) {
      BRIDGENAV_RETURN_IF_ERROR(
          ParsePositive(csv.Field("std_mps"), path, csv.line(), "std_mps", &s.std_mps));
    }
    if (speed_form) {
      BRIDGENAV_RETURN_IF_ERROR(csv.Double("speed_mps", &s.speed_mps));
      out.push_back(s);
    } else {
      int64_t n = 0;
      BRIDGENAV_RETURN_IF_ERROR(ParseInt(csv.Field("ticks"), path, csv.line(), "ticks", &n));
      if (n > kMaxTicks || n < -kMaxTicks) {
        return DataError(path, csv.line(), "ticks", "outside +-2^53");
      }
      if (have_prev) {
        s.speed_mps = static_cast<double>(n - prev_ticks) * d / (t - prev_t);
        if (!std::isfinite(s.speed_mps)) {
          return DataError(path, csv.line(), "ticks", "speed is not finite");
        }
        out.push_back(s);
      }
      prev_ticks = n;
    }
    have_prev = true;
    prev_t = t;
  }
  BRIDGENAV_RETURN_IF_ERROR(st);
  return out;
}

Status WriteOdometerCsv(const std::string& path, const std::vector<OdometerSample>& samples) {
  for (size_t k = 0; k < samples.size(); ++k) {
    const OdometerSample& s = samples[k];
    std::string what;
    if (!std::isfinite(s.t) || !std::isfinite(s.speed_mps)) {
      what = "time or speed is not finite";
    } else if (k > 0 && !(s.t > samples[k - 1].t)) {
      what = "time is not after the previous sample's";
    } else if (!std::isnan(s.std_mps) && !(s.std_mps > 0.0 && std::isfinite(s.std_mps))) {
      what = "std_mps must be > 0 or NaN (unknown)";
    }
    if (!what.empty()) {
      return Status::Error(path + ": sample " + std::to_string(k) + " (t = " +
                           FormatDouble(s.t) + " s): " + what + "; nothing written");
    }
  }
  AtomicFileWriter w;
  BRIDGENAV_RETURN_IF_ERROR(w.Open(path));
  std::ostream& o = w.stream();
  o << "# bridgenav odometer: forward speed over the interval ending at t, GPS time "
       "(docs/formats.md)\n";
  o << "t_gps_s,speed_mps,std_mps\n";
  for (const OdometerSample& s : samples) {
    o << FormatDouble(s.t) << ',' << FormatDouble(s.speed_mps) << ','
      << (std::isnan(s.std_mps) ? "" : FormatDouble(s.std_mps)) << '\n';
  }
  return w.Commit();
}

// ---- Trajectory -------------------------------------------------------------------

StatusOr<Trajectory> ReadTrajectoryCsv(const std::string& path, InputLog* log) {
  std::vector<std::string> known = {"t_gps_s", "lat_deg", "lon_deg", "h_m", "source"};
  for (const auto* group : {kGnssVel, kAtt, kGnssPosStd, kGnssVelStd, kAttStd}) {
    for (int i = 0; i < 3; ++i) known.push_back(group[i]);
  }
  HeaderedCsv csv;
  BRIDGENAV_RETURN_IF_ERROR(
      csv.Open(path, known, {"t_gps_s", "lat_deg", "lon_deg", "h_m"}, log));
  Trajectory traj;
  Status st;
  while (csv.Next(&st)) {
    TrajectoryPoint p;
    NavState<double>& s = p.state;
    BRIDGENAV_RETURN_IF_ERROR(ReadTimeAndPosition(
        &csv, traj.empty() ? nullptr : &traj.back().state.t, &s.t, &s.lla));
    BRIDGENAV_RETURN_IF_ERROR(csv.OptionalTriple(kGnssVel, &s.v_n, &p.has_velocity));
    if (!p.has_velocity) s.v_n.setZero();
    Eigen::Vector3d att_deg;
    BRIDGENAV_RETURN_IF_ERROR(csv.OptionalTriple(kAtt, &att_deg, &p.has_attitude));
    if (p.has_attitude) {
      s.q_nb =
          AttitudeToQnb(DegToRad(att_deg[0]), DegToRad(att_deg[1]), DegToRad(att_deg[2]));
    }
    BRIDGENAV_RETURN_IF_ERROR(csv.OptionalStd(kGnssPosStd, &p.pos_std));
    BRIDGENAV_RETURN_IF_ERROR(csv.OptionalStd(kGnssVelStd, &p.vel_std));
    Eigen::Vector3d att_std_deg;
    BRIDGENAV_RETURN_IF_ERROR(csv.OptionalStd(kAttStd, &att_std_deg));
    p.att_std = att_std_deg * kDegToRad;  // NaN stays NaN
    if (!ParseSolutionSource(std::string(csv.Field("source")), &p.source)) {
      return DataError(path, csv.line(), "source",
                       "unknown source '" + std::string(csv.Field("source")) +
                           "' (reference, gnss, free-inertial, filter, smoother or empty)");
    }
    traj.push_back(std::move(p));
  }
  BRIDGENAV_RETURN_IF_ERROR(st);
  return traj;
}

struct TrajectoryCsvWriter::Impl {
  AtomicFileWriter file;
  std::string path;
  double min_interval_s = 0.0;
  int64_t appended = 0;
  int64_t written = 0;
  double last_t = 0.0;          // time of the last appended point
  double last_written_t = 0.0;  // time of the last written point
  bool has_pending = false;     // a skipped point, written at Commit if last
  TrajectoryPoint pending;

  void Write(const TrajectoryPoint& p) {
    std::ostream& o = file.stream();
    const NavState<double>& s = p.state;
    o << FormatDouble(s.t) << ',' << FormatDouble(RadToDeg(s.lla[0])) << ','
      << FormatDouble(RadToDeg(s.lla[1])) << ',' << FormatDouble(s.lla[2]);
    for (int i = 0; i < 3; ++i) o << ',' << (p.has_velocity ? FormatDouble(s.v_n[i]) : "");
    const Eigen::Vector3d att = QnbToAttitude(s.q_nb);
    for (int i = 0; i < 3; ++i)
      o << ',' << (p.has_attitude ? FormatDouble(RadToDeg(att[i])) : "");
    for (int i = 0; i < 3; ++i) o << ',' << FormatDouble(p.pos_std[i]);
    for (int i = 0; i < 3; ++i) o << ',' << FormatDouble(p.vel_std[i]);
    for (int i = 0; i < 3; ++i) o << ',' << FormatDouble(RadToDeg(p.att_std[i]));
    o << ',' << SolutionSourceName(p.source) << '\n';
    last_written_t = s.t;
    ++written;
  }
};

TrajectoryCsvWriter::TrajectoryCsvWriter() : impl_(std::make_unique<Impl>()) {}
TrajectoryCsvWriter::~TrajectoryCsvWriter() = default;

Status TrajectoryCsvWriter::Open(const std::string& path, double min_interval_s) {
  if (!(min_interval_s >= 0.0) || !std::isfinite(min_interval_s)) {
    return Status::Error(path + ": output interval must be finite and >= 0");
  }
  impl_->path = path;
  impl_->min_interval_s = min_interval_s;
  BRIDGENAV_RETURN_IF_ERROR(impl_->file.Open(path));
  std::ostream& o = impl_->file.stream();
  o << "# bridgenav trajectory: WGS-84 ellipsoidal height, ENU velocity, attitude of the "
       "RFU "
       "body (heading clockwise from north), GPS time (docs/formats.md)\n";
  o << "t_gps_s,lat_deg,lon_deg,h_m";
  for (const auto* group : {kGnssVel, kAtt, kGnssPosStd, kGnssVelStd, kAttStd}) {
    for (int i = 0; i < 3; ++i) o << ',' << group[i];
  }
  o << ",source\n";
  return Status::Ok();
}

Status TrajectoryCsvWriter::Append(const TrajectoryPoint& p) {
  Impl& m = *impl_;
  const std::string what = TrajectoryPointProblem(p);
  if (!std::isfinite(p.state.t) || (m.appended > 0 && !(p.state.t > m.last_t)) ||
      !what.empty()) {
    const std::string reason = !std::isfinite(p.state.t) ? "time is not finite"
                               : !what.empty()           ? what
                                                         : "time is not after the previous sample's";
    return Status::Error(m.path + ": sample " + std::to_string(m.appended) +
                         " (t = " + FormatDouble(p.state.t) + " s): " + reason +
                         "; nothing written");
  }
  const bool first = m.appended == 0;
  ++m.appended;
  m.last_t = p.state.t;
  if (first || p.state.t >= m.last_written_t + m.min_interval_s - 1e-9) {
    m.Write(p);
    m.has_pending = false;
  } else {
    m.pending = p;
    m.has_pending = true;
  }
  return Status::Ok();
}

Status TrajectoryCsvWriter::Commit() {
  if (impl_->has_pending) impl_->Write(impl_->pending);  // the last epoch is always kept
  impl_->has_pending = false;
  return impl_->file.Commit();
}

int64_t TrajectoryCsvWriter::written() const { return impl_->written; }

Status WriteTrajectoryCsv(const std::string& path, const Trajectory& trajectory) {
  BRIDGENAV_RETURN_IF_ERROR(CheckTrajectoryForWriting(path, trajectory));
  TrajectoryCsvWriter w;
  BRIDGENAV_RETURN_IF_ERROR(w.Open(path));
  for (const TrajectoryPoint& p : trajectory) BRIDGENAV_RETURN_IF_ERROR(w.Append(p));
  return w.Commit();
}

}  // namespace bridgenav::io
