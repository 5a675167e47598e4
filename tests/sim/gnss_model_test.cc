// GNSS model, satellite counts and outage injection.
#include "sim/gnss_model.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "core/geodesy.h"
#include "core/units.h"
#include "sim/outages.h"
#include "sim/satellites.h"
#include "sim/scenarios.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav::sim {
namespace {

SimulatedTruth ShortTruth(const Scenario& s, double rate_hz) {
  TruthOptions o;
  o.imu_rate_hz = rate_hz;
  o.t0_gps_s = s.t0_gps_s;
  o.start_lla = s.start_lla;
  return GenerateTruth(s.profile, o);
}

using ::bridgenav::testing::TempDir;

std::string TempFile(const TempDir& dir, const std::string& name,
                     const std::string& content) {
  const std::string path = dir.File(name);
  std::ofstream(path) << content;
  return path;
}

TEST(GnssModel, ZeroErrorGivesTheAntennaTruthWithLeverArm) {
  // A right turn at 10 m/s on a 50 m radius: the lever arm moves the
  // antenna by C_nb l and adds C_nb (w_nb_b x l) to the velocity.
  MotionProfileBuilder b(0.0, 10.0);
  b.Cruise(5.0).TurnRadius(kPi, 50.0).Cruise(5.0);
  Scenario s = StaticScenario(1.0, 0.0);
  const SimulatedTruth truth = [&] {
    TruthOptions o;
    o.t0_gps_s = s.t0_gps_s;
    o.start_lla = s.start_lla;
    return GenerateTruth(b.Build(0.0), o);
  }();
  GnssErrorProfile p = ZeroGnssErrorProfile();
  p.lever_arm_b_m = Eigen::Vector3d(0.3, 1.0, 1.5);
  const std::vector<double> t = GnssEpochTimes(truth, 1.0);
  const GnssSimulation g = SimulateGnss(truth, p, t, std::vector<int>(t.size(), 9), 1);
  ASSERT_EQ(g.data.samples.size(), t.size());
  const GnssSample& mid = g.data.samples[10];  // inside the turn
  const NavState<double> x = truth.Interpolate(mid.t);
  const Eigen::Vector3d l_n = x.q_nb * p.lever_arm_b_m;
  // Position: antenna = IMU + C_nb l (mm-level check of the ENU offset).
  EXPECT_LT((EnuDifference(x.lla, mid.lla) - l_n).norm(), 1e-6);
  // Velocity: yaw rate during the turn is up to 1.5 v / R = 0.3 rad/s about
  // body z (up, turning right = negative about up), so w x l has about
  // 0.3 m/s; check it against the analytic profile rate.
  const double t_rel = mid.t - truth.states.front().t;
  const Kinematics kin = b.Build(0.0).Evaluate(t_rel);
  const Eigen::Vector3d w_nb_b(0.0, 0.0, -kin.yaw_rate_radps);  // level: heading rate about -z
  const Eigen::Vector3d v_expected = x.v_n + x.q_nb * w_nb_b.cross(p.lever_arm_b_m);
  EXPECT_LT((mid.v_n - v_expected).norm(), 1e-3);  // central difference of q at 200 Hz
  EXPECT_GT((mid.v_n - x.v_n).norm(), 0.1);
  EXPECT_EQ(mid.num_satellites, 9);
}

TEST(GnssModel, NoFixBelowFourSatellitesAndInflation) {
  const Scenario s = StaticScenario(600.0, 0.0);
  const SimulatedTruth truth = ShortTruth(s, 10.0);
  const GnssErrorProfile p = Ublox7LikeProfile();
  const std::vector<double> t = GnssEpochTimes(truth, 1.0);
  ASSERT_EQ(t.size(), 601u);
  std::vector<int> n(t.size());
  for (size_t k = 0; k < t.size(); ++k) n[k] = static_cast<int>(k % 10);  // 0..9
  const GnssSimulation g = SimulateGnss(truth, p, t, n, 3);
  EXPECT_EQ(g.no_fix_epochs, 4 * 60 + 1);  // counts 0..3 (k = 600 has 0)
  EXPECT_EQ(g.data.samples.size(), t.size() - g.no_fix_epochs);
  const double base = std::hypot(1.5, 0.7);
  for (const GnssSample& f : g.data.samples) {
    ASSERT_GE(f.num_satellites, 4);
    const double expected = f.num_satellites == 4 ? 3.0 : (f.num_satellites == 5 ? 2.0 : 1.0);
    EXPECT_NEAR(f.pos_std.x(), expected * base, 1e-12);
    EXPECT_NEAR(f.vel_std.x(), expected * 0.1, 1e-12);
  }
}

TEST(GnssModel, DeterministicAndOutliers) {
  const Scenario s = StaticScenario(2000.0, 0.0);
  const SimulatedTruth truth = ShortTruth(s, 1.0);
  GnssErrorProfile p = Ublox7LikeProfile();
  p.outlier_probability = 0.01;
  const std::vector<double> t = GnssEpochTimes(truth, 1.0);
  const std::vector<int> n(t.size(), 9);
  const GnssSimulation a = SimulateGnss(truth, p, t, n, 5);
  const GnssSimulation b = SimulateGnss(truth, p, t, n, 5);
  const GnssSimulation c = SimulateGnss(truth, p, t, n, 6);
  ASSERT_EQ(a.data.samples.size(), b.data.samples.size());
  for (size_t k = 0; k < a.data.samples.size(); ++k) {
    EXPECT_EQ(a.data.samples[k].lla, b.data.samples[k].lla);
  }
  EXPECT_NE(a.data.samples[0].lla, c.data.samples[0].lla);
  // p = 0.01 over 2001 epochs, each jump lasting 3 epochs: expected about
  // 2001 * 0.01 / (1 + 0.02) * 3 = 59 outlier epochs; Poisson bounds 20..120.
  EXPECT_GT(a.outlier_epochs, 20);
  EXPECT_LT(a.outlier_epochs, 120);
  // Outlier epochs carry a ~15 m horizontal jump.
  int big = 0;
  for (const Eigen::Vector3d& e : a.pos_error_enu) big += e.head<2>().norm() > 9.0;
  EXPECT_GE(big, a.outlier_epochs / 2);
}

TEST(GnssProfile, DataFileEqualsBuiltInDefaultAndRoundTrips) {
  const TempDir temp_dir("bridgenav_sim");
  const StatusOr<GnssErrorProfile> f =
      LoadGnssErrorProfile(std::string(BRIDGENAV_SOURCE_DIR) + "/data/profiles/ublox7_like.yaml");
  ASSERT_TRUE(f.ok()) << f.status().message();
  const GnssErrorProfile d = Ublox7LikeProfile();
  for (const GnssErrorProfile* p : {&*f}) {
    EXPECT_EQ(p->name, d.name);
    EXPECT_EQ(p->rate_hz, d.rate_hz);
    EXPECT_EQ(p->gm_sigma_m, d.gm_sigma_m);
    EXPECT_EQ(p->gm_tc_s, d.gm_tc_s);
    EXPECT_EQ(p->white_sigma_m, d.white_sigma_m);
    EXPECT_EQ(p->vel_white_sigma_mps, d.vel_white_sigma_mps);
    EXPECT_EQ(p->outlier_probability, d.outlier_probability);
    EXPECT_EQ(p->outlier_magnitude_m, d.outlier_magnitude_m);
    EXPECT_EQ(p->outlier_duration_s, d.outlier_duration_s);
    EXPECT_EQ(p->lever_arm_b_m, d.lever_arm_b_m);
    EXPECT_EQ(p->min_satellites_for_fix, d.min_satellites_for_fix);
    EXPECT_EQ(p->inflation_4_sats, d.inflation_4_sats);
    EXPECT_EQ(p->inflation_5_sats, d.inflation_5_sats);
  }
  const StatusOr<GnssErrorProfile> r =
      LoadGnssErrorProfile(TempFile(temp_dir, "gnss_rt.yaml", GnssErrorProfileToYaml(d)));
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->white_sigma_m, d.white_sigma_m);
  EXPECT_EQ(r->lever_arm_b_m, d.lever_arm_b_m);

