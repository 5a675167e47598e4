// Monte Carlo covariance of the IMU factor's delta (issue 9): the simulated
// drive's ideal IMU (with constant biases, factor_test_data.h) corrupted
// kRuns times by the simulator's error model with white gyro and
// accelerometer noise only (sim/imu_error_model.h: micro-iBB-like densities,
// no quantisation, no turn-on or coloured bias), each record propagated by
// PropagateImuSegment from the true state over a 1 s segment and a 10 s
// segment whose end splits an IMU interval. With x_j the truth,
// e = Minus(x_j, xhat_j)[0:9] must have the covariance seg.Q, and the
// factor's whitened residual at the truth covariance I:
//  - per diagonal, sum(e_i^2) / Q_ii ~ chi-square(kRuns) (zero mean: the
//    noise-free propagation is the truth): inside its two-sided 99.9 % band
//    (Bonferroni: <= 0.9 % over the 9 diagonals of a segment);
//  - the mean NEES of the residual, ~ chi-square(9 kRuns) / kRuns: inside
//    its 99.9 % band around 9;
//  - the whitened sample covariance off the diagonal (correlations the
//    factor must carry, e.g. velocity - attitude through the specific
//    force): each |C_ij| < 4 / sqrt(kRuns) (p = 6e-5 each, 0.2 % over 36);
//  - the sample mean of each component within 4 standard errors.
// Chi-square quantiles by the Wilson-Hilferty approximation (relative error
// below 1e-4 for >= 1000 degrees of freedom; Johnson, Kotz & Balakrishnan
// 1994, sec. 18.5).
#include <cmath>
#include <cstdio>
#include <vector>

#include <ceres/autodiff_cost_function.h>
#include <gtest/gtest.h>

#include "core/error_state_model.h"
#include "factors/imu_factor.h"
#include "sim/imu_error_model.h"
#include "tests/factors/factor_test_data.h"

