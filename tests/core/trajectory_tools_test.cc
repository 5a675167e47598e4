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
