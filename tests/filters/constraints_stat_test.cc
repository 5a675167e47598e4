// The land-vehicle constraints on the simulated downtown drive (stop and
// go: 54% of it at rest), seed 1, fs with the true noise model, static
// alignment (filters/constraints.h, docs/constraints.md):
//  - the stationary detector against the truth, per IMU epoch;
//  - ZARU makes the vertical gyro bias converge.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "core/nav_state.h"
#include "core/sensor_setup.h"
#include "core/imu_source.h"
#include "filters/navigation.h"
#include "sim/scenarios.h"
#include "sim/simulation.h"

namespace bridgenav::filters {
namespace {

struct NavRun {
  NavigationSummary summary;
  double bgz = 0.0, bgz_std = 0.0, t_last = 0.0;  // at the last GNSS epoch
};

// The options every test here runs: fs with the true noise model, static
// alignment, 1 s outputs, the constraint settings of `c` (solution and FIS
// rule file are set here) and the GNSS lever arm in the IMU's axes.
NavigationOptions FsOptions(RunConfig c, const sim::ImuErrorProfile& imu,
                            const sim::GnssErrorProfile& gnss,
                            const Eigen::Vector3d& lever_b) {
  c.filter.solution = Solution::kFs;
  c.fis.rule_file = std::string(BRIDGENAV_SOURCE_DIR) + "/data/fis/fis_soekf.fll";
  NavigationOptions o = NavigationOptionsFromConfig(c, sim::TrueNoiseModel(imu)).value();
  o.filter.lever_arm_b_m = lever_b;
  o.init.method = InitMethod::kStatic;
  o.init.lever_arm_b_m = lever_b;
  o.P0 = InitialCovariance(sim::TrueSensorSetup(imu, gnss));
  o.output_interval_s = 1.0;
  return o;
}

// The IMU record of a sensor mounted with C_bs (sensor -> vehicle body).
std::vector<ImuSample> TurnedImu(std::vector<ImuSample> imu, const Eigen::Matrix3d& C_bs) {
  for (ImuSample& s : imu) {
    s.dtheta = C_bs.transpose() * s.dtheta;
    s.dvel = C_bs.transpose() * s.dvel;
  }
  return imu;
}

NavRun Navigate(const sim::SimulationResult& r, const sim::ImuErrorProfile& imu,
             const sim::GnssErrorProfile& gnss, const std::string& constraints,
             double gnss_until = 1e300) {
  RunConfig c;
  c.constraints.enabled = constraints;
  NavigationOptions o = FsOptions(c, imu, gnss, gnss.lever_arm_b_m);
  NavRun run;
  // The bias and its sigma at the last output (the filter seen through
  // on_start, alive for the whole run).
  const InsGnssFilter* filter = nullptr;
  o.on_start = [&filter](const InsGnssFilter& f) {
    filter = &f;
    return Status::Ok();
  };
  std::vector<GnssSample> fixes;
  for (const GnssSample& g : r.gnss.data.samples) {
    if (g.t <= gnss_until) fixes.push_back(g);
  }
  VectorImuSource src(r.imu);
  run.summary = RunNavigation(o, &src, fixes, nullptr, [&](const TrajectoryPoint& p) {
                  run.bgz = filter->state().bg.z();
                  run.bgz_std = std::sqrt(filter->covariance()(kBg + 2, kBg + 2));
                  run.t_last = p.state.t;
                  return Status::Ok();
                }).value();
  return run;
}

class DowntownConstraintsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    imu_ = new sim::ImuErrorProfile(sim::MicroIbbLikeProfile());
    gnss_ = new sim::GnssErrorProfile(sim::Ublox7LikeProfile());
    r_ = new sim::SimulationResult(
        sim::RunSimulation(sim::DowntownScenario(), *imu_, *gnss_, 1, true));
  }
  static void TearDownTestSuite() {
    delete r_;
    delete imu_;
    delete gnss_;
  }
  // The true vertical gyro bias at time t: turn-on plus both coloured parts.
  static double TrueBgz(double t) {
    const auto& e = r_->imu_errors;
    const double t0 = r_->imu.front().t;
    const size_t k = std::min(e.gyro_gm.size() - 1,
                              static_cast<size_t>(std::max(0.0, (t - t0) * 200.0)));
    return e.gyro_turn_on.z() + e.gyro_gm[k].z() + e.gyro_gm2[k].z();
  }
  static sim::ImuErrorProfile* imu_;
  static sim::GnssErrorProfile* gnss_;
  static sim::SimulationResult* r_;
};
sim::ImuErrorProfile* DowntownConstraintsTest::imu_ = nullptr;
sim::GnssErrorProfile* DowntownConstraintsTest::gnss_ = nullptr;
sim::SimulationResult* DowntownConstraintsTest::r_ = nullptr;

