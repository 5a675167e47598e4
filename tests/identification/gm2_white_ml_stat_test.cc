// Issue 8 (label: statistical): how often BIC picks two coloured components
// (gm2_white_ml.h) on 2 h / 200 Hz records with one and with two 1GMPs,
// white 0.03 deg/s/sqrt(Hz), 20 records per case, seed 808. Printed: the
// table of docs/identification.md (issue 8 section). Asserted: on one-
// component records two are chosen in at most 2 of 20 (BIC's false-alarm
// rate at n = 4000 blocks is well below 5%); on the separable pair in at
// least 18 of 20. The micro-iBB-like pair is only reported. The Wald
// intervals of the two-component fit (TwoGmWhiteMlResult::se_log_*): their
// coverage on the separable pair (asserted below) and on the micro-iBB-like
// pair (reported).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/units.h"
#include "identification/gm2_white_ml.h"
#include "sim/random.h"

namespace bridgenav::identification {
namespace {

struct Case {
  const char* name;
  double s1, tc1, s2, tc2;  // s2 = 0: one component
};

TEST(TwoGmWhiteMlStat, SelectionRates) {
  const double dt = 0.005;
  const double white = DegToRad(0.03) / std::sqrt(dt);
  const std::vector<Case> cases = {
      {"one 1GMP: 0.01 deg/s, Tc 300 s", DegToRad(0.01), 300.0, 0.0, 1.0},
      {"separable pair: 0.02 deg/s at 60 s + 0.03 deg/s at 3 s", DegToRad(0.02), 60.0,
       DegToRad(0.03), 3.0},
      {"micro-iBB-like gyro x: 0.010 deg/s at 1700 s + 0.006 deg/s at 20 s", DegToRad(0.010),
       1700.0, DegToRad(0.006), 20.0},
  };
  const int runs = 20;
  std::mt19937_64 gen(808);
  bridgenav::sim::Normal normal(0.0, 1.0);
  std::printf("| record (2 h, 200 Hz) | two chosen | median LR | median fast beta / truth |\n"
              "|---|---|---|---|\n");
  for (const Case& c : cases) {
    int two = 0;
    std::vector<double> lr, fast;
    // Wald intervals of the two-component fit, on the records where two
    // were chosen: coverage of the truth and the spread of ln beta against
    // the mean reported se.
    int n_int = 0, cover_slow = 0, cover_fast = 0, cover_sf = 0, cover_ss = 0;
    std::vector<double> ln_slow, ln_fast, se_slow, se_fast;
    for (int r = 0; r < runs; ++r) {
      const double p1 = std::exp(-dt / c.tc1), p2 = std::exp(-dt / c.tc2);
      double x1 = c.s1 * normal(gen), x2 = c.s2 * normal(gen);
      std::vector<double> y(1440000);
      for (double& v : y) {
        x1 = p1 * x1 + c.s1 * std::sqrt(1 - p1 * p1) * normal(gen);
        x2 = p2 * x2 + c.s2 * std::sqrt(1 - p2 * p2) * normal(gen);
        v = x1 + x2 + white * normal(gen);
      }
      auto fit = FitTwoGaussMarkovWhiteMl(y, dt);
      ASSERT_TRUE(fit.ok()) << fit.status().message();
      two += fit->two_selected;
      if (c.s2 > 0.0 && fit->two_selected && fit->has_intervals) {
        const double z = 1.959963984540054;
        auto covers = [z](double est, double se, double truth) {
          return std::abs(std::log(est / truth)) <= z * se;
        };
        ++n_int;
        cover_slow += covers(fit->slow.beta_per_s, fit->se_log_beta_slow, 1.0 / c.tc1);
        cover_fast += covers(fit->fast.beta_per_s, fit->se_log_beta_fast, 1.0 / c.tc2);
        cover_ss += covers(std::sqrt(fit->slow.sigma2), fit->se_log_sigma_slow, c.s1);
        cover_sf += covers(std::sqrt(fit->fast.sigma2), fit->se_log_sigma_fast, c.s2);
        ln_slow.push_back(std::log(fit->slow.beta_per_s * c.tc1));
        ln_fast.push_back(std::log(fit->fast.beta_per_s * c.tc2));
        se_slow.push_back(fit->se_log_beta_slow);
        se_fast.push_back(fit->se_log_beta_fast);
      }
      lr.push_back(fit->lr_statistic);
      fast.push_back(c.s2 > 0.0 ? fit->fast.beta_per_s * c.tc2 : 0.0);
    }
    std::sort(lr.begin(), lr.end());
    std::sort(fast.begin(), fast.end());
    std::printf("| %s | %d / %d | %.1f | %s |\n", c.name, two, runs, lr[runs / 2],
                c.s2 > 0.0 ? std::to_string(fast[runs / 2]).c_str() : "-");
    if (n_int > 0) {
      auto rms = [](const std::vector<double>& v) {
        double s = 0.0;
        for (double x : v) s += x * x;
        return std::sqrt(s / v.size());
      };
      auto mean = [](const std::vector<double>& v) {
        double s = 0.0;
        for (double x : v) s += x;
        return s / v.size();
      };
      std::printf("|   Wald 95%% intervals on the %d two-component fits: coverage beta slow %d, "
                  "fast %d, sigma slow %d, fast %d; RMS ln(beta/truth) slow %.3f, fast %.3f "
                  "against mean se %.3f, %.3f | | | |\n",
                  n_int, cover_slow, cover_fast, cover_ss, cover_sf, rms(ln_slow), rms(ln_fast),
                  mean(se_slow), mean(se_fast));
      if (c.tc1 < 100.0) {
        // The separable pair: at 95% nominal, at least 16 of 20 (P(<= 15) =
        // 0.3% at 0.95) for the fast beta and both sigmas (measured 20, 20,
        // 18), the fast se within a factor 1.6 of the spread (measured
        // 0.99x). The slow beta's Wald interval is too narrow (measured 16
        // of 20, its se 0.73x the spread: the likelihood is skewed where
        // the two components trade variance): asserted at least 14 and
        // 0.5x, and the docs say so.
        for (const int k : {cover_fast, cover_ss, cover_sf}) EXPECT_GE(k, n_int - 4) << c.name;
        EXPECT_GE(cover_slow, n_int - 6) << c.name;
        EXPECT_NEAR(mean(se_fast) / rms(ln_fast), 1.0, 0.6) << c.name;
        EXPECT_GT(mean(se_slow) / rms(ln_slow), 0.5) << c.name;
        EXPECT_LT(mean(se_slow) / rms(ln_slow), 1.6) << c.name;
      }
    }
    if (c.s2 == 0.0) {
      EXPECT_LE(two, 2) << c.name;
    } else if (c.tc1 < 100.0) {
      EXPECT_GE(two, 18) << c.name;
    }
  }
}

}  // namespace
}  // namespace bridgenav::identification
