#include "evaluation/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/evaluation/straight_line.h"
#include "sim/random.h"

namespace bridgenav::evaluation {
namespace {

using testing::Displaced;
using testing::kT0;
using testing::StraightLine;

// 70 s at 10 Hz; outage [20 s, 50 s): 300 epochs whose north error grows
// linearly from 0 (first epoch) to 10 m (last epoch, k = 299), with 2 m up.
// After the outage: 10 m for 3 s, 1 m from then on, except a 6 m blip at
// 6.0 s after the end; zero error before the outage.
constexpr int kOutageEpochs = 300;
constexpr double kOutageStart = 20.0, kOutageEnd = 50.0;

Eigen::Vector3d ErrorProfile(size_t i) {
  const double t = 0.1 * static_cast<double>(i);
  const auto k = static_cast<int>(i) - 200;  // epoch index inside the outage
  if (t < kOutageStart - 1e-9) return Eigen::Vector3d::Zero();
  if (k < kOutageEpochs)
    return Eigen::Vector3d(0.0, 10.0 * k / (kOutageEpochs - 1.0), 2.0);
  const int j = k - kOutageEpochs;  // epochs after the outage end
  if (j < 30) return Eigen::Vector3d(0.0, 10.0, 0.0);
  if (j == 60) return Eigen::Vector3d(6.0, 0.0, 0.0);
  return Eigen::Vector3d(1.0, 0.0, 0.0);
}

class OutageProfileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const Trajectory ref = StraightLine(701);
    const StatusOr<Alignment> a = AlignToReference(Displaced(ref, ErrorProfile), ref);
    ASSERT_TRUE(a.ok()) << a.status().message();
    alignment_ = *a;
    window_ = {kT0 + kOutageStart, kT0 + kOutageEnd, "#1"};
  }
  Alignment alignment_;
  TimeWindow window_;
};

TEST_F(OutageProfileTest, RmseMaxEndAndVerticalAsConstructed) {
  const StatusOr<EvaluationReport> r = Evaluate(alignment_, {window_});
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->outages.size(), 1u);
  const WindowMetrics& m = r->outages[0];
  EXPECT_EQ(m.epochs, kOutageEpochs);
  // Discrete RMSE of 10 k / (N - 1), k = 0..N-1: 10 sqrt((2N - 1) / (6 (N - 1))).
  // The positions pass through OffsetLla/EnuDifference (exact to ~1e-10 m),
  // so 1e-8 m is a safe bound.
  const double n = kOutageEpochs;
  EXPECT_NEAR(m[kRmseH], 10.0 * std::sqrt((2.0 * n - 1.0) / (6.0 * (n - 1.0))), 1e-8);
  // The continuous value 10 / sqrt(3) differs by the discretisation,
  // relative (2N - 1) / (2 (N - 1)) - 1 ~ 1 / (2 N) = 0.17% in the square.
  EXPECT_NEAR(m[kRmseH], 10.0 / std::sqrt(3.0), 10.0 / std::sqrt(3.0) / (2.0 * n));
  EXPECT_NEAR(m[kMaxH], 10.0, 1e-8);
  EXPECT_NEAR(m[kEndH], 10.0, 1e-8);
  EXPECT_NEAR(m[kRmseV], 2.0, 1e-8);
  EXPECT_NEAR(m[kMaxV], 2.0, 1e-8);
  EXPECT_NEAR(m[kRmseHeading], 0.0, 1e-12);  // attitude identical
  EXPECT_TRUE(std::isnan(m[kNeesPos]));      // no pos_std
  EXPECT_EQ(r->outside.epochs + m.epochs, 701);
  EXPECT_EQ(r->all.epochs, 701);
  EXPECT_NEAR(r->outside[kMaxH], 10.0, 1e-8);  // the 3 s after the end
  EXPECT_TRUE(std::isnan(r->outside[kEndH]));
}