// Precision: of the time the detector calls rest, the share the truth is at
// rest (speed < 0.05 m/s); recall: of the true rest after the alignment, the
// share the detector found.
TEST_F(DowntownConstraintsTest, DetectorPrecisionAndRecall) {
  const NavRun run = Navigate(*r_, *imu_, *gnss_, "nhc,zupt,zaru");
  const auto& iv = run.summary.constraints.stationary;
  ASSERT_FALSE(iv.empty());
  size_t j = 0;
  double detected = 0.0, both = 0.0, truth_rest = 0.0;
  const double dt = 1.0 / r_->truth.imu_rate_hz;
  const double t_from = run.summary.t_start;
  for (const NavState<double>& s : r_->truth.states) {
    if (s.t < t_from) continue;
    while (j < iv.size() && iv[j].second < s.t) ++j;
    const bool det = j < iv.size() && iv[j].first <= s.t && s.t <= iv[j].second;
    const bool rest = s.v_n.norm() < 0.05;
    detected += det ? dt : 0.0;
    truth_rest += rest ? dt : 0.0;
    both += det && rest ? dt : 0.0;
  }
  const double precision = both / detected, recall = both / truth_rest;
  std::printf("detector: %zu intervals, %.0f s detected, %.0f s at rest in the truth, "
              "precision %.3f, recall %.3f\n",
              iv.size(), detected, truth_rest, precision, recall);
  // Measured: 1382 intervals, 1584 s detected, 1594 s at rest, precision
  // 1.000, recall 0.993 (the detector needs a window of evidence at each
  // stop's start). Limits: 0.98 and 0.97.
  EXPECT_GE(precision, 0.98);
  EXPECT_GE(recall, 0.97);
}

// GNSS only for the first 120 s after the alignment, then 47 minutes of stop
// and go without it. Without constraints the vertical gyro bias keeps the
// sigma it had when GNSS ended (plus the 1GMP's growth); with
// nhc,zupt,zaru the stops are found (NHC keeps the dead-reckoned speed below
// the detector's 1 m/s speed check) and ZARU at every stop shrinks it.
// Measured: without 7.289e-3 +- 2.49e-4 rad/s, with 7.531e-3 +- 1.14e-4
// (truth 7.555e-3: 0.1 sigma), 2941 ZARU updates. Limits: sigma at most
// 0.6x the unconstrained one and below 1.5e-4 rad/s (0.009 deg/s; the
// simulated bias itself wanders by ~1e-4 rad/s over 50 s through its second,
// unmodelled coloured component), the estimate within 3 sigma. Without NHC
// (zupt,zaru only) the speed check misses most stops: 109 ZARU updates.
TEST_F(DowntownConstraintsTest, ZaruMakesTheVerticalGyroBiasConverge) {
  const double until = r_->imu.front().t + 60.0 + 120.0;
  const NavRun none = Navigate(*r_, *imu_, *gnss_, "none", until);
  const NavRun with = Navigate(*r_, *imu_, *gnss_, "nhc,zupt,zaru", until);
  const double truth = TrueBgz(with.t_last);
  std::printf("vertical gyro bias at the end: truth %.3e rad/s; without constraints %.3e +- "
              "%.2e, with nhc,zupt,zaru %.3e +- %.2e (ZARU updates %lld)\n",
              truth, none.bgz, none.bgz_std, with.bgz, with.bgz_std,
              static_cast<long long>(with.summary.constraints.zaru_updates));
  EXPECT_LE(with.bgz_std, 0.6 * none.bgz_std);
  EXPECT_LT(with.bgz_std, 1.5e-4);
  EXPECT_LT(std::abs(with.bgz - truth), 3.0 * with.bgz_std);
}

