#include "identification/gm_acf_fit.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "identification/autocovariance.h"
#include "tests/identification/reference_data.h"
#include "sim/random.h"

namespace bridgenav::identification {
namespace {

using testing::IdentReferenceAvailable;
using testing::LoadReferenceSignal;
using testing::ReferenceValues;

double RelErr(double a, double b) { return std::abs(a - b) / std::abs(b); }

double Sse(const std::vector<double>& acov, double dt, int lo, int hi, double s2, double beta) {
  long double sse = 0.0L;
  for (int k = lo; k <= hi; ++k) {
    const long double r = s2 * std::exp(-beta * k * dt) - acov[k];
    sse += r * r;
  }
  return static_cast<double>(sse);
}

// scipy curve_fit (MINPACK LM) of s2 exp(-b tau) over lags 1..1000 and
// 1..5000 of the biased and unbiased autocovariance of y, dt = 0.005 s.
// Lags 1..1000: measured agreement 1e-11; asserted 1e-6 (task).
// Lags 1..5000: the cost is flat along a valley there and curve_fit stopped
// on its step tolerance before the optimum: our point differs by 2.4e-6 in
// beta and has a LOWER sum of squares (5.369446710860e-6 vs ...1149e-6) with a
// gradient 1e5 times smaller. Asserted: within 5e-6 and SSE(ours) <= SSE(ref).
TEST(GmAcfFitTest, LeastSquaresMatchesCurveFit) {
  if (!IdentReferenceAvailable()) GTEST_SKIP() << "ident_reference data absent";
  const std::vector<double>& y = LoadReferenceSignal().y;
  for (const bool unbiased : {false, true}) {
    AutocovarianceOptions opt;
    opt.normalization = unbiased ? AcovNormalization::kUnbiased : AcovNormalization::kBiased;
    const auto acov = Autocovariance(y, 5000, opt);
    ASSERT_TRUE(acov.ok());
    for (const int lag_max : {1000, 5000}) {
      const std::string key = std::string("y.acf_fit(adjusted=") + (unbiased ? "True" : "False") +
                              ",lags 1.." + std::to_string(lag_max) + ",curve_fit LM).sigma2,beta";
      const auto ref = ReferenceValues(key);
      ASSERT_EQ(ref.size(), 2u) << key;
      GmAcfLsqOptions lsq;
      lsq.lag_min = 1;
      lsq.lag_max = lag_max;
      const auto fit = FitGmAcfLeastSquares(*acov, 0.005, lsq);
      ASSERT_TRUE(fit.ok()) << fit.status().message();
      const double tol = lag_max == 1000 ? 1e-6 : 5e-6;
      EXPECT_LT(RelErr(fit->sigma2, ref[0]), tol) << key;
      EXPECT_LT(RelErr(fit->beta_per_s, ref[1]), tol) << key;
      EXPECT_LE(Sse(*acov, 0.005, 1, lag_max, fit->sigma2, fit->beta_per_s),
                Sse(*acov, 0.005, 1, lag_max, ref[0], ref[1]) * (1.0 + 1e-12))
          << key;  // 1e-12: the two optima tie to rounding on lags 1..1000
      EXPECT_DOUBLE_EQ(fit->tc_s, 1.0 / fit->beta_per_s);
      EXPECT_EQ(fit->lag_min, 1);
      EXPECT_EQ(fit->lag_max, lag_max);
      EXPECT_EQ(fit->method, "acf_lsq");
    }
  }
}

// At a least-squares optimum the gradient of the cost vanishes: checked
// relative to the data energy times the parameter scale (1e-10: LM stops at a
// relative step of 1e-14; a premature stop leaves ~1e-6 or more).
void ExpectStationary(const std::vector<double>& acov, double dt, int lo, int hi,
                      const GmAcfFit& fit) {
  double g0 = 0, g1 = 0, scale = 0;
  for (int k = lo; k <= hi; ++k) {
    const double t = k * dt, e = std::exp(-fit.beta_per_s * t);
    const double res = fit.sigma2 * e - acov[k];
    g0 += e * res;
    g1 += -fit.sigma2 * t * e * res;
    scale += acov[k] * acov[k];
  }
  EXPECT_LT(std::abs(g0 * fit.sigma2) / scale, 1e-10);
  EXPECT_LT(std::abs(g1 * fit.beta_per_s) / scale, 1e-10);
}

// Noise-free check: on an exact exponential the fit returns the generating
// parameters to rounding, from a start (log-linear fit) that is also exact, and
// from a deliberately perturbed curve.
TEST(GmAcfFitTest, LeastSquaresExactOnExactExponential) {
  const double s2 = 3e-5, beta = 0.37, dt = 0.01;
  std::vector<double> acov(2001);
  for (size_t k = 0; k < acov.size(); ++k) acov[k] = s2 * std::exp(-beta * k * dt);
  // White noise adds only to lag 0, which the window excludes.
  acov[0] += 1e-3;
  GmAcfLsqOptions opt;
  opt.lag_min = 1;
  opt.lag_max = 2000;
  const auto fit = FitGmAcfLeastSquares(acov, dt, opt);
  ASSERT_TRUE(fit.ok());
  EXPECT_LT(RelErr(fit->sigma2, s2), 1e-12);
  EXPECT_LT(RelErr(fit->beta_per_s, beta), 1e-12);
  EXPECT_LT(fit->rms_residual, 1e-18);
  // A non-exponential tail (second component) makes the start inexact: LM
  // must still reach a stationary point, where the gradient vanishes.
  for (size_t k = 0; k < acov.size(); ++k) acov[k] += 1e-5 * std::exp(-0.02 * k * dt);
  const auto fit2 = FitGmAcfLeastSquares(acov, dt, opt);
  ASSERT_TRUE(fit2.ok());
  ExpectStationary(acov, dt, 1, 2000, *fit2);
  // An iteration budget too small to converge is an error, not a silent answer.
  ASSERT_GT(fit2->iterations, 1);
  GmAcfLsqOptions one_step = opt;
  one_step.max_iterations = 1;
  EXPECT_FALSE(FitGmAcfLeastSquares(acov, dt, one_step).ok());
  // Noise making the first lags negative (strong white noise, short record):
  // no log-linear start exists; the grid start must still lead to the optimum.
  acov[1] = -2e-5;
  acov[2] = -1e-5;
  const auto fit3 = FitGmAcfLeastSquares(acov, dt, opt);
  ASSERT_TRUE(fit3.ok()) << fit3.status().message();
  ExpectStationary(acov, dt, 1, 2000, *fit3);
  EXPECT_LT(RelErr(fit3->beta_per_s, fit2->beta_per_s), 0.2);  // two lags of 2000 moved
}

// 1/e point on an exact exponential sampled at dt: the linear interpolation
// between lags brackets Tc, error <= (dt^2 beta / 8)-ish curvature term;
// with Tc = 2.7 s, dt = 0.01 s the relative error is < 1e-5.
TEST(GmAcfFitTest, OneOverEOnExactExponential) {
  const double s2 = 2.0, beta = 1.0 / 2.7, dt = 0.01, white = 0.5;
  std::vector<double> acov(1000);
  for (size_t k = 0; k < acov.size(); ++k) acov[k] = s2 * std::exp(-beta * k * dt);
  const auto fit0 = FitGmAcfOneOverE(acov, dt, 0);
  ASSERT_TRUE(fit0.ok());
  EXPECT_LT(RelErr(fit0->beta_per_s, beta), 1e-5);
  EXPECT_DOUBLE_EQ(fit0->sigma2, s2);
  EXPECT_EQ(fit0->method, "acf_1e");
  // White noise at lag 0: the textbook reading is biased, the reference-lag-1
  // reading is not.
  acov[0] += white;
  const auto biased = FitGmAcfOneOverE(acov, dt, 0);
  const auto lag1 = FitGmAcfOneOverE(acov, dt, 1);
  ASSERT_TRUE(biased.ok() && lag1.ok());
  EXPECT_GT(RelErr(biased->beta_per_s, beta), 0.05);
  EXPECT_LT(RelErr(lag1->beta_per_s, beta), 1e-5);
  EXPECT_LT(RelErr(lag1->sigma2, s2), 1e-5);
  // Too few lags to reach the 1/e point.
  acov.resize(100);
  EXPECT_FALSE(FitGmAcfOneOverE(acov, dt, 0).ok());
}

// Simulated 1GMP (exact discretisation, eq. 11): phi = exp(-beta dt),
// x_k = phi x_{k-1} + sqrt(sigma2 (1 - phi^2)) w_k. beta T = 2000.
// Sampling std of the ACF-based beta (Bartlett's formula for AR(1) at the lag
// where rho = 1/e, var(rho) ~ (1 - 3 e^-2)/(beta T), and d beta / beta =
// e d rho): 2.1 / sqrt(beta T) = 4.7%; the LS fit over 0.1..2 Tc is no worse.
// Bound: 4 sigma = 19%. sigma2 = R(0) has relative std ~ sqrt(2/(beta T))
// = 3.2% (Bartlett, integral of rho^2 = 1/(2 beta) per unit time); bound 4x.
TEST(GmAcfFitTest, RecoversSimulatedGaussMarkov) {
  const double beta = 0.5, sigma2 = 4e-4, dt = 0.01, t_total = 4000.0;
  const int n = static_cast<int>(t_total / dt);
  const double phi = std::exp(-beta * dt);
  std::mt19937_64 gen(99);
  bridgenav::sim::Normal normal;
  std::vector<double> x(n);
  double state = std::sqrt(sigma2) * normal(gen);  // stationary start
  const double drive = std::sqrt(sigma2 * (1.0 - phi * phi));
  for (int i = 0; i < n; ++i) {
    state = phi * state + drive * normal(gen);
    x[i] = state;
  }
  const int max_lag = static_cast<int>(4.0 / (beta * dt));
  const auto acov = Autocovariance(x, max_lag);
  ASSERT_TRUE(acov.ok());
  const double tol_beta = 4.0 * 2.1 / std::sqrt(beta * t_total);
  const double tol_s2 = 4.0 * std::sqrt(2.0 / (beta * t_total));
  const auto e = FitGmAcfOneOverE(*acov, dt);
  ASSERT_TRUE(e.ok()) << e.status().message();
  EXPECT_LT(RelErr(e->beta_per_s, beta), tol_beta);
  EXPECT_LT(RelErr(e->sigma2, sigma2), tol_s2);
  GmAcfLsqOptions opt;
  opt.lag_min = 1;
  opt.lag_max = static_cast<int>(2.0 / (beta * dt));
  const auto ls = FitGmAcfLeastSquares(*acov, dt, opt);
  ASSERT_TRUE(ls.ok()) << ls.status().message();
  EXPECT_LT(RelErr(ls->beta_per_s, beta), tol_beta);
  EXPECT_LT(RelErr(ls->sigma2, sigma2), tol_s2);
}

TEST(GmAcfFitTest, RejectsBadArguments) {
  const std::vector<double> acov = {1.0, 0.5, 0.25, 0.125};
  GmAcfLsqOptions opt;
  opt.lag_min = 1;
  opt.lag_max = 4;  // beyond the lags
  EXPECT_FALSE(FitGmAcfLeastSquares(acov, 0.1, opt).ok());
  opt.lag_max = 1;  // a single lag
  EXPECT_FALSE(FitGmAcfLeastSquares(acov, 0.1, opt).ok());
  opt.lag_max = 3;
  EXPECT_FALSE(FitGmAcfLeastSquares(acov, 0.0, opt).ok());
  EXPECT_TRUE(FitGmAcfLeastSquares(acov, 0.1, opt).ok());
  EXPECT_FALSE(FitGmAcfLeastSquares({1.0, -0.5, -0.25, 0.1}, 0.1, opt).ok());
  EXPECT_FALSE(FitGmAcfOneOverE(acov, -1.0).ok());
  EXPECT_FALSE(FitGmAcfOneOverE({-1.0, 0.5}, 0.1).ok());
  EXPECT_FALSE(FitGmAcfOneOverE(acov, 0.1, 3).ok());
}

}  // namespace
}  // namespace bridgenav::identification
