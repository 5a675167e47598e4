// Test helper for the identification tests: an error-free static record
// (zero increments, so only the sensor errors remain; the pipeline removes
// the mean, so gravity and Earth rate do not matter) corrupted by an IMU
// error profile, as six rate series in axis order (gyro first).
#ifndef BRIDGENAV_TESTS_IDENTIFICATION_STATIC_RECORD_H_
#define BRIDGENAV_TESTS_IDENTIFICATION_STATIC_RECORD_H_

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/types.h"
#include "identification/pipeline.h"
#include "sim/imu_error_model.h"

namespace bridgenav::identification {

inline std::array<std::vector<double>, kNumAxes> SimulateStaticRates(
    const sim::ImuErrorProfile& profile, double duration_s, uint64_t seed) {
  const double dt = 1.0 / profile.sample_rate_hz;
  const int64_t n = static_cast<int64_t>(std::llround(duration_s / dt));
  std::vector<ImuSample> ideal(n);
  for (int64_t k = 0; k < n; ++k) {
    ideal[k].t = (k + 1) * dt;
    ideal[k].dt = dt;
  }
  ImuData data;
  data.samples = sim::ImuErrorModel(profile).Corrupt(ideal, seed);
  return RateSeriesFromImu(data);
}

}  // namespace bridgenav::identification

#endif  // BRIDGENAV_TESTS_IDENTIFICATION_STATIC_RECORD_H_
