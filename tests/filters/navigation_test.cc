// A whole simulated drive through RunNavigation: the micro-iBB-like MEMS IMU
// (turn-on bias up to 0.5 deg/s) and u-blox-7-like GNSS of the freeway
// scenario, static initialisation, the true noise model.
#include "filters/navigation.h"

#include <gtest/gtest.h>

#include "core/geodesy.h"
#include "core/rotation.h"
#include "core/run_config.h"
#include "core/sensor_setup.h"
#include "core/trajectory_tools.h"
#include "core/units.h"
#include "sim/scenarios.h"
#include "sim/simulation.h"

namespace bridgenav::filters {
namespace {

struct DriveErrors {
  NavigationSummary summary;
  double rms_outside_m = 0.0;    // horizontal RMS at GNSS epochs outside outages
  double heading_err_deg = 0.0;  // |heading error| 60 s after motion start
  double end_err_m = 0.0;        // horizontal error at the last GNSS epoch
};

// The options of `solution` as `bridgenav run` builds them.
NavigationOptions SolutionOptions(Solution solution, const ImuNoiseModel& noise) {
  RunConfig c;
  c.constraints.enabled = "none";  // the filter alone (tests/filters/constraints_*)
  c.filter.solution = solution;
  c.fis.rule_file = std::string(BRIDGENAV_SOURCE_DIR) + "/data/fis/fis_soekf.fll";
  return NavigationOptionsFromConfig(c, noise).value();
}

DriveErrors RunDrive(const sim::Scenario& sc, Solution solution, uint64_t seed) {
  const sim::ImuErrorProfile imu = sim::MicroIbbLikeProfile();
  const sim::GnssErrorProfile gnss = sim::Ublox7LikeProfile();
  const sim::SimulationResult r = sim::RunSimulation(sc, imu, gnss, seed);
  NavigationOptions o = SolutionOptions(solution, sim::TrueNoiseModel(imu));
  o.filter.lever_arm_b_m = gnss.lever_arm_b_m;
  o.init.method = InitMethod::kStatic;
  o.init.lever_arm_b_m = gnss.lever_arm_b_m;
  o.P0 = InitialCovariance(sim::TrueSensorSetup(imu, gnss));
  o.output_interval_s = 0.1;
  Trajectory out;
  VectorImuSource src(r.imu);
  DriveErrors e;
  e.summary = RunNavigation(o, &src, r.gnss.data.samples, nullptr, [&](const TrajectoryPoint& p) {
                out.push_back(p);
                return Status::Ok();
              }).value();
  const std::vector<TimeWindow> outages = sc.AbsoluteOutages();
  double sum2 = 0.0;
  int n = 0;
  for (const GnssSample& g : r.gnss.data.samples) {
    if (g.t < e.summary.t_start + 1.0) continue;
    bool in_outage = false;
    for (const TimeWindow& w : outages) in_outage = in_outage || (g.t >= w.start && g.t < w.end + 5.0);
    if (in_outage) continue;
    const auto est = InterpolateTrajectory(out, g.t, 0.2);
    if (!est.ok()) continue;
    const NavState<double> truth = r.truth.Interpolate(g.t);
    sum2 += EnuDifference(truth.lla, est->lla).head<2>().squaredNorm();
    ++n;
  }
  e.rms_outside_m = std::sqrt(sum2 / n);
  const double t_end = r.gnss.data.samples.back().t;
  const auto est_end = InterpolateTrajectory(out, t_end, 0.2);
  e.end_err_m = est_end.ok() ? EnuDifference(r.truth.Interpolate(t_end).lla, est_end->lla)
                                   .head<2>()
                                   .norm()
                             : 1e9;
  const double t_check = e.summary.t_start + 60.0;
  const NavState<double> est = InterpolateTrajectory(out, t_check, 0.2).value();
  const NavState<double> truth = r.truth.Interpolate(t_check);
  e.heading_err_deg = std::abs(RadToDeg(
      WrapPi(QnbToAttitude(est.q_nb).z() - QnbToAttitude(truth.q_nb).z())));
  return e;
}

void Print(const char* drive, Solution m, const DriveErrors& e) {
  std::printf("%s %s: RMS outside outages %.2f m, heading error at motion + 60 s %.2f deg, "
              "%lld updates, %lld rejected, %lld resets\n",
              drive, ToString(m), e.rms_outside_m, e.heading_err_deg,
              static_cast<long long>(e.summary.filter.updates),
              static_cast<long long>(e.summary.filter.rejected),
              static_cast<long long>(e.summary.filter.resets));
}

// Outside the outages every solution follows GNSS of ~1.5 m (1GMP) + 0.7 m
// (white) horizontal error per axis: RMS below 4 m (KF-GINS with the truth's
// initial state: 3.44 m on this drive, issue 7), except soekf, whose biases
// are random constants without process noise: it becomes overconfident and
// needs divergence resets (seed 1: 86 m RMS outside outages; the paper's
// baseline without stochastic modelling, reported as measured). 60 s after
// the start of motion the heading (from the GNSS course, then estimated) is
// within 3 deg (KF-GINS starts moving 5-25 deg off without a static
// alignment).
TEST(NavigationTest, FreewayDriveWithStaticAlignment) {
  for (Solution m : {Solution::kEkfRw, Solution::kEkf, Solution::kSoekfGm, Solution::kFs,
                     Solution::kSoekf}) {
    const DriveErrors e = RunDrive(sim::FreewayScenario(), m, 1);
    Print("freeway", m, e);
    if (m != Solution::kSoekf) {
      EXPECT_LT(e.rms_outside_m, 4.0) << ToString(m);
      EXPECT_LT(e.end_err_m, 10.0) << ToString(m);
    }
    EXPECT_LT(e.heading_err_deg, 3.0) << ToString(m);
    EXPECT_EQ(e.summary.init.method_used, InitMethod::kStatic);
    EXPECT_GT(e.summary.filter.updates, 290) << ToString(m);  // of 319 fixes
  }
}

// The 50-minute downtown drive (urban canyon GNSS, five outages up to 310 s):
// the static alignment and the GNSS course give the heading within 3 deg 60
// s after the motion start, and the filter follows GNSS outside the outages
// (seed 1: 2.4 m RMS, ekf-rw and fs).
TEST(NavigationTest, DowntownDriveWithStaticAlignment) {
  for (Solution m : {Solution::kEkfRw, Solution::kFs}) {
    const DriveErrors e = RunDrive(sim::DowntownScenario(), m, 1);
    Print("downtown", m, e);
    EXPECT_LT(e.heading_err_deg, 3.0) << ToString(m);
    EXPECT_LT(e.rms_outside_m, 4.0) << ToString(m);
  }
}

// Divergence: from 300 s on every fix is 200 m north of the truth (a
// permanent jump the gate rejects). After divergence_count = 10 consecutive
// rejected epochs the filter re-initialises position and velocity from the
// fix, counts it, marks the output epoch `filter-reset`, and then follows the
// shifted fixes.
// A jump whose NIS / dim after the 30 s gap lies in (gate / dim, 100].
constexpr double kModerateJumpM = 30.0;

struct DivergenceRun {
  NavigationSummary summary;
  std::vector<TrajectoryPoint> resets;
  double last_err = 0.0;
};

// From t_jump on every fix is jump_m north of the truth; fixes in
// [t_jump - gap_s, t_jump) are removed (an outage before the jump).
DivergenceRun RunWithJump(double jump_after_s, double gap_s, double jump_m = 200.0,
                          double inflation_max = 100.0, int count_after_gap = 2) {
  sim::Scenario sc = sim::FreewayScenario();
  sc.outages.clear();
  const sim::SimulationResult r = sim::RunSimulation(sc, sim::ZeroImuErrorProfile(),
                                                     sim::ZeroGnssErrorProfile(), 3);
  std::vector<GnssSample> gnss = r.gnss.data.samples;
  const double t_jump = gnss.front().t + jump_after_s;
  std::vector<GnssSample> kept;
  for (const GnssSample& g : gnss) {
    if (g.t < t_jump - gap_s || g.t >= t_jump) kept.push_back(g);
  }
  gnss = kept;
  for (GnssSample& g : gnss) {
    if (g.t >= t_jump) g.lla = OffsetLla(g.lla, Eigen::Vector3d(0.0, jump_m, 0.0));
    g.pos_std = Eigen::Vector3d(0.5, 0.5, 1.0);
    g.vel_std = Eigen::Vector3d::Constant(0.05);
  }
  const Trajectory reference = sim::TruthToTrajectory(r.truth, 20);
  NavigationOptions o = SolutionOptions(Solution::kEkf, sim::TrueNoiseModel(sim::MicroIbbLikeProfile()));
  o.init.method = InitMethod::kReference;
  o.output_interval_s = 1.0;
  o.filter.divergence_inflation_max = inflation_max;
  o.filter.divergence_count_after_gap = count_after_gap;
  DivergenceRun out;
  std::vector<TrajectoryPoint>& resets = out.resets;
  double& last_err = out.last_err;
  VectorImuSource src(r.imu);
  out.summary =
      RunNavigation(o, &src, gnss, &reference, [&](const TrajectoryPoint& p) {
        if (p.source == SolutionSource::kFilterReset) resets.push_back(p);
        const Eigen::Vector3d shifted =
            OffsetLla(r.truth.Interpolate(p.state.t).lla, Eigen::Vector3d(0.0, jump_m, 0.0));
        last_err = EnuDifference(shifted, p.state.lla).head<2>().norm();
        return Status::Ok();
      }).value();
  return out;
}

TEST(NavigationTest, DivergenceIsDetectedReinitialisedAndMarked) {
  const DivergenceRun d = RunWithJump(300.0, 0.0);
  EXPECT_EQ(d.summary.filter.resets, 1);
  EXPECT_EQ(d.summary.filter.rejected, 9);  // the 10th divergent epoch resets instead
  ASSERT_EQ(d.resets.size(), 1u);
  EXPECT_NEAR(d.resets[0].state.t - d.summary.t_start, 300.0 + 9.0, 1.0);
  EXPECT_LT(d.last_err, 1.0);  // on the shifted fixes at the end
}

// After an outage (no update accepted for divergence_gap_s = 10 s) two
// divergent epochs reset: the first fix after the 30 s gap is rejected, the
// second resets.
TEST(NavigationTest, AfterAnOutageTwoDivergentEpochsReset) {
  const DivergenceRun d = RunWithJump(300.0, 30.0);
  EXPECT_EQ(d.summary.filter.resets, 1);
  EXPECT_EQ(d.summary.filter.rejected, 1);
  ASSERT_EQ(d.resets.size(), 1u);
  EXPECT_NEAR(d.resets[0].state.t - d.summary.t_start, 300.0 + 1.0, 1.0);
  EXPECT_LT(d.last_err, 1.0);
  // 200 m after 30 s: NIS / dim far above divergence_inflation_max.
  EXPECT_EQ(d.summary.filter.inflations, 0);
}

// A smaller jump after the same outage: lambda = NIS / dim is at most
// divergence_inflation_max, so the second divergent epoch inflates P and is
// used (counted as a reset, marked in the output, no fix rejected after it),
// and the solution then follows the shifted fixes. With inflation off the
// same run re-initialises instead.
TEST(NavigationTest, AfterAnOutageAModerateJumpInflatesTheCovariance) {
  const DivergenceRun d = RunWithJump(300.0, 30.0, kModerateJumpM);
  EXPECT_EQ(d.summary.filter.inflations, 1);
  EXPECT_EQ(d.summary.filter.resets, 1);
  EXPECT_EQ(d.summary.filter.rejected, 1);
  ASSERT_EQ(d.resets.size(), 1u);
  EXPECT_NEAR(d.resets[0].state.t - d.summary.t_start, 300.0 + 1.0, 1.0);
  EXPECT_LT(d.last_err, 1.0);
  const DivergenceRun off = RunWithJump(300.0, 30.0, kModerateJumpM, 0.0);
  EXPECT_EQ(off.summary.filter.inflations, 0);
  EXPECT_EQ(off.summary.filter.resets, 1);
  EXPECT_LT(off.last_err, 1.0);
  // The default divergence_count_after_gap = 1: the first fix after the gap
  // is inflated and used, none rejected.
  const DivergenceRun first = RunWithJump(300.0, 30.0, kModerateJumpM, 100.0, 1);
  EXPECT_EQ(first.summary.filter.inflations, 1);
  EXPECT_EQ(first.summary.filter.rejected, 0);
  ASSERT_EQ(first.resets.size(), 1u);
  EXPECT_NEAR(first.resets[0].state.t - first.summary.t_start, 300.0, 1.0);
  EXPECT_LT(first.last_err, 1.0);
}

}  // namespace
}  // namespace bridgenav::filters

