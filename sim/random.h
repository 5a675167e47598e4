// Seeding of the simulator's random streams. Each noise component draws from
// its own std::mt19937_64 whose seed is derived from the user seed and a
// fixed stream identifier, so adding or disabling one component never changes
// the numbers of another (and the same seed always gives the same output).
//
// The distributions are written here, not taken from <random>: the standard
// fixes the engines' sequences but not the distributions' algorithms, so
// std::normal_distribution gives other numbers under another standard
// library, and under clang libstdc++'s generate_canonical evaluates two long
// double logarithms per draw that GCC folds (5x slower normals). Unit and
// Normal below use the arithmetic of libstdc++ 12, so every drive and record
// simulated before they replaced <random>'s is unchanged, bit for bit.
#ifndef BRIDGENAV_SIM_RANDOM_H_
#define BRIDGENAV_SIM_RANDOM_H_

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace bridgenav::sim {

// SplitMix64 finaliser (Steele, Lea, Flood 2014, "Fast splittable
// pseudorandom number generators"), used only to decorrelate seeds.
inline uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Generator for stream `stream` of user seed `seed`.
inline std::mt19937_64 MakeStream(uint64_t seed, uint64_t stream) {
  return std::mt19937_64(SplitMix64(SplitMix64(seed) ^ SplitMix64(stream + 0x51ULL)));
}

// Uniform on [0, 1): one draw of a 64-bit engine rounded to double over 2^64,
// or two draws of a 32-bit one, (g1 + g2 2^32) / 2^64; a value that rounds
// to 1 gives the largest double below 1.
template <typename Engine>
double Unit(Engine& gen) {
  static_assert(Engine::min() == 0 && (Engine::max() == std::numeric_limits<uint64_t>::max() ||
                                       Engine::max() == std::numeric_limits<uint32_t>::max()),
                "Unit needs a full-range 32- or 64-bit engine (std::mt19937_64, std::mt19937)");
  constexpr double kTwo64 = 18446744073709551616.0;
  double u;
  if constexpr (Engine::max() == std::numeric_limits<uint64_t>::max()) {
    u = static_cast<double>(gen()) / kTwo64;
  } else {
    double sum = static_cast<double>(gen());
    sum += static_cast<double>(gen()) * 4294967296.0;  // 2^32
    u = sum / kTwo64;
  }
  return u < 1.0 ? u : std::nextafter(1.0, 0.0);
}

// Uniform on [a, b).
class Uniform {
 public:
  Uniform(double a, double b) : a_(a), b_(b) {}
  template <typename Engine>
  double operator()(Engine& gen) {
    return Unit(gen) * (b_ - a_) + a_;
  }

 private:
  double a_, b_;
};

// Normal(mean, stddev) by Marsaglia's polar method: a point drawn uniformly
// in the unit disc (x, y), r2 = x^2 + y^2, gives the two independent standard
// normals x m and y m, m = sqrt(-2 ln(r2) / r2); y m is returned first and
// x m on the next call.
class Normal {
 public:
  explicit Normal(double mean = 0.0, double stddev = 1.0) : mean_(mean), stddev_(stddev) {}
  template <typename Engine>
  double operator()(Engine& gen) {
    double z;
    if (saved_available_) {
      saved_available_ = false;
      z = saved_;
    } else {
      double x, y, r2;
      do {
        x = 2.0 * Unit(gen) - 1.0;
        y = 2.0 * Unit(gen) - 1.0;
        r2 = x * x + y * y;
      } while (r2 > 1.0 || r2 == 0.0);
      const double m = std::sqrt(-2.0 * std::log(r2) / r2);
      saved_ = x * m;
      saved_available_ = true;
      z = y * m;
    }
    return z * stddev_ + mean_;
  }
  // Forgets the cached second value (as std::normal_distribution::reset).
  void reset() { saved_available_ = false; }

 private:
  double mean_, stddev_;
  double saved_ = 0.0;
  bool saved_available_ = false;
};

}  // namespace bridgenav::sim

#endif  // BRIDGENAV_SIM_RANDOM_H_
