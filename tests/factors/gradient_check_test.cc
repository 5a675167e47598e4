// ceres::GradientChecker for every factor of factors/ (issue 9), with the
// manifolds of factors/nav_blocks.h attached so the Jacobians are compared
// in the tangent space (m, m/s, rad) the solver uses, at random non-trivial
// states (fixed seeds): latitude ~0.6 rad (and 1.4 rad for the GNSS
// factors), ~20 m/s, non-zero attitude and biases, non-zero residuals.
//
// TOLERANCE. GradientChecker evaluates the user Jacobians and Ridders'
// extrapolated central differences and maps both to the tangent space.
//  - Analytic and scalar factors (GmBiasFactor, GmLogDetFactor, the
//    stochastic factors): every entry within 1e-6 relative (Ceres'
//    criterion; the absolute error where one of them is exactly zero). A
//    wrong sign, factor or missing term is an O(1) relative error; the
//    negative control shows a 1e-4 relative error in one entry is caught.
//  - Navigation factors (IMU, GNSS, prior): an entry passes at 1e-6
//    relative, or when its absolute error is below 2e-7 of the largest
//    entry of its residual row over all blocks. The numeric derivative's
//    absolute error is set by the round-off of the whole residual: lla is
//    stored in radians, so a position is quantised at ulp(lat) R ~ 0.7 nm,
//    and whitened by 1/sigma ~ 1e3 1/m that is ~1e-6 of noise on residuals of
//    ~1e3 (the IMU factor), divided by the final Ridders step. Entries of
//    ~1e-3 in rows of ~1e3 (e.g. the vertical velocity's effect on the east
//    residual) are then known numerically only to ~1e-4 relative. The
//    largest row-relative error measured over all probes is 3.0e-8 (GNSS
//    position at latitude 1.4 rad; the probes print theirs): 2e-7 leaves a
//    factor ~7.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <ceres/autodiff_cost_function.h>
#include <ceres/gradient_checker.h>
#include <ceres/manifold.h>
#include <ceres/numeric_diff_options.h>
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include "core/earth.h"
#include "core/error_state_model.h"
#include "factors/gm_bias_factor.h"
#include "factors/gnss_error_factor.h"
#include "factors/gnss_factor.h"
#include "factors/imu_factor.h"
#include "factors/nav_blocks.h"
#include "factors/nhc_factor.h"
#include "factors/odometer_factor.h"
#include "factors/zaru_factor.h"
#include "factors/zupt_factor.h"
#include "factors/prior_factor.h"
#include "factors/stochastic_factors.h"
#include "tests/factors/factor_test_data.h"
#include "sim/random.h"

namespace bridgenav::factors {
namespace {

using testing::NodeErrorSigma;
using testing::RandomError;
using testing::RandomState;

constexpr double kRelativePrecision = 1e-6;
constexpr double kNavRowPrecision = 2e-7;

// Ridders' first step is 32 delta, delta = max(r, r |x|) with r the
// "relative" initial step: Ceres' default r = 1e-2 starts latitude 1.4 rad
// at +-0.45 rad (past the pole), log sigma = -13.8 at +-4.4 (the log
// determinant's square root turns imaginary) and biases of 1e-3 at +-0.32.
// r = 1e-4 starts at 32e-4 of the parameter (29 km of latitude, 0.7 m of
// height, 0.06 m/s) or 3.2e-3 absolute, and ends 2^9 times smaller.
ceres::NumericDiffOptions NumericOptions() {
  ceres::NumericDiffOptions o;
  o.ridders_relative_initial_step_size = 1e-3;
  return o;
}

// Probes `f` at `params`; returns the number of tangent-space Jacobian
// entries outside the tolerance above (each reported). row_precision = 0:
// the relative criterion alone.
int BadJacobianEntries(const ceres::CostFunction& f,
                       const std::vector<const ceres::Manifold*>& manifolds,
                       const std::vector<const double*>& params, double row_precision) {
  const ceres::GradientChecker checker(&f, &manifolds, NumericOptions());
  ceres::GradientChecker::ProbeResults results;
  const bool all_within_relative = checker.Probe(params.data(), kRelativePrecision, &results);
  EXPECT_TRUE(results.return_value) << results.error_log;
  if (!results.return_value) return -1;
  if (all_within_relative) return 0;
  const int rows = f.num_residuals();
  std::vector<double> row_scale(rows, 0.0);
  for (const ceres::Matrix& J : results.local_numeric_jacobians) {
    for (int r = 0; r < rows; ++r) {
      row_scale[r] = std::max(row_scale[r], J.row(r).cwiseAbs().maxCoeff());
    }
  }
  int bad = 0;
  double worst = 0.0;  // the smaller of the relative and the row-relative error
  for (size_t k = 0; k < results.local_jacobians.size(); ++k) {
    const ceres::Matrix& user = results.local_jacobians[k];
    const ceres::Matrix& numeric = results.local_numeric_jacobians[k];
    for (int r = 0; r < user.rows(); ++r) {
      for (int c = 0; c < user.cols(); ++c) {
        const double abs_err = std::abs(user(r, c) - numeric(r, c));
        const double scale = std::max(std::abs(user(r, c)), std::abs(numeric(r, c)));
        worst = std::max(worst, std::min(abs_err / scale, abs_err / row_scale[r]));
        if (abs_err <= kRelativePrecision * scale || abs_err <= row_precision * row_scale[r]) {
          continue;
        }
        ++bad;
        ADD_FAILURE() << "block " << k << " row " << r << " col " << c << ": user "
                      << user(r, c) << ", numeric " << numeric(r, c) << ", row scale "
                      << row_scale[r];
      }
    }
  }
  std::printf("worst Jacobian error %.3g (relative %.3g)\n", worst,
              results.maximum_relative_error);
  return bad;
}

void ExpectJacobiansMatch(const ceres::CostFunction& f,
                          const std::vector<const ceres::Manifold*>& manifolds,
                          const std::vector<const double*>& params) {
  EXPECT_EQ(BadJacobianEntries(f, manifolds, params, 0.0), 0);
}

void ExpectNavJacobiansMatch(const ceres::CostFunction& f,
                             const std::vector<const ceres::Manifold*>& manifolds,
                             const std::vector<const double*>& params) {
  EXPECT_EQ(BadJacobianEntries(f, manifolds, params, kNavRowPrecision), 0);
}

// ------------------------------------------------------------------ IMU

// The analytic ImuCostFunction against the autodiff ImuFactor: the same
// residual (to round-off) and the same tangent-space Jacobians (each block's
// ambient Jacobian times its manifold's PlusJacobian) within 1e-9 of the
// largest entry of the row: both are exact derivatives of one double
// computation, so only round-off separates them (measured: 7.8e-15).
void ExpectSameTangentJacobians(const ceres::CostFunction& a, const ceres::CostFunction& b,
                                const std::vector<const ceres::Manifold*>& manifolds,
                                const std::vector<const double*>& params) {
  const int n = a.num_residuals();
  const std::vector<int32_t>& sizes = a.parameter_block_sizes();
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> ja, jb;
  std::vector<double*> pa, pb;
  for (int32_t s : sizes) {
    ja.emplace_back(n, s);
    jb.emplace_back(n, s);
  }
  for (size_t k = 0; k < sizes.size(); ++k) {
    pa.push_back(ja[k].data());
    pb.push_back(jb[k].data());
  }
  Eigen::VectorXd ra(n), rb(n);
  ASSERT_TRUE(a.Evaluate(params.data(), ra.data(), pa.data()));
  ASSERT_TRUE(b.Evaluate(params.data(), rb.data(), pb.data()));
  EXPECT_LE((ra - rb).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + ra.cwiseAbs().maxCoeff()));
  std::vector<Eigen::MatrixXd> ta, tb;
  Eigen::VectorXd row_max = Eigen::VectorXd::Zero(n);
  for (size_t k = 0; k < sizes.size(); ++k) {
    Eigen::MatrixXd P = Eigen::MatrixXd::Identity(sizes[k], sizes[k]);
    if (manifolds[k] != nullptr) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Pr(
          manifolds[k]->AmbientSize(), manifolds[k]->TangentSize());
      ASSERT_TRUE(manifolds[k]->PlusJacobian(params[k], Pr.data()));
      P = Pr;
    }
    ta.push_back(ja[k] * P);
    tb.push_back(jb[k] * P);
    row_max = row_max.cwiseMax(ta.back().cwiseAbs().rowwise().maxCoeff());
  }
  double worst = 0.0;
  for (size_t k = 0; k < sizes.size(); ++k) {
    for (int r = 0; r < n; ++r) {
      const double err = (ta[k].row(r) - tb[k].row(r)).cwiseAbs().maxCoeff() / row_max[r];
      worst = std::max(worst, err);
      EXPECT_LE(err, 1e-9) << "block " << k << " row " << r;
    }
  }
  std::printf("analytic vs autodiff IMU Jacobians: largest row-relative difference %.2e\n",
              worst);
}

