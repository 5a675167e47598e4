// Plausibility of the built-in scenarios (issue 11, "Simulator"): the peak
// lateral acceleration of every turn, the stops, and the freeway against its
// first geometry freeway-v1.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/units.h"
#include "sim/scenarios.h"

namespace bridgenav::sim {
namespace {

constexpr double kG = 9.80665;
constexpr double kMaxLateralAccel = 0.4 * kG;  // a car's ~0.4 g (issue 11)

// Peak |speed * yaw rate| of each turn segment, evaluated every 5 ms.
std::vector<double> TurnPeaks(const MotionProfile& p) {
  std::vector<double> peaks;
  for (const MotionSegment& s : p.segments()) {
    if (s.heading_change_rad == 0.0) continue;
    double peak = 0.0;
    for (double t = s.t_start_s; t <= s.t_start_s + s.duration_s; t += 0.005) {
      const Kinematics k = p.Evaluate(t);
      peak = std::max(peak, std::abs(k.speed_mps * k.yaw_rate_radps));
    }
    peaks.push_back(peak);
  }
  return peaks;
}

double MaxOf(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, x);
  return m;
}

void PrintPeaks(const std::string& name, const std::vector<double>& peaks) {
  std::printf("%s turn peaks [g]:", name.c_str());
  for (double a : peaks) std::printf(" %.3f", a / kG);
  std::printf("\n");
}

// The whole profile, densely: also catches a lateral acceleration outside a
// turn segment (there is none by construction; the test would see it).
double ProfilePeak(const MotionProfile& p) {
  double peak = 0.0;
  for (double t = 0.0; t <= p.duration_s(); t += 0.005) {
    const Kinematics k = p.Evaluate(t);
    peak = std::max(peak, std::abs(k.speed_mps * k.yaw_rate_radps));
  }
  return peak;
}

TEST(ScenarioPlausibility, EveryTurnWithinFourTenthsOfG) {
  for (const Scenario& s : {FreewayScenario(), DowntownScenario()}) {
    const std::vector<double> peaks = TurnPeaks(s.profile);
    PrintPeaks(s.name, peaks);
    ASSERT_FALSE(peaks.empty()) << s.name;
    EXPECT_LE(ProfilePeak(s.profile), kMaxLateralAccel) << s.name;
  }
  // The old freeway has the implausible turns: the limit can be exceeded
  // and the test sees it (1.0 g and 1.6 g, 1.5 v^2 / R).
  const std::vector<double> v1 = TurnPeaks(FreewayV1Scenario().profile);
  PrintPeaks("freeway-v1", v1);
  EXPECT_GT(ProfilePeak(FreewayV1Scenario().profile), kMaxLateralAccel);
  EXPECT_NEAR(MaxOf(v1), 1.5 * 16.0 * 16.0 / 25.0, 0.01);
}

TEST(ScenarioPlausibility, FreewayKeepsTheOutagesAndTheDurationOfV1) {
  const Scenario fw = FreewayScenario(), v1 = FreewayV1Scenario();
  EXPECT_EQ(fw.name, "freeway");
  EXPECT_EQ(v1.name, "freeway-v1");
  ASSERT_EQ(fw.outages.size(), v1.outages.size());
  for (size_t i = 0; i < fw.outages.size(); ++i) {
    EXPECT_EQ(fw.outages[i].start, v1.outages[i].start);
    EXPECT_EQ(fw.outages[i].end, v1.outages[i].end);
    EXPECT_EQ(fw.outages[i].label, v1.outages[i].label);
  }
  std::printf("freeway: %.3f s, %.1f m; freeway-v1: %.3f s, %.1f m\n", fw.profile.duration_s(),
              fw.profile.distance_m(), v1.profile.duration_s(), v1.profile.distance_m());
  EXPECT_NEAR(fw.profile.duration_s(), v1.profile.duration_s(), 0.1);
  // Slower turns cost some distance: within 2 % (the paper's ~14.4 km).
  EXPECT_NEAR(fw.profile.distance_m(), v1.profile.distance_m(), 0.02 * v1.profile.distance_m());
  // The first 480 s (up to the exit into the city) are the same segments.
  const auto& a = fw.profile.segments();
  const auto& b = v1.profile.segments();
  for (size_t i = 0; i < a.size() && a[i].t_start_s < 480.0; ++i) {
    EXPECT_EQ(a[i].t_start_s, b[i].t_start_s);
    EXPECT_EQ(a[i].duration_s, b[i].duration_s);
    EXPECT_EQ(a[i].end_speed_mps, b[i].end_speed_mps);
  }
  // The -90 deg turn lies inside outage #4 (500-550 s); outage #5 (610-640 s)
  // is a 16 m/s cruise in both.
  int turns_in_4 = 0;
  for (const MotionSegment& s : a) {
    if (std::abs(RadToDeg(s.heading_change_rad) + 90.0) < 1e-9) {
      EXPECT_GE(s.t_start_s, fw.outages[3].start);
      EXPECT_LE(s.t_start_s + s.duration_s, fw.outages[3].end);
      ++turns_in_4;
    }
  }
  EXPECT_EQ(turns_in_4, 1);
  for (double t = 610.0; t <= 640.0; t += 0.5) {
    EXPECT_DOUBLE_EQ(fw.profile.Evaluate(t).speed_mps, 16.0) << t;
    EXPECT_DOUBLE_EQ(v1.profile.Evaluate(t).speed_mps, 16.0) << t;
  }
  // Braking before the city turns at a car's usual ~1-2 m/s^2 (peak of the
  // smoothstep = 1.5 x mean): every speed change within 3 m/s^2.
  for (const Scenario* s : {&fw}) {
    for (double t = 0.0; t <= s->profile.duration_s(); t += 0.01) {
      EXPECT_LE(std::abs(s->profile.Evaluate(t).accel_mps2), 3.0) << t;
    }
  }
}

// Stops of realistic length (docs/simulator.md): the freeway's two urban
// stops wait 5 s, downtown's traffic lights 45-70 s (the final stop 10 s).
TEST(ScenarioPlausibility, StopsOfRealisticLength) {
  auto waits = [](const Scenario& s) {
    std::vector<double> w;
    for (const MotionSegment& m : s.profile.segments()) {
      if (m.kind == "wait" && m.t_start_s > 0.0) w.push_back(m.duration_s);
    }
    return w;
  };
  const std::vector<double> fw = waits(FreewayScenario());
  ASSERT_EQ(fw.size(), 2u);
  for (double w : fw) EXPECT_EQ(w, 5.0);
  const std::vector<double> dt = waits(DowntownScenario());
  ASSERT_GT(dt.size(), 20u);
  for (size_t i = 0; i + 1 < dt.size(); ++i) {
    EXPECT_GE(dt[i], 45.0);
    EXPECT_LE(dt[i], 70.0);
  }
  EXPECT_EQ(dt.back(), 10.0);
}

TEST(ScenarioPlausibility, ByName) {
  const StatusOr<Scenario> v1 = ScenarioByName("freeway-v1", 0, 0);
  ASSERT_TRUE(v1.ok());
  EXPECT_EQ(v1->name, "freeway-v1");
  const StatusOr<Scenario> bad = ScenarioByName("freeway-v2", 0, 0);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("freeway, freeway-v1, downtown, static"),
            std::string::npos);
}

}  // namespace
}  // namespace bridgenav::sim
