#include "apps/common_flags.h"

#include <iostream>

DEFINE_string(out, "", "Output file or directory (meaning per subcommand)");
DEFINE_string(config, "",
              "YAML file of flag values for this subcommand (keys = flag names, which carry their "
              "units; sequences join with commas; the command line wins; unknown keys are errors)");
DEFINE_int32(seed, 1, "Random seed (same input + same seed = same output)");
DEFINE_string(imu, "", "IMU file (format per --format; project CSV by default, see docs/formats.md)");
DEFINE_string(gnss, "", "GNSS solution file by extension: .pos RTKLIB, .nmea NMEA 0183, else project CSV");
DEFINE_string(reference, "",
              "Reference trajectory by extension: .pos RTKLIB, .nav KF-GINS truth, .asc/.log/.gps "
              "NovAtel SPAN INSPVA(X)A, else project CSV");
DEFINE_int32(kfgins_gnss_columns, 0,
             "KF-GINS gnss.txt layout: 13 (with velocity, KF-GINS order), 7 (position only) or "
             "0 = 13 when every epoch has a velocity, else 7");
DEFINE_string(format, "", "Input format of --imu when it is not the project CSV");
DEFINE_string(solution, "",
              "run: estimator fs (FIS-SOEKF) | soekf | soekf-gm | ekf | ekf-rw "
              "[filter.solution]; evaluate: the solution trajectory file (formats as --reference)");
DEFINE_string(lever_arm_m, "",
              "Lever arm x,y,z in the body frame right,forward,up [m]; run: GNSS antenna from "
              "the IMU [sensor.lever_arm_m]; evaluate: reference point from the solution point");

DEFINE_bool(strict_input, false,
            "Treat skipped input (a wrong checksum or CRC, a truncated last line, line noise, "
            "dropped duplicate or out-of-order IMU rows) as an error instead of a warning");

namespace bridgenav::apps {

io::InputLog* FlagInputLog() {
  static io::InputLog* const log = [] {
    auto* l = new io::InputLog(FLAGS_strict_input);
    l->set_listener([](const std::string& m) { std::cerr << "warning: " << m << "\n"; });
    return l;
  }();
  return log;
}

void PrintInputSummary() {
  for (const std::string& line : FlagInputLog()->Summary()) {
    std::cerr << "warning: " << line << "\n";
  }
}

int Fail(const char* subcommand, const Status& status) {
  std::cerr << "bridgenav " << subcommand << ": " << status.message() << "\n";
  return 1;
}

}  // namespace bridgenav::apps
