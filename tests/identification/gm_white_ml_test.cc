#include "identification/gm_white_ml.h"

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "core/units.h"
#include "sim/random.h"

namespace bridgenav::identification {
namespace {

// Exact discretisation of a 1GMP (x_k = phi0 x_{k-1} + w_k, stationary
// start) plus white noise and a constant bias; all in the series' unit.
struct SimCase {
  double sigma;     // 1GMP steady-state std
  double tc_s;      // correlation time
  double sigma_v;   // white std per sample
  double dt_s;
  double duration_s;
  double bias = 0.0;
};

std::vector<double> Simulate(const SimCase& c, uint64_t seed,
                             double sigma2_extra = 0.0,
                             double tc_extra_s = 1.0) {
  std::mt19937_64 gen(seed);
  bridgenav::sim::Normal normal(0.0, 1.0);
  const int64_t n = static_cast<int64_t>(std::llround(c.duration_s / c.dt_s));
  const double phi0 = std::exp(-c.dt_s / c.tc_s);
  const double q = c.sigma * std::sqrt(1.0 - phi0 * phi0);
  const double phi1 = std::exp(-c.dt_s / tc_extra_s);
  const double s1 = std::sqrt(sigma2_extra);
  const double q1 = s1 * std::sqrt(1.0 - phi1 * phi1);
  double x = c.sigma * normal(gen);
  double x1 = s1 * normal(gen);
  std::vector<double> y(n);
  for (int64_t k = 0; k < n; ++k) {
    x = phi0 * x + q * normal(gen);
    if (sigma2_extra > 0.0) x1 = phi1 * x1 + q1 * normal(gen);
    y[k] = c.bias + x + x1 + c.sigma_v * normal(gen);
  }
  return y;
}

// Block-mean autocovariances against brute-force double sums of
// sigma^2 phi0^|i-k| over the blocks.
TEST(GmWhiteMl, BlockMeanAutocovarianceMatchesBruteForce) {
  const double s2 = 0.7, beta = 0.3, v2 = 0.2, dt = 0.1;
  for (int64_t m : {1, 2, 7, 40}) {
    const double phi0 = std::exp(-beta * dt);
    auto cov = [&](int h) {
      long double s = 0.0L;
      for (int64_t i = 0; i < m; ++i) {
        for (int64_t k = 0; k < m; ++k) {
          s += std::pow(static_cast<long double>(phi0),
                        std::llabs(h * m + k - i));
        }
      }
      return static_cast<double>(s2 * s / (m * m) + (h == 0 ? v2 / m : 0.0));
    };
    const BlockMeanAutocovariance g =
        GmWhiteBlockMeanAutocovariance(s2, beta, v2, dt, m);
    EXPECT_NEAR(g.gamma0 / cov(0), 1.0, 1e-12) << "m " << m;
    EXPECT_NEAR(g.gamma1 / cov(1), 1.0, 1e-12) << "m " << m;
    // ARMA(1,1): gamma(2) = Phi gamma(1), Phi = phi0^m.
    EXPECT_NEAR(cov(2) / cov(1), g.pole, 1e-12) << "m " << m;
    EXPECT_NEAR(g.pole, std::pow(phi0, m), 1e-14);
  }
}

// The O(n) innovations likelihood equals the dense Gaussian likelihood
// -1/2 (n log 2pi + log det G + z' G^-1 z) of the Toeplitz covariance.
TEST(GmWhiteMl, InnovationsLikelihoodEqualsDenseGaussian) {
  std::mt19937_64 gen(7);
  bridgenav::sim::Normal normal(0.0, 1.0);
  const int n = 300;
  std::vector<double> z(n);
  for (double& v : z) v = normal(gen);
  for (double v2 : {0.0, 0.05, 3.0}) {
    const BlockMeanAutocovariance g =
        GmWhiteBlockMeanAutocovariance(1.3, 0.05, v2, 0.5, 8);
    Eigen::MatrixXd cov(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        const int h = std::abs(i - j);
        cov(i, j) = h == 0 ? g.gamma0 : g.gamma1 * std::pow(g.pole, h - 1);
      }
    }
    Eigen::LLT<Eigen::MatrixXd> llt(cov);
    ASSERT_EQ(llt.info(), Eigen::Success);
    const Eigen::Map<const Eigen::VectorXd> zv(z.data(), n);
    const double logdet =
        2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
    const double quad = zv.dot(llt.solve(zv));
    const double dense = -0.5 * (n * std::log(2.0 * kPi) + logdet + quad);
    EXPECT_NEAR(Arma11ExactLogLikelihood(z, g.gamma0, g.gamma1, g.pole) /
                    dense, 1.0, 1e-11) << "v2 " << v2;
  }
  // Inadmissible covariance (|rho| of the MA part > 1/2).
  EXPECT_EQ(Arma11ExactLogLikelihood(z, 1.0, 2.0, 0.0),
            -std::numeric_limits<double>::infinity());
}

std::vector<double> RandomNormals(int n, uint64_t seed) {
  std::mt19937_64 gen(seed);
  bridgenav::sim::Normal normal(0.0, 1.0);
  std::vector<double> z(n);
  for (double& v : z) v = 0.3 + normal(gen);
  return z;
}

// Dense Gaussian log-likelihood -1/2 (n log 2pi + log det G + y' G^-1 y) of
// y = 1GMP + white at full rate: G_ij = sigma2 phi0^|i-j| + sigma_v2 [i = j].
double DenseFullRateLogLikelihood(const std::vector<double>& y, double sigma2, double beta,
                                  double sigma_v2, double dt) {
  // In long double: with beta dt = 1e-5 and no white noise the matrix is
  // ill-conditioned enough for a double Cholesky to lose ~1e-11.
  using MatL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  using VecL = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
  const int n = static_cast<int>(y.size());
  const long double phi0 = std::exp(-static_cast<long double>(beta) * dt);
  MatL cov(n, n);
  VecL yv(n);
  for (int i = 0; i < n; ++i) {
    yv[i] = y[i];
    for (int j = 0; j < n; ++j) {
      cov(i, j) = sigma2 * std::pow(phi0, std::abs(i - j)) + (i == j ? sigma_v2 : 0.0L);
    }
  }
  Eigen::LLT<MatL> llt(cov);
  EXPECT_EQ(llt.info(), Eigen::Success);
  long double logdet = 0.0L;
  for (int i = 0; i < n; ++i) logdet += 2.0L * std::log(llt.matrixL()(i, i));
  const long double quad = yv.dot(llt.solve(yv));
  return static_cast<double>(-0.5L * (n * std::log(2.0L * static_cast<long double>(kPi)) +
                                      logdet + quad));
}

// Issue 8: the O(N) Kalman-filter likelihood of the full-rate series equals
// the dense Gaussian likelihood to rounding, on short records, from white-
// dominated to white-free, with beta dt from 1e-5 (the steady-state switch
// happens late) to 0.5 (early), and so does the ARMA(1,1) innovations
// likelihood at m = 1 (two independent O(N) implementations).
TEST(GmWhiteMl, FullRateKalmanLikelihoodEqualsDenseGaussian) {
  std::mt19937_64 gen(8);
  bridgenav::sim::Normal normal(0.0, 1.0);
  struct Case {
    int n;
    double sigma2, beta, sigma_v2;
  };
  const double dt = 0.01;
  for (const Case& c : {Case{300, 1.0, 1e-3, 0.0}, Case{300, 1.0, 1e-3, 1800.0},
                        Case{400, 2.5, 0.3, 0.7}, Case{250, 0.01, 50.0, 0.02},
                        Case{350, 1e-8, 2.0, 3e-6}}) {
    std::vector<double> y(c.n);
    const double phi0 = std::exp(-c.beta * dt);
    double x = std::sqrt(c.sigma2) * normal(gen);
    for (double& v : y) {
      x = phi0 * x + std::sqrt(c.sigma2 * (1.0 - phi0 * phi0)) * normal(gen);
      v = x + std::sqrt(c.sigma_v2) * normal(gen);
    }
    const double dense = DenseFullRateLogLikelihood(y, c.sigma2, c.beta, c.sigma_v2, dt);
    const double kalman = GmWhiteFullRateLogLikelihood(y, c.sigma2, c.beta, c.sigma_v2, dt);
    // Relative 1e-12: rounding of O(n) sums against a dense Cholesky.
    EXPECT_NEAR(kalman, dense, 1e-12 * std::fabs(dense) + 1e-9)
        << "n " << c.n << " beta " << c.beta << " v2 " << c.sigma_v2;
    const BlockMeanAutocovariance g =
        GmWhiteBlockMeanAutocovariance(c.sigma2, c.beta, c.sigma_v2, dt, 1);
    EXPECT_NEAR(Arma11ExactLogLikelihood(y, g.gamma0, g.gamma1, g.pole), dense,
                1e-10 * std::fabs(dense) + 1e-9);
  }
  std::vector<double> y(100, 1.0);
  EXPECT_EQ(GmWhiteFullRateLogLikelihood(y, 0.0, 1.0, 1.0, dt),
            -std::numeric_limits<double>::infinity());
  EXPECT_EQ(GmWhiteFullRateLogLikelihood(y, 1.0, -1.0, 1.0, dt),
            -std::numeric_limits<double>::infinity());
}

// The restricted likelihood equals its dense definition and does not
// depend on the mean of z (it is a likelihood of contrasts).
TEST(GmWhiteMl, RestrictedLikelihoodEqualsDenseDefinitionAndIgnoresTheMean) {
  std::vector<double> z = RandomNormals(300, 21);
  for (double v2 : {0.0, 0.4}) {
    for (int64_t m : {1, 9}) {
      const double s2 = 1.3, beta = 0.04, dt = 0.5;
      const BlockMeanAutocovariance g = GmWhiteBlockMeanAutocovariance(s2, beta, v2, dt, m);
      const int n = static_cast<int>(z.size());
      Eigen::MatrixXd cov(n, n);
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          const int h = std::abs(i - j);
          cov(i, j) = h == 0 ? g.gamma0 : g.gamma1 * std::pow(g.pole, h - 1);
        }
      }
      Eigen::LLT<Eigen::MatrixXd> llt(cov);
      ASSERT_EQ(llt.info(), Eigen::Success);
      const Eigen::Map<const Eigen::VectorXd> zv(z.data(), n);
      const Eigen::VectorXd ones = Eigen::VectorXd::Ones(n);
      const Eigen::VectorXd gi1 = llt.solve(ones), giz = llt.solve(zv);
      const double logdet = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
      const double o = ones.dot(gi1), c = ones.dot(giz);
      const double dense =
          -0.5 * ((n - 1) * std::log(2.0 * kPi) + logdet + std::log(o) + zv.dot(giz) - c * c / o);
      const double fast = GmWhiteBlockRestrictedLogLikelihood(z, s2, beta, v2, dt, m);
      EXPECT_NEAR(fast, dense, 1e-10 * std::fabs(dense)) << "m " << m << " v2 " << v2;
      std::vector<double> shifted = z;
      for (double& v : shifted) v += 7.5;
      EXPECT_NEAR(GmWhiteBlockRestrictedLogLikelihood(shifted, s2, beta, v2, dt, m), fast,
                  1e-9 * std::fabs(fast));
    }
  }
}

