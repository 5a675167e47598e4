// libFuzzer target: odometer CSV (speed and ticks forms). The first input
// byte chooses whether a distance per tick is given, so both the ticks
// conversion and its missing-option error are reached.
#include <cmath>
#include <cstdint>
#include <string>

#include "core/io/readers.h"
#include "fuzz/fuzz_util.h"

using namespace bridgenav;        // NOLINT: a fuzz target's one function
using namespace bridgenav::fuzz;  // NOLINT

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  io::OdometerReadOptions options;
  if (size > 0 && (data[0] & 1) != 0) options.distance_per_tick_m = 0.02;
  const std::string path = InputFile(data, size, "odometer.csv");
  CheckRead(io::ReadOdometerCsv(path, options), path, [](const std::vector<OdometerSample>& v) {
    for (size_t k = 0; k < v.size(); ++k) {
      BRIDGENAV_FUZZ_CHECK(std::isfinite(v[k].t), "odometer time not finite");
      BRIDGENAV_FUZZ_CHECK(std::isfinite(v[k].speed_mps), "odometer speed not finite");
      BRIDGENAV_FUZZ_CHECK(std::isnan(v[k].std_mps) || v[k].std_mps > 0.0, "odometer std");
      if (k > 0) BRIDGENAV_FUZZ_CHECK(v[k].t > v[k - 1].t, "odometer time not increasing");
    }
  });
  return 0;
}
