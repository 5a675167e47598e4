// RTKLIB solution files (.pos, rnx2rtkp/rtkpost/rtknavi output). Supported:
// time as "YYYY/MM/DD hh:mm:ss.sss" or "week sow" in GPST, UTC or JST;
// position as latitude/longitude in degrees or d m s, or ECEF x/y/z; the
// optional velocity block (demo5 "outvel"). The header line naming the
// columns ("%  GPST  latitude(deg) ...") selects the variant.
#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>
#include <vector>

#include "core/geodesy.h"
#include "core/io/readers.h"
#include "core/io/text_util.h"
#include "core/time.h"
#include "core/units.h"

namespace bridgenav::io {
namespace {

enum class TimeSystem { kGpst, kUtc, kJst };
enum class PosFormat { kLlhDeg, kLlhDms, kEcef };

struct PosLayout {
  TimeSystem time_system = TimeSystem::kGpst;
  PosFormat format = PosFormat::kLlhDeg;
};

// Signed square root as RTKLIB writes covariances: sgn(c) sqrt(|c|) -> c.
double CovFromSignedSqrt(double s) { return s < 0 ? -s * s : s * s; }

// RTKLIB solution status -> GnssSample::quality (NMEA GGA numbering):
// 1 fix -> 4, 2 float -> 5, 3 SBAS -> 2, 4 DGPS -> 2, 5 single -> 1,
// 6 PPP -> 2 (a corrected solution), 7 dead reckoning -> 6.
int QualityFromRtklibQ(int q) {
  switch (q) {
    case 1:
      return 4;
    case 2:
      return 5;
    case 3:
      return 2;
    case 4:
      return 2;
    case 5:
      return 1;
    case 6:
      return 2;
    case 7:
      return 6;
    default:
      return 0;
  }
}

// Parses one "d m s" triple of a dms position.
Status ParseDms(const TextRows& rows, int i, const char* name, double* deg) {
  double d, m, s;
  BRIDGENAV_RETURN_IF_ERROR(rows.Double(i, name, &d));
  BRIDGENAV_RETURN_IF_ERROR(rows.Double(i + 1, name, &m));
  BRIDGENAV_RETURN_IF_ERROR(rows.Double(i + 2, name, &s));
  // RTKLIB prints the sign on the degrees ("-105 08 50.814"); "-0 30 00" keeps it too.
  const bool negative = std::signbit(d) || rows.field(i).front() == '-';
  *deg = (std::fabs(d) + m / 60.0 + s / 3600.0) * (negative ? -1.0 : 1.0);
  return Status::Ok();
}

struct PosEpoch {
  double t = 0.0;
  Eigen::Vector3d lla;
  Eigen::Matrix3d cov_enu;  // position covariance, ENU [m^2]
  bool has_velocity = false;
  Eigen::Vector3d v_enu = Eigen::Vector3d::Zero();
  Eigen::Matrix3d vcov_enu = Eigen::Matrix3d::Zero();
  int q = 0, ns = 0;
};

// Reads the whole file into epochs.
StatusOr<std::vector<PosEpoch>> ReadPosEpochs(const std::string& path, InputLog* log) {
  LineReader probe;
  PosLayout layout;
  // First pass over the '%' header: find the column-name line.
  BRIDGENAV_RETURN_IF_ERROR(probe.Open(path));
  std::string line;
  while (probe.Next(&line)) {
    const std::string_view t = Trim(line);
    if (t.empty()) continue;
    if (t.front() != '%') break;
    if (t.find("latitude") != std::string_view::npos ||
        t.find("x-ecef") != std::string_view::npos ||
        t.find("e-baseline") != std::string_view::npos) {
      if (t.find("UTC") != std::string_view::npos) layout.time_system = TimeSystem::kUtc;
      if (t.find("JST") != std::string_view::npos) layout.time_system = TimeSystem::kJst;
      if (t.find("x-ecef") != std::string_view::npos) layout.format = PosFormat::kEcef;
      if (t.find("latitude(d'") != std::string_view::npos)
        layout.format = PosFormat::kLlhDms;
      if (t.find("e-baseline") != std::string_view::npos) {
        return DataError(
            path, probe.line_number(), "",
            "ENU baseline solutions are not supported (output lat/lon/height or "
            "ECEF in RTKLIB)");
      }
    }
  }
  BRIDGENAV_RETURN_IF_ERROR(probe.status());

  TextRows rows("%#", /*also_commas=*/false, log);
  BRIDGENAV_RETURN_IF_ERROR(rows.Open(path));
  const int n_pos = layout.format == PosFormat::kLlhDms ? 7 : 3;  // d m s d m s h
  std::vector<PosEpoch> out;
  Status st;
  while (rows.Next(&st)) {
    // Time: 2 tokens either way ("date time" or "week sow").
    const int base = 2 + n_pos + 2 + 6 + 2;  // time, pos, Q ns, 6 std, age ratio
    BRIDGENAV_RETURN_IF_ERROR(rows.ExpectColumns(
        {base, base + 9},
        std::string("RTKLIB .pos (") +
            (layout.format == PosFormat::kEcef ? "x y z" : "lat lon h") +
            ", Q, ns, 6 std, age, ratio [, velocity, 6 std])"));
    PosEpoch e;
    if (rows.field(0).find('/') != std::string_view::npos ||
        rows.field(0).find('-', 1) != std::string_view::npos) {
      CalendarTime c;
      BRIDGENAV_RETURN_IF_ERROR(
          ParseDateTime(rows.field(0), rows.field(1), path, rows.line(), "time", &c));
      switch (layout.time_system) {
        case TimeSystem::kGpst:
          e.t = GpsSecondsFromCalendar(c);
          break;
        case TimeSystem::kUtc:
          e.t = GpsSecondsFromUtcCalendar(c);
          break;
        case TimeSystem::kJst: {
          // JST = UTC + 9 h.
          const double t_jst_as_utc = GpsSecondsFromCalendar(c) - 9.0 * 3600.0;
          c = CalendarFromGpsSeconds(t_jst_as_utc);
          e.t = GpsSecondsFromUtcCalendar(c);
          break;
        }
      }
    } else {
      double week, sow;
      BRIDGENAV_RETURN_IF_ERROR(rows.Double(0, "week", &week));
      BRIDGENAV_RETURN_IF_ERROR(rows.Double(1, "sow_s", &sow));
      if (week < 0 || week > 9999 || week != std::floor(week) || sow < 0 ||
          sow >= kSecondsPerWeek + 1) {
        return DataError(path, rows.line(), "week", "week/seconds-of-week out of range");
      }
      if (layout.time_system != TimeSystem::kGpst) {
        return DataError(path, rows.line(), "time",
                         "week/seconds-of-week time must be GPST");
      }
      e.t = GpsSecondsFromWeek(static_cast<int>(week), sow);
    }
    BRIDGENAV_RETURN_IF_ERROR(CheckTimeIncreasing(path, rows.line(), "time", out.empty(),
                                                  out.empty() ? 0.0 : out.back().t, e.t));
    int i = 2;
    Eigen::Matrix3d C_ecef_enu;
    if (layout.format == PosFormat::kEcef) {
      Eigen::Vector3d r;
      BRIDGENAV_RETURN_IF_ERROR(rows.Double(i, "x_ecef_m", &r[0]));
      BRIDGENAV_RETURN_IF_ERROR(rows.Double(i + 1, "y_ecef_m", &r[1]));
      BRIDGENAV_RETURN_IF_ERROR(rows.Double(i + 2, "z_ecef_m", &r[2]));
      if (r.norm() < 6.0e6 || r.norm() > 7.0e6) {
        return DataError(path, rows.line(), "x_ecef_m",
                         "ECEF position not near the Earth's surface (|r| = " +
                             FormatDouble(r.norm()) + " m)");
      }
      e.lla = EcefToLla(r);
    } else {
      double lat_deg, lon_deg;
      if (layout.format == PosFormat::kLlhDms) {
        BRIDGENAV_RETURN_IF_ERROR(ParseDms(rows, i, "lat_dms", &lat_deg));
        BRIDGENAV_RETURN_IF_ERROR(ParseDms(rows, i + 3, "lon_dms", &lon_deg));
      } else {
        BRIDGENAV_RETURN_IF_ERROR(rows.Double(i, "lat_deg", &lat_deg));
        BRIDGENAV_RETURN_IF_ERROR(rows.Double(i + 1, "lon_deg", &lon_deg));
      }
      BRIDGENAV_RETURN_IF_ERROR(CheckLatLonDeg(path, rows.line(), lat_deg, lon_deg));
      BRIDGENAV_RETURN_IF_ERROR(rows.Double(i + n_pos - 1, "h_m", &e.lla[2]));
      BRIDGENAV_RETURN_IF_ERROR(CheckHeight(path, rows.line(), "h_m", e.lla[2]));
      e.lla[0] = DegToRad(lat_deg);
      e.lla[1] = DegToRad(lon_deg);
    }
    C_ecef_enu = EcefFromEnuRotation(e.lla);
    i += n_pos;
    double q, ns;
    BRIDGENAV_RETURN_IF_ERROR(rows.Double(i, "Q", &q));
    BRIDGENAV_RETURN_IF_ERROR(rows.Double(i + 1, "ns", &ns));
    if (q != std::floor(q) || q < 0 || q > 7) {
      return DataError(path, rows.line(), "Q", "solution status must be an integer 0..7");
    }
    if (ns != std::floor(ns) || ns < 0 || ns > 1000) {
      return DataError(path, rows.line(), "ns", "must be an integer in [0, 1000]");
    }
    e.q = static_cast<int>(q);
    e.ns = static_cast<int>(ns);
    i += 2;
    // Standard deviations: 3 positive diagonal terms, 3 signed sqrt of covariances.
    // `*all_zero` (when non-null) accepts 0 0 0 standard deviations, which
    // RTKLIB prints when it has no velocity solution.
    auto read_cov = [&](int at, const char* const names[6], Eigen::Matrix3d* cov,
                        bool* all_zero) -> Status {
      double s[6];
      for (int k = 0; k < 6; ++k)
        BRIDGENAV_RETURN_IF_ERROR(rows.Double(at + k, names[k], &s[k]));
      if (all_zero != nullptr) {
        *all_zero = s[0] == 0.0 && s[1] == 0.0 && s[2] == 0.0;
        if (*all_zero) return Status::Ok();
      }
      for (int k = 0; k < 3; ++k)
        BRIDGENAV_RETURN_IF_ERROR(rows.Positive(at + k, names[k], &s[k]));
      // Order of the off-diagonal terms: (1,2), (2,3), (3,1) (RTKLIB outsol).
      (*cov)(0, 0) = s[0] * s[0];
      (*cov)(1, 1) = s[1] * s[1];
      (*cov)(2, 2) = s[2] * s[2];
      (*cov)(0, 1) = (*cov)(1, 0) = CovFromSignedSqrt(s[3]);
      (*cov)(1, 2) = (*cov)(2, 1) = CovFromSignedSqrt(s[4]);
      (*cov)(2, 0) = (*cov)(0, 2) = CovFromSignedSqrt(s[5]);
      // The six numbers must form a covariance: positive semi-definite up to
      // the rounding of the printed values (relative 1e-3). Otherwise the
      // rotated ENU diagonal can be 0 or negative, i.e. a "standard
      // deviation" of 0 (found by fuzz_rtklib_pos: sdxy 8.5 with sdx 1.1, sdy 1.2).
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(*cov);
      const Eigen::Vector3d lambda = eig.eigenvalues();  // increasing
      if (!(lambda[0] >= -1e-3 * lambda[2])) {
        return DataError(path, rows.line(), names[3],
                         std::string("the deviations ") + names[0] + ", " + names[1] +
                             ", " + names[2] + " and covariances " + names[3] + ", " +
                             names[4] + ", " + names[5] +
                             " do not form a covariance matrix (smallest "
                             "eigenvalue " +
                             FormatDouble(lambda[0]) + ")");
      }
      return Status::Ok();
    };
    // Standard deviations from a rotated covariance: each must stay > 0.
    auto check_rotated = [&](const Eigen::Matrix3d& cov_enu, const char* name) -> Status {
      if (!(cov_enu.diagonal().minCoeff() > 0.0)) {
        return DataError(path, rows.line(), name,
                         "covariance has a zero variance in E, N or U (singular)");
      }
      return Status::Ok();
    };
    static const char* const kLlhStd[6] = {"sdn_m",  "sde_m",  "sdu_m",
                                           "sdne_m", "sdeu_m", "sdun_m"};
    static const char* const kXyzStd[6] = {"sdx_m",  "sdy_m",  "sdz_m",
                                           "sdxy_m", "sdyz_m", "sdzx_m"};
    static const char* const kLlhVStd[6] = {"sdvn_mps",  "sdve_mps",  "sdvu_mps",
                                            "sdvne_mps", "sdveu_mps", "sdvun_mps"};
    static const char* const kXyzVStd[6] = {"sdvx_mps",  "sdvy_mps",  "sdvz_mps",
                                            "sdvxy_mps", "sdvyz_mps", "sdvzx_mps"};
    // Permutation from RTKLIB's N,E,U order to E,N,U.
    Eigen::Matrix3d P_enu_neu;
    P_enu_neu << 0, 1, 0, 1, 0, 0, 0, 0, 1;
    const bool ecef = layout.format == PosFormat::kEcef;
    // Rotation from the file's axes (ECEF or N,E,U) into E,N,U.
    const Eigen::Matrix3d C_enu_file =
        ecef ? Eigen::Matrix3d(C_ecef_enu.transpose()) : P_enu_neu;
    Eigen::Matrix3d cov;
    BRIDGENAV_RETURN_IF_ERROR(read_cov(i, ecef ? kXyzStd : kLlhStd, &cov, nullptr));
    e.cov_enu = C_enu_file * cov * C_enu_file.transpose();
    BRIDGENAV_RETURN_IF_ERROR(check_rotated(e.cov_enu, ecef ? "sdx_m" : "sdn_m"));
    i += 6 + 2;  // age, ratio: not used
    if (static_cast<int>(rows.size()) == base + 9) {
      Eigen::Vector3d v;
      BRIDGENAV_RETURN_IF_ERROR(rows.Double(i, ecef ? "vx_mps" : "vn_mps", &v[0]));
      BRIDGENAV_RETURN_IF_ERROR(rows.Double(i + 1, ecef ? "vy_mps" : "ve_mps", &v[1]));
      BRIDGENAV_RETURN_IF_ERROR(rows.Double(i + 2, ecef ? "vz_mps" : "vu_mps", &v[2]));
      // Zero deviations: RTKLIB had no velocity for this epoch.
      bool no_velocity = false;
      BRIDGENAV_RETURN_IF_ERROR(
          read_cov(i + 3, ecef ? kXyzVStd : kLlhVStd, &cov, &no_velocity));
      e.has_velocity = !no_velocity;
      if (e.has_velocity) {
        e.v_enu = C_enu_file * v;
        e.vcov_enu = C_enu_file * cov * C_enu_file.transpose();
        BRIDGENAV_RETURN_IF_ERROR(
            check_rotated(e.vcov_enu, ecef ? "sdvx_mps" : "sdvn_mps"));
      }
    }
    out.push_back(e);
  }
  BRIDGENAV_RETURN_IF_ERROR(st);
  if (out.empty()) return DataError(path, 0, "", "no solution epochs in the file");
  return out;
}

Eigen::Vector3d SqrtDiagonal(const Eigen::Matrix3d& cov) {
  return cov.diagonal().cwiseMax(0.0).cwiseSqrt();
}

}  // namespace

StatusOr<GnssData> ReadRtklibPos(const std::string& path, InputLog* log) {
  BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<PosEpoch> epochs,
                             ReadPosEpochs(path, log));
  GnssData data;
  data.samples.reserve(epochs.size());
  for (const PosEpoch& e : epochs) {
    GnssSample s;
    s.t = e.t;
    s.lla = e.lla;
    s.pos_std = SqrtDiagonal(e.cov_enu);
    s.has_velocity = e.has_velocity;
    s.v_n = e.v_enu;
    if (e.has_velocity) s.vel_std = SqrtDiagonal(e.vcov_enu);
    s.num_satellites = e.ns;
    s.quality = QualityFromRtklibQ(e.q);
    data.samples.push_back(s);
  }
  return data;
}

StatusOr<Trajectory> ReadRtklibPosAsTrajectory(const std::string& path, InputLog* log) {
  BRIDGENAV_ASSIGN_OR_RETURN(const std::vector<PosEpoch> epochs,
                             ReadPosEpochs(path, log));
  Trajectory traj;
  traj.reserve(epochs.size());
  for (const PosEpoch& e : epochs) {
    TrajectoryPoint p;
    p.state.t = e.t;
    p.state.lla = e.lla;
    p.state.v_n = e.v_enu;
    p.pos_std = SqrtDiagonal(e.cov_enu);
    p.has_velocity = e.has_velocity;
    if (e.has_velocity) p.vel_std = SqrtDiagonal(e.vcov_enu);
    p.has_attitude = false;
    p.source = SolutionSource::kReference;
    traj.push_back(std::move(p));
  }
  return traj;
}

}  // namespace bridgenav::io