// The asymptotic information without white noise gives the textbook
// sd(log beta) = sqrt(2 / (beta T)) of a noise-free 1GMP (continuous-time
// limit, beta dt << 1); white noise can only raise the bound.
TEST(GmWhiteMl, AsymptoticInformationMatchesNoiseFreeBound) {
  const double dt = 0.005, beta = 1.0 / 300.0;
  const int64_t n = 1440000;
  const Eigen::Matrix3d info0 = GmWhiteAsymptoticInformation(1e-4, beta, 0.0, dt, n);
  const Eigen::Matrix2d c0 = info0.topLeftCorner<2, 2>().inverse();
  const double theory = std::sqrt(2.0 / (beta * n * dt));
  EXPECT_NEAR(std::sqrt(c0(0, 0)) / theory, 1.0, 0.01);
  const Eigen::Matrix3d info = GmWhiteAsymptoticInformation(
      1e-4, beta, std::pow(0.03, 2) / dt, dt, n);
  const Eigen::Matrix3d c = info.inverse();
  EXPECT_GT(std::sqrt(c(0, 0)), 1.05 * theory);
  // White variance from N samples: sd(log sigma_v^2) >= sqrt(2 / N).
  EXPECT_GT(std::sqrt(c(2, 2)), std::sqrt(2.0 / n));
  EXPECT_LT(std::sqrt(c(2, 2)), 1.2 * std::sqrt(2.0 / n));
}

