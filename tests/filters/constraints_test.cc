// The land-vehicle pseudo-measurements (filters/constraints.h): Jacobians
// against central differences through Plus (the error-state convention),
// the list parser, and the stationary detector on white noise and motion.
#include <cmath>
#include <deque>
#include <random>

#include <gtest/gtest.h>

#include "core/earth.h"
#include "core/rotation.h"
#include "filters/constraints.h"
#include "sim/random.h"
#include "tests/test_util/draw.h"

namespace bridgenav::filters {
namespace {

NavState<double> TestState() {
  NavState<double> x;
  x.lla = Eigen::Vector3d(0.79, -1.28, 35.0);
  x.v_n = Eigen::Vector3d(12.0, -7.5, 0.4);
  x.q_nb = QuaternionExp<double>(Eigen::Vector3d(0.05, -0.08, 2.1));
  x.bg = Eigen::Vector3d(1e-3, -2e-3, 5e-4);
  x.ba = Eigen::Vector3d(0.02, -0.01, 0.03);
  return x;
}

// H against (h(Plus(x, +d e_k)) - h(Plus(x, -d e_k))) / 2d, per column; the
// measurement is rebuilt from the perturbed state by `make`.
template <typename Make>
void ExpectJacobianMatches(const NavState<double>& x, const Make& make) {
  const PseudoMeasurement m = make(x);
  const double steps[5] = {1e-3, 1e-4, 1e-6, 1e-7, 1e-8};  // dr dv psi dbg dba
  for (int k = 0; k < kErrorStateDim; ++k) {
    const double d = steps[k / 3];
    ErrorState e = ErrorState::Zero();
    e(k) = d;
    const PseudoMeasurement plus = make(Plus(x, e));
    e(k) = -d;
    const PseudoMeasurement minus = make(Plus(x, e));
    for (int i = 0; i < m.dim; ++i) {
      const double fd = (plus.z(i) - minus.z(i)) / (2.0 * d);
      // Central differences: truncation O(d^2) of entries O(10); the
      // round-off of z (|z| ~ 10) over 2d is ~1e-15 * 10 / d.
      const double tol = 1e-6 * (1.0 + std::abs(fd)) + 1e-14 * 20.0 / d;
      EXPECT_NEAR(m.H(i, k), fd, tol) << "row " << i << " column " << k;
    }
  }
}

TEST(ConstraintsTest, NhcJacobianWithLeverArm) {
  const Eigen::Vector3d w_raw(0.02, -0.05, 0.3);  // a turn
  const Eigen::Vector3d lever(0.1, -1.4, -0.3);
  ExpectJacobianMatches(TestState(), [&](const NavState<double>& s) {
    return NhcMeasurement(s, w_raw - s.bg, lever, 0.1);
  });
}

// A vehicle frame with a base mounting and a non-zero residual estimate.
VehicleFrame TestFrame() {
  VehicleFrame f;
  f.C_vb = AttitudeToCnb(0.01, 0.035, 0.052);
  f.estimate.mount_pitch = -0.012;
  f.estimate.mount_yaw = 0.021;
  f.estimate.odo_scale = 0.013;
  return f;
}

// H_vehicle against central differences of the residual mounting angles and
// the odometer scale factor (errors = estimate - truth: perturbing the
// estimate by +d moves z by +H d).
template <typename Make>
void ExpectVehicleJacobianMatches(const VehicleFrame& frame, const Make& make) {
  const PseudoMeasurement m = make(frame);
  ASSERT_EQ(m.H_vehicle.rows(), m.dim);
  const double d = 1e-6;
  for (int k = 0; k < 3; ++k) {
    VehicleFrame plus = frame, minus = frame;
    double* p[3] = {&plus.estimate.mount_pitch, &plus.estimate.mount_yaw,
                    &plus.estimate.odo_scale};
    double* q[3] = {&minus.estimate.mount_pitch, &minus.estimate.mount_yaw,
                    &minus.estimate.odo_scale};
    *p[k] += d;
    *q[k] -= d;
    const PseudoMeasurement a = make(plus), b = make(minus);
    for (int i = 0; i < m.dim; ++i) {
      const double fd = (a.z(i) - b.z(i)) / (2.0 * d);
      EXPECT_NEAR(m.H_vehicle(i, k), fd, 1e-6 * (1.0 + std::abs(fd)) + 1e-7)
          << "row " << i << " vehicle column " << k;
    }
  }
}

TEST(ConstraintsTest, NhcJacobianInAMisalignedVehicleFrame) {
  const Eigen::Vector3d w_raw(0.02, -0.05, 0.3);
  const Eigen::Vector3d lever(0.1, -1.4, -0.3);
  const VehicleFrame frame = TestFrame();
  ExpectJacobianMatches(TestState(), [&](const NavState<double>& s) {
    return NhcMeasurement(s, w_raw - s.bg, lever, 0.1, frame);
  });
  const NavState<double> x = TestState();
  ExpectVehicleJacobianMatches(frame, [&](const VehicleFrame& f) {
    return NhcMeasurement(x, w_raw - x.bg, lever, 0.1, f);
  });
  // The NHC does not see the odometer scale factor.
  EXPECT_EQ(NhcMeasurement(x, w_raw - x.bg, lever, 0.1, frame).H_vehicle.col(2).norm(), 0.0);
}

TEST(ConstraintsTest, OdometerJacobians) {
  const Eigen::Vector3d w_raw(0.02, -0.05, 0.3);
  const Eigen::Vector3d lever(-0.4, -1.2, -0.5);
  const Eigen::Vector3d f_raw(0.8, 1.6, 9.7);  // bias-corrected: f_raw - ba
  const VehicleFrame frame = TestFrame();
  ExpectJacobianMatches(TestState(), [&](const NavState<double>& s) {
    return OdometerMeasurement(s, w_raw - s.bg, f_raw - s.ba, 13.0, 0.1, lever, 0.05, frame);
  });
  const NavState<double> x = TestState();
  ExpectVehicleJacobianMatches(frame, [&](const VehicleFrame& f) {
    return OdometerMeasurement(x, w_raw - x.bg, f_raw - x.ba, 13.0, 0.1, lever, 0.05, f);
  });
}

// A vehicle driving along its forward axis with a known scale factor: the
// odometer innovation is zero when the reading is (1 + k) times the mean
// speed over the interval, and the interval correction is half the
// acceleration times T.
TEST(ConstraintsTest, OdometerPredictsTheScaledIntervalMean) {
  NavState<double> x = TestState();
  const double speed = 17.0, accel = 1.5, T = 0.1;
  x.v_n = x.q_nb * Eigen::Vector3d(0.0, speed, 0.0);
  const Eigen::Vector3d g_n(0.0, 0.0, -NormalGravity<double>(x.lla.x(), x.lla.z()));
  // Specific force of a body accelerating forward: f = a - g.
  const Eigen::Vector3d f_b = Eigen::Vector3d(0.0, accel, 0.0) - x.q_nb.conjugate() * g_n;
  VehicleFrame frame;
  frame.estimate.odo_scale = 0.02;
  const double mean = speed - 0.5 * accel * T;
  const PseudoMeasurement m = OdometerMeasurement(x, Eigen::Vector3d::Zero(), f_b, 1.02 * mean, T,
                                                  Eigen::Vector3d::Zero(), 0.05, frame);
  ASSERT_EQ(m.dim, 1);
  EXPECT_NEAR(m.z(0), 0.0, 1e-9);
  EXPECT_NEAR(m.H_vehicle(0, 2), mean, 1e-9);
  EXPECT_DOUBLE_EQ(m.R(0, 0), 0.05 * 0.05);
}

// The mounting estimate from samples of the body-frame velocity of a
// vehicle whose body is pitched 2 deg and turned 3 deg (AttitudeToCnb
// convention): exact without noise.
TEST(ConstraintsTest, MountingEstimatorInvertsTheConvention) {
  const Eigen::Matrix3d C_vb = AttitudeToCnb(0.0, 2.0 * M_PI / 180.0, 3.0 * M_PI / 180.0);
  MountingEstimator m;
  for (double s : {5.0, 12.0, 30.0}) m.Add(C_vb.transpose() * Eigen::Vector3d(0.0, s, 0.0));
  EXPECT_NEAR(m.pitch(), 2.0 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(m.yaw(), 3.0 * M_PI / 180.0, 1e-12);
  EXPECT_LT((m.C_vb() - C_vb).norm(), 1e-12);
  EXPECT_NEAR(m.pitch_std(), 0.0, 1e-9);
}

TEST(ConstraintsTest, NhcIsZeroForAVehicleMovingAlongItsForwardAxis) {
  NavState<double> x = TestState();
  x.v_n = x.q_nb * Eigen::Vector3d(0.0, 17.0, 0.0);  // forward in RFU
  const PseudoMeasurement m = NhcMeasurement(x, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                             0.1);
  ASSERT_EQ(m.dim, 2);
  EXPECT_NEAR(m.z(0), 0.0, 1e-12);
  EXPECT_NEAR(m.z(1), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.R(0, 0), 0.01);
  // A 1 m/s side slip shows in the lateral row with the sign of body x.
  x.v_n += x.q_nb * Eigen::Vector3d(1.0, 0.0, 0.0);
  EXPECT_NEAR(NhcMeasurement(x, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.1).z(0), 1.0,
              1e-12);
}

TEST(ConstraintsTest, ZuptJacobian) {
  ExpectJacobianMatches(TestState(),
                        [](const NavState<double>& s) { return ZuptMeasurement(s, 0.02); });
}

TEST(ConstraintsTest, ZaruJacobianAndTheEarthRate) {
  const NavState<double> x = TestState();
  // The gyro of a vehicle at rest reads the Earth rate plus the bias.
  const Eigen::Vector3d w_raw =
      x.q_nb.conjugate() * EarthRateEnu<double>(x.lla.x()) + Eigen::Vector3d(3e-4, 0, 0);
  ExpectJacobianMatches(
      x, [&](const NavState<double>& s) { return ZaruMeasurement(s, w_raw - s.bg, 1e-4); });
  NavState<double> right_bias = x;
  right_bias.bg = Eigen::Vector3d(3e-4, 0, 0);
  const PseudoMeasurement m = ZaruMeasurement(right_bias, w_raw - right_bias.bg, 1e-4);
  EXPECT_LT(m.z.norm(), 1e-15);
}

TEST(ConstraintsTest, ParsesTheListAndNamesAnUnknownItem) {
  ConstraintOptions o;
  ASSERT_TRUE(ParseConstraintList("zaru,nhc", &o).ok());
  EXPECT_TRUE(o.nhc && o.zaru && !o.zupt);
  EXPECT_EQ(ConstraintListName(o), "nhc,zaru");
  ASSERT_TRUE(ParseConstraintList("none", &o).ok());
  EXPECT_FALSE(o.any());
  ASSERT_TRUE(ParseConstraintList("odo,nhc", &o).ok());
  EXPECT_TRUE(o.nhc && o.odo && !o.zupt && !o.zaru);
  EXPECT_EQ(ConstraintListName(o), "nhc,odo");
  const Status s = ParseConstraintList("nhc,wheel", &o);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("'wheel'"), std::string::npos) << s.message();
}

// At rest with the noise model's white noise, T averages about 6 (two
// chi-square(3) terms per sample) and stays below the 99% threshold; a
// 2 m/s^2 acceleration (|f| 0.2 m/s^2 above g: 7 sigma per sample) or a
// 2 deg/s turn put T far above it. A constant acceleration is seen only
// through |f| - g: 0.5 m/s^2 changes |f| by 0.013 m/s^2, half a sample
// sigma, and passes as rest (so the filter also checks its speed).
TEST(ConstraintsTest, DetectorSeparatesRestFromMotion) {
  ImuNoiseModel noise;
  for (int i = 0; i < 3; ++i) {
    noise.gyro[i].white_noise_density = 1e-3;   // rad/s/sqrt(Hz)
    noise.accel[i].white_noise_density = 2e-3;  // m/s^2/sqrt(Hz)
  }
  const double rate = 200.0;
  std::mt19937 gen(3);
  bridgenav::sim::Normal n01;
  const double sf = 2e-3 * std::sqrt(rate), sw = 1e-3 * std::sqrt(rate);
  auto run = [&](const Eigen::Vector3d& f, const Eigen::Vector3d& w, int windows) {
    StationaryDetector d(noise, rate, 0.5, 1.0);
    d.SetGravity(9.81);
    int still = 0, total = 0;
    for (int k = 0; k < windows * d.window_samples(); ++k) {
      const Eigen::Vector3d df = bridgenav::testing::Draw3(n01, gen);
      const Eigen::Vector3d dw = bridgenav::testing::Draw3(n01, gen);
      d.Push(f + sf * df, w + sw * dw);
      if (d.full() && (k + 1) % d.window_samples() == 0) {
        ++total;
        still += d.stationary() ? 1 : 0;
      }
    }
    return static_cast<double>(still) / total;
  };
  const Eigen::Vector3d g(0.0, 0.0, 9.81), zero = Eigen::Vector3d::Zero();
  // 200 independent windows: the 99% threshold lets ~1% through as motion.
  EXPECT_GE(run(g, zero, 200), 0.96);
  EXPECT_EQ(run(g + Eigen::Vector3d(0.0, 2.0, 0.0), zero, 50), 0.0);
  EXPECT_GE(run(g + Eigen::Vector3d(0.0, 0.5, 0.0), zero, 50), 0.5);
  EXPECT_EQ(run(g, Eigen::Vector3d(0.0, 0.0, 0.035), 50), 0.0);
}

// The running-sum statistic equals the direct sum over the window,
// T = (1/N) sum(|f_k - g u|^2 / sigma_f^2 + |w_k|^2 / sigma_w^2), at rest
// and in motion, after a drive's worth of pushes (the sums are re-made from
// the window every N pushes; without that the rounding would accumulate).
TEST(ConstraintsTest, DetectorStatisticEqualsTheDirectSum) {
  ImuNoiseModel noise;
  for (int i = 0; i < 3; ++i) {
    noise.gyro[i].white_noise_density = 1e-3;
    noise.accel[i].white_noise_density = 2e-3;
  }
  const double rate = 200.0, g = 9.81;
  StationaryDetector d(noise, rate, 0.5, 1.0);
  d.SetGravity(g);
  const int n = d.window_samples();
  const double sf = 2e-3 * std::sqrt(rate), sw = 1e-3 * std::sqrt(rate);
  std::mt19937 gen(11);
  bridgenav::sim::Normal n01;
  std::deque<Eigen::Vector3d> f_win, w_win;
  for (int k = 0; k < 200000; ++k) {
    // Rest, then stretches of motion (acceleration and turning) every 10 s.
    const bool moving = (k / 2000) % 2 == 1;
    const Eigen::Vector3d f = Eigen::Vector3d(0.0, moving ? 1.5 : 0.0, g) +
                              sf * bridgenav::testing::Draw3(n01, gen);
    const Eigen::Vector3d w = Eigen::Vector3d(0.0, 0.0, moving ? 0.2 : 0.0) +
                              sw * bridgenav::testing::Draw3(n01, gen);
    d.Push(f, w);
    f_win.push_back(f);
    w_win.push_back(w);
    if (static_cast<int>(f_win.size()) > n) {
      f_win.pop_front();
      w_win.pop_front();
    }
    if (k % 997 != 0 || static_cast<int>(f_win.size()) < n) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& x : f_win) mean += x / n;
    const Eigen::Vector3d g_u = g * mean.normalized();
    double t = 0.0;
    for (int i = 0; i < n; ++i) {
      t += (f_win[i] - g_u).squaredNorm() / (sf * sf) + w_win[i].squaredNorm() / (sw * sw);
    }
    t /= n;
    ASSERT_NEAR(d.statistic(), t, 1e-9 * t) << k;
  }
}

}  // namespace
}  // namespace bridgenav::filters
