// Golden-structure tests of the navigation report (report/navigation_report.h)
// on a small synthetic run whose errors are known exactly: a 120 s circle of
// radius 200 m at 10 Hz, GNSS at 1 Hz with one outage [40, 70) s, and a
// solution 1 m east of the reference outside the outage whose east error
// grows linearly to 31 m at the outage end (std 1 m, 5 m at the end).
// The page must contain the expected figures, with axis ranges that match
// the data, and no NaN or infinity in any coordinate.
#include "report/navigation_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "core/geodesy.h"
#include "core/units.h"
#include "report/html_document.h"
#include "tests/report/svg_test_util.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav::report {
namespace {

using ::testing::HasSubstr;

constexpr double kT0 = 1.4e9;  // GPS time of the first epoch [s]
const Eigen::Vector3d kOrigin(DegToRad(48.0), DegToRad(11.0), 500.0);

// Reference point at t (s after kT0) on the circle, ENU.
Eigen::Vector3d CircleEnu(double t) {
  const double a = 2 * kPi * t / 120.0;
  return {200.0 * std::sin(a), 200.0 * (1 - std::cos(a)), 0.0};
}

// East error of the solution [m]: 1 outside, 1 + (t - 40) during [40, 70).
double EastError(double t) { return t >= 40 && t < 70 ? 1.0 + (t - 40.0) : 1.0; }

struct SyntheticRun {
  NavigationReportInput in;
};

SyntheticRun MakeRun() {
  SyntheticRun r;
  const LocalEnu enu(kOrigin);
  for (int k = 0; k <= 1200; ++k) {
    const double t = 0.1 * k;
    TrajectoryPoint ref;
    ref.state.t = kT0 + t;
    ref.state.lla = enu.ToLla(CircleEnu(t));
    ref.state.q_nb = AttitudeToQnb(0, 0, 2 * kPi * t / 120.0);
    ref.has_velocity = false;
    ref.source = SolutionSource::kReference;
    r.in.reference.push_back(ref);
    TrajectoryPoint sol = ref;
    sol.state.lla = enu.ToLla(CircleEnu(t) + Eigen::Vector3d(EastError(t), 0, 0));
    const double sd = t >= 40 && t < 70 ? 1.0 + 4.0 * (t - 40.0) / 30.0 : 1.0;
    sol.pos_std = Eigen::Vector3d(sd, sd, 2.0);
    sol.source = SolutionSource::kFilter;
    if (k % 10 == 0 && (t < 40 || t >= 70)) {
      GnssSample g;
      g.t = ref.state.t;
      g.lla = ref.state.lla;
      r.in.gnss.samples.push_back(g);
    }
    if (r.in.solutions.empty()) r.in.solutions.push_back({"fs", {}, ""});
    r.in.solutions[0].trajectory.push_back(sol);
  }
  r.in.outages = DetectOutages(r.in.gnss, kMinOutageDurationS);
  return r;
}

std::string Page(const NavigationReportInput& in) {
  HtmlDocument doc("test");
  const Status st = AppendNavigationSections(in, &doc);
  EXPECT_TRUE(st.ok()) << st.message();
  return doc.Html();
}

TEST(NavigationReportTest, OutageIsDetectedAsConstructed) {
  const SyntheticRun r = MakeRun();
  ASSERT_EQ(r.in.outages.size(), 1u);
  EXPECT_NEAR(r.in.outages[0].start - kT0, 40.0, 1e-6);  // last fix 39 s + 1 s
  EXPECT_NEAR(r.in.outages[0].end - kT0, 70.0, 1e-6);
}

TEST(NavigationReportTest, PageHasTheExpectedFiguresWithMatchingRanges) {
  const SyntheticRun r = MakeRun();
  const std::string html = Page(r.in);
  const std::vector<std::string> svgs = SvgElements(html);
  // map, 1 zoomed outage, horizontal error, 3 per-outage bars, heading,
  // height (velocity: no reference velocity -> a note), NEES.
  ASSERT_EQ(svgs.size(), 9u) << html;
  for (const char* h : {"<h2>Map</h2>", "<h3>Each outage</h3>", "<h2>Horizontal error</h2>",
                        "<h2>Per-outage errors</h2>", "<h2>Consistency: position NEES</h2>"}) {
    EXPECT_THAT(html, HasSubstr(h));
  }
  EXPECT_THAT(html, HasSubstr("Horizontal velocity error: no solution carries this quantity."));
  // The map covers the circle (E in [-200, 201]: the 1 m east error at the east end, N in [0, 400]).
  const std::string& map = svgs[0];
  EXPECT_LE(SvgAttr(map, "data-x-min"), -200.0);
  EXPECT_GE(SvgAttr(map, "data-x-max"), 201.0);
  EXPECT_LE(SvgAttr(map, "data-y-min"), 0.0);
  EXPECT_GE(SvgAttr(map, "data-y-max"), 400.0);
  // Equal aspect widens one axis only: the other is the data + 4% padding.
  const double w = SvgAttr(map, "data-x-max") - SvgAttr(map, "data-x-min");
  const double h = SvgAttr(map, "data-y-max") - SvgAttr(map, "data-y-min");
  EXPECT_TRUE(std::abs(w - 401.0 * 1.08) < 1e-6 || std::abs(h - 400.0 * 1.08) < 1e-6)
      << w << " " << h;
  EXPECT_GE(CountOf(map, "class=\"bn-dots\""), 1u);  // GNSS epochs
  EXPECT_THAT(map, HasSubstr(">#1</text>"));        // outage label
  // Horizontal error: maximum 31 m (at 69.9 s, the last epoch inside),
  // 3-sigma band up to 3 sqrt(2) 4.987 = 21.2 m; y from 0 to the next tick.
  const std::string& herr = svgs[2];
  EXPECT_EQ(SvgAttr(herr, "data-y-min"), 0.0);
  EXPECT_GE(SvgAttr(herr, "data-y-max"), 30.9);
  EXPECT_LE(SvgAttr(herr, "data-y-max"), 40.0);
  EXPECT_NEAR(SvgAttr(herr, "data-x-min"), 0.0, 1e-9);
  EXPECT_NEAR(SvgAttr(herr, "data-x-max"), 120.0, 1e-9);
  EXPECT_EQ(CountOf(herr, "class=\"bn-band\""), 1u);
  EXPECT_EQ(CountOf(herr, "class=\"bn-span\""), 1u);  // the outage shaded
  // Bars: RMSE, max, end of the one outage; the max chart reaches 30.9 m.
  EXPECT_THAT(svgs[3], HasSubstr("class=\"bn-bars\""));
  EXPECT_GE(SvgAttr(svgs[4], "data-y-max"), 30.9);
  EXPECT_LE(SvgAttr(svgs[4], "data-y-max"), 40.0);
  // The table beside the bars: end error 30.9 m (the last 10 Hz epoch
  // before 70 s is 69.9 s: 1 + 29.9).
  EXPECT_THAT(html, HasSubstr("<td>30.90</td>"));
  // NEES on a log axis: outside the outage (1/1)^2 + 0 + 0 = 1, at the
  // end (30.9/4.987)^2 = 38.4: both inside the range.
  const std::string& nees = svgs.back();
  EXPECT_LE(SvgAttr(nees, "data-y-min"), 1.0);
  EXPECT_GE(SvgAttr(nees, "data-y-max"), 38.0);
  ExpectNoNonFiniteCoordinates(html);
}

TEST(NavigationReportTest, SameInputSameBytes) {
  const SyntheticRun r = MakeRun();
  EXPECT_EQ(Page(r.in), Page(r.in));
}

TEST(NavigationReportTest, ErrorsNameWhatIsWrong) {
  SyntheticRun r = MakeRun();
  HtmlDocument doc("t");
  NavigationReportInput none = r.in;
  none.solutions.clear();
  EXPECT_THAT(AppendNavigationSections(none, &doc).message(), HasSubstr("no solution"));
  NavigationReportInput late = r.in;
  for (TrajectoryPoint& p : late.solutions[0].trajectory) p.state.t += 1000;
  EXPECT_THAT(AppendNavigationSections(late, &doc).message(),
              HasSubstr("fs: no epoch inside the reference's time span"));
  NavigationReportInput dbg = r.in;
  dbg.solutions[0].debug_dir = "/nonexistent/dir";
  EXPECT_THAT(AppendNavigationSections(dbg, &doc).message(),
              HasSubstr("/nonexistent/dir: neither gnss_epochs.csv"));
}

class DebugSectionTest : public ::testing::Test {
 protected:
  testing::TempDir dir_{"bridgenav_debug_report"};
  void Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_.File(name)) << text;
  }
};

