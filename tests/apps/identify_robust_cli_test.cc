// Issue 10, defect 6: `bridgenav identify` on records it cannot identify
// well (too short, rate changing mid-way, duplicates), flag combinations
// that were refused, and outputs that were checked only after the work.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/noise_model.h"
#include "tests/apps/cli_runner.h"
#include "tests/test_util/files.h"

namespace {

using ::bridgenav::testing::ReadText;

namespace fs = std::filesystem;

using bridgenav::testing::CliResult;
using bridgenav::testing::RunCli;
using ::testing::HasSubstr;
using ::testing::Not;

class IdentifyRobustCliTest : public bridgenav::testing::TempDirTest {
 protected:
  // A simulated static record of `seconds` at 200 Hz (absolute GPS time stamps).
  std::string Simulate(int seconds) const {
    const std::string dir = Path("sim" + std::to_string(seconds));
    const CliResult r = RunCli("simulate --scenario static --seed 3 --duration_s " +
                               std::to_string(seconds) + " --out " + dir);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return dir + "/imu.csv";
  }
  // Rate-form rows "t,0,0,0,0,0,9.8" at the given times.
  std::string WriteRates(const std::string& name, const std::vector<double>& t) const {
    std::ofstream out(Path(name));
    out << "t_gps_s,gyro_x_radps,gyro_y_radps,gyro_z_radps,acc_x_mps2,acc_y_mps2,acc_z_"
           "mps2\n";
    for (size_t k = 0; k < t.size(); ++k) {
      char row[160];
      std::snprintf(row, sizeof(row), "%.4f,%.6f,0,0,0,0,9.8\n", t[k],
                    1e-4 * ((k * 7919) % 13));
      out << row;
    }
    return Path(name);
  }
};

// A 10 s record: the 1GMP is not identifiable, so identify warns, says why,
// and marks the noise model (comments, so the file stays readable); the rate
// is 200 Hz, not 199.995 (the median of time-stamp differences quantised to
// 0.24 us at 1.4e9 s).
TEST_F(IdentifyRobustCliTest, ShortRecordWarnsAndMarksTheNoiseModel) {
  const std::string imu = Simulate(10);
  const CliResult r =
      RunCli("identify --imu " + imu + " --methods ml --out " + Path("m.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("2000 samples at 200 Hz (10 s)"));
  EXPECT_THAT(r.output, HasSubstr("warning: identify: "));
  EXPECT_THAT(r.output, HasSubstr("correlation times"));
  EXPECT_THAT(r.output, HasSubstr("AR(1) asymptotics"));
  const std::string yaml = ReadText(Path("m.yaml"));
  EXPECT_THAT(yaml, HasSubstr("# warning: "));
  EXPECT_THAT(yaml, HasSubstr("\nrate_hz: 200\n"));
  const auto model = bridgenav::ReadNoiseModel(Path("m.yaml"));
  ASSERT_TRUE(model.ok()) << model.status().message();
  EXPECT_EQ(model->rate_hz, 200.0);
}

// 200 Hz, then 100 Hz: a rate change is an error at its line, not 199 gaps.
TEST_F(IdentifyRobustCliTest, RateChangeIsAnErrorNamingTheLine) {
  std::vector<double> t;
  for (int k = 0; k < 300; ++k) t.push_back(100.0 + 0.005 * k);
  for (int k = 1; k <= 200; ++k) t.push_back(t[299] + 0.01 * k);
  const std::string csv = WriteRates("rate_change.csv", t);
  const CliResult r =
      RunCli("identify --imu " + csv + " --methods allan --out " + Path("m.yaml"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  // Header line 1, row k at line k + 2: the first 10 ms interval ends at row 300.
  EXPECT_THAT(r.output,
              HasSubstr(csv + ":302: field 'time': the sampling interval changes here "
                              "(200 of 500 intervals"));
  EXPECT_FALSE(fs::exists(Path("m.yaml")));
}

// Dropped rows are reported with their lines and counted.
TEST_F(IdentifyRobustCliTest, DroppedRowsAreReported) {
  std::vector<double> t;
  for (int k = 0; k < 2000; ++k) t.push_back(100.0 + 0.005 * k);
  t.insert(t.begin() + 50, t[49]);   // duplicate at line 52
  t.insert(t.begin() + 100, t[90]);  // out of order at line 102
  const std::string csv = WriteRates("drops.csv", t);
  const CliResult r = RunCli("identify --imu " + csv + " --methods allan");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output,
              HasSubstr("warning: " + csv +
                        ":52: field 'time': IMU row with the time of the previous row "
                        "dropped"));
  EXPECT_THAT(r.output, HasSubstr("warning: " + csv +
                                  ":102: field 'time': IMU row before the previous"));
  EXPECT_THAT(r.output, HasSubstr("1 duplicate and 1 out-of-order rows dropped"));
  const CliResult strict =
      RunCli("identify --strict_input --imu " + csv + " --methods allan");
  EXPECT_EQ(strict.exit_code, 1) << strict.output;
  EXPECT_THAT(strict.output, HasSubstr(csv + ":52: field 'time'"));
}

// --rate with a time column: checked against the stamps (it was refused even
// when it agreed, with the message naming the field 'format').
TEST_F(IdentifyRobustCliTest, RateWithATimeColumnIsCheckedNotRefused) {
  std::vector<double> t;
  for (int k = 0; k < 2000; ++k) t.push_back(100.0 + 0.005 * k);
  const std::string csv = WriteRates("cols.csv", t);
  const std::string base = "identify --imu " + csv +
                           " --format columns --columns_time 0 --columns_gyro 1,2,3 "
                           "--columns_acc 4,5,6 --columns_gyro_unit rad_per_s "
                           "--columns_acc_unit mps2 --methods allan";
  const CliResult agree = RunCli(base + " --rate 200");
  EXPECT_EQ(agree.exit_code, 0) << agree.output;
  EXPECT_THAT(agree.output, HasSubstr("2000 samples at 200 Hz"));
  const CliResult disagree = RunCli(base + " --rate 100");
  EXPECT_EQ(disagree.exit_code, 1) << disagree.output;
  EXPECT_THAT(disagree.output,
              HasSubstr("field 'rate': 100 Hz disagrees with the record's 200 Hz"));
  EXPECT_THAT(disagree.output, Not(HasSubstr("field 'format'")));
}

// `--methods allan --out` failed ("no method found a 1GMP on every axis")
// when the Allan fit of one axis had no correlated term; that axis now gets
// none in the model, with a warning.
TEST_F(IdentifyRobustCliTest, AllanOnlyNoiseModelWithoutCorrelatedTermOnSomeAxis) {
  const std::string imu = Simulate(200);
  const CliResult r =
      RunCli("identify --imu " + imu + " --methods allan --out " + Path("allan.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, Not(HasSubstr("no method found")));
  EXPECT_THAT(r.output, HasSubstr("noise model 1GMP from allan"));
  const auto model = bridgenav::ReadNoiseModel(Path("allan.yaml"));
  ASSERT_TRUE(model.ok()) << model.status().message();
  // Seed 3, 200 s: the Allan fit of gyro x has no 1GMP term (sigma 0, beta 0).
  // Since the robust fit (issue 8: terms by significance, Tc <= tau_max / 2)
  // no gyro keeps one on this 200 s record (their true long Tc is 800-1700 s);
  // accelerometer x does.
  EXPECT_EQ(model->gyro[0].gm_sigma, 0.0);
  EXPECT_EQ(model->gyro[0].gm_beta_per_s, 0.0);
  EXPECT_GT(model->accel[0].gm_sigma, 0.0);
  EXPECT_THAT(r.output, HasSubstr("Gyr x 1GMP (allan): no correlated term found"));
}

// A missing output directory is found before the work, not after it.
TEST_F(IdentifyRobustCliTest, MissingOutputDirectoryIsCheckedFirst) {
  std::vector<double> t;
  for (int k = 0; k < 2000; ++k) t.push_back(100.0 + 0.005 * k);
  const std::string csv = WriteRates("ok.csv", t);
  const CliResult r = RunCli("identify --imu " + csv + " --methods allan --table " +
                             Path("no_such_dir/t.md"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output,
              HasSubstr("field 'table': directory '" + Path("no_such_dir") + "' of '" +
                        Path("no_such_dir/t.md") + "' does not exist"));
  EXPECT_THAT(r.output, Not(HasSubstr("samples at")));  // nothing was read or computed
}

}  // namespace
