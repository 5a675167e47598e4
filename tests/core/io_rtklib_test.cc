// RTKLIB .pos reader on small hand-made files of each supported layout.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/geodesy.h"
#include "core/io/readers.h"
#include "core/time.h"
#include "core/units.h"
#include "tests/core/io_test_util.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav::io {
namespace {

using ::bridgenav::testing::TempDir;
using ::testing::HasSubstr;
using testing::WriteText;

const char kLlhHeader[] =
    "% program   : RTKPOST ver.demo5\n"
    "%  GPST                  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   "
    "sde(m)   "
    "sdu(m)  sdne(m)  sdeu(m)  sdun(m) age(s)  ratio\n";

TEST(IoRtklibTest, LlhDegreesGpstWithoutVelocity) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  const std::string path = WriteText(
      dir, "a.pos",
      std::string(kLlhHeader) +
          "2025/07/08 19:34:18.499   40.096626800 -105.147448300  1601.4740   5  "
          "9   1.2000   0.9000   2.5000   0.3000  -0.2000   0.1000   0.00    0.0\n"
          "2025/07/08 19:34:19.499   40.096626900 -105.147448300  1601.4750   2  "
          "9   0.1000   0.1000   0.2000   0.0000   0.0000   0.0000   1.00    2.1\n");
  const auto g = ReadRtklibPos(path);
  ASSERT_TRUE(g.ok()) << g.status().message();
  ASSERT_EQ(g->samples.size(), 2u);
  const GnssSample& s = g->samples[0];
  EXPECT_NEAR(s.t, GpsSecondsFromCalendar({2025, 7, 8, 19, 34, 18.499}), 1e-6);
  EXPECT_NEAR(RadToDeg(s.lla[0]), 40.0966268, 1e-12);
  EXPECT_NEAR(s.lla[2], 1601.474, 1e-9);
  // ENU order: sde, sdn, sdu.
  EXPECT_DOUBLE_EQ(s.pos_std[0], 0.9);
  EXPECT_DOUBLE_EQ(s.pos_std[1], 1.2);
  EXPECT_DOUBLE_EQ(s.pos_std[2], 2.5);
  EXPECT_FALSE(s.has_velocity);
  EXPECT_EQ(s.quality, 1);              // RTKLIB Q=5 single
  EXPECT_EQ(g->samples[1].quality, 5);  // Q=2 float
  EXPECT_EQ(s.num_satellites, 9);
}

TEST(IoRtklibTest, EcefCovarianceIsRotatedIntoEnu) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  // Position with a covariance that is diagonal in ENU: sigma_e 1, sigma_n 2,
  // sigma_u 3; expressed in ECEF it has off-diagonal terms, which the reader
  // must rotate back (RTKLIB writes sign(c) sqrt|c| for covariances).
  const Eigen::Vector3d lla(DegToRad(45.5), DegToRad(-73.55), 50.0);
  const Eigen::Vector3d r = LlaToEcef(lla);
  const Eigen::Matrix3d C_en = EcefFromEnuRotation(lla);
  const Eigen::Matrix3d cov_e =
      C_en * Eigen::Vector3d(1.0, 4.0, 9.0).asDiagonal() * C_en.transpose();
  auto ss = [](double c) { return c < 0 ? -std::sqrt(-c) : std::sqrt(c); };
  char line[512];
  std::snprintf(
      line, sizeof(line),
      "2374 243261.000 %.4f %.4f %.4f 1 12 %.9f %.9f %.9f %.9f %.9f %.9f 0.0 999.9\n",
      r.x(), r.y(), r.z(), std::sqrt(cov_e(0, 0)), std::sqrt(cov_e(1, 1)),
      std::sqrt(cov_e(2, 2)), ss(cov_e(0, 1)), ss(cov_e(1, 2)), ss(cov_e(2, 0)));
  const std::string path = WriteText(
      dir, "e.pos",
      std::string("%  GPST              x-ecef(m)      y-ecef(m)      z-ecef(m)   Q  ns  "
                  " sdx(m)   "
                  "sdy(m)   sdz(m)  sdxy(m)  sdyz(m)  sdzx(m) age(s)  ratio\n") +
          line);
  const auto g = ReadRtklibPos(path);
  ASSERT_TRUE(g.ok()) << g.status().message();
  const GnssSample& s = g->samples[0];
  EXPECT_DOUBLE_EQ(s.t, GpsSecondsFromWeek(2374, 243261.0));
  // Coordinates printed to 0.1 mm: position within 1e-4 m.
  EXPECT_LT((LlaToEcef(s.lla) - r).norm(), 1e-4);
  // Deviations printed with 9 decimals (1e-9 m): recovered to 1e-6 m.
  EXPECT_NEAR(s.pos_std[0], 1.0, 1e-6);
  EXPECT_NEAR(s.pos_std[1], 2.0, 1e-6);
  EXPECT_NEAR(s.pos_std[2], 3.0, 1e-6);
  EXPECT_EQ(s.quality, 4);  // Q=1 fix
}

