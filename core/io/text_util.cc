#include "core/io/text_util.h"

#include <zlib.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <system_error>

namespace bridgenav::io {

LineReader::~LineReader() {
  if (gz_ != nullptr) gzclose(static_cast<gzFile>(gz_));
}

Status LineReader::Open(const std::string& path) {
  path_ = path;
  line_number_ = 0;
  terminated_ = true;
  status_ = Status::Ok();
  gz_ = gzopen(path.c_str(), "rb");
  if (gz_ == nullptr) {
    status_ = Status::Error(path + ": cannot open for reading");
    return status_;
  }
  gzbuffer(static_cast<gzFile>(gz_), 1 << 17);
  buffer_.resize(1 << 16);
  pos_ = end_ = 0;
  return Status::Ok();
}

bool LineReader::Next(std::string* line) {
  line->clear();
  if (gz_ == nullptr || !status_.ok()) return false;
  gzFile f = static_cast<gzFile>(gz_);
  bool got_any = false;
  while (true) {
    if (pos_ == end_) {
      const int n = gzread(f, buffer_.data(), static_cast<unsigned>(buffer_.size()));
      int err = Z_OK;
      const char* msg = gzerror(f, &err);
      // Z_BUF_ERROR: a truncated gzip stream; what was read is the last,
      // unterminated line.
      if (n < 0 || (err != Z_OK && err != Z_BUF_ERROR)) {
        status_ = Status::Error(path_ + ":" + std::to_string(line_number_ + 1) +
                                ": read error: " + msg);
        return false;
      }
      if (n == 0) {
        if (!got_any) return false;
        terminated_ = false;
        break;
      }
      pos_ = 0;
      end_ = static_cast<size_t>(n);
    }
    got_any = true;
    const char* start = buffer_.data() + pos_;
    const char* nl = static_cast<const char*>(std::memchr(start, '\n', end_ - pos_));
    const size_t take = nl != nullptr ? static_cast<size_t>(nl - start) : end_ - pos_;
    line->append(start, take);
    pos_ += take + (nl != nullptr ? 1 : 0);
    if (line->size() > kMaxLineBytes) {
      status_ = Status::Error(path_ + ":" + std::to_string(line_number_ + 1) +
                              ": line longer than " + std::to_string(kMaxLineBytes) +
                              " bytes (not a text file?)");
      return false;
    }
    if (nl != nullptr) {
      terminated_ = true;
      break;
    }
  }
  if (!line->empty() && line->back() == '\r') line->pop_back();
  ++line_number_;
  return true;
}

std::string_view Trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool IsBlankOrComment(std::string_view line, char comment) {
  const std::string_view t = Trim(line);
  return t.empty() || t.front() == comment;
}

void SplitDelimited(std::string_view line, char delim,
                    std::vector<std::string_view>* fields) {
  fields->clear();
  size_t start = 0;
  while (true) {
    const size_t pos = line.find(delim, start);
    if (pos == std::string_view::npos) {
      fields->push_back(Trim(line.substr(start)));
      return;
    }
    fields->push_back(Trim(line.substr(start, pos - start)));
    start = pos + 1;
  }
}

void SplitWhitespace(std::string_view line, std::vector<std::string_view>* fields,
                     bool also_commas) {
  fields->clear();
  auto is_sep = [also_commas](char c) {
    return c == ' ' || c == '\t' || c == '\r' || (also_commas && c == ',');
  };
  size_t i = 0;
  const size_t n = line.size();
  while (i < n) {
    while (i < n && is_sep(line[i])) ++i;
    if (i >= n) break;
    const size_t b = i;
    while (i < n && !is_sep(line[i])) ++i;
    fields->push_back(line.substr(b, i - b));
  }
}

Status ParseDouble(std::string_view text, const std::string& file, int line,
                   std::string_view field, double* out) {
  std::string_view t = Trim(text);
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return DataError(file, line, std::string(field), "empty value");
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec == std::errc::result_out_of_range) {
    return DataError(file, line, std::string(field),
                     "number out of range: '" + std::string(t) + "'");
  }
  if (ec != std::errc() || ptr != t.data() + t.size()) {
    return DataError(file, line, std::string(field),
                     "not a number: '" + std::string(t) + "'");
  }
  if (!std::isfinite(v)) {
    return DataError(file, line, std::string(field),
                     "value is not finite (NaN/inf): '" + std::string(t) + "'");
  }
  *out = v;
  return Status::Ok();
}

