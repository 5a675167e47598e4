#include "sim/imu_error_model.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include <glog/logging.h>

#include "core/io/yaml_util.h"
#include "core/units.h"
#include "sim/gauss_markov.h"
#include "sim/profile_yaml.h"
#include "sim/random.h"

namespace bridgenav::sim {
namespace {

// Random stream identifiers (sim/random.h).
enum ImuStream : uint64_t {
  kGyroTurnOn = 1,
  kAccelTurnOn = 2,
  kGyroWhite = 3,
  kAccelWhite = 4,
  kGyroGm = 5,
  kGyroGm2 = 6,
  kAccelGm = 7,
  kAccelGm2 = 8,
};

// Units of one triad at the YAML edge.
struct TriadUnits {
  std::string rate;        // "dps" / "mg"
  double rate_to_si;       // edge rate unit -> rad/s or m/s^2
  std::string white;       // "dps_per_sqrt_hz" / "ug_per_sqrt_hz"
  double white_to_si;
  std::string lsb;         // "mdps_per_lsb" / "mg_per_lsb"
  double lsb_to_si;
};

TriadUnits GyroUnits() {
  return {"dps", kDegToRad, "dps_per_sqrt_hz", kDegToRad, "mdps_per_lsb", 1e-3 * kDegToRad};
}
TriadUnits AccelUnits() {
  return {"mg", MilliGToMps2(1.0), "ug_per_sqrt_hz", MicroGToMps2(1.0), "mg_per_lsb",
          MilliGToMps2(1.0)};
}

Status ValidateTriad(const TriadErrorParams& p, const std::string& file,
                     const std::string& name, const TriadUnits& u) {
  auto bad = [&](const std::string& key, const std::string& what) {
    return DataError(file, 0, name + "." + key, what);
  };
  if (!(p.white_noise >= 0.0)) return bad("white_noise_" + u.white, "must be >= 0");
  if (!(p.quantization_lsb >= 0.0)) return bad("quantization_" + u.lsb, "must be >= 0");
  if (!(p.turn_on_bias_max >= 0.0)) return bad("turn_on_bias_max_" + u.rate, "must be >= 0");
  for (int i = 0; i < 3; ++i) {
    if (!(p.gm_sigma[i] >= 0.0)) return bad("gm_sigma_" + u.rate, "must be >= 0");
    if (!(p.gm2_sigma[i] >= 0.0)) return bad("gm2_sigma_" + u.rate, "must be >= 0");
    if (!(p.gm_tc_s[i] > 0.0)) return bad("gm_correlation_time_s", "must be > 0");
    if (!(p.gm2_tc_s[i] > 0.0)) return bad("gm2_correlation_time_s", "must be > 0");
    if (!(std::abs(p.scale_factor[i]) < 0.5)) return bad("scale_factor_ppm", "implausible (|s| >= 0.5)");
  }
  for (int i = 0; i < 6; ++i) {
    if (!(std::abs(p.misalignment[i]) < 0.1)) return bad("misalignment_mrad", "implausible (>= 100 mrad)");
  }
  return Status::Ok();
}

Status ReadTriad(io::YamlMap* parent, const std::string& name, const TriadUnits& u,
                 TriadErrorParams* p) {
  if (!parent->Has(name)) {
    double unused;
    return parent->GetOptional(name, &unused);
  }
  BRIDGENAV_ASSIGN_OR_RETURN(io::YamlMap m, parent->Child(name));
  BRIDGENAV_RETURN_IF_ERROR(GetOptionalScaled(&m, "white_noise_" + u.white, u.white_to_si, &p->white_noise));
  BRIDGENAV_RETURN_IF_ERROR(GetOptionalScaled(&m, "quantization_" + u.lsb, u.lsb_to_si, &p->quantization_lsb));
  BRIDGENAV_RETURN_IF_ERROR(GetOptionalScaled(&m, "turn_on_bias_max_" + u.rate, u.rate_to_si, &p->turn_on_bias_max));
  BRIDGENAV_RETURN_IF_ERROR(GetOptionalVec3(&m, "gm_sigma_" + u.rate, u.rate_to_si, &p->gm_sigma));
  BRIDGENAV_RETURN_IF_ERROR(GetOptionalVec3(&m, "gm_correlation_time_s", 1.0, &p->gm_tc_s));
  BRIDGENAV_RETURN_IF_ERROR(GetOptionalVec3(&m, "gm2_sigma_" + u.rate, u.rate_to_si, &p->gm2_sigma));
  BRIDGENAV_RETURN_IF_ERROR(GetOptionalVec3(&m, "gm2_correlation_time_s", 1.0, &p->gm2_tc_s));
  BRIDGENAV_RETURN_IF_ERROR(GetOptionalVec3(&m, "scale_factor_ppm", 1e-6, &p->scale_factor));
  if (m.Has("misalignment_mrad")) {
    std::vector<double> v;
    BRIDGENAV_RETURN_IF_ERROR(m.GetVector("misalignment_mrad", &v, 6));
    for (int i = 0; i < 6; ++i) p->misalignment[i] = v[i] * 1e-3;
  } else {
    double unused;
    BRIDGENAV_RETURN_IF_ERROR(m.GetOptional("misalignment_mrad", &unused));
  }
  return m.CheckNoUnknownKeys();
}

void WriteTriad(std::ostringstream& os, const std::string& name, const TriadErrorParams& p,
                const TriadUnits& u) {
  os << name << ":\n"
     << "  white_noise_" << u.white << ": "
     << io::FormatSignificant(p.white_noise / u.white_to_si, kNumberDigits) << "\n"
     << "  quantization_" << u.lsb << ": "
     << io::FormatSignificant(p.quantization_lsb / u.lsb_to_si, kNumberDigits) << "\n"
     << "  turn_on_bias_max_" << u.rate << ": "
     << io::FormatSignificant(p.turn_on_bias_max / u.rate_to_si, kNumberDigits) << "\n"
     << "  gm_sigma_" << u.rate << ": " << FormatVec3(p.gm_sigma, 1.0 / u.rate_to_si)
     << "\n"
     << "  gm_correlation_time_s: " << FormatVec3(p.gm_tc_s, 1.0) << "\n"
     << "  gm2_sigma_" << u.rate << ": " << FormatVec3(p.gm2_sigma, 1.0 / u.rate_to_si)
     << "\n"
     << "  gm2_correlation_time_s: " << FormatVec3(p.gm2_tc_s, 1.0) << "\n"
     << "  scale_factor_ppm: " << FormatVec3(p.scale_factor, 1e6) << "\n"
     << "  misalignment_mrad: " << FormatList(p.misalignment.data(), 6, 1e3) << "\n";
}

// One triad's error generator over a record.
class TriadCorrupter {
 public:
  TriadCorrupter(const TriadErrorParams& p, TurnOnBiasDistribution dist, uint64_t seed,
                 uint64_t turn_on_stream, uint64_t white_stream, uint64_t gm_stream,
                 uint64_t gm2_stream)
      : p_(p),
        sensitivity_(p.SensitivityMatrix()),
        rng_white_(MakeStream(seed, white_stream)),
        rng_gm_(MakeStream(seed, gm_stream)),
        rng_gm2_(MakeStream(seed, gm2_stream)) {
    std::mt19937_64 rng_on = MakeStream(seed, turn_on_stream);
    for (int i = 0; i < 3; ++i) {
      if (dist == TurnOnBiasDistribution::kUniform) {
        Uniform u(-p.turn_on_bias_max, p.turn_on_bias_max);
        turn_on_[i] = p.turn_on_bias_max > 0.0 ? u(rng_on) : 0.0;
      } else {
        Normal n(0.0, 1.0);
        turn_on_[i] = std::clamp(n(rng_on) * p.turn_on_bias_max / 3.0, -p.turn_on_bias_max,
                                 p.turn_on_bias_max);
      }
      gm_.emplace_back(p.gm_sigma[i], p.gm_tc_s[i]);
      gm2_.emplace_back(p.gm2_sigma[i], p.gm2_tc_s[i]);
      gm_[i].Reset(&rng_gm_);
      gm2_[i].Reset(&rng_gm2_);
    }
  }

