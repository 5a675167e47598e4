// Generic IMU column CSV reader (ReadImuColumnsCsv) and the KML writer.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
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

ImuColumnsOptions ByIndex() {
  ImuColumnsOptions o;
  o.rate_hz = 100.0;
  for (int i = 0; i < 3; ++i) {
    o.gyro_columns[i] = i;
    o.acc_columns[i] = 3 + i;
  }
  o.gyro_unit = ImuColumnsOptions::GyroUnit::kDegPerS;
  o.acc_unit = ImuColumnsOptions::AccUnit::kG;
  o.header_lines = 1;
  return o;
}

TEST(IoImuColumnsTest, IndexColumnsUnitsRateAndGzip) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  const std::string text =
      "gyro_x_dps,gyro_y_dps,gyro_z_dps,acc_x_g,acc_y_g,acc_z_g\n"
      "1,2,3,0,0,-1\n"
      "1,2,3,0,0,-1\n"
      "0.5,0,0,0.1,0,-1\n";
  const std::string plain = WriteText(dir, "a.csv", text);
  // The same content gzip-compressed.
  const std::string gz = dir + "/a.csv.gz";
  gzFile f = gzopen(gz.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(gzwrite(f, text.data(), static_cast<unsigned>(text.size())),
            static_cast<int>(text.size()));
  gzclose(f);
  ImuColumnsOptions o = ByIndex();
  o.t0_s = 1000.0;
  o.C_bs = RfuFromFrd();  // sensor axes forward-right-down
  for (const std::string& path : {plain, gz}) {
    const auto imu = ReadImuColumnsCsv(path, o);
    ASSERT_TRUE(imu.ok()) << imu.status().message();
    ASSERT_EQ(imu->samples.size(), 3u);
    EXPECT_EQ(imu->stats.rows_read, 3);
    EXPECT_EQ(imu->stats.repeated_values, 1);
    EXPECT_NEAR(imu->stats.nominal_dt, 0.01, 1e-12);
    const ImuSample& s = imu->samples[0];
    EXPECT_DOUBLE_EQ(s.t, 1000.0);  // row 0 at t0
    EXPECT_NEAR(imu->samples[2].t, 1000.02, 1e-9);
    // RFU = (FRD y, FRD x, -FRD z): gyro (2, 1, -3) deg/s, acc (0, 0, +1 g).
    EXPECT_NEAR(s.gyro_rate().x(), DegToRad(2.0), 1e-12);
    EXPECT_NEAR(s.gyro_rate().y(), DegToRad(1.0), 1e-12);
    EXPECT_NEAR(s.gyro_rate().z(), -DegToRad(3.0), 1e-12);
    EXPECT_NEAR(s.specific_force().z(), kStandardGravity, 1e-12);
    EXPECT_NEAR(imu->samples[2].specific_force().y(), 0.1 * kStandardGravity, 1e-12);
  }
}

TEST(IoImuColumnsTest, NamedColumnsTimeColumnAndBlanks) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  const std::string path = WriteText(dir, "b.txt",
                                     "# logger v1\n"
                                     "t_ms ax ay az gx gy gz\n"
                                     "10 0 0 9.8 0.1 0 0\n"
                                     "20 0 0 9.8 0.1 0 0\n"
                                     "30 0 0 9.8 0.1 0 0\n"
                                     "40 0 0 9.8 0.1 0 0\n"
                                     "60 0 0 9.8 0.1 0 0\n");
  ImuColumnsOptions o;
  o.header_lines = 2;
  o.delimiter = ' ';
  o.time_column_name = "t_ms";
  o.time_unit_s = 1e-3;
  const char* g[3] = {"gx", "gy", "gz"};
  const char* a[3] = {"ax", "ay", "az"};
  for (int i = 0; i < 3; ++i) {
    o.gyro_column_names[i] = g[i];
    o.acc_column_names[i] = a[i];
  }
  const auto imu = ReadImuColumnsCsv(path, o);
  ASSERT_TRUE(imu.ok()) << imu.status().message();
  ASSERT_EQ(imu->samples.size(), 5u);
  // Differences 10 10 10 20 ms: median 10 ms; 20 ms > 1.5 x 10 ms is a gap.
  EXPECT_NEAR(imu->stats.nominal_dt, 0.010, 1e-15);
  EXPECT_NEAR(imu->samples[4].t, 0.060, 1e-15);
  // Across the gap the sample covers its nominal interval; the propagator
  // bridges the missing 10 ms (core/imu_propagator.h).
  EXPECT_NEAR(imu->samples[4].dt, 0.010, 1e-15);
  EXPECT_EQ(imu->stats.gaps, 1);
  EXPECT_NEAR(imu->samples[0].dtheta.x(), 0.1 * 0.010, 1e-15);
}

