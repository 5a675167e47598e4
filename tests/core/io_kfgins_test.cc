// Tests of the KF-GINS / OB_GINS readers and writers (frames FRD/NED).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/conventions.h"
#include "core/io/readers.h"
#include "core/rotation.h"
#include "core/time.h"
#include "core/units.h"
#include "tests/core/io_test_util.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav::io {
namespace {

using ::bridgenav::testing::TempDir;
using ::testing::HasSubstr;
using testing::WriteText;

TEST(IoKfGinsTest, ImuFrdIsConvertedToRfu) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  // Forward-right-down: +x forward, +z down. A level static IMU measures
  // specific force -g along down -> dvel_z < 0 in FRD, > 0 (up) in RFU.
  const std::string path = WriteText(dir, "imu.txt",
                                     "% sow dtheta dvel\n"
                                     "356400.005 1e-5 2e-5 3e-5 0.001 0.002 -0.049\n"
                                     "356400.010 1e-5 2e-5 3e-5 0.001 0.002 -0.049\n"
                                     "356400.015,1e-5,2e-5,3e-5,0.001,0.002,-0.049\n");
  const auto out = ReadKfGinsImu(path, 2374);
  ASSERT_TRUE(out.ok()) << out.status().message();
  ASSERT_EQ(out->samples.size(), 3u);
  const ImuSample& s = out->samples[1];
  EXPECT_DOUBLE_EQ(s.t, GpsSecondsFromWeek(2374, 356400.010));
  // RFU = (right, forward, up) = (FRD y, FRD x, -FRD z).
  EXPECT_DOUBLE_EQ(s.dtheta.x(), 2e-5);
  EXPECT_DOUBLE_EQ(s.dtheta.y(), 1e-5);
  EXPECT_DOUBLE_EQ(s.dtheta.z(), -3e-5);
  EXPECT_DOUBLE_EQ(s.dvel.x(), 0.002);
  EXPECT_DOUBLE_EQ(s.dvel.y(), 0.001);
  EXPECT_DOUBLE_EQ(s.dvel.z(), 0.049);
  // dt from time differences; sow printed with 3 decimals -> ~1e-10 s round-off at 1.4e9
  // s.
  EXPECT_NEAR(s.dt, 0.005, 1e-6);
  EXPECT_NEAR(out->samples[0].dt, 0.005, 1e-6);
}

TEST(IoKfGinsTest, ImuWriteReadRoundTrip) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  std::vector<ImuSample> in;
  const double t0 = GpsSecondsFromWeek(2374, 200000.0);
  for (int k = 1; k <= 20; ++k) {
    ImuSample s;
    s.t = t0 + 0.01 * k;
    s.dt = 0.01;
    s.dtheta = Eigen::Vector3d(1e-4, -2e-4, 3e-4 * k);
    s.dvel = Eigen::Vector3d(0.01, 0.02, 0.098 + 1e-5 * k);
    in.push_back(s);
  }
  ASSERT_TRUE(WriteKfGinsImu(dir + "/imu.txt", in).ok());
  const auto out = ReadKfGinsImu(dir + "/imu.txt", 2374);
  ASSERT_TRUE(out.ok()) << out.status().message();
  ASSERT_EQ(out->samples.size(), in.size());
  for (size_t k = 0; k < in.size(); ++k) {
    // sow written to 1 us: within 0.5 us plus one ulp (2.4e-7 s) of the time.
    EXPECT_NEAR(out->samples[k].t, in[k].t, 7.5e-7);
    EXPECT_EQ(out->samples[k].dtheta, in[k].dtheta);  // permutation and sign only: exact
    EXPECT_EQ(out->samples[k].dvel, in[k].dvel);
  }
}

