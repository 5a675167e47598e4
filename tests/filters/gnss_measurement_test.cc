// GNSS measurement model: H against numerical differentiation of the
// innovation through the boxplus, with a lever arm, and R from the reported
// or fallback standard deviations; chi-square quantiles against tables.
#include "filters/gnss_measurement.h"

#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/io/readers.h"
#include "core/run_config.h"
#include "core/units.h"
#include "filters/chi_square.h"
#include "filters/navigation.h"
#include "tests/test_util/nmea_text.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav::filters {
namespace {

using ::bridgenav::testing::Nmea;

// A valid noise model for NavigationOptionsFromConfig (its values do not
// matter for R).
ImuNoiseModel SmallNoiseModel() {
  ImuNoiseModel m;
  m.rate_hz = 100.0;
  for (int i = 0; i < 3; ++i) {
    m.gyro[i].white_noise_density = 1e-4;
    m.accel[i].white_noise_density = 1e-3;
  }
  return m;
}

NavState<double> State() {
  NavState<double> x;
  x.lla = Eigen::Vector3d(DegToRad(45.5), DegToRad(-73.6), 40.0);
  x.v_n = Eigen::Vector3d(15.0, -8.0, 0.3);
  x.q_nb = AttitudeToQnb(DegToRad(2.0), DegToRad(-3.0), DegToRad(120.0));
  x.bg = Eigen::Vector3d(1e-3, -2e-3, 3e-3);
  return x;
}

// z(dx) = measured - predicted at the estimate Plus(truth, dx), with the
// measurement generated at the truth: H = dz/d(dx) at dx = 0. The gyro rate
// seen by the estimate is w_true + bg_true - bg_hat (bias-corrected).
TEST(GnssMeasurementTest, JacobianMatchesNumericalDifferentiation) {
  const NavState<double> truth = State();
  const Eigen::Vector3d lever(0.4, 1.3, 1.6);
  const Eigen::Vector3d w_true(0.02, -0.01, 0.3);  // turning
  GnssSample g;
  g.lla = AntennaPosition(truth, lever);
  g.v_n = AntennaVelocity(truth, w_true, lever);
  g.has_velocity = true;
  auto z_at = [&](const ErrorState& dx) {
    const NavState<double> est = Plus(truth, dx);
    const Eigen::Vector3d w_hat = w_true + truth.bg - est.bg;
    return BuildGnssMeasurement(est, w_hat, g, lever, GnssStdFallback(), true).z;
  };
  const GnssMeasurement m0 = BuildGnssMeasurement(truth, w_true, g, lever, GnssStdFallback(), true);
  EXPECT_LT(m0.z.norm(), 1e-9);  // zero innovation at the truth
  for (int j = 0; j < kErrorStateDim; ++j) {
    // Steps: 0.1 m for position; 1e-3 rad for attitude (the position rows pass
    // through latitude in radians: a 1e-5 rad step moves the antenna by 1e-5
    // m, only 5 digits above the latitude round-off); 1e-5 for the rest.
    const double h = j < kVel ? 0.1 : (j >= kAtt && j < kBg) ? 1e-3 : 1e-5;
    ErrorState e = ErrorState::Zero();
    e(j) = h;
    const MeasVector zp = z_at(e);
    e(j) = -h;
    const MeasVector zm = z_at(e);
    const MeasVector numeric = (zp - zm) / (2 * h);
    for (int i = 0; i < 6; ++i) {
      // Central differences: truncation |l| h^2 / 6 ~ 3e-7 for the 1e-3 rad
      // attitude steps; round-off ~1e-16 rad x 6.4e6 m / 0.1 m ~ 1e-8 for
      // position. The neglected terms of the model (the velocity's effect on
      // w_en through the lever arm, |l| / R ~ 3e-7) are below 1e-6 too.
      EXPECT_NEAR(m0.H(i, j), numeric(i), 1e-6) << "row " << i << " col " << j;
    }
  }
}

TEST(GnssMeasurementTest, ReportedStdWinsOverFallback) {
  const NavState<double> x = State();
  GnssSample g;
  g.lla = x.lla;
  g.pos_std = Eigen::Vector3d(0.8, kNaN, 2.0);
  GnssStdFallback fb;
  fb.position_std_m = 3.0;
  fb.vertical_std_ratio = 2.0;
  const GnssMeasurement m = BuildGnssMeasurement(x, Eigen::Vector3d::Zero(), g,
                                                 Eigen::Vector3d::Zero(), fb, true);
  EXPECT_EQ(m.dim, 3);  // no velocity in the sample
  EXPECT_DOUBLE_EQ(m.R(0, 0), 0.64);
  EXPECT_DOUBLE_EQ(m.R(1, 1), 9.0);  // NaN -> fallback
  EXPECT_DOUBLE_EQ(m.R(2, 2), 4.0);
}

// NMEA without GST, through the reader and the run configuration
// (gnss.position_std_source: hdop, uere_m: 4): R_EE = R_NN = (HDOP UERE)^2
// / 2, so that the horizontal error variance R_EE + R_NN = (HDOP UERE)^2;
// R_UU = (vertical_std_ratio x sqrt(R_EE))^2. A fix without HDOP gets the
// fixed fallback; a fix with GST keeps the receiver's deviations; with
// position_std_source: fixed, HDOP is ignored.
TEST(GnssMeasurementTest, HdopTimesUereWhenTheReceiverReportsNoStd) {
  const bridgenav::testing::TempDir tmp("bridgenav_hdop");
  const std::string path = tmp.File("hdop.nmea");
  std::ofstream(path) << Nmea("GNRMC,120000.00,A,4530.5414,N,07333.4507,W,0.0,,150624,,,A")
                      << Nmea("GNGGA,120000.00,4530.5414,N,07333.4507,W,1,09,0.8,30.0,M,-32.0,M,,")
                      << Nmea("GNGGA,120001.00,4530.5415,N,07333.4507,W,1,05,2.5,30.1,M,-32.0,M,,")
                      << Nmea("GNGGA,120002.00,4530.5416,N,07333.4507,W,1,07,,30.2,M,-32.0,M,,")
                      << Nmea("GNGGA,120003.00,4530.5417,N,07333.4507,W,1,08,1.1,30.3,M,-32.0,M,,")
                      << Nmea("GNGST,120003.00,1.2,0.9,0.7,45.0,0.6,0.5,1.4");
  const auto gnss = io::ReadNmea(path);
  ASSERT_TRUE(gnss.ok()) << gnss.status().message();
  ASSERT_EQ(gnss->samples.size(), 4u);
  EXPECT_DOUBLE_EQ(gnss->samples[0].hdop, 0.8);
  EXPECT_DOUBLE_EQ(gnss->samples[1].hdop, 2.5);
  EXPECT_TRUE(std::isnan(gnss->samples[2].hdop));

  RunConfig c;
  c.filter.solution = Solution::kEkf;
  c.gnss.position_std_source = GnssStdSource::kHdop;
  c.gnss.uere_m = 4.0;
  c.gnss.position_std_m = 6.0;
  c.gnss.vertical_std_ratio = 1.5;
  const auto o = NavigationOptionsFromConfig(c, SmallNoiseModel());
  ASSERT_TRUE(o.ok()) << o.status().message();
  const NavState<double> x = State();
  auto R = [&](const GnssSample& g, const GnssStdFallback& fb) {
    NavState<double> at = x;
    at.lla = g.lla;
    return BuildGnssMeasurement(at, Eigen::Vector3d::Zero(), g, Eigen::Vector3d::Zero(), fb, true)
        .R;
  };
  const GnssStdFallback& fb = o->filter.gnss_std;
  for (int k = 0; k < 2; ++k) {
    const double hdop = k == 0 ? 0.8 : 2.5;
    const MeasMatrix r = R(gnss->samples[k], fb);
    EXPECT_DOUBLE_EQ(r(0, 0), hdop * hdop * 16.0 / 2.0) << k;
    EXPECT_DOUBLE_EQ(r(1, 1), hdop * hdop * 16.0 / 2.0) << k;
    EXPECT_DOUBLE_EQ(r(0, 0) + r(1, 1), std::pow(hdop * 4.0, 2)) << k;
    EXPECT_DOUBLE_EQ(r(2, 2), 1.5 * 1.5 * hdop * hdop * 16.0 / 2.0) << k;
  }
  const MeasMatrix no_hdop = R(gnss->samples[2], fb);  // empty HDOP field
  EXPECT_DOUBLE_EQ(no_hdop(0, 0), 36.0);
  EXPECT_DOUBLE_EQ(no_hdop(1, 1), 36.0);
  EXPECT_DOUBLE_EQ(no_hdop(2, 2), 81.0);
  const MeasMatrix gst = R(gnss->samples[3], fb);  // GST: sd lat 0.6, lon 0.5, alt 1.4
  EXPECT_DOUBLE_EQ(gst(0, 0), 0.25);
  EXPECT_DOUBLE_EQ(gst(1, 1), 0.36);
  EXPECT_DOUBLE_EQ(gst(2, 2), 1.96);

  c.gnss.position_std_source = GnssStdSource::kFixed;
  const auto fixed = NavigationOptionsFromConfig(c, SmallNoiseModel());
  ASSERT_TRUE(fixed.ok()) << fixed.status().message();
  EXPECT_DOUBLE_EQ(R(gnss->samples[1], fixed->filter.gnss_std)(0, 0), 36.0);
}

// Quantiles from standard tables (e.g. NIST/SEMATECH e-Handbook, table of
// the chi-square distribution, upper tail 0.001 and 0.05).
TEST(ChiSquareTest, QuantilesMatchTables) {
  EXPECT_NEAR(ChiSquareQuantile(1, 0.999), 10.828, 1e-3);
  EXPECT_NEAR(ChiSquareQuantile(3, 0.999), 16.266, 1e-3);
  EXPECT_NEAR(ChiSquareQuantile(6, 0.999), 22.458, 1e-3);
  EXPECT_NEAR(ChiSquareQuantile(3, 0.95), 7.815, 1e-3);
  EXPECT_NEAR(ChiSquareQuantile(6, 0.95), 12.592, 1e-3);
  EXPECT_NEAR(ChiSquareCdf(2, 2.0), 1.0 - std::exp(-1.0), 1e-14);  // closed form for 2 dof
}

}  // namespace
}  // namespace bridgenav::filters