// A 3 s segment of the simulated drive from its biased truth, propagated
// through PropagateImuSegment (the factor's real input).
class ImuFactorGradientTest : public ::testing::Test {
 protected:
  void SetUp() override {
    truth_ = testing::TestDrive(6.0, 1000.0);
    raw_ = testing::WithBiases(truth_.ideal_imu, testing::TestGyroBias(),
                               testing::TestAccelBias());
    const NoisePsd qc = (NoisePsd() << Eigen::Vector3d::Constant(3e-4 * 3e-4),
                         Eigen::Vector3d::Constant(2e-3 * 2e-3), Eigen::Vector3d::Constant(1e-10),
                         Eigen::Vector3d::Constant(1e-8))
                            .finished();
    const NavState<double> xbar_i = testing::BiasedTruth(truth_, 200);  // t0 + 1 s
    ImuIncrement<double> history;
    history.dt = 0.0;
    auto seg = PropagateImuSegment(xbar_i, history, raw_.data(), raw_.data() + raw_.size(),
                                   xbar_i.t + 3.0, qc, 0.1);
    ASSERT_TRUE(seg.ok()) << seg.status().message();
    seg_ = *seg;
  }

  // Node blocks of x_i (biases split between the node and the turn-on
  // constants) and x_j.
  void Probe(const NavState<double>& x_i, const NavState<double>& x_j) {
    NodeBlocks i, j;
    SetNodeBlocks(x_i, &i);
    SetNodeBlocks(x_j, &j);
    double cg[3], ca[3];
    for (int k = 0; k < 3; ++k) {
      cg[k] = 0.7 * x_i.bg[k];
      ca[k] = 0.6 * x_i.ba[k];
      i.bg[k] = x_i.bg[k] - cg[k];
      i.ba[k] = x_i.ba[k] - ca[k];
    }
    ceres::AutoDiffCostFunction<ImuFactor, 9, 3, 3, 4, 3, 3, 3, 3, 3, 3, 4> autodiff(
        new ImuFactor(&seg_));
    const ImuCostFunction analytic(&seg_);
    const LlaManifold lla;
    const AttitudeManifold att;
    const std::vector<const ceres::Manifold*> manifolds = {
        &lla, nullptr, &att, nullptr, nullptr, nullptr, nullptr, &lla, nullptr, &att};
    const std::vector<const double*> params = {i.lla, i.v, i.q, i.bg, i.ba,
                                               cg,    ca,  j.lla, j.v, j.q};
    {
      SCOPED_TRACE("autodiff");
      ExpectNavJacobiansMatch(autodiff, manifolds, params);
    }
    {
      SCOPED_TRACE("analytic");
      ExpectNavJacobiansMatch(analytic, manifolds, params);
    }
    ExpectSameTangentJacobians(autodiff, analytic, manifolds, params);
  }

