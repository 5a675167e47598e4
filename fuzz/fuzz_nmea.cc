// libFuzzer target: NMEA 0183.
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
  const std::string path = InputFile(data, size, "gnss.nmea");
  // A fixed date hint, so files without RMC are read too.
  const auto epochs = io::ReadNmeaEpochs(path, 1.4e9, nullptr);
  if (epochs.ok()) {
    for (size_t k = 1; k < epochs->size(); ++k) {
      BRIDGENAV_FUZZ_CHECK((*epochs)[k].sample.t > (*epochs)[k - 1].sample.t,
                           "epoch order");
    }
  } else {
    CheckError(epochs.status(), path);
  }
  CheckRead(io::ReadNmea(path, 1.4e9), path, CheckGnss);
  return 0;
}
