// Speed of the Ceres smoother (issue 9 targets, on this machine): a 180 s
// outage window (30 s margins, 1 s node spacing, 200 Hz IMU) solved in at
// most 0.5 s; the offline refinement of the 50-minute downtown drive in at
// most 20 s. Data: `simulate` seed 1 (micro-iBB-like IMU, u-blox-7-like
// GNSS), the fs filter with the true noise model as `run` builds it.
// BM_OutageWindow180s: SmoothWindow on the freeway's outage #2 (190-370 s)
// from the filter's epochs, arg 0 = without, 1 = with the std columns
// (ceres::Covariance) and the EM step (the `run` default). BM_FullSmootherDowntown:
// RunSmoothedNavigation --backend full-smoother on downtown (filter
// included; BM_FilterDowntown is the filter alone, for the difference).
// Run: build/bench/smoother_bench
#include <benchmark/benchmark.h>

#include <vector>

#include "core/run_config.h"
#include "core/sensor_setup.h"
#include "estimation/smoothed_navigation.h"
#include "sim/scenarios.h"
#include "sim/simulation.h"

namespace bridgenav::estimation {
namespace {

SmoothedNavigationOptions Options(const sim::ImuErrorProfile& imu,
                                  const sim::GnssErrorProfile& gnss, Backend backend) {
  RunConfig c;
  c.constraints.enabled = "none";  // the numbers of docs/smoother.md
  c.filter.solution = Solution::kFs;
  c.fis.rule_file = std::string(BRIDGENAV_SOURCE_DIR) + "/data/fis/fis_soekf.fll";
  c.smoother.backend = backend;
  filters::NavigationOptions nav =
      filters::NavigationOptionsFromConfig(c, sim::TrueNoiseModel(imu)).value();
  nav.filter.lever_arm_b_m = gnss.lever_arm_b_m;
  nav.init.method = filters::InitMethod::kStatic;
  nav.init.lever_arm_b_m = gnss.lever_arm_b_m;
  nav.P0 = InitialCovariance(sim::TrueSensorSetup(imu, gnss));
  nav.output_interval_s = 0.1;
  return SmoothedOptionsFromConfig(c, nav);
}

struct OutageData {
  SmoothedNavigationOptions options;
  std::vector<ImuSample> imu;
  std::vector<FilterEpoch> epochs;  // of the window
  double t_end = 0.0;
};

const OutageData& Outage() {
  static const OutageData d = [] {
    OutageData o;
    const sim::ImuErrorProfile imu = sim::MicroIbbLikeProfile();
    const sim::GnssErrorProfile gnss = sim::Ublox7LikeProfile();
    const sim::Scenario sc = sim::FreewayScenario();
    sim::SimulationResult r = sim::RunSimulation(sc, imu, gnss, 1);
    o.options = Options(imu, gnss, Backend::kOutageSmoother);
    const TimeWindow outage = sc.AbsoluteOutages()[1];
    const double t0 = outage.start - 30.0;
    o.t_end = outage.end + 30.0;
    filters::NavigationOptions nav = o.options.nav;
    nav.on_gnss_epoch = [&](const filters::GnssEpochRecord& rec) {
      if (rec.sample->t >= t0 - 1e-6 && rec.sample->t <= o.t_end + 1e-6) {
        o.epochs.push_back(MakeFilterEpoch(rec, o.options.smoother));
      }
      return Status::Ok();
    };
    VectorImuSource src(r.imu);
    (void)filters::RunNavigation(nav, &src, r.gnss.data.samples, nullptr,
                                 [](const TrajectoryPoint&) { return Status::Ok(); })
        .value();
    for (const ImuSample& s : r.imu) {
      if (s.t > t0 - 1.0 && s.t - s.dt < o.t_end) o.imu.push_back(s);
    }
    return o;
  }();
  return d;
}

void BM_OutageWindow180s(benchmark::State& state) {
  const OutageData& d = Outage();
  SmootherOptions o = d.options.smoother;
  const bool full = state.range(0) == 1;
  o.compute_covariance = full;
  o.estimate_stochastic = full;
  WindowInput in;
  in.imu_begin = d.imu.data();
  in.imu_end = d.imu.data() + d.imu.size();
  in.epochs = d.epochs;
  in.t_end = d.t_end;
  int nodes = 0, iterations = 0;
  for (auto _ : state) {
    const WindowResult r = SmoothWindow(o, in).value();
    if (!r.ok) state.SkipWithError(r.reason.c_str());
    nodes = r.nodes;
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.trajectory.data());
  }
  state.counters["nodes"] = nodes;
  state.counters["iterations"] = iterations;
}
BENCHMARK(BM_OutageWindow180s)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

const sim::SimulationResult& Downtown() {
  static const sim::SimulationResult r = sim::RunSimulation(
      sim::DowntownScenario(), sim::MicroIbbLikeProfile(), sim::Ublox7LikeProfile(), 1);
  return r;
}

void RunDowntown(benchmark::State& state, Backend backend) {
  const sim::SimulationResult& r = Downtown();
  const SmoothedNavigationOptions o =
      Options(sim::MicroIbbLikeProfile(), sim::Ublox7LikeProfile(), backend);
  for (auto _ : state) {
    VectorImuSource src(r.imu);
    int64_t n = 0;
    const SmoothedNavigationSummary s =
        RunSmoothedNavigation(o, &src, r.gnss.data.samples, nullptr,
                              [&n](const TrajectoryPoint&) {
                                ++n;
                                return Status::Ok();
                              })
            .value();
    if (backend == Backend::kFullSmoother && s.smoothed != 1) state.SkipWithError("fallback");
    benchmark::DoNotOptimize(n);
  }
}
void BM_FilterDowntown(benchmark::State& state) { RunDowntown(state, Backend::kFilter); }
void BM_FullSmootherDowntown(benchmark::State& state) {
  RunDowntown(state, Backend::kFullSmoother);
}
// The RTS baseline (filters/rts_smoother.h): the filter, its recording and
// the backward pass.
void BM_RtsDowntown(benchmark::State& state) { RunDowntown(state, Backend::kRts); }
BENCHMARK(BM_FilterDowntown)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_RtsDowntown)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_FullSmootherDowntown)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace bridgenav::estimation