// Automatic mounting: the freeway drive's IMU turned by a known mounting
// (pitch 2 deg, heading 3 deg of the sensor in the vehicle frame, the
// --mounting_rpy_deg convention), run without telling the filter. Issue
// 11's target is 0.3 deg after two minutes of driving; NOT met. Measured:
// pitch 2.50 +- 0.17 deg, heading 1.31 +- 0.34 deg after 219 s (120 s of
// straight driving above 5 m/s). The estimate inherits the filter's own
// attitude error: the static leveling puts the forward accelerometer bias
// (23 mg in this seed, 1.3 deg) into the pitch, and the heading initialised
// from the GNSS course is 3 deg off until manoeuvres correct it. The
// limits guard the function (a sign or axis error gives -2 / -3 deg or
// swaps them): within 0.6 deg in pitch and 2 deg in heading.
TEST(AutoMountingTest, RecoversPitchAndHeadingMisalignment) {
  const sim::ImuErrorProfile imu = sim::MicroIbbLikeProfile();
  const sim::GnssErrorProfile gnss = sim::Ublox7LikeProfile();
  const sim::SimulationResult r = sim::RunSimulation(sim::FreewayV1Scenario(), imu, gnss, 1);
  const double pitch = 2.0 * M_PI / 180.0, yaw = 3.0 * M_PI / 180.0;
  const Eigen::Matrix3d C_bs = MountingFromRpy(0.0, pitch, yaw);  // sensor -> vehicle body
  const std::vector<ImuSample> turned = TurnedImu(r.imu, C_bs);
  RunConfig c;
  c.constraints.enabled = "nhc";
  c.constraints.auto_mounting = true;
  const NavigationOptions o = FsOptions(c, imu, gnss, C_bs.transpose() * gnss.lever_arm_b_m);
  VectorImuSource src(turned);
  const NavigationSummary s =
      RunNavigation(o, &src, r.gnss.data.samples, nullptr, [](const TrajectoryPoint&) {
        return Status::Ok();
      }).value();
  const ConstraintStats& m = s.constraints;
  ASSERT_GT(m.mounting_t, 0.0);
  std::printf("auto mounting after %.0f s: pitch %.3f +- %.3f deg (truth 2), heading %.3f +- "
              "%.3f deg (truth 3); NHC updates %lld\n",
              m.mounting_t - s.t_start, m.mounting_pitch * 180.0 / M_PI,
              m.mounting_pitch_std * 180.0 / M_PI, m.mounting_yaw * 180.0 / M_PI,
              m.mounting_yaw_std * 180.0 / M_PI, static_cast<long long>(m.nhc_updates));
  EXPECT_NEAR(m.mounting_pitch, pitch, 0.6 * M_PI / 180.0);
  EXPECT_NEAR(m.mounting_yaw, yaw, 2.0 * M_PI / 180.0);
}

