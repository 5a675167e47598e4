// LlaManifold and AttitudeManifold (factors/nav_blocks.h): the Ceres
// manifold invariants (ceres/manifold_test_utils.h: Plus(x, 0) = x,
// Minus(x, x) = 0, Minus(Plus(x, d), x) = d, Plus(x, Minus(y, x)) = y, and
// Plus/Minus Jacobians against Ridders differences) and that their tangent
// is the error state of core/nav_state.h: Plus and Minus on the blocks are
// bridgenav::Plus and Minus on a NavState, component by component.
//
// TOLERANCE 1e-9 relative (Ceres' own manifold tests use 1e-9 to 1e-10):
// Plus/Minus are exact inverses up to round-off (~1e-16 relative); the
// Jacobian checks are limited by Ridders' extrapolation (~1e-10).
#include <random>

#include <ceres/manifold_test_utils.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/nav_state.h"
#include "factors/nav_blocks.h"
#include "tests/factors/factor_test_data.h"

namespace bridgenav::factors {
namespace {

using ceres::Vector;  // used inside EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD
using ceres::HasCorrectMinusJacobianAt;
using ceres::HasCorrectPlusJacobianAt;
using ceres::HasCorrectRightMultiplyByPlusJacobianAt;
using ceres::MinusPlusIsIdentityAt;
using ceres::MinusPlusJacobianIsIdentityAt;
using ceres::PlusMinusIsIdentityAt;
using ceres::XMinusXIsZeroAt;
using ceres::XPlusZeroIsXAt;

constexpr double kTolerance = 1e-9;

Vector Lla(const NavState<double>& x) { return x.lla; }
Vector Quat(const NavState<double>& x) { return x.q_nb.coeffs(); }  // [x y z w]

TEST(LlaManifoldTest, InvariantsHold) {
  const LlaManifold manifold;
  std::mt19937 gen{4242};
  for (double lat : {0.6, -0.6, 1.4}) {
    for (int trial = 0; trial < 3; ++trial) {
      SCOPED_TRACE(::testing::Message() << "lat " << lat << " trial " << trial);
      const NavState<double> x = testing::RandomState(lat, &gen);
      const ErrorState e = testing::RandomError(100.0 * testing::NodeErrorSigma(), &gen);
      const Vector delta = e.segment<3>(kPos);  // ~300 m
      const Vector y = Lla(Plus(x, testing::RandomError(testing::NodeErrorSigma(), &gen)));
      const Vector xv = Lla(x);
      EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, xv, delta, y, kTolerance);
    }
  }
}

TEST(AttitudeManifoldTest, InvariantsHold) {
  const AttitudeManifold manifold;
  std::mt19937 gen{4343};
  for (int trial = 0; trial < 6; ++trial) {
    SCOPED_TRACE(trial);
    const NavState<double> x = testing::RandomState(0.6, &gen);
    // Attitude errors from 0.03 rad to 1 rad, and near pi in the last trial.
    const double scale = trial < 5 ? 10.0 * (trial + 1) : 300.0;
    Vector delta = testing::RandomError(scale * testing::NodeErrorSigma(), &gen).segment<3>(kAtt);
    if (trial == 5) delta *= (M_PI - 0.01) / delta.norm();
    const Vector y = Quat(Plus(x, testing::RandomError(testing::NodeErrorSigma(), &gen)));
    const Vector xv = Quat(x);
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, xv, delta, y, kTolerance);
  }
}

