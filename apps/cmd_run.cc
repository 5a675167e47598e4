// bridgenav run: the navigation pipeline (online filter + outage smoother)
// on one drive, configured by a nested YAML (--run_config, core/run_config.h,
// docs/configuration.md) and flat flags that win over it. Thin: the
// configuration logic lives in core/run_config. --solution and --lever_arm_m
// are common flags (apps/common_flags.cc), shared with `evaluate`.
#include <gflags/gflags.h>

#include <iostream>
#include <map>
#include <string>

#include "apps/common_flags.h"
#include "apps/subcommand.h"
#include "core/run_config.h"

DEFINE_string(
    run_config, "",
    "Nested run-configuration YAML (docs/configuration.md); the flags below win "
    "over it");
DEFINE_bool(print_config, false,
            "Print the effective configuration as YAML to stdout and exit 0");
DEFINE_string(imu_format, "", "IMU format: csv | kfgins | drive0708 [imu.format]");
DEFINE_string(noise_model, "",
              "IMU noise-model YAML written by `bridgenav identify` [noise.model_file]");
DEFINE_string(init, "", "Initialisation: auto | static | moving | reference [init.mode]");
DEFINE_string(mounting_rpy_deg, "",
              "IMU mounting roll,pitch,yaw of the sensor in the body frame [deg] "
              "[sensor.mounting_rpy_deg]");
DEFINE_string(output_rate_hz, "",
              "Output trajectory rate [Hz]; 0 = IMU rate [output.rate_hz]");
DEFINE_string(debug_out, "", "Directory for debug outputs [output.debug_out]");

namespace bridgenav::apps {
namespace {

// Defaults < --run_config < flat flags (from --config or the command line).
StatusOr<RunConfig> EffectiveConfig() {
  RunConfig config;
  if (!FLAGS_run_config.empty()) {
    BRIDGENAV_ASSIGN_OR_RETURN(config, ReadRunConfig(FLAGS_run_config));
  }
  std::map<std::string, std::string> flat;
  for (const char* name : FlatSettingNames()) {
    gflags::CommandLineFlagInfo info;
    if (gflags::GetCommandLineFlagInfo(name, &info) && !info.is_default) {
      flat[name] = info.current_value;
    }
  }
  BRIDGENAV_RETURN_IF_ERROR(ApplyFlatSettings(flat, &config));
  BRIDGENAV_RETURN_IF_ERROR(config.Validate());
  return config;
}

int RunRun() {
  StatusOr<RunConfig> config = EffectiveConfig();
  if (!config.ok()) return Fail("run", config.status());
  if (FLAGS_print_config) {
    std::cout << RunConfigToYaml(*config);
    return 0;
  }
  const Status inputs = CheckRunInputs(*config);
  if (!inputs.ok()) return Fail("run", inputs);
  // The pipeline call (filters/, estimation/) goes here with the next issue.
  std::cerr
      << "bridgenav run: the estimators (EKF/SOEKF/FIS) arrive with the online-filters "
         "issue; use --print_config to check a configuration\n";
  return 2;
}

BRIDGENAV_SUBCOMMAND(Subcommand{
    "run",
    "navigate one drive: online filter (EKF/SOEKF/FIS) with the outage smoother",
    "bridgenav run [--run_config run.yaml] --imu imu.csv --gnss gnss.pos --noise_model "
    "noise_model.yaml --out traj.csv [--solution fs] [--lever_arm_m x,y,z] "
    "[--print_config]",
    "cmd_run.cc",
    &RunRun,
    {"imu", "gnss", "reference", "out", "solution", "lever_arm_m"}});

}  // namespace
}  // namespace bridgenav::apps