  const StatusOr<GnssErrorProfile> bad = LoadGnssErrorProfile(
      TempFile(temp_dir, "gnss_bad.yaml", "rate_hz: 1\nwhite_sigma_m: 0.7\n"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("gnss_bad.yaml:2"), std::string::npos)
      << bad.status().message();
}

TEST(Satellites, ShapeAroundOutages) {
  std::vector<double> t;
  for (int k = 0; k < 600; ++k) t.push_back(k);
  const std::vector<TimeWindow> w = {{100, 130, "a"}, {300, 480, "b"}};
  const std::vector<int> n = SimulateSatelliteCounts(t, w, SatelliteCountOptions(), 4);
  int zeros_in_b_middle = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    const bool inside = w[0].Contains(t[k]) || w[1].Contains(t[k]);
    if (inside) {
      EXPECT_LT(n[k], 4) << "t=" << t[k];
      EXPECT_GE(n[k], 0);
    } else {
      EXPECT_GE(n[k], 4) << "t=" << t[k];
    }
    // Within the 8 s ramp outside an edge: 4-5 satellites (inflated error).
    if ((t[k] > 92 && t[k] < 100) || (t[k] >= 130 && t[k] < 138)) {
      EXPECT_TRUE(n[k] == 4 || n[k] == 5) << "t=" << t[k];
    }
    if (t[k] < 50 || (t[k] > 160 && t[k] < 270)) {
      EXPECT_GE(n[k], 7);
      EXPECT_LE(n[k], 11);
    }
    if (t[k] >= 330 && t[k] < 450) zeros_in_b_middle += n[k] == 0;
  }
  // Mostly no satellite in the middle two thirds (P(0) = 0.6 of 120 epochs;
  // binomial std 5.4 -> at least 50).
  EXPECT_GE(zeros_in_b_middle, 50);
}

