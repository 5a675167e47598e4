#include "core/noise_model.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <glog/logging.h>
#include <yaml-cpp/yaml.h>

#include "core/io/atomic_file.h"
#include "core/io/yaml_util.h"

namespace bridgenav {
namespace {

constexpr char kFormat[] = "bridgenav_noise_model";
constexpr int kVersion = 2;
constexpr int kOldestVersion = 1;
constexpr const char* kAxisNames[3] = {"x", "y", "z"};
constexpr char kUsedSection[] = "used_by_filters";
constexpr char kInformativeSection[] = "informative";
constexpr char kUncertaintySection[] = "uncertainty";
constexpr char kSecondGmSection[] = "second_gm";

// Per-sensor YAML key names (SI with unit suffixes).
struct SensorKeys {
  const char* white;
  const char* gm_sigma;
  const char* bias_instability;
  const char* random_walk;
  const char* quantization;
};
constexpr SensorKeys kGyroKeys = {"white_noise_rad_per_s_per_sqrt_hz", "gm_sigma_rad_per_s",
                                  "bias_instability_rad_per_s",
                                  "rate_random_walk_rad_per_s_per_sqrt_s", "quantization_rad"};
constexpr SensorKeys kAccelKeys = {"white_noise_mps2_per_sqrt_hz", "gm_sigma_mps2",
                                   "bias_instability_mps2", "random_walk_mps2_per_sqrt_s",
                                   "quantization_mps"};
constexpr char kBetaKey[] = "gm_beta_per_s";

std::string AxisContext(const std::string& sensor, int axis) {
  return sensor + "." + kAxisNames[axis];
}

bool ParseAxes(const std::string& name, NoiseModelAxes* axes) {
  for (NoiseModelAxes a : {NoiseModelAxes::kSensor, NoiseModelAxes::kBodyRfu}) {
    if (name == NoiseModelAxesName(a)) {
      *axes = a;
      return true;
    }
  }
  return false;
}

// Returns the problem with one axis ("" if none) and the key it concerns
// (with its section in a version-2 file).
std::string CheckAxis(const AxisNoiseModel& a, const SensorKeys& keys, std::string* key) {
  auto bad = [&](const std::string& k, const std::string& what) {
    *key = k;
    return what;
  };
  const std::string used = std::string(kUsedSection) + ".";
  if (!(a.white_noise_density >= 0.0) || !std::isfinite(a.white_noise_density)) {
    return bad(used + keys.white, "must be finite and >= 0");
  }
  if (!(a.gm_sigma >= 0.0) || !std::isfinite(a.gm_sigma)) {
    return bad(used + keys.gm_sigma, "must be finite and >= 0");
  }
  if (!(a.gm_beta_per_s >= 0.0) || !std::isfinite(a.gm_beta_per_s)) {
    return bad(used + kBetaKey, "must be finite and >= 0");
  }
  if ((a.gm_sigma > 0.0) != (a.gm_beta_per_s > 0.0)) {
    return bad(used + kBetaKey,
               "1GMP sigma and beta must be both zero (no 1GMP) or both positive");
  }
  const InformativeNoiseTerms& info = a.informative;
  const std::pair<const std::optional<double>*, const char*> optional_terms[] = {
      {&info.bias_instability, keys.bias_instability},
      {&info.random_walk, keys.random_walk},
      {&info.quantization, keys.quantization}};
  for (const auto& [value, k] : optional_terms) {
    if (value->has_value() && (!(**value >= 0.0) || !std::isfinite(**value))) {
      return bad(std::string(kInformativeSection) + "." + k, "must be finite and >= 0");
    }
  }
  if (a.uncertainty) {
    const AxisNoiseUncertainty& u = *a.uncertainty;
    const std::string sec = std::string(kUncertaintySection) + ".";
    const std::pair<const NoiseTermUncertainty*, std::string> terms[] = {
        {&u.gm_beta_per_s, kBetaKey}, {&u.gm_sigma, keys.gm_sigma},
        {&u.white_noise_density, keys.white}};
    for (const auto& [t, k] : terms) {
      if (!(t->se >= 0.0) || !std::isfinite(t->se)) {
        return bad(sec + k + "_se", "must be finite and >= 0");
      }
      if (!(t->lo95 >= 0.0) || !(t->hi95 >= t->lo95) || !std::isfinite(t->hi95)) {
        return bad(sec + k + "_ci95", "must be [lo, hi] with 0 <= lo <= hi, finite");
      }
    }
    const std::pair<double, const char*> scalars[] = {
        {u.gm_log_beta_sd, "gm_log_beta_sd"},
        {u.record_correlation_times, "record_correlation_times"},
        {u.gm_beta_crb_rel, "gm_beta_crb_rel"},
        {u.gm_log_psd_sd, "gm_log_psd_sd"}};
    for (const auto& [v, k] : scalars) {
      if (!(v >= 0.0) || !std::isfinite(v)) return bad(sec + k, "must be finite and >= 0");
    }
    if (!(std::abs(u.gm_log_beta_log_sigma_corr) <= 1.0)) {
      return bad(sec + "gm_log_beta_log_sigma_corr", "must be in [-1, 1]");
    }
  }
  if (a.second_gm) {
    const std::string sec = std::string(kSecondGmSection) + ".";
    if (!(a.second_gm->gm_sigma > 0.0) || !std::isfinite(a.second_gm->gm_sigma)) {
      return bad(sec + keys.gm_sigma, "must be finite and > 0");
    }
    if (!(a.second_gm->gm_beta_per_s > 0.0) || !std::isfinite(a.second_gm->gm_beta_per_s)) {
      return bad(sec + kBetaKey, "must be finite and > 0");
    }
  }
  if (a.lod < 0) return bad("lod", "must be >= 0");
  return "";
}

void EmitUncertainty(YAML::Emitter& out, const AxisNoiseUncertainty& u, const SensorKeys& keys) {
  out << YAML::Key << kUncertaintySection << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "source" << YAML::Value << YAML::DoubleQuoted << u.source;
  const std::pair<const NoiseTermUncertainty*, std::string> terms[] = {
      {&u.gm_beta_per_s, kBetaKey}, {&u.gm_sigma, keys.gm_sigma},
      {&u.white_noise_density, keys.white}};
  for (const auto& [t, k] : terms) {
    if (!t->known()) continue;
    out << YAML::Key << k + "_se" << YAML::Value << t->se;
    out << YAML::Key << k + "_ci95" << YAML::Value << YAML::Flow << YAML::BeginSeq << t->lo95
        << t->hi95 << YAML::EndSeq;
  }
  if (u.gm_log_beta_sd > 0.0) {
    out << YAML::Key << "gm_log_beta_sd" << YAML::Value << u.gm_log_beta_sd;
  }
  if (u.record_correlation_times > 0.0) {
    out << YAML::Key << "record_correlation_times" << YAML::Value << u.record_correlation_times;
  }
  if (u.gm_beta_crb_rel > 0.0) {
    out << YAML::Key << "gm_beta_crb_rel" << YAML::Value << u.gm_beta_crb_rel;
  }
  if (u.gm_log_psd_sd > 0.0) {
    out << YAML::Key << "gm_log_psd_sd" << YAML::Value << u.gm_log_psd_sd;
    out << YAML::Key << "gm_log_beta_log_sigma_corr" << YAML::Value
        << u.gm_log_beta_log_sigma_corr;
  }
  out << YAML::EndMap;
}

Status ReadUncertainty(io::YamlMap& map, const SensorKeys& keys, AxisNoiseUncertainty* u) {
  BRIDGENAV_RETURN_IF_ERROR(map.Get("source", &u->source));
  const std::pair<NoiseTermUncertainty*, std::string> terms[] = {
      {&u->gm_beta_per_s, kBetaKey}, {&u->gm_sigma, keys.gm_sigma},
      {&u->white_noise_density, keys.white}};
  for (const auto& [t, k] : terms) {
    const std::string se = k + "_se", ci = k + "_ci95";
    if (map.Has(se) != map.Has(ci)) {
      return map.Error(map.Has(se) ? se : ci, "give both " + se + " and " + ci + " or neither");
    }
    if (!map.Has(se)) continue;
    BRIDGENAV_RETURN_IF_ERROR(map.Get(se, &t->se));
    std::vector<double> v;
    BRIDGENAV_RETURN_IF_ERROR(map.GetVector(ci, &v, 2));
    t->lo95 = v[0];
    t->hi95 = v[1];
  }
  BRIDGENAV_RETURN_IF_ERROR(map.GetOptional("gm_log_beta_sd", &u->gm_log_beta_sd));
  BRIDGENAV_RETURN_IF_ERROR(
      map.GetOptional("record_correlation_times", &u->record_correlation_times));
  BRIDGENAV_RETURN_IF_ERROR(map.GetOptional("gm_beta_crb_rel", &u->gm_beta_crb_rel));
  if (map.Has("gm_log_beta_log_sigma_corr") && !map.Has("gm_log_psd_sd")) {
    return map.Error("gm_log_beta_log_sigma_corr", "given without gm_log_psd_sd");
  }
  BRIDGENAV_RETURN_IF_ERROR(map.GetOptional("gm_log_psd_sd", &u->gm_log_psd_sd));
  BRIDGENAV_RETURN_IF_ERROR(
      map.GetOptional("gm_log_beta_log_sigma_corr", &u->gm_log_beta_log_sigma_corr));
  return map.CheckNoUnknownKeys();
}

void EmitAxis(YAML::Emitter& out, const AxisNoiseModel& a, const SensorKeys& keys) {
  out << YAML::BeginMap;
  out << YAML::Key << kUsedSection << YAML::Value << YAML::BeginMap;
  out << YAML::Key << keys.white << YAML::Value << a.white_noise_density;
  out << YAML::Key << keys.gm_sigma << YAML::Value << a.gm_sigma;
  out << YAML::Key << kBetaKey << YAML::Value << a.gm_beta_per_s;
  out << YAML::EndMap;
  out << YAML::Key << "method" << YAML::Value << YAML::DoubleQuoted << a.method;
  out << YAML::Key << "lod" << YAML::Value << a.lod;
  const InformativeNoiseTerms& info = a.informative;
  if (!info.empty()) {
    out << YAML::Key << kInformativeSection << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "source" << YAML::Value << YAML::DoubleQuoted << info.source;
    if (info.bias_instability) {
      out << YAML::Key << keys.bias_instability << YAML::Value << *info.bias_instability;
    }
    if (info.random_walk) out << YAML::Key << keys.random_walk << YAML::Value << *info.random_walk;
    if (info.quantization) {
      out << YAML::Key << keys.quantization << YAML::Value << *info.quantization;
    }
    out << YAML::EndMap;
  }
  if (a.uncertainty) EmitUncertainty(out, *a.uncertainty, keys);
  if (a.second_gm) {
    out << YAML::Key << kSecondGmSection << YAML::Value << YAML::BeginMap;
    out << YAML::Key << keys.gm_sigma << YAML::Value << a.second_gm->gm_sigma;
    out << YAML::Key << kBetaKey << YAML::Value << a.second_gm->gm_beta_per_s;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
}

// Absent (or `key: ~`) leaves *out empty.
Status ReadOptional(io::YamlMap& map, const char* key, std::optional<double>* out) {
  const bool present = map.Has(key);
  double v = 0.0;
  BRIDGENAV_RETURN_IF_ERROR(map.GetOptional(key, &v));
  if (present) *out = v;
  return Status::Ok();
}

Status ReadAllanTerms(io::YamlMap& map, const SensorKeys& keys, InformativeNoiseTerms* info) {
  BRIDGENAV_RETURN_IF_ERROR(ReadOptional(map, keys.bias_instability, &info->bias_instability));
  BRIDGENAV_RETURN_IF_ERROR(ReadOptional(map, keys.random_walk, &info->random_walk));
  return ReadOptional(map, keys.quantization, &info->quantization);
}

Status ReadUsedTerms(io::YamlMap& map, const SensorKeys& keys, AxisNoiseModel* a) {
  BRIDGENAV_RETURN_IF_ERROR(map.Get(keys.white, &a->white_noise_density));
  BRIDGENAV_RETURN_IF_ERROR(map.Get(keys.gm_sigma, &a->gm_sigma));
  return map.Get(kBetaKey, &a->gm_beta_per_s);
}

// One axis of a version-2 file.
Status ReadAxis(io::YamlMap& map, const SensorKeys& keys, AxisNoiseModel* a) {
  for (const char* k : {keys.white, keys.gm_sigma, kBetaKey}) {
    if (map.Has(k)) {
      return map.Error(k, std::string("version 2 keeps this term in the axis's '") +
                              kUsedSection + "' section");
    }
  }
  for (const char* k : {keys.bias_instability, keys.random_walk, keys.quantization}) {
    if (map.Has(k)) {
      return map.Error(k, std::string("version 2 keeps this term in the axis's '") +
                              kInformativeSection + "' section (never used by the filters)");
    }
  }
  BRIDGENAV_ASSIGN_OR_RETURN(io::YamlMap used, map.Child(kUsedSection));
  BRIDGENAV_RETURN_IF_ERROR(ReadUsedTerms(used, keys, a));
  BRIDGENAV_RETURN_IF_ERROR(used.CheckNoUnknownKeys());
  BRIDGENAV_RETURN_IF_ERROR(map.Get("method", &a->method));
  BRIDGENAV_RETURN_IF_ERROR(map.Get("lod", &a->lod));
  std::optional<io::YamlMap> info;
  if (map.Has(kInformativeSection)) {
    BRIDGENAV_ASSIGN_OR_RETURN(info, map.Child(kInformativeSection));
    BRIDGENAV_RETURN_IF_ERROR(info->GetOptional("source", &a->informative.source));
    BRIDGENAV_RETURN_IF_ERROR(ReadAllanTerms(*info, keys, &a->informative));
    BRIDGENAV_RETURN_IF_ERROR(info->CheckNoUnknownKeys());
  }
  std::optional<io::YamlMap> unc;
  if (map.Has(kUncertaintySection)) {
    BRIDGENAV_ASSIGN_OR_RETURN(unc, map.Child(kUncertaintySection));
    a->uncertainty.emplace();
    BRIDGENAV_RETURN_IF_ERROR(ReadUncertainty(*unc, keys, &*a->uncertainty));
  }
  std::optional<io::YamlMap> second;
  if (map.Has(kSecondGmSection)) {
    BRIDGENAV_ASSIGN_OR_RETURN(second, map.Child(kSecondGmSection));
    a->second_gm.emplace();
    BRIDGENAV_RETURN_IF_ERROR(second->Get(keys.gm_sigma, &a->second_gm->gm_sigma));
    BRIDGENAV_RETURN_IF_ERROR(second->Get(kBetaKey, &a->second_gm->gm_beta_per_s));
    BRIDGENAV_RETURN_IF_ERROR(second->CheckNoUnknownKeys());
  }
  BRIDGENAV_RETURN_IF_ERROR(map.CheckNoUnknownKeys());
  std::string key;
  const std::string problem = CheckAxis(*a, keys, &key);
  if (problem.empty()) return Status::Ok();
  // Report on the section that holds the key, so that the line is the key's.
  const size_t dot = key.find('.');
  if (dot == std::string::npos) return map.Error(key, problem);
  const std::string section = key.substr(0, dot), leaf = key.substr(dot + 1);
  if (section == kUsedSection) return used.Error(leaf, problem);
  if (section == kUncertaintySection) return unc->Error(leaf, problem);
  if (section == kSecondGmSection) return second->Error(leaf, problem);
  return info ? info->Error(leaf, problem) : map.Error(key, problem);
}

// One axis of a version-1 file: every term flat; the Allan terms become
// informative.
Status ReadAxisVersion1(io::YamlMap& map, const SensorKeys& keys, AxisNoiseModel* a) {
  for (const char* section :
       {kUsedSection, kInformativeSection, kUncertaintySection, kSecondGmSection}) {
    if (map.Has(section)) {
      return map.Error(section, "a version-2 section in a version-1 file: set version: 2 "
                                "and axes (docs/identification.md)");
    }
  }
  BRIDGENAV_RETURN_IF_ERROR(ReadUsedTerms(map, keys, a));
  BRIDGENAV_RETURN_IF_ERROR(ReadAllanTerms(map, keys, &a->informative));
  if (!a->informative.empty()) a->informative.source = "allan_fit";
  BRIDGENAV_RETURN_IF_ERROR(map.Get("method", &a->method));
  BRIDGENAV_RETURN_IF_ERROR(map.Get("lod", &a->lod));
  BRIDGENAV_RETURN_IF_ERROR(map.CheckNoUnknownKeys());
  std::string key;
  const std::string problem = CheckAxis(*a, keys, &key);
  if (!problem.empty()) {
    const size_t dot = key.find('.');  // version 1 has no sections
    return map.Error(dot == std::string::npos ? key : key.substr(dot + 1), problem);
  }
  return Status::Ok();
}

}  // namespace

const char* NoiseModelAxesName(NoiseModelAxes axes) {
  switch (axes) {
    case NoiseModelAxes::kSensor: return "sensor";
    case NoiseModelAxes::kBodyRfu: return "body_rfu";
    case NoiseModelAxes::kUnrecorded: return "unrecorded";
  }
  return "unrecorded";
}

// The sd of ln(value) from a term's 95% interval, else its standard error.
std::optional<double> LogStdDev(const NoiseTermUncertainty& t, double value) {
  if (t.known() && t.lo95 > 0.0) return (std::log(t.hi95) - std::log(t.lo95)) / (2.0 * kZ975);
  if (t.se > 0.0) return t.se / value;
  return std::nullopt;
}

std::optional<double> GmLogBetaStdDev(const AxisNoiseModel& axis) {
  if (!(axis.gm_beta_per_s > 0.0) || !axis.uncertainty) return std::nullopt;
  const AxisNoiseUncertainty& u = *axis.uncertainty;
  if (u.gm_log_beta_sd > 0.0) return u.gm_log_beta_sd;
  return LogStdDev(u.gm_beta_per_s, axis.gm_beta_per_s);
}

std::optional<GmLogJointWidth> GmLogJointStdDev(const AxisNoiseModel& axis) {
  const std::optional<double> sb = GmLogBetaStdDev(axis);
  if (!sb || !(axis.gm_sigma > 0.0) || !(axis.uncertainty->gm_log_psd_sd > 0.0)) {
    return std::nullopt;
  }
  const std::optional<double> ss = LogStdDev(axis.uncertainty->gm_sigma, axis.gm_sigma);
  if (!ss) return std::nullopt;
  return GmLogJointWidth{*sb, *ss, axis.uncertainty->gm_log_beta_log_sigma_corr};
}

Status ValidateNoiseModel(const ImuNoiseModel& model, const std::string& context) {
  const std::string prefix = context.empty() ? "noise model" : context;
  if (!(model.rate_hz > 0.0) || !std::isfinite(model.rate_hz)) {
    return Status::Error(prefix + ": rate_hz must be positive");
  }
  for (int s = 0; s < 2; ++s) {
    const auto& axes = s == 0 ? model.gyro : model.accel;
    const SensorKeys& keys = s == 0 ? kGyroKeys : kAccelKeys;
    for (int i = 0; i < 3; ++i) {
      std::string key;
      const std::string problem = CheckAxis(axes[i], keys, &key);
      if (!problem.empty()) {
        return Status::Error(prefix + ": " + AxisContext(s == 0 ? "gyro" : "accel", i) + "." +
                             key + ": " + problem);
      }
    }
  }
  return Status::Ok();
}

std::string NoiseModelToYaml(const ImuNoiseModel& model) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::Comment(
      "bridgenav IMU noise model (core/noise_model.h): SI units, white noise as PSD^(1/2), "
      "1GMP sigma = steady-state std, beta = 1/Tc.\nThe filters and the smoother use only "
      "'used_by_filters' (white noise + one 1GMP per axis) and 'second_gm' (a second 1GMP,\n"
      "filter states or folded in). 'informative' terms (e.g. Allan B, K, Q) overlap the 1GMP "
      "and are\nnever added to it.");
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << kFormat;
  out << YAML::Key << "version" << YAML::Value << kVersion;
  out << YAML::Key << "imu_name" << YAML::Value << YAML::DoubleQuoted << model.imu_name;
  out << YAML::Key << "rate_hz" << YAML::Value << model.rate_hz;
  out << YAML::Key << "axes" << YAML::Value << NoiseModelAxesName(model.axes);
  out << YAML::Comment(model.axes == NoiseModelAxes::kSensor
                           ? "the IMU record's own axes; run maps them through the mounting"
                           : "vehicle body right-forward-up");
  for (int s = 0; s < 2; ++s) {
    out << YAML::Key << (s == 0 ? "gyro" : "accel") << YAML::Value << YAML::BeginMap;
    for (int i = 0; i < 3; ++i) {
      out << YAML::Key << kAxisNames[i] << YAML::Value;
      EmitAxis(out, s == 0 ? model.gyro[i] : model.accel[i], s == 0 ? kGyroKeys : kAccelKeys);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

Status WriteNoiseModel(const ImuNoiseModel& model, const std::string& path) {
  BRIDGENAV_RETURN_IF_ERROR(ValidateNoiseModel(model, path));
  if (model.axes == NoiseModelAxes::kUnrecorded) {
    return Status::Error(path + ": field 'axes': say which axes the model refers to "
                                "(sensor or body_rfu) before writing it");
  }
  return io::WriteFileAtomically(path, NoiseModelToYaml(model));
}

StatusOr<ImuNoiseModel> ReadNoiseModel(const std::string& path) {
  BRIDGENAV_ASSIGN_OR_RETURN(io::YamlMap top, io::LoadYamlMap(path));
  ImuNoiseModel model;
  std::string format;
  BRIDGENAV_RETURN_IF_ERROR(top.Get("format", &format));
  if (format != kFormat) {
    return top.Error("format", "expected '" + std::string(kFormat) + "', got '" + format + "'");
  }
  int version = 0;
  BRIDGENAV_RETURN_IF_ERROR(top.Get("version", &version));
  if (version < kOldestVersion || version > kVersion) {
    return top.Error("version", "unsupported version " + std::to_string(version) +
                                    " (this build reads " + std::to_string(kOldestVersion) +
                                    " and " + std::to_string(kVersion) + ")");
  }
  BRIDGENAV_RETURN_IF_ERROR(top.Get("imu_name", &model.imu_name));
  BRIDGENAV_RETURN_IF_ERROR(top.Get("rate_hz", &model.rate_hz));
  if (!(model.rate_hz > 0.0)) return top.Error("rate_hz", "must be positive");
  if (version >= 2) {
    std::string axes;
    BRIDGENAV_RETURN_IF_ERROR(top.Get("axes", &axes));
    if (!ParseAxes(axes, &model.axes)) {
      return top.Error("axes", "expected sensor or body_rfu, got '" + axes + "'");
    }
  } else {
    if (top.Has("axes")) {
      return top.Error("axes", "version 1 has no 'axes'; write version: 2 with the "
                               "version-2 layout (docs/identification.md)");
    }
    model.axes = NoiseModelAxes::kUnrecorded;
  }
  bool had_allan_terms = false;
  for (int s = 0; s < 2; ++s) {
    const char* sensor = s == 0 ? "gyro" : "accel";
    BRIDGENAV_ASSIGN_OR_RETURN(io::YamlMap sensor_map, top.Child(sensor));
    for (int i = 0; i < 3; ++i) {
      BRIDGENAV_ASSIGN_OR_RETURN(io::YamlMap axis_map, sensor_map.Child(kAxisNames[i]));
      AxisNoiseModel& a = s == 0 ? model.gyro[i] : model.accel[i];
      const SensorKeys& keys = s == 0 ? kGyroKeys : kAccelKeys;
      BRIDGENAV_RETURN_IF_ERROR(version >= 2 ? ReadAxis(axis_map, keys, &a)
                                             : ReadAxisVersion1(axis_map, keys, &a));
      had_allan_terms = had_allan_terms || !a.informative.empty();
    }
    BRIDGENAV_RETURN_IF_ERROR(sensor_map.CheckNoUnknownKeys());
  }
  BRIDGENAV_RETURN_IF_ERROR(top.CheckNoUnknownKeys());
  if (version == 1) {
    LOG(WARNING) << path << ": version-1 noise model read as: white noise + 1GMP used by the "
                 << "filters"
                 << (had_allan_terms ? "; its Allan terms (bias instability, random walk, "
                                       "quantisation) are informative only and no longer feed "
                                       "any filter (ekf-rw takes 2 beta sigma^2 of the 1GMP)"
                                     : "")
                 << "; axes unrecorded (accepted with an identity mounting only). Convert it: "
                 << "rerun `bridgenav identify`, or write version: 2, axes: sensor|body_rfu and "
                 << "per axis a 'used_by_filters' section (docs/identification.md).";
  }
  return model;
}

AxisNoiseModel CombineSecondGm(const AxisNoiseModel& axis) {
  if (!axis.second_gm) return axis;
  AxisNoiseModel out = axis;
  const double v1 = axis.gm_sigma * axis.gm_sigma;
  const double v2 = axis.second_gm->gm_sigma * axis.second_gm->gm_sigma;
  const double var_tc = (v1 > 0.0 ? v1 / axis.gm_beta_per_s : 0.0) +
                        v2 / axis.second_gm->gm_beta_per_s;
  out.gm_sigma = std::sqrt(v1 + v2);
  out.gm_beta_per_s = (v1 + v2) / var_tc;
  out.second_gm.reset();
  return out;
}

ImuNoiseModel CombineSecondGm(const ImuNoiseModel& model) {
  ImuNoiseModel out = model;
  for (int i = 0; i < 3; ++i) {
    out.gyro[i] = CombineSecondGm(model.gyro[i]);
    out.accel[i] = CombineSecondGm(model.accel[i]);
  }
  return out;
}

bool HasSecondGm(const ImuNoiseModel& model) {
  for (int i = 0; i < 3; ++i) {
    if (model.gyro[i].second_gm || model.accel[i].second_gm) return true;
  }
  return false;
}

StatusOr<ImuNoiseModel> NoiseModelInBodyAxes(const ImuNoiseModel& model,
                                             const Eigen::Matrix3d& C_bs) {
  const bool identity = C_bs.isApprox(Eigen::Matrix3d::Identity(), 1e-12);
  switch (model.axes) {
    case NoiseModelAxes::kBodyRfu:
      return model;
    case NoiseModelAxes::kUnrecorded:
      if (identity) {
        ImuNoiseModel out = model;
        out.axes = NoiseModelAxes::kBodyRfu;
        return out;
      }
      return Status::Error(
          "noise model '" + model.imu_name +
          "': field 'axes': the file does not record its axes (version 1) and the IMU "
          "mounting is not the identity; set version: 2 and axes: sensor (the IMU record's "
          "axes, as `bridgenav identify` writes) or body_rfu, or rerun `bridgenav identify`");
    case NoiseModelAxes::kSensor:
      break;
  }
  ImuNoiseModel out = model;
  out.axes = NoiseModelAxes::kBodyRfu;
  const Eigen::Matrix3d w = C_bs.cwiseAbs2();  // rows sum to 1 for a rotation
  for (int s = 0; s < 2; ++s) {
    const std::array<AxisNoiseModel, 3>& in = s == 0 ? model.gyro : model.accel;
    std::array<AxisNoiseModel, 3>& body = s == 0 ? out.gyro : out.accel;
    for (int i = 0; i < 3; ++i) {
      int dominant = 0;
      for (int j = 0; j < 3; ++j) {
        if (w(i, j) > w(i, dominant)) dominant = j;
      }
      // Under a permutation a second_gm is carried as it is; otherwise it is
      // folded into the mapped 1GMP with the same moment matching.
      const bool permutation = w(i, dominant) > 1.0 - 1e-12;
      double white_psd = 0.0, var = 0.0, var_tc = 0.0;
      for (int j = 0; j < 3; ++j) {
        const AxisNoiseModel a = permutation ? in[j] : CombineSecondGm(in[j]);
        white_psd += w(i, j) * a.white_noise_density * a.white_noise_density;
        const double v = a.gm_sigma * a.gm_sigma;
        var += w(i, j) * v;
        if (v > 0.0) var_tc += w(i, j) * v / a.gm_beta_per_s;
      }
      AxisNoiseModel& b = body[i];
      b = AxisNoiseModel();
      b.white_noise_density = std::sqrt(white_psd);
      if (var > 0.0) {
        b.gm_sigma = std::sqrt(var);
        b.gm_beta_per_s = var / var_tc;
      }
      b.method = in[dominant].method;
      b.lod = in[dominant].lod;
      if (in[dominant].uncertainty) {
        // Exact under a permutation (the ratios are 1); else the dominant
        // axis's relative widths (header comment).
        AxisNoiseUncertainty u = *in[dominant].uncertainty;
        auto scale = [](NoiseTermUncertainty* t, double mapped, double sensor) {
          const double f = sensor > 0.0 ? mapped / sensor : 0.0;
          t->se *= f;
          t->lo95 *= f;
          t->hi95 *= f;
        };
        scale(&u.gm_beta_per_s, b.gm_beta_per_s, in[dominant].gm_beta_per_s);
        scale(&u.gm_sigma, b.gm_sigma, in[dominant].gm_sigma);
        scale(&u.white_noise_density, b.white_noise_density, in[dominant].white_noise_density);
        b.uncertainty = u;
      }
      if (permutation) b.second_gm = in[dominant].second_gm;
    }
  }
  BRIDGENAV_RETURN_IF_ERROR(ValidateNoiseModel(out, "noise model in body axes"));
  if (!identity) {
    LOG(INFO) << "noise model '" << model.imu_name
              << "' mapped from sensor to body axes through the mounting (gyro white "
              << out.gyro[0].white_noise_density << ", " << out.gyro[1].white_noise_density
              << ", " << out.gyro[2].white_noise_density << " rad/s/sqrt(Hz); accel 1GMP sigma "
              << out.accel[0].gm_sigma << ", " << out.accel[1].gm_sigma << ", "
              << out.accel[2].gm_sigma << " m/s^2)";
  }
  return out;
}

}  // namespace bridgenav
