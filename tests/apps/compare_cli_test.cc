// End-to-end tests of `bridgenav compare`: the tables and files on the
// simulated freeway, the same numbers as `run` + its per-outage table,
// failed solutions reported (not a crash), identical outputs whatever the
// thread count, user data, and flag errors without partial output.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "core/noise_model.h"
#include "tests/apps/cli_runner.h"
#include "tests/test_util/files.h"

namespace bridgenav {
namespace {

using ::bridgenav::testing::ReadText;
using testing::CliResult;
using ::testing::HasSubstr;
using testing::RunCli;

// Field `column` (0-based) of the runs.csv row starting with `prefix`.
std::string RunsField(const std::string& csv, const std::string& prefix, int column) {
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(prefix, 0) != 0) continue;
    std::istringstream fields(line);
    std::string f;
    for (int i = 0; i <= column; ++i) std::getline(fields, f, ',');
    return f;
  }
  return "";
}

// The rmse_h_m cell of row `row` ("1".."5", "outside") of run's table.
double RunTableRmse(const std::string& output, const std::string& row) {
  const size_t at = output.find("| " + row + " |");
  if (at == std::string::npos) return -1.0;
  std::istringstream cells(output.substr(at, output.find('\n', at) - at));
  std::string cell;
  for (int i = 0; i < 5; ++i)
    std::getline(cells, cell, '|');  // "", #, start, duration, rmse
  return std::stod(cell);
}

class CompareCliTest : public testing::TempDirTest {
 protected:
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name)) << text;
    return Path(name);
  }
};

// Freeway seed 1 with a 5 s static log, too short for LOD 8 (1000 samples):
// the identification fails, so the identified solutions (SOEKF,
// FS(BURG-ARP6)) are reported failed with its message while EKF(true) and
// EKF-RW(true) run; EKF-RW(true) has exactly the numbers of `run` with the
// same settings (lever arm of the simulated antenna, static alignment, 10 Hz).
TEST_F(CompareCliTest, FreewaySeedMatchesRunAndReportsFailedSolutions) {
  const CliResult c = RunCli(
      "compare --scenario freeway --seeds 1 --solutions "
      "soekf,fs-burg6,ekf-true,ekf-rw-true "
      "--static_duration_s 5 --threads 2 --minloglevel=2 --out " +
      Path("c"));
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_THAT(c.output, HasSubstr("## freeway, seeds 1-1"));
  EXPECT_THAT(c.output,
              HasSubstr("| solution | #1 (30 s) | #2 (180 s) | #3 (60 s) | #4 (50 s) | "
                        "#5 (30 s) | mean of outages | outside |"));
  EXPECT_THAT(c.output, HasSubstr("| SOEKF | failed (1/1) |"));
  EXPECT_THAT(c.output, HasSubstr("- SOEKF, FS(BURG-ARP6): failed on 1 of 1 seeds; first: "
                                  "seed 1: identification: field 'lod': LOD 8 exceeds"));
  EXPECT_THAT(c.output, HasSubstr("the baseline SOEKF failed on every seed"));
  for (const char* f :
       {"compare.md", "summary.csv", "runs.csv", "compare.json", "noise_models.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(Path(std::string("c/") + f))) << f;
  }
  EXPECT_THAT(c.output, HasSubstr(ReadText(Path("c/compare.md"))));  // as printed
  const std::string runs = ReadText(Path("c/runs.csv"));
  EXPECT_THAT(runs, HasSubstr("\n1,SOEKF,failed,identification: field 'lod': LOD 8"));

  const CliResult sim = RunCli("simulate --scenario freeway --seed 1 --out " +
                               Path("fw") + " --minloglevel=1");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const CliResult r = RunCli(
      "run --imu " + Path("fw/imu.csv") + " --gnss " + Path("fw/gnss.csv") +
      " --noise_model " + Path("fw/noise_model_true.yaml") + " --reference " +
      Path("fw/reference.csv") +
      " --solution ekf-rw --init static --constraints none --lever_arm_m 0,0.5,1.2"
      " --output_rate_hz 10"
      " --minloglevel=2 --out " +
      Path("nav.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const std::string row : {"1", "2", "3", "4", "5", "outside"}) {
    const double from_run = RunTableRmse(r.output, row);
    const std::string from_compare =
        RunsField(runs, "1,EKF-RW(true),ok,," + row + ",", 5);
    ASSERT_FALSE(from_compare.empty()) << row;
    // run prints mm; the same filter on the same data in memory.
    EXPECT_NEAR(std::stod(from_compare), from_run, 0.0005 + 1e-9) << row;
  }
}

// Two seeds: the tables carry t-intervals, and one or two threads give
// byte-identical files.
TEST_F(CompareCliTest, TwoSeedsAreDeterministicWhateverTheThreads) {
  const std::string args =
      "compare --scenario freeway --seeds 2 --first_seed 3 --solutions "
      "fs-ml,ekf-true,ekf-rw-true "
      "--static_duration_s 600 --minloglevel=2";
  const CliResult one = RunCli(args + " --threads 1 --out " + Path("t1"));
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const CliResult two = RunCli(args + " --threads 2 --out " + Path("t2"));
  ASSERT_EQ(two.exit_code, 0) << two.output;
  for (const char* f :
       {"compare.md", "summary.csv", "runs.csv", "compare.json", "noise_models.csv"}) {
    const std::string a = ReadText(Path(std::string("t1/") + f));
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, ReadText(Path(std::string("t2/") + f))) << f;
  }
  const std::string md = ReadText(Path("t1/compare.md"));
  EXPECT_THAT(md, HasSubstr("## freeway, seeds 3-4"));
  EXPECT_THAT(md, HasSubstr("2 seeds; cells: mean [95% t-interval of the mean]"));
  // Both EKF rows have an interval in the first outage's cell.
  EXPECT_THAT(md, ::testing::ContainsRegex(
                      "\\| EKF-RW\\(true\\) \\| [0-9.]+ \\[[-0-9.]+, [0-9.]+\\] \\|"));
  // The same runs with the percentile interval in the tables.
  const CliResult p = RunCli(args + " --interval percentile");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  EXPECT_THAT(p.output,
              HasSubstr("2 seeds; cells: mean [2.5% / 97.5% percentiles of the seeds]"));
  const std::string summary = ReadText(Path("t1/summary.csv"));
  EXPECT_THAT(summary, HasSubstr("\nEKF-RW(true),1,80,30,rmse_h_m,2,0,2,"));
  EXPECT_THAT(summary, HasSubstr("\nFS(ML),1,80,30,rmse_h_m,2,"));  // runs or fails, 2 seeds
}

// User data: the files of a simulated drive through --imu/--gnss/--reference
// with the true noise model; the identified solutions need --static_imu.
TEST_F(CompareCliTest, RunsOnUserDataAndNamesBadInputs) {
  const CliResult sim = RunCli("simulate --scenario freeway --seed 2 --out " +
                               Path("fw") + " --minloglevel=1");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::string cfg = Write("run.yaml", "init:\n  mode: static\n");
  const CliResult c =
      RunCli("compare --imu " + Path("fw/imu.csv") + " --gnss " + Path("fw/gnss.csv") +
             " --reference " + Path("fw/reference.csv") + " --true_noise_model " +
             Path("fw/noise_model_true.yaml") + " --lever_arm_m 0,0.5,1.2 --run_config " +
             cfg + " --solutions ekf-rw-true,fs-ml --minloglevel=2");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  // Outages detected in the GNSS input: the five windows of the scenario.
  EXPECT_THAT(c.output, HasSubstr("#5 610.0-640.0 s"));
  EXPECT_THAT(c.output, HasSubstr("- FS(ML): failed on 1 of 1 seeds; first: run 1: no "
                                  "static log"));
  EXPECT_THAT(c.output,
              ::testing::ContainsRegex("\\| EKF-RW\\(true\\) \\| [0-9]+\\.[0-9]+ \\|"));

  CliResult bad =
      RunCli("compare --scenario freeway --solutions ekf,kalman --out " + Path("x"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.output, HasSubstr("field 'solutions': unknown solution 'ekf'"));
  EXPECT_FALSE(std::filesystem::exists(Path("x")));
  bad = RunCli("compare --scenario static");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.output, HasSubstr("field 'scenario': expected freeway, freeway-v1 or downtown"));
  bad = RunCli("compare --imu " + Path("fw/imu.csv") + " --gnss " + Path("fw/gnss.csv") +
               " --reference " + Path("missing.csv") + " --solutions ekf-rw-true");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.output, HasSubstr(Path("missing.csv")));
}

