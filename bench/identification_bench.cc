// Full Table 2 (acf, yw, burg, mcov at LOD 2, 6, 8; ml; allan with the noise
// fit) for a 2-hour, 200 Hz, 6-axis static record (1.44 M samples per axis)
// from the micro-iBB-like error model. Target (issue 3): <= 5 s in one
// process. The record is simulated once, outside the timed loop; the stages
// are also timed one by one (one axis) to show where the time goes.
// Run: build/bench/identification_bench --benchmark_min_time=0.01
#include <benchmark/benchmark.h>

#include <array>
#include <vector>

#include "identification/allan.h"
#include "identification/allan_fit.h"
#include "identification/ar_models.h"
#include "identification/autocovariance.h"
#include "identification/gm_white_ml.h"
#include "identification/heap_tuning.h"
#include "identification/pipeline.h"
#include "identification/wavelet.h"
#include "sim/imu_error_model.h"

namespace bridgenav::identification {
namespace {

const std::array<std::vector<double>, kNumAxes>& Record() {
  static const std::array<std::vector<double>, kNumAxes> record = [] {
    const double dt = 1.0 / 200.0;
    const int64_t n = 1440000;
    std::vector<ImuSample> ideal(n);
    for (int64_t k = 0; k < n; ++k) {
      ideal[k].t = (k + 1) * dt;
      ideal[k].dt = dt;
    }
    ImuData data;
    data.samples = sim::ImuErrorModel(sim::MicroIbbLikeProfile()).Corrupt(ideal, 1);
    return RateSeriesFromImu(data);
  }();
  return record;
}

void BM_FullTable2(benchmark::State& state) {
  const auto& record = Record();
  if (state.range(1) != 0) {
    // What `bridgenav identify` does (identification/heap_tuning.h). Process
    // wide and not undone: the runs with range(1) = 0 come first.
    KeepFreedMemoryInHeap();
  }
  PipelineOptions o;  // defaults: acf, yw, burg, mcov at LOD 2/6/8, ml, allan
  o.threads = static_cast<int>(state.range(0));  // range(1): heap tuning on
  for (auto _ : state) {
    auto r = IdentifyRateSeries(record, 1.0 / 200.0, o);
    if (!r.ok()) state.SkipWithError(r.status().message().c_str());
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations() * kNumAxes * record[0].size());
}
BENCHMARK(BM_FullTable2)
    ->Args({1, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

// Stages on one axis (gyro x).
void BM_StageLod(benchmark::State& state) {
  const auto& y = Record()[GyroAxis(0)];
  const WaveletFilters f = *MakeWavelet("db4");
  std::vector<double> out;
  WaveletWorkspace ws;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        ApproximationOnlyInto(y, f, WaveletMode::kSymmetric, static_cast<int>(state.range(0)),
                              &out, &ws));
  }
}
BENCHMARK(BM_StageLod)->Arg(2)->Arg(8)->Unit(benchmark::kMillisecond);

// Autocovariance up to lag N / range(0) (the pipeline's default is N / 2).
void BM_StageAcov(benchmark::State& state) {
  const auto& y = Record()[GyroAxis(0)];
  const int max_lag = static_cast<int>(y.size() / state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(Autocovariance(y, max_lag));
}
BENCHMARK(BM_StageAcov)->Arg(2)->Arg(4)->Arg(16)->Unit(benchmark::kMillisecond);

// AR(p) fit of one axis: Args({method, order}).
void BM_StageAr(benchmark::State& state) {
  const auto& y = Record()[GyroAxis(0)];
  const ArMethod m = static_cast<ArMethod>(state.range(0));
  const int order = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(FitAr(y, order, m));
}
BENCHMARK(BM_StageAr)
    ->ArgsProduct({{static_cast<int>(ArMethod::kYuleWalker), static_cast<int>(ArMethod::kBurg),
                    static_cast<int>(ArMethod::kModifiedCovariance)},
                   {1, 4}})
    ->Unit(benchmark::kMillisecond);

void BM_StageMl(benchmark::State& state) {
  const auto& y = Record()[GyroAxis(0)];
  for (auto _ : state) benchmark::DoNotOptimize(FitGaussMarkovWhiteMl(y, 1.0 / 200.0));
}
BENCHMARK(BM_StageMl)->Unit(benchmark::kMillisecond);

void BM_StageAllanDenseAndFit(benchmark::State& state) {
  const auto& y = Record()[GyroAxis(0)];
  AllanFitOptions fo;
  fo.fit_gauss_markov = true;
  for (auto _ : state) {
    auto c = OverlappingAllanVariance(y, 1.0 / 200.0, DenseClusterSizes(y.size(), 10));
    benchmark::DoNotOptimize(FitAllanNoiseTerms(*c, fo));
  }
}
BENCHMARK(BM_StageAllanDenseAndFit)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bridgenav::identification
