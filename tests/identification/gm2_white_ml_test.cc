#include "identification/gm2_white_ml.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/units.h"
#include "identification/gm_white_ml.h"
#include "sim/random.h"

namespace bridgenav::identification {
namespace {

std::vector<double> RandomSeries(int n, uint64_t seed) {
  std::mt19937_64 gen(seed);
  bridgenav::sim::Normal normal(0.0, 1.0);
  std::vector<double> z(n);
  for (double& v : z) v = normal(gen);
  return z;
}

// With one component the block Kalman filter is the ARMA(1,1) innovations
// likelihood of gm_white_ml.h (two derivations, equal to rounding).
TEST(GmSumWhiteBlock, OneComponentEqualsArma11Innovations) {
  const std::vector<double> z = RandomSeries(500, 11);
  for (int64_t m : {1, 7, 40, 360}) {
    for (double v2 : {0.0, 0.3, 50.0}) {
      const double s2 = 1.7, beta = 0.02, dt = 0.05;
      const BlockMeanAutocovariance g = GmWhiteBlockMeanAutocovariance(s2, beta, v2, dt, m);
      const double arma = Arma11ExactLogLikelihood(z, g.gamma0, g.gamma1, g.pole);
      const double kf = GmSumWhiteBlockLogLikelihood(z, {{s2, beta}}, v2, dt, m);
      EXPECT_NEAR(kf, arma, 1e-10 * std::fabs(arma)) << "m " << m << " v2 " << v2;
    }
  }
}

// Two components against the dense Gaussian likelihood of the block means,
// whose covariance is the sum of the two block-mean autocovariances.
TEST(GmSumWhiteBlock, TwoComponentsEqualDenseGaussian) {
  const int n = 300;
  const std::vector<double> z = RandomSeries(n, 12);
  const double dt = 0.01;
  for (int64_t m : {1, 5, 64}) {
    const GmComponent a{2.0, 0.01}, b{0.5, 3.0};
    const double v2 = 4.0;
    const BlockMeanAutocovariance ga = GmWhiteBlockMeanAutocovariance(a.sigma2, a.beta_per_s,
                                                                      v2, dt, m);
    const BlockMeanAutocovariance gb =
        GmWhiteBlockMeanAutocovariance(b.sigma2, b.beta_per_s, 0.0, dt, m);
    auto gamma = [&](int h) {
      if (h == 0) return ga.gamma0 + gb.gamma0;
      return ga.gamma1 * std::pow(ga.pole, h - 1) + gb.gamma1 * std::pow(gb.pole, h - 1);
    };
    Eigen::MatrixXd cov(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) cov(i, j) = gamma(std::abs(i - j));
    }
    Eigen::LLT<Eigen::MatrixXd> llt(cov);
    ASSERT_EQ(llt.info(), Eigen::Success);
    const Eigen::Map<const Eigen::VectorXd> zv(z.data(), n);
    const double logdet = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
    const double dense = -0.5 * (n * std::log(2.0 * kPi) + logdet + zv.dot(llt.solve(zv)));
    const double kf = GmSumWhiteBlockLogLikelihood(z, {a, b}, v2, dt, m);
    EXPECT_NEAR(kf, dense, 1e-10 * std::fabs(dense)) << "m " << m;
  }
  EXPECT_EQ(GmSumWhiteBlockLogLikelihood(z, {}, 1.0, dt, 1),
            -std::numeric_limits<double>::infinity());
  EXPECT_EQ(GmSumWhiteBlockLogLikelihood(z, {{1.0, -1.0}}, 1.0, dt, 1),
            -std::numeric_limits<double>::infinity());
}

// A record with two separable components (2 h at 200 Hz, seed 5):
// 0.020 deg/s at Tc 60 s and 0.030 deg/s at 3 s, white 0.03 deg/s/sqrt(Hz)
// (the micro-iBB-like gyro white noise). Two components are selected (the
// likelihood-ratio statistic is 39 on this record, the BIC threshold
// 2 ln(4000) = 16.6) and the fast one (2400 correlation times) is recovered
// within 20%; the slow one trades variance with it (within a factor 2).
// (The micro-iBB-like profile's own pair, 0.006 deg/s at 20 s beside
// 0.010 deg/s at 1700 s, is much harder to separate in 2 h: the selection
// rates are in gm2_white_ml_stat_test.cc.)
TEST(TwoGmWhiteMl, SelectsTwoComponentsAndRecoversTheFastOne) {
  const double dt = 0.005;
  std::mt19937_64 gen(5);
  bridgenav::sim::Normal normal(0.0, 1.0);
  const double s1 = DegToRad(0.020), tc1 = 60.0, s2 = DegToRad(0.030), tc2 = 3.0;
  const double white = DegToRad(0.03) / std::sqrt(dt);
  const double p1 = std::exp(-dt / tc1), p2 = std::exp(-dt / tc2);
  double x1 = s1 * normal(gen), x2 = s2 * normal(gen);
  std::vector<double> y(1440000);
  for (double& v : y) {
    x1 = p1 * x1 + s1 * std::sqrt(1 - p1 * p1) * normal(gen);
    x2 = p2 * x2 + s2 * std::sqrt(1 - p2 * p2) * normal(gen);
    v = x1 + x2 + white * normal(gen);
  }
  auto r = FitTwoGaussMarkovWhiteMl(y, dt);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_TRUE(r->two_selected);
  EXPECT_GT(r->lr_statistic, 2.0 * std::log(4000.0));
  EXPECT_NEAR(r->fast.beta_per_s * tc2, 1.0, 0.2);
  EXPECT_NEAR(std::sqrt(r->fast.sigma2) / s2, 1.0, 0.2);
  EXPECT_GT(r->slow.beta_per_s * tc1, 0.5);
  EXPECT_LT(r->slow.beta_per_s * tc1, 2.0);
  EXPECT_NEAR(r->sigma_v / white, 1.0, 0.1);
  // Wald intervals: above the noise-free bounds sqrt(2 / (beta T)) of 2400
  // fast and 120 slow correlation times (0.029, 0.13), which the white
  // noise, the 1.8 s block means (0.6 of the fast Tc) and the trade between
  // the components widen: over 20 such records the spread of ln beta is
  // 0.15 (fast) and 0.42 (slow) (gm2_white_ml_stat_test.cc); here within a
  // factor 2.5 of those. The fast sigma is better determined than its beta.
  ASSERT_TRUE(r->has_intervals);
  EXPECT_GT(r->se_log_beta_fast, std::sqrt(2.0 / 2400.0));
  EXPECT_GT(r->se_log_beta_slow, std::sqrt(2.0 / 120.0));
  EXPECT_GT(r->se_log_beta_fast, 0.15 / 2.5);
  EXPECT_LT(r->se_log_beta_fast, 0.15 * 2.5);
  EXPECT_GT(r->se_log_beta_slow, 0.42 / 2.5);
  EXPECT_LT(r->se_log_beta_slow, 0.42 * 2.5);
  EXPECT_GT(r->se_log_sigma_fast, 0.0);
  EXPECT_LT(r->se_log_sigma_fast, r->se_log_beta_fast);
  EXPECT_GT(r->se_log_sigma_slow, 0.0);
  std::printf("se(ln beta) slow %.3f fast %.3f, se(ln sigma) slow %.3f fast %.3f\n",
              r->se_log_beta_slow, r->se_log_beta_fast, r->se_log_sigma_slow,
              r->se_log_sigma_fast);
  RecordProperty("fast_beta_over_truth", std::to_string(r->fast.beta_per_s * tc2));
  RecordProperty("slow_beta_over_truth", std::to_string(r->slow.beta_per_s * tc1));
}

TEST(TwoGmWhiteMl, BadInputGivesStatus) {
  std::vector<double> y(100, 0.0);
  EXPECT_FALSE(FitTwoGaussMarkovWhiteMl(y, 0.01).ok());
  std::vector<double> y2 = RandomSeries(20000, 3);
  EXPECT_FALSE(FitTwoGaussMarkovWhiteMl(y2, 0.0).ok());
  y2[5] = std::nan("");
  auto bad = FitTwoGaussMarkovWhiteMl(y2, 0.01);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("y[5]"), std::string::npos);
}

}  // namespace
}  // namespace bridgenav::identification
