// Test data of the factor tests: a short simulated drive (ideal 200 Hz IMU
// from sim/truth.h, at latitude ~0.6 rad and ~20 m/s, turning and climbing),
// the same IMU with constant biases added (the raw record an IMU with those
// biases gives), and random non-trivial states and error vectors drawn with
// fixed seeds.
#ifndef BRIDGENAV_TESTS_FACTORS_FACTOR_TEST_DATA_H_
#define BRIDGENAV_TESTS_FACTORS_FACTOR_TEST_DATA_H_

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "core/nav_state.h"
#include "core/rotation.h"
#include "core/types.h"
#include "core/units.h"
#include "sim/motion_profile.h"
#include "sim/scenarios.h"
#include "sim/truth.h"
#include "sim/random.h"
#include "tests/test_util/draw.h"

namespace bridgenav::factors::testing {

// Biases of the test IMU (gyro ~0.1 deg/s, accelerometer ~10 mg): the
// segment's linearization point carries them, so the bias correction of the
// propagation is exercised.
inline Eigen::Vector3d TestGyroBias() { return Eigen::Vector3d(1.5e-3, -2.0e-3, 1.0e-3); }
inline Eigen::Vector3d TestAccelBias() { return Eigen::Vector3d(0.08, -0.12, 0.10); }

// `duration_s` of driving at 20-24 m/s: cruise, a 30 deg right turn at
// 10 deg/s (with the roll of the lateral acceleration), a 4 % climb while
// accelerating, and a left turn. t0: GPS time (DefaultScenarioT0 for the
// real magnitude of GPS seconds, ~1.2e9 s).
inline sim::SimulatedTruth TestDrive(double duration_s, double t0_gps_s) {
  sim::MotionProfileBuilder b(DegToRad(40.0), 20.0);
  b.Cruise(0.7).TurnAtRate(DegToRad(30.0), DegToRad(10.0)).Climb(0.04, 2.0)
      .Accelerate(24.0, 2.5).TurnAtRate(DegToRad(-45.0), DegToRad(12.0));
  while (b.time_s() < duration_s + 0.5) b.Cruise(1.0);
  sim::TruthOptions o;
  o.imu_rate_hz = 200.0;
  o.t0_gps_s = t0_gps_s;
  o.start_lla = Eigen::Vector3d(0.6, DegToRad(-73.55), 230.0);
  return sim::GenerateTruth(b.Build(/*roll_per_lateral_accel=*/0.01), o);
}

// The raw record of an IMU with biases bg, ba measuring the ideal record.
inline std::vector<ImuSample> WithBiases(const std::vector<ImuSample>& ideal,
                                         const Eigen::Vector3d& bg, const Eigen::Vector3d& ba) {
  std::vector<ImuSample> raw = ideal;
  for (ImuSample& s : raw) {
    s.dtheta += bg * s.dt;
    s.dvel += ba * s.dt;
  }
  return raw;
}

// The truth at sample k with the test biases (the state the bias-corrected
// propagation of WithBiases(ideal) starts from).
inline NavState<double> BiasedTruth(const sim::SimulatedTruth& truth, size_t k) {
  NavState<double> x = truth.states[k];
  x.bg = TestGyroBias();
  x.ba = TestAccelBias();
  return x;
}

// Error vector with N(0, sigma_i^2) components.
inline ErrorState RandomError(const ErrorState& sigma, std::mt19937* gen) {
  bridgenav::sim::Normal n01;
  ErrorState e;
  for (int i = 0; i < kErrorStateDim; ++i) e[i] = sigma[i] * n01(*gen);
  return e;
}

// Error sigmas of a smoother node after some time without GNSS: metres,
// decimetres per second, a few mrad, and bias errors of the size of the
// biases.
inline ErrorState NodeErrorSigma() {
  ErrorState s;
  s << 3.0, 3.0, 2.0, 0.2, 0.2, 0.1, 3e-3, 3e-3, 1e-2, 5e-4, 5e-4, 5e-4, 0.03, 0.03, 0.03;
  return s;
}

// A random state at latitude lat_rad (+-0.05 rad), ~20 m/s in a random
// direction, any heading, roll and pitch of a few degrees, biases as above
// scaled by random factors.
inline NavState<double> RandomState(double lat_rad, std::mt19937* gen) {
  bridgenav::sim::Uniform u(-1.0, 1.0);
  NavState<double> x;
  x.t = 1000.0;
  // One draw per statement or through Draw3: the order is fixed.
  const Eigen::Vector3d dlla = bridgenav::testing::Draw3(u, *gen);
  x.lla = Eigen::Vector3d(lat_rad + 0.05 * dlla.x(), DegToRad(-73.5) + 0.1 * dlla.y(),
                          200.0 + 100.0 * dlla.z());
  const double course = M_PI * u(*gen);
  x.v_n = Eigen::Vector3d(20.0 * std::sin(course), 20.0 * std::cos(course), 0.5 * u(*gen));
  const Eigen::Vector3d datt = bridgenav::testing::Draw3(u, *gen);
  x.q_nb = AttitudeToQnb(DegToRad(5.0) * datt.x(), DegToRad(5.0) * datt.y(),
                         course + DegToRad(3.0) * datt.z() + (course < 0 ? 2.0 * M_PI : 0.0));
  x.bg = TestGyroBias().cwiseProduct(bridgenav::testing::Draw3(u, *gen)) * 2.0;
  x.ba = TestAccelBias().cwiseProduct(bridgenav::testing::Draw3(u, *gen)) * 2.0;
  return x;
}

}  // namespace bridgenav::factors::testing

#endif  // BRIDGENAV_TESTS_FACTORS_FACTOR_TEST_DATA_H_