  sim::SimulatedTruth truth_;
  std::vector<ImuSample> raw_;
  ImuSegment seg_;
};

TEST_F(ImuFactorGradientTest, JacobiansMatchAtPerturbedNodes) {
  ASSERT_EQ(seg_.steps, 600);
  std::mt19937 gen{12345};
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE(trial);
    const NavState<double> x_i = Plus(seg_.xbar_i, RandomError(NodeErrorSigma(), &gen));
    const NavState<double> x_j = Plus(seg_.xhat_j, RandomError(NodeErrorSigma(), &gen));
    Probe(x_i, x_j);
  }
}

// At the linearization point with x_j = xhat_j every error is zero: the
// attitude error is at the zero branch of QuaternionLog.
TEST_F(ImuFactorGradientTest, JacobiansMatchAtZeroResidual) {
  NavState<double> x_j = seg_.xhat_j;
  x_j.bg.setZero();
  x_j.ba.setZero();
  Probe(seg_.xbar_i, x_j);
}

// ------------------------------------------------------------------ NHC

TEST(NhcFactorGradientTest, JacobiansMatchWithLeverArmAndTurnRate) {
  std::mt19937 gen{77};
  const Eigen::Vector3d lever(0.2, -1.3, -0.4);
  const Eigen::Vector3d w_nb(0.01, -0.02, 0.25);
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE(trial);
    const NavState<double> x = RandomState(0.6, &gen);
    NodeBlocks b;
    SetNodeBlocks(x, &b);
    double vehicle[3] = {0.0, 0.0, 0.0};
    ceres::AutoDiffCostFunction<NhcFactor, 2, 3, 4, 3> f(new NhcFactor(0.1, lever, w_nb));
    const AttitudeManifold att;
    ExpectNavJacobiansMatch(f, {nullptr, &att, nullptr}, {b.v, b.q, vehicle});
  }
}

// With a base mounting and a residual (m_pitch, m_yaw) in the vehicle block:
// the Jacobians (the mounting columns included), and the frame equals
// AttitudeToCnb(0, m_pitch, m_yaw) C_vb (filters/constraints.h).
TEST(NhcFactorGradientTest, JacobiansMatchInAMisalignedVehicleFrame) {
  std::mt19937 gen{79};
  const Eigen::Vector3d lever(0.2, -1.3, -0.4);
  const Eigen::Vector3d w_nb(0.01, -0.02, 0.25);
  const Eigen::Matrix3d C_vb = AttitudeToCnb(0.01, 0.035, 0.052);
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE(trial);
    const NavState<double> x = RandomState(0.6, &gen);
    NodeBlocks b;
    SetNodeBlocks(x, &b);
    double vehicle[3] = {-0.012 * trial, 0.021, 0.0};
    ceres::AutoDiffCostFunction<NhcFactor, 2, 3, 4, 3> f(new NhcFactor(0.1, lever, w_nb, C_vb));
    const AttitudeManifold att;
    ExpectNavJacobiansMatch(f, {nullptr, &att, nullptr}, {b.v, b.q, vehicle});
  }
  // Zero for motion along the vehicle's forward axis, not the body's.
  const double m[3] = {-0.012, 0.021, 0.0};
  const Eigen::Matrix3d C_eff = AttitudeToCnb(0.0, m[0], m[1]) * C_vb;
  NavState<double> x = RandomState(0.6, &gen);
  x.v_n = x.q_nb * (C_eff.transpose() * Eigen::Vector3d(0.0, 21.0, 0.0));
  NodeBlocks b;
  SetNodeBlocks(x, &b);
  const NhcFactor f(0.1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), C_vb);
  double r[2];
  ASSERT_TRUE(f(b.v, b.q, m, r));
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_NEAR(r[1], 0.0, 1e-12);
}

TEST(OdometerFactorGradientTest, JacobiansMatchWithScaleFactorLeverArmAndMounting) {
  std::mt19937 gen{80};
  const Eigen::Vector3d lever(-0.4, -1.2, -0.5);
  const Eigen::Vector3d w_nb(0.01, -0.02, 0.25);
  const Eigen::Matrix3d C_vb = AttitudeToCnb(0.0, -0.02, 0.03);
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE(trial);
    const NavState<double> x = RandomState(0.6, &gen);
    NodeBlocks b;
    SetNodeBlocks(x, &b);
    double vehicle[3] = {0.01, -0.015, 0.004 * (trial - 1)};
    ceres::AutoDiffCostFunction<OdometerFactor, 1, 3, 4, 3> f(
        new OdometerFactor(14.0, 0.05, lever, w_nb, C_vb));
    const AttitudeManifold att;
    ExpectNavJacobiansMatch(f, {nullptr, &att, nullptr}, {b.v, b.q, vehicle});
  }
  // Zero when the reading is (1 + k) times the forward speed.
  NavState<double> x = RandomState(0.6, &gen);
  x.v_n = x.q_nb * (C_vb.transpose() * Eigen::Vector3d(0.0, 14.0, 0.0));
  NodeBlocks b;
  SetNodeBlocks(x, &b);
  const double vehicle[3] = {0.0, 0.0, 0.01};
  const OdometerFactor f(14.14, 0.05, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), C_vb);
  double r[1];
  ASSERT_TRUE(f(b.v, b.q, vehicle, r));
  EXPECT_NEAR(r[0], 0.0, 1e-9);
}

TEST(VehiclePriorFactorGradientTest, WhitensWithTheFilterCovariance) {
  Eigen::Matrix3d L;
  L << 0.02, 0, 0, 0.005, 0.03, 0, 0, 0, 0.01;
  const Eigen::Matrix3d W = L.inverse();
  double x[3] = {0.03, -0.01, 0.005};
  ceres::AutoDiffCostFunction<VehiclePriorFactor, 3, 3> f(
      new VehiclePriorFactor(Eigen::Vector3d::Zero(), W));
  ExpectNavJacobiansMatch(f, {nullptr}, {x});
  // r = L^-1 x: |r|^2 = x^T (L L^T)^-1 x.
  double r[3];
  const double* p[] = {x};
  ASSERT_TRUE(f.Evaluate(p, r, nullptr));
  const Eigen::Vector3d xv(x[0], x[1], x[2]);
  EXPECT_NEAR(Eigen::Vector3d(r[0], r[1], r[2]).squaredNorm(),
              xv.dot((L * L.transpose()).inverse() * xv), 1e-9);
}

