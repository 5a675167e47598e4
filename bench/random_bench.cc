// Normal draws per second: the simulator's sim::Normal against
// std::normal_distribution on the same std::mt19937_64 (the two give the same
// numbers under libstdc++; tests/sim/random_test.cc). Under clang the
// standard one is several times slower: libstdc++'s generate_canonical
// evaluates two long double logarithms per uniform, which GCC folds.
// Run: build/bench/random_bench
#include <benchmark/benchmark.h>

#include <random>

#include "sim/random.h"

namespace bridgenav::sim {
namespace {

void BM_SimNormal(benchmark::State& state) {
  std::mt19937_64 gen(1);
  Normal normal(0.0, 1.0);
  for (auto _ : state) benchmark::DoNotOptimize(normal(gen));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SimNormal);

void BM_StdNormal(benchmark::State& state) {
  std::mt19937_64 gen(1);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (auto _ : state) benchmark::DoNotOptimize(normal(gen));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_StdNormal);

}  // namespace
}  // namespace bridgenav::sim
