#include "identification/autocovariance.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tests/identification/reference_data.h"
#include "sim/random.h"

namespace bridgenav::identification {
namespace {

using testing::IdentReferenceAvailable;
using testing::LoadReferenceSignal;
using testing::ReferenceValues;

double RelErr(double a, double b) { return std::abs(a - b) / std::abs(b); }

// statsmodels acovf on the demeaned y at lags 0, 1, 200, 1000. Tolerance
// 1e-12 relative (task): the long double direct sums are exact to ~1e-18 and
// the FFT path carries ~ eps * log2(nfft) * r_0 / r_k < 1e-13 relative here
// (r_k / r_0 >= 0.38 at these lags).
TEST(AutocovarianceTest, MatchesStatsmodelsAcovfBiasedAndUnbiased) {
  if (!IdentReferenceAvailable()) GTEST_SKIP() << "ident_reference data absent";
  const std::vector<double>& y = LoadReferenceSignal().y;
  ASSERT_EQ(y.size(), 100000u);
  const int lags[] = {0, 1, 200, 1000};
  for (const bool unbiased : {false, true}) {
    const std::vector<double> ref = ReferenceValues(
        unbiased ? "y.acovf(adjusted=True)[lags 0,1,200,1000]"
                 : "y.acovf(adjusted=False)[lags 0,1,200,1000]");
    ASSERT_EQ(ref.size(), 4u);
    for (const AcovAlgorithm algo : {AcovAlgorithm::kDirect, AcovAlgorithm::kFft}) {
      AutocovarianceOptions opt;
      opt.normalization = unbiased ? AcovNormalization::kUnbiased : AcovNormalization::kBiased;
      opt.algorithm = algo;
      const auto r = Autocovariance(y, 1000, opt);
      ASSERT_TRUE(r.ok()) << r.status().message();
      ASSERT_EQ(r->size(), 1001u);
      for (int i = 0; i < 4; ++i) {
        EXPECT_LT(RelErr((*r)[lags[i]], ref[i]), 1e-12)
            << "lag " << lags[i] << " unbiased " << unbiased << " fft "
            << (algo == AcovAlgorithm::kFft);
      }
    }
  }
}

// The variance of y (ddof=0) from the reference equals r_0.
TEST(AutocovarianceTest, LagZeroIsVariance) {
  if (!IdentReferenceAvailable()) GTEST_SKIP() << "ident_reference data absent";
  const auto mv = ReferenceValues("signal.x_ar.mean_var(ddof=0)");
  ASSERT_EQ(mv.size(), 2u);
  const auto r = Autocovariance(LoadReferenceSignal().x_ar, 0);
  ASSERT_TRUE(r.ok());
  EXPECT_LT(RelErr((*r)[0], mv[1]), 1e-12);
}

// FFT and direct paths agree on an odd-length series with a large mean (the
// demeaning is exercised) at every lag; 1e-12 of r_0 absolute is ~ 1e4 eps,
// far above the FFT rounding (~ eps log2 n) and far below any real defect.
TEST(AutocovarianceTest, FftEqualsDirectAtAllLags) {
  std::mt19937_64 gen(7);
  bridgenav::sim::Normal normal;
  std::vector<double> x(12345);
  double state = 0.0;
  for (double& v : x) {
    state = 0.98 * state + normal(gen);
    v = 100.0 + state;
  }
  const int max_lag = 300;
  for (const auto norm : {AcovNormalization::kBiased, AcovNormalization::kUnbiased}) {
    AutocovarianceOptions direct{norm, AcovAlgorithm::kDirect, true};
    AutocovarianceOptions fft{norm, AcovAlgorithm::kFft, true};
    const auto a = Autocovariance(x, max_lag, direct);
    const auto b = Autocovariance(x, max_lag, fft);
    ASSERT_TRUE(a.ok() && b.ok());
    for (int k = 0; k <= max_lag; ++k) {
      EXPECT_NEAR((*a)[k], (*b)[k], 1e-12 * (*a)[0]) << "lag " << k;
    }
  }
}

// Hand-computable case: x = [1, 2, 3, 4], mean 2.5, z = [-1.5, -0.5, 0.5, 1.5].
// Lag products: s0 = 5, s1 = 0.75 - 0.25 + 0.75 = 1.25, s2 = -0.75 - 0.75 = -1.5,
// s3 = -2.25.
TEST(AutocovarianceTest, SmallExactCase) {
  const std::vector<double> x = {1, 2, 3, 4};
  const auto biased = Autocovariance(x, 3);
  ASSERT_TRUE(biased.ok());
  EXPECT_DOUBLE_EQ((*biased)[0], 5.0 / 4);
  EXPECT_DOUBLE_EQ((*biased)[1], 1.25 / 4);
  EXPECT_DOUBLE_EQ((*biased)[2], -1.5 / 4);
  EXPECT_DOUBLE_EQ((*biased)[3], -2.25 / 4);
  AutocovarianceOptions opt;
  opt.normalization = AcovNormalization::kUnbiased;
  opt.algorithm = AcovAlgorithm::kFft;
  const auto unbiased = Autocovariance(x, 3, opt);
  ASSERT_TRUE(unbiased.ok());
  EXPECT_NEAR((*unbiased)[0], 5.0 / 4, 1e-15);
  EXPECT_NEAR((*unbiased)[1], 1.25 / 3, 1e-15);
  EXPECT_NEAR((*unbiased)[2], -1.5 / 2, 1e-15);
  EXPECT_NEAR((*unbiased)[3], -2.25 / 1, 1e-15);
  AutocovarianceOptions raw;
  raw.demean = false;
  const auto no_demean = Autocovariance(x, 1, raw);
  ASSERT_TRUE(no_demean.ok());
  EXPECT_DOUBLE_EQ((*no_demean)[0], 30.0 / 4);
  EXPECT_DOUBLE_EQ((*no_demean)[1], 20.0 / 4);
}

TEST(AutocovarianceTest, RejectsBadArguments) {
  const std::vector<double> x = {1, 2, 3};
  EXPECT_FALSE(Autocovariance(x, 3).ok());   // max_lag >= N
  EXPECT_FALSE(Autocovariance(x, -1).ok());
  EXPECT_FALSE(Autocovariance({1.0}, 0).ok());
  EXPECT_FALSE(Autocovariance({1.0, NAN, 2.0}, 1).ok());
  EXPECT_FALSE(Autocorrelation({0.0, 0.0}).ok());
  const auto rho = Autocorrelation({2.0, 1.0, -0.5});
  ASSERT_TRUE(rho.ok());
  EXPECT_DOUBLE_EQ((*rho)[1], 0.5);
  EXPECT_DOUBLE_EQ((*rho)[2], -0.25);
}

}  // namespace
}  // namespace bridgenav::identification