TEST(NhcFactorGradientTest, ZeroForMotionAlongTheForwardAxis) {
  std::mt19937 gen{78};
  NavState<double> x = RandomState(0.6, &gen);
  x.v_n = x.q_nb * Eigen::Vector3d(0.0, 21.0, 0.0);
  NodeBlocks b;
  SetNodeBlocks(x, &b);
  const NhcFactor f(0.1, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const double vehicle[3] = {0.0, 0.0, 0.0};
  double r[2];
  ASSERT_TRUE(f(b.v, b.q, vehicle, r));
  EXPECT_NEAR(r[0], 0.0, 1e-12);
  EXPECT_NEAR(r[1], 0.0, 1e-12);
  // A 0.3 m/s side slip: 3 sigma in the lateral row.
  x.v_n += x.q_nb * Eigen::Vector3d(0.3, 0.0, 0.0);
  SetNodeBlocks(x, &b);
  ASSERT_TRUE(f(b.v, b.q, vehicle, r));
  EXPECT_NEAR(r[0], 3.0, 1e-9);
}

TEST(ZuptFactorGradientTest, JacobianIsTheInverseSigma) {
  double v[3] = {0.3, -0.2, 0.05};
  ceres::AutoDiffCostFunction<ZuptFactor, 3, 3> f(new ZuptFactor(0.02));
  ExpectNavJacobiansMatch(f, {nullptr}, {v});
  double r[3];
  const double* p[] = {v};
  ASSERT_TRUE(f.Evaluate(p, r, nullptr));
  EXPECT_NEAR(r[0], 15.0, 1e-12);  // 0.3 m/s at 0.02 m/s: 15 sigma
}

TEST(ZaruFactorGradientTest, JacobiansMatch) {
  std::mt19937 gen{2027};
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE(trial);
    const NavState<double> x = RandomState(0.6, &gen);
    const Eigen::Vector3d w_ie_n = EarthRateEnu<double>(0.6);
    const Eigen::Vector3d w_mean(2e-3, -1e-3, 4e-4);
    ceres::AutoDiffCostFunction<ZaruFactor, 3, 4, 3, 3> f(new ZaruFactor(w_mean, w_ie_n, 2e-4));
    NodeBlocks n;
    SetNodeBlocks(x, &n);
    double cg[3] = {5e-4, -3e-4, 1e-4};
    const AttitudeManifold att;
    ExpectNavJacobiansMatch(f, {&att, nullptr, nullptr}, {n.q, n.bg, cg});
  }
}

TEST(ZaruFactorTest, ZeroAtRestWithTheTrueBias) {
  // At rest the gyro reads the total bias plus the Earth rate in the body
  // frame: with that bias the residual is 0; 1e-5 rad/s of bias error is
  // 1e-5 / sigma.
  std::mt19937 gen{32};
  const NavState<double> x = RandomState(0.6, &gen);
  const Eigen::Vector3d w_ie_n = EarthRateEnu<double>(0.6);
  NodeBlocks n;
  SetNodeBlocks(x, &n);
  double cg[3] = {5e-4, -3e-4, 1e-4};
  const Eigen::Vector3d total = Eigen::Vector3d(n.bg[0], n.bg[1], n.bg[2]) +
                                Eigen::Vector3d(cg[0], cg[1], cg[2]);
  const Eigen::Vector3d w_mean = total + x.q_nb.conjugate() * w_ie_n;
  const double sd = 2e-4;
  double r[3];
  ASSERT_TRUE(ZaruFactor(w_mean, w_ie_n, sd)(n.q, n.bg, cg, r));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r[k], 0.0, 1e-10) << k;
  n.bg[2] -= 1e-5;
  ASSERT_TRUE(ZaruFactor(w_mean, w_ie_n, sd)(n.q, n.bg, cg, r));
  EXPECT_NEAR(r[2], 1e-5 / sd, 1e-9);
}

// ----------------------------------------------------------------- GNSS

// A GNSS fix for the position factors: the antenna of a state a few metres
// from x.
Eigen::Vector3d FixNear(const NavState<double>& x, const Eigen::Vector3d& lever,
                        std::mt19937* gen) {
  const NavState<double> fix_state = Plus(x, RandomError(NodeErrorSigma(), gen));
  return ApplyCurvilinearOffset<double>(fix_state.lla, fix_state.q_nb * lever);
}

TEST(GnssFactorGradientTest, PositionJacobiansMatchWithLeverArm) {
  std::mt19937 gen{2024};
  const Eigen::Vector3d lever(0.35, 1.20, 0.95);  // right, forward, up [m]
  for (double lat : {0.6, 1.4}) {
    for (int trial = 0; trial < 3; ++trial) {
      SCOPED_TRACE(::testing::Message() << "lat " << lat << " trial " << trial);
      const NavState<double> x = RandomState(lat, &gen);
      const Eigen::Vector3d lla_gnss = FixNear(x, lever, &gen);
      ceres::AutoDiffCostFunction<GnssPositionFactor, 3, 3, 4> f(
          new GnssPositionFactor(lla_gnss, Eigen::Vector3d(1.5, 1.5, 3.0), lever));
      NodeBlocks n;
      SetNodeBlocks(x, &n);
      const LlaManifold lla;
      const AttitudeManifold att;
      ExpectNavJacobiansMatch(f, {&lla, &att}, {n.lla, n.q});
    }
  }
}

