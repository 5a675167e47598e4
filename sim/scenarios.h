// Built-in scenarios shaped like the paper's Montreal test drives (section
// 4.2 of the paper, SPEC section 2) and the static log for identification.
// The geometry is fixed (the same for every seed); the seed only drives the
// sensor errors and the satellite counts.
#ifndef BRIDGENAV_SIM_SCENARIOS_H_
#define BRIDGENAV_SIM_SCENARIOS_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/status.h"
#include "sim/motion_profile.h"
#include "sim/outages.h"
#include "sim/satellites.h"

namespace bridgenav::sim {

struct Scenario {
  std::string name;
  std::string description;
  Eigen::Vector3d start_lla = Eigen::Vector3d::Zero();  // [rad, rad, m]
  double t0_gps_s = 0.0;
  MotionProfile profile;
  // Outage windows in seconds after t0 (satellite count < 4 inside).
  std::vector<TimeWindow> outages;
  SatelliteCountOptions satellites;

  // The windows in absolute GPS time.
  std::vector<TimeWindow> AbsoluteOutages() const;
};

// Start of the built-in drives: GPS week 1995, Tuesday 16:00:00 GPST.
double DefaultScenarioT0();

// Freeway: start (45.509023, -73.557511), ~11.6 min, ~14.4 km, 80-100 km/h
// with slower urban parts; outages 30 s (tunnel), 180 s and 60 s (skyways),
// 50 s and 30 s (urban canyon).
// Every turn within 0.4 g of peak lateral acceleration (docs/simulator.md).
Scenario FreewayScenario();
// The first freeway geometry, unchanged (name "freeway-v1"): two 90-degree
// turns at 1.0 g and 1.6 g peak lateral acceleration. The KF-GINS anchors of
// issue 7 and the freeway numbers of docs/results.md were measured on it.
Scenario FreewayV1Scenario();
// Downtown: start (45.498718, -73.552831), ~50 min, ~10.5 km, city blocks
// with traffic-light stops, 90-degree turns and grades; outages #1 90 s,
// #2 110 s, #3 120 s, #4 180 s, #5 310 s.
Scenario DowntownScenario();
// Static, level, at the freeway start point, for identification logs.
Scenario StaticScenario(double duration_s, double heading_rad);

// "freeway", "freeway-v1", "downtown" or "static" (the static arguments are used only for
// "static"); unknown name -> error naming the field `field`.
StatusOr<Scenario> ScenarioByName(const std::string& name, double static_duration_s,
                                  double static_heading_rad, const std::string& field = "scenario");

}  // namespace bridgenav::sim

#endif  // BRIDGENAV_SIM_SCENARIOS_H_
