#include "evaluation/comparison.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace bridgenav::evaluation {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kT0 = 1000.0;

// A run with two outages [kT0 + 10, kT0 + 40) and [kT0 + 100, kT0 + 160)
// whose horizontal RMSE / max are (r1, 2 r1), (r2, 2 r2) and outside (o, 3 o).
SolutionRun OkRun(double r1, double r2, double o) {
  SolutionRun run;
  run.ok = true;
  run.report.reference_start_t = kT0;
  run.report.outages.resize(2);
  run.report.outages[0].window = {kT0 + 10.0, kT0 + 40.0, "#1"};
  run.report.outages[1].window = {kT0 + 100.0, kT0 + 160.0, "#2"};
  run.report.outages[0].values[kRmseH] = r1;
  run.report.outages[0].values[kMaxH] = 2.0 * r1;
  run.report.outages[1].values[kRmseH] = r2;
  run.report.outages[1].values[kMaxH] = 2.0 * r2;
  run.report.outside.values[kRmseH] = o;
  run.report.outside.values[kMaxH] = 3.0 * o;
  return run;
}

SolutionRun Failed(const std::string& message) {
  SolutionRun run;
  run.error = message;
  return run;
}

// Student-t quantiles (R: qt(0.975, 1), qt(0.975, 2)).
constexpr double kT975Dof1 = 12.706204736174698;
constexpr double kT975Dof2 = 4.302652729749464;

class SolutionComparisonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // Three seeds. Baseline "SOEKF": outage RMSE 10, 8, 12 / 20, 16, 40.
    runs_ = {{"SOEKF", {OkRun(10, 20, 2), OkRun(8, 16, 2), OkRun(12, 40, 4)}},
             {"FS(ML)", {OkRun(5, 10, 1), OkRun(6, 12, 1), Failed("diverged")}},
             {"FS(ACF2)",
              {Failed("needs the SOEKF"), Failed("needs the SOEKF"),
               Failed("needs the SOEKF")}},
             {"FS(ACF6)",
              {Failed("needs the SOEKF"), Failed("needs the SOEKF"),
               Failed("needs the SOEKF")}}};
    StatusOr<ComparisonSummary> s = SummarizeComparison(runs_, "SOEKF");
    ASSERT_TRUE(s.ok()) << s.status().message();
    summary_ = *s;
  }
  std::vector<SolutionRuns> runs_;
  ComparisonSummary summary_;
};