TEST(IoKfGinsTest, GnssRoundTripAndStdPermutation) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  const std::string path = WriteText(dir, "gnss.txt",
                                     "356400.0 30.4447 114.4718 20.5 0.5 0.6 1.2\n"
                                     "356401.0 30.4448 114.4719 20.6 0.5 0.6 1.2\n");
  const auto out = ReadKfGinsGnss(path, 2374);
  ASSERT_TRUE(out.ok()) << out.status().message();
  ASSERT_EQ(out->samples.size(), 2u);
  const GnssSample& s = out->samples[0];
  EXPECT_DOUBLE_EQ(s.lla[0], DegToRad(30.4447));
  EXPECT_DOUBLE_EQ(s.pos_std.x(), 0.6);  // East = the file's 2nd std (longitude)
  EXPECT_DOUBLE_EQ(s.pos_std.y(), 0.5);  // North = latitude std
  EXPECT_DOUBLE_EQ(s.pos_std.z(), 1.2);
  EXPECT_FALSE(s.has_velocity);

  std::vector<GnssSample> in = out->samples;
  for (auto& g : in) {
    g.has_velocity = true;
    g.v_n = Eigen::Vector3d(3.0, 4.0, -0.5);  // E N U
    g.vel_std = Eigen::Vector3d(0.1, 0.2, 0.3);
  }
  ASSERT_TRUE(WriteKfGinsGnss(dir + "/gnss_v.txt", in).ok());
  const std::string text = testing::ReadText(dir + "/gnss_v.txt");
  // KF-GINS's 13-column order (src/fileio/gnssfileloader.h reads the position
  // std from columns 7-9): sow lat lon h, vn ve vd (NED: 4 3 0.5), std_n
  // std_e std_d (0.5 0.6 1.2), std_vn std_ve std_vd (0.2 0.1 0.3).
  EXPECT_THAT(text, HasSubstr(" 20.6 4 3 0.5 0.5 0.6 1.2 0.2 0.1 0.3\n"));
  const auto back = ReadKfGinsGnss(dir + "/gnss_v.txt", 2374);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_TRUE(back->samples[1].has_velocity);
  EXPECT_EQ(back->samples[1].v_n, in[1].v_n);
  EXPECT_EQ(back->samples[1].vel_std, in[1].vel_std);
  EXPECT_EQ(back->samples[1].pos_std, in[1].pos_std);
  EXPECT_NEAR(back->samples[1].t, in[1].t, 7.5e-7);  // sow to 1 us
}

// The 7-column layout on request (KF-GINS's default loader width) drops the
// velocity; 13 columns without velocities is an error naming the sample.
TEST(IoKfGinsTest, GnssSevenColumnsOnRequestAndThirteenNeedsVelocity) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  std::vector<GnssSample> in(2);
  for (int k = 0; k < 2; ++k) {
    in[k].t = 1.4e9 + k;
    in[k].lla = Eigen::Vector3d(DegToRad(30.0), DegToRad(114.0), 20.0);
    in[k].pos_std = Eigen::Vector3d(0.6, 0.5, 1.2);
    in[k].has_velocity = true;
    in[k].v_n = Eigen::Vector3d(3.0, 4.0, -0.5);
    in[k].vel_std = Eigen::Vector3d(0.1, 0.2, 0.3);
  }
  ASSERT_TRUE(WriteKfGinsGnss(dir + "/g7.txt", in, 7).ok());
  EXPECT_THAT(testing::ReadText(dir + "/g7.txt"), HasSubstr(" 20 0.5 0.6 1.2\n"));
  const auto back = ReadKfGinsGnss(dir + "/g7.txt", 2315);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_FALSE(back->samples[0].has_velocity);
  EXPECT_EQ(back->samples[0].pos_std, in[0].pos_std);
  in[1].has_velocity = false;
  const Status s = WriteKfGinsGnss(dir + "/g13.txt", in, 13);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("sample 1"));
  EXPECT_FALSE(WriteKfGinsGnss(dir + "/g9.txt", in, 9).ok());
}

TEST(IoKfGinsTest, GnssWriterRefusesUnknownStdAndLeavesNoFile) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  std::vector<GnssSample> in(1);
  in[0].t = 1e9;
  ASSERT_FALSE(WriteKfGinsGnss(dir + "/g.txt", in).ok());
  EXPECT_EQ(testing::CountFiles(dir), 0);
}

