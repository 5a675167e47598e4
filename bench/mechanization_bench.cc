// Throughput of one strapdown mechanization step (double). Target (issue 2):
// at least 2 million IMU samples per second on one core.
// Run: build/bench/mechanization_bench
#include <benchmark/benchmark.h>

#include <vector>

#include "core/mechanization.h"
#include "core/units.h"

namespace bridgenav {
namespace {

void BM_StrapdownStep(benchmark::State& state) {
  constexpr int kN = 4096;
  std::vector<ImuIncrement<double>> imu(kN);
  for (int k = 0; k < kN; ++k) {
    imu[k].dt = 0.005;
    imu[k].dtheta = Eigen::Vector3d(1e-4 * std::sin(0.01 * k), 2e-4, -1e-4) * 0.005;
    imu[k].dvel = Eigen::Vector3d(0.3, 0.1 * std::cos(0.02 * k), 9.81) * 0.005;
  }
  NavState<double> s;
  s.lla = Eigen::Vector3d(DegToRad(45.5), DegToRad(-73.5), 30.0);
  s.v_n = Eigen::Vector3d(20.0, 5.0, 0.0);
  int k = 0;
  for (auto _ : state) {
    NavState<double> next;
    StrapdownStep(s, imu[(k + kN - 1) % kN], imu[k], &next);
    s = next;
    benchmark::DoNotOptimize(s);
    k = (k + 1) % kN;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_StrapdownStep);

}  // namespace
}  // namespace bridgenav
