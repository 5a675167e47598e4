// Tests of report/comparison_report.h: the Figure-11 panels over seeds
// (one per outage, the mean and outside for the RMSE; the max without
// outside), bars at the mean over the seeds with the t-interval whiskers,
// colour by solution family.
#include "report/comparison_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/report/svg_test_util.h"

namespace bridgenav::report {
namespace {

using ::testing::HasSubstr;

evaluation::EvaluationReport RunWith(double rmse1, double rmse2) {
  evaluation::EvaluationReport r;
  r.reference_start_t = 0;
  for (double v : {rmse1, rmse2}) {
    evaluation::WindowMetrics w;
    w.window = {100.0 * (r.outages.size() + 1), 100.0 * (r.outages.size() + 1) + 30.0, ""};
    w.epochs = 300;
    w.values[evaluation::kRmseH] = v;
    w.values[evaluation::kMaxH] = 2 * v;
    r.outages.push_back(w);
  }
  r.outside.values[evaluation::kRmseH] = 1.0;
  r.outside.values[evaluation::kMaxH] = 3.0;
  r.outside.epochs = 1000;
  return r;
}

TEST(SolutionFamilyTest, DropsTheDigits) {
  EXPECT_EQ(SolutionFamily("FS(BURG-ARP6)"), "FS(BURG-ARP)");
  EXPECT_EQ(SolutionFamily("FS(BURG-ARP2)"), SolutionFamily("FS(BURG-ARP8)"));
  EXPECT_NE(SolutionFamily("FS(ML)"), SolutionFamily("SOEKF"));
}

TEST(ComparisonReportTest, PanelsPerOutageWithIntervalsOverSeeds) {
  std::vector<evaluation::SolutionRuns> runs(3);
  runs[0].name = "SOEKF";
  runs[1].name = "FS(BURG-ARP2)";
  runs[2].name = "FS(BURG-ARP6)";
  // Outage 1 RMSE over three seeds: SOEKF 10, 12, 14 (mean 12, t-interval
  // 12 -+ 4.303 * 2 / sqrt(3) = [7.03, 16.97]).
  for (double s : {10.0, 12.0, 14.0}) {
    for (int k = 0; k < 3; ++k) {
      evaluation::SolutionRun r;
      r.ok = true;
      r.report = RunWith(s / (k + 1), 5.0);
      runs[k].runs.push_back(r);
    }
  }
  const StatusOr<evaluation::ComparisonSummary> summary =
      evaluation::SummarizeComparison(runs, "SOEKF", {1, 2, 3});
  ASSERT_TRUE(summary.ok()) << summary.status().message();
  HtmlDocument doc("t");
  AppendComparisonSections(*summary, "test, seeds 1-3", evaluation::IntervalKind::kTMean, &doc);
  const std::string html = doc.Html();
  const std::vector<std::string> svgs = SvgElements(html);
  // RMSE: 2 outages + mean + outside; max: 2 outages + mean.
  ASSERT_EQ(svgs.size(), 7u);
  EXPECT_THAT(svgs[0], HasSubstr("Outage #1 (30 s)"));
  EXPECT_THAT(svgs[3], HasSubstr("Outside the outages"));
  EXPECT_EQ(CountOf(svgs[0], "class=\"bn-bar\""), 3u);
  EXPECT_EQ(CountOf(svgs[0], "class=\"bn-whisker\""), 3u);
  // The y axis reaches the highest whisker, 16.97 m -> ticks 0, 5, .., 20.
  EXPECT_GE(SvgAttr(svgs[0], "data-y-max"), 16.97);
  EXPECT_LE(SvgAttr(svgs[0], "data-y-max"), 20.0);
  EXPECT_THAT(svgs[0], HasSubstr(" SOEKF: 12.000</title>"));  // bar tooltip: the mean
  // Both BURG solutions share a colour, SOEKF has another.
  EXPECT_EQ(CountOf(svgs[0], std::string("fill=\"") + SeriesColor(1) + "\""), 2u);
  EXPECT_EQ(CountOf(svgs[0], std::string("fill=\"") + SeriesColor(0) + "\""), 1u);
  // The comparison tables follow.
  EXPECT_THAT(html, HasSubstr("<h2>Tables</h2>"));
  EXPECT_THAT(html, HasSubstr("<table>"));
  ExpectNoNonFiniteCoordinates(html);
}

}  // namespace
}  // namespace bridgenav::report
