// The paper's combined 1GMP-ARP recipe (LOD denoising, then AR(1) at full
// rate, eq. 17) and the ACF readings, measured on a simulated micro-iBB-like
// gyro axis with known 1GMP. Prints the table of docs/identification.md, section 8
// and asserts the recipe's bias (it is the point of the measurement).
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "identification/ar_models.h"
#include "identification/autocovariance.h"
#include "identification/gm_acf_fit.h"
#include "identification/series_ops.h"
#include "identification/wavelet.h"
#include "sim/random.h"

namespace bridgenav::identification {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

TEST(ArRecipeStatTest, PaperRecipeIsBiasedOnMicroIbbLikeGyro) {
  // Gyro: 1GMP sigma 0.01 deg/s, Tc = 100 s; white 0.03 deg/s/sqrt(Hz) at
  // 200 Hz; 4 h (beta T = 144). Exact discretisation of eq. 11.
  const double rate_hz = 200.0, dt = 1.0 / rate_hz;
  const double sigma = 0.01 * kDegToRad, beta = 0.01, t_total = 4 * 3600.0;
  const double white_std = 0.03 * kDegToRad * std::sqrt(rate_hz);
  const int n = static_cast<int>(t_total * rate_hz);
  const double phi = std::exp(-beta * dt);
  std::mt19937_64 gen(2026);
  bridgenav::sim::Normal normal;
  std::vector<double> x(n);
  double state = sigma * normal(gen);
  const double drive = sigma * std::sqrt(1.0 - phi * phi);
  for (int i = 0; i < n; ++i) {
    state = phi * state + drive * normal(gen);
    x[i] = state + white_std * normal(gen);
  }
  // Relative standard error of any beta estimate (Cramer-Rao order): sqrt(2/(beta T)).
  const double se_beta = std::sqrt(2.0 / (beta * t_total));
  const auto db4 = MakeWavelet("db4");
  ASSERT_TRUE(db4.ok());
  std::printf("| series | method | beta [1/s] | beta/beta_true | sigma [rad/s] | "
              "sigma/sigma_true | a1 |\n|---|---|---|---|---|---|---|\n");
  for (const int lod : {0, 2, 6, 8}) {
    std::vector<double> y = x;
    if (lod > 0) {
      auto approx = ApproximationOnly(x, *db4, WaveletMode::kSymmetric, lod);
      ASSERT_TRUE(approx.ok()) << approx.status().message();
      y = std::move(*approx);
    }
    const std::string name = lod == 0 ? "raw" : "LOD " + std::to_string(lod);
    for (const ArMethod m : {ArMethod::kYuleWalker, ArMethod::kBurg, ArMethod::kModifiedCovariance}) {
      const auto gm = GaussMarkovByAr1(y, dt, m);
      ASSERT_TRUE(gm.ok()) << name << ": " << gm.status().message();
      const double s = std::sqrt(gm->sigma2);
      std::printf("| %s | AR(1) %s | %.4g | %.3g | %.4g | %.3g | %.8f |\n", name.c_str(),
                  ArMethodName(m), gm->beta_per_s, gm->beta_per_s / beta, s, s / sigma, gm->a1);
      // The residual white noise inflates sigma at every LOD (>= 2x here),
      // and at LOD <= 6 beta is off by far more than 5 standard errors.
      EXPECT_GT(s / sigma, 2.0) << name << " " << ArMethodName(m);
      if (lod <= 6) {
        EXPECT_GT(gm->beta_per_s / beta - 1.0, 5.0 * se_beta) << name;
      }
    }
    const auto acov = Autocovariance(y, static_cast<int>(5.0 / (beta * dt)));
    ASSERT_TRUE(acov.ok());
    const auto e = FitGmAcfOneOverE(*acov, dt);
    if (e.ok()) {
      std::printf("| %s | ACF 1/e | %.4g | %.3g | %.4g | %.3g | |\n", name.c_str(), e->beta_per_s,
                  e->beta_per_s / beta, std::sqrt(e->sigma2), std::sqrt(e->sigma2) / sigma);
    }
    GmAcfLsqOptions lsq;
    lsq.lag_min = 1;
    lsq.lag_max = static_cast<int>(2.0 / (beta * dt));
    const auto l = FitGmAcfLeastSquares(*acov, dt, lsq);
    ASSERT_TRUE(l.ok()) << l.status().message();
    std::printf("| %s | ACF LSQ lags 1..2Tc | %.4g | %.3g | %.4g | %.3g | |\n", name.c_str(),
                l->beta_per_s, l->beta_per_s / beta, std::sqrt(l->sigma2),
                std::sqrt(l->sigma2) / sigma);
  }
  for (const int m : {200, 2000}) {
    const auto blocks = BlockMeans(x, m);
    ASSERT_TRUE(blocks.ok());
    const auto gm = GaussMarkovByAr1(*blocks, m * dt, ArMethod::kBurg);
    if (!gm.ok()) continue;
    std::printf("| block means m=%d | AR(1) burg, dt=%g s | %.4g | %.3g | %.4g | %.3g | %.6f |\n",
                m, m * dt, gm->beta_per_s, gm->beta_per_s / beta, std::sqrt(gm->sigma2),
                std::sqrt(gm->sigma2) / sigma, gm->a1);
    // Averaging alone leaves white noise sigma_v^2/m in the block means: beta
    // is still biased high by more than 5 standard errors.
    EXPECT_GT(gm->beta_per_s / beta - 1.0, 5.0 * se_beta) << "m = " << m;
  }
}

}  // namespace
}  // namespace bridgenav::identification
