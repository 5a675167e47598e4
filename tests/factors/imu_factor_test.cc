// PropagateImuSegment and ImuFactor (factors/imu_factor.h) on the simulated
// drive of factor_test_data.h (latitude 0.6 rad, 20-24 m/s, turning and
// climbing; the mechanization always carries Earth rotation, transport rate
// and the gravity change with height):
//  - chaining segments, history passed on, reproduces one continuous
//    ImuPropagator over the same samples, with segment ends on and between
//    IMU samples;
//  - xhat_j is the truth (the ideal IMU inverts the same mechanization);
//  - the residual is exactly zero at x_i = xbar_i, x_j = xhat_j, and
//    exactly the whitened nonlinear propagation error at x_i = xbar_i;
//  - Phi against central differences of the re-propagation through the
//    error state, and the residual's first-order change is Phi's;
//  - Q and sqrt_info: S^T S = Q^-1, symmetric positive definite, growing.
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <ceres/autodiff_cost_function.h>
#include <gtest/gtest.h>

#include "core/imu_propagator.h"
#include "core/imu_source.h"
#include "factors/imu_factor.h"
#include "tests/factors/factor_test_data.h"

namespace bridgenav::factors {
namespace {

// White noise of the micro-iBB-like IMU (sim/imu_error_model.h: 0.03
// deg/s/sqrt(Hz), 220 ug/sqrt(Hz)); the bias terms are ignored by the segment.
NoisePsd TestPsd() {
  NoisePsd qc;
  qc << Eigen::Vector3d::Constant(std::pow(DegToRad(0.03), 2)),
      Eigen::Vector3d::Constant(std::pow(220e-6 * 9.80665, 2)), Eigen::Vector3d::Constant(1e-9),
      Eigen::Vector3d::Constant(1e-7);
  return qc;
}

struct StateDiff {
  double pos_m, vel_mps, att_rad;
};

StateDiff Diff(const NavState<double>& a, const NavState<double>& b) {
  const ErrorState d = Minus(a, b);
  return {d.segment<3>(kPos).norm(), d.segment<3>(kVel).norm(), d.segment<3>(kAtt).norm()};
}

ImuIncrement<double> NoHistory() {
  ImuIncrement<double> h;
  h.dt = 0.0;
  return h;
}

class ImuSegmentTest : public ::testing::TestWithParam<double> {
 protected:
  void SetUp() override {
    truth_ = testing::TestDrive(8.0, GetParam());
    raw_ = testing::WithBiases(truth_.ideal_imu, testing::TestGyroBias(),
                               testing::TestAccelBias());
  }
  StatusOr<ImuSegment> Segment(const NavState<double>& x_i, const ImuIncrement<double>& history,
                               double t_j, double cov_interval_s = 0.1) const {
    return PropagateImuSegment(x_i, history, raw_.data(), raw_.data() + raw_.size(), t_j,
                               TestPsd(), cov_interval_s);
  }
  sim::SimulatedTruth truth_;
  std::vector<ImuSample> raw_;
};

// t0 = 1000 s and t0 = the scenarios' GPS time (~1.2e9 s, time stamps with
// 2.4e-7 s of round-off).
INSTANTIATE_TEST_SUITE_P(SmallAndGpsTime, ImuSegmentTest,
                         ::testing::Values(1000.0, sim::DefaultScenarioT0()));

// Segment ends: on samples, and between samples (2.0025 s, 3.0025 s and
// 4.5013 s after the start split an interval at 1/2, 1/2 and 0.26 of it).
std::vector<double> Boundaries(double t0) {
  return {t0 + 1.0, t0 + 2.0025, t0 + 3.0025, t0 + 4.5013, t0 + 5.5, t0 + 7.0};
}

// Chained segments against one propagator that stops at the same times
// (as a filter stops at GNSS epochs), and against one propagator that
// never splits, at the end (a sample time), and against the truth.
// Limits: at t0 = 1000 s (stamps exact to ~1e-13 s) 1 um, 1e-8 m/s and
// 1e-9 rad against the stopping propagator, sub-mm, 1e-5 m/s and 1e-9 rad
// against the unsplit one and the truth. At GPS time (~1.2e9 s, stamps with
// 2.4e-7 s of round-off) a chained segment uses the remainder of a split
// sample as the fraction (t_k - t_j) / dt_k of its nominal interval
// (ImuPropagator's start inside a sample), while the split took (t_j -
// t_{k-1}) / (t_k - t_{k-1}) of the stamp interval: the two parts sum to
// 1 + O(|t_k - t_{k-1} - dt_k| / dt_k) = 1 +- 5e-5 of the sample. Measured
// after the three splits: 4.4e-6 m, 6.3e-7 m/s, 2.6e-8 rad (against both
// propagators and the truth); asserted there: sub-mm, 1e-5 m/s, 1e-7 rad.
struct Limits {
  double pos_m, vel_mps, att_rad;
};

TEST_P(ImuSegmentTest, ChainedSegmentsReproduceOneContinuousPropagation) {
  const double t0 = truth_.states.front().t;
  const std::vector<double> ends = Boundaries(t0);
  const bool gps_time = t0 > 1e6;
  const Limits same = gps_time ? Limits{1e-4, 1e-5, 1e-7} : Limits{1e-6, 1e-8, 1e-9};
  const Limits other = gps_time ? Limits{1e-4, 1e-5, 1e-7} : Limits{1e-4, 1e-5, 1e-9};
  NavState<double> x = testing::BiasedTruth(truth_, 0);
  ImuIncrement<double> history = NoHistory();

  VectorImuSource source(raw_);
  ImuPropagator continuous(testing::BiasedTruth(truth_, 0), &source);
  int total_steps = 0;
  for (double t_j : ends) {
    SCOPED_TRACE(t_j - t0);
    auto seg = Segment(x, history, t_j);
    ASSERT_TRUE(seg.ok()) << seg.status().message();
    total_steps += seg->steps;
    auto more = continuous.PropagateTo(t_j);
    ASSERT_TRUE(more.ok() && *more);
    const StateDiff d = Diff(seg->xhat_j, continuous.state());
    EXPECT_LT(d.pos_m, same.pos_m);
    EXPECT_LT(d.vel_mps, same.vel_mps);
    EXPECT_LT(d.att_rad, same.att_rad);
    EXPECT_EQ(seg->xhat_j.t, t_j);
    EXPECT_EQ(seg->xhat_j.bg, x.bg);  // biases held over the segment
    EXPECT_EQ(seg->xhat_j.ba, x.ba);
    // The history handed on is the propagator's last increment.
    EXPECT_NEAR(seg->history_j.dt, continuous.last_increment().dt, 1e-12);
    EXPECT_LT((seg->history_j.dtheta - continuous.last_increment().dtheta).norm(), 1e-12);
    EXPECT_LT((seg->history_j.dvel - continuous.last_increment().dvel).norm(), 1e-12);
    x = seg->xhat_j;
    history = seg->history_j;
  }
  // 1400 samples, three of them split in two.
  EXPECT_EQ(total_steps, 1400 + 3);

  VectorImuSource source2(raw_);
  ImuPropagator unsplit(testing::BiasedTruth(truth_, 0), &source2);
  auto more = unsplit.PropagateTo(ends.back());
  ASSERT_TRUE(more.ok() && *more);
  EXPECT_EQ(unsplit.stats().splits, 0);
  const StateDiff d = Diff(x, unsplit.state());
  std::printf("chained - unsplit at %.1f s: %.3g m, %.3g m/s, %.3g rad\n", ends.back() - t0,
              d.pos_m, d.vel_mps, d.att_rad);
  EXPECT_LT(d.pos_m, other.pos_m);
  EXPECT_LT(d.vel_mps, other.vel_mps);
  EXPECT_LT(d.att_rad, other.att_rad);
  // The truth: the ideal IMU is the inverse of the same mechanization.
  const StateDiff dt = Diff(x, truth_.states[1400]);
  EXPECT_LT(dt.pos_m, other.pos_m);
  EXPECT_LT(dt.vel_mps, other.vel_mps);
  EXPECT_LT(dt.att_rad, other.att_rad);
}

// xhat_j of one long segment is the truth at t_j (7 s from the biased
// truth through the biased record: the bias correction removes the biases).
TEST_P(ImuSegmentTest, PredictionIsTheTruth) {
  auto seg = Segment(testing::BiasedTruth(truth_, 0), NoHistory(), truth_.states[1400].t);
  ASSERT_TRUE(seg.ok()) << seg.status().message();
  EXPECT_EQ(seg->steps, 1400);
  const StateDiff d = Diff(seg->xhat_j, truth_.states[1400]);
  EXPECT_LT(d.pos_m, 1e-4);
  EXPECT_LT(d.vel_mps, 1e-5);
  EXPECT_LT(d.att_rad, 1e-9);
  // The rate at t_j is the bias-corrected ideal rate of the last sample.
  EXPECT_LT((seg->rate_j - truth_.ideal_imu[1399].gyro_rate()).norm(), 1e-12);
}

TEST_P(ImuSegmentTest, TooShortDataIsAnError) {
  const double t_end = truth_.states.back().t;
  auto seg = Segment(testing::BiasedTruth(truth_, 0), NoHistory(), t_end + 0.5);
  ASSERT_FALSE(seg.ok());
  EXPECT_NE(seg.status().message().find("the IMU data end at"), std::string::npos)
      << seg.status().message();
}

// Q: symmetric positive definite, S^T S = Q^-1; the position variance grows
// with the segment length faster than linearly (integrated velocity noise).
TEST_P(ImuSegmentTest, CovarianceAndSquareRootInformation) {
  const NavState<double> x = testing::BiasedTruth(truth_, 200);
  auto s1 = Segment(x, NoHistory(), x.t + 1.0);
  auto s2 = Segment(x, NoHistory(), x.t + 2.0);
  ASSERT_TRUE(s1.ok() && s2.ok());
  for (const ImuSegment* s : {&*s1, &*s2}) {
    EXPECT_EQ(s->Q, s->Q.transpose());
    Eigen::SelfAdjointEigenSolver<NavMatrix> eig(s->Q);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    // S Q S^T = I (the floor added before the factorisation is 1e-12 of the
    // largest variance).
    const NavMatrix I = s->sqrt_info * s->Q * s->sqrt_info.transpose();
    EXPECT_LT((I - NavMatrix::Identity()).cwiseAbs().maxCoeff(), 1e-6);
  }
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(s2->Q(kPos + k, kPos + k), 4.0 * s1->Q(kPos + k, kPos + k)) << k;
    EXPECT_GT(s2->Q(kVel + k, kVel + k), 1.5 * s1->Q(kVel + k, kVel + k)) << k;
    // Attitude: white gyro noise integrates to N_g^2 t (plus nothing else to
    // first order): 2 s / 1 s = 2 within 1 %.
    EXPECT_NEAR(s2->Q(kAtt + k, kAtt + k) / s1->Q(kAtt + k, kAtt + k), 2.0, 0.02) << k;
    EXPECT_NEAR(s1->Q(kAtt + k, kAtt + k), TestPsd()[k] * 1.0, 0.01 * TestPsd()[k]) << k;
  }
}

// ImuFactor residual through AutoDiffCostFunction (as the smoother uses it).
Eigen::Matrix<double, 9, 1> Residual(const ImuSegment& seg, const NavState<double>& x_i,
                                     const NavState<double>& x_j) {
  NodeBlocks i, j;
  SetNodeBlocks(x_i, &i);
  SetNodeBlocks(x_j, &j);
  const double zero[3] = {0, 0, 0};
  ceres::AutoDiffCostFunction<ImuFactor, 9, 3, 3, 4, 3, 3, 3, 3, 3, 3, 4> f(new ImuFactor(&seg));
  const double* params[] = {i.lla, i.v, i.q, i.bg, i.ba, zero, zero, j.lla, j.v, j.q};
  Eigen::Matrix<double, 9, 1> r;
  EXPECT_TRUE(f.Evaluate(params, r.data(), nullptr));
  return r;
}

TEST_P(ImuSegmentTest, ResidualIsZeroAtTheLinearizationPoint) {
  const NavState<double> x = testing::BiasedTruth(truth_, 200);
  auto seg = Segment(x, NoHistory(), x.t + 1.5025);
  ASSERT_TRUE(seg.ok());
  const Eigen::Matrix<double, 9, 1> r = Residual(*seg, seg->xbar_i, seg->xhat_j);
  for (int k = 0; k < 9; ++k) EXPECT_EQ(r[k], 0.0) << k;
  // At x_i = xbar_i the residual is the whitened exact error of x_j.
  std::mt19937 gen{7};
  const ErrorState e = testing::RandomError(testing::NodeErrorSigma(), &gen);
  const NavState<double> x_j = Plus(seg->xhat_j, e);
  const Eigen::Matrix<double, 9, 1> expected = seg->sqrt_info * Minus(x_j, seg->xhat_j).head<9>();
  EXPECT_LT((Residual(*seg, seg->xbar_i, x_j) - expected).norm(), 1e-9 * expected.norm());
}

// Phi = d Minus(f(Plus(xbar_i, e)), xhat_j) / de, f the re-propagation,
// against central differences over a 1.5 s segment through the 30 deg turn
// (10 deg/s, 3.5 m/s^2 lateral). Steps: NodeErrorSigma / 10, where f's
// second-order terms are far below the model error measured here. Each
// covariance interval is linearized at its start state (LinearizeErrorState
// at `start`, imu_factor.cc), so f_n = C_nb f_b and -C_nb dba lag the
// rotation by half an interval: the largest column error |Phi_c - J_c| /
// |J_c| (navigation rows) is first order in the interval. Measured: 5.8e-4
// at 0.005 s (every sample), 2.3e-3 at 0.02 s, 1.19e-2 at 0.1 s (the
// smoother's default; column 11, the z gyro bias, and column 8, heading).
// Asserted: 2e-3, 6e-3 and 3e-2, and the error falling with the interval.
TEST_P(ImuSegmentTest, PhiMatchesFiniteDifferencesOfThePropagation) {
  const NavState<double> x = testing::BiasedTruth(truth_, 200);
  const double t_j = x.t + 1.5025;
  const ErrorState h = 0.1 * testing::NodeErrorSigma();
  ErrorStateMatrix J = ErrorStateMatrix::Zero();
  auto reference = Segment(x, NoHistory(), t_j);
  ASSERT_TRUE(reference.ok());
  for (int c = 0; c < kErrorStateDim; ++c) {
    ErrorState e = ErrorState::Zero();
    e[c] = h[c];
    auto sp = Segment(Plus(x, e), NoHistory(), t_j);
    auto sm = Segment(Plus(x, ErrorState(-e)), NoHistory(), t_j);
    ASSERT_TRUE(sp.ok() && sm.ok());
    J.col(c) =
        (Minus(sp->xhat_j, reference->xhat_j) - Minus(sm->xhat_j, reference->xhat_j)) /
        (2.0 * h[c]);
  }
  double previous = 0.0;
  for (const auto& [interval, limit] : {std::pair{0.005, 2e-3}, {0.02, 6e-3}, {0.1, 3e-2}}) {
    SCOPED_TRACE(::testing::Message() << "interval " << interval);
    auto seg = Segment(x, NoHistory(), t_j, interval);
    ASSERT_TRUE(seg.ok());
    double worst = 0.0;
    for (int c = 0; c < kErrorStateDim; ++c) {
      const double err = (seg->Phi.col(c).head<9>() - J.col(c).head<9>()).norm();
      const double rel = err / J.col(c).head<9>().norm();
      worst = std::max(worst, rel);
      EXPECT_LT(rel, limit) << "column " << c << "\nPhi " << seg->Phi.col(c).transpose()
                            << "\nFD  " << J.col(c).transpose();
    }
    EXPECT_GT(worst, previous);
    previous = worst;
    // The biases are held: their rows are the identity.
    EXPECT_EQ(seg->Phi.bottomRows<6>(), (ErrorStateMatrix::Identity().bottomRows<6>()));
  }
}

// The residual's first-order change is Phi's: with x_j the exact
// re-propagation of x_i = Plus(xbar_i, e) (e ~ NodeErrorSigma) the
// residual is the Phi model error (1.2 % per column at the 0.1 s interval,
// above) plus second-order terms: below 2 % of the whitened change itself,
// and falling by more than half when e is divided by 10.
TEST_P(ImuSegmentTest, ResidualChangeFollowsPhi) {
  const NavState<double> x = testing::BiasedTruth(truth_, 200);
  const double t_j = x.t + 1.5025;
  auto seg = Segment(x, NoHistory(), t_j);
  ASSERT_TRUE(seg.ok());
  std::mt19937 gen{11};
  const ErrorState e = testing::RandomError(testing::NodeErrorSigma(), &gen);
  double previous = 0.0;
  for (double s : {1.0, 0.1}) {
    SCOPED_TRACE(s);
    const NavState<double> x_i = Plus(x, ErrorState(s * e));
    auto exact = Segment(x_i, NoHistory(), t_j);
    ASSERT_TRUE(exact.ok());
    const NavState<double> x_j = exact->xhat_j;
    const double change = (seg->sqrt_info * Minus(x_j, seg->xhat_j).head<9>()).norm();
    const double r = Residual(*seg, x_i, x_j).norm();
    EXPECT_LT(r, 0.02 * change);
    if (previous > 0.0) {
      EXPECT_LT(r, 0.5 * previous);
    }
    previous = r;
  }
}

}  // namespace
}  // namespace bridgenav::factors
