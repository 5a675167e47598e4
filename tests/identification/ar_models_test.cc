#include "identification/ar_models.h"

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "identification/series_ops.h"
#include "tests/identification/reference_data.h"
#include "sim/random.h"

namespace bridgenav::identification {
namespace {

using testing::IdentReferenceAvailable;
using testing::LoadReferenceSignal;
using testing::ReferenceValues;

double RelErr(double a, double b) { return std::abs(a - b) / std::abs(b); }

const std::vector<double>& Series(const std::string& name) {
  const auto& s = LoadReferenceSignal();
  return name == "y" ? s.y : s.x_ar;
}

// Compares coefficients and noise variance with a reference vector
// [a_1..a_p, sigma2] whose coefficients carry `sign` (+1 statsmodels, -1
// the `spectrum` package's polynomial). Elementwise relative error, except
// when `normwise`: then max_k |a_k - ref_k| / max_k |ref_k|, the usual relative
// error of a solution vector, used for spectrum's aryule (see the test).
void ExpectMatches(const ArModel& m, const std::vector<double>& ref, double sign, double tol,
                   double noise_scale, bool normwise, const std::string& what) {
  ASSERT_EQ(ref.size(), m.a.size() + 1) << what;
  double ref_norm = 0.0;
  for (size_t k = 0; k < m.a.size(); ++k) ref_norm = std::max(ref_norm, std::abs(ref[k]));
  for (size_t k = 0; k < m.a.size(); ++k) {
    const double err = std::abs(m.a[k] - sign * ref[k]);
    EXPECT_LT(err / (normwise ? ref_norm : std::abs(ref[k])), tol) << what << ": a_" << k + 1;
  }
  EXPECT_LT(RelErr(m.noise_variance * noise_scale, ref.back()), tol) << what << ": noise variance";
}

struct RefCase {
  ArMethod method;
  BurgNoiseVariance burg;
  std::string key_suffix;  // after "<series>.p<order>."
  double sign;
  bool spectrum_scaled;    // spectrum modcovar P = forward + backward SSE
  bool normwise;
};

// All AR(1) and AR(4) reference values of ref_results.json (statsmodels
// 0.13.5 and the `spectrum` package) to 1e-9 relative (the task's bound).
// Measured worst elementwise errors: 6.5e-10 (x_ar AR(4) YW, a_3 = 9.7e-4),
// all others <= 2e-11. spectrum's aryule on x_ar AR(4) differs from
// statsmodels' own Yule-Walker by 6.4e-9 on a_3 (the two tools disagree; the
// normal equations have condition ~1e7, a_1 ~ 1 beside a_2..a_4 ~ 1e-3), so
// that one is compared normwise (measured 8.7e-12).
TEST(ArModelsTest, ReproducesReferenceCoefficientsAndNoiseVariances) {
  if (!IdentReferenceAvailable()) GTEST_SKIP() << "ident_reference data absent";
  const std::vector<RefCase> cases = {
      {ArMethod::kYuleWalker, BurgNoiseVariance::kForwardBackwardSse,
       "statsmodels.yule_walker(method='mle').rho,sigma2", 1.0, false, false},
      {ArMethod::kYuleWalker, BurgNoiseVariance::kForwardBackwardSse,
       "spectrum.aryule(norm='biased').a,P", -1.0, false, true},
      {ArMethod::kYuleWalkerUnbiased, BurgNoiseVariance::kForwardBackwardSse,
       "statsmodels.yule_walker(method='adjusted').rho,sigma2", 1.0, false, false},
      {ArMethod::kBurg, BurgNoiseVariance::kForwardBackwardSse, "statsmodels.burg.rho,sigma2", 1.0,
       false, false},
      {ArMethod::kBurg, BurgNoiseVariance::kReflectionProduct, "spectrum.arburg.a,P", -1.0, false, false},
      {ArMethod::kModifiedCovariance, BurgNoiseVariance::kForwardBackwardSse,
       "spectrum.modcovar(fwd-bwd LS).a,P", -1.0, true, false},
  };
  for (const std::string series : {"y", "x_ar"}) {
    const std::vector<double>& x = Series(series);
    ASSERT_EQ(x.size(), 100000u);
    for (const int p : {1, 4}) {
      for (const RefCase& c : cases) {
        const std::string key = series + ".p" + std::to_string(p) + "." + c.key_suffix;
        const std::vector<double> ref = ReferenceValues(key);
        ASSERT_FALSE(ref.empty()) << key;
        ArOptions opt;
        opt.burg_noise_variance = c.burg;
        const auto m = FitAr(x, p, c.method, opt);
        ASSERT_TRUE(m.ok()) << key << ": " << m.status().message();
        const double scale = c.spectrum_scaled ? 2.0 * (x.size() - p) : 1.0;
        ExpectMatches(*m, ref, c.sign, 1e-9, scale, c.normwise, key);
      }
    }
  }
}

// README table and the closed form of modified covariance at order 1.
TEST(ArModelsTest, OrderOneClosedFormsAndReadmeValues) {
  if (!IdentReferenceAvailable()) GTEST_SKIP() << "ident_reference data absent";
  const std::vector<double>& x = Series("x_ar");
  const auto mcov = FitAr(x, 1, ArMethod::kModifiedCovariance);
  const auto burg = FitAr(x, 1, ArMethod::kBurg);
  ASSERT_TRUE(mcov.ok() && burg.ok());
  const auto closed = ReferenceValues("x_ar.p1.numpy_closed_form_modcov.a,e");
  EXPECT_LT(RelErr(mcov->a[0], closed[0]), 1e-12);
  EXPECT_LT(RelErr(mcov->noise_variance, closed[1]), 1e-9);
  // At order 1 Burg's reflection coefficient equals the modified-covariance
  // solution (README); both are the same ratio of sums, up to rounding.
  EXPECT_LT(RelErr(burg->a[0], mcov->a[0]), 1e-13);
  EXPECT_LT(RelErr(burg->noise_variance, mcov->noise_variance), 1e-11);
  ArOptions octave;
  octave.burg_noise_variance = BurgNoiseVariance::kReflectionProduct;
  const auto burg_octave = FitAr(x, 1, ArMethod::kBurg, octave);
  ASSERT_TRUE(burg_octave.ok());
  EXPECT_LT(RelErr(burg_octave->noise_variance, 1.0073787380607217e-6), 1e-9);
}

// x_ar.GM_from_*: [beta, Tc, sigma2gm, qc] and the same for y, dt = 0.005 s.
TEST(ArModelsTest, GaussMarkovMappingMatchesReference) {
  if (!IdentReferenceAvailable()) GTEST_SKIP() << "ident_reference data absent";
  const double dt = 0.005;
  const std::vector<std::pair<std::string, ArMethod>> methods = {
      {"GM_from_YW(mle)", ArMethod::kYuleWalker},
      {"GM_from_Burg(statsmodels)", ArMethod::kBurg},
      {"GM_from_modcov", ArMethod::kModifiedCovariance}};
  for (const std::string series : {"y", "x_ar"}) {
    for (const auto& [name, method] : methods) {
      const std::string key = series + "." + name + ".beta,Tc,sigma2gm,qc";
      const auto ref = ReferenceValues(key);
      ASSERT_EQ(ref.size(), 4u) << key;
      const auto gm = GaussMarkovByAr1(Series(series), dt, method);
      ASSERT_TRUE(gm.ok()) << gm.status().message();
      // beta = -ln(a1)/dt amplifies the relative error of a1 by
      // 1/|ln a1| = 1/(beta dt) ~ 1300 on x_ar; with a1 reproduced to ~1e-15
      // the mapped values stay well inside 1e-9.
      EXPECT_LT(RelErr(gm->beta_per_s, ref[0]), 1e-9) << key;
      EXPECT_LT(RelErr(gm->tc_s, ref[1]), 1e-9) << key;
      EXPECT_LT(RelErr(gm->sigma2, ref[2]), 1e-9) << key;
      EXPECT_LT(RelErr(gm->qc, ref[3]), 1e-9) << key;
      EXPECT_DOUBLE_EQ(gm->dt_s, dt);
    }
  }
  // README: beta on x_ar, YW 0.1512173605104577, Burg/modcov 0.1503027069616677.
  const auto yw = GaussMarkovByAr1(Series("x_ar"), dt, ArMethod::kYuleWalker);
  ASSERT_TRUE(yw.ok());
  EXPECT_LT(RelErr(yw->beta_per_s, 0.1512173605104577), 1e-9);
}

// Simulated AR(2), a = (1.5, -0.7), N = 200000. The asymptotic covariance of
// any of the three (asymptotically efficient) estimators is Gamma^{-1} sigma^2/N;
// for AR(2) each coefficient has variance (1 - a_2^2)/N (Box, Jenkins &
// Reinsel, sec. 7.2.1). Bound: 4 standard deviations, 4 sqrt(0.51/N) = 6.4e-3.
// The noise variance estimate has relative std sqrt(2/N) = 3.2e-3; bound 4x.
TEST(ArModelsTest, RecoversSimulatedAr2WithinAsymptoticBounds) {
  const double a1 = 1.5, a2 = -0.7, sigma = 0.3;
  const int n = 200000, burn_in = 1000;
  std::mt19937_64 gen(20240613);
  bridgenav::sim::Normal normal(0.0, sigma);
  std::vector<double> x(n);
  double z1 = 0.0, z2 = 0.0;
  for (int i = -burn_in; i < n; ++i) {
    const double z = a1 * z1 + a2 * z2 + normal(gen);
    z2 = z1;
    z1 = z;
    if (i >= 0) x[i] = z + 5.0;  // offset: the fit demeans
  }
  const double tol_a = 4.0 * std::sqrt((1.0 - a2 * a2) / n);
  const double tol_s2 = 4.0 * std::sqrt(2.0 / n);
  for (const ArMethod m : {ArMethod::kYuleWalker, ArMethod::kYuleWalkerUnbiased, ArMethod::kBurg,
                           ArMethod::kModifiedCovariance}) {
    const auto fit = FitAr(x, 2, m);
    ASSERT_TRUE(fit.ok()) << fit.status().message();
    EXPECT_NEAR(fit->a[0], a1, tol_a) << ArMethodName(m);
    EXPECT_NEAR(fit->a[1], a2, tol_a) << ArMethodName(m);
    EXPECT_NEAR(fit->noise_variance / (sigma * sigma), 1.0, tol_s2) << ArMethodName(m);
    EXPECT_EQ(fit->n, n);
    EXPECT_EQ(fit->order(), 2);
  }
  // Order selection: BIC is consistent and picks p = 2 (the AR(3) gain in
  // N ln sigma2 is ~ chi2(1), far below ln N = 12.2).
  for (const ArMethod m : {ArMethod::kYuleWalker, ArMethod::kBurg, ArMethod::kModifiedCovariance}) {
    const auto bic = SelectArOrder(x, 6, m, OrderCriterion::kBic);
    ASSERT_TRUE(bic.ok()) << bic.status().message();
    EXPECT_EQ(bic->best_order, 2) << ArMethodName(m);
    ASSERT_EQ(bic->criterion.size(), 7u);
    // AIC never prefers an underfitted model here: the AR(1) deficit is huge.
    const auto aic = SelectArOrder(x, 6, m, OrderCriterion::kAic);
    ASSERT_TRUE(aic.ok());
    EXPECT_GE(aic->best_order, 2) << ArMethodName(m);
  }
}

// Levinson-Durbin on the exact autocovariance of an AR(1) (r_k = phi^k) gives
// a = (phi, 0, 0), k = (phi, 0, 0), error variance (1, 1 - phi^2, ...).
TEST(ArModelsTest, LevinsonOnExactAr1Autocovariance) {
  const double phi = 0.8;
  const auto lev = LevinsonDurbin({1.0, phi, phi * phi, phi * phi * phi});
  ASSERT_TRUE(lev.ok());
  EXPECT_NEAR(lev->a[0], phi, 1e-15);
  EXPECT_NEAR(lev->a[1], 0.0, 1e-15);
  EXPECT_NEAR(lev->a[2], 0.0, 1e-15);
  EXPECT_NEAR(lev->reflection[0], phi, 1e-15);
  EXPECT_NEAR(lev->error_variance[1], 1.0 - phi * phi, 1e-15);
  EXPECT_NEAR(lev->error_variance[3], 1.0 - phi * phi, 1e-15);
  EXPECT_FALSE(LevinsonDurbin({1.0, 1.5}).ok());  // not positive definite
  EXPECT_FALSE(LevinsonDurbin({0.0, 0.0}).ok());
}

TEST(ArModelsTest, GaussMarkovMappingFormulasAndInvalidPoles) {
  ArModel ar;
  ar.a = {0.99};
  ar.noise_variance = 2e-6;
  const double dt = 0.01;
  const auto gm = GaussMarkovFromAr1(ar, dt);
  ASSERT_TRUE(gm.ok());
  EXPECT_NEAR(gm->beta_per_s, -std::log(0.99) / dt, 1e-14);  // eq. 17
  EXPECT_NEAR(gm->tc_s, 1.0 / gm->beta_per_s, 1e-12);
  EXPECT_NEAR(gm->sigma2, 2e-6 / (1.0 - 0.99 * 0.99), 1e-16);  // eq. 12
  EXPECT_DOUBLE_EQ(gm->driving_noise_variance, 2e-6);
  EXPECT_NEAR(gm->qc, 2.0 * gm->beta_per_s * gm->sigma2, 1e-18);
  for (const double bad : {0.0, -0.3, 1.0, 1.2}) {
    ar.a = {bad};
    EXPECT_FALSE(GaussMarkovFromAr1(ar, dt).ok()) << bad;
  }
  ar.a = {0.5};
  EXPECT_FALSE(GaussMarkovFromAr1(ar, 0.0).ok());
  ar.a = {0.5, 0.1};
  EXPECT_FALSE(GaussMarkovFromAr1(ar, dt).ok());
  // White noise alone: a_1 ~ 0 -> may be slightly negative -> must not give NaN.
  std::mt19937_64 gen(3);
  bridgenav::sim::Normal normal;
  std::vector<double> w(5000);
  for (double& v : w) v = normal(gen);
  const auto r = GaussMarkovByAr1(w, dt, ArMethod::kBurg);
  if (r.ok()) {
    EXPECT_TRUE(std::isfinite(r->beta_per_s));
  } else {
    EXPECT_NE(r.status().message().find("outside (0, 1)"), std::string::npos);
  }
}

TEST(ArModelsTest, RejectsBadInput) {
  EXPECT_FALSE(FitAr({1, 2, 3, 4, 5}, 0, ArMethod::kBurg).ok());
  EXPECT_FALSE(FitAr({1, 2, 3}, 1, ArMethod::kBurg).ok());  // too short
  EXPECT_FALSE(FitAr({2, 2, 2, 2, 2, 2}, 1, ArMethod::kYuleWalker).ok());  // constant
  EXPECT_FALSE(FitAr({1, 2, NAN, 4, 5, 6}, 1, ArMethod::kModifiedCovariance).ok());
  EXPECT_TRUE(ParseArMethod("burg").ok());
  EXPECT_EQ(*ParseArMethod("mcov"), ArMethod::kModifiedCovariance);
  EXPECT_FALSE(ParseArMethod("foo").ok());
  const auto blocks = BlockMeans({1, 2, 3, 4, 5, 6, 7}, 3);
  ASSERT_TRUE(blocks.ok());
  ASSERT_EQ(blocks->size(), 2u);
  EXPECT_DOUBLE_EQ((*blocks)[0], 2.0);
  EXPECT_DOUBLE_EQ((*blocks)[1], 5.0);
  EXPECT_FALSE(BlockMeans({1, 2}, 3).ok());
  EXPECT_FALSE(BlockMeans({1, 2}, 0).ok());
}

}  // namespace
}  // namespace bridgenav::identification
