// libFuzzer target: drive_0708 IMU CSV (with a fixed valid .tag).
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
  static const std::string tag = [] {
    // 60-byte header, tick_f 1000, time 1752003261 s, fraction 0.5, records 100 and 2000
    // ms.
    std::string b(60, '\0');
    b.replace(0, 20, "TIMETAG RTKLIB demo5");
    auto put32 = [&b](uint32_t v) {
      for (int i = 0; i < 4; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
    };
    put32(1000);
    put32(1752003261u);
    const double frac = 0.5;
    uint64_t f;
    std::memcpy(&f, &frac, 8);
    for (int i = 0; i < 8; ++i) b.push_back(static_cast<char>((f >> (8 * i)) & 0xff));
    for (uint32_t t : {100u, 2000u}) {
      put32(t);
      put32(0);
    }
    return InputFile(reinterpret_cast<const uint8_t*>(b.data()), b.size(), "fixed.tag");
  }();
  CheckRead(io::ReadDrive0708Imu(path, tag, io::DefaultDrive0708Options()), path,
            CheckImu);
  return 0;
}