TEST(IoRtklibTest, UtcDmsAndVelocity) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  const std::string path = WriteText(dir, "u.pos",
                                     "%  UTC                   latitude(d'\")   "
                                     "longitude(d'\")  height(m)   Q  ns   sdn(m)   "
                                     "sde(m)   sdu(m)  sdne(m)  sdeu(m)  sdun(m) age(s)  "
                                     "ratio  vn(m/s)  ve(m/s)  vu(m/s)  "
                                     "sdvn     sdve     sdvu    sdvne    sdveu    sdvun\n"
                                     "2025/07/08 19:33:00.000  40 05 47.85648 -105 08 "
                                     "50.81388 1601.4740 1 10 0.01 0.02 0.03 0 "
                                     "0 0 0.0 5.0 1.0 2.0 -0.5 0.1 0.2 0.3 0 0 0\n"
                                     "2025/07/08 19:33:01.000  40 05 47.85648 -105 08 "
                                     "50.81388 1601.4740 1 10 0.01 0.02 0.03 0 "
                                     "0 0 0.0 5.0 0.0 0.0 0.0 0.0 0.0 0.0 0 0 0\n");
  const auto g = ReadRtklibPos(path);
  ASSERT_TRUE(g.ok()) << g.status().message();
  const GnssSample& s = g->samples[0];
  // UTC + 18 leap seconds (2017 onwards).
  EXPECT_NEAR(s.t, GpsSecondsFromCalendar({2025, 7, 8, 19, 33, 18.0}), 1e-6);
  EXPECT_NEAR(RadToDeg(s.lla[0]), 40.0 + 5.0 / 60 + 47.85648 / 3600, 1e-12);
  EXPECT_NEAR(RadToDeg(s.lla[1]), -(105.0 + 8.0 / 60 + 50.81388 / 3600), 1e-12);
  ASSERT_TRUE(s.has_velocity);
  EXPECT_DOUBLE_EQ(s.v_n[0], 2.0);   // ve
  EXPECT_DOUBLE_EQ(s.v_n[1], 1.0);   // vn
  EXPECT_DOUBLE_EQ(s.v_n[2], -0.5);  // vu
  EXPECT_DOUBLE_EQ(s.vel_std[0], 0.2);
  EXPECT_DOUBLE_EQ(s.vel_std[1], 0.1);
  // All-zero velocity deviations: RTKLIB had no velocity.
  EXPECT_FALSE(g->samples[1].has_velocity);

  const auto traj = ReadRtklibPosAsTrajectory(path);
  ASSERT_TRUE(traj.ok());
  EXPECT_FALSE((*traj)[0].has_attitude);
  EXPECT_TRUE((*traj)[0].has_velocity);
  EXPECT_EQ((*traj)[0].source, SolutionSource::kReference);
}

TEST(IoRtklibTest, MalformedInputs) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  const std::string row =
      "2025/07/08 19:34:18.499 40.0 -105.0 1601.0 1 9 0.1 0.1 0.2 0 0 0 0.0 0.0\n";
  struct Case {
    std::string body, expect;
  };
  const Case cases[] = {
      {std::string(kLlhHeader) + row + row, ":4: field 'time': time"},
      {std::string(kLlhHeader) +
           "2025/07/08 19:34:18.499 40.0 -105.0 1601.0 1 9 0.1 0.1\n",
       ":3: RTKLIB .pos"},
      {std::string(kLlhHeader) +
           "2025/07/08 19:34:18.499 40.0 -105.0 1601.0 1 9 0.1 -0.1 0.2 0 0 0 0.0 0.0\n",
       ":3: field 'sde_m': must be > 0"},
      {std::string(kLlhHeader) +
           "2025/13/08 19:34:18.499 40.0 -105.0 1601.0 1 9 0.1 0.1 0.2 0 0 0 0.0 0.0\n",
       ":3: field 'time': date/time '2025/13/08 19:34:18.499' has a field out of range"},
      {std::string(kLlhHeader) +
           "2025/07/08 19:34:18.499 40.0 -105.0 1601.0 9 9 0.1 0.1 0.2 0 0 0 0.0 0.0\n",
       ":3: field 'Q'"},
      {std::string(kLlhHeader), ": no solution epochs"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string path = WriteText(dir, "bad" + std::to_string(i++) + ".pos", c.body);
    const auto out = ReadRtklibPos(path);
    ASSERT_FALSE(out.ok()) << c.body;
    EXPECT_THAT(out.status().message(), HasSubstr(path + c.expect))
        << out.status().message();
  }
}

}  // namespace
}  // namespace bridgenav::io
