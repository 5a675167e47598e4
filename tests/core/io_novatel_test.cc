// NovAtel SPAN INSPVAA / INSPVASA / INSPVAXA reader.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "core/io/readers.h"
#include "core/rotation.h"
#include "core/time.h"
#include "core/units.h"
#include "tests/core/io_test_util.h"
#include "tests/test_util/novatel_text.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav::io {
namespace {

using ::bridgenav::testing::NovatelWithCrc;
using ::bridgenav::testing::TempDir;
using ::testing::HasSubstr;
using testing::WriteText;

// The INSPVAXA example of the NovAtel SPAN/OEM7 manuals, with its published
// CRC e877c178 (an independent check of the CRC implementation).
const char kManualInspvax[] =
    "#INSPVAXA,COM1,0,73.5,FINESTEERING,1695,309428.000,00000040,4e77,43562;INS_SOLUTION_"
    "GOOD,"
    "INS_PSRSP,51.11637873403,-114.03825114994,1063.6093,-16.9000,-0.0845,-0.0464,-0."
    "0127,"
    "0.138023492,0.069459386,90.000923268,0.9428,0.6688,1.4746,0.0430,0.0518,0.0521,0."
    "944295466,"
    "0.944567084,1.000131845,3,0*e877c178";

std::string Inspva(double sow, double roll, double pitch, double azimuth,
                   const std::string& status = "INS_SOLUTION_GOOD") {
  char body[512];
  std::snprintf(
      body, sizeof(body),
      "INSPVAA,COM1,0,31.0,FINESTEERING,1695,%.3f,02040000,5615,1541;1695,%.9f,"
      "51.116827527,-114.037738908,401.191547167,1.5,2.5,-0.25,%.9f,%.9f,%.9f,%s",
      sow, sow, roll, pitch, azimuth, status.c_str());
  return NovatelWithCrc("#", body);
}

TEST(IoNovatelTest, ManualInspvaxExample) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  const std::string path = WriteText(dir, "a.asc", std::string(kManualInspvax) + "\r\n");
  NovatelReadStats stats;
  const auto traj = ReadNovatelInspva(path, &stats);
  ASSERT_TRUE(traj.ok()) << traj.status().message();
  EXPECT_EQ(stats.bad_crc, 0);
  ASSERT_EQ(traj->size(), 1u);
  const TrajectoryPoint& p = (*traj)[0];
  EXPECT_DOUBLE_EQ(p.state.t, GpsSecondsFromWeek(1695, 309428.0));
  EXPECT_NEAR(RadToDeg(p.state.lla[0]), 51.11637873403, 1e-12);
  EXPECT_NEAR(RadToDeg(p.state.lla[1]), -114.03825114994, 1e-12);
  // Height above MSL + undulation = ellipsoidal height.
  EXPECT_NEAR(p.state.lla[2], 1063.6093 - 16.9, 1e-9);
  EXPECT_DOUBLE_EQ(p.state.v_n[0], -0.0464);  // east
  EXPECT_DOUBLE_EQ(p.state.v_n[1], -0.0845);  // north
  EXPECT_DOUBLE_EQ(p.state.v_n[2], -0.0127);  // up
  const Eigen::Vector3d att = QnbToAttitude(p.state.q_nb) * kRadToDeg;
  EXPECT_NEAR(att[0], 0.138023492, 1e-9);
  EXPECT_NEAR(att[1], 0.069459386, 1e-9);
  EXPECT_NEAR(att[2], 90.000923268, 1e-9);
  EXPECT_DOUBLE_EQ(p.pos_std[0], 0.6688);  // east = longitude std
  EXPECT_DOUBLE_EQ(p.pos_std[1], 0.9428);
  EXPECT_DOUBLE_EQ(p.vel_std[0], 0.0518);
  EXPECT_NEAR(p.att_std[2], DegToRad(1.000131845), 1e-15);
  EXPECT_EQ(p.source, SolutionSource::kReference);
}