  const Eigen::Vector3d& turn_on() const { return turn_on_; }

  // Corrupted increment over dt for the ideal increment `ideal`; the bias
  // values used (constant over the interval) and the white increment are
  // returned through the pointers, then the biases step by dt.
  Eigen::Vector3d Apply(const Eigen::Vector3d& ideal, double dt, QuantizationMode mode,
                        Eigen::Vector3d* b1, Eigen::Vector3d* b2, Eigen::Vector3d* white) {
    const double white_std = p_.white_noise * std::sqrt(dt);  // increment std
    for (int i = 0; i < 3; ++i) {
      (*b1)[i] = gm_[i].value();
      (*b2)[i] = gm2_[i].value();
      (*white)[i] = white_std > 0.0 ? white_std * normal_(rng_white_) : 0.0;
    }
    Eigen::Vector3d y = sensitivity_ * ideal + (turn_on_ + *b1 + *b2) * dt + *white;
    const double lsb = p_.quantization_lsb * dt;
    if (lsb > 0.0 && mode != QuantizationMode::kNone) {
      for (int i = 0; i < 3; ++i) {
        if (mode == QuantizationMode::kRounding) {
          y[i] = std::nearbyint(y[i] / lsb) * lsb;
        } else {
          const double total = y[i] + carry_[i];
          const double out = std::nearbyint(total / lsb) * lsb;
          carry_[i] = total - out;
          y[i] = out;
        }
      }
    }
    for (int i = 0; i < 3; ++i) {
      gm_[i].Step(dt, &rng_gm_);
      gm2_[i].Step(dt, &rng_gm2_);
    }
    return y;
  }

