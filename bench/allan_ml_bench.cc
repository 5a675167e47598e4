// Per-axis cost of the Allan variance (dense tau, 10 per decade), the Allan
// noise-term fit and the sound 1GMP + white ML fit on a 2-hour, 200 Hz axis
// (1.44 M samples of micro-iBB-like gyro noise: white 0.03 deg/s/sqrt(Hz) +
// 1GMP 0.01 deg/s, Tc = 100 s). Targets (issue 3): Allan < 0.1 s, ML < 0.5 s.
// Run: build/bench/allan_ml_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/units.h"
#include "identification/allan.h"
#include "identification/allan_fit.h"
#include "identification/gm2_white_ml.h"
#include "identification/gm_white_ml.h"
#include "sim/random.h"

namespace bridgenav::identification {
namespace {

const std::vector<double>& Axis() {
  static const std::vector<double> y = [] {
    const double dt = 1.0 / 200.0, sigma = DegToRad(0.01), tc = 100.0;
    const double phi = std::exp(-dt / tc);
    const double white = DegToRad(0.03) / std::sqrt(dt);
    std::mt19937_64 gen(99);
    bridgenav::sim::Normal n(0.0, 1.0);
    std::vector<double> out(1440000);
    double b = sigma * n(gen);
    for (double& v : out) {
      b = phi * b + sigma * std::sqrt(1 - phi * phi) * n(gen);
      v = b + white * n(gen);
    }
    return out;
  }();
  return y;
}

void BM_DenseAllan(benchmark::State& state) {
  const auto& y = Axis();
  const auto m = DenseClusterSizes(y.size(), 10);
  for (auto _ : state) benchmark::DoNotOptimize(OverlappingAllanVariance(y, 0.005, m).ok());
}
BENCHMARK(BM_DenseAllan)->Unit(benchmark::kMillisecond);

void BM_AllanTermFit(benchmark::State& state) {
  const auto& y = Axis();
  const auto curve = OverlappingAllanVariance(y, 0.005, DenseClusterSizes(y.size(), 10)).value();
  for (auto _ : state) benchmark::DoNotOptimize(FitAllanNoiseTerms(curve).ok());
}
BENCHMARK(BM_AllanTermFit)->Unit(benchmark::kMillisecond);

void BM_GmWhiteMl(benchmark::State& state) {
  const auto& y = Axis();
  for (auto _ : state) benchmark::DoNotOptimize(FitGaussMarkovWhiteMl(y, 0.005).ok());
}
BENCHMARK(BM_GmWhiteMl)->Unit(benchmark::kMillisecond);

const std::vector<std::vector<double>>& SixAxes() {
  static const std::vector<std::vector<double>> axes = [] {
    const double dt = 1.0 / 200.0;
    std::vector<std::vector<double>> out;
    std::mt19937_64 gen(2026);
    bridgenav::sim::Normal n(0.0, 1.0);
    for (int a = 0; a < 6; ++a) {
      const bool gyro = a < 3;
      const double sigma = gyro ? DegToRad(0.01) : MicroGToMps2(1000.0);
      const double tc = gyro ? 300.0 : 600.0;
      const double white = (gyro ? DegToRad(0.03) : MicroGToMps2(220.0)) / std::sqrt(dt);
      const double phi = 1.0 - dt / tc, q = sigma * std::sqrt(1.0 - std::exp(-2.0 * dt / tc));
      std::vector<double> y(1440000);
      double x = 0.0;
      for (double& v : y) {
        v = x + white * n(gen);
        x = phi * x + q * n(gen);
      }
      out.push_back(std::move(y));
    }
    return out;
  }();
  return axes;
}

void BM_GmWhiteMlSixAxes(benchmark::State& state) {
  const auto& axes = SixAxes();
  for (auto _ : state) {
    for (const auto& y : axes) benchmark::DoNotOptimize(FitGaussMarkovWhiteMl(y, 0.005).ok());
  }
}
BENCHMARK(BM_GmWhiteMlSixAxes)->Unit(benchmark::kMillisecond);

void BM_GmWhiteMlSixAxesFullRate(benchmark::State& state) {
  const auto& axes = SixAxes();
  GmWhiteMlOptions o;
  o.full_rate = true;
  for (auto _ : state) {
    for (const auto& y : axes) benchmark::DoNotOptimize(FitGaussMarkovWhiteMl(y, 0.005, o).ok());
  }
}
BENCHMARK(BM_GmWhiteMlSixAxesFullRate)->Unit(benchmark::kMillisecond);

void BM_GmWhiteMlSixAxesBlockOnly(benchmark::State& state) {
  const auto& axes = SixAxes();
  GmWhiteMlOptions o;
  o.full_rate = false;
  o.restricted = false;
  o.intervals = false;
  for (auto _ : state) {
    for (const auto& y : axes) benchmark::DoNotOptimize(FitGaussMarkovWhiteMl(y, 0.005, o).ok());
  }
}
BENCHMARK(BM_GmWhiteMlSixAxesBlockOnly)->Unit(benchmark::kMillisecond);

void BM_FullRateLikelihood(benchmark::State& state) {
  const auto& y = SixAxes()[0];
  for (auto _ : state) {
    benchmark::DoNotOptimize(GmWhiteFullRateLogLikelihood(y, 3e-8, 1.0 / 300.0, 2.7e-5, 0.005));
  }
}
BENCHMARK(BM_FullRateLikelihood)->Unit(benchmark::kMillisecond);

void BM_TwoComponentFit(benchmark::State& state) {
  const auto& y = SixAxes()[0];
  for (auto _ : state) benchmark::DoNotOptimize(FitTwoGaussMarkovWhiteMl(y, 0.005).ok());
}
BENCHMARK(BM_TwoComponentFit)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace bridgenav::identification