// The residual mounting angles as filter states (VehicleStateOptions) on a
// simulated drive whose IMU is turned by pitch 2 deg and heading 3 deg
// against the vehicle: nhc,zupt,zaru with the run defaults (the NHC at 0.03
// m/s every 0.1 s while GNSS aids, 0.2 m/s every 1 s in outages; the GNSS
// position-error states, which gnss.error_states: auto turns on with them),
// mounting_states with a 5 deg initial sigma, the body taken as the vehicle
// (no automatic estimate first). The estimate two minutes after the vehicle
// first moves, with its sigma, and at the end of the drive.
struct MountingRun {
  VehicleEstimate at_check, end;
  Eigen::Vector3d std_at_check = Eigen::Vector3d::Zero(), end_std = Eigen::Vector3d::Zero();
};
constexpr double kMountPitch = 2.0 * M_PI / 180.0, kMountYaw = 3.0 * M_PI / 180.0;

MountingRun RunMisalignedImu(const sim::Scenario& scenario, int seed, double t_drive_s,
                             bool aided_nhc = true) {
  const sim::ImuErrorProfile imu = sim::MicroIbbLikeProfile();
  const sim::GnssErrorProfile gnss = sim::Ublox7LikeProfile();
  const sim::SimulationResult r = sim::RunSimulation(scenario, imu, gnss, seed);
  const Eigen::Matrix3d C_bs = MountingFromRpy(0.0, kMountPitch, kMountYaw);  // sensor -> body
  const std::vector<ImuSample> turned = TurnedImu(r.imu, C_bs);
  RunConfig c;
  c.constraints.enabled = "nhc,zupt,zaru";
  c.constraints.mounting_states = true;
  c.constraints.mounting_sigma0_deg = 5.0;
  if (!aided_nhc) {  // the outage NHC everywhere
    c.constraints.nhc_aided_interval_s = 0.0;
    c.constraints.nhc_aided_std_mps = 0.0;
  }
  NavigationOptions o = FsOptions(c, imu, gnss, C_bs.transpose() * gnss.lever_arm_b_m);
  EXPECT_TRUE(o.filter.vehicle.mounting);
  const double t_check = scenario.t0_gps_s + t_drive_s + 120.0;
  MountingRun run;
  bool checked = false;
  o.on_gnss_epoch = [&](const GnssEpochRecord& e) {
    if (!checked && e.sample->t >= t_check) {
      run.at_check = e.filter->vehicle_estimate();
      run.std_at_check = e.filter->vehicle_std();
      checked = true;
    }
    return Status::Ok();
  };
  VectorImuSource src(turned);
  const NavigationSummary s =
      RunNavigation(o, &src, r.gnss.data.samples, nullptr, [](const TrajectoryPoint&) {
        return Status::Ok();
      }).value();
  EXPECT_TRUE(checked);
  run.end = s.constraints.vehicle;
  run.end_std = s.constraints.vehicle_std;
  const double deg = 180.0 / M_PI;
  std::printf("%s seed %d%s, mounting states after 120 s of driving: pitch %.3f +- %.3f deg "
              "(truth 2), heading %.3f +- %.3f deg (truth 3); at the end %.3f +- %.3f / %.3f "
              "+- %.3f deg\n",
              scenario.name.c_str(), seed, aided_nhc ? "" : " (outage NHC everywhere)",
              run.at_check.mount_pitch * deg,
              run.std_at_check[0] * deg, run.at_check.mount_yaw * deg, run.std_at_check[1] * deg,
              run.end.mount_pitch * deg, run.end_std[0] * deg, run.end.mount_yaw * deg,
              run.end_std[1] * deg);
  return run;
}