TEST(Outages, RelativeAndAbsoluteInjectionWithCounts) {
  GnssData d;
  for (int k = 0; k < 100; ++k) {
    GnssSample s;
    s.t = 1000.0 + k;
    d.samples.push_back(s);
  }
  OutageSchedule rel;
  rel.relative_to_first_epoch = true;
  rel.windows = {{10.0, 20.0, "x"}, {15.0, 25.0, "overlap"}, {90.0, 200.0, "tail"}};
  GnssData a = d;
  const StatusOr<OutageReport> ra = ApplyOutages(rel, &a);
  ASSERT_TRUE(ra.ok());
  EXPECT_EQ(ra->removed_per_window, (std::vector<int>{10, 10, 10}));
  EXPECT_EQ(ra->removed, 25);  // 10..24 and 90..99
  EXPECT_EQ(ra->kept, 75);
  EXPECT_EQ(a.samples.size(), 75u);
  for (const GnssSample& s : a.samples) {
    EXPECT_FALSE(s.t >= 1010.0 && s.t < 1025.0);
    EXPECT_LT(s.t, 1090.0);
  }
  OutageSchedule abs;
  abs.relative_to_first_epoch = false;
  abs.windows = {{1050.0, 1050.5, ""}};  // half-open: only t = 1050
  GnssData b = d;
  const StatusOr<OutageReport> rb = ApplyOutages(abs, &b);
  ASSERT_TRUE(rb.ok());
  EXPECT_EQ(rb->removed, 1);
  OutageSchedule bad;
  bad.windows = {{5.0, 5.0, ""}};
  EXPECT_FALSE(ApplyOutages(bad, &b).ok());
}

TEST(Outages, AbsoluteWindowsShiftOnlyRelativeSchedules) {
  OutageSchedule rel;
  rel.windows = {{10.0, 20.0, "x"}, {90.0, 200.0, "tail"}};
  const std::vector<TimeWindow> r = AbsoluteWindows(rel, 1000.0);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].start, 1010.0);
  EXPECT_EQ(r[0].end, 1020.0);
  EXPECT_EQ(r[0].label, "x");
  EXPECT_EQ(r[1].end, 1200.0);
  OutageSchedule abs = rel;
  abs.relative_to_first_epoch = false;
  const std::vector<TimeWindow> a = AbsoluteWindows(abs, 1000.0);
  EXPECT_EQ(a[0].start, 10.0);
  EXPECT_EQ(a[1].end, 200.0);
}

