#include "identification/allan_fit.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "core/units.h"
#include "identification/allan.h"
#include "tests/identification/reference_data.h"
#include "sim/random.h"

namespace bridgenav::identification {
namespace {

// The cluster sizes of MATLAB's "Inertial sensor noise analysis using Allan
// variance" example, unique(ceil(logspace(0, log10(2^floor(log2(N/2))),
// count))): only this test needs them, to reproduce the published readings.
std::vector<int64_t> MatlabExampleClusterSizes(int64_t n_samples, int count) {
  std::vector<int64_t> m;
  if (n_samples < 4 || count < 2) return m;
  const double m_max = std::exp2(
      std::floor(std::log2(static_cast<double>(n_samples) / 2.0)));
  const double hi = std::log10(m_max);
  for (int i = 0; i < count; ++i) {
    // MATLAB logspace(a, b, n) = 10.^(a + (0:n-1) * (b - a) / (n - 1)).
    const double e = hi * static_cast<double>(i) / (count - 1);
    const int64_t v = static_cast<int64_t>(std::ceil(std::pow(10.0, e)));
    if (m.empty() || v > m.back()) m.push_back(v);
  }
  return m;
}


const std::string kRefDir = std::string(BRIDGENAV_SHARED_DATA_DIR) +
                            "/ident_reference";
const std::string kAdisDir = std::string(BRIDGENAV_SHARED_DATA_DIR) +
                             "/adis16405_static";

// Independent form of the 1GMP AVAR: AVAR = Var(ybar) - Cov(ybar1, ybar2)
// with Var(ybar) = 2 s2 (tau Tc - Tc^2 (1 - e^{-x})) / tau^2 and
// Cov = s2 Tc^2 (1 - e^{-x})^2 / tau^2 (double integrals of
// s2 exp(-|t - t'| / Tc) over one / two adjacent windows), evaluated in
// long double so that the check is not limited by its own cancellation.
double GmAvarIndependent(double sigma, double tc, double tau) {
  const long double x = tau / tc;
  const long double s2 = static_cast<long double>(sigma) * sigma;
  const long double e = std::exp(-x);
  const long double var = 2.0L * s2 * (x - (1.0L - e)) / (x * x);
  const long double cov = s2 * (1.0L - e) * (1.0L - e) / (x * x);
  return static_cast<double>(var - cov);
}

TEST(GaussMarkovAvar, MatchesIndependentFormAndLimits) {
  for (double x : {0.6, 1.0, 1.89, 5.0, 50.0}) {
    EXPECT_NEAR(GaussMarkovAvar(0.3, 10.0, 10.0 * x) /
                    GmAvarIndependent(0.3, 10.0, 10.0 * x), 1.0, 1e-12)
        << "x " << x;
  }
  // The series branch (x < 0.5) joins the closed form continuously.
  EXPECT_NEAR(GaussMarkovAvar(1.0, 1.0, 0.4999999) /
                  GaussMarkovAvar(1.0, 1.0, 0.5000001), 1.0, 1e-6);
  // tau << Tc: random-walk line 2 s2 tau / (3 Tc) (relative O(x)).
  EXPECT_NEAR(GaussMarkovAvar(2.0, 1000.0, 1e-3) / (2.0 * 4.0 * 1e-3 / 3e3),
              1.0, 1e-6);
  // tau >> Tc: white line 2 s2 Tc / tau (relative 1.5 Tc / tau).
  EXPECT_NEAR(GaussMarkovAvar(2.0, 1.0, 1e5) / (2.0 * 4.0 / 1e5), 1.0, 2e-5);
  // IEEE 952 Fig. C.5: ADEV maximum at tau = 1.89 Tc, value 0.618 sigma.
  double best_x = 0.0, best = 0.0;
  for (double x = 1.0; x < 3.0; x += 1e-4) {
    const double adev = std::sqrt(GaussMarkovAvar(1.0, 1.0, x));
    if (adev > best) {
      best = adev;
      best_x = x;
    }
  }
  EXPECT_NEAR(best_x, 1.89, 0.005);
  EXPECT_NEAR(best, 0.618, 0.001);  // 0.6174: the 0.618 is rounded
}

// Noise-free model curve: the fit must return the generating terms.
TEST(AllanFit, RecoversTermsFromExactCurve) {
  AllanNoiseTerms truth;
  truth.quantization = 2e-4;
  truth.white = 3e-3;
  truth.bias_instability = 1e-4;
  truth.rate_random_walk = 2e-6;
  std::vector<AllanPoint> curve;
  for (double tau = 0.005; tau < 5000.0; tau *= 1.3) {
    AllanPoint p;
    p.tau_s = tau;
    p.avar = AllanModelAvar(truth, tau);
    p.adev = std::sqrt(p.avar);
    p.clusters = 1e4;
    p.edf = 1e4;
    curve.push_back(p);
  }
  auto fit = FitAllanNoiseTerms(curve);
  ASSERT_TRUE(fit.ok()) << fit.status().message();
  // Exact data: only the linear solve's rounding remains.
  EXPECT_NEAR(fit->quantization / truth.quantization, 1.0, 1e-6);
  EXPECT_NEAR(fit->white / truth.white, 1.0, 1e-6);
  EXPECT_NEAR(fit->bias_instability / truth.bias_instability, 1.0, 1e-6);
  EXPECT_NEAR(fit->rate_random_walk / truth.rate_random_walk, 1.0, 1e-6);
  EXPECT_LT(fit->chi2, 1e-12);
}

TEST(AllanFit, RecoversWhitePlusGaussMarkovFromExactCurve) {
  AllanNoiseTerms truth;
  truth.white = 5e-3;
  truth.gm_sigma = 2e-3;
  truth.gm_tc_s = 37.0;
  std::vector<AllanPoint> curve;
  for (double tau = 0.01; tau < 3000.0; tau *= 1.25) {
    AllanPoint p;
    p.tau_s = tau;
    p.avar = AllanModelAvar(truth, tau);
    p.adev = std::sqrt(p.avar);
    p.clusters = 1e5;
    p.edf = 1e5;
    curve.push_back(p);
  }
  AllanFitOptions options;
  options.fit_quantization = false;
  options.fit_bias_instability = false;
  options.fit_rate_random_walk = false;
  options.fit_gauss_markov = true;
  auto fit = FitAllanNoiseTerms(curve, options);
  ASSERT_TRUE(fit.ok()) << fit.status().message();
  // Golden section to 1e-7 in log Tc.
  EXPECT_NEAR(fit->gm_tc_s / truth.gm_tc_s, 1.0, 1e-5);
  EXPECT_NEAR(fit->gm_sigma / truth.gm_sigma, 1.0, 1e-5);
  EXPECT_NEAR(fit->white / truth.white, 1.0, 1e-5);
}

// Simulated white + random walk rate noise: fitted N and K within 4 of the
// fit's own sigmas (inflated x3 for the correlation between neighbouring
// octave points that the independent-points covariance ignores).
TEST(AllanFit, SimulatedWhiteAndRateRandomWalk) {
  std::mt19937_64 gen(20261213);
  bridgenav::sim::Normal normal(0.0, 1.0);
  const double dt = 0.01, n_density = 2e-3, k_density = 5e-5;
  std::vector<double> y(400000);
  double walk = 0.0;
  for (double& v : y) {
    walk += k_density * std::sqrt(dt) * normal(gen);
    v = walk + n_density / std::sqrt(dt) * normal(gen);
  }
  auto curve = OverlappingAllanVariance(y, dt, OctaveClusterSizes(y.size()));
  ASSERT_TRUE(curve.ok());
  AllanFitOptions options;
  options.fit_quantization = false;
  options.fit_bias_instability = false;
  auto fit = FitAllanNoiseTerms(*curve, options);
  ASSERT_TRUE(fit.ok()) << fit.status().message();
  EXPECT_NEAR(fit->white, n_density, 12.0 * fit->white_sigma);
  EXPECT_NEAR(fit->rate_random_walk, k_density,
              12.0 * fit->rate_random_walk_sigma);
  // And the sigmas themselves are meaningful (relative, N well determined).
  EXPECT_LT(fit->white_sigma / fit->white, 0.01);
  EXPECT_LT(fit->rate_random_walk_sigma / fit->rate_random_walk, 0.3);
}

// The MATLAB example's slope readings on the reference signal
// (ident_reference/ref_results.json, MATLAB allanvar convention with the
// example's 100 log-spaced cluster sizes).
TEST(AllanSlopes, MatlabExampleReadingsOnReferenceSignal) {
  if (!testing::IdentReferenceAvailable()) {
    GTEST_SKIP() << "ident_reference absent in " << kRefDir;
  }
  const YAML::Node& json = testing::ReferenceResults();
  const std::vector<double>& y = testing::LoadReferenceSignal().y;
  ASSERT_EQ(y.size(), 100000u);
  AllanOptions matlab;
  matlab.convention = AllanConvention::kMatlab;
  auto curve = OverlappingAllanVariance(
      y, 0.005, MatlabExampleClusterSizes(100000, 100), matlab);
  ASSERT_TRUE(curve.ok()) << curve.status().message();
  auto r = ReadAllanSlopes(*curve);
  ASSERT_TRUE(r.ok());
  const YAML::Node n_ref =
      json["MATLAB-example ARW N (units*sqrt(s)), theory SIG_V*sqrt(dt)"];
  const YAML::Node b_ref =
      json["MATLAB-example bias instability B at slope-0 point, tau there"];
  // Same points, same formula: agreement to the AVAR accuracy (1e-9).
  EXPECT_NEAR(r->white / n_ref[0].as<double>(), 1.0, 1e-9);
  EXPECT_NEAR(r->bias_instability / b_ref[0].as<double>(), 1.0, 1e-9);
  EXPECT_NEAR(r->bias_instability_tau_s, b_ref[1].as<double>(), 1e-12);
  // The slope reading is within 1% of the generating white density
  // SIG_V sqrt(dt) (the AR part adds a little at that tau).
  EXPECT_NEAR(r->white / n_ref[1].as<double>(), 1.0, 0.01);
}

TEST(AllanAdis16405, GyroArwInDatasheetRange) {
  const std::string csv = kAdisDir + "/adis16405_imu1_100hz.csv.gz";
  const auto data = testing::ReadGzTable(csv, 6);
  if (data.empty()) GTEST_SKIP() << "ADIS16405 absent: " << csv;
  ASSERT_EQ(data[0].size(), 1000000u);
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> w(data[axis].size());
    for (size_t k = 0; k < w.size(); ++k) w[k] = DegToRad(data[axis][k]);
    AllanOptions mo;
    mo.convention = AllanConvention::kMaximalOverlapSmac;
    auto curve = OverlappingAllanVariance(w, 0.01, DenseClusterSizes(w.size(), 10), mo);
    ASSERT_TRUE(curve.ok());
    AllanFitOptions options;  // Q, N, B, K
    auto fit = FitAllanNoiseTerms(*curve, options);
    ASSERT_TRUE(fit.ok()) << fit.status().message();
    const GyroNoiseTermsPhysical g = GyroTermsToPhysical(*fit);
    // Issue requirement (datasheet ~2 deg/sqrt(h)).
    EXPECT_GE(g.arw_deg_per_sqrt_h, 2.0) << "axis " << axis;
    EXPECT_LE(g.arw_deg_per_sqrt_h, 2.7) << "axis " << axis;
    auto slopes = ReadAllanSlopes(*curve);
    ASSERT_TRUE(slopes.ok());
    const double arw_slope =
        RadPerSqrtSToDegPerSqrtHour(slopes->white);
    EXPECT_GE(arw_slope, 2.0) << "axis " << axis;
    EXPECT_LE(arw_slope, 2.7) << "axis " << axis;
    RecordProperty("arw_fit_axis" + std::to_string(axis),
                   std::to_string(g.arw_deg_per_sqrt_h));
    RecordProperty("bias_instability_deg_per_h_axis" + std::to_string(axis),
                   std::to_string(g.bias_instability_deg_per_h));
  }
}

TEST(AllanFit, RejectsTooFewPointsAndBadOptions) {
  std::vector<AllanPoint> curve(2);
  curve[0].tau_s = 1.0;
  curve[0].avar = 1.0;
  curve[0].clusters = 100;
  curve[1] = curve[0];
  curve[1].tau_s = 2.0;
  EXPECT_FALSE(FitAllanNoiseTerms(curve).ok());
  AllanFitOptions none;
  none.fit_quantization = none.fit_white = none.fit_bias_instability =
      none.fit_rate_random_walk = false;
  const Status valid = none.Validate();
  EXPECT_FALSE(valid.ok());
  EXPECT_NE(valid.message().find("no term enabled"), std::string::npos)
      << valid.message();
}

}  // namespace
}  // namespace bridgenav::identification