// Freeway seed 1 (the plausible-turn geometry). The 0.3 deg two
// minutes after the vehicle starts moving (t = 30 s) is not asserted here:
// its first two minutes are straight apart from a 40 deg on-ramp and two
// accelerations, with a 30 s outage. The NHC sees the difference of the
// body's heading error and the mounting-yaw error, and only manoeuvres split
// them: the heading is 0.298 deg off with a 0.32 deg sigma at 2 min, inside
// 0.3 deg by luck rather than by margin (docs/constraints.md). Asserted: at 2 min the
// estimate is inside 3 sigma of the filter's own uncertainty; at the end of
// the drive (700 s, after the turns and accelerations) both angles are
// within 0.3 deg and 3 sigma, and the sigma fell below 0.3 deg.
TEST(MountingStatesTest, RecoverPitchAndHeadingMisalignment) {
  const MountingRun run = RunMisalignedImu(sim::FreewayScenario(), 1, 30.0);
  EXPECT_LT(std::abs(run.at_check.mount_pitch - kMountPitch), 3.0 * run.std_at_check[0]);
  EXPECT_LT(std::abs(run.at_check.mount_yaw - kMountYaw), 3.0 * run.std_at_check[1]);
  const double deg = 180.0 / M_PI;
  EXPECT_NEAR(run.end.mount_pitch, kMountPitch, 0.3 / deg);
  EXPECT_NEAR(run.end.mount_yaw, kMountYaw, 0.3 / deg);
  EXPECT_LT(std::abs(run.end.mount_pitch - kMountPitch), 3.0 * run.end_std[0]);
  EXPECT_LT(std::abs(run.end.mount_yaw - kMountYaw), 3.0 * run.end_std[1]);
  EXPECT_LT(run.end_std[0], 0.3 / deg);
  EXPECT_LT(run.end_std[1], 0.3 / deg);
}

// The target on city driving: downtown seeds 1-5, two minutes after
// the vehicle first moves (t = 60 + 120 s: two blocks with turns at the
// intersections and stops), both angles within 0.3 deg of the truth
// (measured: at most 0.18 deg, docs/constraints.md), and inside 3 sigma of
// the filter's own uncertainty (measured at most 2.2 sigma; with the GNSS
// error taken as white the pitch was 4-5 sigma off at the end). At the end
// of the drive (50 min) both are within 0.15 deg and 3 sigma. The tight NHC
// while GNSS aids is what reaches it: with the outage NHC (0.2 m/s at 1 Hz)
// everywhere the largest error at 2 min over the seeds is larger (measured
// 0.83 against 0.18 deg).
TEST(MountingStatesTest, WithinAThirdOfADegreeAfterTwoMinutesOfCityDriving) {
  const double deg = 180.0 / M_PI;
  double worst = 0.0, worst_outage_nhc = 0.0;
  auto worst_error = [](const MountingRun& run) {
    return std::max(std::abs(run.at_check.mount_pitch - kMountPitch),
                    std::abs(run.at_check.mount_yaw - kMountYaw));
  };
  for (int seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE(seed);
    const MountingRun run = RunMisalignedImu(sim::DowntownScenario(), seed, 60.0);
    EXPECT_NEAR(run.at_check.mount_pitch, kMountPitch, 0.3 / deg);
    EXPECT_NEAR(run.at_check.mount_yaw, kMountYaw, 0.3 / deg);
    EXPECT_LT(std::abs(run.at_check.mount_pitch - kMountPitch), 3.0 * run.std_at_check[0]);
    EXPECT_LT(std::abs(run.at_check.mount_yaw - kMountYaw), 3.0 * run.std_at_check[1]);
    EXPECT_NEAR(run.end.mount_pitch, kMountPitch, 0.15 / deg);
    EXPECT_NEAR(run.end.mount_yaw, kMountYaw, 0.15 / deg);
    EXPECT_LT(std::abs(run.end.mount_pitch - kMountPitch), 3.0 * run.end_std[0]);
    EXPECT_LT(std::abs(run.end.mount_yaw - kMountYaw), 3.0 * run.end_std[1]);
    worst = std::max(worst, worst_error(run));
    worst_outage_nhc = std::max(
        worst_outage_nhc, worst_error(RunMisalignedImu(sim::DowntownScenario(), seed, 60.0, false)));
  }
  std::printf("largest error at 2 min: %.3f deg, %.3f deg with the outage NHC everywhere\n",
              worst * deg, worst_outage_nhc * deg);
  EXPECT_LT(worst, worst_outage_nhc);
}

