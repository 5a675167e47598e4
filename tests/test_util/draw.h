// Random vectors for tests, drawn in a fixed order. The arguments of a
// function call are unsequenced in C++, so Eigen::Vector3d(d(gen), d(gen),
// d(gen)) leaves the order of the three draws to the compiler: GCC and
// clang build different vectors from the same seed. Draw3 draws x, then y,
// then z.
#ifndef BRIDGENAV_TESTS_TEST_UTIL_DRAW_H_
#define BRIDGENAV_TESTS_TEST_UTIL_DRAW_H_

#include <Eigen/Core>

namespace bridgenav::testing {

template <typename Dist, typename Engine>
Eigen::Vector3d Draw3(Dist& dist, Engine& gen) {
  const double x = dist(gen);
  const double y = dist(gen);
  const double z = dist(gen);
  return Eigen::Vector3d(x, y, z);
}

}  // namespace bridgenav::testing

#endif  // BRIDGENAV_TESTS_TEST_UTIL_DRAW_H_