// Truth recovery with the micro-iBB-like gyro white noise (0.03 deg/s/sqrt(Hz)
// at 200 Hz: 0.424 deg/s per sample) and the accelerometer's (220 ug/sqrt(Hz)).
// Bound from the issue: |err| <= 3 * theoretical relative standard error
// sqrt(2 / (beta T)) for beta and for sigma, every case beta T >= 100. The
// seeds are fixed and were not tuned (first choice; a 3-sigma bound fails by
// chance with probability ~0.3% per quantity).
struct TruthCase {
  const char* name;
  SimCase sim;
  uint64_t seed;
};

std::vector<TruthCase> TruthCases() {
  const double dt = 1.0 / 200.0;
  const double gyro_v = DegToRad(0.03) / std::sqrt(dt);
  const double acc_v = MicroGToMps2(220.0) / std::sqrt(dt);
  return {
      {"gyro Tc=100s sigma=0.01dps T=4h",
       {DegToRad(0.01), 100.0, gyro_v, dt, 4 * 3600.0}, 101},
      {"gyro Tc=10s sigma=0.02dps T=0.5h",
       {DegToRad(0.02), 10.0, gyro_v, dt, 1800.0}, 102},
      {"gyro Tc=300s sigma=0.005dps T=10h",
       {DegToRad(0.005), 300.0, gyro_v, dt, 10 * 3600.0}, 103},
      {"accel Tc=200s sigma=50ug T=6h",
       {MicroGToMps2(50.0), 200.0, acc_v, dt, 6 * 3600.0}, 104},
  };
}