TEST_F(OutageProfileTest, RecoveryWaitsForTheHoldTime) {
  // Below 5 m from 3.0 s after the end, but the 6 m blip at 6.0 s breaks the
  // 5 s hold: recovery starts at the next epoch, 6.1 s. The times are GPS
  // seconds ~1.4e9 (round-off 2.4e-7 s), hence 1e-6 s.
  const StatusOr<EvaluationReport> r = Evaluate(alignment_, {window_});
  ASSERT_TRUE(r.ok());
  EXPECT_NEAR(r->outages[0][kRecovery], 6.1, 1e-6);
  MetricsOptions no_hold;
  no_hold.recovery_hold_s = 0.0;
  const StatusOr<EvaluationReport> quick = Evaluate(alignment_, {window_}, no_hold);
  ASSERT_TRUE(quick.ok());
  EXPECT_NEAR(quick->outages[0][kRecovery], 3.0, 1e-6);
  MetricsOptions strict;
  strict.recovery_threshold_m = 0.5;  // never below 0.5 m after the outage
  const StatusOr<EvaluationReport> never = Evaluate(alignment_, {window_}, strict);
  ASSERT_TRUE(never.ok());
  EXPECT_TRUE(std::isnan(never->outages[0][kRecovery]));
  // A second outage starting 8 s after the first ends stops the search
  // before the 5 s hold from 6.1 s is complete.
  const TimeWindow next{kT0 + kOutageEnd + 8.0, kT0 + kOutageEnd + 9.0, ""};
  const StatusOr<EvaluationReport> cut = Evaluate(alignment_, {window_, next});
  ASSERT_TRUE(cut.ok());
  EXPECT_TRUE(std::isnan(cut->outages[0][kRecovery]));
}

TEST(NeesTest, GaussianErrorsWithMatchingStdGiveNeesThreeAnd95PercentCoverage) {
  constexpr int kEpochs = 20000;
  const Eigen::Vector3d sigma(1.0, 2.0, 3.0);
  std::mt19937 gen{12345};
  bridgenav::sim::Normal normal(0.0, 1.0);
  std::vector<Eigen::Vector3d> errors(kEpochs);
  for (Eigen::Vector3d& e : errors) {
    for (int k = 0; k < 3; ++k) e[k] = sigma[k] * normal(gen);
  }
  const Trajectory ref = StraightLine(kEpochs);
  Trajectory sol = Displaced(ref, [&](size_t i) { return errors[i]; });
  for (TrajectoryPoint& p : sol) p.pos_std = sigma;
  const StatusOr<Alignment> a = AlignToReference(sol, ref);
  ASSERT_TRUE(a.ok()) << a.status().message();
  const StatusOr<EvaluationReport> r = Evaluate(*a, {});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->all.nees_epochs, kEpochs);
  // NEES per epoch is chi-square(3): mean 3, variance 6; the mean over N
  // epochs has standard deviation sqrt(6 / N) = 0.017. Four of them.
  EXPECT_NEAR(r->all[kNeesPos], 3.0, 4.0 * std::sqrt(6.0 / kEpochs));
  // Coverage of the 95% ellipse is binomial: sd sqrt(0.95 * 0.05 / N).
  EXPECT_NEAR(r->all[kShareIn95], 0.95, 4.0 * std::sqrt(0.95 * 0.05 / kEpochs));
  // Over-confident stds (half the true sigma) give NEES ~ 4 x 3.
  for (TrajectoryPoint& p : sol) p.pos_std = 0.5 * sigma;
  const StatusOr<EvaluationReport> over = Evaluate(*AlignToReference(sol, ref), {});
  ASSERT_TRUE(over.ok());
  EXPECT_NEAR(over->all[kNeesPos], 12.0, 4.0 * 4.0 * std::sqrt(6.0 / kEpochs));
}