TEST(GnssFactorGradientTest, VelocityJacobiansMatchWithLeverArm) {
  std::mt19937 gen{2025};
  const Eigen::Vector3d lever(0.35, 1.20, 0.95);
  for (double lat : {0.6, 1.4}) {
    for (int trial = 0; trial < 3; ++trial) {
      SCOPED_TRACE(::testing::Message() << "lat " << lat << " trial " << trial);
      const NavState<double> x = RandomState(lat, &gen);
      // Turning at ~10 deg/s with some roll and pitch rate; w_in_n: Earth
      // rate plus the transport rate of x (earth.h).
      const Eigen::Vector3d w_ib_b(0.03, -0.02, -0.17);
      double r_m, r_n;
      RadiiOfCurvature(x.lla.x(), &r_m, &r_n);
      const Eigen::Vector3d w_in_n =
          EarthRateEnu(x.lla.x()) + TransportRateEnu(x.lla.x(), x.lla.z(), x.v_n, r_m, r_n);
      const Eigen::Vector3d v_gnss = x.v_n + Eigen::Vector3d(0.12, -0.2, 0.05);
      ceres::AutoDiffCostFunction<GnssVelocityFactor, 3, 3, 4> f(new GnssVelocityFactor(
          v_gnss, Eigen::Vector3d(0.1, 0.1, 0.2), lever, w_ib_b, w_in_n));
      NodeBlocks n;
      SetNodeBlocks(x, &n);
      const AttitudeManifold att;
      ExpectNavJacobiansMatch(f, {nullptr, &att}, {n.v, n.q});
    }
  }
}

// ---------------------------------------------------------------- prior

// The sigmas of the node prior's 21 states: the filter's at a node, then the
// turn-on constants (gyro, accelerometer).
Eigen::Matrix<double, kPriorDim, 1> PriorSigma() {
  Eigen::Matrix<double, kPriorDim, 1> sigma;
  sigma << NodeErrorSigma(), Eigen::Vector3d::Constant(2e-3), Eigen::Vector3d::Constant(0.1);
  return sigma;
}

// A dense covariance: the given sigmas with random correlations
// (A A^T / N + I / 2, A standard normal, drawn with n01 from gen).
template <int N>
Eigen::Matrix<double, N, N> RandomDenseCovariance(const Eigen::Matrix<double, N, 1>& sigma,
                                                  bridgenav::sim::Normal* n01,
                                                  std::mt19937* gen) {
  Eigen::Matrix<double, N, N> A;
  for (int r = 0; r < N; ++r) {
    for (int c = 0; c < N; ++c) A(r, c) = (*n01)(*gen);
  }
  const Eigen::Matrix<double, N, N> corr =
      A * A.transpose() / N + 0.5 * Eigen::Matrix<double, N, N>::Identity();
  return sigma.asDiagonal() * corr * sigma.asDiagonal();
}

TEST(NodePriorFactorGradientTest, JacobiansMatch) {
  std::mt19937 gen{77};
  bridgenav::sim::Normal n01;
  const PriorMatrix P = RandomDenseCovariance<kPriorDim>(PriorSigma(), &n01, &gen);
  auto S = PriorSqrtInformation(P);
  ASSERT_TRUE(S.ok()) << S.status().message();

  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE(trial);
    const NavState<double> xbar = RandomState(0.6, &gen);
    Eigen::Matrix<double, 6, 1> cbar;
    cbar << 1e-3, -2e-3, 5e-4, 0.05, -0.1, 0.08;
    const NavState<double> x = Plus(xbar, RandomError(NodeErrorSigma(), &gen));
    double cg[3], ca[3];
    for (int k = 0; k < 3; ++k) {
      cg[k] = cbar[k] + 1e-3 * n01(gen);
      ca[k] = cbar[3 + k] + 0.05 * n01(gen);
    }
    NodeBlocks n;
    SetNodeBlocks(x, &n);
    ceres::AutoDiffCostFunction<NodePriorFactor, kPriorDim, 3, 3, 4, 3, 3, 3, 3> f(
        new NodePriorFactor(xbar, cbar, *S));
    const LlaManifold lla;
    const AttitudeManifold att;
    ExpectNavJacobiansMatch(f, {&lla, nullptr, &att, nullptr, nullptr, nullptr, nullptr},
                         {n.lla, n.v, n.q, n.bg, n.ba, cg, ca});
  }
}

// ------------------------------------------------ GNSS error states

TEST(GnssErrorFactorGradientTest, PositionJacobiansMatchWithLeverArm) {
  std::mt19937 gen{2026};
  const Eigen::Vector3d lever(0.35, 1.20, 0.95);
  for (double lat : {0.6, 1.4}) {
    for (int trial = 0; trial < 3; ++trial) {
      SCOPED_TRACE(::testing::Message() << "lat " << lat << " trial " << trial);
      const NavState<double> x = RandomState(lat, &gen);
      const Eigen::Vector3d lla_gnss = FixNear(x, lever, &gen);
      const Eigen::Vector3d s(1.3, 0.8, 2.0);
      ceres::AutoDiffCostFunction<GnssErrorPositionFactor, 3, 3, 4, 3> f(
          new GnssErrorPositionFactor(lla_gnss, s, s.cwiseProduct(Eigen::Vector3d(0.7, 0.7, 1.4)),
                                      lever));
      NodeBlocks n;
      SetNodeBlocks(x, &n);
      double g[3] = {1.1, -0.4, 2.3};
      const LlaManifold lla;
      const AttitudeManifold att;
      ExpectNavJacobiansMatch(f, {&lla, &att, nullptr}, {n.lla, n.q, g});
    }
  }
}