// 1 Hz fixes at t = 1000..1299 with the record's own gap at 1200..1229; the
// schedule cuts [50, 80) s after the first epoch: 30 epochs removed, the
// windows are the scheduled one and the record's gap [1200, 1230).
TEST(Outages, CutScheduledOutagesCutsAndKeepsTheRecordsOwnOutages) {
  const TempDir temp_dir("bridgenav_sim_cut");
  GnssData d;
  for (int k = 0; k < 300; ++k) {
    if (k >= 200 && k < 230) continue;
    GnssSample s;
    s.t = 1000.0 + k;
    s.num_satellites = 8;
    d.samples.push_back(s);
  }
  GnssData cut = d;
  const StatusOr<CutOutages> r = CutScheduledOutages(
      TempFile(temp_dir, "cut.yaml", "outages:\n  - {start_s: 50, end_s: 80, label: cut}\n"),
      5.0, &cut);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_TRUE(r->cut);
  EXPECT_EQ(r->scheduled, 1u);
  EXPECT_EQ(r->report.removed, 30);
  EXPECT_EQ(cut.samples.size(), d.samples.size() - 30);
  ASSERT_EQ(r->outages.size(), 2u);
  EXPECT_EQ(r->outages[0].start, 1050.0);
  EXPECT_EQ(r->outages[0].end, 1080.0);
  EXPECT_EQ(r->outages[0].label, "cut");
  EXPECT_EQ(r->outages[1].start, 1200.0);
  EXPECT_EQ(r->outages[1].end, 1230.0);
  // No schedule: nothing cut, the record's own outage only.
  GnssData same = d;
  const StatusOr<CutOutages> none = CutScheduledOutages("", 5.0, &same);
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->cut);
  EXPECT_EQ(same.samples.size(), d.samples.size());
  ASSERT_EQ(none->outages.size(), 1u);
  EXPECT_EQ(none->outages[0].start, 1200.0);
  // A bad file names itself and leaves the record alone.
  GnssData kept = d;
  const std::string bad = TempFile(temp_dir, "bad.yaml", "outages:\n  - {start_s: 5}\n");
  const StatusOr<CutOutages> e = CutScheduledOutages(bad, 5.0, &kept);
  ASSERT_FALSE(e.ok());
  EXPECT_NE(e.status().message().find("bad.yaml:2"), std::string::npos) << e.status().message();
  EXPECT_EQ(kept.samples.size(), d.samples.size());
}

TEST(Outages, ScheduleFileRoundTripAndStrictErrors) {
  const TempDir temp_dir("bridgenav_sim");
  OutageSchedule s;
  s.relative_to_first_epoch = false;
  s.windows = {{100.5, 130.0, "#1 tunnel"}, {200.0, 380.0, ""}};
  const StatusOr<OutageSchedule> r =
      LoadOutageSchedule(TempFile(temp_dir, "outages_rt.yaml", OutageScheduleToYaml(s)));
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_FALSE(r->relative_to_first_epoch);
  ASSERT_EQ(r->windows.size(), 2u);
  EXPECT_EQ(r->windows[0].start, 100.5);
  EXPECT_EQ(r->windows[0].label, "#1 tunnel");
  EXPECT_EQ(r->windows[1].end, 380.0);
  const StatusOr<OutageSchedule> bad = LoadOutageSchedule(
      TempFile(temp_dir, "outages_bad.yaml",
               "outages:\n  - {start_s: 1, end_s: 2}\n  - {start_s: 5, stop_s: 9}\n"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("outages_bad.yaml:3"), std::string::npos)
      << bad.status().message();
  const StatusOr<OutageSchedule> reversed = LoadOutageSchedule(
      TempFile(temp_dir, "outages_rev.yaml", "outages:\n  - {start_s: 9, end_s: 2}\n"));
  ASSERT_FALSE(reversed.ok());
  EXPECT_NE(reversed.status().message().find("end_s"), std::string::npos);
}

}  // namespace
}  // namespace bridgenav::sim

namespace bridgenav::sim {
namespace {

// fuzz_outage_schedule (std::terminate): a complex key ("? - {...}") at the
// top level made as<std::string>() throw YAML::TypedBadConversion. Now an
// error at its line.
TEST(OutageScheduleTest, ComplexKeyIsAnErrorNotACrash) {
  const std::string path = std::string(BRIDGENAV_SOURCE_DIR) +
                           "/tests/data/fuzz_regressions/outage_schedule_complex_key.yaml";
  const StatusOr<OutageSchedule> s = LoadOutageSchedule(path);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.status().message().find(path + ":3:"), std::string::npos) << s.status().message();
  EXPECT_NE(s.status().message().find("a key must be a plain name"), std::string::npos);
}

}  // namespace
}  // namespace bridgenav::sim
