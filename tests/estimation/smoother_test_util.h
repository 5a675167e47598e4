// Shared set-up of the smoother tests: a simulated drive run through
// RunSmoothedNavigation with the options `bridgenav run` builds, and
// horizontal errors against the simulator's truth per outage.
#ifndef BRIDGENAV_TESTS_ESTIMATION_SMOOTHER_TEST_UTIL_H_
#define BRIDGENAV_TESTS_ESTIMATION_SMOOTHER_TEST_UTIL_H_

#include <cmath>
#include <string>
#include <vector>

#include "core/geodesy.h"
#include "core/run_config.h"
#include "core/sensor_setup.h"
#include "estimation/smoothed_navigation.h"
#include "sim/scenarios.h"
#include "sim/simulation.h"

namespace bridgenav::estimation {

struct DriveRun {
  SmoothedNavigationSummary summary;
  Trajectory out;
  std::vector<WindowResult> windows;
};

// paper_filter: the settings of data/config/paper_filter.yaml (the paper's
// filter, which takes the GNSS error as white; the windows still model it),
// read from the shipped file.
inline SmoothedNavigationOptions DriveOptions(Solution solution, Backend backend,
                                              const ImuNoiseModel& noise,
                                              const sim::ImuErrorProfile& imu,
                                              const sim::GnssErrorProfile& gnss,
                                              const std::string& constraints = "none",
                                              bool paper_filter = false) {
  RunConfig c = paper_filter ? ReadRunConfig(std::string(BRIDGENAV_SOURCE_DIR) +
                                             "/data/config/paper_filter.yaml")
                                   .value()
                             : RunConfig{};
  c.constraints.enabled = constraints;
  c.filter.solution = solution;
  c.fis.rule_file = std::string(BRIDGENAV_SOURCE_DIR) + "/data/fis/fis_soekf.fll";
  c.smoother.backend = backend;
  filters::NavigationOptions nav = filters::NavigationOptionsFromConfig(c, noise).value();
  nav.filter.lever_arm_b_m = gnss.lever_arm_b_m;
  nav.init.method = filters::InitMethod::kStatic;
  nav.init.lever_arm_b_m = gnss.lever_arm_b_m;
  nav.P0 = InitialCovariance(sim::TrueSensorSetup(imu, gnss));
  nav.output_interval_s = 0.1;
  SmoothedNavigationOptions o = SmoothedOptionsFromConfig(c, nav);
  return o;
}

inline DriveRun RunDrive(SmoothedNavigationOptions o, const std::vector<ImuSample>& imu,
                         const std::vector<GnssSample>& gnss,
                         const Trajectory* reference = nullptr) {
  DriveRun run;
  o.on_window = [&run](const WindowResult& w) {
    run.windows.push_back(w);
    run.windows.back().trajectory.clear();
    return Status::Ok();
  };
  VectorImuSource src(imu);
  run.summary = RunSmoothedNavigation(o, &src, gnss, reference, [&](const TrajectoryPoint& p) {
                  run.out.push_back(p);
                  return Status::Ok();
                }).value();
  return run;
}

// Horizontal RMSE and maximum of `out` against the truth over [a, b].
struct WindowErrors {
  double rmse_m = 0.0, max_m = 0.0;
  int n = 0;
};
inline WindowErrors HorizontalErrors(const Trajectory& out, const sim::SimulatedTruth& truth,
                                     double a, double b) {
  WindowErrors e;
  double sum2 = 0.0;
  for (const TrajectoryPoint& p : out) {
    if (p.state.t < a || p.state.t > b) continue;
    const double d =
        EnuDifference(truth.Interpolate(p.state.t).lla, p.state.lla).head<2>().norm();
    sum2 += d * d;
    e.max_m = std::max(e.max_m, d);
    ++e.n;
  }
  e.rmse_m = e.n > 0 ? std::sqrt(sum2 / e.n) : NAN;
  return e;
}

}  // namespace bridgenav::estimation

#endif  // BRIDGENAV_TESTS_ESTIMATION_SMOOTHER_TEST_UTIL_H_
