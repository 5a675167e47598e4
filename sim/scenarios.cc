#include "sim/scenarios.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/time.h"
#include "core/units.h"

namespace bridgenav::sim {
namespace {

// Vehicle body roll per lateral acceleration [rad per m/s^2]: ~0.3 deg per
// m/s^2, a typical passenger-car roll gradient.
constexpr double kRollPerLateralAccel = 0.3 * kDegToRad;

// Ellipsoidal height of downtown Montreal streets: ~40 m above sea level
// minus a geoid undulation of about -32 m (EGM2008).
constexpr double kMontrealHeightM = 10.0;

Scenario MakeScenario(const std::string& name, const std::string& description,
                      double lat_deg, double lon_deg, const MotionProfile& profile,
                      std::vector<TimeWindow> outages) {
  return Scenario{name,
                  description,
                  Eigen::Vector3d(DegToRad(lat_deg), DegToRad(lon_deg), kMontrealHeightM),
                  DefaultScenarioT0(),
                  profile,
                  std::move(outages),
                  SatelliteCountOptions()};
}

// Both freeway geometries up to the exit into the city (the first 481.5 s;
// they differ in the two 90-degree city turns after it): the Ville-Marie
// expressway (tunnel) west-south-west, then north on highway 15 over two
// skyways. Speeds in m/s (25 m/s = 90 km/h).
MotionProfileBuilder FreewayToTheCity() {
  MotionProfileBuilder b(DegToRad(240.0));
  b.Wait(30.0)                       // static alignment
      .Accelerate(15.0, 15.0)
      .TurnRadius(DegToRad(40.0), 120.0)   // on-ramp
      .Accelerate(25.0, 15.0)
      .Cruise(40.0)                        // tunnel (outage #1 at 80-110 s)
      .Climb(0.02, 10.0)
      .Cruise(30.0)
      .Climb(0.0, 10.0)
      .TurnRadius(DegToRad(60.0), 400.0)
      .Accelerate(27.5, 15.0)
      .Cruise(125.0)                       // skyway 1 (outage #2 at 190-370 s)
      .Climb(0.03, 15.0)
      .Climb(0.0, 15.0)
      .TurnAtRate(DegToRad(-20.0), DegToRad(1.0))
      .Cruise(40.0)
      .Accelerate(22.0, 10.0)
      .Cruise(50.0)                        // skyway 2 (outage #3 at 410-470 s)
      .TurnRadius(DegToRad(30.0), 300.0)
      .Accelerate(14.0, 12.0);             // exit into the city
  return b;
}

// A freeway geometry as a scenario: the start point and the five outages.
Scenario FreewayScenarioFrom(const std::string& name, const MotionProfileBuilder& b) {
  return MakeScenario(name,
                      "Montreal freeway: tunnel, two skyways, urban canyon; five outages",
                      45.509023, -73.557511, b.Build(kRollPerLateralAccel),
                      {{80.0, 110.0, "#1 tunnel"},
                       {190.0, 370.0, "#2 skyway"},
                       {410.0, 470.0, "#3 skyway"},
                       {500.0, 550.0, "#4 urban canyon"},
                       {610.0, 640.0, "#5 urban canyon"}});
}

}  // namespace

std::vector<TimeWindow> Scenario::AbsoluteOutages() const {
  std::vector<TimeWindow> abs = outages;
  for (TimeWindow& w : abs) {
    w.start += t0_gps_s;
    w.end += t0_gps_s;
  }
  return abs;
}

double DefaultScenarioT0() { return GpsSecondsFromWeek(1995, 2 * kSecondsPerDay + 16 * 3600.0); }

Scenario FreewayScenario() {
  // FreewayToTheCity, then into the urban canyon. Every turn keeps the peak lateral acceleration
  // 1.5 v^2 / R (smoothstep peak yaw rate 1.5 x mean) below 0.4 g: the two
  // 90-degree city turns are taken at 7 m/s on a 25 m radius (0.30 g), with
  // a braking of ~1.5 m/s^2 before and an acceleration after. Same outage
  // windows, durations and events inside them as freeway-v1 (the -90 deg
  // turn stays inside outage #4), total duration within 0.1 s of v1.
  constexpr double kCityTurnSpeed = 7.0;    // [m/s]
  constexpr double kCityTurnRadius = 25.0;  // [m]
  MotionProfileBuilder b = FreewayToTheCity();
  b.Cruise(20.0)                           // urban canyon (outage #4 at 500-550 s)
      .Accelerate(kCityTurnSpeed, 5.0)     // brake for the turn
      .TurnRadius(DegToRad(-90.0), kCityTurnRadius)
      .Accelerate(18.0, 10.0)
      .Cruise(60.75)
      .Stop(10.0)
      .Wait(5.0)
      .Accelerate(16.0, 12.0)
      .Cruise(45.0)                        // urban canyon (outage #5 at 610-640 s)
      .Accelerate(kCityTurnSpeed, 6.0)     // brake for the turn
      .TurnRadius(DegToRad(90.0), kCityTurnRadius)
      .Accelerate(12.0, 5.0)
      .Cruise(18.85)
      .Stop(9.0)
      .Wait(5.0);
  return FreewayScenarioFrom("freeway", b);
}

Scenario FreewayV1Scenario() {
  // The first freeway geometry (before issue 11), kept unchanged: the KF-GINS
  // anchors of issue 7 and the freeway numbers of docs/results.md were
  // measured on it. Its two 90-degree turns are implausible for a car (peak
  // lateral acceleration 1.0 g and 1.6 g).
  MotionProfileBuilder b = FreewayToTheCity();
  b.Cruise(30.0)                           // urban canyon (outage #4 at 500-550 s)
      .TurnRadius(DegToRad(-90.0), 30.0)
      .Accelerate(18.0, 8.0)
      .Cruise(60.0)
      .Stop(10.0)
      .Wait(5.0)
      .Accelerate(16.0, 12.0)
      .Cruise(45.0)                        // urban canyon (outage #5 at 610-640 s)
      .TurnRadius(DegToRad(90.0), 25.0)
      .Cruise(30.0)
      .Stop(12.0)
      .Wait(5.0);
  return FreewayScenarioFrom("freeway-v1", b);
}

Scenario DowntownScenario() {
  // City blocks: accelerate, cruise a block, then turn at the intersection
  // (slowing to 5 m/s, 12 m radius) and/or stop at a light. A fixed cycle
  // of block patterns (no randomness: the geometry is the same for every
  // seed). Grades model the slopes toward Mount Royal.
  struct Block {
    double speed_mps, length_m;
    int turn;  // +1 right, -1 left, 0 straight
    double wait_s;
    double grade;
  };
  constexpr std::array<Block, 7> kBlocks = {{
      {8.0, 150.0, +1, 55.0, 0.00},
      {10.0, 210.0, 0, 0.0, 0.04},
      {7.0, 120.0, -1, 70.0, 0.00},
      {11.0, 180.0, 0, 45.0, -0.03},
      {9.0, 230.0, +1, 0.0, 0.00},
      {8.0, 140.0, -1, 60.0, 0.05},
      {10.0, 190.0, 0, 50.0, 0.00},
  }};
  constexpr double kAccel = 1.5;      // mean |acceleration| [m/s^2]
  constexpr double kTurnSpeed = 5.0;  // [m/s]
  constexpr double kTurnRadius = 12.0;
  constexpr double kTargetDistanceM = 10500.0;

  MotionProfileBuilder b(DegToRad(35.0));  // along the street grid (~35 deg)
  b.Wait(60.0);  // static alignment
  double grade = 0.0;
  for (size_t i = 0; b.distance_m() < kTargetDistanceM; ++i) {
    const Block& k = kBlocks[i % kBlocks.size()];
    b.Accelerate(k.speed_mps, std::max(std::abs(k.speed_mps - b.speed_mps()) / kAccel, 2.0));
    if (k.grade != grade) {
      b.Climb(k.grade, 4.0);
      grade = k.grade;
    }
    b.CruiseDistance(k.length_m);
    if (k.turn != 0) {
      b.Accelerate(kTurnSpeed, (k.speed_mps - kTurnSpeed) / kAccel);
      b.TurnRadius(k.turn * kPi / 2.0, kTurnRadius);
    }
    if (k.wait_s > 0.0) {
      b.Stop(b.speed_mps() / kAccel);
      b.Wait(k.wait_s);
    }
  }
  if (b.speed_mps() > 0.0) b.Stop(b.speed_mps() / kAccel);
  b.Wait(10.0);
  return MakeScenario("downtown",
                      "Montreal downtown: slow city blocks with frequent stops; five outages",
                      45.498718, -73.552831, b.Build(kRollPerLateralAccel),
                      {{240.0, 330.0, "#1"},
                       {600.0, 710.0, "#2"},
                       {1100.0, 1220.0, "#3"},
                       {1650.0, 1830.0, "#4"},
                       {2300.0, 2610.0, "#5"}});
}

Scenario StaticScenario(double duration_s, double heading_rad) {
  MotionProfileBuilder b(heading_rad);
  b.Wait(duration_s);
  return MakeScenario("static", "Static level IMU log at the freeway start point", 45.509023,
                      -73.557511, b.Build(0.0), {});
}

StatusOr<Scenario> ScenarioByName(const std::string& name, double static_duration_s,
                                  double static_heading_rad, const std::string& field) {
  if (name == "freeway") return FreewayScenario();
  if (name == "freeway-v1") return FreewayV1Scenario();
  if (name == "downtown") return DowntownScenario();
  if (name == "static") {
    if (!(static_duration_s > 0.0)) {
      return Status::Error(field + " static: the duration must be > 0 s");
    }
    return StaticScenario(static_duration_s, static_heading_rad);
  }
  return Status::Error(field + ": unknown scenario '" + name + "' (freeway, freeway-v1, downtown, static)");
}

}  // namespace bridgenav::sim
