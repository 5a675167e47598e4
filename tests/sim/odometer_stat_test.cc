// The simulated odometer's scale factor and white noise recovered from the
// truth (fixed seeds; issue 11): the measurement model of sim/vehicle.h is
// what the file holds.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "sim/scenarios.h"
#include "sim/truth.h"
#include "sim/vehicle.h"

namespace bridgenav::sim {
namespace {

SimulatedTruth MakeTruth(const Scenario& s) {
  TruthOptions o;
  o.t0_gps_s = s.t0_gps_s;
  o.start_lla = s.start_lla;
  return GenerateTruth(s.profile, o);
}

struct Fit {
  double slope = 0.0, residual_std = 0.0;
  int n = 0;
};

// Least squares through the origin of measured on true speed over the
// moving intervals, and the residual standard deviation.
Fit FitOdometer(const std::vector<OdometerSample>& m, const std::vector<double>& truth) {
  double sxy = 0.0, sxx = 0.0;
  Fit f;
  for (size_t k = 0; k < m.size(); ++k) {
    if (truth[k] == 0.0) continue;
    sxy += truth[k] * m[k].speed_mps;
    sxx += truth[k] * truth[k];
    ++f.n;
  }
  f.slope = sxy / sxx;
  double ss = 0.0;
  for (size_t k = 0; k < m.size(); ++k) {
    if (truth[k] == 0.0) continue;
    const double r = m[k].speed_mps - f.slope * truth[k];
    ss += r * r;
  }
  f.residual_std = std::sqrt(ss / (f.n - 1));
  return f;
}

// Without quantisation (1 um per tick) the residual is the white noise.
TEST(OdometerStatTest, ScaleFactorAndWhiteNoiseRecovered) {
  const SimulatedTruth truth = MakeTruth(DowntownScenario());
  OdometerProfile p = DefaultOdometerProfile();
  p.distance_per_tick_m = 1e-6;
  p.scale_factor = 0.005;
  p.white_noise_mps = 0.05;
  std::vector<double> v;
  const std::vector<OdometerSample> m = SimulateOdometer(truth, p, 21, &v);
  const Fit f = FitOdometer(m, v);
  std::printf("no quantisation: n %d, slope - 1 = %.5f %%, residual std %.5f m/s\n", f.n,
              (f.slope - 1.0) * 100.0, f.residual_std);
  ASSERT_GT(f.n, 13000);
  // sigma(slope) = sigma / sqrt(sum v^2) ~ 0.05 / sqrt(13900 * 60) = 5.5e-5;
  // 3.6 sigma = 2e-4 (0.02 %).
  EXPECT_NEAR(f.slope - 1.0, 0.005, 2e-4);
  // sigma of the std estimate ~ sigma / sqrt(2n) = 0.6 %: 3 % tolerance.
  EXPECT_NEAR(f.residual_std / 0.05, 1.0, 0.03);
}

// With the default 0.02 m ticks at 10 Hz the residual is white noise plus
// the difference of two uniform tick-phase errors: sqrt(sigma^2 + q^2 / 6),
// q = d / dt = 0.2 m/s, which is the reported std.
TEST(OdometerStatTest, DefaultTicksGiveTheReportedStd) {
  const SimulatedTruth truth = MakeTruth(FreewayScenario());
  const OdometerProfile p = DefaultOdometerProfile();
  std::vector<double> v;
  const std::vector<OdometerSample> m = SimulateOdometer(truth, p, 22, &v);
  const Fit f = FitOdometer(m, v);
  std::printf("default ticks: n %d, slope - 1 = %.5f %%, residual std %.5f m/s, reported %.5f\n",
              f.n, (f.slope - 1.0) * 100.0, f.residual_std, p.ReportedStd());
  ASSERT_GT(f.n, 6000);
  // sigma(slope) ~ 0.085 / sqrt(6500 * 400) = 5e-5; 4 sigma = 2e-4.
  EXPECT_NEAR(f.slope - 1.0, p.scale_factor, 2e-4);
  // Tick-phase errors of successive intervals are negatively correlated
  // (they share one end), so no independence argument: 5 %.
  EXPECT_NEAR(f.residual_std / p.ReportedStd(), 1.0, 0.05);
  EXPECT_NEAR(p.ReportedStd(), std::sqrt(0.02 * 0.02 + 0.2 * 0.2 / 6.0), 1e-15);
}

}  // namespace
}  // namespace bridgenav::sim