Status ParseInt(std::string_view text, const std::string& file, int line,
                std::string_view field, int64_t* out) {
  std::string_view t = Trim(text);
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return DataError(file, line, std::string(field), "empty value");
  int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || ptr != t.data() + t.size()) {
    return DataError(file, line, std::string(field),
                     "not an integer: '" + std::string(t) + "'");
  }
  *out = v;
  return Status::Ok();
}

Status ParsePositive(std::string_view text, const std::string& file, int line,
                     std::string_view field, double* out) {
  BRIDGENAV_RETURN_IF_ERROR(ParseDouble(text, file, line, field, out));
  if (!(*out > 0.0)) {
    return DataError(file, line, std::string(field),
                     "must be > 0 (a standard deviation or interval), got '" +
                         std::string(Trim(text)) + "'");
  }
  return Status::Ok();
}

Status SkipTruncatedLastLine(InputLog* log, const std::string& file, int line,
                             std::string_view text) {
  InputLog local;
  return LogOr(log, &local).Skip(file, line, "", kTruncatedLastLine, Excerpt(Trim(text)));
}

std::string Excerpt(std::string_view t) {
  constexpr size_t kMax = 60;
  std::string out;
  for (size_t i = 0; i < t.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(t[i]);
    out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  return "'" + out + (t.size() > kMax ? "...'" : "'");
}

bool TextRows::Next(Status* status) {
  while (reader_.Next(&line_)) {
    const std::string_view t = Trim(line_);
    if (t.empty() || comment_chars_.find(t.front()) != std::string::npos) continue;
    if (!reader_.last_line_terminated()) {
      skipped_truncated_ = true;
      *status = SkipTruncatedLastLine(log_, path(), line(), line_);
      return false;
    }
    SplitWhitespace(line_, &fields_, also_commas_);
    return true;
  }
  *status = reader_.status();
  return false;
}

Status TextRows::ExpectColumns(std::initializer_list<int> allowed,
                               const std::string& what) const {
  for (int n : allowed) {
    if (static_cast<int>(fields_.size()) == n) return Status::Ok();
  }
  std::string list;
  for (int n : allowed) list += (list.empty() ? "" : " or ") + std::to_string(n);
  return DataError(
      path(), line(), "",
      what + ": expected " + list + " columns, found " + std::to_string(fields_.size()));
}

Status ParseDateTime(std::string_view date, std::string_view time,
                     const std::string& file, int line, std::string_view field,
                     CalendarTime* out) {
  const std::string d(Trim(date)), t(Trim(time));
  CalendarTime c;
  char s1 = 0, s2 = 0, c1 = 0, c2 = 0;
  int n_date = 0, n_time = 0;
  const bool date_ok = std::sscanf(d.c_str(), "%4d%c%2d%c%2d%n", &c.year, &s1, &c.month,
                                   &s2, &c.day, &n_date) == 5 &&
                       n_date == static_cast<int>(d.size()) && s1 == s2 &&
                       (s1 == '/' || s1 == '-');
  const bool time_ok = std::sscanf(t.c_str(), "%2d%c%2d%c%lf%n", &c.hour, &c1, &c.minute,
                                   &c2, &c.second, &n_time) == 5 &&
                       n_time == static_cast<int>(t.size()) && c1 == ':' && c2 == ':';
  if (!date_ok || !time_ok) {
    return DataError(file, line, std::string(field),
                     "cannot parse date/time '" + d + " " + t +
                         "' (expected YYYY/MM/DD hh:mm:ss.sss)");
  }
  if (c.month < 1 || c.month > 12 || c.day < 1 || c.day > 31 || c.hour > 23 ||
      c.minute > 59 || !(c.second >= 0.0 && c.second < 61.0)) {
    return DataError(file, line, std::string(field),
                     "date/time '" + d + " " + t + "' has a field out of range");
  }
  *out = c;
  return Status::Ok();
}

Status CheckTimeIncreasing(const std::string& file, int line, std::string_view field,
                           bool first, double t_prev, double t) {
  if (!first && !(t > t_prev)) {
    return DataError(file, line, std::string(field),
                     "time " + FormatDouble(t) + " s is not after the previous " +
                         FormatDouble(t_prev) + " s (time must increase strictly)");
  }
  return Status::Ok();
}

Status CheckLatLonDeg(const std::string& file, int line, double lat_deg, double lon_deg) {
  if (lat_deg < -90.0 || lat_deg > 90.0) {
    return DataError(file, line, "lat_deg", "outside [-90, 90] deg");
  }
  if (lon_deg < -180.0 || lon_deg > 360.0) {
    return DataError(file, line, "lon_deg", "outside [-180, 360] deg");
  }
  return Status::Ok();
}

Status CheckHeight(const std::string& file, int line, std::string_view field,
                   double h_m) {
  if (h_m < -1.0e4 || h_m > 1.0e5) {
    return DataError(
        file, line, std::string(field),
        "height " + FormatDouble(h_m) + " m outside [-10000, 100000] m (units?)");
  }
  return Status::Ok();
}

namespace {

Status SampleError(const std::string& path, size_t k, double t, const std::string& what) {
  return Status::Error(path + ": sample " + std::to_string(k) +
                       " (t = " + FormatDouble(t) + " s): " + what + "; nothing written");
}

template <typename Sample, typename TimeOf, typename CheckOne>
Status CheckSequence(const std::string& path, const std::vector<Sample>& samples,
                     TimeOf time_of, CheckOne check_one) {
  for (size_t k = 0; k < samples.size(); ++k) {
    const double t = time_of(samples[k]);
    if (!std::isfinite(t)) return SampleError(path, k, t, "time is not finite");
    if (k > 0 && !(t > time_of(samples[k - 1]))) {
      return SampleError(path, k, t, "time is not after the previous sample's");
    }
    const std::string what = check_one(samples[k]);
    if (!what.empty()) return SampleError(path, k, t, what);
  }
  return Status::Ok();
}

}  // namespace

Status CheckImuForWriting(const std::string& path,
                          const std::vector<ImuSample>& samples) {
  return CheckSequence(
      path, samples, [](const ImuSample& s) { return s.t; },
      [](const ImuSample& s) -> std::string {
        if (!(s.dt > 0.0) || !std::isfinite(s.dt)) return "dt must be finite and > 0";
        if (!s.dtheta.allFinite() || !s.dvel.allFinite())
          return "increment is not finite";
        return "";
      });
}

Status CheckGnssForWriting(const std::string& path,
                           const std::vector<GnssSample>& samples) {
  return CheckSequence(
      path, samples, [](const GnssSample& s) { return s.t; },
      [](const GnssSample& s) -> std::string {
        if (!s.lla.allFinite()) return "position is not finite";
        if (s.has_velocity && !s.v_n.allFinite()) return "velocity is not finite";
        return "";
      });
}

std::string TrajectoryPointProblem(const TrajectoryPoint& p) {
  if (!p.state.lla.allFinite()) return "position is not finite";
  if (p.has_velocity && !p.state.v_n.allFinite()) return "velocity is not finite";
  if (p.has_attitude && !p.state.q_nb.coeffs().allFinite()) return "attitude is not finite";
  return "";
}

Status CheckTrajectoryForWriting(const std::string& path, const Trajectory& trajectory) {
  return CheckSequence(
      path, trajectory, [](const TrajectoryPoint& p) { return p.state.t; },
      TrajectoryPointProblem);
}

std::string FormatDouble(double v) {
  if (std::isnan(v)) return std::string();
  v += 0.0;  // -0 -> 0
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  if (ec != std::errc()) return std::string();
  return std::string(buf, ptr);
}

std::string FormatFixed(double v, int decimals) {
  if (std::isnan(v)) return std::string();
  v += 0.0;  // -0 -> 0
  char buf[64];
  const auto [ptr, ec] =
      std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::fixed, decimals);
  if (ec != std::errc()) return std::string();
  return std::string(buf, ptr);
}

std::string FormatSignificant(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
  return buf;
}

}  // namespace bridgenav::io
