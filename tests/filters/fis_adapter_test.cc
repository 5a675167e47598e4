// Tests of filters/fis_adapter.cc: the rule directions of section 3.2 of the
// paper, closed-loop convergence, bounds, windows per measurement kind and
// the rule-file errors. The numbers quoted in docs/fis.md are printed by
//   build/tests/filters_tests --gtest_filter='FisAdapter*'
//
// Closed-loop model: an R-dominated innovation covariance, COV_ii =
// S_model_ii * mu_i (the filter applies mu to R), with innovations drawn from
// N(0, S_true). The filter is consistent when mu_i = S_true_ii / S_model_ii.
#include "filters/fis_adapter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "tests/test_util/files.h"
#include "tests/test_util/temp_dir.h"
#include "sim/random.h"
#include "tests/test_util/draw.h"

namespace bridgenav::filters {
namespace {

using ::bridgenav::testing::ReadText;
using ::testing::HasSubstr;
using Scales = FisAdapter::Scales;

constexpr int kWindow = 20;  // D of the paper and of the default options
constexpr int kPosKind = 0;
constexpr int kPosVelKind = 1;

std::string DefaultRuleFile() {
  return std::string(BRIDGENAV_SOURCE_DIR) + "/data/fis/fis_soekf.fll";
}

FisOptions DefaultOptions() {
  FisOptions o;
  o.rule_file = DefaultRuleFile();
  return o;
}

FisAdapter MakeAdapter(const FisOptions& o = DefaultOptions()) {
  StatusOr<FisAdapter> a = FisAdapter::Create(o);
  CHECK(a.ok()) << a.status().message();
  return std::move(a).value();
}

// Per-axis variances of a 3-axis position update [m^2].
Eigen::Vector3d SPos() { return Eigen::Vector3d(4.0, 9.0, 1.0); }

// The closed loop: v ~ N(0, diag(s_true)), COV = diag(s_model .* mu) with
// the mu returned at the previous epoch. Run() returns the scales of every
// epoch.
class ClosedLoop {
 public:
  ClosedLoop(FisAdapter* fis, int dim, int kind = kPosKind)
      : fis_(fis), kind_(kind), mu_(Eigen::VectorXd::Ones(dim)) {}

  std::vector<Scales> Run(const Eigen::VectorXd& s_true, const Eigen::VectorXd& s_model,
                          int n) {
    bridgenav::sim::Normal normal(0.0, 1.0);
    const int m = static_cast<int>(mu_.size());
    Eigen::VectorXd v(m);
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(m, m);
    std::vector<Scales> out;
    out.reserve(n);
    for (int k = 0; k < n; ++k) {
      for (int i = 0; i < m; ++i) v(i) = std::sqrt(s_true(i)) * normal(gen_);
      cov.diagonal() = s_model.cwiseProduct(mu_);
      out.push_back(fis_->Update(kind_, v, cov));
      mu_ = out.back().mu;
    }
    return out;
  }