// The odometer (constraint odo) on the simulated freeway drive, seed 1, fs
// with the true noise model and static alignment: the scale-factor state
// recovers the simulated +0.3% (sim::DefaultOdometerProfile) inside 3 sigma
// with a sigma below 0.05%, and the odometer cuts the mean outage error of
// nhc,zupt,zaru at least 2x (measured 35.86 -> 11.05 m; docs/constraints.md).
// The error is evaluated against the truth at the 1 Hz outputs inside the
// scenario's outages.
TEST(OdometerFilterTest, ScaleFactorConvergesAndTheOutagesShrink) {
  const sim::ImuErrorProfile imu = sim::MicroIbbLikeProfile();
  const sim::GnssErrorProfile gnss = sim::Ublox7LikeProfile();
  const sim::Scenario scenario = sim::FreewayScenario();
  const sim::SimulationResult r = sim::RunSimulation(scenario, imu, gnss, 1);
  ASSERT_FALSE(r.odometer.empty());
  const std::vector<TimeWindow> outages = scenario.AbsoluteOutages();
  auto run = [&](const std::string& list, ConstraintStats* stats) {
    RunConfig c;
    c.constraints.enabled = list;
    c.constraints.odometer_file = "odometer.csv";  // not read: the samples are passed below
    NavigationOptions o = FsOptions(c, imu, gnss, gnss.lever_arm_b_m);
    o.odometer = &r.odometer;
    // Mean over the outages of each outage's horizontal RMSE against the truth.
    std::vector<double> sum(outages.size(), 0.0);
    std::vector<int> n(outages.size(), 0);
    size_t k = 0;
    VectorImuSource src(r.imu);
    const NavigationSummary s =
        RunNavigation(o, &src, r.gnss.data.samples, nullptr, [&](const TrajectoryPoint& p) {
          while (k + 1 < r.truth.states.size() && r.truth.states[k].t < p.state.t - 1e-9) ++k;
          if (std::abs(r.truth.states[k].t - p.state.t) > 1e-6) return Status::Ok();
          const Eigen::Vector3d d = CurvilinearOffset<double>(r.truth.states[k].lla, p.state.lla);
          for (size_t w = 0; w < outages.size(); ++w) {
            if (!outages[w].Contains(p.state.t)) continue;
            sum[w] += d.head<2>().squaredNorm();
            ++n[w];
          }
          return Status::Ok();
        }).value();
    *stats = s.constraints;
    double mean = 0.0;
    for (size_t w = 0; w < outages.size(); ++w) mean += std::sqrt(sum[w] / std::max(1, n[w]));
    return mean / outages.size();
  };
  ConstraintStats with_odo, without;
  const double rmse_odo = run("nhc,zupt,zaru,odo", &with_odo);
  const double rmse = run("nhc,zupt,zaru", &without);
  const double k = with_odo.vehicle.odo_scale, k_sd = with_odo.vehicle_std[2];
  std::printf("odometer scale factor %+.4f %% +- %.4f %% (simulated %+.2f %%); %lld updates; "
              "mean outage RMSE %.2f m with the odometer, %.2f m without\n",
              100.0 * k, 100.0 * k_sd, 100.0 * imu.odometer.scale_factor,
              static_cast<long long>(with_odo.odo_updates), rmse_odo, rmse);
  EXPECT_GT(with_odo.odo_updates, 6000);
  EXPECT_EQ(with_odo.odo_rejected, 0);
  EXPECT_LT(std::abs(k - imu.odometer.scale_factor), 3.0 * k_sd);
  EXPECT_LT(k_sd, 5e-4);
  EXPECT_LT(rmse_odo, 0.5 * rmse);
}

}  // namespace
}  // namespace bridgenav::filters
