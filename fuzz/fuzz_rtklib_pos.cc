// libFuzzer target: RTKLIB .pos solutions (GNSS and reference).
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
  const std::string path = InputFile(data, size, "solution.pos");
  CheckRead(io::ReadRtklibPos(path), path, CheckGnss);
  CheckRead(io::ReadRtklibPosAsTrajectory(path), path, CheckTrajectory);
  return 0;
}