TEST_F(DebugSectionTest, NisGateFisAndBiasesFromGnssEpochsCsv) {
  std::string csv = "# comment\nt_s,dim,accepted,reset,nis,gate,mu_e,mu_n,eta,"
                    "bg_x_rad_per_s,std_bg_x_rad_per_s,ba_x_mps2,std_ba_x_mps2\n";
  for (int k = 0; k < 60; ++k) {
    const bool rejected = k % 10 == 7;  // 6 rejected, 54 accepted
    char row[256];
    std::snprintf(row, sizeof(row), "%.3f,6,%d,0,%g,16.81,%g,1,%g,%g,1e-5,%g,nan\n", kT0 + k,
                  rejected ? 0 : 1, rejected ? 40.0 : 1.0 + 0.1 * k, 1.0 + 0.01 * k,
                  1.0 + 0.02 * k, 1e-4, 0.01);
    csv += row;
  }
  Write("gnss_epochs.csv", csv);
  Write("smoother_windows.csv",
        "window,t0_s,t_end_s,status,reason,iterations,beta_id_gx,beta_gx\n"
        "0,1400000030.000,1400000080.000,smoother,,12,0.01,0.02\n");
  HtmlDocument doc("t");
  const Status st = AppendDebugSections("fs", dir_.path(), kT0, {}, &doc);
  ASSERT_TRUE(st.ok()) << st.message();
  const std::string html = doc.Html();
  EXPECT_THAT(html, HasSubstr("<h2>Filter internals: fs</h2>"));
  EXPECT_THAT(html, HasSubstr("accepted (54)"));
  EXPECT_THAT(html, HasSubstr("rejected by the gate (6)"));
  const std::vector<std::string> svgs = SvgElements(html);
  // NIS, FIS, gyro bias, accel bias, smoother beta ratio.
  ASSERT_EQ(svgs.size(), 5u);
  EXPECT_THAT(svgs[0], HasSubstr("data-n=\"54\""));
  EXPECT_THAT(svgs[0], HasSubstr("data-n=\"6\""));
  EXPECT_LE(SvgAttr(svgs[0], "data-y-min"), 1.0);   // log axis: decades around
  EXPECT_GE(SvgAttr(svgs[0], "data-y-max"), 40.0);  // 1 .. 40
  // Gyro bias 1e-4 rad/s = 20.6 deg/h with +-2.06 deg/h.
  EXPECT_LE(SvgAttr(svgs[2], "data-y-min"), RadPerSToDegPerHour(0.9e-4));
  EXPECT_GE(SvgAttr(svgs[2], "data-y-max"), RadPerSToDegPerHour(1.1e-4));
  EXPECT_THAT(html, HasSubstr("<td>30.0 (rel.)</td>"));
  // beta / beta_id = 2.
  EXPECT_GE(SvgAttr(svgs[4], "data-y-max"), 2.0);
  ExpectNoNonFiniteCoordinates(html);
}

TEST_F(DebugSectionTest, MalformedFileIsAnErrorNamingFileLineField) {
  Write("gnss_epochs.csv", "t_s,dim,accepted,reset,nis,gate,eta\n1,6,1,0,abc,16.8,1\n");
  HtmlDocument doc("t");
  const Status st = AppendDebugSections("fs", dir_.path(), 0, {}, &doc);
  EXPECT_THAT(st.message(), HasSubstr(dir_.File("gnss_epochs.csv") + ":2: field 'nis'"));
  Write("gnss_epochs.csv", "t_s,dim,accepted\n1,6,1\n");
  EXPECT_THAT(AppendDebugSections("fs", dir_.path(), 0, {}, &doc).message(),
              HasSubstr("field 'nis': missing column"));
  Write("gnss_epochs.csv", "t_s,dim,accepted,reset,nis,gate,eta\n1,6\n");
  EXPECT_THAT(AppendDebugSections("fs", dir_.path(), 0, {}, &doc).message(),
              HasSubstr(":2: field 'row': expected 7 fields, got 2"));
}

}  // namespace
}  // namespace bridgenav::report
