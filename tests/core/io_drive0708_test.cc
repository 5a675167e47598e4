// The real drive_0708 files (rtklibexplorer/GNSS_IMU) through the drive_0708
// and RTKLIB readers. Skipped when ../shared/data/drive_0708 is absent.
// Expected numbers from /work/shared/data/drive_0708/README.md.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <string>

#include "core/io/readers.h"
#include "core/time.h"
#include "core/units.h"
#include "tests/core/io_test_util.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav::io {
namespace {

const std::string kDir = std::string(BRIDGENAV_SHARED_DATA_DIR) + "/drive_0708";

bool HaveData() {
  return std::filesystem::exists(kDir + "/imu_1934.csv") &&
         std::filesystem::exists(kDir + "/imu_1934.csv.tag") &&
         std::filesystem::exists(kDir + "/gnss_1934_sf.pos");
}

class Drive0708Test : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!HaveData()) return;
    auto imu = ReadDrive0708Imu(kDir + "/imu_1934.csv", kDir + "/imu_1934.csv.tag",
                                DefaultDrive0708Options());
    ASSERT_TRUE(imu.ok()) << imu.status().message();
    imu_ = new ImuData(std::move(imu).value());
  }
  static void TearDownTestSuite() {
    delete imu_;
    imu_ = nullptr;
  }
  void SetUp() override {
    if (!HaveData()) GTEST_SKIP() << "drive_0708 data not found in " << kDir;
  }
  static ImuData* imu_;
};
ImuData* Drive0708Test::imu_ = nullptr;

TEST_F(Drive0708Test, RowCountAndSequenceStats) {
  const ImuSequenceStats& st = imu_->stats;
  // README: 54,860 rows; rows repeating the values with an advancing counter are kept.
  EXPECT_EQ(st.rows_read, 54860);
  EXPECT_EQ(st.kept, 54860);
  EXPECT_EQ(imu_->samples.size(), 54860u);
  EXPECT_EQ(st.partial_lines_skipped, 0);
  EXPECT_EQ(st.duplicates_dropped, 0);
  EXPECT_EQ(st.out_of_order_dropped, 0);
  EXPECT_EQ(st.repeated_values, 1138);  // README: 1,138 repeated rows
  // ~100 Hz: the ms counter steps by 10 ms (x 1.000257 mapping scale).
  EXPECT_NEAR(st.nominal_dt, 0.01, 5e-5);
  RecordProperty("gaps", std::to_string(st.gaps));
  RecordProperty("nominal_dt_s", std::to_string(st.nominal_dt));
}

TEST_F(Drive0708Test, TimeSpanAndStart) {
  const double start = GpsSecondsFromCalendar({2025, 7, 8, 19, 34, 21.854});
  // The counter is mapped onto [start, start + 548.731 s] and shifted by the
  // logging delay -0.125 s. The tag stores the start to 1e-15 s; double GPS
  // seconds at 1.4e9 resolve 2.4e-7 s.
  EXPECT_NEAR(imu_->samples.front().t, start - 0.125, 1e-6);
  EXPECT_NEAR(imu_->samples.back().t - imu_->samples.front().t, 548.731, 1e-6);
}

TEST_F(Drive0708Test, StaticSpecificForcePointsUp) {
  // First 30 s are static (motion starts ~37 s in, README).
  const double t0 = imu_->samples.front().t;
  Eigen::Vector3d dv = Eigen::Vector3d::Zero();
  double T = 0.0;
  for (const ImuSample& s : imu_->samples) {
    if (s.t - t0 > 30.0) break;
    dv += s.dvel;
    T += s.dt;
  }
  const Eigen::Vector3d f = dv / T;
  RecordProperty(
      "static_f_rfu_mps2",
      std::to_string(f.x()) + " " + std::to_string(f.y()) + " " + std::to_string(f.z()));
  RecordProperty("static_f_norm_mps2", std::to_string(f.norm()));
  // README: |f| at rest 9.934 m/s^2. The 30 s mean of ~70 ug/sqrt(Hz) noise plus
  // idle vibration is well inside 0.02 m/s^2.
  EXPECT_NEAR(f.norm(), 9.934, 0.02);
  // Up in RFU: the horizontal part is small (residual mounting ~1 deg ->
  // < 0.035 * 9.93 = 0.35 m/s^2).
  EXPECT_GT(f.z(), 9.85);
  EXPECT_LT(std::hypot(f.x(), f.y()), 0.35);
}

