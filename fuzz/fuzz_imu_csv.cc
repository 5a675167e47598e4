// libFuzzer target: project IMU CSV, increment and rate forms (batch and streaming
// readers).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "core/io/readers.h"
#include "core/io/yaml_util.h"
#include "core/noise_model.h"
#include "core/run_config.h"
#include "fuzz/fuzz_util.h"
#include "sim/gnss_model.h"
#include "sim/imu_error_model.h"
#include "sim/outages.h"

using namespace bridgenav;        // NOLINT: a fuzz target's one function
using namespace bridgenav::fuzz;  // NOLINT

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = InputFile(data, size, "imu.csv");
  CheckRead(io::ReadImuCsv(path), path, CheckImu);
  auto stream = io::OpenImuCsvStream(path);
  if (!stream.ok()) {
    CheckError(stream.status(), path);
    return 0;
  }
  ImuSample s;
  double t_prev = -1e300;
  while (true) {
    const StatusOr<bool> more = (*stream)->Next(&s);
    if (!more.ok()) {
      CheckError(more.status(), path);
      break;
    }
    if (!*more) break;
    BRIDGENAV_FUZZ_CHECK(std::isfinite(s.t) && s.t > t_prev, "stream time");
    BRIDGENAV_FUZZ_CHECK(std::isfinite(s.dt) && s.dt > 0.0, "stream dt");
    BRIDGENAV_FUZZ_CHECK(s.dtheta.allFinite() && s.dvel.allFinite(), "stream increment");
    t_prev = s.t;
  }
  return 0;
}