TEST(IoKfGinsTest, TruthAttitudeConvention) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  // Roll 10, pitch 5, yaw 90 (nose east) in KF-GINS' NED/FRD aerospace angles.
  const std::string path =
      WriteText(dir, "truth.nav",
                "2374 356400.0 30.0 114.0 20.0 1.0 2.0 -0.5 10 5 90\n"
                "2374 356400.5 30.0 114.0 20.0 1.0 2.0 -0.5 10 5 -170\n");
  const auto out = ReadKfGinsTruth(path);
  ASSERT_TRUE(out.ok()) << out.status().message();
  ASSERT_EQ(out->size(), 2u);
  const NavState<double>& s = (*out)[0].state;
  EXPECT_DOUBLE_EQ(s.t, GpsSecondsFromWeek(2374, 356400.0));
  EXPECT_DOUBLE_EQ(s.v_n.x(), 2.0);  // east
  EXPECT_DOUBLE_EQ(s.v_n.y(), 1.0);  // north
  EXPECT_DOUBLE_EQ(s.v_n.z(), 0.5);  // up
  // Same physical attitude: roll/pitch/heading numbers are identical in the
  // project's ENU/RFU convention (conventions.h). Round-off only.
  const Eigen::Vector3d att = QnbToAttitude(s.q_nb) * kRadToDeg;
  EXPECT_NEAR(att[0], 10.0, 1e-12);
  EXPECT_NEAR(att[1], 5.0, 1e-12);
  EXPECT_NEAR(att[2], 90.0, 1e-12);
  // Physically: the body forward axis (RFU y) points east and up by 5 deg.
  const Eigen::Vector3d fwd_n = s.q_nb * Eigen::Vector3d::UnitY();
  EXPECT_NEAR(fwd_n.x(), std::cos(DegToRad(5.0)), 1e-12);
  EXPECT_NEAR(fwd_n.z(), std::sin(DegToRad(5.0)), 1e-12);
  EXPECT_NEAR(QnbToAttitude((*out)[1].state.q_nb)[2] * kRadToDeg, 190.0, 1e-12);

  ASSERT_TRUE(WriteKfGinsTruth(dir + "/back.nav", *out).ok());
  const auto back = ReadKfGinsTruth(dir + "/back.nav");
  ASSERT_TRUE(back.ok()) << back.status().message();
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_LT((*back)[k].state.q_nb.angularDistance((*out)[k].state.q_nb), 1e-12);
    EXPECT_EQ((*back)[k].state.v_n, (*out)[k].state.v_n);
    EXPECT_NEAR((*back)[k].state.t, (*out)[k].state.t, 7.5e-7);  // sow to 1 us
  }
  // KF-GINS prints yaw in (-180, 180].
  EXPECT_THAT(testing::ReadText(dir + "/back.nav"), HasSubstr(" -170"));
}

TEST(IoKfGinsTest, MalformedInputs) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  const std::string imu = WriteText(dir, "imu.txt", "1 0 0 0 0 0 0\n2 0 0 0 0 0\n");
  auto r1 = ReadKfGinsImu(imu, 0);
  ASSERT_FALSE(r1.ok());
  EXPECT_THAT(r1.status().message(), HasSubstr(imu + ":2: KF-GINS IMU"));
  EXPECT_THAT(r1.status().message(), HasSubstr("expected 7 columns, found 6"));
  const std::string gnss = WriteText(dir, "g.txt", "1 30 114 20 0.5 -0.6 1\n");
  EXPECT_THAT(ReadKfGinsGnss(gnss, 0).status().message(),
              HasSubstr(gnss + ":1: field 'std_e_m': must be > 0"));
  const std::string truth = WriteText(
      dir, "t.nav", "2374 10 30 114 20 0 0 0 0 0 0\n2374 9 30 114 20 0 0 0 0 0 0\n");
  EXPECT_THAT(ReadKfGinsTruth(truth).status().message(),
              HasSubstr(truth + ":2: field 'sow_s': time"));
  const std::string nan_imu = WriteText(dir, "n.txt", "1 0 0 0 0 0 0\n2 0 0 inf 0 0 0\n");
  EXPECT_THAT(ReadKfGinsImu(nan_imu, 0).status().message(),
              HasSubstr(nan_imu + ":2: field 'dtheta_z_rad': value is not finite"));
}

}  // namespace
}  // namespace bridgenav::io
