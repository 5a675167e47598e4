// Monte Carlo checks of the sound 1GMP + white estimator and of the Allan
// cross-check, plus timings on a 2-hour 200 Hz axis (label: statistical).
// The numbers printed here are the tables of
// docs/identification.md, section 9.
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/units.h"
#include "identification/allan.h"
#include "identification/allan_fit.h"
#include "identification/ar_models.h"
#include "identification/gm_white_ml.h"
#include "identification/wavelet.h"
#include "sim/random.h"

namespace bridgenav::identification {
namespace {

struct SimCase {
  const char* name;
  double sigma, tc_s, sigma_v, dt_s, duration_s;
};

std::vector<double> Simulate(const SimCase& c, std::mt19937_64* gen) {
  bridgenav::sim::Normal normal(0.0, 1.0);
  const int64_t n = std::llround(c.duration_s / c.dt_s);
  const double phi0 = std::exp(-c.dt_s / c.tc_s);
  const double q = c.sigma * std::sqrt(1.0 - phi0 * phi0);
  double x = c.sigma * normal(*gen);
  std::vector<double> y(n);
  for (int64_t k = 0; k < n; ++k) {
    x = phi0 * x + q * normal(*gen);
    y[k] = x + c.sigma_v * normal(*gen);
  }
  return y;
}

struct Stats {
  double mean = 0.0, sd = 0.0;
};
Stats MeanSd(const std::vector<double>& v) {
  Stats s;
  for (double x : v) s.mean += x;
  s.mean /= v.size();
  for (double x : v) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(s.sd / (v.size() - 1));
  return s;
}

// The two micro-iBB-like gyro records (white 0.03 deg/s/sqrt(Hz)) shared by
// the Monte Carlo and the paper-recipe tests.
std::vector<SimCase> MicroIbbGyroCases(double dt) {
  const double gyro_v = DegToRad(0.03) / std::sqrt(dt);
  return {
      {"gyro Tc=100s sigma=0.01dps T=4h", DegToRad(0.01), 100.0, gyro_v, dt, 4 * 3600.0},
      {"gyro Tc=10s sigma=0.02dps T=0.5h", DegToRad(0.02), 10.0, gyro_v, dt, 1800.0},
  };
}

// R independent records per case: relative errors of beta and sigma for
// the ML estimator and for the weighted Allan fit (N + 1GMP).
TEST(GmWhiteMlStat, MonteCarloBiasSpreadAndStandardErrors) {
  const double dt = 1.0 / 200.0;
  const std::vector<SimCase> cases = MicroIbbGyroCases(dt);
  const int runs = 20;
  std::mt19937_64 gen(4242);
  for (const SimCase& c : cases) {
    std::vector<double> ml_beta, ml_sigma, ml_se, av_beta, av_sigma;
    for (int r = 0; r < runs; ++r) {
      const std::vector<double> y = Simulate(c, &gen);
      auto fit = FitGaussMarkovWhiteMl(y, dt);
      ASSERT_TRUE(fit.ok()) << fit.status().message();
      ml_beta.push_back(fit->beta_per_s * c.tc_s - 1.0);
      ml_sigma.push_back(fit->sigma / c.sigma - 1.0);
      ml_se.push_back(fit->beta_se / fit->beta_per_s);
      auto curve =
          OverlappingAllanVariance(y, dt, DenseClusterSizes(y.size(), 10));
      ASSERT_TRUE(curve.ok());
      AllanFitOptions o;
      o.fit_quantization = o.fit_bias_instability = o.fit_rate_random_walk =
          false;
      o.fit_gauss_markov = true;
      auto av = FitAllanNoiseTerms(*curve, o);
      ASSERT_TRUE(av.ok());
      av_beta.push_back(av->gm_tc_s > 0 ? c.tc_s / av->gm_tc_s - 1.0 : -1.0);
      av_sigma.push_back(av->gm_sigma / c.sigma - 1.0);
    }
    const Stats b = MeanSd(ml_beta), s = MeanSd(ml_sigma), se = MeanSd(ml_se);
    const Stats ab = MeanSd(av_beta), as = MeanSd(av_sigma);
    const double theory = std::sqrt(2.0 * c.tc_s / c.duration_s);
    std::printf(
        "| %s | ML | %+.3f | %.3f | %+.3f | %.3f | %.3f | %.3f |\n"
        "| %s | Allan fit | %+.3f | %.3f | %+.3f | %.3f | - | %.3f |\n",
        c.name, b.mean, b.sd, s.mean, s.sd, se.mean, theory, c.name, ab.mean,
        ab.sd, as.mean, as.sd, theory);
    // Unbiased to within the Monte Carlo error of the mean (4 sigma) plus
    // the O(1/(beta T)) small-sample bias of a pole estimate (<= 2 Tc/T).
    EXPECT_LT(std::fabs(b.mean), 4.0 * b.sd / std::sqrt(runs) +
                                     2.0 * c.tc_s / c.duration_s)
        << c.name;
    EXPECT_LT(std::fabs(s.mean), 4.0 * s.sd / std::sqrt(runs) +
                                     2.0 * c.tc_s / c.duration_s)
        << c.name;
    // Reported SE matches the empirical spread: with 20 runs the sample SD
    // is known to ~16% (1 sigma), so [0.6, 1.6] is a ~3 sigma band.
    EXPECT_GT(se.mean / b.sd, 0.6) << c.name;
    EXPECT_LT(se.mean / b.sd, 1.6) << c.name;
  }
}

// The paper's recipe (db4 LOD-denoised series, AR(1) at full rate, beta =
// -ln(a1)/dt, eq. 17) and AR(1) on plain block means, measured on the same
// records as the ML estimator: the table rows of the doc. Asserted: at LOD 2
// the recipe is off by more than 3 theoretical standard errors (the white
// noise dominates a1), while ML is within them.
TEST(GmWhiteMlStat, PaperRecipeOnSameRecords) {
  const double dt = 1.0 / 200.0;
  const std::vector<SimCase> cases = MicroIbbGyroCases(dt);
  auto db4 = MakeWavelet("db4");
  ASSERT_TRUE(db4.ok());
  std::mt19937_64 gen(777);
  for (const SimCase& c : cases) {
    const std::vector<double> y = Simulate(c, &gen);
    const double rel_se = std::sqrt(2.0 * c.tc_s / c.duration_s);
    auto ml = FitGaussMarkovWhiteMl(y, dt);
    ASSERT_TRUE(ml.ok());
    std::printf("| %s | ML block ARMA(1,1) (m=%lld) | - | %+.3f | %+.3f |\n",
                c.name, static_cast<long long>(ml->block_size),
                ml->beta_per_s * c.tc_s - 1.0, ml->sigma / c.sigma - 1.0);
    EXPECT_LT(std::fabs(ml->beta_per_s * c.tc_s - 1.0), 3.0 * rel_se);
    for (int lod : {2, 6, 8}) {
      auto den = ApproximationOnly(y, *db4, WaveletMode::kSymmetric, lod);
      ASSERT_TRUE(den.ok());
      for (ArMethod method : {ArMethod::kYuleWalker, ArMethod::kBurg,
                              ArMethod::kModifiedCovariance}) {
        auto gm = GaussMarkovByAr1(*den, dt, method);
        if (!gm.ok()) {
          std::printf("| %s | AR(1) %s | %d | invalid (%s) | - |\n", c.name,
                      ArMethodName(method), lod, gm.status().message().c_str());
          continue;
        }
        const double beta_err = gm->beta_per_s * c.tc_s - 1.0;
        const double sigma_err = std::sqrt(gm->sigma2) / c.sigma - 1.0;
        std::printf("| %s | AR(1) %s | %d | %+.3f | %+.3f |\n", c.name,
                    ArMethodName(method), lod, beta_err, sigma_err);
        if (lod == 2) {
          EXPECT_GT(std::fabs(beta_err), 3.0 * rel_se);
        }
      }
    }
    // Averaging alone: AR(1) on block means of the ML's block size.
    std::vector<double> blocks(y.size() / ml->block_size, 0.0);
    for (size_t j = 0; j < blocks.size(); ++j) {
      for (int64_t i = 0; i < ml->block_size; ++i) {
        blocks[j] += y[j * ml->block_size + i] / ml->block_size;
      }
    }
    auto gm = GaussMarkovByAr1(blocks, ml->block_dt_s, ArMethod::kBurg);
    if (gm.ok()) {
      std::printf("| %s | AR(1) burg on block means (m=%lld) | - | %+.3f | "
                  "%+.3f |\n",
                  c.name, static_cast<long long>(ml->block_size),
                  gm->beta_per_s * c.tc_s - 1.0,
                  std::sqrt(gm->sigma2) / c.sigma - 1.0);
    }
  }
}

}  // namespace
}  // namespace bridgenav::identification