TEST(IoImuColumnsTest, BadOptionsAndRows) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  ImuColumnsOptions o = ByIndex();
  const Status valid = o.Validate();
  EXPECT_TRUE(valid.ok()) << valid.message();
  ImuColumnsOptions both = o;
  both.time_column = 6;
  const Status both_status = both.Validate();
  EXPECT_FALSE(both_status.ok());
  EXPECT_THAT(both_status.message(), HasSubstr("exactly one"));
  ImuColumnsOptions rot = o;
  rot.C_bs = -Eigen::Matrix3d::Identity();  // det -1: a reflection
  EXPECT_FALSE(rot.Validate().ok());
  ImuColumnsOptions missing = o;
  missing.acc_columns[2] = -1;
  const Status missing_status = missing.Validate();
  EXPECT_FALSE(missing_status.ok());
  EXPECT_THAT(missing_status.message(), HasSubstr("acc column 2"));

  const std::string p1 = WriteText(dir, "c.csv", "h\n1,2,3,0,0,-1\n1,2,3,0,0\n");
  EXPECT_THAT(ReadImuColumnsCsv(p1, o).status().message(),
              HasSubstr(p1 + ":3: expected 6 fields (as the first row), found 5"));
  const std::string p2 = WriteText(dir, "d.csv", "h\n1,2,3,0,0,-1\n1,2,nan,0,0,-1\n");
  EXPECT_THAT(ReadImuColumnsCsv(p2, o).status().message(),
              HasSubstr(p2 + ":3: field 'gyro_z': value is not finite"));
  const std::string p3 = WriteText(dir, "e.csv", "h\n1,2,3\n");
  EXPECT_THAT(ReadImuColumnsCsv(p3, o).status().message(),
              HasSubstr(p3 + ":2: row has 3 fields; the column options need 6"));
  ImuColumnsOptions named = o;
  named.acc_column_names[0] = "acc_q";
  const std::string p4 = WriteText(dir, "f.csv", "gx,gy,gz,ax,ay,az\n1,2,3,0,0,-1\n");
  EXPECT_THAT(ReadImuColumnsCsv(p4, named).status().message(),
              HasSubstr(p4 + ":1: field 'acc_q': column not found"));
}

TEST(IoImuColumnsTest, Adis16405StaticRecord) {
  const std::string path = std::string(BRIDGENAV_SHARED_DATA_DIR) +
                           "/adis16405_static/adis16405_imu1_100hz.csv.gz";
  if (!std::filesystem::exists(path))
    GTEST_SKIP() << "ADIS16405 record not found: " << path;
  const auto imu = ReadImuColumnsCsv(path, ByIndex());
  ASSERT_TRUE(imu.ok()) << imu.status().message();
  // README: 1,000,000 rows, uniform 100 Hz, row k at k / 100 s.
  ASSERT_EQ(imu->samples.size(), 1000000u);
  EXPECT_EQ(imu->stats.duplicates_dropped, 0);
  EXPECT_EQ(imu->stats.gaps, 0);
  EXPECT_NEAR(imu->stats.nominal_dt, 0.01, 1e-12);
  EXPECT_NEAR(imu->samples.back().t, 9999.99, 1e-9);
  // First row: -0.05,-0.3,0.7 deg/s, -0.00666,0,-1.01565 g.
  const ImuSample& s = imu->samples[0];
  EXPECT_NEAR(s.gyro_rate().x(), DegToRad(-0.05), 1e-12);
  EXPECT_NEAR(s.gyro_rate().z(), DegToRad(0.7), 1e-12);
  EXPECT_NEAR(s.specific_force().z(), -1.01565 * kStandardGravity, 1e-12);
  // Mean z specific force: README says acc_z ~ -1.017 g (z down). The mean of
  // 1e6 samples quantised at 0.00333 g is known far better than 0.001 g.
  double sum_z = 0.0;
  for (const ImuSample& x : imu->samples) sum_z += x.specific_force().z();
  EXPECT_NEAR(sum_z / imu->samples.size() / kStandardGravity, -1.017, 1e-3);
}

// Issue 10, defect 5: an axis mapping instead of a hand-written script.
TEST(IoImuColumnsTest, AxisMappingFrdToRfuAndItsErrors) {
  Eigen::Matrix3d C;
  ASSERT_TRUE(ParseImuAxes("y,x,-z", &C).ok());
  // The same matrix as the conventions' FRD -> RFU rotation.
  EXPECT_TRUE(C.isApprox(RfuFromFrd())) << C;
  EXPECT_EQ(C * Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(2, 1, -3));
  ASSERT_TRUE(ParseImuAxes("+x, y, z", &C).ok());
  EXPECT_TRUE(C.isIdentity());
  EXPECT_THAT(ParseImuAxes("x,y,-z", &C).message(), HasSubstr("mirror image"));
  EXPECT_THAT(ParseImuAxes("x,x,z", &C).message(), HasSubstr("sensor axis x used twice"));
  EXPECT_THAT(ParseImuAxes("x,y", &C).message(), HasSubstr("e.g. y,x,-z"));
  EXPECT_THAT(ParseImuAxes("x,y,w", &C).message(), HasSubstr("got 'x,y,w'"));
}

