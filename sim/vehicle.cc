#include "sim/vehicle.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include <glog/logging.h>

#include "core/units.h"
#include "sim/motion_profile.h"
#include "sim/profile_yaml.h"
#include "sim/random.h"
#include "sim/truth.h"

namespace bridgenav::sim {
namespace {

// Random stream identifiers (sim/random.h; IMU 1-8, satellites 101, GNSS 201-205).
constexpr uint64_t kVibrationStream = 401;
constexpr uint64_t kOdometerStream = 301;

}  // namespace

Status VehicleDynamics::Validate(const std::string& file) const {
  auto bad = [&](const std::string& key, const std::string& what) {
    return DataError(file, 0, "vehicle." + key, what);
  };
  // Plausibility bounds: a car's sideslip stays within a few degrees at
  // 4 m/s^2 (0.3 deg per m/s^2 -> 1.2 deg), its pitch gradient ~1-2 deg/g.
  if (!(std::abs(sideslip_rad_per_mps2) <= 2.0 * kDegToRad)) {
    return bad("sideslip_deg_per_mps2", "implausible (|k| > 2 deg per m/s^2)");
  }
  if (!(std::abs(pitch_rad_per_mps2) <= 2.0 * kDegToRad)) {
    return bad("pitch_deg_per_mps2", "implausible (|k| > 2 deg per m/s^2)");
  }
  if (!(vibration_roll_rad >= 0.0 && vibration_roll_rad <= 1.0 * kDegToRad)) {
    return bad("vibration_roll_deg", "must be in [0, 1]");
  }
  if (!(vibration_pitch_rad >= 0.0 && vibration_pitch_rad <= 1.0 * kDegToRad)) {
    return bad("vibration_pitch_deg", "must be in [0, 1]");
  }
  if (!(vibration_vertical_mps2 >= 0.0 && vibration_vertical_mps2 <= 10.0)) {
    return bad("vibration_vertical_mps2", "must be in [0, 10]");
  }
  if (!(vibration_min_hz > 0.0 && vibration_max_hz >= vibration_min_hz &&
        vibration_max_hz <= 1000.0)) {
    return bad("vibration_frequency_hz", "must be [min, max] with 0 < min <= max <= 1000");
  }
  if (!(vibration_full_speed_mps > 0.0 && std::isfinite(vibration_full_speed_mps))) {
    return bad("vibration_full_speed_mps", "must be > 0");
  }
  return Status::Ok();
}

Vibration::Vibration(const VehicleDynamics& d, uint64_t seed)
    : full_speed_(d.vibration_full_speed_mps) {
  std::mt19937_64 rng = MakeStream(seed, kVibrationStream);
  Uniform freq(d.vibration_min_hz, d.vibration_max_hz);
  Uniform phase(0.0, 2.0 * kPi);
  const double amp[3] = {d.vibration_roll_rad, d.vibration_pitch_rad,
                         d.vibration_vertical_mps2};
  for (int c = 0; c < 3; ++c) {
    channels_[c].amplitude = amp[c] / std::sqrt(static_cast<double>(kComponents));
    for (int i = 0; i < kComponents; ++i) {
      channels_[c].omega[i] = 2.0 * kPi * freq(rng);
      channels_[c].phase[i] = phase(rng);
    }
  }
}

Eigen::Vector3d Vibration::Evaluate(double t_s, double speed_mps) const {
  const double g = SmoothStep(std::min(std::abs(speed_mps) / full_speed_, 1.0));
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  if (g == 0.0) return out;
  for (int c = 0; c < 3; ++c) {
    const Channel& ch = channels_[c];
    for (int i = 0; i < kComponents; ++i) {
      const double x = ch.omega[i] * t_s + ch.phase[i];
      // Angles: a sin(x). Vertical: the velocity (a / omega) sin(x), whose
      // derivative a cos(x) has the configured acceleration amplitude.
      out[c] += c < 2 ? ch.amplitude * std::sin(x) : ch.amplitude / ch.omega[i] * std::sin(x);
    }
  }
  return g * out;
}

Status OdometerProfile::Validate(const std::string& file) const {
  auto bad = [&](const std::string& key, const std::string& what) {
    return DataError(file, 0, "odometer." + key, what);
  };
  if (!(rate_hz >= 0.0 && rate_hz <= 1000.0)) return bad("rate_hz", "must be in [0, 1000]");
  if (!(distance_per_tick_m >= 0.0 && distance_per_tick_m <= 10.0)) {
    return bad("distance_per_tick_m", "must be in [0, 10]");
  }
  if (!(std::abs(scale_factor) < 0.2)) {
    return bad("scale_factor_percent", "implausible (|s| >= 20 %)");
  }
  if (!(white_noise_mps >= 0.0 && white_noise_mps <= 10.0)) {
    return bad("white_noise_mps", "must be in [0, 10]");
  }
  if (!lever_arm_b_m.allFinite() || lever_arm_b_m.norm() > 20.0) {
    return bad("lever_arm_rfu_m", "must be finite, within 20 m");
  }
  return Status::Ok();
}

double OdometerProfile::ReportedStd() const {
  const double dt = 1.0 / rate_hz;
  const double q = distance_per_tick_m / dt;
  return std::sqrt(white_noise_mps * white_noise_mps + q * q / 6.0);
}

OdometerProfile DefaultOdometerProfile() {
  OdometerProfile p;
  p.rate_hz = 10.0;
  // ~100 ticks per revolution of a 2 m wheel (ABS tone ring with edge
  // counting); tyre radius error of a few tenths of a percent (pressure,
  // wear, load); white noise of the speed 2 cm/s.
  p.distance_per_tick_m = 0.02;
  p.scale_factor = 0.003;
  p.white_noise_mps = 0.02;
  return p;
}

Status ReadVehicleSection(io::YamlMap* parent, VehicleDynamics* d) {
  if (!parent->Has("vehicle")) {
    double unused;
    return parent->GetOptional("vehicle", &unused);
  }
  BRIDGENAV_ASSIGN_OR_RETURN(io::YamlMap m, parent->Child("vehicle"));
  BRIDGENAV_RETURN_IF_ERROR(
      GetOptionalScaled(&m, "sideslip_deg_per_mps2", kDegToRad, &d->sideslip_rad_per_mps2));
  BRIDGENAV_RETURN_IF_ERROR(
      GetOptionalScaled(&m, "pitch_deg_per_mps2", kDegToRad, &d->pitch_rad_per_mps2));
  BRIDGENAV_RETURN_IF_ERROR(
      GetOptionalScaled(&m, "vibration_roll_deg", kDegToRad, &d->vibration_roll_rad));
  BRIDGENAV_RETURN_IF_ERROR(
      GetOptionalScaled(&m, "vibration_pitch_deg", kDegToRad, &d->vibration_pitch_rad));
  BRIDGENAV_RETURN_IF_ERROR(
      GetOptionalScaled(&m, "vibration_vertical_mps2", 1.0, &d->vibration_vertical_mps2));
  if (m.Has("vibration_frequency_hz")) {
    std::vector<double> f;
    BRIDGENAV_RETURN_IF_ERROR(m.GetVector("vibration_frequency_hz", &f, 2));
    d->vibration_min_hz = f[0];
    d->vibration_max_hz = f[1];
  } else {
    double unused;
    BRIDGENAV_RETURN_IF_ERROR(m.GetOptional("vibration_frequency_hz", &unused));
  }
  BRIDGENAV_RETURN_IF_ERROR(
      GetOptionalScaled(&m, "vibration_full_speed_mps", 1.0, &d->vibration_full_speed_mps));
  return m.CheckNoUnknownKeys();
}

Status ReadOdometerSection(io::YamlMap* parent, OdometerProfile* p) {
  if (!parent->Has("odometer")) {
    double unused;
    return parent->GetOptional("odometer", &unused);
  }
  BRIDGENAV_ASSIGN_OR_RETURN(io::YamlMap m, parent->Child("odometer"));
  BRIDGENAV_RETURN_IF_ERROR(m.Get("rate_hz", &p->rate_hz));
  BRIDGENAV_RETURN_IF_ERROR(
      GetOptionalScaled(&m, "distance_per_tick_m", 1.0, &p->distance_per_tick_m));
  BRIDGENAV_RETURN_IF_ERROR(GetOptionalScaled(&m, "scale_factor_percent", 0.01, &p->scale_factor));
  BRIDGENAV_RETURN_IF_ERROR(GetOptionalScaled(&m, "white_noise_mps", 1.0, &p->white_noise_mps));
  BRIDGENAV_RETURN_IF_ERROR(GetOptionalVec3(&m, "lever_arm_rfu_m", 1.0, &p->lever_arm_b_m));
  return m.CheckNoUnknownKeys();
}

std::string VehicleSectionToYaml(const VehicleDynamics& d) {
  std::ostringstream os;
  const double f[2] = {d.vibration_min_hz, d.vibration_max_hz};
  os << "vehicle:\n"
     << "  sideslip_deg_per_mps2: "
     << io::FormatSignificant(d.sideslip_rad_per_mps2 * kRadToDeg, kNumberDigits) << "\n"
     << "  pitch_deg_per_mps2: "
     << io::FormatSignificant(d.pitch_rad_per_mps2 * kRadToDeg, kNumberDigits) << "\n"
     << "  vibration_roll_deg: "
     << io::FormatSignificant(d.vibration_roll_rad * kRadToDeg, kNumberDigits) << "\n"
     << "  vibration_pitch_deg: "
     << io::FormatSignificant(d.vibration_pitch_rad * kRadToDeg, kNumberDigits) << "\n"
     << "  vibration_vertical_mps2: "
     << io::FormatSignificant(d.vibration_vertical_mps2, kNumberDigits) << "\n"
     << "  vibration_frequency_hz: " << FormatList(f, 2, 1.0) << "\n"
     << "  vibration_full_speed_mps: "
     << io::FormatSignificant(d.vibration_full_speed_mps, kNumberDigits) << "\n";
  return os.str();
}

std::string OdometerSectionToYaml(const OdometerProfile& p) {
  if (!p.enabled()) return "";  // no section: no odometer
  std::ostringstream os;
  os << "odometer:\n"
     << "  rate_hz: " << io::FormatSignificant(p.rate_hz, kNumberDigits) << "\n"
     << "  distance_per_tick_m: " << io::FormatSignificant(p.distance_per_tick_m, kNumberDigits)
     << "\n"
     << "  scale_factor_percent: " << io::FormatSignificant(p.scale_factor * 100.0, kNumberDigits)
     << "\n"
     << "  white_noise_mps: " << io::FormatSignificant(p.white_noise_mps, kNumberDigits) << "\n"
     << "  lever_arm_rfu_m: " << FormatVec3(p.lever_arm_b_m, 1.0) << "\n";
  return os.str();
}

std::vector<OdometerSample> SimulateOdometer(const SimulatedTruth& truth,
                                             const OdometerProfile& profile, uint64_t seed,
                                             std::vector<double>* true_forward_mps) {
  CHECK(profile.enabled());
  CHECK(profile.Validate("odometer").ok());
  const size_t n = truth.states.size();
  CHECK_GE(n, 2u);
  // Forward speed at the wheel at every truth state, trapezoid distance.
  std::vector<double> distance(n, 0.0);
  double prev_v = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const NavState<double>& x = truth.states[k];
    const Eigen::Vector3d v_b =
        x.q_nb.conjugate() * x.v_n + truth.w_nb_b[k].cross(profile.lever_arm_b_m);
    const double v = v_b.y();
    if (k > 0) distance[k] = distance[k - 1] + 0.5 * (prev_v + v) / truth.imu_rate_hz;
    prev_v = v;
  }
  // Relative times: state k is at k / imu_rate after t0.
  const double t0 = truth.states.front().t;
  const double span = static_cast<double>(n - 1) / truth.imu_rate_hz;
  auto distance_at = [&](double rel) {
    const double x = rel * truth.imu_rate_hz;
    const size_t k = std::min(static_cast<size_t>(std::max(std::floor(x), 0.0)), n - 2);
    const double a = std::clamp(x - static_cast<double>(k), 0.0, 1.0);
    return distance[k] + a * (distance[k + 1] - distance[k]);
  };
  const double d = profile.distance_per_tick_m;
  auto ticks = [&](double dist) {  // measured distance, quantised to whole ticks
    const double measured = (1.0 + profile.scale_factor) * dist;
    return d > 0.0 ? std::floor(measured / d) * d : measured;
  };
  std::mt19937_64 rng = MakeStream(seed, kOdometerStream);
  Normal normal(0.0, 1.0);
  std::vector<OdometerSample> out;
  if (true_forward_mps != nullptr) true_forward_mps->clear();
  const double std_mps = profile.ReportedStd();
  // Interval lengths from times relative to t0 (absolute GPS times near
  // 1.2e9 s resolve only 0.24 us, 2.4e-6 of a 0.1 s interval).
  double prev_rel = 0.0, prev_dist = 0.0, prev_ticks = ticks(0.0);
  for (int64_t i = 1;; ++i) {
    const double rel = static_cast<double>(i) / profile.rate_hz;
    if (rel > span + 1e-9) break;
    const double t = t0 + rel;
    const double dist = distance_at(rel), m = ticks(dist);
    const double dt = rel - prev_rel;
    const double noise = normal(rng);  // drawn every interval: no shift after stops
    // A wheel that does not turn reads exactly zero (standstill).
    const bool turning = std::abs(dist - prev_dist) > 1e-9;
    OdometerSample s;
    s.t = t;
    s.speed_mps = (m - prev_ticks) / dt + (turning ? profile.white_noise_mps * noise : 0.0);
    s.std_mps = std_mps > 0.0 ? std_mps : kNaN;
    out.push_back(s);
    if (true_forward_mps != nullptr) true_forward_mps->push_back((dist - prev_dist) / dt);
    prev_rel = rel;
    prev_dist = dist;
    prev_ticks = m;
  }
  return out;
}

}  // namespace bridgenav::sim