TEST_F(Drive0708Test, RtkPosEpochs) {
  const auto gnss = ReadRtklibPos(kDir + "/gnss_1934_sf.pos");
  ASSERT_TRUE(gnss.ok()) << gnss.status().message();
  const auto& s = gnss->samples;
  ASSERT_EQ(s.size(), 2197u);
  int fixed = 0, flt = 0;
  for (const GnssSample& g : s) {
    fixed += g.quality == 4;
    flt += g.quality == 5;
  }
  EXPECT_EQ(fixed, 2189);  // README: 2,189 fixed (Q=1), 8 float (Q=2)
  EXPECT_EQ(flt, 8);
  EXPECT_NEAR(s.front().t, GpsSecondsFromCalendar({2025, 7, 8, 19, 34, 18.499}), 1e-6);
  EXPECT_NEAR(s.back().t, GpsSecondsFromCalendar({2025, 7, 8, 19, 43, 27.499}), 1e-6);
  // First line: 40.0966268 -105.1474483 1601.474, sdn = sde = 0.0098995, sdu 0.01,
  // vn 0.01 ve -0.002 vu 0.009, sdv 0.0586899, ns 21.
  EXPECT_NEAR(RadToDeg(s.front().lla[0]), 40.0966268, 1e-12);
  EXPECT_NEAR(RadToDeg(s.front().lla[1]), -105.1474483, 1e-12);
  EXPECT_NEAR(s.front().lla[2], 1601.474, 1e-9);
  EXPECT_NEAR(s.front().pos_std[0], 0.0098995, 1e-12);
  EXPECT_NEAR(s.front().pos_std[2], 0.01, 1e-12);
  ASSERT_TRUE(s.front().has_velocity);
  EXPECT_NEAR(s.front().v_n[0], -0.002, 1e-12);  // east
  EXPECT_NEAR(s.front().v_n[1], 0.01, 1e-12);    // north
  EXPECT_NEAR(s.front().v_n[2], 0.009, 1e-12);   // up
  EXPECT_NEAR(s.front().vel_std[1], 0.0586899, 1e-12);
  EXPECT_EQ(s.front().num_satellites, 21);
}

TEST_F(Drive0708Test, GyroZMatchesRtkHeadingRate) {
  // Frame check on the moving part: the heading change of the RTK course
  // over ground between consecutive 4 Hz epochs (speed > 3 m/s) against the
  // integrated body z rate. In RFU, +z rotation is counter-clockwise seen
  // from above, i.e. heading (clockwise from north) decreases: dpsi = -sum dtheta_z.
  // Tilt (~1 deg), Earth rate (15 deg/h) and side slip make the two differ
  // slightly, not in sign or scale.
  const auto gnss = ReadRtklibPos(kDir + "/gnss_1934_sf.pos");
  ASSERT_TRUE(gnss.ok()) << gnss.status().message();
  const auto& g = gnss->samples;
  const auto& imu = imu_->samples;
  double sxy = 0, sxx = 0, syy = 0;
  int n = 0;
  size_t j = 0;
  for (size_t k = 1; k < g.size(); ++k) {
    const double v1 = g[k - 1].v_n.head<2>().norm(), v2 = g[k].v_n.head<2>().norm();
    if (v1 < 3.0 || v2 < 3.0) continue;
    const double c1 = std::atan2(g[k - 1].v_n.x(), g[k - 1].v_n.y());
    const double c2 = std::atan2(g[k].v_n.x(), g[k].v_n.y());
    const double d_course = std::remainder(c2 - c1, 2.0 * kPi);
    while (j < imu.size() && imu[j].t <= g[k - 1].t) ++j;
    double d_gyro = 0.0;
    size_t i = j;
    for (; i < imu.size() && imu[i].t <= g[k].t; ++i) d_gyro -= imu[i].dtheta.z();
    if (i >= imu.size()) break;
    sxy += d_gyro * d_course;
    sxx += d_gyro * d_gyro;
    syy += d_course * d_course;
    ++n;
  }
  ASSERT_GT(n, 500);               // most of the drive is above 3 m/s
  const double slope = sxy / sxx;  // course change per gyro heading change
  const double corr = sxy / std::sqrt(sxx * syy);
  RecordProperty("heading_rate_pairs", n);
  RecordProperty("heading_rate_slope", std::to_string(slope));
  RecordProperty("heading_rate_corr", std::to_string(corr));
  // Measured: 1,799 pairs, slope 0.9985, correlation 0.982. A wrong sign
  // gives slope -1, a missing deg->rad conversion 57.3 or 0.017.
  EXPECT_GT(corr, 0.95);
  EXPECT_NEAR(slope, 1.0, 0.05);
}

// Synthetic files in the same layout: partial first/last lines, a bad middle
// line, a broken tag file.
std::string WriteTag(const std::string& dir, uint32_t time_s, double frac,
                     std::initializer_list<uint32_t> ticks) {
  std::string bytes(60, '\0');
  bytes.replace(0, 20, "TIMETAG RTKLIB demo5");
  auto put32 = [&bytes](uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  };
  put32(1000);  // tick_f
  put32(time_s);
  uint64_t f;
  std::memcpy(&f, &frac, 8);
  for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<char>((f >> (8 * i)) & 0xff));
  for (uint32_t t : ticks) {
    put32(t);
    put32(0);
  }
  return testing::WriteText(dir, "imu.csv.tag", bytes);
}