namespace bridgenav::identification {
namespace {

// Issue 8: on 2 h / 200 Hz records whose truth is white + one 1GMP (the
// issue's gyro 0.01 deg/s, Tc 300 s, 0.03 deg/s/sqrt(Hz) and accel 1 mg,
// 600 s, 220 ug/sqrt(Hz); seeds 1-6), the fit of every term (Q, N, B, K and
// the 1GMP with Tc >= 1 s, as the pipeline ran it before) is compared with
// the robust fit (PipelineOptions::DefaultAllanFit: selection by
// significance, overlapping EDF, dense points decorrelated). Asserted for
// the robust fit on every record: the 1GMP is found with Tc within a factor
// 2.5 and sigma within 50% of the truth (12-24 correlation times: the ML's
// own 95% intervals are that wide), and no random-walk or quantisation term
// is kept. The unselected fit is printed (it collapses on some records).
TEST(AllanFitRobust, WhitePlusOneGaussMarkovDoesNotCollapse) {
  struct Case {
    double sigma, tc, density;
  };
  const double dt = 0.005;
  const Case gyro{DegToRad(0.01), 300.0, DegToRad(0.03)};
  const Case accel{MicroGToMps2(1000.0), 600.0, MicroGToMps2(220.0)};
  AllanFitOptions all_terms;
  all_terms.fit_gauss_markov = true;
  all_terms.gm_tc_min_s = 1.0;
  AllanFitOptions robust = all_terms;
  robust.select_terms = true;
  robust.decorrelate_dense = true;
  robust.edf_model = AllanEdfModel::kWhiteNoiseOverlapping;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    const Case& c = seed <= 3 ? gyro : accel;
    std::mt19937_64 gen(seed);
    bridgenav::sim::Normal normal(0.0, 1.0);
    const double phi = std::exp(-dt / c.tc);
    const double white = c.density / std::sqrt(dt);
    double x = 0.0;  // started at zero, as gnss-ins-sim does
    std::vector<double> y(1440000);
    for (double& v : y) {
      x = phi * x + c.sigma * std::sqrt(1.0 - phi * phi) * normal(gen);
      v = x + white * normal(gen);
    }
    auto curve = OverlappingAllanVariance(y, dt, DenseClusterSizes(y.size(), 10));
    ASSERT_TRUE(curve.ok());
    auto old_fit = FitAllanNoiseTerms(*curve, all_terms);
    auto fit = FitAllanNoiseTerms(*curve, robust);
    ASSERT_TRUE(old_fit.ok() && fit.ok()) << fit.status().message();
    std::printf("seed %d all terms: Tc %.3g s sigma %+.2f K %.2g Q %.2g B %.2g | robust: Tc %.3g s "
                "(+-%.2g) sigma %+.2f N %+.3f K %.2g Q %.2g B %.2g\n",
                static_cast<int>(seed), old_fit->gm_tc_s, old_fit->gm_sigma / c.sigma - 1.0,
                old_fit->rate_random_walk, old_fit->quantization, old_fit->bias_instability,
                fit->gm_tc_s, fit->gm_tc_sigma_s, fit->gm_sigma / c.sigma - 1.0,
                fit->white / c.density - 1.0, fit->rate_random_walk, fit->quantization,
                fit->bias_instability);
    EXPECT_GT(fit->gm_tc_s, c.tc / 2.5) << seed;
    EXPECT_LT(fit->gm_tc_s, c.tc * 2.5) << seed;
    EXPECT_NEAR(fit->gm_sigma / c.sigma, 1.0, 0.5) << seed;
    EXPECT_NEAR(fit->white / c.density, 1.0, 0.02) << seed;
    EXPECT_EQ(fit->rate_random_walk, 0.0) << seed;
    EXPECT_EQ(fit->quantization, 0.0) << seed;
  }
}

}  // namespace
}  // namespace bridgenav::identification
