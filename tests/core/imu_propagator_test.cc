// ImuPropagator: the gap regression of issue 6 with its exact input, time
// consistency, interval splitting at arbitrary times, bias correction and
// 1GMP decay, streaming and in-memory sources.
#include "core/imu_propagator.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/earth.h"
#include "core/io/readers.h"
#include "core/trajectory_tools.h"
#include "core/units.h"
#include "tests/core/io_test_util.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav {
namespace {

using ::bridgenav::testing::TempDir;
using io::testing::WriteText;

NavState<double> StartAt(double t) {
  NavState<double> x;
  x.t = t;
  x.lla = Eigen::Vector3d(DegToRad(45.0), DegToRad(-73.0), 100.0);
  return x;
}

// The input: 200 rows at 5 ms, a 1 s jump, 200 rows, all with
// dt_s = 0.005 and zero increments (free fall: the IMU senses nothing).
std::string GapFile(const std::string& dir) {
  std::string text =
      "t_gps_s,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dvel_x_mps,dvel_y_mps,dvel_z_mps\n";
  char line[128];
  for (int k = 1; k <= 200; ++k) {
    std::snprintf(line, sizeof(line), "%.3f,0.005,0,0,0,0,0,0\n", 0.005 * k);
    text += line;
  }
  for (int k = 1; k <= 200; ++k) {
    std::snprintf(line, sizeof(line), "%.3f,0.005,0,0,0,0,0,0\n", 2.0 + 0.005 * k);
    text += line;
  }
  return WriteText(dir, "gap.csv", text);
}

// At t = 3 s a free-falling IMU started at rest has v_up = -g t: every second
// of the span is integrated (before the fix, 2.005 s: -19.66 m/s).
TEST(ImuPropagatorTest, GapIsBridgedSoImuTimeMatchesTheTimeStamps) {
  const TempDir tmp("bridgenav_prop");
  const std::string path = GapFile(tmp.path());
  auto imu = io::ReadImuCsv(path);
  ASSERT_TRUE(imu.ok()) << imu.status().message();
  EXPECT_EQ(imu->stats.gaps, 1);
  ImuPropagatorStats stats;
  auto nav = RunFreeInertial(StartAt(0.0), imu->samples, &stats);
  ASSERT_TRUE(nav.ok()) << nav.status().message();
  EXPECT_EQ(stats.gaps_bridged, 1);
  // (1.0, 2.0]: from the last sample before the jump to the start of the
  // first interval after it.
  EXPECT_NEAR(stats.bridged_s, 1.0, 1e-9);
  EXPECT_EQ(stats.samples, 400);
  const NavState<double>& end = nav->back().state;
  EXPECT_DOUBLE_EQ(end.t, 3.0);
  // Gravity changes by 3e-5 m/s^2 over the 44 m fall: -g t to 1e-3 m/s.
  const double g = NormalGravity(DegToRad(45.0), 100.0);
  EXPECT_NEAR(end.v_n.z(), -g * 3.0, 1e-3);
  EXPECT_NEAR(end.v_n.z(), -29.42, 0.01);
  // The position follows -g t^2 / 2 (44.1 m): to 2 cm (gravity falls with
  // height by 1.4e-4 m/s^2 over the drop).
  EXPECT_NEAR(end.lla.z() - 100.0, -0.5 * g * 9.0, 0.02);

  // The streaming reader gives the same samples and the same result.
  auto stream = io::OpenImuCsvStream(path);
  ASSERT_TRUE(stream.ok()) << stream.status().message();
  auto nav2 = RunFreeInertial(StartAt(0.0), stream->get());
  ASSERT_TRUE(nav2.ok()) << nav2.status().message();
  ASSERT_EQ(nav2->size(), nav->size());
  EXPECT_EQ(nav2->back().state.v_n, end.v_n);
}

TEST(ImuPropagatorTest, OverlappingIntervalIsAnErrorInReaderAndPropagator) {
  const TempDir tmp("bridgenav_prop");
  const std::string& dir = tmp.path();
  const std::string path = WriteText(
      dir, "overlap.csv",
      "t_gps_s,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dvel_x_mps,dvel_y_mps,dvel_z_mps\n"
      "0.005,0.005,0,0,0,0,0,0\n"
      "0.010,0.005,0,0,0,0,0,0\n"
      "0.012,0.005,0,0,0,0,0,0\n");
  auto imu = io::ReadImuCsv(path);
  ASSERT_FALSE(imu.ok());
  EXPECT_NE(imu.status().message().find("overlap.csv:4: field 'dt_s'"), std::string::npos)
      << imu.status().message();

  std::vector<ImuSample> samples(3);
  for (int k = 0; k < 3; ++k) {
    samples[k].t = 0.005 * (k + 1);
    samples[k].dt = 0.005;
  }
  samples[2].t = 0.012;  // 2 ms after the previous sample, dt 5 ms
  auto nav = RunFreeInertial(StartAt(0.0), samples);
  ASSERT_FALSE(nav.ok());
  EXPECT_NE(nav.status().message().find("overlaps the previous sample"), std::string::npos);
}

// A mismatch inside the tolerance (round-off of printed time stamps) is not a
// gap; one just above it is bridged.
TEST(ImuPropagatorTest, ToleranceSeparatesRoundOffFromGaps) {
  std::vector<ImuSample> samples(4);
  for (int k = 0; k < 4; ++k) {
    samples[k].t = 0.005 * (k + 1);
    samples[k].dt = 0.005;
  }
  samples[1].t += 0.9 * ImuIntervalTolerance(0.005);  // late, within tolerance
  samples[2].t += 0.9 * ImuIntervalTolerance(0.005);  // consistent with [1]
  samples[3].t += 0.9 * ImuIntervalTolerance(0.005) + 2e-5;  // 20 us beyond
  ImuPropagatorStats stats;
  auto nav = RunFreeInertial(StartAt(0.0), samples, &stats);
  ASSERT_TRUE(nav.ok()) << nav.status().message();
  EXPECT_EQ(stats.gaps_bridged, 1);
  EXPECT_NEAR(stats.bridged_s, 2e-5, 1e-12);
  EXPECT_NEAR(stats.max_mismatch_s, 0.9 * ImuIntervalTolerance(0.005), 1e-12);
}

// Constant rates: splitting intervals at arbitrary times (GNSS epochs)
// reproduces the unsplit integration. Turning at 10 deg/s and accelerating;
// the coning/sculling history scales with the interval (mechanization.h), so
// the split and unsplit paths agree to round-off-level terms.
TEST(ImuPropagatorTest, PropagateToSplitsIntervalsConsistently) {
  std::vector<ImuSample> samples;
  for (int k = 1; k <= 2000; ++k) {  // 10 s at 200 Hz
    ImuSample s;
    s.t = 100.0 + 0.005 * k;
    s.dt = 0.005;
    s.dtheta = Eigen::Vector3d(0.0, 0.0, DegToRad(10.0)) * s.dt;
    s.dvel = Eigen::Vector3d(0.5, 1.0, 9.81) * s.dt;
    samples.push_back(s);
  }
  VectorImuSource a_src(samples), b_src(samples);
  ImuPropagator a(StartAt(100.0), &a_src), b(StartAt(100.0), &b_src);
  // a: sample by sample; b: to 1 Hz and 3.3 Hz epochs between the samples.
  while (a.Step().value()) {
  }
  for (double t = 100.0; t < 110.0; t += 0.3031) {
    ASSERT_TRUE(b.PropagateTo(t).value());
    EXPECT_DOUBLE_EQ(b.state().t, t);
  }
  ASSERT_TRUE(b.PropagateTo(110.0).value());
  EXPECT_GT(b.stats().splits, 30);
  EXPECT_DOUBLE_EQ(b.state().t, a.state().t);
  const ErrorState d = Minus(b.state(), a.state());
  // 10 s of motion (5 m/s^2 over 100 m): splitting changes the discrete
  // coning/sculling sums only at second order in dt: well below 1 mm.
  EXPECT_LT(d.segment<3>(kPos).norm(), 1e-4);
  EXPECT_LT(d.segment<3>(kVel).norm(), 1e-5);
  EXPECT_LT(d.segment<3>(kAtt).norm(), 1e-8);
  // Propagating beyond the data returns false, backwards is an error.
  EXPECT_FALSE(b.PropagateTo(111.0).value());
  EXPECT_FALSE(b.PropagateTo(50.0).ok());
}

// The propagator removes the state's biases from the increments: a stationary
// IMU with a gyro bias and an accel bias stays put when the state carries
// them, and the 1GMP bias mean decays as exp(-beta t).
TEST(ImuPropagatorTest, BiasCorrectionAndGaussMarkovDecay) {
  NavState<double> x0 = StartAt(0.0);
  x0.bg = Eigen::Vector3d(DegToRad(0.5), -DegToRad(0.2), DegToRad(0.3));
  x0.ba = Eigen::Vector3d(0.2, -0.1, 0.3);
  const NavState<double> still = x0;
  ImuIncrement<double> zero;
  const ImuIncrement<double> ideal = InverseStrapdownStep(still, zero, still, 0.01);
  std::vector<ImuSample> samples;
  for (int k = 1; k <= 6000; ++k) {  // 60 s at 100 Hz
    ImuSample s;
    s.t = 0.01 * k;
    s.dt = 0.01;
    s.dtheta = ideal.dtheta + x0.bg * s.dt;
    s.dvel = ideal.dvel + x0.ba * s.dt;
    samples.push_back(s);
  }
  auto nav = RunFreeInertial(x0, samples);
  ASSERT_TRUE(nav.ok());
  // Exact compensation: the stationary solution holds to round-off (< 1 mm).
  EXPECT_LT(Minus(nav->back().state, x0).segment<3>(kPos).norm(), 1e-3);
  EXPECT_EQ(nav->back().state.bg, x0.bg);  // beta = 0: constant

  ImuPropagatorOptions opt;
  opt.bias_decay.gyro_beta_per_s = Eigen::Vector3d::Constant(0.01);
  opt.bias_decay.accel_beta_per_s = Eigen::Vector3d::Constant(0.02);
  VectorImuSource src(samples);
  ImuPropagator p(x0, &src, opt);
  ASSERT_TRUE(p.PropagateTo(50.0).value());
  // A product of 5000 step factors: round-off ~5000 x 1.1e-16 relative.
  EXPECT_NEAR(p.state().bg.x(), x0.bg.x() * std::exp(-0.01 * 50.0), 1e-12 * x0.bg.x());
  EXPECT_NEAR(p.state().ba.z(), x0.ba.z() * std::exp(-0.02 * 50.0), 1e-12 * x0.ba.z());
}

}  // namespace
}  // namespace bridgenav
