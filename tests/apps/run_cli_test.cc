// End-to-end tests of `bridgenav run`'s configuration handling: the printed
// configuration reads back, flags win over --run_config, which wins over the
// defaults, and configuration errors name file:line:key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <vector>
#include <iterator>
#include <string>

#include "core/run_config.h"
#include "tests/apps/cli_runner.h"

namespace bridgenav {
namespace {

using testing::CliResult;
using ::testing::HasSubstr;
using testing::RunCli;

class RunCliTest : public testing::TempDirTest {
 protected:
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(Path(name)) << text;
    return Path(name);
  }
  // Runs with --print_config into printed.yaml (RunCli adds 2>&1, so stderr
  // lands there too: a clean run must print nothing but the YAML).
  CliResult PrintConfig(const std::string& args) const {
    CliResult r = RunCli(args + " --print_config >" + Path("printed.yaml"));
    std::ifstream in(Path("printed.yaml"));
    r.output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return r;
  }
  StatusOr<RunConfig> ReadBack(const CliResult&) const {
    return ReadRunConfig(Path("printed.yaml"));
  }
};

TEST_F(RunCliTest, PrintedConfigReadsBackAndEqualsTheConfig) {
  const std::string cfg =
      Write("run.yaml",
            "filter:\n  solution: soekf-gm\n  gating_probability: 0.99\n"
            "smoother:\n  t_pre_s: 12.5\n  linear_solver: dense_schur\n"
            "sensor:\n  imu_time_offset_s: 0.1\n");
  const CliResult r = PrintConfig("run --run_config " + cfg);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const StatusOr<RunConfig> printed = ReadBack(r);
  ASSERT_TRUE(printed.ok()) << printed.status().message() << "\n" << r.output;
  const StatusOr<RunConfig> file = ReadRunConfig(cfg);
  ASSERT_TRUE(file.ok()) << file.status().message();
  EXPECT_TRUE(*printed == *file) << r.output;
  EXPECT_EQ(printed->smoother.linear_solver, LinearSolver::kDenseSchur);
  EXPECT_EQ(printed->sensor.imu_time_offset_s, 0.1);
}

TEST_F(RunCliTest, DefaultsArePrintedWithoutAnyFile) {
  const CliResult r = PrintConfig("run");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const StatusOr<RunConfig> printed = ReadBack(r);
  ASSERT_TRUE(printed.ok()) << printed.status().message();
  EXPECT_TRUE(*printed == RunConfig{}) << r.output;
}

TEST_F(RunCliTest, LeverArmFlagShowsInThePrintedConfigAndWinsOverTheFile) {
  const std::string cfg = Write("run.yaml",
                                "sensor:\n  lever_arm_m: [1, 2, 3]\n"
                                "filter:\n  solution: ekf\n");
  const CliResult r = PrintConfig("run --run_config " + cfg +
                                  " --lever_arm_m 0.1,0.2,1.5 --solution ekf-rw");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("lever_arm_m: [0.1, 0.2, 1.5]"));
  const StatusOr<RunConfig> printed = ReadBack(r);
  ASSERT_TRUE(printed.ok()) << printed.status().message();
  EXPECT_EQ(printed->sensor.lever_arm_m, (std::array<double, 3>{0.1, 0.2, 1.5}));
  EXPECT_EQ(printed->filter.solution, Solution::kEkfRw);
}

TEST_F(RunCliTest, FlatConfigFileWinsOverRunConfigAndLosesToTheCommandLine) {
  const std::string nested = Write("run.yaml",
                                   "output:\n  rate_hz: 1\n"
                                   "init:\n  mode: static\n");
  const std::string flat = Write("flat.yaml",
                                 "output_rate_hz: 5\ninit: moving\n"
                                 "lever_arm_m: [0, 0.5, 1]\n");
  const CliResult r = PrintConfig("run --run_config " + nested + " --config " + flat +
                                  " --init reference --reference ref.csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const StatusOr<RunConfig> printed = ReadBack(r);
  ASSERT_TRUE(printed.ok()) << printed.status().message();
  EXPECT_EQ(printed->output.rate_hz, 5.0);              // flat file over --run_config
  EXPECT_EQ(printed->init.mode, InitMode::kReference);  // command line over flat file
  EXPECT_EQ(printed->init.reference_file, "ref.csv");
  EXPECT_EQ(printed->sensor.lever_arm_m, (std::array<double, 3>{0.0, 0.5, 1.0}));
}

TEST_F(RunCliTest, UnknownKeyInRunConfigExitsNonZeroWithFileLine) {
  const std::string cfg =
      Write("bad.yaml", "smoother:\n  t_pre_s: 30\n  node_spacing: 1\n");
  const CliResult r = RunCli("run --print_config --run_config " + cfg);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output,
              HasSubstr(cfg + ":3: field 'smoother.node_spacing': unknown key"));
}