TEST(SummarizeTest, TIntervalAndPercentilesOfKnownNumbers) {
  const Interval iv = SummarizeValues({1.0, 2.0, 3.0, 4.0, 5.0, kNaN});
  EXPECT_EQ(iv.n, 5);  // NaN ignored
  EXPECT_DOUBLE_EQ(iv.mean, 3.0);
  // s = sqrt(2.5), t(0.975, 4) = 2.7764451051977987 (R: qt(0.975, 4)).
  const double half = 2.7764451051977987 * std::sqrt(2.5) / std::sqrt(5.0);
  EXPECT_NEAR(iv.t_lo, 3.0 - half, 1e-9);
  EXPECT_NEAR(iv.t_hi, 3.0 + half, 1e-9);
  // R type 7: quantile(1:5, c(0.025, 0.975)) = 1.1, 4.9.
  EXPECT_NEAR(iv.p_lo, 1.1, 1e-12);
  EXPECT_NEAR(iv.p_hi, 4.9, 1e-12);
  const Interval one = SummarizeValues({7.0});
  EXPECT_DOUBLE_EQ(one.mean, 7.0);
  EXPECT_TRUE(std::isnan(one.t_lo));
  EXPECT_EQ(SummarizeValues({}).n, 0);
}

TEST(SummarizeTest, StudentTQuantilesMatchTables) {
  // Reference values from R qt(); the bisection converges to 1e-14
  // relative, the incomplete beta to ~1e-15.
  EXPECT_NEAR(StudentTQuantile(0.975, 1.0), 12.706204736174705, 1e-9);
  EXPECT_NEAR(StudentTQuantile(0.975, 10.0), 2.2281388519649385, 1e-10);
  EXPECT_NEAR(StudentTQuantile(0.975, 1e6), 1.959966, 1e-6);
  EXPECT_NEAR(StudentTQuantile(0.025, 4.0), -2.7764451051977987, 1e-10);
}

EvaluationReport ReportWithRmse(double rmse, double nees) {
  EvaluationReport r;
  r.outages.resize(2);
  for (WindowMetrics* w : {&r.outages[0], &r.outages[1], &r.outside, &r.all}) {
    w->values[kRmseH] = rmse;
    w->values[kMaxH] = 2.0 * rmse;
    w->values[kNeesPos] = nees;
  }
  return r;
}

TEST(SummarizeTest, MonteCarloSummaryPerOutageAndMetric) {
  const StatusOr<MonteCarloSummary> s = Summarize(
      {ReportWithRmse(1.0, 3.0), ReportWithRmse(2.0, 3.0), ReportWithRmse(3.0, 3.0)});
  ASSERT_TRUE(s.ok()) << s.status().message();
  EXPECT_EQ(s->runs, 3);
  ASSERT_EQ(s->outages.size(), 2u);
  EXPECT_DOUBLE_EQ(s->outages[1].metrics[kRmseH].mean, 2.0);
  EXPECT_DOUBLE_EQ(s->outages[1].metrics[kMaxH].mean, 4.0);
  // t(0.975, 2) = 4.302652729911275, s = 1.
  EXPECT_NEAR(s->outside.metrics[kRmseH].t_hi, 2.0 + 4.302652729911275 / std::sqrt(3.0),
              1e-9);
  EXPECT_EQ(s->outages[0].metrics[kEndH].n, 0);
  EvaluationReport fewer = ReportWithRmse(1.0, 3.0);
  fewer.outages.pop_back();
  EXPECT_FALSE(Summarize({ReportWithRmse(1.0, 3.0), fewer}).ok());
  EXPECT_FALSE(Summarize(std::vector<EvaluationReport>{}).ok());
}

TEST(ImprovementTest, OneMinusRatioForErrorsNaNForConsistency) {
  const StatusOr<ImprovementReport> imp =
      Improvement(ReportWithRmse(5.5, 3.0), ReportWithRmse(10.0, 3.0));
  ASSERT_TRUE(imp.ok());
  ASSERT_EQ(imp->outages.size(), 2u);
  EXPECT_NEAR(imp->outages[0][kRmseH], 0.45, 1e-15);
  EXPECT_NEAR(imp->outside[kMaxH], 0.45, 1e-15);
  EXPECT_TRUE(std::isnan(imp->outages[0][kNeesPos]));
  EXPECT_TRUE(std::isnan(imp->outages[0][kEndH]));  // NaN in both
  EvaluationReport fewer = ReportWithRmse(1.0, 3.0);
  fewer.outages.pop_back();
  EXPECT_FALSE(Improvement(fewer, ReportWithRmse(1.0, 3.0)).ok());
}

}  // namespace
}  // namespace bridgenav::evaluation