TEST(GmWhiteMl, TruthRecoveryWithinThreeTheoreticalStandardErrors) {
  for (const TruthCase& c : TruthCases()) {
    const std::vector<double> y = Simulate(c.sim, c.seed);
    auto fit = FitGaussMarkovWhiteMl(y, c.sim.dt_s);
    ASSERT_TRUE(fit.ok()) << fit.status().message();
    const double beta = 1.0 / c.sim.tc_s;
    const double record = c.sim.duration_s;
    ASSERT_GE(beta * record, 100.0);
    const double rel_se = std::sqrt(2.0 / (beta * record));
    const double beta_err = fit->beta_per_s / beta - 1.0;
    const double sigma_err = fit->sigma / c.sim.sigma - 1.0;
    EXPECT_LE(std::fabs(beta_err), 3.0 * rel_se) << c.name;
    EXPECT_LE(std::fabs(sigma_err), 3.0 * rel_se) << c.name;
    // The full-rate white level: its relative standard error is
    // ~1/sqrt(N) (< 1e-3 here), so 1% is a loose but failing-capable bound.
    EXPECT_NEAR(fit->sigma_v / c.sim.sigma_v, 1.0, 0.01) << c.name;
    // The block-ML white level is consistent, if imprecise (20%).
    EXPECT_NEAR(fit->sigma_v_block_ml / c.sim.sigma_v, 1.0, 0.2) << c.name;
    // Reported standard errors are of the theoretical size (white noise
    // can only add to it: between 0.5x and 3x).
    EXPECT_GT(fit->beta_se / fit->beta_per_s, 0.5 * rel_se) << c.name;
    EXPECT_LT(fit->beta_se / fit->beta_per_s, 3.0 * rel_se) << c.name;
    EXPECT_FALSE(fit->beta_at_range_edge) << c.name;
    RecordProperty(std::string(c.name) + " beta_err",
                   std::to_string(beta_err));
    RecordProperty(std::string(c.name) + " sigma_err",
                   std::to_string(sigma_err));
    RecordProperty(std::string(c.name) + " rel_se", std::to_string(rel_se));
    RecordProperty(std::string(c.name) + " beta_se_rel",
                   std::to_string(fit->beta_se / fit->beta_per_s));
    RecordProperty(std::string(c.name) + " block_size",
                   std::to_string(fit->block_size));
  }
}