TEST_F(RunCliTest, BadFlagValuesExitNonZeroNamingTheFlag) {
  CliResult r = RunCli("run --print_config --lever_arm_m 0.1,0.2");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("lever_arm_m"));
  r = RunCli("run --print_config --solution kalman");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("field 'solution'"));
  r = RunCli("run --print_config --init reference");  // no reference file
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.output, HasSubstr("init.reference_file"));
}

TEST_F(RunCliTest, ExampleConfigIsAccepted) {
  const CliResult r = PrintConfig(std::string("run --run_config ") +
                                  BRIDGENAV_SOURCE_DIR + "/data/config/run_example.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const StatusOr<RunConfig> printed = ReadBack(r);
  ASSERT_TRUE(printed.ok()) << printed.status().message();
  EXPECT_TRUE(*printed == RunConfig{});
}

TEST_F(RunCliTest, RunChecksInputsBeforeNavigating) {
  CliResult r = RunCli("run --gnss g.csv --noise_model nm.yaml --out " + Path("t.csv"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("field 'imu.file': required (--imu)"));
  r = RunCli("run --imu " + Path("nope.csv") +
             " --gnss g.csv --noise_model nm.yaml --out t.csv");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("cannot open '" + Path("nope.csv") + "'"));
  // Malformed inputs: the first bad file is named, no output is left.
  r = RunCli("run --imu " + Write("imu.csv", "x\n") + " --gnss " + Write("g.csv", "x\n") +
             " --noise_model " + Write("nm.yaml", "x\n") + " --out " + Path("t.csv"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("nm.yaml"));
  EXPECT_FALSE(std::filesystem::exists(Path("t.csv")));
}

// The simulated freeway drive end to end: ekf-rw with static alignment
// writes a trajectory at the requested rate; fs (SOEKF + FIS) with
// --debug_out writes one row per GNSS epoch with its FIS scales.
TEST_F(RunCliTest, RunNavigatesASimulatedDrive) {
  CliResult sim = RunCli("simulate --scenario freeway --seed 1 --out " + Path("fw") +
                         " --minloglevel=1");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::string inputs = " --imu " + Path("fw/imu.csv") + " --gnss " + Path("fw/gnss.csv") +
                             " --noise_model " + Path("fw/noise_model_true.yaml") +
                             " --lever_arm_m 0,0,0 --init static --minloglevel=1";
  CliResult r = RunCli("run" + inputs + " --solution ekf-rw --output_rate_hz 1 --out " +
                       Path("nav.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("static alignment over 10.0 s"));
  EXPECT_THAT(r.output, HasSubstr("0 rejected by the gate"));
  std::ifstream in(Path("nav.csv"));
  int rows = 0;
  std::string line;
  while (std::getline(in, line)) rows += !line.empty() && line[0] != '#' && line[0] != 't';
  // 1 Hz from the motion start (35 s) to the end of the IMU (704.3 s).
  EXPECT_NEAR(rows, 671, 2);
  r = RunCli("run" + inputs + " --solution fs --output_rate_hz 1 --out " + Path("fs.csv") +
             " --debug_out " + Path("dbg"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("fs: static alignment"));
  std::ifstream dbg(Path("dbg/gnss_epochs.csv"));
  ASSERT_TRUE(dbg.good());
  int epochs = 0, off_neutral = 0;
  while (std::getline(dbg, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line.rfind("t_s,dim,accepted", 0) == 0) continue;
    ++epochs;
    // The last column is eta; mu_e is column 18 (0-based).
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    ASSERT_EQ(f.size(), 25u) << line;
    EXPECT_EQ(f[1], "6");  // position and velocity at every simulated fix
    off_neutral += std::abs(std::stod(f[18]) - 1.0) > 1e-6;
  }
  // One row per 1 Hz fix after the motion start (35 s) to the end (704 s),
  // outside the 350 s of outages: 670 - 350 = 320 (+- the edge epochs).
  EXPECT_NEAR(epochs, 320, 3);
  // The FIS moves mu once its window (20 epochs) is full.
  EXPECT_GT(off_neutral, 100);
}

}  // namespace
}  // namespace bridgenav
