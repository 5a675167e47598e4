// Issue 10 (robustness), end to end through the `bridgenav` binary: damaged
// input is skipped with a warning naming file and line and counted in the
// summary, or refused under --strict_input with a non-zero exit and no output.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/apps/cli_runner.h"

namespace {

namespace fs = std::filesystem;

using bridgenav::testing::CliResult;
using bridgenav::testing::RunCli;
using ::testing::HasSubstr;
using ::testing::Not;

class RobustInputCliTest : public bridgenav::testing::TempDirTest {
 protected:
  std::string Write(const std::string& name, const std::string& content) const {
    std::ofstream(Path(name), std::ios::binary) << content;
    return Path(name);
  }
};

// A NovAtel ASCII record "#<content>*crc" (CRC-32, reflected 0xEDB88320, init 0).
std::string NovatelRecord(const std::string& content) {
  uint32_t crc = 0;
  for (unsigned char c : content) {
    uint32_t v = (crc ^ c) & 0xFFu;
    for (int j = 0; j < 8; ++j) v = (v & 1u) ? (v >> 1) ^ 0xEDB88320u : v >> 1;
    crc = ((crc >> 8) & 0x00FFFFFFu) ^ v;
  }
  char buf[16];
  std::snprintf(buf, sizeof(buf), "*%08x", crc);
  return "#" + content + buf + "\r\n";
}

std::string Inspva(double sow) {
  char body[512];
  std::snprintf(body, sizeof(body),
                "INSPVAA,COM1,0,31.0,FINESTEERING,1695,%.3f,02040000,5615,1541;1695,%.3f,"
                "51.116827527,-114.037738908,401.191547167,1.5,2.5,-0.25,0.1,0.2,30.0,"
                "INS_SOLUTION_GOOD",
                sow, sow);
  return NovatelRecord(body);
}

// Defect 2: a wrong CRC, a record cut mid-line and a garbage line between
// records vanished with exit 0 and no message.
TEST_F(RobustInputCliTest, NovatelDropsAreWarnedCountedAndRefusedWhenStrict) {
  std::string text;
  for (int k = 0; k < 4; ++k) text += Inspva(100.0 + k);  // lines 1-4
  std::string bad = Inspva(104.0);
  bad[60] = bad[60] == '1' ? '2' : '1';
  text += bad;                                   // line 5: wrong CRC
  text += Inspva(105.0).substr(0, 80) + "\r\n";  // line 6: cut mid-line
  text += "%% noise \x03\r\n";                   // line 7: not a record
  text += "garbage between records\r\n";         // line 8
  text += Inspva(106.0);                         // line 9
  const std::string asc = Write("span.asc", text);

  const CliResult ok = RunCli("convert --reference " + asc + " --out " + Path("out"));
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_THAT(ok.output, HasSubstr("warning: " + asc + ":5: field 'INSPVAA crc': wrong CRC"));
  EXPECT_THAT(ok.output, HasSubstr("warning: " + asc + ":6: field 'INSPVAA crc': record without"));
  EXPECT_THAT(ok.output,
              HasSubstr("warning: " + asc + ":7: not a NovAtel ASCII log line: '%% noise ?'"));
  EXPECT_THAT(ok.output, HasSubstr("warning: " + asc + ":8: not a NovAtel ASCII log line"));
  EXPECT_THAT(ok.output, HasSubstr("reference: 5 epochs; 4 damaged input line(s) skipped (1 "
                                   "wrong CRC, 1 record without '*' and CRC (cut mid-line?), 2 "
                                   "not a NovAtel ASCII log line)"));
  EXPECT_THAT(ok.output, HasSubstr("warning: " + asc + ": skipped 4 line(s)"));
  EXPECT_THAT(ok.output, Not(HasSubstr("novatel.cc")));  // no glog line

  const CliResult strict =
      RunCli("convert --strict_input --reference " + asc + " --out " + Path("strict"));
  EXPECT_EQ(strict.exit_code, 1) << strict.output;
  EXPECT_THAT(strict.output,
              HasSubstr(asc + ":5: field 'INSPVAA crc': wrong CRC: *"));
  EXPECT_THAT(strict.output, HasSubstr("--strict_input"));
  EXPECT_FALSE(fs::exists(Path("strict")));
}

// Defect 3 on the real file: a copy of imu_1934.csv without its last 3
// bytes ("810496\n" -> "8104") aborted with "counter does not advance".
TEST_F(RobustInputCliTest, TruncatedDrive0708CopyLosesOnlyItsLastLine) {
  const std::string d = BRIDGENAV_SHARED_DATA_DIR "/drive_0708/";
  if (!fs::exists(d + "imu_1934.csv")) GTEST_SKIP() << "drive_0708 absent: " << d;
  std::ifstream in(d + "imu_1934.csv", std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(text.size(), 3u);
  const std::string csv = Write("imu.csv", text.substr(0, text.size() - 3));
  fs::copy_file(d + "imu_1934.csv.tag", Path("imu.csv.tag"));
  const CliResult r =
      RunCli("convert --imu " + csv + " --format drive0708 --out " + Path("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("imu: 54859 samples"));
  EXPECT_THAT(r.output, HasSubstr("1 partial lines"));
  EXPECT_THAT(r.output,
              HasSubstr("warning: " + csv + ":54860: last line without a newline (truncated "
                        "file?): '0.108,0.022,1.010,-0.229,0.465,0.099,8104'"));
  const CliResult strict = RunCli("convert --strict_input --imu " + csv +
                                  " --format drive0708 --out " + Path("strict"));
  EXPECT_EQ(strict.exit_code, 1) << strict.output;
  EXPECT_THAT(strict.output, HasSubstr(csv + ":54860: last line without a newline"));
  EXPECT_FALSE(fs::exists(Path("strict")));
}

}  // namespace