// The tangent of the blocks is the error state: with y = bridgenav::Plus(x,
// dx) on the NavState, the block manifolds give the same y and Minus(y, x)
// gives back the same dx segments.
TEST(NavBlocksTest, TangentIsTheNavStateErrorState) {
  const LlaManifold lla_manifold;
  const AttitudeManifold att_manifold;
  std::mt19937 gen{99};
  for (double lat : {0.6, 1.4}) {
    for (int trial = 0; trial < 5; ++trial) {
      SCOPED_TRACE(::testing::Message() << "lat " << lat << " trial " << trial);
      const NavState<double> x = testing::RandomState(lat, &gen);
      const ErrorState dx = testing::RandomError(10.0 * testing::NodeErrorSigma(), &gen);
      const NavState<double> y = Plus(x, dx);
      NodeBlocks bx, by;
      SetNodeBlocks(x, &bx);
      SetNodeBlocks(y, &by);

      double lla_plus[3], q_plus[4];
      ASSERT_TRUE(lla_manifold.Plus(bx.lla, dx.data() + kPos, lla_plus));
      ASSERT_TRUE(att_manifold.Plus(bx.q, dx.data() + kAtt, q_plus));
      // Latitude and longitude to 1e-15 rad (6 nm), height to 1e-9 m.
      EXPECT_NEAR(lla_plus[0], y.lla[0], 1e-15);
      EXPECT_NEAR(lla_plus[1], y.lla[1], 1e-15);
      EXPECT_NEAR(lla_plus[2], y.lla[2], 1e-9);
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(q_plus[k], by.q[k], 1e-15) << k;

      double d_lla[3], d_att[3];
      ASSERT_TRUE(lla_manifold.Minus(by.lla, bx.lla, d_lla));
      ASSERT_TRUE(att_manifold.Minus(by.q, bx.q, d_att));
      const ErrorState back = Minus(y, x);
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(d_lla[k], back[kPos + k], 1e-9) << k;   // m
        EXPECT_NEAR(d_lla[k], dx[kPos + k], 1e-8) << k;     // m, ~30 m offsets
        EXPECT_NEAR(d_att[k], back[kAtt + k], 1e-14) << k;  // rad
        EXPECT_NEAR(d_att[k], dx[kAtt + k], 1e-12) << k;
      }
      // NodeState reassembles the same state (velocity, biases with the
      // turn-on constants).
      const double cg[3] = {1e-4, 2e-4, -3e-4}, ca[3] = {0.01, -0.02, 0.03};
      const NavState<double> z = NodeState(bx, cg, ca);
      const ErrorState dz = Minus(z, x);
      EXPECT_LT(dz.head<9>().norm(), 1e-12);
      EXPECT_NEAR(dz[kBg], cg[0], 1e-18);
      EXPECT_NEAR(dz[kBg + 1], cg[1], 1e-18);
      EXPECT_NEAR(dz[kBg + 2], cg[2], 1e-18);
      EXPECT_NEAR(dz[kBa], ca[0], 1e-16);
      EXPECT_NEAR(dz[kBa + 1], ca[1], 1e-16);
      EXPECT_NEAR(dz[kBa + 2], ca[2], 1e-16);
    }
  }
}

// The tangent-space Jacobians of the blocks (Ceres' PlusJacobian times the
// MinusJacobian of the next node) are those of core/nav_state.h: the
// attitude block of d Minus(y, Plus(x, e)) / de is -JrInv(-psi), checked
// here through the Ceres manifold's Jacobians composed numerically.
TEST(NavBlocksTest, AttitudeMinusJacobianIsTheNavStateOne) {
  const AttitudeManifold att;
  std::mt19937 gen{5};
  for (int trial = 0; trial < 4; ++trial) {
    SCOPED_TRACE(trial);
    const NavState<double> x = testing::RandomState(0.6, &gen);
    const NavState<double> y = Plus(x, testing::RandomError(30.0 * testing::NodeErrorSigma(), &gen));
    ErrorStateMatrix J_y, J_x;
    MinusJacobians(y, x, &J_y, &J_x);
    // d Minus_att(y, Plus_att(x, e)) / de by central differences of the
    // block manifold (step 1e-6 rad: truncation ~1e-12, round-off ~1e-10).
    NodeBlocks bx, by;
    SetNodeBlocks(x, &bx);
    SetNodeBlocks(y, &by);
    const double h = 1e-6;
    for (int c = 0; c < 3; ++c) {
      double e_p[3] = {0, 0, 0}, e_m[3] = {0, 0, 0};
      e_p[c] = h;
      e_m[c] = -h;
      double xp[4], xm[4], dp[3], dm[3];
      ASSERT_TRUE(att.Plus(bx.q, e_p, xp));
      ASSERT_TRUE(att.Plus(bx.q, e_m, xm));
      ASSERT_TRUE(att.Minus(by.q, xp, dp));
      ASSERT_TRUE(att.Minus(by.q, xm, dm));
      for (int r = 0; r < 3; ++r) {
        EXPECT_NEAR((dp[r] - dm[r]) / (2.0 * h), J_x(kAtt + r, kAtt + c), 1e-8) << r << c;
      }
    }
  }
}

}  // namespace
}  // namespace bridgenav::factors
