// Speed of the online filters (issue 7 targets: one hour of 200 Hz IMU with
// 1 Hz GNSS, from memory, on one core: EKF at most 1 s, FIS-SOEKF at most
// 2 s; KF-GINS takes 13-15 s). One iteration = one hour: 720,000 IMU
// samples of a stationary IMU at 45 deg latitude (the arithmetic per sample
// does not depend on the motion) and 3,600 GNSS position+velocity updates.
// BM_EkfOneHour: the filter alone, covariance propagated every IMU step
// (interval 0) or every 0.1 s. BM_SolutionOneHour: RunNavigation as `run`
// uses it (0.1 s covariance interval, output every IMU step to a callback
// that keeps nothing), per solution: 0 fs, 1 soekf, 2 soekf-gm, 3 ekf,
// 4 ekf-rw. BM_ConstrainedOneHour: the same with run's default constraints
// (nhc,zupt,zaru with the residual mounting states; the stationary detector on
// every sample, the NHC every 0.1 s while GNSS aids, ZUPT/ZARU at rest, as
// this stationary hour is), 0 fs, 1 ekf-rw. BM_SecondGmStatesOneHour: fs
// with the second 1GMP of a two-component model as states.
// Run: build/bench/filter_bench
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "core/mechanization.h"
#include "core/units.h"
#include "core/run_config.h"
#include "filters/ins_gnss_filter.h"
#include "filters/navigation.h"

