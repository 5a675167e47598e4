// Joint estimation of the 1GMP parameters: on a simulated drive whose IMU
// biases are 1GMPs with a known correlation time, the offline refinement
// started with beta 3x too large moves beta toward the truth (EM steps,
// estimation/window_smoother.h). The direction and a fraction of the
// distance are asserted, at a fixed seed.
#include <cmath>

#include <gtest/gtest.h>

#include "core/units.h"
#include "tests/estimation/smoother_test_util.h"

namespace bridgenav::estimation {
namespace {

// Coloured biases that dominate the white noise (gyro 0.05 deg/s, accel
// 5 mg, correlation time 30 s: 23 correlation times in the 11.6-minute
// freeway drive), small turn-on biases, good GNSS (0.3 m white, 2 cm/s).
sim::ImuErrorProfile StrongGaussMarkov() {
  sim::ImuErrorProfile p = sim::ZeroImuErrorProfile();
  p.quantization_mode = sim::QuantizationMode::kNone;
  p.gyro.white_noise = DegToRad(0.005);
  p.accel.white_noise = MilliGToMps2(0.05);
  p.gyro.gm_sigma.setConstant(DegToRad(0.05));
  p.accel.gm_sigma.setConstant(MilliGToMps2(5.0));
  p.gyro.gm_tc_s.setConstant(30.0);
  p.accel.gm_tc_s.setConstant(30.0);
  return p;
}

TEST(SmootherParametersTest, BetaStartedThreeTimesOffMovesTowardTheTruth) {
  const sim::ImuErrorProfile imu = StrongGaussMarkov();
  sim::GnssErrorProfile gp = sim::ZeroGnssErrorProfile();
  gp.white_sigma_m = Eigen::Vector3d(0.3, 0.3, 0.5);
  gp.vel_white_sigma_mps = Eigen::Vector3d::Constant(0.02);
  const sim::SimulationResult r = sim::RunSimulation(sim::FreewayV1Scenario(), imu, gp, 11);
  const ImuNoiseModel truth = sim::TrueNoiseModel(imu);
  ImuNoiseModel start = truth;
  for (auto* triad : {&start.gyro, &start.accel}) {
    for (AxisNoiseModel& a : *triad) a.gm_beta_per_s *= 3.0;
  }
  SmoothedNavigationOptions o =
      DriveOptions(Solution::kEkf, Backend::kFullSmoother, start, imu, gp);
  o.nav.filter.gnss_std.position_std_m = 0.3;
  o.nav.filter.gnss_std.vertical_std_ratio = 1.7;
  o.nav.filter.gnss_std.velocity_std_mps = 0.02;
  o.smoother.gnss_std = o.nav.filter.gnss_std;
  o.smoother.log_beta_prior_sd = 2.0;  // a vague prior: the data must move beta
  o.smoother.em_iterations = 6;
  o.smoother.max_relinearizations = 7;
  o.smoother.compute_covariance = false;
  o.smoother.max_solver_time_s = 300.0;  // not the limit here (a loaded CI machine)
  const DriveRun run = RunDrive(o, r.imu, r.gnss.data.samples);
  ASSERT_EQ(run.summary.smoothed, 1) << run.windows[0].reason;
  const WindowResult& w = run.windows[0];
  double mean_log_ratio = 0.0, gyro_mean_log_ratio = 0.0;
  int toward = 0;
  for (int a = 0; a < 6; ++a) {
    const double beta_true = 1.0 / 30.0;
    const double ratio = w.beta_refined[a] / beta_true;
    std::printf("axis %d: beta start %.4f, refined %.4f, truth %.4f 1/s (refined/truth %.2f)\n",
                a, w.beta_identified[a], w.beta_refined[a], beta_true, ratio);
    mean_log_ratio += std::log(ratio) / 6.0;
    if (a < 3) gyro_mean_log_ratio += std::log(ratio) / 3.0;
    const bool horizontal_accel = a == 3 || a == 4;
    if (horizontal_accel) {
      EXPECT_LT(std::abs(std::log(ratio / 3.0)), std::log(1.25)) << "axis " << a;
    } else if (std::log(ratio) < std::log(3.0)) {
      ++toward;
    }
  }
  std::printf("mean log(refined / truth) %.3f (start log 3 = %.3f)\n", mean_log_ratio,
              std::log(3.0));
  // Seed 11 (E-step over every transition, estimation/chain_covariance.h),
  // Huber loss at 2 sigma (the default): gyro 1.03, 1.23, 1.82 x the truth,
  // accel z 1.12: these four move toward the truth, the gyros more than half
  // way on average (in log beta). The horizontal accelerometer axes' biases
  // hide behind roll, pitch and the turn-on constants, so the data hardly
  // move their beta: 3.51 and 3.48 x the truth from 3 (with the loss at
  // 1 sigma, 2.90 and 2.95); asserted within 1.25x of the start either way.
  // All axes: mean log ratio 0.575 of 1.099 (0.512 at 1 sigma).
  EXPECT_EQ(toward, 4);
  EXPECT_LT(gyro_mean_log_ratio, 0.5 * std::log(3.0));
  EXPECT_LT(mean_log_ratio, 0.65 * std::log(3.0));
}

}  // namespace
}  // namespace bridgenav::estimation
