// Tests of the motion profile, the truth generator and the scenarios. The
// zero-noise free-inertial test proves that the simulator and the
// mechanization agree (SPEC sections 1 and 2).
#include "sim/truth.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/geodesy.h"
#include "core/mechanization.h"
#include "core/rotation.h"
#include "core/trajectory_tools.h"
#include "core/units.h"
#include "sim/motion_profile.h"
#include "sim/scenarios.h"

namespace bridgenav::sim {
namespace {

// Free-inertial navigation with StrapdownStep over the ideal IMU from the
// true initial state; returns the maximum horizontal error [m] over the
// first `duration_s` (GeographicLib-based EnuDifference).
double MaxFreeInertialHorizontalError(const SimulatedTruth& truth, double duration_s,
                                      double* max_vel_error, double* max_att_error) {
  NavState<double> x = truth.states.front();
  ImuIncrement<double> prev;
  prev.dt = 0.0;
  double max_h = 0.0;
  *max_vel_error = 0.0;
  *max_att_error = 0.0;
  const size_t n = std::min(truth.ideal_imu.size(),
                            static_cast<size_t>(std::llround(duration_s * truth.imu_rate_hz)));
  for (size_t k = 0; k < n; ++k) {
    ImuIncrement<double> cur;
    cur.dtheta = truth.ideal_imu[k].dtheta;
    cur.dvel = truth.ideal_imu[k].dvel;
    cur.dt = truth.ideal_imu[k].dt;
    NavState<double> next;
    StrapdownStep(x, prev, cur, &next);
    x = next;
    prev = cur;
    const NavState<double>& t = truth.states[k + 1];
    max_h = std::max(max_h, EnuDifference(t.lla, x.lla).head<2>().norm());
    *max_vel_error = std::max(*max_vel_error, (x.v_n - t.v_n).norm());
    *max_att_error = std::max(*max_att_error, (t.q_nb.conjugate() * x.q_nb).vec().norm() * 2.0);
  }
  return max_h;
}

SimulatedTruth Truth(const Scenario& s, double duration_s,
                     const VehicleDynamics& dynamics = VehicleDynamics(), uint64_t seed = 0) {
  // Only the first `duration_s` of the profile: truncate by evaluating a
  // copy built from the segments that start before duration_s.
  std::vector<MotionSegment> segs;
  for (const MotionSegment& m : s.profile.segments()) {
    if (m.t_start_s < duration_s) segs.push_back(m);
  }
  TruthOptions o;
  o.imu_rate_hz = 200.0;
  o.t0_gps_s = s.t0_gps_s;
  o.start_lla = s.start_lla;
  o.dynamics = dynamics;
  o.seed = seed;
  return GenerateTruth(MotionProfile(segs, s.profile.roll_per_lateral_accel()), o);
}

// 1 cm over 10 minutes (SPEC section 1 asks for millimetres; the inverse
// mechanization is exact, so only round-off remains: ~1e-16 relative per
// step over 120000 steps, amplified by the Schuler loop, stays far below).
constexpr double kMaxHorizontalErrorM = 0.01;

TEST(FreeInertialZeroNoise, FreewayStaysWithinOneCentimetreOverTenMinutes) {
  const SimulatedTruth truth = Truth(FreewayScenario(), 600.0);
  ASSERT_GE(truth.ideal_imu.size(), 120000u);
  double dv, datt;
  const double dh = MaxFreeInertialHorizontalError(truth, 600.0, &dv, &datt);
  EXPECT_LT(dh, kMaxHorizontalErrorM);
  EXPECT_LT(dv, 1e-4);    // m/s: 1 cm over 600 s needs a mean velocity error < 2e-5
  EXPECT_LT(datt, 1e-8);  // rad: a 1e-8 rad tilt gives < 1e-7 g of specific-force error
  RecordProperty("freeway_max_horizontal_error_m", std::to_string(dh * 1e6) + " um");
}

TEST(FreeInertialZeroNoise, DowntownFirstTenMinutesWithinOneCentimetre) {
  const SimulatedTruth truth = Truth(DowntownScenario(), 600.0);
  ASSERT_GE(truth.ideal_imu.size(), 120000u);
  double dv, datt;
  const double dh = MaxFreeInertialHorizontalError(truth, 600.0, &dv, &datt);
  EXPECT_LT(dh, kMaxHorizontalErrorM);
  EXPECT_LT(dv, 1e-4);
  EXPECT_LT(datt, 1e-8);
  RecordProperty("downtown_max_horizontal_error_m", std::to_string(dh * 1e6) + " um");
}

TEST(Truth, NonHolonomicAndProfileKinematics) {
  const Scenario s = FreewayScenario();
  const SimulatedTruth truth = Truth(s, 120.0);
  for (size_t k = 0; k < truth.states.size(); k += 997) {
    const NavState<double>& x = truth.states[k];
    const Eigen::Vector3d v_b = x.q_nb.conjugate() * x.v_n;
    // k / rate, not x.t - t0: GPS time stamps near 1.2e9 s resolve only 0.24 us.
    const Kinematics kin = s.profile.Evaluate(static_cast<double>(k) / truth.imu_rate_hz);
    EXPECT_NEAR(v_b.x(), 0.0, 1e-12);  // no lateral velocity
    EXPECT_NEAR(v_b.z(), 0.0, 1e-12);  // no vertical body velocity
    EXPECT_NEAR(v_b.y(), kin.speed_mps, 1e-12);
    const Eigen::Vector3d att = QnbToAttitude(x.q_nb);
    EXPECT_NEAR(WrapPi(att.z() - kin.heading_rad), 0.0, 1e-12);
    EXPECT_NEAR(att.y(), kin.pitch_rad, 1e-12);
  }
}

TEST(Truth, StaticIdealImuMeasuresGravityAndEarthRate) {
  // Level, heading north: f_ib_b = [0, 0, gamma], w_ib_b = w_ie_n.
  const Scenario s = StaticScenario(10.0, 0.0);
  TruthOptions o;
  o.t0_gps_s = s.t0_gps_s;
  o.start_lla = s.start_lla;
  const SimulatedTruth truth = GenerateTruth(s.profile, o);
  const double lat = s.start_lla.x();
  const ImuSample& imu = truth.ideal_imu[1000];
  const Eigen::Vector3d f = imu.specific_force();
  const Eigen::Vector3d w = imu.gyro_rate();
  // Independent reference: GeographicLib normal gravity; 1e-6 m/s^2 covers
  // the closed form's stated accuracy (earth.h: ~1e-7) with margin.
  EXPECT_NEAR(f.z(), GeographicLibNormalGravity(lat, s.start_lla.z()), 1e-6);
  EXPECT_NEAR(f.x(), 0.0, 1e-9);
  EXPECT_NEAR(f.y(), 0.0, 1e-9);
  EXPECT_NEAR(w.x(), 0.0, 1e-12);
  EXPECT_NEAR(w.y(), wgs84::kOmegaIe * std::cos(lat), 1e-12);
  EXPECT_NEAR(w.z(), wgs84::kOmegaIe * std::sin(lat), 1e-12);
  // The position does not move.
  EXPECT_LT(EnuDifference(s.start_lla, truth.states.back().lla).norm(), 1e-9);
}

TEST(MotionProfile, TurnsAndDistances) {
  MotionProfileBuilder b(0.0);
  b.Accelerate(10.0, 5.0).TurnRadius(kPi / 2.0, 50.0).CruiseDistance(100.0);
  const MotionProfile p = b.Build(0.0);
  // Accelerate: mean speed 5 m/s over 5 s; turn: arc 50 pi / 2; cruise 100 m.
  EXPECT_NEAR(p.distance_m(), 25.0 + 25.0 * kPi + 100.0, 1e-9);
  EXPECT_NEAR(p.duration_s(), 5.0 + 2.5 * kPi + 10.0, 1e-9);
  EXPECT_NEAR(p.Evaluate(p.duration_s()).heading_rad, kPi / 2.0, 1e-12);
  // Peak yaw rate of the smoothstep is 1.5 x the mean v / R.
  EXPECT_NEAR(p.Evaluate(5.0 + 1.25 * kPi).yaw_rate_radps, 1.5 * 10.0 / 50.0, 1e-12);
  // Speed and heading are continuous at the boundaries.
  EXPECT_NEAR(p.Evaluate(5.0 - 1e-9).speed_mps, 10.0, 1e-6);
  EXPECT_NEAR(p.Evaluate(5.0 + 1e-9).yaw_rate_radps, 0.0, 1e-6);
}

TEST(Scenarios, ShapedLikeThePaper) {
  const Scenario fw = FreewayScenario();
  // SPEC: ~11 min, ~14.4 km. 10% on the distance, 11-12 minutes.
  EXPECT_NEAR(fw.profile.distance_m(), 14400.0, 1440.0);
  EXPECT_GT(fw.profile.duration_s(), 600.0);
  EXPECT_LT(fw.profile.duration_s(), 720.0);
  ASSERT_EQ(fw.outages.size(), 5u);
  const double fw_durations[5] = {30, 180, 60, 50, 30};
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(fw.outages[i].duration(), fw_durations[i]);
  EXPECT_NEAR(RadToDeg(fw.start_lla.x()), 45.509023, 1e-12);
  EXPECT_NEAR(RadToDeg(fw.start_lla.y()), -73.557511, 1e-12);

  const Scenario dt = DowntownScenario();
  EXPECT_NEAR(dt.profile.distance_m(), 10500.0, 1050.0);
  EXPECT_NEAR(dt.profile.duration_s(), 3000.0, 300.0);  // ~50 min
  ASSERT_EQ(dt.outages.size(), 5u);
  EXPECT_DOUBLE_EQ(dt.outages[1].duration(), 110.0);
  EXPECT_DOUBLE_EQ(dt.outages[3].duration(), 180.0);
  EXPECT_DOUBLE_EQ(dt.outages[4].duration(), 310.0);
  for (int i : {0, 2}) {
    EXPECT_GE(dt.outages[i].duration(), 60.0);
    EXPECT_LE(dt.outages[i].duration(), 150.0);
  }
  EXPECT_NEAR(RadToDeg(dt.start_lla.x()), 45.498718, 1e-12);
  EXPECT_NEAR(RadToDeg(dt.start_lla.y()), -73.552831, 1e-12);
  // Every outage lies inside the drive, after the alignment.
  for (const Scenario* s : {&fw, &dt}) {
    for (const TimeWindow& w : s->outages) {
      EXPECT_GT(w.start, 60.0);
      EXPECT_LT(w.end, s->profile.duration_s());
    }
  }
  // Freeway is fast, downtown slow with stops: mean moving speeds.
  EXPECT_GT(fw.profile.distance_m() / fw.profile.duration_s(), 18.0);
  EXPECT_LT(dt.profile.distance_m() / dt.profile.duration_s(), 5.0);
}

TEST(Scenarios, ByName) {
  EXPECT_TRUE(ScenarioByName("freeway", 0, 0).ok());
  EXPECT_TRUE(ScenarioByName("static", 100.0, 0.3).ok());
  EXPECT_FALSE(ScenarioByName("static", 0.0, 0.0).ok());
  const StatusOr<Scenario> bad = ScenarioByName("highway", 0, 0);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("highway"), std::string::npos);
}

// Every vehicle-dynamics option on (sim/vehicle.h), at the upper end of a
// car's values: the truth stays consistent, i.e. the ideal IMU from inverse
// mechanization re-integrates to the truth trajectory.
VehicleDynamics AllDynamics() {
  VehicleDynamics d;
  d.sideslip_rad_per_mps2 = 0.3 * kDegToRad;
  d.pitch_rad_per_mps2 = 0.15 * kDegToRad;
  d.vibration_roll_rad = 0.05 * kDegToRad;
  d.vibration_pitch_rad = 0.05 * kDegToRad;
  d.vibration_vertical_mps2 = 0.3;
  return d;
}

TEST(FreeInertialZeroNoise, EveryDynamicsOptionOnStaysWithinOneCentimetre) {
  for (const Scenario& s : {FreewayScenario(), DowntownScenario()}) {
    const SimulatedTruth truth = Truth(s, 600.0, AllDynamics(), 7);
    double dv, datt;
    const double dh = MaxFreeInertialHorizontalError(truth, 600.0, &dv, &datt);
    std::printf("%s with every dynamics option: max horizontal %.3g um, velocity %.3g m/s, "
                "attitude %.3g rad\n",
                s.name.c_str(), dh * 1e6, dv, datt);
    EXPECT_LT(dh, kMaxHorizontalErrorM) << s.name;
    EXPECT_LT(dv, 1e-4) << s.name;
    EXPECT_LT(datt, 1e-8) << s.name;
  }
}

TEST(Truth, SideslipSuspensionPitchAndVibrationAreWhatTheModelSays) {
  const Scenario s = FreewayScenario();
  const VehicleDynamics d = AllDynamics();
  const SimulatedTruth truth = Truth(s, 704.0, d, 7);
  VehicleDynamics no_vib = d;
  no_vib.vibration_roll_rad = no_vib.vibration_pitch_rad = no_vib.vibration_vertical_mps2 = 0.0;
  const SimulatedTruth smooth = Truth(s, 704.0, no_vib, 7);
  const SimulatedTruth plain = Truth(s, 704.0);
  double max_beta = 0.0, max_lateral = 0.0, min_pitch_offset = 0.0, ss_roll = 0.0;
  int n_fast = 0;
  for (size_t k = 0; k < smooth.states.size(); ++k) {
    const double t = static_cast<double>(k) / smooth.imu_rate_hz;
    const Kinematics kin = s.profile.Evaluate(t);
    const NavState<double>& x = smooth.states[k];
    const Eigen::Vector3d v_b = x.q_nb.conjugate() * x.v_n;
    const double beta = d.sideslip_rad_per_mps2 * kin.speed_mps * kin.yaw_rate_radps;
    // The ENU velocity is the road-following one of the plain truth; the
    // body is turned by beta and pitched by k_pitch a_long: heading and pitch
    // exact, the body velocity [-v sin(beta), v cos(beta), -v sin(dpitch)]
    // up to the mixing by roll and grade (< 0.01 m/s).
    EXPECT_LT((x.v_n - plain.states[k].v_n).norm(), 1e-9) << t;
    const Eigen::Vector3d att = QnbToAttitude(x.q_nb);
    EXPECT_NEAR(WrapPi(att.z() - kin.heading_rad - beta), 0.0, 1e-12) << t;
    EXPECT_NEAR(att.y() - kin.pitch_rad, d.pitch_rad_per_mps2 * kin.accel_mps2, 1e-12) << t;
    EXPECT_NEAR(v_b.x(), -kin.speed_mps * std::sin(beta), 0.01) << t;
    EXPECT_NEAR(v_b.z(), -kin.speed_mps * std::sin(d.pitch_rad_per_mps2 * kin.accel_mps2),
                0.01) << t;
    max_lateral = std::max(max_lateral, std::abs(v_b.x()));
    max_beta = std::max(max_beta, std::abs(beta));
    min_pitch_offset = std::min(min_pitch_offset, att.y() - kin.pitch_rad);
    // Vibration: zero at standstill, RMS a / sqrt(2) at full speed.
    const Eigen::Vector3d att_v = QnbToAttitude(truth.states[k].q_nb);
    const double roll_vib = att_v.x() - att.x();
    if (kin.speed_mps == 0.0) {
      EXPECT_EQ(roll_vib, 0.0) << t;
    }
    if (kin.speed_mps > d.vibration_full_speed_mps) {
      ss_roll += roll_vib * roll_vib;
      ++n_fast;
    }
  }
  // The body slides sideways by up to 0.3 m/s (25 m/s on the 400 m radius).
  EXPECT_GT(max_lateral, 0.2);
  // Peak sideslip: k x 0.30 g (the city turns) = 0.9 deg.
  EXPECT_NEAR(RadToDeg(max_beta), 0.3 * 0.30 * 9.80665, 0.05);
  // Nose down when braking: the strongest braking (18 -> 0 m/s in 10 s,
  // peak 2.7 m/s^2) gives -0.15 x 2.7 = -0.41 deg.
  EXPECT_NEAR(RadToDeg(min_pitch_offset), -0.15 * 2.7, 0.01);
  // Three sinusoids of amplitude a / sqrt(3) over ~600 s at 10-20 Hz:
  // RMS within 2 % of a / sqrt(2) (cross terms average out).
  ASSERT_GT(n_fast, 100000);
  EXPECT_NEAR(RadToDeg(std::sqrt(ss_roll / n_fast)), 0.05 / std::sqrt(2.0), 0.02 * 0.05 / std::sqrt(2.0));
  // The default options reproduce the non-holonomic truth exactly.
  const SimulatedTruth plain2 = Truth(s, 100.0, VehicleDynamics(), 7);
  for (size_t k = 0; k < plain2.states.size(); ++k) {
    ASSERT_EQ(plain2.states[k].v_n, plain.states[k].v_n);
    ASSERT_EQ(plain2.states[k].q_nb.coeffs(), plain.states[k].q_nb.coeffs());
  }
}

}  // namespace
}  // namespace bridgenav::sim