namespace bridgenav::filters {
namespace {

struct HourOfData {
  NavState<double> x0;
  std::vector<ImuSample> imu;
  std::vector<GnssSample> gnss;
};

const HourOfData& Data() {
  static const HourOfData d = [] {
    HourOfData h;
    h.x0.lla = Eigen::Vector3d(DegToRad(45.5), DegToRad(-73.5), 30.0);
    h.x0.q_nb = AttitudeToQnb(0.01, -0.02, 1.0);
    ImuIncrement<double> zero;
    const ImuIncrement<double> inc = InverseStrapdownStep(h.x0, zero, h.x0, 0.005);
    h.imu.resize(720000);
    for (size_t k = 0; k < h.imu.size(); ++k) {
      h.imu[k].t = 0.005 * static_cast<double>(k + 1);
      h.imu[k].dt = 0.005;
      h.imu[k].dtheta = inc.dtheta;
      h.imu[k].dvel = inc.dvel;
    }
    for (int s = 1; s <= 3600; ++s) {
      GnssSample g;
      g.t = s;
      g.lla = h.x0.lla;
      g.has_velocity = true;
      g.pos_std = Eigen::Vector3d(1.5, 1.5, 3.0);
      g.vel_std = Eigen::Vector3d::Constant(0.1);
      h.gnss.push_back(g);
    }
    return h;
  }();
  return d;
}

ImuNoiseModel BenchNoise() {
  ImuNoiseModel n;
  for (int i = 0; i < 3; ++i) {
    n.gyro[i].white_noise_density = 5e-4;
    n.gyro[i].gm_sigma = 2e-4;
    n.gyro[i].gm_beta_per_s = 1e-3;
    n.accel[i].white_noise_density = 2e-3;
    n.accel[i].gm_sigma = 1e-2;
    n.accel[i].gm_beta_per_s = 1e-3;
  }
  n.rate_hz = 200.0;
  return n;
}

void BM_EkfOneHour(benchmark::State& state) {
  const HourOfData& d = Data();
  InsGnssFilterOptions o;
  o.noise = BenchNoise();
  o.covariance_interval_s = state.range(0) / 1000.0;
  const ErrorStateMatrix P0 = ErrorStateMatrix::Identity() * 0.01;
  for (auto _ : state) {
    VectorImuSource src(d.imu);
    InsGnssFilter f(o, d.x0, P0, &src);
    for (const GnssSample& g : d.gnss) {
      if (!f.PropagateTo(g.t).value()) break;
      f.Update(g);
    }
    benchmark::DoNotOptimize(f.covariance());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(d.imu.size()));
}
// Argument: covariance interval in ms.
BENCHMARK(BM_EkfOneHour)->Arg(0)->Arg(100)->Unit(benchmark::kMillisecond);

// RunNavigation over the hour as `run` uses it, from the reference state,
// once per benchmark iteration; returns the last run's summary.
NavigationSummary RunHour(benchmark::State& state, const RunConfig& c,
                          const ImuNoiseModel& noise = BenchNoise()) {
  const HourOfData& d = Data();
  NavigationOptions o = NavigationOptionsFromConfig(c, noise).value();
  o.init.method = InitMethod::kReference;
  Trajectory reference(1);
  reference[0].state = d.x0;
  reference[0].state.t = d.imu.front().t;
  reference[0].has_attitude = true;
  NavigationSummary s;
  for (auto _ : state) {
    VectorImuSource src(d.imu);
    s = RunNavigation(o, &src, d.gnss, &reference, [](const TrajectoryPoint& p) {
          benchmark::DoNotOptimize(p);
          return Status::Ok();
        }).value();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(d.imu.size()));
  return s;
}

void BM_SolutionOneHour(benchmark::State& state) {
  const Solution solutions[] = {Solution::kFs, Solution::kSoekf, Solution::kSoekfGm,
                                Solution::kEkf, Solution::kEkfRw};
  RunConfig c;
  c.constraints.enabled = "none";  // the filter's own cost
  c.filter.solution = solutions[state.range(0)];
  c.fis.rule_file = std::string(BRIDGENAV_SOURCE_DIR) + "/data/fis/fis_soekf.fll";
  const NavigationSummary s = RunHour(state, c);
  state.SetLabel(ToString(c.filter.solution));
  state.counters["outputs"] = static_cast<double>(s.outputs);
}
BENCHMARK(BM_SolutionOneHour)->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

void BM_ConstrainedOneHour(benchmark::State& state) {
  RunConfig c;
  c.constraints.enabled = "auto";  // run's default: nhc,zupt,zaru
  c.filter.solution = state.range(0) == 0 ? Solution::kFs : Solution::kEkfRw;
  c.fis.rule_file = std::string(BRIDGENAV_SOURCE_DIR) + "/data/fis/fis_soekf.fll";
  const NavigationSummary s = RunHour(state, c);
  state.SetLabel(std::string(ToString(c.filter.solution)) + "+nhc+zupt+zaru");
  state.counters["nhc"] = static_cast<double>(s.constraints.nhc_updates);
  state.counters["zupt"] = static_cast<double>(s.constraints.zupt_updates);
  state.counters["zaru"] = static_cast<double>(s.constraints.zaru_updates);
}
BENCHMARK(BM_ConstrainedOneHour)->DenseRange(0, 1)->Unit(benchmark::kMillisecond);

// fs with a two-component noise model (a second 1GMP on every axis), its
// second components as filter states (filter.second_gm_states auto): the
// dense covariance step over the 33 states.
void BM_SecondGmStatesOneHour(benchmark::State& state) {
  RunConfig c;
  c.constraints.enabled = "none";
  c.filter.solution = Solution::kFs;
  c.fis.rule_file = std::string(BRIDGENAV_SOURCE_DIR) + "/data/fis/fis_soekf.fll";
  ImuNoiseModel n = BenchNoise();
  for (int i = 0; i < 3; ++i) {
    n.gyro[i].second_gm = AxisNoiseModel::SecondGaussMarkov{1e-4, 1.0 / 30.0};
    n.accel[i].second_gm = AxisNoiseModel::SecondGaussMarkov{5e-3, 1.0 / 30.0};
  }
  RunHour(state, c, n);
  state.SetLabel("fs, second 1GMP states");
}
BENCHMARK(BM_SecondGmStatesOneHour)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bridgenav::filters
