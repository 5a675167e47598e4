// Issue 8 Monte Carlo of the `ml` estimator (label: statistical): 2 h /
// 200 Hz records of the issue's two sensor kinds (gyro: 1GMP sigma
// 0.01 deg/s, Tc 300 s, white 0.03 deg/s/sqrt(Hz); accel: 1 mg, 600 s,
// 220 ug/sqrt(Hz)) generated with gnss-ins-sim's recursion started at zero
// (x_0 = 0, x_k = (1 - dt/Tc) x_{k-1} + sigma sqrt(1 - e^{-2 dt/Tc}) w_k).
// Per record: the default `ml` (exact restricted likelihood of block
// means, intervals), the issue-3 estimator (plain likelihood of the
// demeaned block means), the full-rate polish (`full_rate`), and the oracle
// of the issue (Burg AR(1) on the noise-free 1GMP path, beta =
// -ln(a1)/dt), and a split-half jackknife of the default (Quenouille;
// Phillips & Yu 2005 for the mean-reversion rate: 2 beta - (beta_1 +
// beta_2) / 2 over the two halves of the record, which removes the O(1/T)
// bias). Printed: the table of docs/identification.md, section 9 (issue 8).
// Asserted: neither the default nor the full-rate estimate is worse than the
// issue-3 one (RMSE of beta and sigma), the default's 95% intervals hold the
// truth in 90-99% of the records, the reported Cramer-Rao bound is below the
// empirical spread, and the jackknife removes most of the median bias of
// beta without reaching the oracle's RMSE. Also: the driving PSD
// q = 2 beta sigma^2 (RMSE, coverage of its 95% Wald interval, asserted as
// the others) and beta alone by exact full-rate ML with the two variances
// given, which shows where beta's spread comes from.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/units.h"
#include "identification/ar_models.h"
#include "identification/gm_white_ml.h"
#include "identification/golden_section.h"
#include "sim/random.h"