// The identified noise models are exactly those of `bridgenav identify` on
// the same static record with the same method and LOD (one implementation):
// compare's noise_models.csv against identify's noise-model file, bit for bit.
TEST_F(CompareCliTest, IdentifiedModelsAreThoseOfIdentify) {
  CliResult r = RunCli("simulate --scenario freeway --seed 4 --out " + Path("fw") +
                       " --minloglevel=1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunCli("simulate --scenario static --duration_s 900 --seed 9 --out " + Path("st") +
             " --minloglevel=1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunCli("compare --imu " + Path("fw/imu.csv") + " --gnss " + Path("fw/gnss.csv") +
             " --reference " + Path("fw/reference.csv") + " --static_imu " +
             Path("st/imu.csv") +
             " --solutions soekf,fs-acf2,fs-burg6,fs-ml --minloglevel=2" + " --out " +
             Path("c"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = ReadText(Path("c/noise_models.csv"));
  struct Case {
    const char* id;
    const char* identify_flags;
  };
  for (const Case& c : {Case{"soekf", "--model_method ml"},
                        Case{"fs-acf2", "--model_method acf --model_lod 2"},
                        Case{"fs-burg6", "--model_method burg --model_lod 6"},
                        Case{"fs-ml", "--model_method ml"}}) {
    const std::string nm = Path(std::string(c.id) + ".yaml");
    const CliResult id = RunCli("identify --imu " + Path("st/imu.csv") + " " +
                                c.identify_flags + " --out " + nm + " --allan_csv none");
    ASSERT_EQ(id.exit_code, 0) << id.output;
    const StatusOr<ImuNoiseModel> model = ReadNoiseModel(nm);
    ASSERT_TRUE(model.ok()) << model.status().message();
    for (int sensor = 0; sensor < 2; ++sensor) {
      for (int a = 0; a < 3; ++a) {
        const AxisNoiseModel& m = sensor == 0 ? model->gyro[a] : model->accel[a];
        const std::string prefix = std::string(",") + c.id + "," +
                                   (sensor == 0 ? "gyro," : "accel,") + "xyz"[a] + ",";
        const size_t at = csv.find(prefix);
        ASSERT_NE(at, std::string::npos) << prefix << "\n" << csv;
        std::istringstream fields(csv.substr(at + prefix.size()));
        std::string white, sigma, beta, method;
        std::getline(fields, white, ',');
        std::getline(fields, sigma, ',');
        std::getline(fields, beta, ',');
        std::getline(fields, method, ',');
        EXPECT_EQ(std::stod(white), m.white_noise_density) << prefix;
        EXPECT_EQ(std::stod(sigma), m.gm_sigma) << prefix;
        EXPECT_EQ(std::stod(beta), m.gm_beta_per_s) << prefix;
        EXPECT_EQ(method, m.method) << prefix;
      }
    }
  }
}

}  // namespace
}  // namespace bridgenav
