// KF-GINS / OB_GINS text formats (docs/formats.md): IMU increments, GNSS
// positions and truth.nav. Fields separated by blanks or commas; body frame
// FRD and navigation frame NED, converted to RFU/ENU here.
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "core/conventions.h"
#include "core/io/atomic_file.h"
#include "core/io/imu_sequence.h"
#include "core/io/readers.h"
#include "core/io/text_util.h"
#include "core/rotation.h"
#include "core/time.h"
#include "core/units.h"

namespace bridgenav::io {
namespace {

// Seconds of week are written to 1 us: GPS seconds near 1.4e9 carry only
// ~0.24 us (one ulp), so more decimals would print rounding noise.
constexpr int kSowDecimals = 6;

// Seconds of week relative to a fixed week (may exceed one week after a
// rollover, which keeps the column monotonic).
double SecondsOfWeek(double t_gps, int week) { return t_gps - week * kSecondsPerWeek; }

// A KF-GINS file without a single epoch is refused (KF-GINS itself cannot
// run on it), saying whether its only line was skipped as truncated.
Status NoRows(const TextRows& rows, const std::string& path) {
  return DataError(path, 0, "",
                   rows.skipped_truncated_line()
                       ? "no epochs (the only data line ends without a newline: truncated?)"
                       : "no epochs (no data lines)");
}

}  // namespace

// ---- IMU ------------------------------------------------------------------------

StatusOr<ImuData> ReadKfGinsImu(const std::string& path, int gps_week, InputLog* log) {
  TextRows rows("#%", /*also_commas=*/true, log);
  BRIDGENAV_RETURN_IF_ERROR(rows.Open(path));
  static const char* kNames[] = {"dtheta_x_rad", "dtheta_y_rad", "dtheta_z_rad",
                                 "dvel_x_mps",   "dvel_y_mps",   "dvel_z_mps"};
  const Eigen::Matrix3d C_rfu_frd = RfuFromFrd();
  std::vector<RawImuRow> raw;
  ImuSequenceStats stats;
  Status st;
  while (rows.Next(&st)) {
    BRIDGENAV_RETURN_IF_ERROR(
        rows.ExpectColumns({7}, "KF-GINS IMU (sow, 3 dtheta, 3 dvel)"));
    RawImuRow r;
    r.line = rows.line();
    double sow;
    BRIDGENAV_RETURN_IF_ERROR(rows.Double(0, "sow_s", &sow));
    r.t = GpsSecondsFromWeek(gps_week, sow);
    Eigen::Vector3d dtheta_frd, dvel_frd;
    for (int i = 0; i < 3; ++i) {
      BRIDGENAV_RETURN_IF_ERROR(rows.Double(1 + i, kNames[i], &dtheta_frd[i]));
      BRIDGENAV_RETURN_IF_ERROR(rows.Double(4 + i, kNames[3 + i], &dvel_frd[i]));
    }
    r.gyro = C_rfu_frd * dtheta_frd;
    r.acc = C_rfu_frd * dvel_frd;
    raw.push_back(r);
    ++stats.rows_read;
  }
  BRIDGENAV_RETURN_IF_ERROR(st);
  stats.partial_lines_skipped = rows.skipped_truncated_line() ? 1 : 0;
  return BuildImuSequence(raw, ImuRowKind::kIncrement, path, stats, log);
}

Status WriteKfGinsImu(const std::string& path, const std::vector<ImuSample>& samples) {
  BRIDGENAV_RETURN_IF_ERROR(CheckImuForWriting(path, samples));
  AtomicFileWriter w;
  BRIDGENAV_RETURN_IF_ERROR(w.Open(path));
  std::ostream& o = w.stream();
  const int week = samples.empty() ? 0 : WeekFromGpsSeconds(samples.front().t).week;
  const Eigen::Matrix3d C_frd_rfu = RfuFromFrd().transpose();
  for (const ImuSample& s : samples) {
    const Eigen::Vector3d dtheta_frd = C_frd_rfu * s.dtheta;
    const Eigen::Vector3d dvel_frd = C_frd_rfu * s.dvel;
    o << FormatFixed(SecondsOfWeek(s.t, week), kSowDecimals);
    for (int i = 0; i < 3; ++i) o << ' ' << FormatDouble(dtheta_frd[i]);
    for (int i = 0; i < 3; ++i) o << ' ' << FormatDouble(dvel_frd[i]);
    o << '\n';
  }
  return w.Commit();
}

// ---- GNSS -----------------------------------------------------------------------

StatusOr<GnssData> ReadKfGinsGnss(const std::string& path, int gps_week, InputLog* log) {
  TextRows rows("#%", /*also_commas=*/true, log);
  BRIDGENAV_RETURN_IF_ERROR(rows.Open(path));
  GnssData data;
  Status st;
  while (rows.Next(&st)) {
    BRIDGENAV_RETURN_IF_ERROR(
        rows.ExpectColumns({7, 13},
                           "KF-GINS GNSS (sow lat lon h std_n std_e std_d, or sow lat lon h "
                           "vn ve vd std_n std_e std_d std_vn std_ve std_vd)"));
    GnssSample s;
    double sow, lat_deg, lon_deg;
    BRIDGENAV_RETURN_IF_ERROR(rows.Double(0, "sow_s", &sow));
    s.t = GpsSecondsFromWeek(gps_week, sow);
    BRIDGENAV_RETURN_IF_ERROR(
        CheckTimeIncreasing(rows.path(), rows.line(), "sow_s", data.samples.empty(),
                            data.samples.empty() ? 0 : data.samples.back().t, s.t));
    BRIDGENAV_RETURN_IF_ERROR(rows.Double(1, "lat_deg", &lat_deg));
    BRIDGENAV_RETURN_IF_ERROR(rows.Double(2, "lon_deg", &lon_deg));
    BRIDGENAV_RETURN_IF_ERROR(CheckLatLonDeg(rows.path(), rows.line(), lat_deg, lon_deg));
    BRIDGENAV_RETURN_IF_ERROR(rows.Double(3, "h_m", &s.lla[2]));
    BRIDGENAV_RETURN_IF_ERROR(CheckHeight(path, rows.line(), "h_m", s.lla[2]));
    s.lla[0] = DegToRad(lat_deg);
    s.lla[1] = DegToRad(lon_deg);
    // KF-GINS order (src/fileio/gnssfileloader.h): 7 columns = sow lat lon h
    // std_n std_e std_d; 13 columns = sow lat lon h vn ve vd std_n std_e std_d
    // std_vn std_ve std_vd (the position std in columns 7-9).
    const bool with_velocity = rows.size() == 13;
    const int std0 = with_velocity ? 7 : 4;
    Eigen::Vector3d std_ned;
    BRIDGENAV_RETURN_IF_ERROR(rows.Positive(std0 + 0, "std_n_m", &std_ned[0]));
    BRIDGENAV_RETURN_IF_ERROR(rows.Positive(std0 + 1, "std_e_m", &std_ned[1]));
    BRIDGENAV_RETURN_IF_ERROR(rows.Positive(std0 + 2, "std_d_m", &std_ned[2]));
    // Standard deviations are magnitudes: permute N,E,D -> E,N,U without sign.
    s.pos_std = Eigen::Vector3d(std_ned[1], std_ned[0], std_ned[2]);
    if (with_velocity) {
      Eigen::Vector3d v_ned, vstd_ned;
      BRIDGENAV_RETURN_IF_ERROR(rows.Double(4, "vn_mps", &v_ned[0]));
      BRIDGENAV_RETURN_IF_ERROR(rows.Double(5, "ve_mps", &v_ned[1]));
      BRIDGENAV_RETURN_IF_ERROR(rows.Double(6, "vd_mps", &v_ned[2]));
      BRIDGENAV_RETURN_IF_ERROR(rows.Positive(10, "std_vn_mps", &vstd_ned[0]));
      BRIDGENAV_RETURN_IF_ERROR(rows.Positive(11, "std_ve_mps", &vstd_ned[1]));
      BRIDGENAV_RETURN_IF_ERROR(rows.Positive(12, "std_vd_mps", &vstd_ned[2]));
      s.has_velocity = true;
      s.v_n = EnuFromNed() * v_ned;
      s.vel_std = Eigen::Vector3d(vstd_ned[1], vstd_ned[0], vstd_ned[2]);
    }
    data.samples.push_back(s);
  }
  BRIDGENAV_RETURN_IF_ERROR(st);
  if (data.samples.empty()) return NoRows(rows, path);
  return data;
}

Status WriteKfGinsGnss(const std::string& path, const std::vector<GnssSample>& samples,
                       int columns) {
  if (columns != 0 && columns != 7 && columns != 13) {
    return Status::Error(path + ": KF-GINS GNSS columns must be 7, 13 or 0 (auto), got " +
                         std::to_string(columns));
  }
  BRIDGENAV_RETURN_IF_ERROR(CheckGnssForWriting(path, samples));
  // KF-GINS needs a standard deviation for every epoch.
  bool all_velocity = !samples.empty();
  for (size_t k = 0; k < samples.size(); ++k) {
    const GnssSample& s = samples[k];
    if (!(s.pos_std.array() > 0.0).all()) {
      return Status::Error(
          path + ": sample " + std::to_string(k) + " (t = " + FormatDouble(s.t) +
          " s) has no positive position standard deviation; KF-GINS needs one");
    }
    const bool v = s.has_velocity && (s.vel_std.array() > 0.0).all();
    if (columns == 13 && !v) {
      return Status::Error(path + ": sample " + std::to_string(k) + " (t = " +
                           FormatDouble(s.t) +
                           " s) has no velocity with positive deviations; the 13-column "
                           "KF-GINS layout needs one (write 7 columns)");
    }
    all_velocity = all_velocity && v;
  }
  const bool with_velocity = columns == 13 || (columns == 0 && all_velocity);
  AtomicFileWriter w;
  BRIDGENAV_RETURN_IF_ERROR(w.Open(path));
  std::ostream& o = w.stream();
  const int week = samples.empty() ? 0 : WeekFromGpsSeconds(samples.front().t).week;
  for (const GnssSample& s : samples) {
    o << FormatFixed(SecondsOfWeek(s.t, week), kSowDecimals) << ' '
      << FormatDouble(RadToDeg(s.lla[0])) << ' ' << FormatDouble(RadToDeg(s.lla[1]))
      << ' ' << FormatDouble(s.lla[2]);
    if (with_velocity) {
      const Eigen::Vector3d v_ned = EnuFromNed().transpose() * s.v_n;
      o << ' ' << FormatDouble(v_ned[0]) << ' ' << FormatDouble(v_ned[1]) << ' '
        << FormatDouble(v_ned[2]);
    }
    o << ' ' << FormatDouble(s.pos_std[1]) << ' ' << FormatDouble(s.pos_std[0]) << ' '
      << FormatDouble(s.pos_std[2]);
    if (with_velocity) {
      o << ' ' << FormatDouble(s.vel_std[1]) << ' ' << FormatDouble(s.vel_std[0]) << ' '
        << FormatDouble(s.vel_std[2]);
    }
    o << '\n';
  }
  return w.Commit();
}

// ---- truth.nav ------------------------------------------------------------------

StatusOr<Trajectory> ReadKfGinsTruth(const std::string& path, InputLog* log) {
  TextRows rows("#%", /*also_commas=*/true, log);
  BRIDGENAV_RETURN_IF_ERROR(rows.Open(path));
  Trajectory traj;
  Status st;
  while (rows.Next(&st)) {
    BRIDGENAV_RETURN_IF_ERROR(rows.ExpectColumns(
        {11}, "KF-GINS truth.nav (week sow lat lon h vn ve vd roll pitch yaw)"));
    TrajectoryPoint p;
    NavState<double>& s = p.state;
    double week, sow, lat_deg, lon_deg;
    BRIDGENAV_RETURN_IF_ERROR(rows.Double(0, "week", &week));
    if (week < 0 || week > 9999 || week != std::floor(week)) {
      return DataError(path, rows.line(), "week", "must be an integer in [0, 9999]");
    }
    BRIDGENAV_RETURN_IF_ERROR(rows.Double(1, "sow_s", &sow));
    s.t = GpsSecondsFromWeek(static_cast<int>(week), sow);
    BRIDGENAV_RETURN_IF_ERROR(
        CheckTimeIncreasing(rows.path(), rows.line(), "sow_s", traj.empty(),
                            traj.empty() ? 0 : traj.back().state.t, s.t));
    BRIDGENAV_RETURN_IF_ERROR(rows.Double(2, "lat_deg", &lat_deg));
    BRIDGENAV_RETURN_IF_ERROR(rows.Double(3, "lon_deg", &lon_deg));
    BRIDGENAV_RETURN_IF_ERROR(CheckLatLonDeg(rows.path(), rows.line(), lat_deg, lon_deg));
    BRIDGENAV_RETURN_IF_ERROR(rows.Double(4, "h_m", &s.lla[2]));
    BRIDGENAV_RETURN_IF_ERROR(CheckHeight(path, rows.line(), "h_m", s.lla[2]));
    s.lla[0] = DegToRad(lat_deg);
    s.lla[1] = DegToRad(lon_deg);
    Eigen::Vector3d v_ned, euler_deg;
    BRIDGENAV_RETURN_IF_ERROR(rows.Double(5, "vn_mps", &v_ned[0]));
    BRIDGENAV_RETURN_IF_ERROR(rows.Double(6, "ve_mps", &v_ned[1]));
    BRIDGENAV_RETURN_IF_ERROR(rows.Double(7, "vd_mps", &v_ned[2]));
    BRIDGENAV_RETURN_IF_ERROR(rows.Double(8, "roll_deg", &euler_deg[0]));
    BRIDGENAV_RETURN_IF_ERROR(rows.Double(9, "pitch_deg", &euler_deg[1]));
    BRIDGENAV_RETURN_IF_ERROR(rows.Double(10, "yaw_deg", &euler_deg[2]));
    s.v_n = EnuFromNed() * v_ned;
    const Eigen::Vector3d e = euler_deg * kDegToRad;
    s.q_nb =
        Eigen::Quaterniond(CnbFromCnedFrd(EulerZyxToDcm(e[0], e[1], e[2]))).normalized();
    p.source = SolutionSource::kReference;
    traj.push_back(std::move(p));
  }
  BRIDGENAV_RETURN_IF_ERROR(st);
  if (traj.empty()) return NoRows(rows, path);
  return traj;
}

Status WriteKfGinsTruth(const std::string& path, const Trajectory& trajectory) {
  BRIDGENAV_RETURN_IF_ERROR(CheckTrajectoryForWriting(path, trajectory));
  // truth.nav has no way to say "unknown": refuse points without velocity or
  // attitude (e.g. an RTK-only reference) instead of writing zeros.
  for (size_t k = 0; k < trajectory.size(); ++k) {
    if (!trajectory[k].has_velocity || !trajectory[k].has_attitude) {
      return Status::Error(path + ": point " + std::to_string(k) +
                           " (t = " + FormatDouble(trajectory[k].state.t) +
                           " s) has no velocity or no attitude; truth.nav needs both");
    }
  }
  AtomicFileWriter w;
  BRIDGENAV_RETURN_IF_ERROR(w.Open(path));
  std::ostream& o = w.stream();
  for (const TrajectoryPoint& p : trajectory) {
    const NavState<double>& s = p.state;
    const GpsWeekTime wt = WeekFromGpsSeconds(s.t);
    const Eigen::Vector3d v_ned = EnuFromNed().transpose() * s.v_n;
    // KF-GINS writes yaw in (-180, 180] (atan2 of its DCM-to-Euler).
    const Eigen::Vector3d euler =
        DcmToEulerZyx(CnedFrdFromCnb(s.q_nb.normalized().toRotationMatrix()));
    o << wt.week << ' ' << FormatFixed(wt.seconds_of_week, kSowDecimals) << ' '
      << FormatDouble(RadToDeg(s.lla[0])) << ' ' << FormatDouble(RadToDeg(s.lla[1]))
      << ' ' << FormatDouble(s.lla[2]);
    for (int i = 0; i < 3; ++i) o << ' ' << FormatDouble(v_ned[i]);
    for (int i = 0; i < 3; ++i) o << ' ' << FormatDouble(RadToDeg(euler[i]));
    o << '\n';
  }
  return w.Commit();
}

}  // namespace bridgenav::io