TEST(Drive0708SyntheticTest, PartialLinesMappingAndMounting) {
  const ::bridgenav::testing::TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  // 2025-07-08 19:34:21 GPST as Unix-style GPST seconds: 1752003261 (from the real tag).
  const std::string tag = WriteTag(dir, 1752003261u, 0.5, {100, 200, 2000});
  const std::string csv = testing::WriteText(dir, "imu.csv",
                                             ".013,-0.671\n"  // partial first line
                                             "0,0,1,0,0,10,1000\n"
                                             "0,0,1,0,0,10,1010\n"
                                             "0,0,1,0,0,10,1020\n"
                                             "0,0,1,0,0,10,1030\n"
                                             "0.1,0.0");  // partial last line
  Drive0708Options opt;  // identity mounting: sensor = FRD body
  opt.logging_delay_s = -0.125;
  const auto imu = ReadDrive0708Imu(csv, tag, opt);
  ASSERT_TRUE(imu.ok()) << imu.status().message();
  EXPECT_EQ(imu->stats.partial_lines_skipped, 2);
  ASSERT_EQ(imu->samples.size(), 4u);
  // Counter 1000..1030 ms mapped onto [start, start + 2.0 s] (last tick 2000 ms).
  const double start = GpsSecondsFromCalendar({2025, 7, 8, 19, 34, 21.5});
  EXPECT_NEAR(imu->samples[0].t, start - 0.125, 1e-6);
  EXPECT_NEAR(imu->samples[3].t, start + 2.0 - 0.125, 1e-6);
  // Sensor z (FRD down) = 1 g -> RFU up = -9.80665 m/s^2; gyro z 10 deg/s -> RFU z -10
  // deg/s.
  const ImuSample& s = imu->samples[1];
  EXPECT_NEAR(s.specific_force().z(), -9.80665, 1e-9);
  EXPECT_NEAR(s.gyro_rate().z(), -DegToRad(10.0), 1e-12);
  EXPECT_EQ(imu->stats.repeated_values, 3);

  // The summed default mounting turns the sensor's +z (up when mounted upside
  // down, roll 180) into body up: f_s = (0, 0, 1 g) -> RFU z ~ +g cos(6.79 deg).
  const auto up = ReadDrive0708Imu(csv, tag, DefaultDrive0708Options());
  ASSERT_TRUE(up.ok());
  EXPECT_NEAR(up->samples[1].specific_force().z(), 9.80665 * std::cos(DegToRad(6.79)),
              1e-9);
}

// Issue 10, defect 3: a copy cut inside the last counter ("1040" -> "10")
// still has 7 numbers on its last line; the read aborted with "counter does
// not advance over the file". The unterminated last line is skipped instead.
TEST(Drive0708SyntheticTest, LastLineCutInsideTheCounterIsSkipped) {
  const ::bridgenav::testing::TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  const std::string tag = WriteTag(dir, 1752003261u, 0.5, {100, 2000});
  const std::string csv = testing::WriteText(dir, "imu.csv",
                                             "0,0,1,0,0,10,1000\n"
                                             "0,0,1,0,0,10,1010\n"
                                             "0,0,1,0,0,10,1020\n"
                                             "0,0,1,0,0,10,1030\n"
                                             "0,0,1,0,0,10,10");
  InputLog log;
  const auto imu = ReadDrive0708Imu(csv, tag, DefaultDrive0708Options(), &log);
  ASSERT_TRUE(imu.ok()) << imu.status().message();
  EXPECT_EQ(imu->samples.size(), 4u);
  EXPECT_EQ(imu->stats.partial_lines_skipped, 1);
  ASSERT_EQ(log.shown().size(), 1u);
  EXPECT_THAT(
      log.shown()[0],
      ::testing::HasSubstr(csv + ":5: last line without a newline (truncated file?)"));
  // The counter 1000..1030 (not 1000..10) is mapped onto the tag's 2.0 s span.
  EXPECT_NEAR(imu->samples.back().t - imu->samples.front().t, 2.0, 1e-6);
  InputLog strict(true);
  EXPECT_THAT(
      ReadDrive0708Imu(csv, tag, DefaultDrive0708Options(), &strict).status().message(),
      ::testing::HasSubstr(csv + ":5: last line without a newline"));
}

TEST(Drive0708SyntheticTest, MalformedInputs) {
  const ::bridgenav::testing::TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  const std::string tag = WriteTag(dir, 1752003261u, 0.5, {100, 2000});
  const std::string csv = testing::WriteText(dir, "bad.csv",
                                             "0,0,1,0,0,10,1000\n"
                                             "0,0,1,0,x,10,1010\n"
                                             "0,0,1,0,0,10,1020\n");
  const auto r = ReadDrive0708Imu(csv, tag, DefaultDrive0708Options());
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(),
              ::testing::HasSubstr(csv + ":2: field 'gy_dps': not a number"));
  const std::string bad_tag = testing::WriteText(dir, "x.tag", std::string(84, 'x'));
  EXPECT_THAT(
      ReadDrive0708Imu(csv, bad_tag, DefaultDrive0708Options()).status().message(),
      ::testing::HasSubstr(bad_tag + ": field 'header': not an RTKLIB time-tag file"));
}

}  // namespace
}  // namespace bridgenav::io