TEST(GnssErrorFactorTest, PositionResidualIsTheWhitePartOfTheFixError) {
  // A fix displaced from the antenna by s (g + w): the residual is -w /
  // white, whatever g is, once the factor is given the same g.
  std::mt19937 gen{31};
  const Eigen::Vector3d lever(0.0, 0.5, 1.2);
  const NavState<double> x = RandomState(0.6, &gen);
  const Eigen::Vector3d s(1.3, 0.8, 2.0), white(0.7, 0.7, 1.4), g(1.1, -0.4, 2.3),
      w(0.3, -0.2, 0.5);
  const Eigen::Vector3d antenna = ApplyCurvilinearOffset<double>(x.lla, x.q_nb * lever);
  const Eigen::Vector3d lla_gnss =
      ApplyCurvilinearOffset<double>(antenna, s.cwiseProduct(g + w));
  const GnssErrorPositionFactor f(lla_gnss, s, s.cwiseProduct(white), lever);
  NodeBlocks n;
  SetNodeBlocks(x, &n);
  double r[3];
  ASSERT_TRUE(f(n.lla, n.q, g.data(), r));
  // The curvilinear offset applied at the antenna and measured from the
  // fix is a first-order map: its round trip over these ~3 m is good to
  // ~2e-6 m (measured 1.9e-6 whitened). A wrong sign or scale of s g is an
  // O(1) error.
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(r[k], -w[k] / white[k], 1e-5) << k;
}

TEST(GnssErrorFactorTest, GaussMarkovResidualIsTheExactDiscretisation) {
  const Eigen::Vector3d tc(60.0, 30.0, 120.0), sigma(1.5, 1.0, 3.0);
  const double dt = 7.0;
  const GnssErrorGmFactor f(dt, tc, sigma);
  const double gi[3] = {1.0, -2.0, 0.5}, gj[3] = {0.4, 0.3, -1.0};
  double r[3];
  ASSERT_TRUE(f(gi, gj, r));
  for (int k = 0; k < 3; ++k) {
    const double phi = std::exp(-dt / tc[k]);
    const double q = sigma[k] * sigma[k] * (1.0 - phi * phi);
    EXPECT_NEAR(r[k], (gj[k] - phi * gi[k]) / std::sqrt(q), 1e-12) << k;
  }
}

// The node prior (the marginal of the 21) and the conditional prior on g
// together are the filter's joint Gaussian on the 24 states: the two costs
// sum to e24^T P24^-1 e24 / 2 exactly, and the Jacobians match.
TEST(GnssErrorFactorGradientTest, ConditionalPriorCompletesTheJointGaussian) {
  std::mt19937 gen{78};
  bridgenav::sim::Normal n01;
  constexpr int kN = kPriorDim + 3;
  Eigen::Matrix<double, kN, 1> sigma;
  sigma << PriorSigma(), Eigen::Vector3d(1.5, 1.5, 3.0);
  const GnssErrorJointCovariance P = RandomDenseCovariance<kN>(sigma, &n01, &gen);
  auto S = PriorSqrtInformation(P.topLeftCorner<kPriorDim, kPriorDim>());
  ASSERT_TRUE(S.ok()) << S.status().message();
  Eigen::Matrix<double, 3, kPriorDim> K;
  Eigen::Matrix3d Sg;
  ASSERT_TRUE(GnssErrorPriorFactor::Conditional(P, *S, &K, &Sg).ok());
  const GnssErrorJointCovariance Pinv = P.inverse();

  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE(trial);
    const NavState<double> xbar = RandomState(0.6, &gen);
    Eigen::Matrix<double, 6, 1> cbar;
    cbar << 1e-3, -2e-3, 5e-4, 0.05, -0.1, 0.08;
    const Eigen::Vector3d gbar(0.8, -1.2, 2.0);
    const NavState<double> x = Plus(xbar, RandomError(NodeErrorSigma(), &gen));
    double cg[3], ca[3], g[3];
    for (int k = 0; k < 3; ++k) {
      cg[k] = cbar[k] + 1e-3 * n01(gen);
      ca[k] = cbar[3 + k] + 0.05 * n01(gen);
      g[k] = gbar[k] + 1.5 * n01(gen);
    }
    NodeBlocks n;
    SetNodeBlocks(x, &n);
    ceres::AutoDiffCostFunction<NodePriorFactor, kPriorDim, 3, 3, 4, 3, 3, 3, 3> marginal(
        new NodePriorFactor(xbar, cbar, *S));
    ceres::AutoDiffCostFunction<GnssErrorPriorFactor, 3, 3, 3, 4, 3, 3, 3, 3, 3> conditional(
        new GnssErrorPriorFactor(xbar, cbar, gbar, K, Sg));
    const double* blocks[] = {n.lla, n.v, n.q, n.bg, n.ba, cg, ca, g};
    Eigen::Matrix<double, kPriorDim, 1> rm;
    Eigen::Vector3d rc;
    ASSERT_TRUE(marginal.Evaluate(blocks, rm.data(), nullptr));
    ASSERT_TRUE(conditional.Evaluate(blocks, rc.data(), nullptr));
    Eigen::Matrix<double, kN, 1> e;
    e.head<kPriorDim>() = PriorError<double>(xbar, cbar, n.lla, n.v, n.q, n.bg, n.ba, cg, ca);
    e.tail<3>() = Eigen::Vector3d(g[0], g[1], g[2]) - gbar;
    const double joint = e.dot(Pinv * e);
    EXPECT_NEAR(rm.squaredNorm() + rc.squaredNorm(), joint, 1e-9 * joint);
    const LlaManifold lla;
    const AttitudeManifold att;
    ExpectNavJacobiansMatch(conditional,
                            {&lla, nullptr, &att, nullptr, nullptr, nullptr, nullptr, nullptr},
                            {n.lla, n.v, n.q, n.bg, n.ba, cg, ca, g});
  }
}

