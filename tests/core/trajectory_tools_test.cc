#include "core/trajectory_tools.h"

#include <gtest/gtest.h>

#include "core/geodesy.h"
#include "core/units.h"

namespace bridgenav {
namespace {

Trajectory TwoPoints() {
  Trajectory traj(2);
  traj[0].state.t = 100.0;
  traj[0].state.lla = Eigen::Vector3d(DegToRad(45.0), DegToRad(-73.0), 10.0);
  traj[0].state.v_n = Eigen::Vector3d(10, 0, 0);
  traj[0].state.q_nb = AttitudeToQnb(0, 0, DegToRad(90));
  traj[1].state.t = 101.0;
  traj[1].state.lla = OffsetLla(traj[0].state.lla, Eigen::Vector3d(10, 2, 1));
  traj[1].state.v_n = Eigen::Vector3d(12, 0, 0);
  traj[1].state.q_nb = AttitudeToQnb(0, 0, DegToRad(100));
  return traj;
}

TEST(TrajectoryToolsTest, InterpolatesPositionVelocityAttitude) {
  const Trajectory traj = TwoPoints();
  auto s = InterpolateTrajectory(traj, 100.25);
  ASSERT_TRUE(s.ok()) << s.status().message();
  const Eigen::Vector3d d = EnuDifference(traj[0].state.lla, s->lla);
  EXPECT_LT((d - Eigen::Vector3d(2.5, 0.5, 0.25)).norm(), 1e-6);
  EXPECT_NEAR(s->v_n.x(), 10.5, 1e-12);
  EXPECT_NEAR(RadToDeg(QnbToAttitude(s->q_nb).z()), 92.5, 1e-9);
  // Exactly on an epoch and at the ends.
  auto e = InterpolateTrajectory(traj, 101.0);
  ASSERT_TRUE(e.ok());
  EXPECT_LT(EnuDifference(traj[1].state.lla, e->lla).norm(), 1e-9);
}

TEST(TrajectoryToolsTest, OutsideSpanIsAnError) {
  const Trajectory traj = TwoPoints();
  EXPECT_FALSE(InterpolateTrajectory(traj, 99.0).ok());
  EXPECT_FALSE(InterpolateTrajectory(traj, 101.5).ok());
  EXPECT_FALSE(InterpolateTrajectory(Trajectory(), 1.0).ok());
}

TEST(TrajectoryToolsTest, FreeInertialStationaryStaysPut) {
  NavState<double> init;
  init.t = 10.0;
  init.lla = Eigen::Vector3d(DegToRad(45.0), DegToRad(-73.0), 0.0);
  init.q_nb = AttitudeToQnb(0.01, -0.02, 1.0);
  const NavState<double>& s = init;
  ImuIncrement<double> zero;
  const ImuIncrement<double> inc = InverseStrapdownStep(s, zero, s, 0.01);
  std::vector<ImuSample> imu;
  for (int k = 0; k <= 6000; ++k) {  // 60 s at 100 Hz, starting before init.t
    ImuSample x;
    x.t = 9.995 + 0.01 * k;
    x.dt = 0.01;
    x.dtheta = inc.dtheta;
    x.dvel = inc.dvel;
    imu.push_back(x);
  }
  const Trajectory out = RunFreeInertial(init, imu).value();
  ASSERT_EQ(out.size(), imu.size() - 1);  // the first sample ends before init.t
  EXPECT_NEAR(out.front().state.t, 10.005, 1e-12);
  // Half-increment at the start: the stationary solution is exact, so the
  // drift stays at round-off level (< 1 mm after 60 s).
  EXPECT_LT(EnuDifference(init.lla, out.back().state.lla).norm(), 1e-3);
  EXPECT_EQ(out.back().source, SolutionSource::kFreeInertial);
}

}  // namespace
}  // namespace bridgenav

namespace bridgenav {
namespace {

// StreamSampler: the same states as InterpolateTrajectory on the whole
// trajectory, in the caller's order, exact at the states, none outside.
TEST(StreamSamplerTest, SamplesAStreamLikeTheWholeTrajectory) {
  Trajectory traj;
  for (int k = 0; k <= 100; ++k) {
    TrajectoryPoint p;
    p.state.t = 10.0 + 0.1 * k;
    p.state.lla = Eigen::Vector3d(DegToRad(45.0) + 1e-6 * k * k, DegToRad(-73.0), 0.5 * k);
    p.state.v_n = Eigen::Vector3d(k, -k, 0.1 * k);
    p.state.q_nb = AttitudeToQnb(0.0, 0.0, 0.01 * k);
    traj.push_back(p);
  }
  const std::vector<double> times = {15.05, 9.0, 10.0, 12.3456, 20.0, 25.0};
  StreamSampler sampler(times);
  for (const TrajectoryPoint& p : traj) sampler.Add(p.state);
  const auto& s = sampler.samples();
  ASSERT_EQ(s.size(), times.size());
  EXPECT_FALSE(s[1].has_value());  // before the stream
  EXPECT_FALSE(s[5].has_value());  // after it
  for (size_t i : {0u, 2u, 3u, 4u}) {
    ASSERT_TRUE(s[i].has_value()) << i;
    const NavState<double> ref = InterpolateTrajectory(traj, times[i]).value();
    EXPECT_EQ(s[i]->t, times[i]);
    EXPECT_LT(EnuDifference(ref.lla, s[i]->lla).norm(), 1e-9) << i;
    EXPECT_LT((ref.v_n - s[i]->v_n).norm(), 1e-12) << i;
  }
  EXPECT_EQ(s[2]->lla, traj.front().state.lla);  // exactly on a state
  EXPECT_EQ(sampler.last()->t, traj.back().state.t);
}

}  // namespace
}  // namespace bridgenav