// The 1GMP's driving PSD q = 2 beta sigma^2 on a record of 24 correlation
// times (the gyro at 100 Hz): its sd in log is the observed
// information's V11 + V22 + 2 V12, which the reported standard errors and
// correlation reproduce; the errors of ln beta and ln sigma are negatively
// correlated, and the truth is within 3 sd of the estimate. (That q is
// better known than beta, and the coverage of its interval, are Monte Carlo
// claims: GmWhiteMlMonteCarlo, docs/identification.md section 9.)
TEST(GmWhiteMl, DrivingPsdIsBetterKnownThanBeta) {
  const SimCase c{DegToRad(0.01), 300.0, DegToRad(0.03) / std::sqrt(0.01), 0.01, 7200.0};
  const std::vector<double> y = Simulate(c, 20261225);
  auto fit = FitGaussMarkovWhiteMl(y, c.dt_s);
  ASSERT_TRUE(fit.ok()) << fit.status().message();
  EXPECT_DOUBLE_EQ(fit->gm_psd, 2.0 * fit->beta_per_s * fit->sigma * fit->sigma);
  const double sb = fit->beta_se / fit->beta_per_s;       // sd(ln beta)
  const double ss2 = 2.0 * fit->sigma_se / fit->sigma;     // sd(ln sigma^2)
  const double rho = fit->log_beta_log_sigma_corr;
  ASSERT_GT(fit->log_psd_sd, 0.0);
  EXPECT_NEAR(fit->log_psd_sd * fit->log_psd_sd, sb * sb + ss2 * ss2 + 2.0 * rho * sb * ss2,
              1e-12);
  EXPECT_LT(rho, 0.0);
  const double z = 1.959963984540054;
  EXPECT_NEAR(std::log(fit->psd_ci95.hi / fit->gm_psd), z * fit->log_psd_sd, 1e-12);
  EXPECT_NEAR(std::log(fit->gm_psd / fit->psd_ci95.lo), z * fit->log_psd_sd, 1e-12);
  const double q = 2.0 * c.sigma * c.sigma / c.tc_s;
  EXPECT_LT(std::fabs(std::log(fit->gm_psd / q)), 3.0 * fit->log_psd_sd);
  RecordProperty("log_psd_sd", std::to_string(fit->log_psd_sd));
  RecordProperty("sd_log_beta_wald", std::to_string(sb));
  RecordProperty("sd_log_beta_profile", std::to_string(fit->log_beta_sd));
  RecordProperty("corr", std::to_string(rho));
}