// After a filter that takes the GNSS error as white, node 0's prior is the
// filter's state shifted by s g_0: the residual at (x, g) is the plain node
// prior's at x moved by s g in position, and the Jacobians match.
TEST(GnssErrorFactorGradientTest, WhiteFilterPriorIsThePriorOfTheShiftedPosition) {
  std::mt19937 gen{79};
  bridgenav::sim::Normal n01;
  const PriorMatrix P = RandomDenseCovariance<kPriorDim>(PriorSigma(), &n01, &gen);
  auto S = PriorSqrtInformation(P);
  ASSERT_TRUE(S.ok()) << S.status().message();
  const Eigen::Vector3d s(1.3, 0.8, 2.0);
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE(trial);
    const NavState<double> xbar = RandomState(0.6, &gen);
    Eigen::Matrix<double, 6, 1> cbar;
    cbar << 1e-3, -2e-3, 5e-4, 0.05, -0.1, 0.08;
    const NavState<double> x = Plus(xbar, RandomError(NodeErrorSigma(), &gen));
    double cg[3], ca[3], g[3];
    for (int k = 0; k < 3; ++k) {
      cg[k] = cbar[k] + 1e-3 * n01(gen);
      ca[k] = cbar[3 + k] + 0.05 * n01(gen);
      g[k] = 1.5 * n01(gen);
    }
    NodeBlocks n;
    SetNodeBlocks(x, &n);
    ceres::AutoDiffCostFunction<NodePriorOfWhiteFilterFactor, kPriorDim, 3, 3, 4, 3, 3, 3, 3, 3>
        f(new NodePriorOfWhiteFilterFactor(xbar, cbar, *S, s));
    const double* blocks[] = {n.lla, n.v, n.q, n.bg, n.ba, cg, ca, g};
    Eigen::Matrix<double, kPriorDim, 1> r;
    ASSERT_TRUE(f.Evaluate(blocks, r.data(), nullptr));
    // The same node moved by s g (position only) under the plain prior.
    Eigen::Matrix<double, 15, 1> shift = Eigen::Matrix<double, 15, 1>::Zero();
    shift.head<3>() = s.cwiseProduct(Eigen::Vector3d(g[0], g[1], g[2]));
    NodeBlocks moved;
    SetNodeBlocks(Plus(x, shift), &moved);
    ceres::AutoDiffCostFunction<NodePriorFactor, kPriorDim, 3, 3, 4, 3, 3, 3, 3> plain(
        new NodePriorFactor(xbar, cbar, *S));
    const double* moved_blocks[] = {moved.lla, moved.v, moved.q, moved.bg, moved.ba, cg, ca};
    Eigen::Matrix<double, kPriorDim, 1> r_moved;
    ASSERT_TRUE(plain.Evaluate(moved_blocks, r_moved.data(), nullptr));
    // The curvilinear offsets are scaled at x in Plus and at xbar in Minus:
    // over the node's few metres from xbar that differs by ~1e-6 of the
    // few-metre shift, ~1e-6 m, whitened by the prior's metre-level position
    // sigmas; dropping the shift or flipping its sign moves r by O(1).
    EXPECT_LT((r - r_moved).cwiseAbs().maxCoeff(), 1e-4) << (r - r_moved).transpose();
    const double* unshifted_blocks[] = {n.lla, n.v, n.q, n.bg, n.ba, cg, ca};
    Eigen::Matrix<double, kPriorDim, 1> r_plain;
    ASSERT_TRUE(plain.Evaluate(unshifted_blocks, r_plain.data(), nullptr));
    EXPECT_GT((r - r_plain).norm(), 0.3);
    const LlaManifold lla;
    const AttitudeManifold att;
    ExpectNavJacobiansMatch(f, {&lla, nullptr, &att, nullptr, nullptr, nullptr, nullptr, nullptr},
                            {n.lla, n.v, n.q, n.bg, n.ba, cg, ca, g});
  }
}

// ------------------------------------------------------ 1GMP (analytic)

// Bias states of a gyro (rad/s) and an accelerometer (m/s^2) axis at
// correlation times from 0.5 s to 1000 s (beta dt from 2 to 1e-3), off the
// 1GMP mean so the residual is not small.
struct GmCase {
  double b0[3], b1[3];
  double log_beta, log_sigma, dt;
};

std::vector<GmCase> GmCases() {
  return {
      {{1.2e-3, -4e-4, 7e-4}, {1.1e-3, -6e-4, 9e-4}, std::log(1.0 / 300.0), std::log(2e-4), 1.0},
      {{0.02, -0.05, 0.01}, {0.05, -0.02, 0.03}, std::log(1.0 / 1000.0), std::log(0.03), 0.5},
      {{0.02, -0.05, 0.01}, {-0.01, 0.04, 0.02}, std::log(2.0), std::log(0.05), 1.0},
  };
}

TEST(GmBiasFactorGradientTest, AnalyticJacobiansMatchOnEveryAxis) {
  for (const GmCase& c : GmCases()) {
    for (int axis = 0; axis < 3; ++axis) {
      SCOPED_TRACE(::testing::Message() << "beta " << std::exp(c.log_beta) << " axis " << axis);
      const GmBiasFactor f(axis, c.dt);
      ExpectJacobiansMatch(f, {nullptr, nullptr, nullptr, nullptr},
                           {c.b0, c.b1, &c.log_beta, &c.log_sigma});
    }
  }
}

TEST(GmLogDetFactorGradientTest, AnalyticJacobiansMatch) {
  // Node spacings of a window: 1 s inside the outage, GNSS epochs around it.
  const std::vector<double> dt = {1.0, 1.0, 0.5, 1.0, 1.0, 2.0, 0.2};
  const GmLogDetFactor f(dt, std::log(1e-4), std::log(1e-6));
  for (double log_beta : {std::log(1e-4), std::log(1.0 / 300.0), std::log(2.0)}) {
    for (double log_sigma : {std::log(1e-6), std::log(3e-4), std::log(0.05)}) {
      SCOPED_TRACE(::testing::Message() << "log_beta " << log_beta << " log_sigma "
                                        << log_sigma);
      ExpectJacobiansMatch(f, {nullptr, nullptr}, {&log_beta, &log_sigma});
    }
  }
}

