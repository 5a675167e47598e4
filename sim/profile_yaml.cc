#include "sim/profile_yaml.h"

#include <vector>

namespace bridgenav::sim {

Status GetOptionalVec3(io::YamlMap* map, const std::string& key, double to_si,
                       Eigen::Vector3d* out) {
  if (!map->Has(key)) {
    double unused;
    return map->GetOptional(key, &unused);  // marks the key as known
  }
  std::vector<double> v;
  BRIDGENAV_RETURN_IF_ERROR(map->GetVector(key, &v, 3));
  *out = Eigen::Vector3d(v[0], v[1], v[2]) * to_si;
  return Status::Ok();
}

Status GetOptionalScaled(io::YamlMap* map, const std::string& key, double to_si, double* out) {
  double v = 0.0;
  if (!map->Has(key)) return map->GetOptional(key, &v);  // marks the key as known
  BRIDGENAV_RETURN_IF_ERROR(map->Get(key, &v));
  *out = v * to_si;
  return Status::Ok();
}

std::string FormatList(const double* v, int n, double scale) {
  std::string s = "[";
  for (int i = 0; i < n; ++i) {
    if (i) s += ", ";
    s += io::FormatSignificant(v[i] * scale, kNumberDigits);
  }
  return s + "]";
}

}  // namespace bridgenav::sim
