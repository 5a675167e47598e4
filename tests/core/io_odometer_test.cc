// Tests of the odometer CSV reader and writer (docs/formats.md, odometer.csv).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/io/input_log.h"
#include "core/io/readers.h"
#include "tests/core/io_test_util.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav::io {
namespace {

using ::bridgenav::testing::TempDir;
using ::testing::HasSubstr;
using testing::CountFiles;
using testing::WriteText;

TEST(IoOdometerTest, RoundTripIsExact) {
  const TempDir temp_dir("bridgenav_io");
  std::vector<OdometerSample> in;
  for (int k = 0; k < 50; ++k) {
    OdometerSample s;
    s.t = 1206806400.0 + 0.1 * (k + 1);
    s.speed_mps = 12.0 * std::sin(0.1 * k) - 0.3;  // signed: reversing allowed
    s.std_mps = k % 3 == 0 ? kNaN : 0.05 + 1e-3 * k;
    in.push_back(s);
  }
  const std::string path = temp_dir.File("odometer.csv");
  ASSERT_TRUE(WriteOdometerCsv(path, in).ok());
  const auto out = ReadOdometerCsv(path);
  ASSERT_TRUE(out.ok()) << out.status().message();
  ASSERT_EQ(out->size(), in.size());
  for (size_t k = 0; k < in.size(); ++k) {
    EXPECT_EQ((*out)[k].t, in[k].t);
    EXPECT_EQ((*out)[k].speed_mps, in[k].speed_mps);
    if (std::isnan(in[k].std_mps)) {
      EXPECT_TRUE(std::isnan((*out)[k].std_mps));
    } else {
      EXPECT_EQ((*out)[k].std_mps, in[k].std_mps);
    }
  }
}

// A ticks file as another tool would write it: columns in another order,
// no std, comments, CRLF, gzip-compressed.
TEST(IoOdometerTest, TicksFileWrittenByHand) {
  const TempDir temp_dir("bridgenav_io");
  const std::string text =
      "# wheel ticks from a CAN logger\r\n"
      "ticks,t_gps_s\r\n"
      "1000,100.0\r\n"
      "1050,100.1\r\n"   // 50 ticks x 0.02 m / 0.1 s = 10 m/s
      "1050,100.3\r\n"   // standstill
      "1040,100.4\r\n";  // reversing: -2 m/s
  const std::string plain = WriteText(temp_dir.path(), "ticks.csv", text);
  const std::string gz = temp_dir.File("ticks.csv.gz");
  gzFile f = gzopen(gz.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(gzwrite(f, text.data(), static_cast<unsigned>(text.size())),
            static_cast<int>(text.size()));
  gzclose(f);
  OdometerReadOptions o;
  o.distance_per_tick_m = 0.02;
  for (const std::string& path : {plain, gz}) {
    const auto out = ReadOdometerCsv(path, o);
    ASSERT_TRUE(out.ok()) << out.status().message();
    ASSERT_EQ(out->size(), 3u);  // the first row only starts the first interval
    EXPECT_EQ((*out)[0].t, 100.1);
    EXPECT_NEAR((*out)[0].speed_mps, 10.0, 1e-9);
    EXPECT_EQ((*out)[1].speed_mps, 0.0);
    EXPECT_NEAR((*out)[2].speed_mps, -2.0, 1e-9);
    EXPECT_TRUE(std::isnan((*out)[0].std_mps));
  }
  // Without the distance per tick a ticks file cannot be read.
  const auto missing = ReadOdometerCsv(plain);
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.status().message(), HasSubstr(plain + ": field 'ticks': a ticks file needs"));
}

TEST(IoOdometerTest, MalformedInputsNameFileLineAndField) {
  const TempDir temp_dir("bridgenav_io");
  struct Case {
    std::string body, expect;
  };
  const Case cases[] = {
      {"", ": no header line"},
      {"t_gps_s,speed_mps,wheel\n1,2,3\n", ":1: field 'wheel': unknown column in header"},
      {"speed_mps\n1\n", ":1: field 't_gps_s': required column missing"},
      {"t_gps_s,speed_mps,ticks\n1,2,3\n", "exactly one of speed_mps or ticks"},
      {"t_gps_s,std_mps\n1,2\n", "exactly one of speed_mps or ticks"},
      {"t_gps_s,speed_mps\n1,2\n1,3\n", ":3: field 't_gps_s': time 1 s is not after"},
      {"t_gps_s,speed_mps\n1,2\n0.5,3\n", ":3: field 't_gps_s'"},
      {"t_gps_s,speed_mps\n1,nan\n", ":2: field 'speed_mps'"},
      {"t_gps_s,speed_mps\n1,inf\n", ":2: field 'speed_mps'"},
      {"t_gps_s,speed_mps\n1,\n", ":2: field 'speed_mps'"},
      {"t_gps_s,speed_mps\nx,1\n", ":2: field 't_gps_s': not a number"},
      {"t_gps_s,speed_mps,std_mps\n1,2,0\n", ":2: field 'std_mps': must be > 0"},
      {"t_gps_s,speed_mps,std_mps\n1,2,-1\n", ":2: field 'std_mps': must be > 0"},
      {"t_gps_s,speed_mps\n1,2,3\n", ":2: expected 2 comma-separated fields"},
      {"t_gps_s,ticks\n1,10\n2,1.5\n", ":3: field 'ticks'"},
      {"t_gps_s,ticks\n1,10\n2,\n", ":3: field 'ticks'"},
      {"t_gps_s,ticks\n1,10\n2,99999999999999999\n", ":3: field 'ticks': outside +-2^53"},
      {"t_gps_s,speed_mps,speed_mps\n1,2,3\n", ":1: field 'speed_mps': column appears twice"},
  };
  OdometerReadOptions o;
  o.distance_per_tick_m = 0.02;
  int i = 0;
  for (const Case& c : cases) {
    const std::string path =
        WriteText(temp_dir.path(), "bad" + std::to_string(i++) + ".csv", c.body);
    const auto out = ReadOdometerCsv(path, o);
    ASSERT_FALSE(out.ok()) << c.body;
    EXPECT_THAT(out.status().message(), HasSubstr(path)) << out.status().message();
    EXPECT_THAT(out.status().message(), HasSubstr(c.expect)) << out.status().message();
  }
}

TEST(IoOdometerTest, TruncatedLastLineIsSkippedAndAnErrorUnderStrict) {
  const TempDir temp_dir("bridgenav_io");
  const std::string path =
      WriteText(temp_dir.path(), "cut.csv", "t_gps_s,speed_mps\n1,2.5\n2,3.");
  InputLog log;
  const auto out = ReadOdometerCsv(path, {}, &log);
  ASSERT_TRUE(out.ok()) << out.status().message();
  EXPECT_EQ(out->size(), 1u);
  EXPECT_EQ(log.Total(path), 1);
  InputLog strict(true);
  const auto bad = ReadOdometerCsv(path, {}, &strict);
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.status().message(), HasSubstr(path + ":3:"));
}

TEST(IoOdometerTest, WriterRefusesWhatTheReaderWouldRefuseAndWritesNothing) {
  const TempDir temp_dir("bridgenav_io");
  const std::string dir = temp_dir.File("w");
  std::filesystem::create_directories(dir);
  OdometerSample a{10.0, 1.0, 0.1}, b{10.0, 2.0, 0.1}, c{11.0, kNaN, 0.1}, d{11.0, 1.0, 0.0};
  for (const auto& bad : {std::vector<OdometerSample>{a, b}, std::vector<OdometerSample>{a, c},
                          std::vector<OdometerSample>{a, d}}) {
    const Status st = WriteOdometerCsv(dir + "/odometer.csv", bad);
    ASSERT_FALSE(st.ok());
    EXPECT_THAT(st.message(), HasSubstr("sample 1 (t = "));
    EXPECT_THAT(st.message(), HasSubstr("nothing written"));
  }
  EXPECT_EQ(CountFiles(dir), 0);
}

}  // namespace
}  // namespace bridgenav::io
