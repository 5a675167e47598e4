#include "core/noise_model.h"

#include <cmath>
#include <string>

#include <yaml-cpp/yaml.h>

#include "core/io/atomic_file.h"
#include "core/io/yaml_util.h"

namespace bridgenav {
namespace {

constexpr char kFormat[] = "bridgenav_noise_model";
constexpr int kVersion = 1;
constexpr const char* kAxisNames[3] = {"x", "y", "z"};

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

// Returns the problem with one axis ("" if none) and the key it concerns.
std::string CheckAxis(const AxisNoiseModel& a, const SensorKeys& keys, std::string* key) {
  auto bad = [&](const char* k, const std::string& what) {
    *key = k;
    return what;
  };
  if (!(a.white_noise_density >= 0.0) || !std::isfinite(a.white_noise_density)) {
    return bad(keys.white, "must be finite and >= 0");
  }
  if (!(a.gm_sigma >= 0.0) || !std::isfinite(a.gm_sigma)) {
    return bad(keys.gm_sigma, "must be finite and >= 0");
  }
  if (!(a.gm_beta_per_s >= 0.0) || !std::isfinite(a.gm_beta_per_s)) {
    return bad(kBetaKey, "must be finite and >= 0");
  }
  if ((a.gm_sigma > 0.0) != (a.gm_beta_per_s > 0.0)) {
    return bad(kBetaKey, "1GMP sigma and beta must be both zero (no 1GMP) or both positive");
  }
  const std::pair<const std::optional<double>*, const char*> optional_terms[] = {
      {&a.bias_instability, keys.bias_instability},
      {&a.random_walk, keys.random_walk},
      {&a.quantization, keys.quantization}};
  for (const auto& [value, k] : optional_terms) {
    if (value->has_value() && (!(**value >= 0.0) || !std::isfinite(**value))) {
      return bad(k, "must be finite and >= 0");
    }
  }
  if (a.lod < 0) return bad("lod", "must be >= 0");
  return "";
}

void EmitAxis(YAML::Emitter& out, const AxisNoiseModel& a, const SensorKeys& keys) {
  out << YAML::BeginMap;
  out << YAML::Key << keys.white << YAML::Value << a.white_noise_density;
  out << YAML::Key << keys.gm_sigma << YAML::Value << a.gm_sigma;
  out << YAML::Key << kBetaKey << YAML::Value << a.gm_beta_per_s;
  if (a.bias_instability) {
    out << YAML::Key << keys.bias_instability << YAML::Value << *a.bias_instability;
  }
  if (a.random_walk) out << YAML::Key << keys.random_walk << YAML::Value << *a.random_walk;
  if (a.quantization) out << YAML::Key << keys.quantization << YAML::Value << *a.quantization;
  out << YAML::Key << "method" << YAML::Value << YAML::DoubleQuoted << a.method;
  out << YAML::Key << "lod" << YAML::Value << a.lod;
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

Status ReadAxis(io::YamlMap& map, const SensorKeys& keys, AxisNoiseModel* a) {
  BRIDGENAV_RETURN_IF_ERROR(map.Get(keys.white, &a->white_noise_density));
  BRIDGENAV_RETURN_IF_ERROR(map.Get(keys.gm_sigma, &a->gm_sigma));
  BRIDGENAV_RETURN_IF_ERROR(map.Get(kBetaKey, &a->gm_beta_per_s));
  BRIDGENAV_RETURN_IF_ERROR(ReadOptional(map, keys.bias_instability, &a->bias_instability));
  BRIDGENAV_RETURN_IF_ERROR(ReadOptional(map, keys.random_walk, &a->random_walk));
  BRIDGENAV_RETURN_IF_ERROR(ReadOptional(map, keys.quantization, &a->quantization));
  BRIDGENAV_RETURN_IF_ERROR(map.Get("method", &a->method));
  BRIDGENAV_RETURN_IF_ERROR(map.Get("lod", &a->lod));
  BRIDGENAV_RETURN_IF_ERROR(map.CheckNoUnknownKeys());
  std::string key;
  const std::string problem = CheckAxis(*a, keys, &key);
  if (!problem.empty()) return map.Error(key, problem);
  return Status::Ok();
}

}  // namespace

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
      "bridgenav IMU noise model: SI units, white noise as PSD^(1/2), 1GMP sigma = "
      "steady-state std, beta = 1/Tc");
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << kFormat;
  out << YAML::Key << "version" << YAML::Value << kVersion;
  out << YAML::Key << "imu_name" << YAML::Value << YAML::DoubleQuoted << model.imu_name;
  out << YAML::Key << "rate_hz" << YAML::Value << model.rate_hz;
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
  if (version != kVersion) {
    return top.Error("version", "unsupported version " + std::to_string(version) +
                                    " (this build reads " + std::to_string(kVersion) + ")");
  }
  BRIDGENAV_RETURN_IF_ERROR(top.Get("imu_name", &model.imu_name));
  BRIDGENAV_RETURN_IF_ERROR(top.Get("rate_hz", &model.rate_hz));
  if (!(model.rate_hz > 0.0)) return top.Error("rate_hz", "must be positive");
  for (int s = 0; s < 2; ++s) {
    const char* sensor = s == 0 ? "gyro" : "accel";
    BRIDGENAV_ASSIGN_OR_RETURN(io::YamlMap sensor_map, top.Child(sensor));
    for (int i = 0; i < 3; ++i) {
      BRIDGENAV_ASSIGN_OR_RETURN(io::YamlMap axis_map, sensor_map.Child(kAxisNames[i]));
      BRIDGENAV_RETURN_IF_ERROR(ReadAxis(axis_map, s == 0 ? kGyroKeys : kAccelKeys,
                                         s == 0 ? &model.gyro[i] : &model.accel[i]));
    }
    BRIDGENAV_RETURN_IF_ERROR(sensor_map.CheckNoUnknownKeys());
  }
  BRIDGENAV_RETURN_IF_ERROR(top.CheckNoUnknownKeys());
  return model;
}

}  // namespace bridgenav
