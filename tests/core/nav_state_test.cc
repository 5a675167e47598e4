// NavState boxplus: Minus(Plus(x, d), x) == d, feedback semantics, and the
// analytic Jacobians of Plus and Minus against central differences in the
// tangent space, argument by argument (as GTSAM's testNavState does), at a
// mid latitude, a high latitude, tiny and near-pi rotations.
#include "core/nav_state.h"

#include <random>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "core/rotation.h"
#include "core/units.h"

namespace bridgenav {
namespace {

NavState<double> MakeState(double lat_deg, double h, double heading_deg) {
  NavState<double> x;
  x.t = 1234.5;
  x.lla = Eigen::Vector3d(DegToRad(lat_deg), DegToRad(-73.5), h);
  x.v_n = Eigen::Vector3d(12.0, -3.0, 0.4);
  x.q_nb = AttitudeToQnb(DegToRad(2.0), DegToRad(-4.0), DegToRad(heading_deg));
  x.bg = Eigen::Vector3d(1e-3, -2e-3, 5e-4);
  x.ba = Eigen::Vector3d(0.05, -0.02, 0.1);
  return x;
}

ErrorState MakeDelta(double pos_m, double att_rad) {
  ErrorState d;
  d << 0.6 * pos_m, -0.8 * pos_m, 0.3 * pos_m,  // dr
      0.2, -0.1, 0.05,                          // dv
      0.0, 0.0, 0.0,                            // psi (below)
      1e-4, -3e-4, 2e-4,                        // dbg
      0.01, 0.02, -0.03;                        // dba
  d.segment<3>(kAtt) = Eigen::Vector3d(0.3, -0.5, 0.81).normalized() * att_rad;
  return d;
}

struct Case {
  double lat_deg, h, pos_m, att_rad;
};

// Mid latitude; high latitude (80 deg, where cos(lat) makes the east scale
// small); a tiny rotation (1e-9 rad, the series branches); a near-pi
// rotation (pi - 1e-3); a kilometre-scale position offset.
const Case kCases[] = {{45.5, 30.0, 5.0, 0.02},    {80.0, 1500.0, 50.0, 0.3},
                       {-33.0, -20.0, 1.0, 1e-9},  {10.0, 100.0, 20.0, M_PI - 1e-3},
                       {60.0, 400.0, 2000.0, 0.1}};

TEST(NavStateTest, MinusOfPlusIsTheDelta) {
  for (const Case& c : kCases) {
    const NavState<double> x = MakeState(c.lat_deg, c.h, 30.0);
    const ErrorState d = MakeDelta(c.pos_m, c.att_rad);
    const ErrorState back = Minus(Plus(x, d), x);
    // Positions round-trip through radians (~1e-16 rad = 6e-10 m); the
    // attitude through a quaternion (~1e-15 rad, more near pi).
    EXPECT_LT((back - d).segment<3>(kPos).norm(), 1e-8 * (1.0 + c.pos_m)) << c.lat_deg;
    EXPECT_LT((back - d).segment<3>(kVel).norm(), 1e-14) << c.lat_deg;
    EXPECT_LT((back - d).segment<3>(kAtt).norm(), 1e-12) << c.lat_deg;
    EXPECT_LT((back - d).segment<6>(kBg).norm(), 1e-15) << c.lat_deg;
    EXPECT_EQ(Plus(x, d).t, x.t);
  }
}

TEST(NavStateTest, ErrorFollowsTheConventions) {
  const NavState<double> truth = MakeState(45.0, 0.0, 0.0);
  NavState<double> est = truth;
  est.lla.z() += 2.0;        // 2 m too high
  est.v_n.x() += 0.5;        // 0.5 m/s too fast east
  est.bg.z() += 1e-3;
  // Estimated attitude rotated by -psi about Up: C_hat = Exp(-psi) C.
  const Eigen::Vector3d psi(0, 0, 0.01);
  est.q_nb = QuaternionExp(Eigen::Vector3d(-psi)) * truth.q_nb;
  const ErrorState dx = Minus(est, truth);
  EXPECT_NEAR(dx(kPos + 2), 2.0, 1e-12);
  EXPECT_NEAR(dx(kVel + 0), 0.5, 1e-12);
  EXPECT_LT((dx.segment<3>(kAtt) - psi).norm(), 1e-15);
  EXPECT_NEAR(dx(kBg + 2), 1e-3, 1e-18);
  // Closed-loop feedback Plus(est, -dx) recovers the truth.
  const ErrorState back = Minus(Plus(est, ErrorState(-dx)), truth);
  EXPECT_LT(back.norm(), 1e-9);
  // 1 m north at 45 deg is 1 / (R_M + h) rad of latitude.
  ErrorState north = ErrorState::Zero();
  north(kPos + 1) = 1.0;
  double r_m, r_n;
  RadiiOfCurvature(truth.lla.x(), &r_m, &r_n);
  // To the round-off of a latitude near 0.8 rad (1.1e-16 rad).
  EXPECT_NEAR(Plus(truth, north).lla.x() - truth.lla.x(), 1.0 / r_m, 2e-16);
}

// Central differences of a map from the tangent space of one state to the
// error vector, e -> f(e). Step h for velocity, attitude and biases; 1 m for
// the position components, whose differences pass through latitude and
// longitude in radians (a 1e-4 m step is 1.6e-11 rad, only 5 digits above
// the 1e-16 rad round-off of a latitude; at 1 m the neglected curvature
// terms are (1 m / 6.4e6 m)^2 ~ 2e-14 relative).
template <typename F>
ErrorStateMatrix NumericJacobian(const F& f, double h_small) {
  ErrorStateMatrix J;
  for (int i = 0; i < kErrorStateDim; ++i) {
    const double h = i < kVel ? 1.0 : h_small;
    ErrorState e = ErrorState::Zero();
    e(i) = h;
    const ErrorState fp = f(e);
    e(i) = -h;
    const ErrorState fm = f(e);
    J.col(i) = (fp - fm) / (2.0 * h);
  }
  return J;
}

// Compares block by block (one assertion per argument block) so that a wrong
// block is named in the failure.
void ExpectJacobianNear(const ErrorStateMatrix& analytic, const ErrorStateMatrix& numeric,
                        double tol, const std::string& what) {
  const char* names[5] = {"pos", "vel", "att", "bg", "ba"};
  for (int r = 0; r < 5; ++r) {
    for (int c = 0; c < 5; ++c) {
      const Eigen::Matrix3d a = analytic.block<3, 3>(3 * r, 3 * c);
      const Eigen::Matrix3d n = numeric.block<3, 3>(3 * r, 3 * c);
      EXPECT_LT((a - n).cwiseAbs().maxCoeff(), tol)
          << what << " block d" << names[r] << "/d" << names[c] << "\nanalytic\n"
          << a << "\nnumeric\n"
          << n;
    }
  }
}

// Step 1e-4 (m, m/s, rad, rad/s): truncation ~h^2 |f'''| ~ 1e-8 relative,
// round-off ~1e-16 * |x| / h; tolerance 1e-6 covers both with margin and is
// far below any real block entry that could be wrong (O(1e-3) or larger,
// e.g. the latitude-derivative terms of a 2 km offset).
constexpr double kStep = 1e-4;
constexpr double kTol = 1e-6;

TEST(NavStateTest, MinusJacobiansMatchCentralDifferences) {
  for (const Case& c : kCases) {
    const NavState<double> x = MakeState(c.lat_deg, c.h, 30.0);
    const NavState<double> y = Plus(x, MakeDelta(c.pos_m, c.att_rad));
    ErrorStateMatrix J_y, J_x;
    MinusJacobians(y, x, &J_y, &J_x);
    const ErrorStateMatrix N_y =
        NumericJacobian([&](const ErrorState& e) { return Minus(Plus(y, e), x); }, kStep);
    const ErrorStateMatrix N_x =
        NumericJacobian([&](const ErrorState& e) { return Minus(y, Plus(x, e)); }, kStep);
    ExpectJacobianNear(J_y, N_y, kTol, "Minus J_y lat " + std::to_string(c.lat_deg));
    ExpectJacobianNear(J_x, N_x, kTol, "Minus J_x lat " + std::to_string(c.lat_deg));
  }
}

TEST(NavStateTest, PlusJacobiansMatchCentralDifferences) {
  for (const Case& c : kCases) {
    const NavState<double> x = MakeState(c.lat_deg, c.h, 30.0);
    const ErrorState d = MakeDelta(c.pos_m, c.att_rad);
    const NavState<double> y = Plus(x, d);
    ErrorStateMatrix J_x, J_d;
    PlusJacobians(x, d, &J_x, &J_d);
    const ErrorStateMatrix N_x =
        NumericJacobian([&](const ErrorState& e) { return Minus(Plus(Plus(x, e), d), y); },
                        kStep);
    const ErrorStateMatrix N_d = NumericJacobian(
        [&](const ErrorState& e) { return Minus(Plus(x, ErrorState(d + e)), y); }, kStep);
    ExpectJacobianNear(J_x, N_x, kTol, "Plus J_x lat " + std::to_string(c.lat_deg));
    ExpectJacobianNear(J_d, N_d, kTol, "Plus J_dx lat " + std::to_string(c.lat_deg));
  }
}

// The templated Plus/Minus differentiate with ceres::Jet (the factors' use):
// d Minus(Plus(x, d), x) / d d at d = 0 is the identity.
TEST(NavStateTest, JetDifferentiatesPlusMinusToIdentity) {
  using J = ceres::Jet<double, kErrorStateDim>;
  const NavState<J> x = MakeState(45.5, 30.0, 30.0).Cast<J>();
  ErrorVector<J> d;
  for (int i = 0; i < kErrorStateDim; ++i) d(i) = J(0.0, i);
  const ErrorVector<J> r = Minus(Plus(x, d), x);
  for (int i = 0; i < kErrorStateDim; ++i) {
    for (int j = 0; j < kErrorStateDim; ++j) {
      EXPECT_NEAR(r(i).v[j], i == j ? 1.0 : 0.0, 1e-12) << i << "," << j;
    }
  }
}

TEST(NavStateTest, LongitudeWrapsAcrossTheAntimeridian) {
  NavState<double> x = MakeState(10.0, 0.0, 0.0);
  x.lla.y() = M_PI - 1e-7;
  ErrorState d = ErrorState::Zero();
  d(kPos + 0) = 3.0;  // 3 m east crosses +180 deg
  const NavState<double> y = Plus(x, d);
  EXPECT_NEAR(Minus(y, x)(kPos + 0), 3.0, 1e-8);
  NavState<double> y_wrapped = y;
  y_wrapped.lla.y() -= 2.0 * M_PI;  // the same point written as -180 + ...
  EXPECT_NEAR(Minus(y_wrapped, x)(kPos + 0), 3.0, 1e-6);
}

}  // namespace
}  // namespace bridgenav
