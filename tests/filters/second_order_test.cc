// The SOEKF Hessians (filters/second_order.h) against numerical second
// derivatives of the real maps through the error-state boxplus. The filter
// knows its estimate x_hat and the truth is x_hat with the error dx removed,
// T(x_hat, dx) (Minus(x_hat, T) = dx), so the maps are taken at a fixed
// estimate:
//  - process: g(dx) = Minus(NavStep(x_hat), NavStep(T(x_hat, dx))) over one
//    step of the same raw increments, Hessian by central differences of its
//    Jacobian, the Jacobian by ceres::Jet;
//  - measurement: the GNSS innovation z(dx) of BuildGnssMeasurement at x_hat
//    against the antenna fix of the truth T(x_hat, dx), by central second
//    differences.
// And the expectations 1/2 tr(A P), 1/2 tr(A P A P) against their closed
// forms and Monte Carlo.
#include "filters/second_order.h"

#include <random>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "core/mechanization.h"
#include "core/rotation.h"
#include "core/units.h"
#include "filters/gnss_measurement.h"
#include "sim/random.h"

namespace bridgenav::filters {
namespace {

using J = ceres::Jet<double, kErrorStateDim>;

NavState<double> TestState() {
  NavState<double> x;
  x.t = 10.0;
  x.lla = Eigen::Vector3d(DegToRad(45.5), DegToRad(-73.5), 350.0);
  x.v_n = Eigen::Vector3d(25.0, -18.0, 1.5);
  x.q_nb = AttitudeToQnb(DegToRad(3.0), DegToRad(5.0), DegToRad(125.0));
  x.bg = Eigen::Vector3d(DegToRad(0.3), -DegToRad(0.2), DegToRad(0.4));
  x.ba = Eigen::Vector3d(0.15, -0.25, 0.2);
  return x;
}

const Eigen::Vector3d kRate(0.05, -0.03, 0.2);  // true body rate [rad/s]
const Eigen::Vector3d kForce(1.5, 2.0, 9.9);    // true specific force [m/s^2]

ImuIncrement<double> RawIncrement(const NavState<double>& x, double dt) {
  ImuIncrement<double> raw;
  raw.dt = dt;
  raw.dtheta = (kRate + x.bg) * dt;
  raw.dvel = (kForce + x.ba) * dt;
  return raw;
}

// The truth under estimate x with error dx: Minus(x, T) = dx (position to
// O(|dr|^2 / R_earth), which the tests' tolerances cover).
template <typename T>
NavState<T> TruthUnder(const NavState<T>& x, const ErrorVector<T>& dx) {
  NavState<T> t = x;
  const Vec3<T> dr = dx.template segment<3>(kPos);
  t.lla = ApplyCurvilinearOffset<T>(x.lla, Vec3<T>(-dr));
  t.v_n = x.v_n - dx.template segment<3>(kVel);
  t.q_nb = QuaternionExp(Vec3<T>(dx.template segment<3>(kAtt))) * x.q_nb;
  t.bg = x.bg - dx.template segment<3>(kBg);
  t.ba = x.ba - dx.template segment<3>(kBa);
  return t;
}

// d g / d e at dx (e added to dx), by Jets.
ErrorStateMatrix StepJacobianAt(const NavState<double>& x, const ImuIncrement<double>& raw,
                                const ErrorState& dx) {
  ImuIncrement<double> prev;
  prev.dt = 0.0;
  NavState<double> est;
  NavStep(x, prev, raw, BiasDecay(), &est);
  ErrorVector<J> d;
  for (int i = 0; i < kErrorStateDim; ++i) d(i) = J(dx(i), i);
  ImuIncrement<J> prev_j, raw_j;
  prev_j.dt = 0.0;
  raw_j.dt = raw.dt;
  raw_j.dtheta = raw.dtheta.cast<J>();
  raw_j.dvel = raw.dvel.cast<J>();
  NavState<J> next;
  NavStep(TruthUnder(x.Cast<J>(), d), prev_j, raw_j, BiasDecay(), &next);
  const ErrorVector<J> r = Minus(est.Cast<J>(), next);
  ErrorStateMatrix Jm;
  for (int i = 0; i < kErrorStateDim; ++i) Jm.row(i) = r(i).v.transpose();
  return Jm;
}

// Hessians of every component of g / dt: H[i](j, k).
std::vector<ErrorStateMatrix> StepHessiansPerDt(const NavState<double>& x, double dt) {
  const ImuIncrement<double> raw = RawIncrement(x, dt);
  std::vector<ErrorStateMatrix> H(kErrorStateDim, ErrorStateMatrix::Zero());
  const double h = 1e-4;
  for (int k = 0; k < kErrorStateDim; ++k) {
    ErrorState e = ErrorState::Zero();
    e(k) = h;
    const ErrorStateMatrix d = (StepJacobianAt(x, raw, e) - StepJacobianAt(x, raw, -e)) / (2 * h);
    for (int i = 0; i < kErrorStateDim; ++i) H[i].col(k) = d.row(i).transpose() / dt;
  }
  return H;
}

ErrorStateMatrix Embed(const SubMatrix& A) {
  ErrorStateMatrix M = ErrorStateMatrix::Zero();
  M.block<kSubDim, kSubDim>(kSubStart, kSubStart) = A;
  return M;
}

// The model's Hessian of error-state component i per unit dt (zero for the
// rows it does not carry).
ErrorStateMatrix ModelHessianPerDt(const SecondOrderTerms& t, int i, double dt) {
  for (int r = 0; r < t.rows; ++r) {
    if (t.row[r] == i) return Embed(t.A[r]) / dt;
  }
  return ErrorStateMatrix::Zero();
}

// Process Hessians: the residual between the model and the Jet-differenced
// step, per unit dt, is either within tolerance or a discretisation term
// that shrinks at least in proportion to dt (as tests/core/
// error_state_model_test.cc does for F). The largest model entries are
// |f_n| / 2 ~ 5 (dv, psi x psi) and |C| = 1 (psi x bias). The absolute floor
// 1e-6 is what the model neglects by design (second_order.h): dv x dv and
// dr x dv terms of size 1 / R_earth ~ 1.6e-7 per (m/s), times a few.
TEST(SecondOrderTest, ProcessHessiansMatchTheNavigationStep) {
  const NavState<double> x = TestState();
  const double dt1 = 4e-3, dt2 = 2e-3;
  const std::vector<ErrorStateMatrix> H1 = StepHessiansPerDt(x, dt1);
  const std::vector<ErrorStateMatrix> H2 = StepHessiansPerDt(x, dt2);
  const SecondOrderTerms t1 = ProcessSecondOrderTerms(x, kForce, dt1);
  const SecondOrderTerms t2 = ProcessSecondOrderTerms(x, kForce, dt2);
  double largest = 0.0;
  for (int i = 0; i < kErrorStateDim; ++i) {
    const ErrorStateMatrix m1 = ModelHessianPerDt(t1, i, dt1);
    const ErrorStateMatrix m2 = ModelHessianPerDt(t2, i, dt2);
    largest = std::max(largest, m2.cwiseAbs().maxCoeff());
    const double res1 = (m1 - H1[i]).cwiseAbs().maxCoeff();
    const double res2 = (m2 - H2[i]).cwiseAbs().maxCoeff();
    const double tol = 1e-3 * std::max(1.0, H2[i].cwiseAbs().maxCoeff()) + 1e-6;
    EXPECT_TRUE(res2 < tol || res2 < 0.6 * res1)
        << "row " << i << ": residual " << res2 << " at dt " << dt2 << " (" << res1 << " at "
        << dt1 << "), tolerance " << tol << "\nmodel\n"
        << m2 << "\nnumerical\n"
        << H2[i];
  }
  // The test sees the terms: a flipped sign moves an entry of size ~5.
  EXPECT_GT(largest, 4.0);
}

// A sign error or a missing term fails: dropping the psi x dba term leaves a
// residual of size |C| = 1.
TEST(SecondOrderTest, ProcessTestDetectsAMissingTerm) {
  const NavState<double> x = TestState();
  const double dt = 2e-3;
  const std::vector<ErrorStateMatrix> H = StepHessiansPerDt(x, dt);
  const Eigen::Matrix3d block = H[kVel].block<3, 3>(kAtt, kBa);
  EXPECT_GT(block.cwiseAbs().maxCoeff(), 0.3);
}

// The innovation at estimate xe (bias-corrected rate kRate) against the
// noise-free fix of the truth under error dx (true rate kRate + dbg).
Eigen::Matrix<double, Eigen::Dynamic, 1> Innovation(const NavState<double>& xe,
                                                    const ErrorState& dx,
                                                    const Eigen::Vector3d& l) {
  const NavState<double> xt = TruthUnder(xe, ErrorVector<double>(dx));
  GnssSample g;
  g.t = xt.t;
  g.lla = AntennaPosition(xt, l);
  g.v_n = AntennaVelocity(xt, kRate + dx.segment<3>(kBg), l);
  g.has_velocity = true;
  return BuildGnssMeasurement(xe, kRate, g, l, GnssStdFallback(), true).z;
}

TEST(SecondOrderTest, MeasurementHessiansMatchSecondDifferences) {
  const NavState<double> xt = TestState();
  const Eigen::Vector3d l(0.4, 1.8, 1.2);  // a large lever arm [m]
  const SecondOrderTerms t = MeasurementSecondOrderTerms(xt, kRate, l, true);
  ASSERT_EQ(t.rows, 6);
  const double h = 2e-3;
  double largest = 0.0;
  for (int r = 0; r < 6; ++r) {
    EXPECT_EQ(t.row[r], r);
    const ErrorStateMatrix model = Embed(t.A[r]);
    largest = std::max(largest, model.cwiseAbs().maxCoeff());
    for (int j = 0; j < kErrorStateDim; ++j) {
      for (int k = 0; k <= j; ++k) {
        ErrorState ej = ErrorState::Zero(), ek = ErrorState::Zero();
        ej(j) = h;
        ek(k) = h;
        const double num = (Innovation(xt, ej + ek, l)(r) - Innovation(xt, ej - ek, l)(r) -
                            Innovation(xt, -ej + ek, l)(r) + Innovation(xt, -ej - ek, l)(r)) /
                           (4 * h * h);
        // Truncation O(h^2) x third derivatives (~|l|) and round-off of the
        // lat/lon -> metres conversion (~1e-9 m / h^2 = 2.5e-4); the position
        // rows also hold curvature terms |l| / R ~ 3e-7 that the model omits.
        EXPECT_NEAR(model(j, k), num, 5e-4 + 1e-3 * std::abs(num))
            << "innovation row " << r << ", d2 / dx_" << j << " dx_" << k;
      }
    }
  }
  EXPECT_GT(largest, 0.5);  // 1/2 |l| and more: the test sees the terms
}

TEST(SecondOrderTest, MeanOfTiltErrorIsTheClosedForm) {
  // 10 deg sigma on both tilt axes and f_n = (0, 0, g): E[dv'] is 1/2 (P_ee +
  // P_nn) g up (second_order.h).
  NavState<double> x = TestState();
  x.q_nb = Eigen::Quaterniond::Identity();
  const double g = 9.8, s = DegToRad(10.0);
  ErrorStateMatrix P = ErrorStateMatrix::Identity() * 1e-6;
  P(kAtt, kAtt) = P(kAtt + 1, kAtt + 1) = s * s;
  P(kAtt + 2, kAtt + 2) = 0.0;
  const double dt = 0.1;
  const SecondOrderTerms t = ProcessSecondOrderTerms(x, Eigen::Vector3d(0, 0, g), dt);
  const auto m = SecondOrderMean(t, P);
  // Bias blocks of 1e-6 with zero cross-covariance add nothing.
  EXPECT_NEAR(m[2] / dt, 0.5 * 2 * s * s * g, 1e-12);
  EXPECT_NEAR(m[0], 0.0, 1e-15);
  EXPECT_NEAR(m[1], 0.0, 1e-15);
}

// 1/2 tr(A P) and 1/2 tr(A P A P) are the mean and covariance of the
// quadratic forms q_i = 1/2 s^T A_i s for s ~ N(0, P): Monte Carlo with
// 200000 samples, 4 standard errors.
TEST(SecondOrderTest, ExpectationsMatchMonteCarlo) {
  const NavState<double> x = TestState();
  const SecondOrderTerms t = MeasurementSecondOrderTerms(x, kRate, Eigen::Vector3d(0.4, 1.8, 1.2),
                                                         true);
  ErrorStateMatrix P = ErrorStateMatrix::Identity();
  Eigen::Matrix<double, kSubDim, kSubDim> L = Eigen::Matrix<double, kSubDim, kSubDim>::Zero();
  std::mt19937_64 rng(7);
  bridgenav::sim::Normal n01;
  for (int i = 0; i < kSubDim; ++i) {
    for (int j = 0; j <= i; ++j) L(i, j) = (i == j ? 0.05 : 0.01) * (1.0 + 0.3 * n01(rng));
  }
  P.block<kSubDim, kSubDim>(kSubStart, kSubStart) = L * L.transpose();
  const auto mean = SecondOrderMean(t, P);
  const auto cov = SecondOrderCovariance(t, P);
  const int n = 200000;
  Eigen::Matrix<double, 6, 1> sum = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix<double, 6, 6> sum2 = Eigen::Matrix<double, 6, 6>::Zero();
  for (int k = 0; k < n; ++k) {
    Eigen::Matrix<double, kSubDim, 1> w;
    for (int i = 0; i < kSubDim; ++i) w[i] = n01(rng);
    const Eigen::Matrix<double, kSubDim, 1> s = L * w;
    Eigen::Matrix<double, 6, 1> q;
    for (int i = 0; i < 6; ++i) q[i] = 0.5 * s.dot(t.A[i] * s);
    sum += q;
    sum2 += q * q.transpose();
  }
  const Eigen::Matrix<double, 6, 1> mc_mean = sum / n;
  const Eigen::Matrix<double, 6, 6> mc_cov = sum2 / n - mc_mean * mc_mean.transpose();
  for (int i = 0; i < 6; ++i) {
    const double se = std::sqrt(cov(i, i) / n);
    EXPECT_NEAR(mc_mean[i], mean[i], 4 * se) << i;
    for (int j = 0; j < 6; ++j) {
      // The variance of a product of quadratic forms: relative error ~
      // sqrt(2 / n) x a kurtosis factor; 5% is > 4 standard errors here.
      EXPECT_NEAR(mc_cov(i, j), cov(i, j), 0.05 * std::sqrt(cov(i, i) * cov(j, j)))
          << i << "," << j;
    }
  }
}

}  // namespace
}  // namespace bridgenav::filters
