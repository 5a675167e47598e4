#include "sim/gnss_model.h"

#include <cmath>
#include <random>
#include <sstream>

#include <glog/logging.h>

#include "core/geodesy.h"
#include "core/io/yaml_util.h"
#include "core/units.h"
#include "sim/gauss_markov.h"
#include "sim/profile_yaml.h"
#include "sim/random.h"

namespace bridgenav::sim {
namespace {

enum GnssStream : uint64_t { kGm = 201, kWhite = 202, kVel = 203, kOutlier = 204 };

}  // namespace

Status GnssErrorProfile::Validate(const std::string& file) const {
  auto bad = [&](const std::string& key, const std::string& what) {
    return DataError(file, 0, key, what);
  };
  if (!(rate_hz > 0.0)) return bad("rate_hz", "must be > 0");
  for (int i = 0; i < 3; ++i) {
    if (!(gm_sigma_m[i] >= 0.0)) return bad("gm_sigma_enu_m", "must be >= 0");
    if (!(gm_tc_s[i] > 0.0)) return bad("gm_correlation_time_s", "must be > 0");
    if (!(white_sigma_m[i] >= 0.0)) return bad("white_sigma_enu_m", "must be >= 0");
    if (!(vel_white_sigma_mps[i] >= 0.0)) return bad("velocity_sigma_enu_mps", "must be >= 0");
    if (!std::isfinite(lever_arm_b_m[i])) return bad("lever_arm_rfu_m", "must be finite");
  }
  if (!(outlier_probability >= 0.0 && outlier_probability <= 1.0)) {
    return bad("outlier_probability", "must be in [0, 1]");
  }
  if (!(outlier_magnitude_m >= 0.0)) return bad("outlier_magnitude_m", "must be >= 0");
  if (!(outlier_duration_s >= 0.0)) return bad("outlier_duration_s", "must be >= 0");
  if (min_satellites_for_fix < 1) return bad("min_satellites_for_fix", "must be >= 1");
  if (!(inflation_4_sats >= 1.0)) return bad("inflation_4_sats", "must be >= 1");
  if (!(inflation_5_sats >= 1.0)) return bad("inflation_5_sats", "must be >= 1");
  if (!(outage_partial_fix_probability >= 0.0 && outage_partial_fix_probability <= 1.0)) {
    return bad("outage_partial_fix_probability", "must be in [0, 1]");
  }
  if (!(outage_partial_fix_block_s >= 1.0 && outage_partial_fix_block_s <= 1e4)) {
    return bad("outage_partial_fix_block_s", "must be in [1, 10000]");
  }
  if (!(outage_partial_fix_dop_factor >= 1.0 && outage_partial_fix_dop_factor <= 100.0)) {
    return bad("outage_partial_fix_dop_factor", "must be in [1, 100]");
  }
  return Status::Ok();
}

double GnssErrorProfile::Inflation(int n) const {
  if (n <= 4) return inflation_4_sats;
  if (n == 5) return inflation_5_sats;
  return 1.0;
}

GnssErrorProfile Ublox7LikeProfile() {
  GnssErrorProfile p;
  p.name = "ublox7_like";
  p.rate_hz = 1.0;
  // u-blox 7 standalone: 2.5 m CEP horizontal (data sheet); split into a
  // time-correlated part (~1.5 m, ~60 s: multipath/ionosphere/ephemeris) and
  // white (~0.7 m) per horizontal axis; vertical about twice (SPEC sec. 2).
  p.gm_sigma_m = Eigen::Vector3d(1.5, 1.5, 3.0);
  p.gm_tc_s = Eigen::Vector3d(60.0, 60.0, 60.0);
  p.white_sigma_m = Eigen::Vector3d(0.7, 0.7, 1.4);
  p.vel_white_sigma_mps = Eigen::Vector3d(0.1, 0.1, 0.2);
  p.outlier_probability = 0.002;
  p.outlier_magnitude_m = 15.0;
  p.outlier_duration_s = 3.0;
  // Antenna on the roof: 0.5 m ahead of and 1.2 m above the IMU.
  p.lever_arm_b_m = Eigen::Vector3d(0.0, 0.5, 1.2);
  p.min_satellites_for_fix = 4;
  p.inflation_4_sats = 3.0;
  p.inflation_5_sats = 2.0;
  return p;
}

GnssErrorProfile ZeroGnssErrorProfile() {
  GnssErrorProfile p;
  p.name = "ideal";
  return p;
}

StatusOr<GnssErrorProfile> LoadGnssErrorProfile(const std::string& path) {
  BRIDGENAV_ASSIGN_OR_RETURN(io::YamlMap m, io::LoadYamlMap(path));
  GnssErrorProfile p = ZeroGnssErrorProfile();
  p.name = "custom";
  BRIDGENAV_RETURN_IF_ERROR(m.GetOptional("name", &p.name));
  BRIDGENAV_RETURN_IF_ERROR(m.GetOptional("rate_hz", &p.rate_hz));
  BRIDGENAV_RETURN_IF_ERROR(GetOptionalVec3(&m, "gm_sigma_enu_m", 1.0, &p.gm_sigma_m));
  BRIDGENAV_RETURN_IF_ERROR(GetOptionalVec3(&m, "gm_correlation_time_s", 1.0, &p.gm_tc_s));
  BRIDGENAV_RETURN_IF_ERROR(GetOptionalVec3(&m, "white_sigma_enu_m", 1.0, &p.white_sigma_m));
  BRIDGENAV_RETURN_IF_ERROR(
      GetOptionalVec3(&m, "velocity_sigma_enu_mps", 1.0, &p.vel_white_sigma_mps));
  BRIDGENAV_RETURN_IF_ERROR(m.GetOptional("outlier_probability", &p.outlier_probability));
  BRIDGENAV_RETURN_IF_ERROR(m.GetOptional("outlier_magnitude_m", &p.outlier_magnitude_m));
  BRIDGENAV_RETURN_IF_ERROR(m.GetOptional("outlier_duration_s", &p.outlier_duration_s));
  BRIDGENAV_RETURN_IF_ERROR(GetOptionalVec3(&m, "lever_arm_rfu_m", 1.0, &p.lever_arm_b_m));
  BRIDGENAV_RETURN_IF_ERROR(m.GetOptional("min_satellites_for_fix", &p.min_satellites_for_fix));
  BRIDGENAV_RETURN_IF_ERROR(m.GetOptional("inflation_4_sats", &p.inflation_4_sats));
  BRIDGENAV_RETURN_IF_ERROR(m.GetOptional("inflation_5_sats", &p.inflation_5_sats));
  BRIDGENAV_RETURN_IF_ERROR(
      m.GetOptional("outage_partial_fix_probability", &p.outage_partial_fix_probability));
  BRIDGENAV_RETURN_IF_ERROR(
      m.GetOptional("outage_partial_fix_block_s", &p.outage_partial_fix_block_s));
  BRIDGENAV_RETURN_IF_ERROR(
      m.GetOptional("outage_partial_fix_dop_factor", &p.outage_partial_fix_dop_factor));
  BRIDGENAV_RETURN_IF_ERROR(m.CheckNoUnknownKeys());
  BRIDGENAV_RETURN_IF_ERROR(p.Validate(path));
  return p;
}

std::string GnssErrorProfileToYaml(const GnssErrorProfile& p) {
  std::ostringstream os;
  os << "# bridgenav GNSS error profile (docs/simulator.md). ENU axes, units in the key "
        "names.\n"
     << "name: " << p.name << "\n"
     << "rate_hz: " << io::FormatSignificant(p.rate_hz, kNumberDigits) << "\n"
     << "gm_sigma_enu_m: " << FormatVec3(p.gm_sigma_m, 1.0) << "\n"
     << "gm_correlation_time_s: " << FormatVec3(p.gm_tc_s, 1.0) << "\n"
     << "white_sigma_enu_m: " << FormatVec3(p.white_sigma_m, 1.0) << "\n"
     << "velocity_sigma_enu_mps: " << FormatVec3(p.vel_white_sigma_mps, 1.0) << "\n"
     << "outlier_probability: "
     << io::FormatSignificant(p.outlier_probability, kNumberDigits) << "\n"
     << "outlier_magnitude_m: "
     << io::FormatSignificant(p.outlier_magnitude_m, kNumberDigits) << "\n"
     << "outlier_duration_s: "
     << io::FormatSignificant(p.outlier_duration_s, kNumberDigits) << "\n"
     << "lever_arm_rfu_m: " << FormatVec3(p.lever_arm_b_m, 1.0) << "\n"
     << "min_satellites_for_fix: " << p.min_satellites_for_fix << "\n"
     << "inflation_4_sats: " << io::FormatSignificant(p.inflation_4_sats, kNumberDigits)
     << "\n"
     << "inflation_5_sats: " << io::FormatSignificant(p.inflation_5_sats, kNumberDigits)
     << "\n";
  // Opt-in keys only when on, so the default profile file stays as it was.
  if (p.outage_partial_fix_probability > 0.0) {
    os << "outage_partial_fix_probability: "
       << io::FormatSignificant(p.outage_partial_fix_probability, kNumberDigits) << "\n"
       << "outage_partial_fix_block_s: "
       << io::FormatSignificant(p.outage_partial_fix_block_s, kNumberDigits) << "\n"
       << "outage_partial_fix_dop_factor: "
       << io::FormatSignificant(p.outage_partial_fix_dop_factor, kNumberDigits) << "\n";
  }
  return os.str();
}

std::vector<double> GnssEpochTimes(const SimulatedTruth& truth, double rate_hz) {
  CHECK_GT(rate_hz, 0.0);
  CHECK(!truth.states.empty());
  const double t0 = truth.states.front().t;
  const double span = truth.states.back().t - t0;
  std::vector<double> t;
  for (int64_t i = 0;; ++i) {
    const double dt = static_cast<double>(i) / rate_hz;
    if (dt > span + 1e-9) break;
    t.push_back(t0 + dt);
  }
  return t;
}

GnssSimulation SimulateGnss(const SimulatedTruth& truth, const GnssErrorProfile& profile,
                            const std::vector<double>& epoch_t,
                            const std::vector<int>& num_satellites, uint64_t seed,
                            const std::vector<bool>* degraded) {
  CHECK(profile.Validate().ok()) << profile.Validate().message();
  CHECK_EQ(epoch_t.size(), num_satellites.size());
  if (degraded != nullptr) CHECK_EQ(degraded->size(), epoch_t.size());
  std::mt19937_64 rng_gm = MakeStream(seed, kGm), rng_white = MakeStream(seed, kWhite),
                  rng_vel = MakeStream(seed, kVel), rng_out = MakeStream(seed, kOutlier);
  Normal normal(0.0, 1.0);
  Uniform uniform(0.0, 1.0);
  std::vector<GaussMarkovProcess> gm;
  for (int i = 0; i < 3; ++i) {
    gm.emplace_back(profile.gm_sigma_m[i], profile.gm_tc_s[i]);
    gm[i].Reset(&rng_gm);
  }
  const Eigen::Vector3d reported_pos_std =
      (profile.gm_sigma_m.array().square() + profile.white_sigma_m.array().square()).sqrt();

  GnssSimulation sim;
  sim.epoch_t = epoch_t;
  sim.num_satellites = num_satellites;
  sim.pos_error_enu.resize(epoch_t.size(), Eigen::Vector3d::Zero());
  double outlier_until = -1e300;
  Eigen::Vector3d outlier = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < epoch_t.size(); ++k) {
    const double t = epoch_t[k];
    if (k > 0) {
      for (int i = 0; i < 3; ++i) gm[i].Step(t - epoch_t[k - 1], &rng_gm);
    }
    // Draw every stream at every epoch so outages do not shift later numbers.
    Eigen::Vector3d white, vel_white;
    for (int i = 0; i < 3; ++i) {
      white[i] = profile.white_sigma_m[i] * normal(rng_white);
      vel_white[i] = profile.vel_white_sigma_mps[i] * normal(rng_vel);
    }
    const double u_start = uniform(rng_out), u_dir = uniform(rng_out);
    if (t >= outlier_until && profile.outlier_probability > 0.0 &&
        u_start < profile.outlier_probability) {
      const double az = 2.0 * kPi * u_dir;
      outlier = profile.outlier_magnitude_m *
                Eigen::Vector3d(std::sin(az), std::cos(az), 0.5);
      outlier_until = t + std::max(profile.outlier_duration_s, 1e-9);
    }
    const bool in_outlier = t < outlier_until;

    const int n = num_satellites[k];
    if (n < profile.min_satellites_for_fix) {
      ++sim.no_fix_epochs;
      continue;
    }
    const bool partial = degraded != nullptr && (*degraded)[k];
    const double s =
        profile.Inflation(n) * (partial ? profile.outage_partial_fix_dop_factor : 1.0);
    if (partial) ++sim.degraded_fix_epochs;
    const Eigen::Vector3d g(gm[0].value(), gm[1].value(), gm[2].value());
    Eigen::Vector3d e_pos = s * (g + white);
    if (in_outlier) {
      e_pos += outlier;
      ++sim.outlier_epochs;
    }
    sim.pos_error_enu[k] = e_pos;

    const NavState<double> x = truth.Interpolate(t);
    const Eigen::Vector3d w_nb_b = truth.InterpolateRate(t);
    const Eigen::Vector3d l_n = x.q_nb * profile.lever_arm_b_m;
    GnssSample out;
    out.t = t;
    out.lla = OffsetLla(OffsetLla(x.lla, l_n), e_pos);
    out.pos_std = s * reported_pos_std;
    out.has_velocity = true;
    out.v_n = x.v_n + x.q_nb * w_nb_b.cross(profile.lever_arm_b_m) + s * vel_white;
    out.vel_std = s * profile.vel_white_sigma_mps;
    out.num_satellites = n;
    out.quality = 1;
    sim.data.samples.push_back(out);
  }
  return sim;
}

}  // namespace bridgenav::sim