TEST(ExpectedGmFactorGradientTest, JacobiansMatch) {
  for (const GmCase& c : GmCases()) {
    SCOPED_TRACE(::testing::Message() << "beta " << std::exp(c.log_beta));
    // Posterior variances of the size of the squared mean change (the
    // E-step of a window without much information on the bias).
    const double m0 = c.b0[0], m1 = c.b1[0];
    const double v = 0.5 * (m1 - m0) * (m1 - m0) + 1e-2 * m0 * m0;
    ceres::AutoDiffCostFunction<ExpectedGmFactor, 1, 1, 1> f(
        new ExpectedGmFactor(m0, m1, v, 0.6 * v, 1.1 * v, c.dt));
    ExpectJacobiansMatch(f, {nullptr, nullptr}, {&c.log_beta, &c.log_sigma});
  }
}

// --------------------------------------------------- other stochastic

TEST(ArFitFactorGradientTest, JacobiansMatchOnEveryAxis) {
  for (const GmCase& c : GmCases()) {
    for (int axis = 0; axis < 3; ++axis) {
      SCOPED_TRACE(::testing::Message() << "beta " << std::exp(c.log_beta) << " axis " << axis);
      const double s_ar = std::exp(c.log_sigma) *
                          std::sqrt(-std::expm1(-2.0 * std::exp(c.log_beta) * c.dt));
      ceres::AutoDiffCostFunction<ArFitFactor, 1, 3, 3, 1> f(
          new ArFitFactor(axis, c.dt, s_ar, 0.5));
      ExpectJacobiansMatch(f, {nullptr, nullptr, nullptr}, {c.b0, c.b1, &c.log_beta});
    }
  }
}

TEST(LogParameterPriorGradientTest, JacobianMatches) {
  const double x = std::log(1.0 / 250.0);
  ceres::AutoDiffCostFunction<LogParameterPrior, 1, 1> f(
      new LogParameterPrior(std::log(1.0 / 300.0), 0.7));
  ExpectJacobiansMatch(f, {nullptr}, {&x});
}

// The joint prior: Jacobians, and r' r = d' Sigma^-1 d against the 2 x 2
// inverse written out (to rounding), at a strong negative correlation.
TEST(LogParameterJointPriorGradientTest, JacobiansMatchAndItIsTheBivariateQuadraticForm) {
  const double mb = std::log(1.0 / 300.0), ms = std::log(1.7e-4);
  const double lb = mb + 0.3, ls = ms - 0.05;
  const double sb = 0.45, ss = 0.12, rho = -0.9;
  ceres::AutoDiffCostFunction<LogParameterJointPrior, 2, 1, 1> f(
      new LogParameterJointPrior(mb, ms, sb, ss, rho));
  ExpectJacobiansMatch(f, {nullptr, nullptr}, {&lb, &ls});
  const double* p[2] = {&lb, &ls};
  double r[2];
  ASSERT_TRUE(f.Evaluate(p, r, nullptr));
  const double db = lb - mb, ds = ls - ms;
  const double det = sb * sb * ss * ss * (1.0 - rho * rho);
  const double q = (ss * ss * db * db - 2.0 * rho * sb * ss * db * ds + sb * sb * ds * ds) / det;
  EXPECT_NEAR(r[0] * r[0] + r[1] * r[1], q, 1e-12 * q);
  // Uncorrelated, it is the two independent LogParameterPriors.
  ceres::AutoDiffCostFunction<LogParameterJointPrior, 2, 1, 1> g(
      new LogParameterJointPrior(mb, ms, sb, ss, 0.0));
  ASSERT_TRUE(g.Evaluate(p, r, nullptr));
  EXPECT_NEAR(r[0], db / sb, 1e-15);
  EXPECT_NEAR(r[1], ds / ss, 1e-15);
}

TEST(RandomWalkBiasFactorGradientTest, JacobiansMatch) {
  const double b0[3] = {1.2e-3, -4e-4, 7e-4};
  const double b1[3] = {1.3e-3, -5e-4, 6.5e-4};
  ceres::AutoDiffCostFunction<RandomWalkBiasFactor, 3, 3, 3> f(
      new RandomWalkBiasFactor(Eigen::Vector3d(1e-9, 2e-9, 4e-9), 1.0));
  ExpectJacobiansMatch(f, {nullptr, nullptr}, {b0, b1});
}

// ------------------------------------------------- negative control

// GmBiasFactor with its log_beta derivative off by 1e-4 relative.
class SkewedGmBiasFactor final : public ceres::SizedCostFunction<1, 3, 3, 1, 1> {
 public:
  SkewedGmBiasFactor(int axis, double dt) : f_(axis, dt) {}
  bool Evaluate(double const* const* p, double* r, double** J) const override {
    if (!f_.Evaluate(p, r, J)) return false;
    if (J != nullptr && J[2] != nullptr) J[2][0] *= 1.0 + 1e-4;
    return true;
  }

 private:
  GmBiasFactor f_;
};

TEST(GradientCheckerControlTest, ASmallJacobianErrorIsCaught) {
  const GmCase c = GmCases()[0];
  const SkewedGmBiasFactor f(1, c.dt);
  const double* params[] = {c.b0, c.b1, &c.log_beta, &c.log_sigma};
  int bad = 0;
  ::testing::TestPartResultArray reported;
  {
    const ::testing::ScopedFakeTestPartResultReporter intercept(
        ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &reported);
    bad = BadJacobianEntries(f, std::vector<const ceres::Manifold*>(4, nullptr),
                             {params[0], params[1], params[2], params[3]}, 0.0);
  }
  EXPECT_EQ(bad, 1);
  ASSERT_EQ(reported.size(), 1);
  // The log_beta column (block 2).
  EXPECT_NE(std::string(reported.GetTestPartResult(0).message()).find("block 2 row 0 col 0"),
            std::string::npos)
      << reported.GetTestPartResult(0).message();
}

}  // namespace
}  // namespace bridgenav::factors
