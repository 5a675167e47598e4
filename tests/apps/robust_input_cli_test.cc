// Issue 10 (robustness), end to end through the `bridgenav` binary: damaged
// input is skipped with a warning naming file and line and counted in the
// summary, or refused under --strict_input with a non-zero exit and no output.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/apps/cli_runner.h"
#include "tests/test_util/files.h"
#include "tests/test_util/novatel_text.h"

namespace {

using ::bridgenav::testing::ReadText;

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

// A NovAtel ASCII record "#<content>*crc".
std::string NovatelRecord(const std::string& content) {
  return bridgenav::testing::NovatelWithCrc("#", content);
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
  EXPECT_THAT(ok.output,
              HasSubstr("warning: " + asc + ":5: field 'INSPVAA crc': wrong CRC"));
  EXPECT_THAT(ok.output,
              HasSubstr("warning: " + asc + ":6: field 'INSPVAA crc': record without"));
  EXPECT_THAT(ok.output, HasSubstr("warning: " + asc +
                                   ":7: not a NovAtel ASCII log line: '%% noise ?'"));
  EXPECT_THAT(ok.output,
              HasSubstr("warning: " + asc + ":8: not a NovAtel ASCII log line"));
  EXPECT_THAT(ok.output,
              HasSubstr("reference: 5 epochs; 4 damaged input line(s) skipped (1 "
                        "wrong CRC, 1 record without '*' and CRC (cut mid-line?), 2 "
                        "not a NovAtel ASCII log line)"));
  EXPECT_THAT(ok.output, HasSubstr("warning: " + asc + ": skipped 4 line(s)"));
  EXPECT_THAT(ok.output, Not(HasSubstr("novatel.cc")));  // no glog line

  const CliResult strict =
      RunCli("convert --strict_input --reference " + asc + " --out " + Path("strict"));
  EXPECT_EQ(strict.exit_code, 1) << strict.output;
  EXPECT_THAT(strict.output, HasSubstr(asc + ":5: field 'INSPVAA crc': wrong CRC: *"));
  EXPECT_THAT(strict.output, HasSubstr("--strict_input"));
  EXPECT_FALSE(fs::exists(Path("strict")));
}

// Defect 3 on the real file: a copy of imu_1934.csv without its last 3
// bytes ("810496\n" -> "8104") aborted with "counter does not advance".
TEST_F(RobustInputCliTest, TruncatedDrive0708CopyLosesOnlyItsLastLine) {
  const std::string d = BRIDGENAV_SHARED_DATA_DIR "/drive_0708/";
  if (!fs::exists(d + "imu_1934.csv")) GTEST_SKIP() << "drive_0708 absent: " << d;
  std::ifstream in(d + "imu_1934.csv", std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)),
                   std::istreambuf_iterator<char>());
  ASSERT_GT(text.size(), 3u);
  const std::string csv = Write("imu.csv", text.substr(0, text.size() - 3));
  fs::copy_file(d + "imu_1934.csv.tag", Path("imu.csv.tag"));
  const CliResult r =
      RunCli("convert --imu " + csv + " --format drive0708 --out " + Path("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("imu: 54859 samples"));
  EXPECT_THAT(r.output, HasSubstr("1 partial lines"));
  EXPECT_THAT(r.output, HasSubstr("warning: " + csv +
                                  ":54860: last line without a newline (truncated "
                                  "file?): '0.108,0.022,1.010,-0.229,0.465,0.099,8104'"));
  const CliResult strict = RunCli("convert --strict_input --imu " + csv +
                                  " --format drive0708 --out " + Path("strict"));
  EXPECT_EQ(strict.exit_code, 1) << strict.output;
  EXPECT_THAT(strict.output, HasSubstr(csv + ":54860: last line without a newline"));
  EXPECT_FALSE(fs::exists(Path("strict")));
}

// Defect 5: a generic column file (GPS seconds of week, rad/s, m/s^2, a
// forward-right-down sensor, time at the start of each interval) needed a
// hand-written script; now convert and freeins take it with flags.
TEST_F(RobustInputCliTest, ConvertAndFreeinsReadAnFrdColumnFileWithSecondsOfWeek) {
  std::string text = "# sow,gx,gy,gz [rad/s],ax,ay,az [m/s^2], FRD\n";
  for (int k = 0; k < 400; ++k) {
    char row[160];
    std::snprintf(row, sizeof(row), "%.3f,0.01,0.02,0.03,0.5,0.25,-9.8\n",
                  345600.0 + 0.005 * k);
    text += row;
  }
  const std::string csv = Write("frd.csv", text);
  const std::string flags =
      " --imu " + csv +
      " --format columns --columns_time 0 --columns_gyro 1,2,3 "
      "--columns_acc 4,5,6 --columns_gyro_unit rad_per_s "
      "--columns_acc_unit mps2 --gps_week 2370 --imu_time_tag start "
      "--imu_axes y,x,-z";
  const CliResult r = RunCli("convert" + flags + " --out " + Path("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Week 2370, 345600.005 s (start 345600 + one 5 ms interval) = 2025/06/12 00:00:00.005.
  EXPECT_THAT(r.output, HasSubstr("imu: 400 samples 2025/06/12 00:00:00.005"));
  std::ifstream in(Path("out") + "/imu.csv");
  std::string line, first_row;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#' && line[0] != 't') {
      first_row = line;
      break;
    }
  }
  // t = GPS seconds of week 2370 + 345600.005; RFU increments over 5 ms:
  // dtheta = (0.02, 0.01, -0.03) * 0.005, dvel = (0.25, 0.5, 9.8) * 0.005 (dt from
  // absolute GPS time stamps, which resolve 0.24 us: relative tolerance 1e-4).
  EXPECT_EQ(first_row.substr(0, 14), "1433721600.005") << first_row;
  std::vector<double> v;
  std::stringstream fields(first_row);
  for (std::string f; std::getline(fields, f, ',');) v.push_back(std::stod(f));
  ASSERT_EQ(v.size(), 8u) << first_row;
  const double expected[8] = {0, 0.005, 1e-4, 5e-5, -1.5e-4, 1.25e-3, 2.5e-3, 0.049};
  for (int i = 1; i < 8; ++i)
    EXPECT_NEAR(v[i], expected[i], 1e-4 * std::abs(expected[i])) << i;

  // A mirror mapping is refused, naming the flag; so is --imu_axes on the project CSV.
  CliResult bad = RunCli("convert" + flags + " --imu_axes x,y,-z --out " + Path("bad"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.output, HasSubstr("field 'imu_axes': 'x,y,-z' is a mirror image"));
  EXPECT_FALSE(fs::exists(Path("bad")));
  bad = RunCli("convert --imu " + Path("out") + "/imu.csv --imu_axes y,x,-z --out " +
               Path("b2"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.output,
              HasSubstr("field 'imu_axes': applies to imu formats columns and adis16405 "
                        "only"));

  // freeins on the same flags: the IMU is read by the same code.
  const std::string ref = Write(
      "ref.csv",
      "t_gps_s,lat_deg,lon_deg,h_m,ve_mps,vn_mps,vu_mps,roll_deg,pitch_deg,heading_deg\n"
      "1433721600.005,45,-73,10,0,0,0,0,0,0\n1433721602,45,-73,10,0,0,0,0,0,0\n");
  const CliResult f = RunCli("freeins" + flags + " --reference " + ref);
  EXPECT_EQ(f.exit_code, 0) << f.output;
}

// Defect 8 without the shared data: a reference without attitude cannot
// become truth.nav; the message names out/truth.nav (not the staging
// directory) and neither the files nor the new directory are left.
TEST_F(RobustInputCliTest, FailedConvertNamesTheFinalPathAndLeavesNoDirectory) {
  const std::string ref =
      Write("ref.csv", "t_gps_s,lat_deg,lon_deg,h_m\n100,45,-73,10\n101,45,-73,10\n");
  const std::string out = Path("new/deeper");
  const CliResult r = RunCli("convert --reference " + ref + " --to_kfgins --out " + out);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr(out + "/truth.nav"));
  EXPECT_THAT(r.output, Not(HasSubstr(".staging")));
  EXPECT_FALSE(fs::exists(Path("new")));
  // An existing directory is kept, and stays as it was.
  fs::create_directories(Path("kept"));
  const CliResult again =
      RunCli("convert --reference " + ref + " --to_kfgins --out " + Path("kept"));
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_TRUE(fs::is_directory(Path("kept")));
  EXPECT_TRUE(fs::is_empty(Path("kept")));
}

std::string NmeaSentence(const std::string& body) {
  unsigned char x = 0;
  for (char c : body) x ^= static_cast<unsigned char>(c);
  char buf[8];
  std::snprintf(buf, sizeof(buf), "*%02X", x);
  return "$" + body + buf + "\r\n";
}

// Defect 9: warnings looked like "W20261218 04:26:54.552709 24431 nmea.cc:429]
// gnss.nmea: skipped 1 NMEA line(s) ..." (no line, the tool's source file).
// Now "warning: file:line: ...", the first 3 per cause and then a total; a
// non-NMEA line is counted too. glog stays for --v diagnostics.
TEST_F(RobustInputCliTest, WarningsNameTheInputLineNotTheSourceFile) {
  std::string text;
  for (int k = 0; k < 12; ++k) {
    char t[16];
    std::snprintf(t, sizeof(t), "1010%02d.00", k);
    text += NmeaSentence(std::string("GPRMC,") + t +
                         ",A,4530.0000,N,07330.0000,W,0.1,,080725,,,A");
    std::string gga = NmeaSentence(std::string("GPGGA,") + t +
                                   ",4530.0000,N,07330.0000,W,1,07,1.1,20.0,M,-30.0,M,,");
    if (k >= 2 && k < 7) gga[gga.size() - 4] ^= 1;  // 5 wrong checksums (lines 6, 8, ...)
    text += gga;
  }
  text += "u-center console line\r\n";  // line 25
  const std::string nmea = Write("gnss.nmea", text);
  const CliResult r = RunCli("convert --gnss " + nmea + " --out " + Path("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("warning: " + nmea +
                                  ":6: field 'checksum': wrong or missing "
                                  "checksum: '$GPGGA,101002.00"));
  EXPECT_THAT(r.output, HasSubstr("warning: " + nmea + ":10: field 'checksum'"));
  EXPECT_THAT(r.output,
              Not(HasSubstr(nmea + ":12: field 'checksum'")));  // only the first 3
  EXPECT_THAT(r.output, HasSubstr("warning: " + nmea +
                                  ":25: not an NMEA sentence (no '$'): "
                                  "'u-center console line'"));
  EXPECT_THAT(r.output, HasSubstr("warning: " + nmea +
                                  ": skipped 6 line(s): 5 wrong or missing "
                                  "checksum, 1 not an NMEA sentence (no '$')"));
  EXPECT_THAT(r.output, HasSubstr("gnss: 7 epochs"));
  EXPECT_THAT(r.output, Not(HasSubstr("nmea.cc")));
  EXPECT_THAT(r.output, Not(HasSubstr("] ")));  // no glog prefix "W2026... file.cc:N] "
  // The simulator's progress lines are --v diagnostics now.
  const CliResult sim =
      RunCli("simulate --scenario static --duration_s 2 --out " + Path("sim"));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  EXPECT_THAT(sim.output, Not(HasSubstr("simulation.cc")));
  EXPECT_THAT(sim.output, Not(HasSubstr("cmd_simulate.cc")));
}

// Keeps the data lines of a CSV whose t_gps_s (first field) is in [t_min, t_max].
std::string FilterByTime(const std::string& text, double t_min, double t_max) {
  std::stringstream in(text);
  std::string out, line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') {
      out += line + "\n";
      continue;
    }
    const double t = std::stod(line.substr(0, line.find(',')));
    if (t >= t_min && t <= t_max) out += line + "\n";
  }
  return out;
}

