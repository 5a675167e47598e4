// Small helpers shared by the simulator's profile readers and writers.
#ifndef BRIDGENAV_SIM_PROFILE_YAML_H_
#define BRIDGENAV_SIM_PROFILE_YAML_H_

#include <string>

#include <Eigen/Core>

#include "core/io/text_util.h"
#include "core/io/yaml_util.h"
#include "core/status.h"

namespace bridgenav::sim {

// Reads an optional list of three numbers, scaled by `to_si` (edge unit -> SI).
Status GetOptionalVec3(io::YamlMap* map, const std::string& key, double to_si,
                       Eigen::Vector3d* out);
// Reads an optional scalar scaled by `to_si`.
Status GetOptionalScaled(io::YamlMap* map, const std::string& key, double to_si, double* out);

// Significant digits of the numbers the simulator writes to its YAML and CSV
// files (io::FormatSignificant): exact enough to reload, readable.
inline constexpr int kNumberDigits = 15;
// "[a, b, c]": the n values, each multiplied by `scale` (SI -> edge unit),
// with kNumberDigits significant digits.
std::string FormatList(const double* v, int n, double scale);
inline std::string FormatVec3(const Eigen::Vector3d& v, double scale) {
  return FormatList(v.data(), 3, scale);
}

}  // namespace bridgenav::sim

#endif  // BRIDGENAV_SIM_PROFILE_YAML_H_
