#include "sim/random.h"

#include <cmath>
#include <cstdint>
#include <random>

#include <gtest/gtest.h>

namespace bridgenav::sim {
namespace {

// The simulator's distributions replaced <random>'s without changing a drive:
// under libstdc++ (GCC's standard library, which clang uses on Debian too)
// they give the same doubles, bit for bit, on both engine widths.
#ifdef __GLIBCXX__
template <typename Engine>
void ExpectSameAsLibstdcxx(uint64_t seed) {
  Engine a(seed), b(seed);
  Normal mine(0.0, 1.0), scaled(-2.5, 0.3);
  std::normal_distribution<double> theirs(0.0, 1.0), theirs_scaled(-2.5, 0.3);
  Uniform u(-0.04, 0.04);
  std::uniform_real_distribution<double> theirs_u(-0.04, 0.04);
  int mismatches = 0;
  for (int i = 0; i < 300000; ++i) {
    // Interleaved, so the cached second normal is exercised across calls.
    mismatches += mine(a) != theirs(b);
    mismatches += scaled(a) != theirs_scaled(b);
    mismatches += u(a) != theirs_u(b);
    mismatches += Unit(a) != std::generate_canonical<double, 64>(b);
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(a(), b()) << "the engines were advanced differently";
}

TEST(RandomTest, NormalAndUniformGiveLibstdcxxsNumbersOnA64BitEngine) {
  ExpectSameAsLibstdcxx<std::mt19937_64>(12345);
}

TEST(RandomTest, NormalAndUniformGiveLibstdcxxsNumbersOnA32BitEngine) {
  ExpectSameAsLibstdcxx<std::mt19937>(77);
}
#endif

// An engine that always returns its maximum.
struct TopEngine {
  static constexpr uint64_t min() { return 0; }
  static constexpr uint64_t max() { return ~uint64_t{0}; }
  uint64_t operator()() { return ~uint64_t{0}; }
};

TEST(RandomTest, NormalMomentsAndUnitRange) {
  std::mt19937_64 gen(2026);
  Normal n(1.5, 2.0);
  const int count = 400000;
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < count; ++i) {
    const double x = n(gen);
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / count, var = sum2 / count - mean * mean;
  // Standard errors: 2 / sqrt(4e5) = 0.0032 on the mean, 4 sqrt(2 / 4e5) = 0.0089 on
  // the variance; 5 of them.
  EXPECT_NEAR(mean, 1.5, 0.016);
  EXPECT_NEAR(var, 4.0, 0.045);
  // A draw of 2^64 - 1 rounds to 2^64: the largest double below 1, not 1.
  TopEngine top;
  EXPECT_EQ(Unit(top), std::nextafter(1.0, 0.0));
}

}  // namespace
}  // namespace bridgenav::sim