// The freeins line that starts with `first_word`, split on blanks.
std::vector<std::string> TableRow(const std::string& output,
                                  const std::string& first_word) {
  std::stringstream in(output);
  for (std::string line; std::getline(in, line);) {
    std::stringstream words(line);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    if (!w.empty() && w[0] == first_word) return w;
  }
  return {};
}

// Defect 7: the outage columns were the drift accumulated since the start;
// the drift over each outage alone (free-inertial from the reference state
// at the outage start) is now printed too, and equals a freeins run whose
// reference starts at the outage start. The end row is at the last common
// epoch when the reference ends a fraction of a sample before the IMU.
TEST_F(RobustInputCliTest, FreeinsDriftOverEachOutageFromTheReferenceAtItsStart) {
  const CliResult sim =
      RunCli("simulate --scenario static --seed 5 --duration_s 30 --out " + Path("sim"));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::string imu = Path("sim") + "/imu.csv";
  const std::string ref_text = ReadText(Path("sim") + "/reference.csv");
  const std::string gnss_text = ReadText(Path("sim") + "/gnss.csv");
  // The static scenario starts at a whole GPS second t0 (first reference epoch).
  double t0 = 0.0;
  {
    std::stringstream in(ref_text);
    for (std::string line; std::getline(in, line);) {
      if (!line.empty() && line[0] != '#' && line[0] != 't') {
        t0 = std::stod(line.substr(0, line.find(',')));
        break;
      }
    }
  }
  // GNSS outage: no fixes in (t0 + 10, t0 + 20): outage [t0 + 11, t0 + 20].
  std::string gnss_cut;
  {
    std::stringstream a(FilterByTime(gnss_text, 0.0, t0 + 10.0)),
        b(FilterByTime(gnss_text, t0 + 20.0, 1e12));
    for (std::string l; std::getline(a, l);) gnss_cut += l + "\n";
    for (std::string l; std::getline(b, l);) {
      if (!l.empty() && l[0] != '#' && l[0] != 't') gnss_cut += l + "\n";
    }
  }
  const std::string gnss = Write("gnss_cut.csv", gnss_cut);
  // The reference ends 2 ms (less than one 5 ms IMU sample) before the IMU:
  // its last epoch (t0 + 30, static) moved to t0 + 29.998.
  std::string ref_text_cut = FilterByTime(ref_text, 0.0, t0 + 29.95);
  const std::string last = FilterByTime(ref_text, t0 + 29.99, t0 + 30.01);
  const std::string last_row = last.substr(last.find("\n", last.find("t_gps_s")) + 1);
  char t_end[32];
  std::snprintf(t_end, sizeof(t_end), "%.3f", t0 + 29.998);
  ref_text_cut += t_end + last_row.substr(last_row.find(','));
  const std::string ref = Write("ref.csv", ref_text_cut);
  const CliResult r =
      RunCli("freeins --imu " + imu + " --reference " + ref + " --gnss " + gnss);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("outage_drift_m"));
  const std::vector<std::string> row = TableRow(r.output, "1");
  ASSERT_EQ(row.size(), 6u) << r.output;
  EXPECT_EQ(row[1], "11.0");
  EXPECT_EQ(row[2], "20.0");
  const double cumulative_end = std::stod(row[4]), over_outage = std::stod(row[5]);
  EXPECT_GT(cumulative_end, over_outage) << r.output;  // 20 s of drift against 9 s
  EXPECT_GT(over_outage, 0.0);
  const std::vector<std::string> end = TableRow(r.output, "end");
  ASSERT_EQ(end.size(), 3u) << r.output;
  EXPECT_EQ(end[1], "30.0");  // 29.998 s
  EXPECT_THAT(end[2], Not(HasSubstr("nan")));

  // Independent: freeins from the reference at the outage start to its end.
  const std::string ref_outage =
      Write("ref_outage.csv", FilterByTime(ref_text, t0 + 11.0, t0 + 20.0));
  const CliResult alone = RunCli("freeins --imu " + imu + " --reference " + ref_outage);
  ASSERT_EQ(alone.exit_code, 0) << alone.output;
  const std::vector<std::string> alone_end = TableRow(alone.output, "end");
  ASSERT_EQ(alone_end.size(), 3u) << alone.output;
  EXPECT_EQ(alone_end[1], "9.0");
  EXPECT_NEAR(std::stod(alone_end[2]), over_outage, 1e-6) << alone.output << r.output;
}

}  // namespace