TEST(IoNovatelTest, AttitudeMeaningAndMergeWithInspvax) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  std::string text = "<OK\r\n";  // console echo: skipped
  text += Inspva(309427.0, 0.0, 10.0, 30.0);
  text += Inspva(309427.5, 20.0, 0.0, 0.0);
  text += Inspva(309428.0, 0.0, 0.0, 0.0);  // merged with the INSPVAX below
  text += std::string(kManualInspvax) + "\r\n";
  text += Inspva(309428.5, 0.0, 0.0, 0.0, "INS_ALIGNING");  // not navigating: skipped
  std::string bad = Inspva(309429.0, 0.0, 0.0, 0.0);
  bad[60] = bad[60] == '1' ? '2' : '1';  // corrupt a digit
  text += bad;
  text +=
      NovatelWithCrc("#",
              "BESTPOSA,COM1,0,78.0,FINESTEERING,1695,309428.000,00000000,6145,2748;"
              "SOL_COMPUTED,SINGLE,51.1,-114.0,1064.3,-16.3,WGS84,2.3,1.3,4.7,\"\",0,0,"
              "7,7,0,0,0,06,0,03");
  const std::string path = WriteText(dir, "b.asc", text);
  NovatelReadStats stats;
  const auto traj = ReadNovatelInspva(path, &stats);
  ASSERT_TRUE(traj.ok()) << traj.status().message();
  EXPECT_EQ(stats.bad_crc, 1);
  EXPECT_EQ(stats.not_navigating, 1);
  EXPECT_EQ(stats.duplicates_merged, 1);
  EXPECT_EQ(stats.other_logs, 1);         // BESTPOSA
  EXPECT_EQ(stats.non_novatel_lines, 1);  // "<OK"
  ASSERT_EQ(traj->size(), 3u);
  // Pitch 10 deg nose up, azimuth 30 deg east of north: the forward axis
  // (RFU y) in ENU is (sin 30 cos 10, cos 30 cos 10, sin 10).
  const Eigen::Vector3d fwd = (*traj)[0].state.q_nb * Eigen::Vector3d::UnitY();
  EXPECT_NEAR(fwd.x(), std::sin(DegToRad(30.0)) * std::cos(DegToRad(10.0)), 1e-12);
  EXPECT_NEAR(fwd.y(), std::cos(DegToRad(30.0)) * std::cos(DegToRad(10.0)), 1e-12);
  EXPECT_NEAR(fwd.z(), std::sin(DegToRad(10.0)), 1e-12);
  // Roll 20 deg: right side down -> the body right axis (RFU x) points down.
  const Eigen::Vector3d right = (*traj)[1].state.q_nb * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(right.z(), -std::sin(DegToRad(20.0)), 1e-12);
  // INSPVA height is ellipsoidal (no undulation).
  EXPECT_NEAR((*traj)[0].state.lla[2], 401.191547167, 1e-9);
  EXPECT_TRUE(std::isnan((*traj)[0].pos_std[0]));
  // The merged epoch carries the INSPVAX deviations.
  EXPECT_DOUBLE_EQ((*traj)[2].pos_std[1], 0.9428);
}