namespace bridgenav::factors {
namespace {

constexpr int kRuns = 2000;
constexpr double kZ999 = 3.2905;  // two-sided 99.9 % normal quantile

// Quantile of chi-square(k) at the normal quantile z (Wilson-Hilferty).
double ChiSquareQuantile(double k, double z) {
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3);
}

sim::ImuErrorProfile WhiteNoiseOnly() {
  const sim::ImuErrorProfile micro = sim::MicroIbbLikeProfile();
  sim::ImuErrorProfile p = sim::ZeroImuErrorProfile();
  p.quantization_mode = sim::QuantizationMode::kNone;
  p.gyro.white_noise = micro.gyro.white_noise;
  p.accel.white_noise = micro.accel.white_noise;
  return p;
}

struct Moments {
  Eigen::Matrix<double, 9, 1> sum = Eigen::Matrix<double, 9, 1>::Zero();
  NavMatrix sum_sq = NavMatrix::Zero();       // of e
  NavMatrix sum_sq_white = NavMatrix::Zero(); // of the residual
  double nees_sum = 0.0;
};

TEST(ImuFactorStatTest, MonteCarloCovarianceOfTheDeltaIsQ) {
  const sim::ImuErrorProfile profile = WhiteNoiseOnly();
  ASSERT_TRUE(profile.Validate().ok());
  const NoisePsd qc = ContinuousNoisePsd(sim::TrueNoiseModel(profile));
  // The documented conversion: PSD = density^2 (core/error_state_model.h).
  ASSERT_DOUBLE_EQ(qc[kNoiseGyro], profile.gyro.white_noise * profile.gyro.white_noise);
  ASSERT_DOUBLE_EQ(qc[kNoiseAccel], profile.accel.white_noise * profile.accel.white_noise);

  const sim::SimulatedTruth truth = testing::TestDrive(12.0, sim::DefaultScenarioT0());
  const std::vector<ImuSample> clean =
      testing::WithBiases(truth.ideal_imu, testing::TestGyroBias(), testing::TestAccelBias());
  const NavState<double> x_i = testing::BiasedTruth(truth, 200);  // t0 + 1 s
  const std::vector<double> ends = {x_i.t + 1.0, x_i.t + 10.0025};
  ImuIncrement<double> no_history;
  no_history.dt = 0.0;

  // The truth at t_j and Q: the noise-free segment (it equals the simulated
  // truth to round-off, imu_factor_test.cc).
  std::vector<ImuSegment> reference;
  for (double t_j : ends) {
    auto seg = PropagateImuSegment(x_i, no_history, clean.data(), clean.data() + clean.size(),
                                   t_j, qc, 0.1);
    ASSERT_TRUE(seg.ok()) << seg.status().message();
    reference.push_back(*seg);
  }

  const sim::ImuErrorModel model(profile);
  std::vector<Moments> m(ends.size());
  NodeBlocks bi;
  SetNodeBlocks(x_i, &bi);
  const double zero[3] = {0, 0, 0};
  for (int run = 0; run < kRuns; ++run) {
    const std::vector<ImuSample> noisy = model.Corrupt(clean, 5000 + run);
    for (size_t s = 0; s < ends.size(); ++s) {
      auto seg = PropagateImuSegment(x_i, no_history, noisy.data(), noisy.data() + noisy.size(),
                                     ends[s], qc, 0.1);
      ASSERT_TRUE(seg.ok()) << seg.status().message();
      const NavState<double>& x_j = reference[s].xhat_j;
      const Eigen::Matrix<double, 9, 1> e = Minus(x_j, seg->xhat_j).head<9>();
      NodeBlocks bj;
      SetNodeBlocks(x_j, &bj);
      ceres::AutoDiffCostFunction<ImuFactor, 9, 3, 3, 4, 3, 3, 3, 3, 3, 3, 4> f(
          new ImuFactor(&*seg));
      const double* params[] = {bi.lla, bi.v, bi.q, bi.bg, bi.ba, zero, zero,
                                bj.lla, bj.v, bj.q};
      Eigen::Matrix<double, 9, 1> r;
      ASSERT_TRUE(f.Evaluate(params, r.data(), nullptr));
      m[s].sum += e;
      m[s].sum_sq += e * e.transpose();
      m[s].sum_sq_white += r * r.transpose();
      m[s].nees_sum += r.squaredNorm();
    }
  }

  const double lo = ChiSquareQuantile(kRuns, -kZ999) / kRuns;
  const double hi = ChiSquareQuantile(kRuns, kZ999) / kRuns;
  const double nees_lo = ChiSquareQuantile(9.0 * kRuns, -kZ999) / kRuns;
  const double nees_hi = ChiSquareQuantile(9.0 * kRuns, kZ999) / kRuns;
  const double corr_max = 4.0 / std::sqrt(static_cast<double>(kRuns));
  for (size_t s = 0; s < ends.size(); ++s) {
    SCOPED_TRACE(::testing::Message() << "segment " << ends[s] - x_i.t << " s");
    const NavMatrix& Q = reference[s].Q;
    const NavMatrix C = m[s].sum_sq / kRuns;
    std::printf("segment %.4f s: sample variance / Q (band [%.3f, %.3f]):", ends[s] - x_i.t, lo,
                hi);
    for (int i = 0; i < 9; ++i) {
      const double ratio = C(i, i) / Q(i, i);
      std::printf(" %.3f", ratio);
      EXPECT_GT(ratio, lo) << "component " << i;
      EXPECT_LT(ratio, hi) << "component " << i;
      const double mean = m[s].sum[i] / kRuns;
      EXPECT_LT(std::abs(mean), 4.0 * std::sqrt(Q(i, i) / kRuns)) << "component " << i;
    }
    const double nees = m[s].nees_sum / kRuns;
    std::printf("\n  NEES %.3f (band [%.3f, %.3f])\n", nees, nees_lo, nees_hi);
    EXPECT_GT(nees, nees_lo);
    EXPECT_LT(nees, nees_hi);
    const NavMatrix W = m[s].sum_sq_white / kRuns;
    double worst = 0.0;
    for (int i = 0; i < 9; ++i) {
      for (int j = 0; j < i; ++j) {
        worst = std::max(worst, std::abs(W(i, j)));
        EXPECT_LT(std::abs(W(i, j)), corr_max) << i << ", " << j;
      }
    }
    std::printf("  largest whitened off-diagonal %.4f (limit %.4f)\n", worst, corr_max);
  }
}

}  // namespace
}  // namespace bridgenav::factors
