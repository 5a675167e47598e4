// The outage smoother and the offline refinement on simulated drives: a
// zero-noise IMU with perfect GNSS reproduces the truth through an outage, a
// forced solver failure keeps the filter's segment (marked), the backends
// leave the output outside the windows to the filter, the smoother cuts
// the filter's outage error on the freeway's first outages, and after a
// white-GNSS filter node 0's prior is shifted by the receiver's error.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/units.h"
#include "estimation/window_smoother.h"
#include "tests/estimation/smoother_test_util.h"

namespace bridgenav::estimation {
namespace {

// The first `seconds` of a simulation (IMU and GNSS).
void Truncate(double seconds, sim::SimulationResult* r) {
  const double t_end = r->truth.states.front().t + seconds;
  while (!r->imu.empty() && r->imu.back().t > t_end) r->imu.pop_back();
  auto& g = r->gnss.data.samples;
  while (!g.empty() && g.back().t > t_end) g.pop_back();
}

// The first `seconds` of scenario `sc`, seed 1, with the micro-iBB-like IMU
// and the u-blox-7-like GNSS, and the outage smoother's options for
// `solution` with the true noise model and `constraints`.
struct SeedOneDrive {
  sim::SimulationResult r;
  SmoothedNavigationOptions o;
};
SeedOneDrive MakeSeedOneDrive(const sim::Scenario& sc, double seconds, Solution solution,
                              const std::string& constraints = "none",
                              bool paper_filter = false) {
  const sim::ImuErrorProfile imu = sim::MicroIbbLikeProfile();
  const sim::GnssErrorProfile gp = sim::Ublox7LikeProfile();
  SeedOneDrive d{sim::RunSimulation(sc, imu, gp, 1), {}};
  Truncate(seconds, &d.r);
  d.o = DriveOptions(solution, Backend::kOutageSmoother, sim::TrueNoiseModel(imu), imu, gp,
                     constraints, paper_filter);
  return d;
}

// The drive with every window's solve forced to fail, then the same options'
// filter alone: a failed window must leave the filter's output as it is.
struct FailedAndFilterRuns {
  DriveRun failed, filter;
};
FailedAndFilterRuns RunForcedFailureAndFilter(SmoothedNavigationOptions o,
                                              const sim::SimulationResult& r) {
  o.smoother.inject_failure = [](int) { return true; };
  FailedAndFilterRuns runs;
  runs.failed = RunDrive(o, r.imu, r.gnss.data.samples);
  o.backend = Backend::kFilter;
  runs.filter = RunDrive(o, r.imu, r.gnss.data.samples);
  return runs;
}

// Zero-noise IMU, error-free GNSS (no lever arm: the simulator's antenna
// velocity differs from the lever-arm term by up to 8 mm/s at motion-segment
// boundaries, tests/filters/ins_gnss_filter_test.cc): over the freeway's
// first outage (30 s at 80-110 s) the smoother reproduces the truth within
// 1 cm, where the filter, started 0.3 deg off in heading, has drifted.
TEST(OutageSmootherTest, ZeroNoiseImuReproducesTheTruthThroughAnOutage) {
  sim::GnssErrorProfile gp = sim::ZeroGnssErrorProfile();
  sim::SimulationResult r =
      sim::RunSimulation(sim::FreewayScenario(), sim::ZeroImuErrorProfile(), gp, 3);
  Truncate(160.0, &r);
  const sim::ImuErrorProfile model_profile = sim::MicroIbbLikeProfile();
  SmoothedNavigationOptions o =
      DriveOptions(Solution::kEkf, Backend::kOutageSmoother, sim::TrueNoiseModel(model_profile),
                   model_profile, gp);
  o.nav.init.method = filters::InitMethod::kReference;
  Trajectory reference;
  for (const NavState<double>& s : r.truth.states) {
    TrajectoryPoint p;
    p.state = s;
    reference.push_back(p);
  }
  o.nav.filter.gnss_std.position_std_m = 0.01;
  o.nav.filter.gnss_std.vertical_std_ratio = 1.0;
  o.nav.filter.gnss_std.velocity_std_mps = 0.005;
  o.smoother.gnss_std = o.nav.filter.gnss_std;
  o.nav.P0 = ErrorStateMatrix::Identity() * 1e-6;
  o.nav.P0(kAtt + 2, kAtt + 2) = DegToRad(0.3) * DegToRad(0.3);
  const DriveRun run = RunDrive(o, r.imu, r.gnss.data.samples, &reference);
  ASSERT_EQ(run.summary.windows, 1);
  ASSERT_EQ(run.summary.smoothed, 1) << run.windows[0].reason;
  const TimeWindow outage = sim::FreewayScenario().AbsoluteOutages()[0];
  const WindowErrors e = HorizontalErrors(run.out, r.truth, outage.start, outage.end);
  EXPECT_GT(e.n, 290);  // 10 Hz output through the outage
  EXPECT_LT(e.max_m, 0.01);
  std::printf("zero-noise outage: smoother max horizontal error %.2e m over %d epochs\n",
              e.max_m, e.n);
  for (const TrajectoryPoint& p : run.out) {
    if (p.state.t > outage.start + 0.05 && p.state.t <= outage.end) {
      EXPECT_EQ(p.source, SolutionSource::kSmoother);
    }
  }
}

// A forced solver failure keeps the filter's output (bit for bit) over the
// window, marks it filter-fallback, and the run completes.
TEST(OutageSmootherTest, ForcedFailureKeepsTheFiltersSegment) {
  const auto [r, o] = MakeSeedOneDrive(sim::FreewayScenario(), 160.0, Solution::kEkf);
  const auto [smoothed, filter] = RunForcedFailureAndFilter(o, r);
  ASSERT_EQ(smoothed.summary.windows, 1);
  EXPECT_EQ(smoothed.summary.fallbacks, 1);
  EXPECT_EQ(smoothed.windows[0].reason, "forced failure (test hook)");
  ASSERT_EQ(smoothed.out.size(), filter.out.size());
  const TimeWindow outage = sim::FreewayScenario().AbsoluteOutages()[0];
  int marked = 0;
  for (size_t i = 0; i < filter.out.size(); ++i) {
    EXPECT_EQ(smoothed.out[i].state.t, filter.out[i].state.t);
    EXPECT_EQ(smoothed.out[i].state.lla, filter.out[i].state.lla);
    if (smoothed.out[i].source == SolutionSource::kFilterFallback) {
      ++marked;
      EXPECT_GT(smoothed.out[i].state.t, outage.start - 1.0);
    } else {
      EXPECT_EQ(smoothed.out[i].source, filter.out[i].source);
    }
  }
  // (last fix before the outage, GNSS back + t_post 30 s] at 10 Hz.
  EXPECT_NEAR(marked, 600, 15);
}

// The same first 160 s with the true noise: the outage smoother's RMSE over
// the 30 s outage is below the filter's (seed 1: 1.64 m against 4.78 m, the
// offline refinement 1.86 m; before the windows modelled the GNSS error on
// both sides of the outage, a 1GMP of 1.5 m per axis with a 60 s
// correlation time plus 0.7 m white, the smoother was at 3.12 m), outside
// the window the output is the filter's, and the offline refinement is no
// worse than the outage smoother over the outage.
TEST(OutageSmootherTest, CutsTheOutageErrorAndLeavesTheRestToTheFilter) {
  auto [r, o] = MakeSeedOneDrive(sim::FreewayScenario(), 160.0, Solution::kFs);
  const DriveRun smoothed = RunDrive(o, r.imu, r.gnss.data.samples);
  o.backend = Backend::kFilter;
  const DriveRun filter = RunDrive(o, r.imu, r.gnss.data.samples);
  o.backend = Backend::kFullSmoother;
  const DriveRun full = RunDrive(o, r.imu, r.gnss.data.samples);
  ASSERT_EQ(smoothed.summary.smoothed, 1) << smoothed.windows[0].reason;
  ASSERT_EQ(full.summary.smoothed, 1) << full.windows[0].reason;
  const TimeWindow outage = sim::FreewayScenario().AbsoluteOutages()[0];
  const WindowErrors es = HorizontalErrors(smoothed.out, r.truth, outage.start, outage.end);
  const WindowErrors ef = HorizontalErrors(filter.out, r.truth, outage.start, outage.end);
  const WindowErrors eo = HorizontalErrors(full.out, r.truth, outage.start, outage.end);
  std::printf("freeway seed 1, outage 1: RMSE filter %.2f m, outage smoother %.2f m, full %.2f m\n",
              ef.rmse_m, es.rmse_m, eo.rmse_m);
  EXPECT_LT(es.rmse_m, 0.8 * ef.rmse_m);
  EXPECT_LT(eo.rmse_m, 1.2 * es.rmse_m + 0.5);
  ASSERT_EQ(smoothed.out.size(), filter.out.size());
  const double window_start = smoothed.windows[0].t0;
  for (size_t i = 0; i < filter.out.size(); ++i) {
    const double t = filter.out[i].state.t;
    if (t <= outage.start - 1.0 || t > outage.end + o.t_post_s + 1.0) {
      EXPECT_EQ(smoothed.out[i].state.lla, filter.out[i].state.lla) << t;
      EXPECT_NE(smoothed.out[i].source, SolutionSource::kSmoother);
    }
  }
  EXPECT_NEAR(window_start, outage.start - o.t_pre_s, 1.01);
  // Standard deviations: finite in the window, and the smoother's
  // horizontal sigma in mid-outage is below the filter's.
  const auto at = [](const Trajectory& tr, double t) {
    for (const TrajectoryPoint& p : tr) {
      if (p.state.t >= t) return p;
    }
    return tr.back();
  };
  const double t_mid = 0.5 * (outage.start + outage.end);
  const TrajectoryPoint ps = at(smoothed.out, t_mid), pf = at(filter.out, t_mid);
  EXPECT_EQ(ps.source, SolutionSource::kSmoother);
  EXPECT_TRUE(std::isfinite(ps.pos_std.x()));
  EXPECT_LT(ps.pos_std.head<2>().norm(), pf.pos_std.head<2>().norm());
}

// The EM step's prior on (ln beta, ln sigma): with a noise model that
// carries identification's joint width (beta known to a factor 2.5, sigma
// to 1.3, their logs correlated at -0.95, so that q = 2 beta sigma^2 is
// pinned), the refined q of every axis stays closer to the model's than
// with the two independent priors of the same widths; the window's data
// move beta and sigma along the direction the prior leaves free.
TEST(OutageSmootherTest, JointStochasticPriorHoldsTheDrivingPsd) {
  SeedOneDrive d = MakeSeedOneDrive(sim::FreewayScenario(), 160.0, Solution::kFs);
  const sim::SimulationResult& r = d.r;
  SmoothedNavigationOptions& o = d.o;
  for (auto* triad : {&o.smoother.noise.gyro, &o.smoother.noise.accel}) {
    for (AxisNoiseModel& a : *triad) {
      AxisNoiseUncertainty u;
      u.source = "test";
      u.gm_beta_per_s = {0.0, a.gm_beta_per_s / 2.5, a.gm_beta_per_s * 2.5};
      u.gm_sigma = {0.0, a.gm_sigma / 1.3, a.gm_sigma * 1.3};
      u.gm_log_psd_sd = 0.1;
      u.gm_log_beta_log_sigma_corr = -0.95;
      a.uncertainty = u;
    }
  }
  o.smoother.em_iterations = 3;
  const auto run = [&](bool joint) {
    SmoothedNavigationOptions oj = o;
    oj.smoother.joint_stochastic_prior = joint;
    return RunDrive(oj, r.imu, r.gnss.data.samples);
  };
  const DriveRun with_joint = run(true), independent = run(false);
  ASSERT_EQ(with_joint.summary.smoothed, 1) << with_joint.windows[0].reason;
  ASSERT_EQ(independent.summary.smoothed, 1) << independent.windows[0].reason;
  const auto log_q_moves = [](const WindowResult& w, int a) {
    return std::abs(std::log(w.beta_refined[a] / w.beta_identified[a]) +
                    2.0 * std::log(w.sigma_refined[a] / w.sigma_identified[a]));
  };
  double joint_sum = 0.0, independent_sum = 0.0, joint_beta = 0.0, independent_beta = 0.0;
  for (int a = 0; a < 6; ++a) {
    const WindowResult& wj = with_joint.windows[0];
    const WindowResult& wi = independent.windows[0];
    std::printf("axis %d: |d ln q| joint %.4f independent %.4f; d ln beta joint %+.4f "
                "independent %+.4f\n",
                a, log_q_moves(wj, a), log_q_moves(wi, a),
                std::log(wj.beta_refined[a] / wj.beta_identified[a]),
                std::log(wi.beta_refined[a] / wi.beta_identified[a]));
    joint_sum += log_q_moves(wj, a);
    independent_sum += log_q_moves(wi, a);
    joint_beta += std::abs(std::log(wj.beta_refined[a] / wj.beta_identified[a]));
    independent_beta += std::abs(std::log(wi.beta_refined[a] / wi.beta_identified[a]));
    // Every axis the data move: q less with the joint prior.
    if (log_q_moves(wi, a) > 1e-3) {
      EXPECT_LT(log_q_moves(wj, a), log_q_moves(wi, a)) << a;
    }
  }
  // Measured (seed 1, freeway 0-160 s, outage 1): sum of |d ln q| 0.039
  // against 0.065 (0.60x), sum of |d ln beta| 0.071 against 0.024 (2.9x).
  EXPECT_LT(joint_sum, 0.8 * independent_sum);
  EXPECT_GT(joint_beta, 1.5 * independent_beta);
}

// A stop inside an outage with the land-vehicle constraints (downtown seed
// 1, outage 3: 120 s from 1100 s, the vehicle at rest at 1138-1193 s). The
// window's initial values inside the gap are a free IMU propagation, metres
// per second off by then, so the stationary factors are gated by the
// filter's speed (which its ZUPT holds at 0): the stop's nodes get the ZUPT
// and ZARU factors, and the smoother beats the filter over the outage. When
// the gate used the initial values, the smoother let the stop drift 10 m and
// came out at 6.2 m against the filter's 1.9 m (commit f613291). With the
// GNSS position-error states (on with the constraints) every window is
// smoothed; before they were smoother states, two of this drive's five
// windows failed the GNSS-fit check against the filter's innovations.
TEST(OutageSmootherTest, StopInsideAnOutageIsHeldByTheStationaryFactors) {
  const sim::Scenario sc = sim::DowntownScenario();
  auto [r, o] = MakeSeedOneDrive(sc, 1300.0, Solution::kFs, "nhc,zupt,zaru");
  o.smoother.max_solver_time_s = 600.0;
  const DriveRun smoothed = RunDrive(o, r.imu, r.gnss.data.samples);
  o.backend = Backend::kFilter;
  const DriveRun filter = RunDrive(o, r.imu, r.gnss.data.samples);
  ASSERT_EQ(smoothed.summary.windows, 3);
  EXPECT_EQ(smoothed.summary.smoothed, 3);
  const TimeWindow outage = sc.AbsoluteOutages()[2];
  const WindowErrors es = HorizontalErrors(smoothed.out, r.truth, outage.start, outage.end);
  const WindowErrors ef = HorizontalErrors(filter.out, r.truth, outage.start, outage.end);
  std::printf("downtown seed 1, outage 3 (a 55 s stop): RMSE filter %.2f m, smoother %.2f m, "
              "max %.2f / %.2f m; %d stationary nodes\n",
              ef.rmse_m, es.rmse_m, ef.max_m, es.max_m, smoothed.windows[2].zupt_nodes);
  // Measured 1.32 m against 1.86 m (max 1.69 against 6.15 m).
  EXPECT_LT(es.rmse_m, 0.85 * ef.rmse_m);
  EXPECT_LT(es.max_m, 2.5);
  // The stop's 55 nodes and those of the stops in the 30 s margins.
  EXPECT_GE(smoothed.windows[2].zupt_nodes, 60);
}

// Horizontal NEES (2-dof, 2 when consistent) of the output's position std
// against the truth over [a, b].
double HorizontalNees(const Trajectory& out, const sim::SimulatedTruth& truth, double a,
                      double b) {
  double sum = 0.0;
  int n = 0;
  for (const TrajectoryPoint& p : out) {
    if (p.state.t < a || p.state.t > b) continue;
    const Eigen::Vector3d d = EnuDifference(truth.Interpolate(p.state.t).lla, p.state.lla);
    sum += std::pow(d[0] / p.pos_std[0], 2) + std::pow(d[1] / p.pos_std[1], 2);
    ++n;
  }
  return sum / n;
}

// After a filter that takes the GNSS error as white (the paper's fs,
// gnss.error_states: false), node 0's prior is the filter's state shifted by the
// receiver's error s g_0 (factors/gnss_error_factor.h). Without the shift
// the filter's position, whose P knows nothing of the 1.5 m correlated
// error, pins node 0 to it: over the freeway's first outage (30 s, seed 1)
// the smoothed error is larger and its std too small.
TEST(OutageSmootherTest, WhiteFilterPriorShiftFreesNodeZeroFromTheFixesError) {
  const sim::Scenario sc = sim::FreewayV1Scenario();
  auto [r, o] = MakeSeedOneDrive(sc, 200.0, Solution::kFs, "none", /*paper_filter=*/true);
  o.smoother.max_solver_time_s = 600.0;
  ASSERT_TRUE(o.smoother.gnss_error.enabled);
  ASSERT_FALSE(o.nav.filter.gnss_error.enabled);
  const DriveRun shifted = RunDrive(o, r.imu, r.gnss.data.samples);
  o.smoother.white_filter_prior_shift = false;
  const DriveRun plain = RunDrive(o, r.imu, r.gnss.data.samples);
  ASSERT_EQ(shifted.summary.smoothed, 1);
  ASSERT_EQ(plain.summary.smoothed, 1);
  const TimeWindow outage = sc.AbsoluteOutages()[0];
  const WindowErrors es = HorizontalErrors(shifted.out, r.truth, outage.start, outage.end);
  const WindowErrors ep = HorizontalErrors(plain.out, r.truth, outage.start, outage.end);
  const double ns = HorizontalNees(shifted.out, r.truth, outage.start, outage.end);
  const double np = HorizontalNees(plain.out, r.truth, outage.start, outage.end);
  std::printf("freeway-v1 seed 1, outage 1 (30 s): RMSE shifted %.2f m, plain %.2f m; "
              "horizontal NEES %.2f / %.2f\n",
              es.rmse_m, ep.rmse_m, ns, np);
  // Measured 1.64 m against 2.27 m, NEES 2.66 against 6.21. One outage of
  // one seed, deterministic: the bounds sit between the two, a third of the
  // way from the measured values (0.85 of 2.27 m, 4 and 0.6 x 6.21); over seeds 1-5
  // the shift takes the freeway's mean outage RMSE from 6.37 to 6.20 m
  // (docs/smoother.md).
  EXPECT_LT(es.rmse_m, 0.85 * ep.rmse_m);
  EXPECT_LT(ns, 4.0);
  EXPECT_LT(ns, 0.6 * np);
}

// smoother.reinit_filter: the filter continues from the window's end state.
// The window then ends at the output point that triggered it, and the
// first output after it is one propagation step (0.1 s) from the smoothed
// end state, where without the option the filter's own estimate stands,
// about a metre away (freeway-v1 seed 1, the first outage, with the
// constraints and so the filter's GNSS error states, which are replaced
// too). A failed window leaves the filter alone.
TEST(OutageSmootherTest, ReinitFilterContinuesFromTheWindowsEndState) {
  const sim::Scenario sc = sim::FreewayV1Scenario();
  auto [r, o] = MakeSeedOneDrive(sc, 200.0, Solution::kFs, "nhc,zupt,zaru");
  o.smoother.max_solver_time_s = 600.0;
  ASSERT_TRUE(o.nav.filter.gnss_error.enabled);
  const DriveRun plain = RunDrive(o, r.imu, r.gnss.data.samples);
  o.reinit_filter = true;
  const DriveRun reinit = RunDrive(o, r.imu, r.gnss.data.samples);
  ASSERT_EQ(plain.summary.smoothed, 1);
  ASSERT_EQ(reinit.summary.smoothed, 1);
  EXPECT_EQ(plain.summary.reinits, 0);
  EXPECT_EQ(reinit.summary.reinits, 1);
  // The jump from the last smoothed point to the first filter point after
  // it, less the motion v dt.
  const auto jump = [](const DriveRun& run, double* t_end) {
    for (size_t i = 1; i < run.out.size(); ++i) {
      const TrajectoryPoint &a = run.out[i - 1], &b = run.out[i];
      if (a.source != SolutionSource::kSmoother || b.source == SolutionSource::kSmoother) continue;
      *t_end = a.state.t;
      const Eigen::Vector3d d = EnuDifference(a.state.lla, b.state.lla);
      return (d - a.state.v_n * (b.state.t - a.state.t)).norm();
    }
    return std::numeric_limits<double>::quiet_NaN();
  };
  double t_plain = 0.0, t_reinit = 0.0;
  const double j_plain = jump(plain, &t_plain), j_reinit = jump(reinit, &t_reinit);
  std::printf("freeway-v1 seed 1, window 1: jump after the window %.3f m without the "
              "re-initialisation, %.4f m with it\n",
              j_plain, j_reinit);
  EXPECT_NEAR(t_reinit, reinit.windows[0].t_end, 1e-6);
  EXPECT_NEAR(t_reinit, t_plain, 0.11);  // the triggering output point
  // 0.1 s of propagation: the acceleration term a dt^2 / 2, centimetres.
  EXPECT_LT(j_reinit, 0.05);
  EXPECT_GT(j_plain, 0.2);
  // The filter's own estimate takes over before the window's end point in
  // the output: the points before the window are the same.
  ASSERT_EQ(plain.out.size(), reinit.out.size());
  for (size_t i = 0; i < plain.out.size() && plain.out[i].state.t < reinit.windows[0].t0; ++i) {
    EXPECT_EQ(plain.out[i].state.lla, reinit.out[i].state.lla);
  }
  // A window that fails keeps the filter's segment and does not touch the
  // filter: the output is the filter's own run, point for point.
  const auto [failed, filter] = RunForcedFailureAndFilter(o, r);
  EXPECT_EQ(failed.summary.fallbacks, 1);
  EXPECT_EQ(failed.summary.reinits, 0);
  ASSERT_EQ(failed.out.size(), filter.out.size());
  for (size_t i = 0; i < filter.out.size(); ++i) {
    EXPECT_EQ(failed.out[i].state.lla, filter.out[i].state.lla) << filter.out[i].state.t;
  }
}

// The largest horizontal distance between two runs' smoothed points (the
// same output times).
double LargestSmoothedDifference(const DriveRun& a, const DriveRun& b) {
  EXPECT_EQ(a.out.size(), b.out.size());
  double worst = 0.0;
  for (size_t i = 0; i < std::min(a.out.size(), b.out.size()); ++i) {
    if (a.out[i].source != SolutionSource::kSmoother) continue;
    EXPECT_EQ(b.out[i].source, SolutionSource::kSmoother) << a.out[i].state.t;
    worst = std::max(worst, EnuDifference(a.out[i].state.lla, b.out[i].state.lla)
                                .head<2>()
                                .norm());
  }
  return worst;
}

// The four runs of a FIS-scale option's test: the default, the option with
// the filter's own scales, the option with the scales fixed by the test hook,
// and that fixed setting's equivalent without the option. Every run smooths
// its one window; the fixed run is its equivalent to rounding, and both
// option runs move the smoothed trajectory by more than a millimetre.
void ExpectScaleOptionRuns(const char* fixed_name, const DriveRun& plain, const DriveRun& own,
                           const DriveRun& fixed, const DriveRun& equivalent) {
  for (const DriveRun* run : {&plain, &own, &fixed, &equivalent}) {
    ASSERT_EQ(run->summary.smoothed, 1);
  }
  const double d_same = LargestSmoothedDifference(fixed, equivalent);
  const double d_own = LargestSmoothedDifference(own, plain);
  const double d_fixed = LargestSmoothedDifference(fixed, plain);
  std::printf("largest horizontal difference: %s vs its equivalent %.2e m, the filter's scales "
              "vs off %.3f m, %s vs off %.3f m\n",
              fixed_name, d_same, d_own, fixed_name, d_fixed);
  EXPECT_LT(d_same, 1e-6);
  EXPECT_GT(d_own, 1e-3);
  EXPECT_GT(d_fixed, 1e-3);
}

// smoother.fis_q_scales: each IMU segment's white-noise PSDs times the FIS's
// eta over it. With every epoch's eta set to 2.5 (the test hook) the window
// is the one with process_noise_scale 2.5 and the option off, to rounding;
// with the filter's own eta it differs from the default (freeway seed 1, the
// first outage, FS).
TEST(OutageSmootherTest, FisQScalesMultiplyTheSegmentsWhiteNoise) {
  auto [r, o] = MakeSeedOneDrive(sim::FreewayScenario(), 160.0, Solution::kFs);
  o.smoother.max_solver_time_s = 600.0;
  const DriveRun plain = RunDrive(o, r.imu, r.gnss.data.samples);
  SmoothedNavigationOptions q = o;
  q.smoother.fis_q_scales = true;
  const DriveRun own_eta = RunDrive(q, r.imu, r.gnss.data.samples);
  double eta_min = 1e300, eta_max = 0.0;
  q.smoother.edit_input = [&](WindowInput* in) {
    for (FilterEpoch& e : in->epochs) {
      eta_min = std::min(eta_min, e.fis_q_scale);
      eta_max = std::max(eta_max, e.fis_q_scale);
      e.fis_q_scale = 2.5;
    }
  };
  const DriveRun fixed_eta = RunDrive(q, r.imu, r.gnss.data.samples);
  SmoothedNavigationOptions scaled = o;
  scaled.smoother.process_noise_scale *= 2.5;
  const DriveRun scaled_q = RunDrive(scaled, r.imu, r.gnss.data.samples);
  std::printf("the filter's eta over the window: %.3f - %.3f\n", eta_min, eta_max);
  EXPECT_GT(eta_max, 1.05 * eta_min);  // the FIS moved it: the option has something to do
  ExpectScaleOptionRuns("eta 2.5", plain, own_eta, fixed_eta, scaled_q);
}

// smoother.fis_r_scales: each GNSS factor's variances times the FIS's mu at
// that epoch. Without the GNSS error states, mu = 4 on every row of every
// epoch is the same window as every fix's reported std doubled with the
// option off, to rounding.
TEST(OutageSmootherTest, FisRScalesMultiplyTheGnssVariances) {
  auto [r, o] = MakeSeedOneDrive(sim::FreewayScenario(), 160.0, Solution::kFs);
  o.smoother.max_solver_time_s = 600.0;
  o.smoother.gnss_error.enabled = false;
  const DriveRun plain = RunDrive(o, r.imu, r.gnss.data.samples);
  SmoothedNavigationOptions mu = o;
  mu.smoother.fis_r_scales = true;
  const DriveRun own_mu = RunDrive(mu, r.imu, r.gnss.data.samples);
  int scaled_rows = 0;
  const bool use_velocity = o.smoother.use_velocity;
  mu.smoother.edit_input = [&scaled_rows, use_velocity](WindowInput* in) {
    for (FilterEpoch& e : in->epochs) {
      const int dim = e.fix.has_velocity && use_velocity ? 6 : 3;
      e.fis_r_scale.setConstant(dim, 4.0);
      scaled_rows += dim;
    }
  };
  const DriveRun fixed_mu = RunDrive(mu, r.imu, r.gnss.data.samples);
  SmoothedNavigationOptions doubled = o;
  doubled.smoother.edit_input = [](WindowInput* in) {
    for (FilterEpoch& e : in->epochs) {
      ASSERT_TRUE(e.fix.pos_std.allFinite() && e.fix.vel_std.allFinite());
      e.fix.pos_std *= 2.0;
      e.fix.vel_std *= 2.0;
    }
  };
  const DriveRun doubled_std = RunDrive(doubled, r.imu, r.gnss.data.samples);
  EXPECT_GT(scaled_rows, 6 * 50);  // 60 s of 1 Hz fixes with velocity
  ExpectScaleOptionRuns("mu 4", plain, own_mu, fixed_mu, doubled_std);
}

// The per-window summary row has one field per header column, and its last
// four are the odometer nodes and the refined vehicle block (degrees for
// the mounting angles).
TEST(WindowSummaryCsvTest, RowMatchesTheHeaderAndEndsWithTheVehicleBlock) {
  WindowResult r;
  r.ok = true;
  r.reason = "a, b";  // the comma must not split the field
  r.termination = "CONVERGENCE";
  r.odometer_nodes = 181;
  r.vehicle = Eigen::Vector3d(DegToRad(2.0), DegToRad(-3.5), 0.003);
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::stringstream ss(line.substr(0, line.size() - 1));  // without the newline
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    return f;
  };
  const std::vector<std::string> h = split(WindowSummaryCsvHeader());
  const std::vector<std::string> row = split(WindowSummaryCsvRow(3, r));
  ASSERT_EQ(row.size(), h.size());
  const size_t n = h.size();
  EXPECT_EQ(h[n - 4], "odometer_nodes");
  EXPECT_EQ(row[n - 4], "181");
  EXPECT_EQ(h[n - 3], "mount_pitch_deg");
  EXPECT_NEAR(std::stod(row[n - 3]), 2.0, 1e-8);
  EXPECT_EQ(h[n - 2], "mount_yaw_deg");
  EXPECT_NEAR(std::stod(row[n - 2]), -3.5, 1e-8);
  EXPECT_EQ(h[n - 1], "odo_scale");
  EXPECT_NEAR(std::stod(row[n - 1]), 0.003, 1e-12);
}

}  // namespace
}  // namespace bridgenav::estimation