TEST(IoNovatelTest, MalformedInputs) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  // Valid CRC but a non-numeric latitude.
  const std::string p1 = WriteText(
      dir, "c.asc",
      NovatelWithCrc("#",
              "INSPVAA,COM1,0,31.0,FINESTEERING,1695,1.000,0,0,0;1695,1.0,5x.1,-114.0,"
              "401.1,1.5,2.5,-0.25,0,0,0,INS_SOLUTION_GOOD"));
  EXPECT_THAT(ReadNovatelInspva(p1).status().message(),
              HasSubstr(p1 + ":1: field 'INSPVAA latitude': not a number: '5x.1'"));
  // Time going backwards within one log.
  const std::string p2 =
      WriteText(dir, "d.asc", Inspva(100.0, 0, 0, 0) + Inspva(99.0, 0, 0, 0));
  EXPECT_THAT(ReadNovatelInspva(p2).status().message(),
              HasSubstr(p2 + ":2: field 'time'"));
  // Missing fields.
  const std::string p3 = WriteText(
      dir, "e.asc",
      NovatelWithCrc("#",
              "INSPVAXA,COM1,0,73.5,FINESTEERING,1695,309428.000,0,0,0;INS_SOLUTION_GOOD,"
              "INS_PSRSP,51.1,-114.0,1063.6,-16.9"));
  EXPECT_THAT(ReadNovatelInspva(p3).status().message(),
              HasSubstr(p3 + ":1: field 'INSPVAXA': expected 23 fields"));
  // Nothing usable.
  const std::string p4 = WriteText(dir, "f.asc", "hello\n");
  EXPECT_THAT(ReadNovatelInspva(p4).status().message(), HasSubstr("no usable INSPVAA"));
}

// Issue 10, defect 2: a wrong CRC, a record cut mid-line and line noise
// between records were dropped without a word. Each is counted by cause,
// reported with its line, and an error under a strict log.
TEST(IoNovatelTest, DamagedRecordsAreCountedByCauseWithTheirLine) {
  const TempDir temp_dir("bridgenav_io");
  std::string text;
  for (int k = 0; k < 3; ++k) text += Inspva(100.0 + k, 0.0, 0.0, 0.0);  // lines 1-3
  std::string bad = Inspva(103.0, 0.0, 0.0, 0.0);
  bad[60] = bad[60] == '1' ? '2' : '1';
  text += bad;                                                  // line 4: wrong CRC
  text += Inspva(104.0, 0.0, 0.0, 0.0).substr(0, 70) + "\r\n";  // line 5: cut mid-line
  text += "\x01\x7f garbage 123\r\n";                           // line 6: noise
  text += Inspva(105.0, 0.0, 0.0, 0.0);                         // line 7
  const std::string path = WriteText(temp_dir.path(), "damaged.asc", text);

  NovatelReadStats stats;
  InputLog log;
  const auto traj = ReadNovatelInspva(path, &stats, &log);
  ASSERT_TRUE(traj.ok()) << traj.status().message();
  EXPECT_EQ(traj->size(), 4u);
  EXPECT_EQ(stats.bad_crc, 1);
  EXPECT_EQ(stats.truncated, 1);
  EXPECT_EQ(stats.non_novatel_lines, 1);
  EXPECT_EQ(log.Count(path, "wrong CRC"), 1);
  EXPECT_EQ(log.Count(path, "record without '*' and CRC (cut mid-line?)"), 1);
  EXPECT_EQ(log.Count(path, "not a NovAtel ASCII log line"), 1);
  EXPECT_EQ(log.Total(path), 3);
  ASSERT_EQ(log.shown().size(), 3u);
  EXPECT_THAT(log.shown()[0], HasSubstr(path + ":4: field 'INSPVAA crc': wrong CRC: *"));
  EXPECT_THAT(log.shown()[1],
              HasSubstr(path + ":5: field 'INSPVAA crc': record without"));
  EXPECT_THAT(log.shown()[2],
              HasSubstr(path + ":6: not a NovAtel ASCII log line: '?? garbage 123'"));
  ASSERT_EQ(log.Summary().size(), 1u);
  EXPECT_THAT(log.Summary()[0],
              HasSubstr(path + ": skipped 3 line(s): 1 wrong CRC, 1 record"));

  InputLog strict(/*strict=*/true);
  const auto refused = ReadNovatelInspva(path, nullptr, &strict);
  ASSERT_FALSE(refused.ok());
  EXPECT_THAT(refused.status().message(),
              HasSubstr(path + ":4: field 'INSPVAA crc': wrong CRC: *"));
  EXPECT_THAT(refused.status().message(), HasSubstr("--strict_input"));
}

}  // namespace
}  // namespace bridgenav::io