// The naive AR(1) at full rate (lag-1 autocorrelation of y, the paper's
// mapping beta = -ln(a1)/dt without denoising) is wrecked by the white
// noise on the same record: it is off by orders of magnitude.
TEST(GmWhiteMl, NaiveAr1OnSameRecordIsBiased) {
  const TruthCase c = TruthCases()[0];
  const std::vector<double> y = Simulate(c.sim, c.seed);
  double mean = 0.0;
  for (double v : y) mean += v;
  mean /= y.size();
  double r0 = 0.0, r1 = 0.0;
  for (size_t k = 0; k < y.size(); ++k) {
    r0 += (y[k] - mean) * (y[k] - mean);
    if (k > 0) r1 += (y[k] - mean) * (y[k - 1] - mean);
  }
  const double beta_naive = -std::log(r1 / r0) / c.sim.dt_s;
  EXPECT_GT(beta_naive / (1.0 / c.sim.tc_s), 100.0);
  RecordProperty("beta_naive_over_truth",
                 std::to_string(beta_naive * c.sim.tc_s));
}

TEST(GmWhiteMl, TurnOnBiasIsRemoved) {
  TruthCase c = TruthCases()[1];
  const std::vector<double> y0 = Simulate(c.sim, c.seed);
  c.sim.bias = DegToRad(0.5);  // micro-iBB-like turn-on bias bound
  const std::vector<double> y1 = Simulate(c.sim, c.seed);
  auto f0 = FitGaussMarkovWhiteMl(y0, c.sim.dt_s);
  auto f1 = FitGaussMarkovWhiteMl(y1, c.sim.dt_s);
  ASSERT_TRUE(f0.ok() && f1.ok());
  // Same noise realisation: the bias only changes rounding in the block
  // sums (relative 1e-13) and the optimiser tolerance (1e-6 in log beta).
  EXPECT_NEAR(f1->beta_per_s / f0->beta_per_s, 1.0, 1e-5);
  EXPECT_NEAR(f1->sigma / f0->sigma, 1.0, 1e-5);
  EXPECT_NEAR(f1->mean - f0->mean, DegToRad(0.5), 1e-12);
}

// Misspecified: a second coloured component, faster (Tc = 2 s) or slower
// (Tc = 2000 s), with half the variance of the main one. The estimator still
// returns a finite fit; a fast component is partly absorbed by the
// block-mean white level, a slow one by the 1GMP. Only reported
// (docs/identification.md, section 9).
TEST(GmWhiteMl, SecondColouredComponentIsReported) {
  const TruthCase c = TruthCases()[0];
  const double extra = 0.5 * c.sim.sigma * c.sim.sigma;
  for (double tc_extra : {2.0, 2000.0}) {
    const std::vector<double> y = Simulate(c.sim, c.seed, extra, tc_extra);
    auto fit = FitGaussMarkovWhiteMl(y, c.sim.dt_s);
    ASSERT_TRUE(fit.ok()) << fit.status().message();
    EXPECT_TRUE(std::isfinite(fit->beta_per_s));
    EXPECT_GT(fit->sigma, 0.0);
    const std::string tag = "tc_extra_" + std::to_string(int(tc_extra));
    RecordProperty(tag + "_beta_over_truth",
                   std::to_string(fit->beta_per_s * c.sim.tc_s));
    RecordProperty(tag + "_sigma_over_truth",
                   std::to_string(fit->sigma / c.sim.sigma));
  }
}

TEST(GmWhiteMl, BadInputGivesStatus) {
  std::vector<double> short_series(50, 1.0);
  EXPECT_FALSE(FitGaussMarkovWhiteMl(short_series, 0.01).ok());
  std::vector<double> y(10000, 0.0);
  std::mt19937_64 gen(3);
  bridgenav::sim::Normal normal(0.0, 1.0);
  for (double& v : y) v = normal(gen);
  EXPECT_FALSE(FitGaussMarkovWhiteMl(y, -1.0).ok());
  y[17] = std::nan("");
  auto bad = FitGaussMarkovWhiteMl(y, 0.01);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("y[17]"), std::string::npos);
  GmWhiteMlOptions options;
  options.grid_points = 2;
  const Status valid = options.Validate();
  EXPECT_FALSE(valid.ok());
  EXPECT_NE(valid.message().find("grid_points"), std::string::npos) << valid.message();
}

}  // namespace
}  // namespace bridgenav::identification