 private:
  const TriadErrorParams& p_;
  Eigen::Matrix3d sensitivity_;
  Eigen::Vector3d turn_on_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d carry_ = Eigen::Vector3d::Zero();
  std::mt19937_64 rng_white_, rng_gm_, rng_gm2_;
  std::vector<GaussMarkovProcess> gm_, gm2_;
  Normal normal_;
};

const char* QuantizationName(QuantizationMode m) {
  switch (m) {
    case QuantizationMode::kNone: return "none";
    case QuantizationMode::kRounding: return "rounding";
    case QuantizationMode::kAccumulated: return "accumulated";
  }
  return "?";
}

}  // namespace

Eigen::Matrix3d TriadErrorParams::SensitivityMatrix() const {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m.diagonal() += scale_factor;
  m(0, 1) = misalignment[0];
  m(0, 2) = misalignment[1];
  m(1, 0) = misalignment[2];
  m(1, 2) = misalignment[3];
  m(2, 0) = misalignment[4];
  m(2, 1) = misalignment[5];
  return m;
}

Status ImuErrorProfile::Validate(const std::string& file) const {
  if (!(sample_rate_hz > 0.0)) return DataError(file, 0, "sample_rate_hz", "must be > 0");
  BRIDGENAV_RETURN_IF_ERROR(ValidateTriad(gyro, file, "gyro", GyroUnits()));
  BRIDGENAV_RETURN_IF_ERROR(ValidateTriad(accel, file, "accel", AccelUnits()));
  BRIDGENAV_RETURN_IF_ERROR(vehicle.Validate(file));
  return odometer.Validate(file);
}

ImuNoiseModel TrueNoiseModel(const ImuErrorProfile& profile) {
  ImuNoiseModel m;
  m.imu_name = profile.name;
  m.rate_hz = profile.sample_rate_hz;
  m.axes = NoiseModelAxes::kSensor;  // errors are generated on the IMU's own axes
  const double dt = 1.0 / profile.sample_rate_hz;
  for (int s = 0; s < 2; ++s) {
    const TriadErrorParams& t = s == 0 ? profile.gyro : profile.accel;
    for (int i = 0; i < 3; ++i) {
      AxisNoiseModel& a = s == 0 ? m.gyro[i] : m.accel[i];
      a.white_noise_density = t.white_noise;
      const double v1 = t.gm_sigma[i] * t.gm_sigma[i];
      const double v2 = t.gm2_sigma[i] * t.gm2_sigma[i];
      if (v1 + v2 > 0.0) {
        a.gm_sigma = std::sqrt(v1 + v2);
        a.gm_beta_per_s = (v1 + v2) / (v1 * t.gm_tc_s[i] + v2 * t.gm2_tc_s[i]);
      }
      if (t.quantization_lsb > 0.0) {
        a.informative.source = "quantization_lsb";
        a.informative.quantization = t.quantization_lsb * dt / std::sqrt(12.0);
      }
      a.method = "truth_moment_matched";
      a.lod = 0;
    }
  }
  return m;
}

ImuNoiseModel TrueNoiseModelTwoComponents(const ImuErrorProfile& profile) {
  ImuNoiseModel m = TrueNoiseModel(profile);
  for (int s = 0; s < 2; ++s) {
    const TriadErrorParams& t = s == 0 ? profile.gyro : profile.accel;
    for (int i = 0; i < 3; ++i) {
      AxisNoiseModel& a = s == 0 ? m.gyro[i] : m.accel[i];
      const double v1 = t.gm_sigma[i] * t.gm_sigma[i];
      const double v2 = t.gm2_sigma[i] * t.gm2_sigma[i];
      if (!(v1 > 0.0 && v2 > 0.0)) continue;  // one component: TrueNoiseModel's
      // The larger variance is the used 1GMP, the other the second_gm.
      const bool first = v1 >= v2;
      a.gm_sigma = first ? t.gm_sigma[i] : t.gm2_sigma[i];
      a.gm_beta_per_s = 1.0 / (first ? t.gm_tc_s[i] : t.gm2_tc_s[i]);
      a.second_gm = AxisNoiseModel::SecondGaussMarkov{
          first ? t.gm2_sigma[i] : t.gm_sigma[i], 1.0 / (first ? t.gm2_tc_s[i] : t.gm_tc_s[i])};
      a.method = "truth_two_components";
    }
  }
  return m;
}

double TurnOnBiasSigma(const ImuErrorProfile& profile, const TriadErrorParams& triad) {
  return profile.turn_on_bias_distribution == TurnOnBiasDistribution::kUniform
             ? triad.turn_on_bias_max / std::sqrt(3.0)
             : triad.turn_on_bias_max / 3.0;
}

ImuErrorProfile MicroIbbLikeProfile() {
  ImuErrorProfile p;
  p.name = "micro_ibb_like";
  p.sample_rate_hz = 200.0;
  p.quantization_mode = QuantizationMode::kAccumulated;
  p.turn_on_bias_distribution = TurnOnBiasDistribution::kUniform;
  // L3GD20 gyro: noise density 0.03 dps/sqrt(Hz), 8.75 mdps/LSB (+-250 dps
  // range), zero-rate level up to 0.5 dps after calibration residue (data
  // sheet values as quoted in SPEC section 2).
  TriadErrorParams& g = p.gyro;
  g.white_noise = DpsPerSqrtHzToRadPerSqrtS(0.03);
  g.quantization_lsb = 8.75e-3 * kDegToRad;
  g.turn_on_bias_max = 0.5 * kDegToRad;
  // 1GMP: correlation times of Table 2 (ACF column) of the paper; sigmas
  // chosen as typical L3GD20 in-run bias instability (~30-45 deg/h).
  g.gm_sigma = Eigen::Vector3d(0.010, 0.012, 0.008) * kDegToRad;
  g.gm_tc_s = Eigen::Vector3d(1700.0, 800.0, 1500.0);
  g.gm2_sigma = Eigen::Vector3d(0.006, 0.006, 0.006) * kDegToRad;
  g.gm2_tc_s = Eigen::Vector3d(20.0, 35.0, 50.0);
  // LSM303DLHC accelerometer: 220 ug/sqrt(Hz), 2 mg/LSB (+-4 g, 12 bit),
  // turn-on offset up to 30 mg.
  TriadErrorParams& a = p.accel;
  a.white_noise = MicroGToMps2(220.0);
  a.quantization_lsb = MilliGToMps2(2.0);
  a.turn_on_bias_max = MilliGToMps2(30.0);
  a.gm_sigma = Eigen::Vector3d(1.0, 1.2, 1.5) * MilliGToMps2(1.0);
  a.gm_tc_s = Eigen::Vector3d(2600.0, 2300.0, 1100.0);
  a.gm2_sigma = Eigen::Vector3d(0.5, 0.5, 0.5) * MilliGToMps2(1.0);
  a.gm2_tc_s = Eigen::Vector3d(15.0, 30.0, 45.0);
  // Vehicle dynamics off (the non-holonomic body), default wheel-speed sensor.
  p.odometer = DefaultOdometerProfile();
  return p;
}

ImuErrorProfile ZeroImuErrorProfile() {
  ImuErrorProfile p;
  p.name = "ideal";
  p.quantization_mode = QuantizationMode::kNone;
  return p;
}

StatusOr<ImuErrorProfile> LoadImuErrorProfile(const std::string& path) {
  BRIDGENAV_ASSIGN_OR_RETURN(io::YamlMap m, io::LoadYamlMap(path));
  ImuErrorProfile p = ZeroImuErrorProfile();
  p.name = "custom";
  BRIDGENAV_RETURN_IF_ERROR(m.GetOptional("name", &p.name));
  BRIDGENAV_RETURN_IF_ERROR(m.GetOptional("sample_rate_hz", &p.sample_rate_hz));
  std::string quant = "accumulated", dist = "uniform";
  BRIDGENAV_RETURN_IF_ERROR(m.GetOptional("quantization_mode", &quant));
  if (quant == "none") {
    p.quantization_mode = QuantizationMode::kNone;
  } else if (quant == "rounding") {
    p.quantization_mode = QuantizationMode::kRounding;
  } else if (quant == "accumulated") {
    p.quantization_mode = QuantizationMode::kAccumulated;
  } else {
    return m.Error("quantization_mode", "expected none, rounding or accumulated");
  }
  BRIDGENAV_RETURN_IF_ERROR(m.GetOptional("turn_on_bias_distribution", &dist));
  if (dist == "uniform") {
    p.turn_on_bias_distribution = TurnOnBiasDistribution::kUniform;
  } else if (dist == "normal") {
    p.turn_on_bias_distribution = TurnOnBiasDistribution::kNormal;
  } else {
    return m.Error("turn_on_bias_distribution", "expected uniform or normal");
  }
  BRIDGENAV_RETURN_IF_ERROR(ReadTriad(&m, "gyro", GyroUnits(), &p.gyro));
  BRIDGENAV_RETURN_IF_ERROR(ReadTriad(&m, "accel", AccelUnits(), &p.accel));
  BRIDGENAV_RETURN_IF_ERROR(ReadVehicleSection(&m, &p.vehicle));
  BRIDGENAV_RETURN_IF_ERROR(ReadOdometerSection(&m, &p.odometer));
  BRIDGENAV_RETURN_IF_ERROR(m.CheckNoUnknownKeys());
  BRIDGENAV_RETURN_IF_ERROR(p.Validate(path));
  return p;
}

std::string ImuErrorProfileToYaml(const ImuErrorProfile& p) {
  std::ostringstream os;
  os << "# bridgenav IMU error profile (docs/simulator.md). Units in the key names.\n"
     << "name: " << p.name << "\n"
     << "sample_rate_hz: " << io::FormatSignificant(p.sample_rate_hz, kNumberDigits)
     << "\n"
     << "quantization_mode: " << QuantizationName(p.quantization_mode) << "\n"
     << "turn_on_bias_distribution: "
     << (p.turn_on_bias_distribution == TurnOnBiasDistribution::kUniform ? "uniform"
                                                                         : "normal")
     << "\n";
  WriteTriad(os, "gyro", p.gyro, GyroUnits());
  WriteTriad(os, "accel", p.accel, AccelUnits());
  os << VehicleSectionToYaml(p.vehicle) << OdometerSectionToYaml(p.odometer);
  return os.str();
}

ImuErrorModel::ImuErrorModel(ImuErrorProfile profile) : profile_(std::move(profile)) {
  const Status s = profile_.Validate();
  CHECK(s.ok()) << s.message();
}

std::vector<ImuSample> ImuErrorModel::Corrupt(const std::vector<ImuSample>& ideal, uint64_t seed,
                                              ImuErrorComponents* components) const {
  TriadCorrupter gyro(profile_.gyro, profile_.turn_on_bias_distribution, seed, kGyroTurnOn,
                      kGyroWhite, kGyroGm, kGyroGm2);
  TriadCorrupter accel(profile_.accel, profile_.turn_on_bias_distribution, seed, kAccelTurnOn,
                       kAccelWhite, kAccelGm, kAccelGm2);
  if (components != nullptr) {
    *components = ImuErrorComponents();
    components->gyro_turn_on = gyro.turn_on();
    components->accel_turn_on = accel.turn_on();
    for (auto* v : {&components->gyro_gm, &components->gyro_gm2, &components->accel_gm,
                    &components->accel_gm2, &components->gyro_white_dtheta,
                    &components->accel_white_dvel}) {
      v->reserve(ideal.size());
    }
  }
  std::vector<ImuSample> out(ideal.size());
  Eigen::Vector3d gb1, gb2, gw, ab1, ab2, aw;
  for (size_t k = 0; k < ideal.size(); ++k) {
    const ImuSample& in = ideal[k];
    CHECK_GT(in.dt, 0.0) << "IMU sample " << k << " has dt <= 0";
    ImuSample& o = out[k];
    o.t = in.t;
    o.dt = in.dt;
    o.dtheta = gyro.Apply(in.dtheta, in.dt, profile_.quantization_mode, &gb1, &gb2, &gw);
    o.dvel = accel.Apply(in.dvel, in.dt, profile_.quantization_mode, &ab1, &ab2, &aw);
    if (components != nullptr) {
      components->gyro_gm.push_back(gb1);
      components->gyro_gm2.push_back(gb2);
      components->gyro_white_dtheta.push_back(gw);
      components->accel_gm.push_back(ab1);
      components->accel_gm2.push_back(ab2);
      components->accel_white_dvel.push_back(aw);
    }
  }
  return out;
}

}  // namespace bridgenav::sim
