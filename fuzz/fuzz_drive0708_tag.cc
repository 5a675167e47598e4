// libFuzzer target: drive_0708 RTKLIB .tag time-tag file (with a fixed valid CSV).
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
  const std::string path = InputFile(data, size, "imu.tag");
  static const std::string csv = [] {
    const std::string text =
        "0,0,1,0,0,10,1000\n0,0,1,0,0,10,1010\n0,0,1,0,0,10,1020\n0,0,1,0,0,10,1030\n";
    return InputFile(reinterpret_cast<const uint8_t*>(text.data()), text.size(),
                     "fixed.csv");
  }();
  const auto imu = io::ReadDrive0708Imu(csv, path, io::DefaultDrive0708Options());
  if (imu.ok()) {
    CheckImu(*imu);
  } else {
    CheckError(imu.status(), path);
  }
  return 0;
}
