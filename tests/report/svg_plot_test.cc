// Tests of report/svg_plot.h: nice ticks, axis ranges that match the data,
// equal aspect, NaN handling (never in the SVG), thinning of long series,
// bars and their whiskers.
#include "report/svg_plot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "tests/report/svg_test_util.h"

namespace bridgenav::report {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

TEST(NiceTicksTest, OneTwoFiveSteps) {
  // Loose labelling, step the nice number nearest range / 5: 0..97 -> 20.
  EXPECT_THAT(NiceTicks(0, 97), ElementsAre(0, 20, 40, 60, 80, 100));
  EXPECT_THAT(NiceTicks(3, 47), ElementsAre(0, 10, 20, 30, 40, 50));
  EXPECT_THAT(NiceTicks(0, 120), ElementsAre(0, 20, 40, 60, 80, 100, 120));
  const std::vector<double> t = NiceTicks(-0.013, 0.021);
  ASSERT_GE(t.size(), 3u);
  EXPECT_LE(t.front(), -0.013);
  EXPECT_GE(t.back(), 0.021);
  EXPECT_NEAR(t[1] - t[0], 0.005, 1e-15);  // 0.034 / 5 = 0.0068 -> 0.005
  // A flat range is widened by one unit of its magnitude.
  const std::vector<double> flat = NiceTicks(5, 5);
  EXPECT_LT(flat.front(), 5);
  EXPECT_GT(flat.back(), 5);
}

TEST(NiceTicksTest, LogTicksAreDecades) {
  EXPECT_THAT(LogTicks(0.03, 420), ElementsAre(0.01, 0.1, 1, 10, 100, 1000));
  EXPECT_THAT(LogTicks(1, 10), ElementsAre(1, 10));
}

TEST(NiceTicksTest, FormatTickUsesTheStepsDecimals) {
  EXPECT_EQ(FormatTick(0.25, 0.05), "0.25");
  EXPECT_EQ(FormatTick(1500, 500), "1500");
  EXPECT_EQ(FormatTick(2.5, 2.5), "2.5");
  EXPECT_EQ(FormatTick(-0.0, 1), "0");
  EXPECT_EQ(FormatTick(1e-5, 1e-5), "1e-05");
}

TEST(PlotTest, AutoRangeCoversTheDataWithinOneTick) {
  Plot p("t");
  LineStyle s;
  p.AddLine({0, 10, 20}, {3.2, 47.5, 12.0}, s, "a");
  const auto [x0, x1] = p.XRange();
  const auto [y0, y1] = p.YRange();
  EXPECT_EQ(x0, 0);
  EXPECT_EQ(x1, 20);
  EXPECT_EQ(y0, 0);   // ticks 0, 10, .., 50
  EXPECT_EQ(y1, 50);
  const std::string svg = p.Svg("f");
  EXPECT_EQ(SvgAttr(svg, "data-y-max"), 50);
  EXPECT_EQ(SvgAttr(svg, "data-x-min"), 0);
  // Spans and horizontal lines do not widen the x axis; fixed limits win.
  p.AddXSpans({{-100, 5}}, kOrange, 0.2, "outage");
  EXPECT_EQ(p.XRange().first, 0);
  p.y().min = 10;
  EXPECT_EQ(p.YRange().first, 10);
}

TEST(PlotTest, EqualAspectHasTheSameScaleOnBothAxes) {
  Plot p("map", 760, 400);
  p.set_equal_aspect(true);
  LineStyle s;
  p.AddLine({0, 1000}, {0, 10}, s, "track");
  p.AddLine({0, 1}, {0, 1}, s, "second legend row? no: short");
  const std::string svg = p.Svg("m");
  const double w = SvgAttr(svg, "data-x-max") - SvgAttr(svg, "data-x-min");
  const double h = SvgAttr(svg, "data-y-max") - SvgAttr(svg, "data-y-min");
  // Plot area: 760 - 72 - 18 px wide, 400 - 24 - 6 - 40 px high.
  EXPECT_NEAR(w / 670.0, h / 330.0, 1e-9 * w);
  EXPECT_LE(SvgAttr(svg, "data-x-min"), 0);
  EXPECT_GE(SvgAttr(svg, "data-x-max"), 1000);
}

TEST(PlotTest, NonFiniteValuesNeverReachTheSvgAndBreakTheLine) {
  Plot p("nan");
  LineStyle s;
  p.AddLine({0, 1, 2, 3, 4, 5}, {1, 2, kNaN, 4, INFINITY, 6}, s, "with gaps");
  p.AddDots({0, kNaN, 2}, {1, 1, -INFINITY}, kBlue, 2, "dots");
  p.AddBand({0, 1, 2}, {0, kNaN, 0}, {1, 1, 1}, kBlue, 0.2, "band");
  p.AddHLine(kNaN, s, "");
  const std::string svg = p.Svg("n");
  ExpectNoNonFiniteCoordinates(svg);
  // {0,1} and {3} are the finite runs: one polyline (a single point draws nothing).
  EXPECT_EQ(CountOf(svg, "class=\"bn-line\""), 1);
  EXPECT_THAT(svg, HasSubstr("data-n=\"1\""));  // one finite dot
}

TEST(PlotTest, LongSeriesAreThinnedPerPixelColumnKeepingTheExtremes) {
  Plot p("long", 760, 300);
  std::vector<double> x, y;
  const double spike = std::sin(123456 * 0.001) + 50.0;
  for (int i = 0; i < 200000; ++i) {
    x.push_back(i * 0.01);
    y.push_back(std::sin(i * 0.001) + (i == 123456 ? 50.0 : 0.0));  // one spike
  }
  LineStyle s;
  p.AddLine(x, y, s, "");
  const std::string svg = p.Svg("l");
  const size_t a = svg.find("points=\"") + 8;
  const std::string pts = svg.substr(a, svg.find('"', a) - a);
  std::vector<double> py;
  for (size_t c = pts.find(','); c != std::string::npos; c = pts.find(',', c + 1)) {
    py.push_back(std::strtod(pts.c_str() + c + 1, nullptr));
  }
  // At most 4 points per pixel column of the 670 px wide plot area.
  EXPECT_LE(py.size(), 4u * 671u);
  EXPECT_GT(py.size(), 670u);
  const double y0 = SvgAttr(svg, "data-y-min"), y1 = SvgAttr(svg, "data-y-max");
  EXPECT_GE(y1, spike);  // the spike sets the range ...
  EXPECT_LT(y1, spike + 10.0);  // ... within one tick (-10, 0, .., 60: step 10)
  // ... and is drawn: plot area from y = 30 px (top) to 260 px (bottom).
  const double spike_px = 30.0 + (y1 - spike) / (y1 - y0) * 230.0;
  EXPECT_NEAR(*std::min_element(py.begin(), py.end()), spike_px, 0.051);
}

TEST(BarChartTest, RangeFromZeroToTheHighestWhiskerAndNaNDrawsNoBar) {
  BarChart b("bars", {"#1", "#2", "#3"});
  b.AddSeries("a", kBlue, {1.0, kNaN, 7.5}, {0.5, kNaN, 6.0}, {1.5, kNaN, 12.2});
  b.AddSeries("b", kVermillion, {2.0, 3.0, 4.0});
  EXPECT_EQ(b.YRange().first, 0);
  EXPECT_EQ(b.YRange().second, 14);  // ticks 0, 2, .., 14 cover 12.2
  const std::string svg = b.Svg("b");
  EXPECT_EQ(CountOf(svg, "class=\"bn-bar\""), 5);
  EXPECT_EQ(CountOf(svg, "class=\"bn-whisker\""), 2);
  ExpectNoNonFiniteCoordinates(svg);
}

TEST(SvgTest, TextIsEscaped) {
  Plot p("a < b & \"c\"");
  const std::string svg = p.Svg("e");
  EXPECT_THAT(svg, HasSubstr("a &lt; b &amp; &quot;c&quot;"));
  EXPECT_EQ(svg.find("a < b"), std::string::npos);
}

TEST(PaletteTest, OkabeItoInOrderThenRepeats) {
  EXPECT_STREQ(SeriesColor(0), "#0072B2");
  EXPECT_STREQ(SeriesColor(1), "#D55E00");
  EXPECT_STREQ(SeriesColor(8), SeriesColor(0));
}

}  // namespace
}  // namespace bridgenav::report