namespace bridgenav::identification {
namespace {

struct Kind {
  const char* name;
  double sigma, tc_s, density;
};

constexpr double kDt = 1.0 / 200.0;
constexpr double kDuration = 7200.0;

// The 1GMP path (gnss-ins-sim recursion from zero) and path + white noise.
void Simulate(const Kind& k, std::mt19937_64* gen, std::vector<double>* path,
              std::vector<double>* y) {
  bridgenav::sim::Normal normal(0.0, 1.0);
  const int64_t n = std::llround(kDuration / kDt);
  const double a = 1.0 - kDt / k.tc_s;
  const double b = k.sigma * std::sqrt(1.0 - std::exp(-2.0 * kDt / k.tc_s));
  const double white = k.density / std::sqrt(kDt);
  path->assign(n, 0.0);
  y->assign(n, 0.0);
  double x = 0.0;
  for (int64_t i = 0; i < n; ++i) {
    if (i > 0) x = a * x + b * normal(*gen);
    (*path)[i] = x;
    (*y)[i] = x + white * normal(*gen);
  }
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// The default estimate of beta on part `i` of `parts` equal parts of y.
double BetaOfPart(const std::vector<double>& y, int parts, int i) {
  const size_t n = y.size() / parts;
  const std::vector<double> part(y.begin() + i * n, y.begin() + (i + 1) * n);
  GmWhiteMlOptions o;
  o.intervals = false;
  auto f = FitGaussMarkovWhiteMl(part, kDt, o);
  return f.ok() ? f->beta_per_s : NAN;
}

// Beta alone by exact full-rate ML, with the 1GMP variance and the white
// noise at their true values: an estimator of the recorded (noisy) series
// that is told two of the three parameters. Grid of 17 points over
// beta / 20 .. 20 beta in log, then golden section around the best.
double BetaWithKnownVariances(const std::vector<double>& y, const Kind& k) {
  const double beta = 1.0 / k.tc_s, sigma2 = k.sigma * k.sigma;
  const double white2 = k.density * k.density / kDt;
  auto ll = [&](double log_b) {
    return GmWhiteFullRateLogLikelihood(y, sigma2, std::exp(log_b), white2, kDt);
  };
  const double lo = std::log(beta / 20.0), hi = std::log(beta * 20.0);
  const int n = 17;
  const double step = (hi - lo) / (n - 1);
  int best = 0;
  double best_ll = -INFINITY;
  for (int i = 0; i < n; ++i) {
    const double v = ll(lo + i * step);
    if (v > best_ll) best_ll = v, best = i;
  }
  const double a = lo + std::max(0, best - 1) * step, b = lo + std::min(n - 1, best + 1) * step;
  return std::exp(GoldenSectionMaximize(ll, a, b, 1e-4).x);
}

double Rms(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x * x;
  return std::sqrt(s / v.size());
}

TEST(GmWhiteMlMonteCarlo, FullRateIntervalsAndRecordLength) {
  const std::vector<Kind> kinds = {
      {"gyro", DegToRad(0.01), 300.0, DegToRad(0.03)},
      {"accel", MicroGToMps2(1000.0), 600.0, MicroGToMps2(220.0)},
  };
  const int runs = 100;
  std::mt19937_64 gen(20261218);
  std::printf(
      "| kind | estimator | beta median bias | beta RMSE | sigma median bias | sigma RMSE |\n"
      "|---|---|---|---|---|---|\n");
  for (const Kind& k : kinds) {
    std::vector<double> path, y;
    std::vector<double> block_b, block_s, full_b, full_s, def_b, def_s, oracle_b, oracle_s, jack_b,
        known_b, def_q;
    int beta_in = 0, sigma_in = 0, white_in = 0, psd_in = 0;
    double crb = 0.0, crb0 = 0.0, ntc = 0.0, log_beta_sd = 0.0;
    const double beta = 1.0 / k.tc_s;
    for (int r = 0; r < runs; ++r) {
      Simulate(k, &gen, &path, &y);
      GmWhiteMlOptions issue3;
      issue3.full_rate = false;
      issue3.restricted = false;
      issue3.intervals = false;
      GmWhiteMlOptions full;
      full.full_rate = true;
      full.intervals = false;
      auto fb = FitGaussMarkovWhiteMl(y, kDt, issue3);
      auto fr = FitGaussMarkovWhiteMl(y, kDt, full);
      auto ff = FitGaussMarkovWhiteMl(y, kDt);
      ASSERT_TRUE(fb.ok() && fr.ok() && ff.ok());
      auto oracle = GaussMarkovByAr1(path, kDt, ArMethod::kBurg);
      ASSERT_TRUE(oracle.ok());
      block_b.push_back(fb->beta_per_s / beta - 1.0);
      block_s.push_back(fb->sigma / k.sigma - 1.0);
      full_b.push_back(fr->beta_per_s / beta - 1.0);
      full_s.push_back(fr->sigma / k.sigma - 1.0);
      def_b.push_back(ff->beta_per_s / beta - 1.0);
      def_s.push_back(ff->sigma / k.sigma - 1.0);
      oracle_b.push_back(oracle->beta_per_s / beta - 1.0);
      oracle_s.push_back(std::sqrt(oracle->sigma2) / k.sigma - 1.0);
      const double b1 = BetaOfPart(y, 2, 0), b2 = BetaOfPart(y, 2, 1);
      ASSERT_TRUE(std::isfinite(b1) && std::isfinite(b2));
      double jack = 2.0 * ff->beta_per_s - 0.5 * (b1 + b2);
      // A negative rate (the halves far above the whole): the log-domain
      // jackknife, which stays positive.
      if (!(jack > 0.0)) {
        jack = std::exp(2.0 * std::log(ff->beta_per_s) - 0.5 * (std::log(b1) + std::log(b2)));
      }
      jack_b.push_back(jack / beta - 1.0);
      known_b.push_back(BetaWithKnownVariances(y, k) / beta - 1.0);
      // q = 2 beta sigma^2, the PSD that drives the 1GMP (the filters' Q).
      const double q = 2.0 * beta * k.sigma * k.sigma;
      def_q.push_back(ff->gm_psd / q - 1.0);
      psd_in += ff->psd_ci95.lo <= q && q <= ff->psd_ci95.hi;
      beta_in += ff->beta_ci95.lo <= beta && beta <= ff->beta_ci95.hi;
      sigma_in += ff->sigma_ci95.lo <= k.sigma && k.sigma <= ff->sigma_ci95.hi;
      white_in += ff->white_density_ci95.lo <= k.density && k.density <= ff->white_density_ci95.hi;
      crb += ff->beta_crb_rel / runs;
      crb0 += ff->beta_crb_rel_noise_free / runs;
      ntc += ff->correlation_times / runs;
      log_beta_sd += ff->log_beta_sd / runs;
    }
    std::printf("| %s | ml (default: restricted likelihood of block means) | %+.0f%% | %.0f%% | "
                "%+.1f%% | %.1f%% |\n",
                k.name, 100 * Median(def_b), 100 * Rms(def_b), 100 * Median(def_s),
                100 * Rms(def_s));
    std::printf("| %s | ml with full_rate (restricted, Kalman polish) | %+.0f%% | %.0f%% | "
                "%+.1f%% | %.1f%% |\n"
                "| %s | issue-3 ml (block means, mean subtracted) | %+.0f%% | %.0f%% | %+.1f%% | "
                "%.1f%% |\n"
                "| %s | oracle: Burg AR(1) on the noise-free path | %+.0f%% | %.0f%% | %+.1f%% | "
                "%.1f%% |\n"
                "| %s | split-half jackknife of the default (beta only) | %+.0f%% | %.0f%% | | |\n"
                "| %s | beta alone, 1GMP and white variances given (exact full-rate ML) | %+.0f%% | "
                "%.0f%% | | |\n",
                k.name, 100 * Median(full_b), 100 * Rms(full_b), 100 * Median(full_s),
                100 * Rms(full_s), k.name, 100 * Median(block_b), 100 * Rms(block_b),
                100 * Median(block_s), 100 * Rms(block_s), k.name, 100 * Median(oracle_b),
                100 * Rms(oracle_b), 100 * Median(oracle_s), 100 * Rms(oracle_s), k.name,
                100 * Median(jack_b), 100 * Rms(jack_b), k.name, 100 * Median(known_b),
                100 * Rms(known_b));
    std::printf("| %s | ratios to the oracle's beta RMSE: default %.2f, variances given %.2f |\n",
                k.name, Rms(def_b) / Rms(oracle_b), Rms(known_b) / Rms(oracle_b));
    std::printf("| %s | q = 2 beta sigma^2 (default): median %+.0f%%, RMSE %.0f%%, coverage of "
                "its 95%% interval %d%% |\n",
                k.name, 100 * Median(def_q), 100 * Rms(def_q), 100 * psd_in / runs);
    std::printf("| %s | coverage of the 95%% intervals: beta %d%%, sigma %d%%, white %d%% | "
                "mean T/Tc-hat %.1f | mean CRB sd(beta)/beta %.0f%% (noise-free %.0f%%) | "
                "mean sd(log beta) reported %.2f |\n",
                k.name, 100 * beta_in / runs, 100 * sigma_in / runs, 100 * white_in / runs, ntc,
                100 * crb, 100 * crb0, log_beta_sd);
    // Never worse than the issue-3 block-mean estimate, on the same records;
    // 2% (relative) is the allowance for Monte Carlo noise between two
    // estimators of nearly equal spread.
    EXPECT_LE(Rms(def_b), 1.02 * Rms(block_b)) << k.name;
    EXPECT_LE(Rms(def_s), 1.02 * Rms(block_s)) << k.name;
    EXPECT_LE(Rms(full_b), 1.02 * Rms(block_b)) << k.name;
    EXPECT_LE(Rms(full_s), 1.02 * Rms(block_s)) << k.name;
    // Coverage 90-99% (binomial sd 2.2% at 95% over 100 records).
    for (int in : {beta_in, sigma_in, white_in, psd_in}) {
      EXPECT_GE(in, 90) << k.name;
      EXPECT_LE(in, 99) << k.name;
    }
    // What the filters take from the 1GMP, q, is better known than beta
    // (measured RMSE 31% vs 53% gyro, 7% vs 55% accel).
    EXPECT_LT(Rms(def_q), 0.7 * Rms(def_b)) << k.name;
    // Told the two variances, the exact likelihood pins beta (measured 28%
    // gyro, 6% accel): beta's spread is the split of q into beta and sigma.
    EXPECT_LT(Rms(known_b), 0.7 * Rms(def_b)) << k.name;
    // The bound is a lower bound on the spread.
    EXPECT_LT(crb, Rms(def_b)) << k.name;
    // The jackknife removes most of the median bias (measured +16% -> +3%
    // gyro, +21% -> +7% accel) but hardly the RMSE (53% -> 51%, 55% ->
    // 55%): the spread, not the bias, keeps the gyro above 1.1x the oracle.
    EXPECT_LT(std::abs(Median(jack_b)), 0.5 * std::abs(Median(def_b))) << k.name;
    EXPECT_GT(Rms(jack_b), 0.9 * Rms(def_b)) << k.name;
  }
}

}  // namespace
}  // namespace bridgenav::identification