 private:
  FisAdapter* fis_;
  int kind_;
  Eigen::VectorXd mu_;
  std::mt19937 gen_{12345};
};

std::vector<Scales> RunLoop(FisAdapter& fis, const Eigen::VectorXd& s_true,
                            const Eigen::VectorXd& s_model, int n) {
  return ClosedLoop(&fis, static_cast<int>(s_true.size())).Run(s_true, s_model, n);
}

// First epoch (0-based) from which on mu_i of every axis stays within
// [lo, hi], or -1.
int SettlesWithin(const std::vector<Scales>& s, double lo, double hi) {
  int first = -1;
  for (int k = 0; k < static_cast<int>(s.size()); ++k) {
    const bool in = s[k].mu.minCoeff() >= lo && s[k].mu.maxCoeff() <= hi;
    if (!in) {
      first = -1;
    } else if (first < 0) {
      first = k;
    }
  }
  return first;
}

struct Band {
  double min = 1e300, max = -1e300, log_mean = 0.0;
};

// Band of mu over all axes and of eta, over epochs [from, end).
void Bands(const std::vector<Scales>& s, int from, Band* mu, Band* eta) {
  int n_mu = 0, n_eta = 0;
  for (int k = from; k < static_cast<int>(s.size()); ++k) {
    for (int i = 0; i < s[k].mu.size(); ++i) {
      mu->min = std::min(mu->min, s[k].mu(i));
      mu->max = std::max(mu->max, s[k].mu(i));
      mu->log_mean += std::log(s[k].mu(i));
      ++n_mu;
    }
    eta->min = std::min(eta->min, s[k].eta);
    eta->max = std::max(eta->max, s[k].eta);
    eta->log_mean += std::log(s[k].eta);
    ++n_eta;
  }
  mu->log_mean /= n_mu;
  eta->log_mean /= n_eta;
}

// Over epochs [from, end): a factor 3 either way around `center`, for every
// axis. ln(alpha_ii / S_ii) = ln(chi-square(20) / 20) has a std of about
// sqrt(2/20) = 0.32, so ln 3 = 1.10 is 3.4 sigma of the window's own scatter,
// which the mu loop follows (a low pass of ln alpha of a few epochs).
constexpr double kFactorBand = 3.0;

void ExpectMuWithinFactor(const std::vector<Scales>& s, int from, double center,
                          double lo_clamp, double hi_clamp, const char* what) {
  const double lo = std::max(center / kFactorBand, lo_clamp);
  const double hi = std::min(center * kFactorBand, hi_clamp);
  for (int k = from; k < static_cast<int>(s.size()); ++k) {
    ASSERT_GE(s[k].mu.minCoeff(), lo) << what << ", epoch " << k;
    ASSERT_LE(s[k].mu.maxCoeff(), hi) << what << ", epoch " << k;
  }
}

TEST(FisAdapterTest, NeutralUntilTheWindowIsFull) {
  FisAdapter fis = MakeAdapter();
  // Innovations 10x larger than predicted: a full window raises mu at once.
  const std::vector<Scales> s = RunLoop(fis, 10.0 * SPos(), SPos(), kWindow);
  for (int k = 0; k < kWindow - 1; ++k) {
    ASSERT_EQ(s[k].mu.size(), 3) << "epoch " << k;
    EXPECT_EQ(s[k].mu, Eigen::Vector3d::Ones()) << "epoch " << k;
    EXPECT_EQ(s[k].eta, 1.0) << "epoch " << k;
  }
  EXPECT_GT(s[kWindow - 1].mu.minCoeff(), 1.0) << "first full window";
}

// A consistent filter: innovations from N(0, S) and COV = S * mu.
TEST(FisAdapterTest, ConsistentFilterStaysNearNeutral) {
  FisAdapter fis = MakeAdapter();
  const std::vector<Scales> s = RunLoop(fis, SPos(), SPos(), 500);
  Band mu, eta;
  Bands(s, kWindow, &mu, &eta);
  std::printf(
      "consistent, 500 epochs: mu in [%.3f, %.3f], geometric mean %.3f; "
      "eta in [%.3f, %.3f], geometric mean %.3f\n",
      mu.min, mu.max, std::exp(mu.log_mean), eta.min, eta.max, std::exp(eta.log_mean));
  ExpectMuWithinFactor(s, kWindow, 1.0, 0.0, 1e300, "consistent");
  // 480 epochs x 3 axes of a process correlated over ~20 epochs: ~70
  // independent values of std 0.32, so the mean of ln mu has a std of ~0.04;
  // 0.15 is 4 sigma (E[ln chi2_20 / 20] = -0.05 is a bias of the window).
  EXPECT_LT(std::abs(mu.log_mean), 0.15);
  // eta forgets with the window's time constant and its steps come from the
  // scatter of alpha; 1.5 (ln = 0.41) is the threshold a variance step must
  // cross in VarianceStepRaisesEtaTransiently.
  EXPECT_GE(eta.min, 1.0 / 1.5);
  EXPECT_LE(eta.max, 1.5);
  EXPECT_LT(std::abs(eta.log_mean), 0.15);
}

// R inflated 10x: the filter is pessimistic, tau_n ~ +0.82; mu must fall to
// about 0.1, where the loop is consistent again (10 * mu * S = S), and stay.
TEST(FisAdapterTest, PessimisticFilterLowersMuToConsistency) {
  FisAdapter fis = MakeAdapter();
  const std::vector<Scales> s = RunLoop(fis, SPos(), 10.0 * SPos(), 500);
  // Full D steps of -0.3 need ln(10) / 0.3 = 8 epochs once the window is full.
  int first_low = -1;
  for (int k = 0; k < static_cast<int>(s.size()) && first_low < 0; ++k) {
    if (s[k].mu.maxCoeff() <= 0.2) first_low = k;
  }
  Band mu, eta;
  Bands(s, 2 * kWindow, &mu, &eta);
  std::printf(
      "R x10: window full at epoch %d; every mu <= 0.2 at epoch %d, within "
      "[0.1, 0.3] from epoch %d on; epochs 40..499: mu in [%.3f, %.3f], "
      "geometric mean %.3f, eta in [%.3f, %.3f]\n",
      kWindow - 1, first_low, SettlesWithin(s, 0.1, 0.3), mu.min, mu.max,
      std::exp(mu.log_mean), eta.min, eta.max);
  ASSERT_GE(first_low, kWindow - 1);
  EXPECT_LE(first_low, kWindow - 1 + 12);
  ExpectMuWithinFactor(s, 2 * kWindow, 0.1, 0.1, 1e300, "R x10");
  EXPECT_LT(std::abs(mu.log_mean - std::log(0.1)), 0.35)
      << "geometric mean " << std::exp(mu.log_mean);
}

// R 10x too small: the filter is optimistic, tau_n ~ -0.82; mu must rise to
// about 10 (= mu_max here).
TEST(FisAdapterTest, OptimisticFilterRaisesMu) {
  FisAdapter fis = MakeAdapter();
  const std::vector<Scales> s = RunLoop(fis, SPos(), 0.1 * SPos(), 500);
  int first_high = -1;
  for (int k = 0; k < static_cast<int>(s.size()) && first_high < 0; ++k) {
    if (s[k].mu.minCoeff() >= 5.0) first_high = k;
  }
  Band mu, eta;
  Bands(s, 2 * kWindow, &mu, &eta);
  std::printf(
      "R / 10: first epoch with every mu >= 5: %d; epochs 40..499: mu in "
      "[%.3f, %.3f], geometric mean %.3f\n",
      first_high, mu.min, mu.max, std::exp(mu.log_mean));
  ASSERT_GE(first_high, kWindow - 1);
  EXPECT_LE(first_high, kWindow - 1 + 12);
  ExpectMuWithinFactor(s, 2 * kWindow, 10.0, 0.0, 10.0, "R / 10");
}

// Each axis follows its own evidence: x pessimistic, y optimistic, z right.
TEST(FisAdapterTest, AxesAdaptIndependently) {
  FisAdapter fis = MakeAdapter();
  const Eigen::Vector3d s_model(10.0 * SPos()(0), 0.1 * SPos()(1), SPos()(2));
  const std::vector<Scales> s = RunLoop(fis, SPos(), s_model, 300);
  const std::vector<Scales> tail(s.begin() + 2 * kWindow, s.end());
  for (const Scales& e : tail) {
    ASSERT_LE(e.mu(0), 0.3);
    ASSERT_GE(e.mu(1), 10.0 / kFactorBand);
    ASSERT_GE(e.mu(2), 1.0 / kFactorBand);
    ASSERT_LE(e.mu(2), kFactorBand);
  }
}

// The innovation variance jumps tenfold after 200 consistent epochs (a
// manoeuvre, a multipath zone): alpha rises over the next D epochs, dtau_n < 0
// fires GZ and eta rises above the consistent band; mu follows to ~10 and eta
// decays back (ln eta forgets with 1 - 1/D per epoch).
TEST(FisAdapterTest, VarianceStepRaisesEtaTransiently) {
  FisAdapter fis = MakeAdapter();
  ClosedLoop loop(&fis, 3);
  const std::vector<Scales> before = loop.Run(SPos(), SPos(), 200);
  const std::vector<Scales> after = loop.Run(10.0 * SPos(), SPos(), 300);
  double peak = 0.0;
  int peak_at = -1;
  for (int k = 0; k < kWindow + 10; ++k) {
    if (after[k].eta > peak) {
      peak = after[k].eta;
      peak_at = k;
    }
  }
  Band mu_late, eta_late;
  Bands(after, 150, &mu_late, &eta_late);
  std::printf(
      "variance x10 at epoch 200: eta %.3f before, peak %.3f at %d epochs "
      "after the step; epochs 150..299 after: eta in [%.3f, %.3f], mu "
      "geometric mean %.3f\n",
      before.back().eta, peak, peak_at, eta_late.min, eta_late.max,
      std::exp(mu_late.log_mean));
  EXPECT_GT(peak, 1.5);  // above ConsistentFilterStaysNearNeutral's band
  EXPECT_GE(eta_late.min, 1.0 / 1.5);
  EXPECT_LE(eta_late.max, 1.5);
  EXPECT_GT(mu_late.log_mean, std::log(10.0 / kFactorBand));
}

TEST(FisAdapterTest, BoundsAreRespected) {
  FisOptions o = DefaultOptions();
  o.mu_min = 0.5;
  o.mu_max = 2.0;
  o.eta_min = 0.9;
  o.eta_max = 1.2;
  FisAdapter fis = MakeAdapter(o);
  ClosedLoop loop(&fis, 3);
  std::vector<Scales> s = loop.Run(SPos(), 1000.0 * SPos(), 100);
  const std::vector<Scales> up = loop.Run(1e6 * SPos(), SPos(), 100);
  const std::vector<Scales> down = loop.Run(SPos(), SPos(), 100);
  s.insert(s.end(), up.begin(), up.end());
  s.insert(s.end(), down.begin(), down.end());
  bool hit_mu_min = false, hit_mu_max = false, hit_eta_max = false, hit_eta_min = false;
  for (int k = 0; k < static_cast<int>(s.size()); ++k) {
    ASSERT_GE(s[k].mu.minCoeff(), 0.5) << "epoch " << k;
    ASSERT_LE(s[k].mu.maxCoeff(), 2.0) << "epoch " << k;
    ASSERT_GE(s[k].eta, 0.9) << "epoch " << k;
    ASSERT_LE(s[k].eta, 1.2) << "epoch " << k;
    hit_mu_min |= s[k].mu.minCoeff() == 0.5;
    hit_mu_max |= s[k].mu.maxCoeff() == 2.0;
    hit_eta_min |= s[k].eta == 0.9;
    hit_eta_max |= s[k].eta == 1.2;
  }
  // The extremes drive every bound, so the asserts above were not vacuous.
  EXPECT_TRUE(hit_mu_min);
  EXPECT_TRUE(hit_mu_max);
  EXPECT_TRUE(hit_eta_min);
  EXPECT_TRUE(hit_eta_max);
}

TEST(FisAdapterTest, ResetReturnsToNeutral) {
  FisAdapter fis = MakeAdapter();
  ClosedLoop(&fis, 3).Run(SPos(), 10.0 * SPos(), 60);
  ClosedLoop(&fis, 6, kPosVelKind)
      .Run(Eigen::VectorXd::Ones(6), Eigen::VectorXd::Constant(6, 0.1), 60);
  fis.Reset();
  EXPECT_EQ(fis.eta(), 1.0);
  EXPECT_EQ(fis.rejected_updates(), 0);
  // A fresh window again: neutral for D - 1 epochs, for either kind; kind 1
  // may now be position only (the dimension is free again after Reset).
  const std::vector<Scales> s = RunLoop(fis, SPos(), 10.0 * SPos(), kWindow - 1);
  for (const Scales& e : s) {
    EXPECT_EQ(e.mu, Eigen::Vector3d::Ones());
    EXPECT_EQ(e.eta, 1.0);
  }
  const Scales v =
      fis.Update(kPosVelKind, Eigen::Vector3d::Ones(), Eigen::Matrix3d::Identity());
  EXPECT_EQ(v.mu, Eigen::Vector3d::Ones());
}

// Position-only and position+velocity epochs keep separate windows and mu.
TEST(FisAdapterTest, KindsKeepSeparateWindows) {
  FisAdapter fis = MakeAdapter();
  std::mt19937 gen{12345};
  bridgenav::sim::Normal normal(0.0, 1.0);
  Eigen::Vector3d mu_pos = Eigen::Vector3d::Ones();
  Scales pos_vel;
  for (int k = 0; k < 60; ++k) {
    // Position: R 10x too large. Position+velocity, every 3rd epoch, consistent.
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v(i) = normal(gen);
    mu_pos = fis.Update(kPosKind, v, (10.0 * mu_pos).asDiagonal().toDenseMatrix()).mu;
    if (k % 3 == 0) {
      Eigen::Matrix<double, 6, 1> w;
      for (int i = 0; i < 6; ++i) w(i) = normal(gen);
      pos_vel = fis.Update(kPosVelKind, w, Eigen::Matrix<double, 6, 6>::Identity());
      ASSERT_EQ(pos_vel.mu.size(), 6);
    }
  }
  EXPECT_LE(mu_pos.maxCoeff(), 0.3) << "position kind adapted";
  // 20 position+velocity epochs: the first full window is the 20th: its mu
  // stays within the consistent band, untouched by the position kind's mu.
  EXPECT_GE(pos_vel.mu.minCoeff(), 1.0 / kFactorBand);
  EXPECT_LE(pos_vel.mu.maxCoeff(), kFactorBand);
}

TEST(FisAdapterTest, UnusableEpochIsCountedAndSkipped) {
  FisAdapter fis = MakeAdapter();
  const Eigen::Matrix3d cov = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v(0.1, 0.1, 0.1);  // innovations 10x smaller than predicted
  for (int k = 0; k < kWindow - 1; ++k) fis.Update(kPosKind, v, cov);
  Eigen::Vector3d bad = v;
  bad(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(fis.Update(kPosKind, bad, cov).mu, Eigen::Vector3d::Ones());
  Eigen::Matrix3d bad_cov = cov;
  bad_cov(2, 2) = 0.0;
  EXPECT_EQ(fis.Update(kPosKind, v, bad_cov).mu, Eigen::Vector3d::Ones());
  EXPECT_EQ(fis.rejected_updates(), 2);
  // Neither entered the window: the D-th good epoch is the first full one.
  EXPECT_LT(fis.Update(kPosKind, v, cov).mu.maxCoeff(), 1.0);
}

TEST(FisAdapterTest, MovedAdapterContinues) {
  FisAdapter reference = MakeAdapter();
  FisAdapter moved_from = MakeAdapter();
  const std::vector<Scales> a = RunLoop(reference, SPos(), 10.0 * SPos(), 30);
  const std::vector<Scales> b = RunLoop(moved_from, SPos(), 10.0 * SPos(), 30);
  FisAdapter moved(std::move(moved_from));
  const Eigen::Vector3d v(0.5, -1.0, 2.0);
  const Eigen::Matrix3d cov = Eigen::Vector3d(4.0, 9.0, 1.0).asDiagonal();
  const Scales ra = reference.Update(kPosKind, v, cov);
  const Scales rb = moved.Update(kPosKind, v, cov);
  EXPECT_EQ(a.back().mu, b.back().mu);
  EXPECT_EQ(ra.mu, rb.mu);
  EXPECT_EQ(ra.eta, rb.eta);
}

TEST(FisAdapterDeathTest, KindChangingDimensionIsAProgrammerError) {
  FisAdapter fis = MakeAdapter();
  fis.Update(kPosKind, Eigen::Vector3d::Ones(), Eigen::Matrix3d::Identity());
  EXPECT_DEATH(fis.Update(kPosKind, Eigen::Matrix<double, 6, 1>::Ones(),
                          Eigen::Matrix<double, 6, 6>::Identity()),
               "changed its dimension");
  EXPECT_DEATH(fis.Update(FisAdapter::kMaxKinds, Eigen::Vector3d::Ones(),
                          Eigen::Matrix3d::Identity()),
               "kind");
}

// ---- Options and rule files ------------------------------------------------

TEST(FisOptionsTest, DefaultsMatchTheRunConfiguration) {
  const RunConfig::Fis config;
  const FisOptions o = FisOptionsFromConfig(config);
  const FisOptions d;
  EXPECT_EQ(d.window_epochs, config.window_epochs);
  EXPECT_EQ(d.rule_file, config.rule_file);
  EXPECT_EQ(d.mu_min, config.mu_min);
  EXPECT_EQ(d.mu_max, config.mu_max);
  EXPECT_EQ(d.eta_min, config.eta_min);
  EXPECT_EQ(d.eta_max, config.eta_max);
  RunConfig::Fis c2;
  c2.window_epochs = 7;
  c2.rule_file = "x.fll";
  c2.mu_min = 0.2;
  c2.mu_max = 3.0;
  c2.eta_min = 0.4;
  c2.eta_max = 5.0;
  const FisOptions o2 = FisOptionsFromConfig(c2);
  EXPECT_EQ(o2.window_epochs, 7);
  EXPECT_EQ(o2.rule_file, "x.fll");
  EXPECT_EQ(o2.mu_min, 0.2);
  EXPECT_EQ(o2.mu_max, 3.0);
  EXPECT_EQ(o2.eta_min, 0.4);
  EXPECT_EQ(o2.eta_max, 5.0);
  EXPECT_TRUE(o.Validate().ok());
}

TEST(FisOptionsTest, ValidateNamesTheField) {
  struct Case {
    void (*edit)(FisOptions*);
    const char* field;
  };
  const Case cases[] = {
      {[](FisOptions* o) { o->window_epochs = 1; }, "fis.window_epochs"},
      {[](FisOptions* o) { o->rule_file.clear(); }, "fis.rule_file"},
      {[](FisOptions* o) { o->mu_min = 0.0; }, "fis.mu_min"},
      {[](FisOptions* o) { o->mu_min = 1.5; }, "fis.mu_min"},
      {[](FisOptions* o) { o->mu_max = 0.9; }, "fis.mu_max"},
      {[](FisOptions* o) { o->mu_max = INFINITY; }, "fis.mu_max"},
      {[](FisOptions* o) { o->eta_min = -1.0; }, "fis.eta_min"},
      {[](FisOptions* o) { o->eta_max = 0.5; }, "fis.eta_max"},
  };
  for (const Case& c : cases) {
    FisOptions o;
    c.edit(&o);
    const Status st = o.Validate();
    ASSERT_FALSE(st.ok()) << c.field;
    EXPECT_THAT(st.message(), HasSubstr(c.field));
    const StatusOr<FisAdapter> a = FisAdapter::Create(o);
    ASSERT_FALSE(a.ok()) << c.field;
    EXPECT_THAT(a.status().message(), HasSubstr(c.field));
  }
}

StatusOr<FisAdapter> CreateFromText(const testing::TempDir& dir, const std::string& text,
                                    std::string* path) {
  *path = dir.File("rules.fll");
  std::ofstream(*path) << text;
  FisOptions o;
  o.rule_file = *path;
  return FisAdapter::Create(o);
}

TEST(FisRuleFileTest, MissingFileIsAnErrorNamingIt) {
  FisOptions o;
  o.rule_file = "/nonexistent/dir/fis_rules.fll";
  const StatusOr<FisAdapter> a = FisAdapter::Create(o);
  ASSERT_FALSE(a.ok());
  EXPECT_THAT(a.status().message(), HasSubstr("/nonexistent/dir/fis_rules.fll"));
}

// The default path works from any working directory (the library holds a
// compiled-in copy of data/fis/fis_soekf.fll), and that copy behaves as the
// file: the same innovations give the same scales.
TEST(FisRuleFileTest, DefaultRuleBaseWorksFromAnyDirectory) {
  FisOptions from_file;
  from_file.rule_file = DefaultRuleFile();
  StatusOr<FisAdapter> a = FisAdapter::Create(from_file);
  ASSERT_TRUE(a.ok()) << a.status().message();
  const std::filesystem::path cwd = std::filesystem::current_path();
  testing::TempDir dir("fis_cwd");
  std::filesystem::current_path(dir.path());
  StatusOr<FisAdapter> b = FisAdapter::Create(FisOptions());
  std::filesystem::current_path(cwd);
  ASSERT_TRUE(b.ok()) << b.status().message();
  std::mt19937 rng(3);
  bridgenav::sim::Normal n01;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * 4.0;
  for (int k = 0; k < 60; ++k) {
    Eigen::Vector3d v = bridgenav::testing::Draw3(n01, rng);  // innovations 1/2 of predicted
    const FisAdapter::Scales sa = a->Update(0, v, cov);
    const FisAdapter::Scales sb = b->Update(0, v, cov);
    ASSERT_EQ(sa.mu.size(), sb.mu.size());
    for (int i = 0; i < sa.mu.size(); ++i) EXPECT_DOUBLE_EQ(sa.mu[i], sb.mu[i]);
    EXPECT_DOUBLE_EQ(sa.eta, sb.eta);
  }
  EXPECT_LT(a->Update(0, Eigen::Vector3d::Zero(), cov).mu[0], 0.9);  // it did adapt
}

TEST(FisRuleFileTest, MalformedFileIsAnErrorNamingIt) {
  testing::TempDir dir("fis");
  std::string path;
  const StatusOr<FisAdapter> a = CreateFromText(
      dir, "Engine: x\nInputVariable: tau_n\n  term: N Nonsense 1 2\n", &path);
  ASSERT_FALSE(a.ok());
  EXPECT_THAT(a.status().message(), HasSubstr(path));
  EXPECT_THAT(a.status().message(), HasSubstr("not a valid FLL file"));
  std::printf("malformed: %s\n", a.status().message().c_str());
}

TEST(FisRuleFileTest, EachRequiredVariableIsChecked) {
  const std::string good = ReadText(DefaultRuleFile());
  ASSERT_FALSE(good.empty());
  testing::TempDir dir("fis");
  std::string path;
  ASSERT_TRUE(CreateFromText(dir, good, &path).ok()) << "the default, copied";
  // Rename one variable everywhere: still valid FLL, but not the adapter's.
  for (const std::string name : {"dtau_n", "tau_n", "delta_mu", "delta_eta"}) {
    std::string text = good;
    const std::string renamed = "x" + name + "x";
    for (size_t at = 0; (at = text.find(" " + name + " ", at)) != std::string::npos;) {
      text.replace(at + 1, name.size(), renamed);
      at += renamed.size();
    }
    for (size_t at = 0; (at = text.find(": " + name + "\n", at)) != std::string::npos;) {
      text.replace(at + 2, name.size(), renamed);
      at += renamed.size();
    }
    const StatusOr<FisAdapter> a = CreateFromText(dir, text, &path);
    ASSERT_FALSE(a.ok()) << name;
    EXPECT_THAT(a.status().message(), HasSubstr(path)) << name;
    EXPECT_THAT(a.status().message(), HasSubstr("'" + name + "'")) << name;
  }
}

}  // namespace
}  // namespace bridgenav::filters
