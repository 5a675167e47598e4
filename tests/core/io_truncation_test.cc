// Issue 10, defects 3 and 4: a last line cut by a truncated copy. Formats
// without a checksum cannot tell "0." (cut from "0.0017") from a real value,
// so a data line that ends the file without a newline is skipped, counted
// and reported with its line (an error under a strict log).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "core/io/input_log.h"
#include "core/io/readers.h"
#include "core/io/text_util.h"
#include "tests/core/io_test_util.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav::io {
namespace {

using ::bridgenav::testing::TempDir;
using ::testing::HasSubstr;
using testing::ReadText;
using testing::WriteText;

std::vector<ImuSample> SomeImu(int n) {
  std::vector<ImuSample> out;
  for (int k = 0; k < n; ++k) {
    ImuSample s;
    s.t = 1.4e9 + 0.005 * (k + 1);
    s.dt = 0.005;
    s.dtheta = Eigen::Vector3d(1e-5, -2e-5, 3.25e-5 * (k + 1));
    s.dvel = Eigen::Vector3d(1e-3, 2e-3, 0.0490332500001 + 1e-7 * k);
    out.push_back(s);
  }
  return out;
}

// imu.csv without its last 18 bytes: the last line ends inside dvel_z, which
// read as a number (the defect: 0.0490... became "0.").
TEST(IoTruncationTest, ProjectImuCsvCutInsideTheLastFieldSkipsTheLine) {
  const TempDir temp_dir("bridgenav_io");
  const std::string full = temp_dir.File("full.csv");
  ASSERT_TRUE(WriteImuCsv(full, SomeImu(50)).ok());
  const std::string text = ReadText(full);
  const std::string cut =
      WriteText(temp_dir.path(), "cut.csv", text.substr(0, text.size() - 18));
  const int last_line = 2 + 50;  // comment, header, 50 rows

  InputLog log;
  const auto imu = ReadImuCsv(cut, &log);
  ASSERT_TRUE(imu.ok()) << imu.status().message();
  EXPECT_EQ(imu->samples.size(), 49u);
  EXPECT_EQ(imu->stats.partial_lines_skipped, 1);
  EXPECT_EQ(log.Count(cut, kTruncatedLastLine), 1);
  ASSERT_EQ(log.shown().size(), 1u);
  EXPECT_THAT(log.shown()[0],
              HasSubstr(cut + ":" + std::to_string(last_line) +
                        ": last line without a newline (truncated file?)"));
  // The streaming reader agrees.
  InputLog stream_log;
  auto stream = OpenImuCsvStream(cut, &stream_log);
  ASSERT_TRUE(stream.ok()) << stream.status().message();
  ImuSample s;
  int n = 0;
  while (true) {
    const auto more = (*stream)->Next(&s);
    ASSERT_TRUE(more.ok()) << more.status().message();
    if (!*more) break;
    ++n;
  }
  EXPECT_EQ(n, 49);
  EXPECT_EQ(stream_log.Count(cut, kTruncatedLastLine), 1);

  InputLog strict(true);
  const auto refused = ReadImuCsv(cut, &strict);
  ASSERT_FALSE(refused.ok());
  EXPECT_THAT(refused.status().message(),
              HasSubstr(cut + ":" + std::to_string(last_line) +
                        ": last line without a newline (truncated file?)"));
  EXPECT_THAT(refused.status().message(), HasSubstr("--strict_input"));
  // The complete file reads whole, with nothing skipped.
  InputLog none;
  ASSERT_TRUE(ReadImuCsv(full, &none).ok());
  EXPECT_EQ(none.Total(), 0);
}

// gnss.csv cut after "23,": the empty quality field read as "unknown" = 1.
TEST(IoTruncationTest, ProjectGnssCsvCutBeforeTheQualityIsNotReadAsQualityOne) {
  const TempDir temp_dir("bridgenav_io");
  const std::string header = "t_gps_s,lat_deg,lon_deg,h_m,num_sats,quality\n";
  const std::string path = WriteText(temp_dir.path(), "gnss.csv",
                                     header + "100,45,-73,10,12,4\n101,45,-73,10,23,");
  InputLog log;
  const auto gnss = ReadGnssCsv(path, &log);
  ASSERT_TRUE(gnss.ok()) << gnss.status().message();
  ASSERT_EQ(gnss->samples.size(), 1u);
  EXPECT_EQ(gnss->samples[0].quality, 4);
  EXPECT_EQ(log.Count(path, kTruncatedLastLine), 1);
  EXPECT_THAT(log.shown().at(0), HasSubstr(path + ":3: last line without a newline"));
  InputLog strict(true);
  EXPECT_THAT(ReadGnssCsv(path, &strict).status().message(),
              HasSubstr(path + ":3: last line without a newline"));
  // Trajectory CSV and KF-GINS text share the rule.
  const std::string traj = WriteText(temp_dir.path(), "ref.csv",
                                     "t_gps_s,lat_deg,lon_deg,h_m\n1,45,-73,10\n2,45,-7");
  InputLog traj_log;
  const auto ref = ReadTrajectoryCsv(traj, &traj_log);
  ASSERT_TRUE(ref.ok()) << ref.status().message();
  EXPECT_EQ(ref->size(), 1u);
  EXPECT_EQ(traj_log.Count(traj, kTruncatedLastLine), 1);
  const std::string kf =
      WriteText(temp_dir.path(), "gnss.txt",
                "100 45 -73 10 1 1 2\n101 45 -73 10 1 1 2\n102 45 -73 10 1 1");
  InputLog kf_log;
  const auto kfg = ReadKfGinsGnss(kf, 2000, &kf_log);
  ASSERT_TRUE(kfg.ok()) << kfg.status().message();
  EXPECT_EQ(kfg->samples.size(), 2u);
  EXPECT_EQ(kf_log.Count(kf, kTruncatedLastLine), 1);
}

// Only data lines count: a comment or blank line ending the file is no sign of
// a cut record.
TEST(IoTruncationTest, CommentOrBlankLastLineWithoutNewlineIsNotASkip) {
  const TempDir temp_dir("bridgenav_io");
  const std::string path =
      WriteText(temp_dir.path(), "gnss.csv",
                "t_gps_s,lat_deg,lon_deg,h_m\n100,45,-73,10\n101,45,-73,10\n# end");
  InputLog log;
  const auto gnss = ReadGnssCsv(path, &log);
  ASSERT_TRUE(gnss.ok()) << gnss.status().message();
  EXPECT_EQ(gnss->samples.size(), 2u);
  EXPECT_EQ(log.Total(), 0);
}

}  // namespace
}  // namespace bridgenav::io