// GPS seconds of week, a start-of-interval time tag, rad/s and m/s^2 in FRD.
TEST(IoImuColumnsTest, SecondsOfWeekStartTagAndFrdAxes) {
  const TempDir temp_dir("bridgenav_io");
  std::string text = "t_s,wx,wy,wz,fx,fy,fz\n";
  for (int k = 0; k < 5; ++k) {
    text += std::to_string(345600 + 0.01 * k) + ",0.1,0.2,0.3,0.5,0.25,-9.8\n";
  }
  const std::string path = WriteText(temp_dir.path(), "frd.csv", text);
  ImuColumnsOptions opt;
  opt.header_lines = 1;
  opt.time_column_name = "t_s";
  const std::string gyro[3] = {"wx", "wy", "wz"}, acc[3] = {"fx", "fy", "fz"};
  for (int i = 0; i < 3; ++i) {
    opt.gyro_column_names[i] = gyro[i];
    opt.acc_column_names[i] = acc[i];
  }
  opt.gps_week = 2370;
  opt.time_tag = ImuColumnsOptions::TimeTag::kStart;
  ASSERT_TRUE(ParseImuAxes("y,x,-z", &opt.C_bs).ok());
  const auto imu = ReadImuColumnsCsv(path, opt);
  ASSERT_TRUE(imu.ok()) << imu.status().message();
  ASSERT_EQ(imu->samples.size(), 5u);
  // Start-tagged: the first sample ends one interval after its stamp.
  EXPECT_NEAR(imu->samples[0].t, GpsSecondsFromWeek(2370, 345600.01), 1e-6);
  EXPECT_NEAR(imu->samples[0].dt, 0.01, 1e-6);  // GPS seconds near 1.4e9 resolve 0.24 us
  const ImuSample& s = imu->samples[2];
  EXPECT_NEAR(s.gyro_rate().x(), 0.2, 1e-9);   // right = FRD y
  EXPECT_NEAR(s.gyro_rate().y(), 0.1, 1e-9);   // forward = FRD x
  EXPECT_NEAR(s.gyro_rate().z(), -0.3, 1e-9);  // up = -FRD z
  EXPECT_NEAR(s.specific_force().x(), 0.25, 1e-9);
  EXPECT_NEAR(s.specific_force().y(), 0.5, 1e-9);
  EXPECT_NEAR(s.specific_force().z(), 9.8, 1e-9);
  // Seconds of week beyond two weeks: not seconds of week.
  opt.gps_week = 2370;
  const std::string abs_path = WriteText(temp_dir.path(), "abs.csv",
                                         "t_s,wx,wy,wz,fx,fy,fz\n1.4e9,0,0,0,0,0,9.8\n");
  EXPECT_THAT(ReadImuColumnsCsv(abs_path, opt).status().message(),
              HasSubstr(abs_path + ":2: field 'time': seconds of week 1.4e+09 outside"));
  opt.time_column_name.clear();
  opt.rate_hz = 100;
  EXPECT_THAT(opt.Validate().message(), HasSubstr("gps_week needs a time column"));
}

TEST(IoKmlTest, LineStringAndEscaping) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  Trajectory t(2);
  t[0].state.lla = Eigen::Vector3d(DegToRad(45.5), DegToRad(-73.55), 20.0);
  t[1].state.lla = Eigen::Vector3d(DegToRad(45.5001), DegToRad(-73.5501), 21.5);
  ASSERT_TRUE(WriteKml(dir + "/t.kml", t, "run <1> & \"best\"").ok());
  const std::string kml = testing::ReadText(dir + "/t.kml");
  EXPECT_THAT(kml, HasSubstr("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                             "<kml xmlns=\"http://www.opengis.net/kml/2.2\">"));
  EXPECT_THAT(kml, HasSubstr("<name>run &lt;1&gt; &amp; &quot;best&quot;</name>"));
  EXPECT_THAT(kml, HasSubstr("        -73.550000000,45.500000000,20.000\n"
                             "        -73.550100000,45.500100000,21.500\n"));
  EXPECT_THAT(kml, HasSubstr("</coordinates>\n    </LineString>\n  </Placemark>\n"
                             "</Document>\n</kml>\n"));
  // Too few points or a NaN position: an error and no file.
  EXPECT_FALSE(WriteKml(dir + "/one.kml", Trajectory(1), "x").ok());
  t[1].state.lla[0] = kNaN;
  EXPECT_FALSE(WriteKml(dir + "/nan.kml", t, "x").ok());
  EXPECT_FALSE(std::filesystem::exists(dir + "/nan.kml"));
  EXPECT_EQ(testing::CountFiles(dir), 1);
}

}  // namespace
}  // namespace bridgenav::io
