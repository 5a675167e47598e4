// The analytic error-state model (core/error_state_model.h) against automatic
// differentiation (ceres::Jet) of the templated navigation step NavStep
// through the boxplus of nav_state.h, with respect to every argument block:
// position, velocity, attitude, gyro bias, accelerometer bias, and the
// gyro / accelerometer noise inputs (G).
#include "core/error_state_model.h"

#include <ceres/jet.h>
#include <unsupported/Eigen/MatrixFunctions>
#include <gtest/gtest.h>

#include "core/noise_discretization.h"
#include "core/units.h"

namespace bridgenav {
namespace {

using J = ceres::Jet<double, kErrorStateDim>;

struct StepCase {
  NavState<double> x;
  ImuIncrement<double> raw;  // raw increments of the interval
  BiasDecay decay;
};

// A climbing, turning, accelerating vehicle with biased sensors. High speed
// and latitude make the transport-rate and radius terms as large as they get
// for a land vehicle.
StepCase MakeStepCase(double lat_deg, double dt) {
  StepCase s;
  s.x.t = 10.0;
  s.x.lla = Eigen::Vector3d(DegToRad(lat_deg), DegToRad(-73.5), 350.0);
  s.x.v_n = Eigen::Vector3d(25.0, -18.0, 1.5);
  s.x.q_nb = AttitudeToQnb(DegToRad(3.0), DegToRad(5.0), DegToRad(125.0));
  s.x.bg = Eigen::Vector3d(DegToRad(0.3), -DegToRad(0.2), DegToRad(0.4));
  s.x.ba = Eigen::Vector3d(0.15, -0.25, 0.2);
  const Eigen::Vector3d w_true(0.05, -0.03, 0.2);   // rad/s
  const Eigen::Vector3d f_true(1.5, 2.0, 9.9);      // m/s^2
  s.raw.dt = dt;
  s.raw.dtheta = (w_true + s.x.bg) * dt;
  s.raw.dvel = (f_true + s.x.ba) * dt;
  s.decay.gyro_beta_per_s = Eigen::Vector3d(1e-3, 2e-3, 5e-3);
  s.decay.accel_beta_per_s = Eigen::Vector3d(4e-3, 1e-2, 2e-2);
  return s;
}

// Phi = d Minus(NavStep(Plus(x, d)), NavStep(x)) / d d at d = 0, by Jets.
ErrorStateMatrix AutodiffPhi(const StepCase& s) {
  ImuIncrement<double> prev;  // no coning/sculling history
  prev.dt = 0.0;
  NavState<double> ref;
  NavStep(s.x, prev, s.raw, s.decay, &ref);
  ErrorVector<J> d;
  for (int i = 0; i < kErrorStateDim; ++i) d(i) = J(0.0, i);
  const NavState<J> xj = Plus(s.x.Cast<J>(), d);
  ImuIncrement<J> prev_j, raw_j;
  prev_j.dt = 0.0;
  raw_j.dt = s.raw.dt;
  raw_j.dtheta = s.raw.dtheta.cast<J>();
  raw_j.dvel = s.raw.dvel.cast<J>();
  NavState<J> next;
  NavStep(xj, prev_j, raw_j, s.decay, &next);
  const ErrorVector<J> r = Minus(next, ref.Cast<J>());
  ErrorStateMatrix Phi;
  for (int i = 0; i < kErrorStateDim; ++i) Phi.row(i) = r(i).v.transpose();
  return Phi;
}

// F recovered from the discrete map: Phi = exp(F dt) + ..., so
// F_ad(dt) = (Phi - I) / dt - F^2 dt / 2 - F^3 dt^2 / 6 = F + O(dt^3) plus
// the within-interval terms of the discrete algorithm (body rotation while
// the specific force is sensed, trapezoidal position, mid-point earth
// quantities), which are O(|w| |f| dt) and vanish with dt. A block passes
// when it matches within the tolerance, or when its residual is such a
// discretisation term: it shrinks at least in proportion to dt (halving dt
// leaves at most 0.6 of it). A wrong or missing model term gives a residual
// that does not vanish as dt -> 0 and fails both.
ErrorStateMatrix AutodiffF(double lat, double dt, ErrorStateMatrix* F_model) {
  const StepCase s = MakeStepCase(lat, dt);
  const ImuIncrement<double> c = CorrectIncrement(s.raw, s.x.bg, s.x.ba);
  const ErrorStateModel m = LinearizeErrorState(s.x, c.dvel / dt, s.decay);
  *F_model = m.F;
  const ErrorStateMatrix Phi = AutodiffPhi(s);
  return (Phi - ErrorStateMatrix::Identity()) / dt - 0.5 * m.F * m.F * dt -
         m.F * m.F * m.F * (dt * dt / 6.0);
}

TEST(ErrorStateModelTest, FMatchesAutodiffOfTheNavigationStep) {
  const char* names[5] = {"r", "v", "psi", "bg", "ba"};
  for (double lat : {45.5, 75.0}) {
    ErrorStateMatrix F1, F2;
    const ErrorStateMatrix ad1 = AutodiffF(lat, 1e-3, &F1);
    const ErrorStateMatrix ad2 = AutodiffF(lat, 5e-4, &F2);
    for (int r = 0; r < 5; ++r) {
      for (int col = 0; col < 5; ++col) {
        const Eigen::Matrix3d a = F2.block<3, 3>(3 * r, 3 * col);
        const Eigen::Matrix3d n = ad2.block<3, 3>(3 * r, 3 * col);
        const double res1 = (F1.block<3, 3>(3 * r, 3 * col) - ad1.block<3, 3>(3 * r, 3 * col))
                                .cwiseAbs()
                                .maxCoeff();
        const double res2 = (a - n).cwiseAbs().maxCoeff();
        // Relative 1e-3: the O(|w| |f| dt) within-interval terms (0.2 rad/s
        // x 10 m/s^2 x 5e-4 s = 1e-3 against entries ~10) and O(dt^2).
        // Absolute floors: the terms the model neglects by design (header
        // comment): radius derivatives in F_rr (|v| / R^2 dR/dlat ~ 2e-8 1/s)
        // and the latitude derivative of gravity in F_vr (~8e-9 1/s^2).
        const double floor = (r == 0 && col == 0) ? 5e-8 : (r == 1 && col == 0) ? 2e-8 : 1e-12;
        const double tol = 1e-3 * n.cwiseAbs().maxCoeff() + floor;
        EXPECT_TRUE(res2 < tol || res2 < 0.6 * res1)
            << "lat " << lat << " block F_" << names[r] << names[col] << ": residual " << res2
            << " at dt 5e-4 (" << res1 << " at 1e-3), tolerance " << tol << "\nanalytic\n"
            << a << "\nautodiff\n"
            << n;
      }
    }
  }
}

// The blocks that a sign error would flip are far above the tolerance: make
// sure the test really sees them (F_v,psi ~ 10, F_psi,bg ~ 1, F_v,r gravity
// gradient ~ 3e-6, F_r,r ~ 1e-6, F_psi,v ~ 1.6e-7).
TEST(ErrorStateModelTest, TestedBlocksAreNotNegligible) {
  const StepCase s = MakeStepCase(45.5, 1e-3);
  const ImuIncrement<double> c = CorrectIncrement(s.raw, s.x.bg, s.x.ba);
  const ErrorStateModel m = LinearizeErrorState(s.x, c.dvel / 1e-3, s.decay);
  const Eigen::Matrix3d F_v_psi = m.F.block<3, 3>(kVel, kAtt);
  EXPECT_GT(F_v_psi.norm(), 5.0);
  const Eigen::Matrix3d F_psi_bg = m.F.block<3, 3>(kAtt, kBg);
  EXPECT_GT(F_psi_bg.norm(), 1.0);
  EXPECT_GT(std::abs(m.F(kVel + 2, kPos + 2)), 3e-6);
  const Eigen::Matrix3d F_r_r = m.F.block<3, 3>(kPos, kPos);
  EXPECT_GT(F_r_r.cwiseAbs().maxCoeff(), 1e-6);
  const Eigen::Matrix3d F_psi_v = m.F.block<3, 3>(kAtt, kVel);
  EXPECT_GT(F_psi_v.cwiseAbs().maxCoeff(), 1.5e-7);
}

// G: the gyro and accelerometer white-noise inputs enter the raw increments
// (measured = true + w dt); d Minus(NavStep(x, raw + w dt), NavStep(x, raw))
// / dw = G dt to first order.
TEST(ErrorStateModelTest, GMatchesAutodiffOfTheNoiseInputs) {
  const double dt = 1e-3;
  const StepCase s = MakeStepCase(45.5, dt);
  using J6 = ceres::Jet<double, 6>;
  ImuIncrement<double> prev;
  prev.dt = 0.0;
  NavState<double> ref;
  NavStep(s.x, prev, s.raw, s.decay, &ref);
  ImuIncrement<J6> prev_j, raw_j;
  prev_j.dt = 0.0;
  raw_j.dt = dt;
  for (int i = 0; i < 3; ++i) {
    raw_j.dtheta[i] = J6(s.raw.dtheta[i]) + J6(0.0, i) * dt;
    raw_j.dvel[i] = J6(s.raw.dvel[i]) + J6(0.0, 3 + i) * dt;
  }
  NavState<J6> next;
  NavStep(s.x.Cast<J6>(), prev_j, raw_j, s.decay, &next);
  const ErrorVector<J6> r = Minus(next, ref.Cast<J6>());
  Eigen::Matrix<double, kErrorStateDim, 6> G_ad;
  for (int i = 0; i < kErrorStateDim; ++i) G_ad.row(i) = r(i).v.transpose() / dt;
  const ErrorStateModel m = LinearizeErrorState(s.x, s.raw.dvel / dt, s.decay);
  // Velocity from accel noise and attitude from gyro noise: C_nb, -C_nb to
  // O(|w| dt) (the increment is rotated during the interval).
  const Eigen::Matrix3d dv_dwa = G_ad.block<3, 3>(kVel, 3) - m.G.block<3, 3>(kVel, kNoiseAccel);
  EXPECT_LT(dv_dwa.norm(), 1e-3);
  const Eigen::Matrix3d dpsi_dwg = G_ad.block<3, 3>(kAtt, 0) - m.G.block<3, 3>(kAtt, kNoiseGyro);
  EXPECT_LT(dpsi_dwg.norm(), 1e-3);
  // Gyro noise reaches the velocity only at second order (through the
  // rotation correction 1/2 dtheta x dvel): O(|f| dt) = 1e-2, not in G.
  const Eigen::Matrix3d dv_dwg = G_ad.block<3, 3>(kVel, 0);
  EXPECT_LT(dv_dwg.norm(), 2e-2);
  // Accelerometer noise reaches the attitude only through the transport rate
  // of the updated velocity: |F_psi,v| |C_nb| dt / 2 = 1.6e-7 x 5e-4 ~ 1e-10.
  const Eigen::Matrix3d dpsi_dwa = G_ad.block<3, 3>(kAtt, 3);
  EXPECT_LT(dpsi_dwa.norm(), 3e-10);
  // No white noise reaches the biases.
  EXPECT_LT(G_ad.bottomRows<6>().norm(), 1e-15);
  EXPECT_TRUE((m.G.block<3, 3>(kBg, kNoiseGyroBias).isIdentity(0.0)));
  EXPECT_TRUE((m.G.block<3, 3>(kBa, kNoiseAccelBias).isIdentity(0.0)));
}

// Qd of a stationary 1GMP bias block equals the exact scalar discretisation
// (core/noise_discretization.h) to first order in beta dt, and the white
// noise gives the attitude random walk N^2 dt.
TEST(ErrorStateModelTest, DiscretisedNoiseMatchesScalarForms) {
  ImuNoiseModel nm;
  nm.rate_hz = 100.0;
  for (int i = 0; i < 3; ++i) {
    nm.gyro[i].white_noise_density = 5e-4;
    nm.gyro[i].gm_sigma = 1e-4;
    nm.gyro[i].gm_beta_per_s = 0.01;
    nm.accel[i].white_noise_density = 2e-3;
    nm.accel[i].gm_sigma = 3e-3;
    nm.accel[i].gm_beta_per_s = 0.005;
  }
  const NoisePsd qc = ContinuousNoisePsd(nm);
  EXPECT_DOUBLE_EQ(qc(kNoiseGyroBias), 2.0 * 0.01 * 1e-8);
  StepCase s = MakeStepCase(45.5, 0.01);
  s.x.v_n.setZero();
  const ErrorStateModel m =
      LinearizeErrorState(s.x, Eigen::Vector3d(0, 0, 9.8), BiasDecayFromModel(nm));
  ErrorStateMatrix Phi, Qd;
  DiscretizeErrorState(m, qc, 0.01, &Phi, &Qd);
  const GaussMarkovDiscrete gm = DiscretizeGaussMarkov(1e-4, 0.01, 0.01);
  EXPECT_NEAR(Phi(kBg, kBg), gm.phi, 1e-12);
  EXPECT_NEAR(Qd(kBg, kBg), gm.qd, 1e-6 * gm.qd);
  // Attitude: trace over the three axes of N^2 dt (C_nb is a rotation).
  const double att_trace = Qd.block<3, 3>(kAtt, kAtt).trace();
  EXPECT_NEAR(att_trace, 3.0 * 25e-8 * 0.01, 1e-3 * 7.5e-9);
  EXPECT_TRUE(Qd.isApprox(Qd.transpose(), 0.0));
  EXPECT_GT(Qd.ldlt().vectorD().minCoeff(), -1e-25);  // positive semi-definite
}

// A short correlation time (the ACF of a 2-level denoised record: beta ~ 70
// 1/s, beta dt = 7 at the 0.1 s covariance interval) against the matrix
// exponential (Van Loan: expm([[-F, G Q G^T], [0, F^T]] dt) holds Phi^-1 Qd
// and Phi^T). The bias blocks and their first coupling (v <- ba, psi <- bg)
// are exact in beta dt; the second-order Taylor form had a bias diagonal of
// 1 - 7 + 24.5 = 18.5 and was unstable.
TEST(ErrorStateModelTest, StiffGaussMarkovDiscretisationMatchesTheMatrixExponential) {
  for (const double beta : {1e-3, 0.5, 74.0}) {
    StepCase s = MakeStepCase(45.5, 0.1);
    s.decay.gyro_beta_per_s.setConstant(beta);
    s.decay.accel_beta_per_s.setConstant(beta);
    const ErrorStateModel m = LinearizeErrorState(s.x, Eigen::Vector3d(1.5, 2.0, 9.9), s.decay);
    NoisePsd qc;
    qc << Eigen::Vector3d::Constant(2.7e-7), Eigen::Vector3d::Constant(4.7e-6),
        Eigen::Vector3d::Constant(2.0 * beta * 1.4e-5), Eigen::Vector3d::Constant(2.0 * beta * 3e-4);
    const double dt = 0.1;
    ErrorStateMatrix Phi, Qd;
    DiscretizeErrorState(m, qc, dt, &Phi, &Qd);
    constexpr int n = kErrorStateDim;
    Eigen::Matrix<double, 2 * n, 2 * n> M = Eigen::Matrix<double, 2 * n, 2 * n>::Zero();
    M.topLeftCorner<n, n>() = -m.F * dt;
    M.topRightCorner<n, n>() = m.G * qc.asDiagonal() * m.G.transpose() * dt;
    M.bottomRightCorner<n, n>() = m.F.transpose() * dt;
    const Eigen::Matrix<double, 2 * n, 2 * n> E = M.exp();
    const ErrorStateMatrix Phi_ref = E.bottomRightCorner<n, n>().transpose();
    const ErrorStateMatrix Qd_ref = Phi_ref * E.topRightCorner<n, n>();
    auto rel = [](const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
      return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
    };
    // Bias diagonal and the couplings the filter relies on.
    EXPECT_LT(rel(Phi.bottomRightCorner<6, 6>(), Phi_ref.bottomRightCorner<6, 6>()), 1e-12) << beta;
    EXPECT_LT(rel(Phi.block<3, 3>(kVel, kBa), Phi_ref.block<3, 3>(kVel, kBa)), 2e-3) << beta;
    EXPECT_LT(rel(Phi.block<3, 3>(kAtt, kBg), Phi_ref.block<3, 3>(kAtt, kBg)), 2e-3) << beta;
    EXPECT_LT(rel(Qd.bottomRightCorner<6, 6>(), Qd_ref.bottomRightCorner<6, 6>()), 1e-6) << beta;
    EXPECT_LT(rel(Qd.block<3, 3>(kVel, kBa), Qd_ref.block<3, 3>(kVel, kBa)), 5e-3) << beta;
    EXPECT_LT(rel(Qd.block<3, 3>(kAtt, kBg), Qd_ref.block<3, 3>(kAtt, kBg)), 5e-3) << beta;
    // Velocity and attitude noise: white noise plus the bias noise that
    // reached them (for beta dt >> 1 the white-noise equivalent 2 sigma^2 / beta).
    EXPECT_LT(rel(Qd.block<3, 3>(kVel, kVel), Qd_ref.block<3, 3>(kVel, kVel)), 0.05) << beta;
    EXPECT_LT(rel(Qd.block<3, 3>(kAtt, kAtt), Qd_ref.block<3, 3>(kAtt, kAtt)), 0.05) << beta;
    EXPECT_LT(Phi.cwiseAbs().maxCoeff(), 20.0);  // stable
  }
}

}  // namespace
}  // namespace bridgenav
