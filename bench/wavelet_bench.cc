// Wavelet decomposition/reconstruction speed on a 2-hour, 200 Hz axis
// (1.44 M samples), db4, level 8, reused buffers (the pipeline's steady state).
// Run: build/bench/wavelet_bench
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "identification/wavelet.h"
#include "sim/random.h"

namespace bridgenav::identification {
namespace {

std::vector<double> Signal(size_t n) {
  std::mt19937_64 gen(11);
  bridgenav::sim::Normal nd(0.0, 1.0);
  std::vector<double> x(n);
  for (double& v : x) v = nd(gen);
  return x;
}

void BM_WavedecWaverecDb4L8(benchmark::State& state) {
  const std::vector<double> x = Signal(1440000);
  const WaveletFilters f = MakeWavelet("db4").value();
  WaveletWorkspace ws;
  WaveletDecomposition dec;
  std::vector<double> y;
  for (auto _ : state) {
    benchmark::DoNotOptimize(WavedecInto(x, f, WaveletMode::kSymmetric, 8, &dec, &ws).ok());
    WaverecInto(dec, f, &y, &ws);
    benchmark::DoNotOptimize(y.data());
  }
  state.SetItemsProcessed(state.iterations() * x.size());
}
BENCHMARK(BM_WavedecWaverecDb4L8)->Unit(benchmark::kMillisecond);

void BM_ApproximationOnlyDb4L8(benchmark::State& state) {
  const std::vector<double> x = Signal(1440000);
  const WaveletFilters f = MakeWavelet("db4").value();
  WaveletWorkspace ws;
  std::vector<double> z;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        ApproximationOnlyInto(x, f, WaveletMode::kSymmetric, 8, &z, &ws).ok());
    benchmark::DoNotOptimize(z.data());
  }
  state.SetItemsProcessed(state.iterations() * x.size());
}
BENCHMARK(BM_ApproximationOnlyDb4L8)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bridgenav::identification
