// Issue 11's accuracy targets for the land-vehicle constraints
// (docs/constraints.md), on the simulated freeway and downtown drives, seeds
// 1-5, fs with the true noise model, static alignment, horizontal RMSE per
// outage against the simulator's truth at the 10 Hz output:
//  - the constrained filter (nhc,zupt,zaru) cuts the mean outage RMSE over
//    the 25 outages by at least 3x against the same filter without;
//  - the constrained outage smoother is at least as good as the
//    unconstrained one outage by outage, as the mean over the five seeds,
//  - and below the constrained filter outage by outage (the same means).
// Measured (compare's evaluation, `bridgenav compare --scenario S --seeds 5
// --solutions fs-true,fs-true+nhc+zupt+zaru,fs-true+smoother,
// fs-true+nhc+zupt+zaru+smoother`; docs/constraints.md): freeway-v1 filter
// 160.8 -> 38.5 m (4.2x), smoother 6.19 -> 2.77 m, every outage's
// constrained smoother at most 0.5x of the constrained filter; downtown
// filter 879.7 -> 11.0 m (80x), smoother 22.7 -> 1.60 m (the constrained
// filter's outage 3 at 1.91 m, the smoother at 1.25 m). Before the GNSS
// position-error states were window states and the stationary factors
// were gated by the filter's speed (commit f613291) the constrained
// smoother was 4.02 m and 6.03 m, and above the constrained filter on
// downtown outage 3 (3.63 m against 1.91 m).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/estimation/smoother_test_util.h"

namespace bridgenav::estimation {
namespace {

struct PerOutage {
  std::vector<double> filter, filter_c, smoother, smoother_c;  // mean over seeds
};

PerOutage RunScenario(const sim::Scenario& sc) {
  const sim::ImuErrorProfile imu = sim::MicroIbbLikeProfile();
  const sim::GnssErrorProfile gp = sim::Ublox7LikeProfile();
  const std::vector<TimeWindow> outages = sc.AbsoluteOutages();
  const size_t n = outages.size();
  PerOutage out;
  for (auto* v : {&out.filter, &out.filter_c, &out.smoother, &out.smoother_c}) v->assign(n, 0.0);
  for (int seed = 1; seed <= 5; ++seed) {
    const sim::SimulationResult r = sim::RunSimulation(sc, imu, gp, seed);
    int k = 0;
    for (const char* c : {"none", "nhc,zupt,zaru"}) {
      for (Backend b : {Backend::kFilter, Backend::kOutageSmoother}) {
        SmoothedNavigationOptions o =
            DriveOptions(Solution::kFs, b, sim::TrueNoiseModel(imu), imu, gp, c);
        o.smoother.max_solver_time_s = 600.0;  // deterministic on a loaded machine
        const DriveRun run = RunDrive(o, r.imu, r.gnss.data.samples);
        std::vector<double>* dst[4] = {&out.filter, &out.smoother, &out.filter_c,
                                       &out.smoother_c};
        for (size_t i = 0; i < n; ++i) {
          const TimeWindow& w = outages[i];
          (*dst[k])[i] += HorizontalErrors(run.out, r.truth, w.start, w.end).rmse_m / 5.0;
        }
        ++k;
      }
    }
  }
  return out;
}

double Mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x / v.size();
  return s;
}

void Check(const sim::Scenario& sc) {
  const PerOutage p = RunScenario(sc);
  for (size_t i = 0; i < p.filter.size(); ++i) {
    std::printf("%s outage %zu: filter %.2f m, constrained %.2f m; smoother %.2f m, "
                "constrained %.2f m\n",
                sc.name.c_str(), i + 1, p.filter[i], p.filter_c[i], p.smoother[i],
                p.smoother_c[i]);
    EXPECT_LE(p.smoother_c[i], p.smoother[i]) << sc.name << " outage " << i + 1;
    EXPECT_LT(p.smoother_c[i], p.filter_c[i]) << sc.name << " outage " << i + 1;
  }
  const double ratio = Mean(p.filter) / Mean(p.filter_c);
  std::printf("%s: mean outage RMSE filter %.2f -> %.2f m (%.2fx), smoother %.2f -> %.2f m\n",
              sc.name.c_str(), Mean(p.filter), Mean(p.filter_c), ratio, Mean(p.smoother),
              Mean(p.smoother_c));
  EXPECT_GE(ratio, 3.0) << sc.name;
}

TEST(ConstraintsAccuracyTest, Freeway) { Check(sim::FreewayV1Scenario()); }
TEST(ConstraintsAccuracyTest, Downtown) { Check(sim::DowntownScenario()); }

}  // namespace
}  // namespace bridgenav::estimation