namespace bridgenav::filters {
namespace {

// init reference: the state of the reference at its first epoch after the
// first IMU sample; no interval is left out at the start (no gap bridged),
// and a zero-noise IMU with error-free GNSS stays on the truth.
TEST(NavigationTest, ReferenceInitStartsWithoutAGap) {
  sim::Scenario sc = sim::FreewayScenario();
  sc.outages.clear();
  const sim::SimulationResult r = sim::RunSimulation(sc, sim::ZeroImuErrorProfile(),
                                                     sim::ZeroGnssErrorProfile(), 3);
  const Trajectory reference = sim::TruthToTrajectory(r.truth, 20);  // 10 Hz
  NavigationOptions o;
  o.filter.noise = sim::TrueNoiseModel(sim::MicroIbbLikeProfile());
  o.filter.gnss_std.position_std_m = 0.05;
  o.filter.gnss_std.velocity_std_mps = 0.02;
  o.init.method = InitMethod::kReference;
  ErrorState s0;
  s0 << 0.05, 0.05, 0.05, 0.01, 0.01, 0.01, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-3, 1e-3, 1e-3;
  o.P0 = s0.cwiseAbs2().asDiagonal();
  VectorImuSource src(r.imu);
  double max_h = 0.0;
  const NavigationSummary sum =
      RunNavigation(o, &src, r.gnss.data.samples, &reference, [&](const TrajectoryPoint& p) {
        max_h = std::max(max_h,
                         EnuDifference(r.truth.Interpolate(p.state.t).lla, p.state.lla).head<2>().norm());
        return Status::Ok();
      }).value();
  EXPECT_EQ(sum.init.method_used, InitMethod::kReference);
  EXPECT_EQ(sum.imu.gaps_bridged, 0);
  EXPECT_NEAR(sum.t_start, reference[1].state.t, 1e-9);  // after the first 5 ms sample
  EXPECT_LT(max_h, 0.01);
}

}  // namespace
}  // namespace bridgenav::filters