TEST_F(SolutionComparisonTest, ValuesAreMeanAndTIntervalOverTheSuccessfulSeeds) {
  ASSERT_EQ(summary_.seeds, 3);
  ASSERT_EQ(summary_.outages.size(), 2u);
  EXPECT_EQ(summary_.outages[1].start, kT0 + 100.0);
  const SolutionSummary& base = summary_.solutions[0];
  ASSERT_EQ(base.rows.size(), 4u);  // 2 outages, mean of outages, outside
  // Outage 1 RMSE over the three seeds: 10, 8, 12: mean 10, s = 2,
  // half width t(0.975, 2) * 2 / sqrt(3).
  const Interval& v = base.rows[0][0].value;
  EXPECT_EQ(v.n, 3);
  EXPECT_DOUBLE_EQ(v.mean, 10.0);
  EXPECT_NEAR(v.t_hi - v.mean, kT975Dof2 * 2.0 / std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(v.mean - v.t_lo, kT975Dof2 * 2.0 / std::sqrt(3.0), 1e-9);
  // Max of outage 2: 40, 32, 80.
  EXPECT_DOUBLE_EQ(base.rows[1][1].value.mean, (40.0 + 32.0 + 80.0) / 3.0);
  // Mean of outages per seed: 15, 12, 26.
  EXPECT_DOUBLE_EQ(base.rows[summary_.mean_row()][0].value.mean,
                   (15.0 + 12.0 + 26.0) / 3.0);
  // Outside RMSE 2, 2, 4; its max 6, 6, 12.
  EXPECT_DOUBLE_EQ(base.rows[summary_.outside_row()][0].value.mean, 8.0 / 3.0);
  EXPECT_DOUBLE_EQ(base.rows[summary_.outside_row()][1].value.mean, 8.0);
  // Percentiles (R type 7) of 8, 10, 12: 8.1 and 11.9.
  EXPECT_NEAR(v.p_lo, 8.1, 1e-12);
  EXPECT_NEAR(v.p_hi, 11.9, 1e-12);
  EXPECT_EQ(base.failed, 0);
}

TEST_F(SolutionComparisonTest, ImprovementIsPairedBySeedAndSkipsFailedRuns) {
  const SolutionSummary& fs = summary_.solutions[1];
  EXPECT_EQ(fs.failed, 1);
  EXPECT_EQ(fs.first_error, "run 3: diverged");
  // Values over seeds 0 and 1 only: outage 1 RMSE 5, 6.
  EXPECT_EQ(fs.rows[0][0].value.n, 2);
  EXPECT_DOUBLE_EQ(fs.rows[0][0].value.mean, 5.5);
  // d_i = 1 - a_i / b_i = 1 - 5/10, 1 - 6/8 = 0.5, 0.25 (seed 2 not paired).
  const ComparisonCell& c = fs.rows[0][0];
  EXPECT_EQ(c.improvement.n, 2);
  EXPECT_DOUBLE_EQ(c.improvement.mean, 0.375);
  const double half = kT975Dof1 * (0.25 / std::sqrt(2.0)) / std::sqrt(2.0);
  EXPECT_NEAR(c.improvement.t_hi - 0.375, half, 1e-12);
  // Ratio of the mean errors over the same seeds: 1 - 11 / 18.
  EXPECT_NEAR(c.improvement_of_means, 1.0 - 11.0 / 18.0, 1e-15);
  // Mean of outages: a = 7.5, 9; b = 15, 12: d = 0.5, 0.25.
  EXPECT_DOUBLE_EQ(fs.rows[summary_.mean_row()][0].improvement.mean, 0.375);
  // The baseline against itself: 0.
  EXPECT_DOUBLE_EQ(summary_.solutions[0].rows[0][0].improvement.mean, 0.0);
}

TEST_F(SolutionComparisonTest, SolutionThatFailedEverywhereHasNoNumbers) {
  const SolutionSummary& acf = summary_.solutions[2];
  EXPECT_EQ(acf.failed, 3);
  EXPECT_EQ(acf.rows[0][0].value.n, 0);
  EXPECT_TRUE(std::isnan(acf.rows[0][0].value.mean));
  EXPECT_EQ(acf.rows[0][0].improvement.n, 0);
  EXPECT_TRUE(std::isnan(acf.rows[0][0].improvement_of_means));
}

TEST_F(SolutionComparisonTest, MarkdownShowsIntervalsFailuresAndImprovement) {
  const std::string md = ComparisonMarkdown(summary_, "test");
  EXPECT_THAT(
      md, HasSubstr("| solution | #1 (30 s) | #2 (60 s) | mean of outages | outside |"));
  // SOEKF outage 1: 10.00 [5.03, 14.97] (10 -+ 4.3027 * 2 / sqrt(3) = 4.968).
  EXPECT_THAT(md, HasSubstr("| SOEKF | 10.00 [5.03, 14.97] |"));
  EXPECT_THAT(md, HasSubstr("| FS(ML) (failed (1/3)) | 5.50 ["));
  EXPECT_THAT(md, HasSubstr("| FS(ACF2) | failed (3/3) | failed (3/3) |"));
  EXPECT_THAT(md, HasSubstr("Improvement of the horizontal RMSE over SOEKF"));
  EXPECT_THAT(md, HasSubstr("| SOEKF | baseline |"));
  EXPECT_THAT(md, HasSubstr("| FS(ML) (failed (1/3)) | +38% ["));
  // Solutions that failed alike share one line.
  EXPECT_THAT(md, HasSubstr("- FS(ACF2), FS(ACF6): failed on 3 of 3 seeds; first: run 1: "
                            "needs the SOEKF\n"));
  EXPECT_THAT(md, HasSubstr("- FS(ML): failed on 1 of 3 seeds; first: run 3: diverged\n"));
  EXPECT_THAT(md, HasSubstr("#1 10.0-40.0 s, #2 100.0-160.0 s"));
}

TEST_F(SolutionComparisonTest, CsvAndJsonCarryTheSameNumbers) {
  const std::string csv = ComparisonCsv(summary_);
  // FS(ML), outage 1, RMSE: 2 runs ok of 3, mean 5.5, improvement 0.375.
  EXPECT_THAT(csv, HasSubstr("\nFS(ML),1,10,30,rmse_h_m,3,1,2,5.5,"));
  EXPECT_THAT(csv, HasSubstr(",2,0.375,"));
  EXPECT_THAT(csv, HasSubstr("\nSOEKF,mean_outages,,,rmse_h_m,3,0,3,17.666666666666"));
  const std::string runs = RunsCsv(runs_, {1, 2, 3});
  EXPECT_THAT(runs, HasSubstr("\n3,FS(ML),failed,diverged,,"));
  EXPECT_THAT(runs, HasSubstr("\n1,SOEKF,ok,,mean_outages,15,30,"));
  const std::string json = ComparisonJson(summary_, "\"scenario\": \"unit\"");
  EXPECT_THAT(json, HasSubstr("\"scenario\": \"unit\""));
  EXPECT_THAT(json, HasSubstr("\"name\": \"FS(ML)\", \"runs\": 3, \"failed\": 1"));
  EXPECT_THAT(json, HasSubstr("\"improvement_of_means\": 0.388888888888888"));
  EXPECT_THAT(json, Not(HasSubstr("nan")));
}

// Every error metric is aggregated in the report units (heading in degrees):
// the heading RMSE of outage 1 is 0.01, 0.02, 0.03 rad over three seeds.
TEST(ComparisonMetricsTest, HeadingAndRecoveryAreAggregatedInReportUnits) {
  std::vector<SolutionRun> runs = {OkRun(10, 20, 2), OkRun(8, 16, 2), OkRun(12, 40, 4)};
  for (int i = 0; i < 3; ++i) {
    runs[i].report.outages[0].values[kRmseHeading] = 0.01 * (i + 1);
    runs[i].report.outages[0].values[kRecovery] = 2.0 * (i + 1);
  }
  StatusOr<ComparisonSummary> s = SummarizeComparison({{"SOEKF", runs}}, "SOEKF");
  ASSERT_TRUE(s.ok()) << s.status().message();
  size_t heading = 0, recovery = 0;
  for (size_t k = 0; k < kComparisonMetrics.size(); ++k) {
    if (kComparisonMetrics[k] == kRmseHeading) heading = k;
    if (kComparisonMetrics[k] == kRecovery) recovery = k;
  }
  ASSERT_GT(heading, 0u);
  ASSERT_GT(recovery, 0u);
  const ComparisonCell& h = s->solutions[0].rows[0][heading];
  EXPECT_EQ(h.value.n, 3);
  EXPECT_NEAR(h.value.mean, 0.02 * 180.0 / M_PI, 1e-12);
  EXPECT_NEAR(s->solutions[0].rows[0][recovery].value.mean, 4.0, 1e-12);
  const std::string csv = ComparisonCsv(*s);
  EXPECT_NE(csv.find("SOEKF,1,10,30,rmse_heading_deg,3,0,3,"), std::string::npos) << csv;
}

TEST(ComparisonErrorsTest, MismatchedSeedsOrOutagesAreErrors) {
  std::vector<SolutionRuns> runs = {{"a", {OkRun(1, 2, 3)}},
                                    {"b", {OkRun(1, 2, 3), OkRun(1, 2, 3)}}};
  EXPECT_THAT(SummarizeComparison(runs, "a").status().message(),
              HasSubstr("'b' has 2 runs"));
  SolutionRun fewer = OkRun(1, 2, 3);
  fewer.report.outages.pop_back();
  runs = {{"a", {OkRun(1, 2, 3)}}, {"b", {fewer}}};
  EXPECT_THAT(SummarizeComparison(runs, "a").status().message(), HasSubstr("1 outages"));
}

TEST(ComparisonErrorsTest, MissingBaselineGivesNoImprovement) {
  const std::vector<SolutionRuns> runs = {{"a", {OkRun(1, 2, 3), OkRun(2, 2, 3)}}};
  const StatusOr<ComparisonSummary> s = SummarizeComparison(runs, "SOEKF");
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE(s->baseline_found);
  EXPECT_EQ(s->solutions[0].rows[0][0].improvement.n, 0);
  EXPECT_THAT(ComparisonMarkdown(*s, "x"), HasSubstr("the baseline SOEKF is not among"));
}

TEST(ComparisonErrorsTest, BaselineFailedEverywhereGivesANoteInsteadOfTheTable) {
  const std::vector<SolutionRuns> runs = {{"SOEKF", {Failed("not in this build")}},
                                          {"a", {OkRun(1, 2, 3)}}};
  const StatusOr<ComparisonSummary> s = SummarizeComparison(runs, "SOEKF");
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s->baseline_found);
  EXPECT_EQ(s->solutions[1].rows[0][0].improvement.n, 0);
  const std::string md = ComparisonMarkdown(*s, "x");
  EXPECT_THAT(md, HasSubstr("the baseline SOEKF failed on every seed"));
  EXPECT_THAT(md, Not(HasSubstr("### Improvement")));
  EXPECT_THAT(md, HasSubstr("1 seed; cells"));
  EXPECT_THAT(
      md, HasSubstr("| a | 1.00 | 2.00 | 1.50 | 3.00 |"));  // no interval with one seed
}

TEST(MeanOverOutagesTest, NanWhenAnyOutageIsUndefined) {
  SolutionRun r = OkRun(3, 5, 1);
  EXPECT_DOUBLE_EQ(MeanOverOutages(r.report, kRmseH), 4.0);
  r.report.outages[1].values[kRmseH] = kNaN;
  EXPECT_TRUE(std::isnan(MeanOverOutages(r.report, kRmseH)));
  r.report.outages.clear();
  EXPECT_TRUE(std::isnan(MeanOverOutages(r.report, kRmseH)));
}

}  // namespace
}  // namespace bridgenav::evaluation
