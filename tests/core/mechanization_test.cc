// Strapdown mechanization on analytic cases, exact inversion, and automatic
// differentiation through the templated step (ceres::Jet).
#include "core/mechanization.h"

#include <random>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "core/geodesy.h"
#include "core/units.h"
#include "sim/random.h"
#include "tests/test_util/draw.h"

namespace bridgenav {
namespace {

constexpr double kDt = 0.005;  // 200 Hz

NavState<double> MakeState(double lat_deg, double lon_deg, double h,
                           const Eigen::Vector3d& v_n, double roll, double pitch,
                           double heading) {
  NavState<double> s;
  s.lla = Eigen::Vector3d(DegToRad(lat_deg), DegToRad(lon_deg), h);
  s.v_n = v_n;
  s.q_nb = AttitudeToQnb(roll, pitch, heading);
  return s;
}

double HorizontalError(const Eigen::Vector3d& lla_ref, const Eigen::Vector3d& lla) {
  return EnuDifference(lla_ref, lla).head<2>().norm();
}

// A stationary IMU at 45 deg latitude senses the Earth rate and the reaction
// to gravity: w_ib_b = C_bn w_ie_n, f_ib_b = C_bn [0 0 gamma].
TEST(MechanizationTest, StationaryAt45DegSensesEarthRateAndGravity) {
  const NavState<double> s = MakeState(45.0, -73.0, 100.0, Eigen::Vector3d::Zero(),
                                       DegToRad(2.0), DegToRad(-1.0), DegToRad(30.0));
  ImuIncrement<double> zero;
  zero.dt = kDt;
  const ImuIncrement<double> imu = InverseStrapdownStep(s, zero, s, kDt);
  const Eigen::Matrix3d C_bn = s.q_nb.conjugate().toRotationMatrix();
  const Eigen::Vector3d w_ie_n(0, wgs84::kOmegaIe * std::cos(DegToRad(45.0)),
                               wgs84::kOmegaIe * std::sin(DegToRad(45.0)));
  const double gamma = NormalGravity(DegToRad(45.0), 100.0);
  // Earth rate 7.29e-5 rad/s: resolved to 1e-12 rad/s (1e-8 relative).
  EXPECT_LT((imu.dtheta / kDt - C_bn * w_ie_n).norm(), 1e-12);
  // Gravity ~9.806: to 1e-9 m/s^2 (the half-step height prediction is exact
  // here since v = 0).
  EXPECT_LT((imu.dvel / kDt - C_bn * Eigen::Vector3d(0, 0, gamma)).norm(), 1e-9);
  EXPECT_NEAR(gamma, 9.8062, 1e-3);  // textbook value at 45 deg, 100 m

  // Forward: 10 minutes of these measurements keep the IMU in place.
  NavState<double> cur = s;
  ImuIncrement<double> prev = imu;
  for (int k = 0; k < 120000; ++k) {
    NavState<double> next;
    StrapdownStep(cur, prev, imu, &next);
    cur = next;
    prev = imu;
  }
  EXPECT_LT(HorizontalError(s.lla, cur.lla), 1e-6);
  EXPECT_NEAR(cur.lla.z(), s.lla.z(), 1e-6);
  EXPECT_LT(cur.v_n.norm(), 1e-8);
  EXPECT_LT(QuaternionLog(Eigen::Quaterniond(s.q_nb.conjugate() * cur.q_nb)).norm(), 1e-10);
}

// Constant velocity east along a parallel at 45 deg: analytic specific force
// and rates (f_n = (2 w_ie + w_en) x v - g, w_ib_b = C_bn (w_ie + w_en)),
// analytic position lon(t) = lon0 + v t / ((N + h) cos lat).
TEST(MechanizationTest, ConstantVelocityStraightDrive) {
  const double lat = DegToRad(45.0), h = 50.0, speed = 25.0;
  const NavState<double> s0 =
      MakeState(45.0, -73.0, h, Eigen::Vector3d(speed, 0, 0), 0, 0, DegToRad(90.0));
  double r_m, r_n;
  RadiiOfCurvature(lat, &r_m, &r_n);
  const Eigen::Vector3d w_ie_n = EarthRateEnu(lat);
  const Eigen::Vector3d w_en_n = TransportRateEnu(lat, h, s0.v_n, r_m, r_n);
  const Eigen::Vector3d g_n(0, 0, -NormalGravity(lat, h));
  const Eigen::Vector3d f_n = (2 * w_ie_n + w_en_n).cross(s0.v_n) - g_n;
  const Eigen::Matrix3d C_bn = s0.q_nb.conjugate().toRotationMatrix();
  ImuIncrement<double> imu;
  imu.dt = kDt;
  imu.dtheta = C_bn * (w_ie_n + w_en_n) * kDt;
  imu.dvel = C_bn * f_n * kDt;  // f_b constant: its integral is exact

  NavState<double> cur = s0;
  ImuIncrement<double> prev = imu;
  const int steps = 120000;  // 10 minutes
  for (int k = 0; k < steps; ++k) {
    NavState<double> next;
    StrapdownStep(cur, prev, imu, &next);
    cur = next;
    prev = imu;
  }
  const double t = steps * kDt;
  const Eigen::Vector3d lla_true(lat, s0.lla.y() + speed * t / ((r_n + h) * std::cos(lat)), h);
  // 15 km driven; the discrete algorithm is exact for constant rates up to
  // O(dt^2) terms in the frame-rotation midpoint: < 1 mm horizontal.
  EXPECT_LT(HorizontalError(lla_true, cur.lla), 1e-3);
  EXPECT_NEAR(cur.lla.z(), h, 1e-3);
  EXPECT_LT((cur.v_n - s0.v_n).norm(), 1e-5);
}

TEST(MechanizationTest, InverseIsExactForArbitraryMotion) {
  std::mt19937_64 gen(12345);
  bridgenav::sim::Normal n(0.0, 1.0);
  NavState<double> prev =
      MakeState(45.5, -73.5, 30.0, Eigen::Vector3d(10, 15, 0.5), 0.05, -0.02, 1.0);
  ImuIncrement<double> imu_prev;
  imu_prev.dt = 0.01;
  imu_prev.dtheta = Eigen::Vector3d(0.001, -0.002, 0.003);
  imu_prev.dvel = Eigen::Vector3d(0.01, 0.02, 0.098);
  for (int i = 0; i < 50; ++i) {
    ImuIncrement<double> imu;
    imu.dt = 0.005 + 0.005 * std::abs(n(gen));  // irregular sampling
    imu.dtheta = bridgenav::testing::Draw3(n, gen) * 0.01;
    imu.dvel = (bridgenav::testing::Draw3(n, gen) + Eigen::Vector3d(0.0, 0.0, 9.8)) * imu.dt;
    NavState<double> next;
    StrapdownStep(prev, imu_prev, imu, &next);
    const ImuIncrement<double> back = InverseStrapdownStep(prev, imu_prev, next, imu.dt);
    EXPECT_LT((back.dtheta - imu.dtheta).norm(), 1e-14);
    EXPECT_LT((back.dvel - imu.dvel).norm(), 1e-13);
    prev = next;
    imu_prev = imu;
  }
}

TEST(MechanizationTest, IrregularDtSplitsConsistently) {
  // A constant-rate interval integrated as one step of 2 dt or as two steps of
  // dt must agree closely (drop-out handling): the scaled previous increment
  // keeps the coning/sculling terms consistent.
  const NavState<double> s0 =
      MakeState(45.0, -73.0, 0.0, Eigen::Vector3d(0, 20, 0), 0, 0, 0);
  ImuIncrement<double> imu;
  imu.dt = kDt;
  imu.dtheta = Eigen::Vector3d(0.0, 0.0, -0.1) * kDt;
  imu.dvel = Eigen::Vector3d(2.0, 0.0, 9.8) * kDt;
  NavState<double> a, b, c;
  StrapdownStep(s0, imu, imu, &a);
  StrapdownStep(a, imu, imu, &b);
  ImuIncrement<double> big = imu;
  big.dt = 2 * kDt;
  big.dtheta *= 2;
  big.dvel *= 2;
  StrapdownStep(s0, imu, big, &c);
  EXPECT_LT(EnuDifference(b.lla, c.lla).norm(), 1e-6);
  EXPECT_LT((b.v_n - c.v_n).norm(), 1e-5);
}

// The templated step differentiates with ceres::Jet; compare to central
// differences (velocity -> position and attitude derivatives).
TEST(MechanizationTest, JetDerivativesMatchFiniteDifferences) {
  using J = ceres::Jet<double, 3>;
  const NavState<double> s =
      MakeState(45.5, -73.5, 30.0, Eigen::Vector3d(10, 15, 0.5), 0.05, -0.02, 1.0);
  ImuIncrement<double> imu;
  imu.dt = kDt;
  imu.dtheta = Eigen::Vector3d(0.001, -0.002, 0.003);
  imu.dvel = Eigen::Vector3d(0.01, 0.02, 0.049);

  NavState<J> sj;
  sj.lla = s.lla.cast<J>();
  sj.q_nb = s.q_nb.cast<J>();
  for (int i = 0; i < 3; ++i) sj.v_n[i] = J(s.v_n[i], i);
  ImuIncrement<J> ij;
  ij.dt = kDt;
  ij.dtheta = imu.dtheta.cast<J>();
  ij.dvel = imu.dvel.cast<J>();
  NavState<J> nj;
  StrapdownStep(sj, ij, ij, &nj);

  // The step is linear in v up to terms ~ v dt / R (transport rate), so a
  // large step keeps truncation negligible while the position change
  // (~1e-10 rad) stays far above round-off.
  const double eps = 0.5;
  for (int i = 0; i < 3; ++i) {
    NavState<double> sp = s, sm = s, np, nm;
    sp.v_n[i] += eps;
    sm.v_n[i] -= eps;
    StrapdownStep(sp, imu, imu, &np);
    StrapdownStep(sm, imu, imu, &nm);
    for (int r = 0; r < 3; ++r) {
      const double fd_v = (np.v_n[r] - nm.v_n[r]) / (2 * eps);
      EXPECT_NEAR(nj.v_n[r].v[i], fd_v, 1e-9);
      // Latitude/longitude change by ~2e-10 rad: the difference of two ~1 rad
      // numbers keeps ~6 digits, so compare relatively (1e-5), with a floor of
      // 1e-15 rad (the round-off of the difference, ~6 nm per m/s).
      const double fd_p = (np.lla[r] - nm.lla[r]) / (2 * eps);
      EXPECT_NEAR(nj.lla[r].v[i], fd_p, 1e-5 * std::abs(fd_p) + 1e-15);
    }
  }
}

}  // namespace
}  // namespace bridgenav
