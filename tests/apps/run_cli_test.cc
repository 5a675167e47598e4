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
using ::testing::Not;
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
  // `simulate --scenario freeway --seed S` into Path(dir).
  CliResult SimulateFreeway(int seed, const std::string& dir) const {
    return RunCli("simulate --scenario freeway --seed " + std::to_string(seed) + " --out " +
                  Path(dir) + " --minloglevel=1");
  }
  // " --imu D/imu.csv --gnss D/gnss.csv" of a simulated drive in Path(dir).
  std::string DriveInputs(const std::string& dir) const {
    return " --imu " + Path(dir + "/imu.csv") + " --gnss " + Path(dir + "/gnss.csv");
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

// The odometer input: a broken file is named with its line and field and
// nothing is written; the odo constraint without a file is a config error.
TEST_F(RunCliTest, OdometerInputIsCheckedBeforeNavigating) {
  CliResult sim = SimulateFreeway(2, "fwo");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::string inputs = DriveInputs("fwo") + " --noise_model " +
                             Path("fwo/noise_model_true.yaml") + " --init static --minloglevel=1";
  const std::string bad = Write("odo_bad.csv",
                                "t_gps_s,speed_mps\n1206806400.1,0\n1206806400.2,fast\n");
  CliResult r = RunCli("run" + inputs + " --odometer " + bad + " --out " + Path("o.csv"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("odo_bad.csv:3"));
  EXPECT_THAT(r.output, HasSubstr("speed_mps"));
  EXPECT_FALSE(std::filesystem::exists(Path("o.csv")));
  r = RunCli("run" + inputs + " --constraints nhc,odo --out " + Path("o.csv"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("constraints.odometer_file"));
  EXPECT_FALSE(std::filesystem::exists(Path("o.csv")));
  // The simulator's own file runs (auto adds odo) and reports the scale factor.
  r = RunCli("run" + inputs + " --odometer " + Path("fwo/odometer.csv") +
             " --output_rate_hz 1 --out " + Path("o.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("constraints nhc,zupt,zaru,odo"));
  EXPECT_THAT(r.output, HasSubstr("odometer scale-factor error (at the end): +0.3"));
}

// The number just before `key` in run's summary ("319 GNSS epochs,"), -1 if
// the key is absent.
long CountBefore(const std::string& out, const std::string& key) {
  const size_t at = out.find(key);
  if (at == std::string::npos) return -1;
  const size_t start = out.rfind(' ', at - 1) + 1;
  return std::stol(out.substr(start, at - start));
}

// With the filter consistent, a 0.999 gate rejects a Poisson number of
// about 0.3 of the 319 epochs of the simulated freeway drive: at most 2
// (P(>= 3) = 0.004).
long GateRejections(const std::string& out) { return CountBefore(out, " rejected by the gate"); }

// The simulated freeway drive end to end: ekf-rw with static alignment
// writes a trajectory at the requested rate; fs (SOEKF + FIS) with
// --debug_out writes one row per GNSS epoch with its FIS scales.
TEST_F(RunCliTest, RunNavigatesASimulatedDrive) {
  CliResult sim = SimulateFreeway(1, "fw");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::string inputs = DriveInputs("fw") + " --noise_model " +
                             Path("fw/noise_model_true.yaml") +
                             " --lever_arm_m 0,0,0 --init static --minloglevel=1";
  CliResult r = RunCli("run" + inputs + " --solution ekf-rw --output_rate_hz 1 --out " +
                       Path("nav.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("static alignment over 10.0 s"));
  EXPECT_GE(GateRejections(r.output), 0);
  EXPECT_LE(GateRejections(r.output), 2);
  std::ifstream in(Path("nav.csv"));
  int rows = 0;
  std::string line;
  while (std::getline(in, line)) rows += !line.empty() && line[0] != '#' && line[0] != 't';
  // 1 Hz from the motion start (35 s) to the end of the IMU (704.3 s).
  EXPECT_NEAR(rows, 671, 2);
  // The divergence reset after the 180 s outage of the paper's filter
  // (unconstrained, the GNSS error taken as white) reaches the user as a
  // warning naming the input, not as a glog line naming the source file.
  // With the GNSS error states (the default) the same unconstrained filter
  // holds.
  const CliResult paper =
      RunCli("run" + inputs + " --solution fs --constraints none --out " + Path("fs_paper.csv") +
             " --output_rate_hz 1 --run_config " + BRIDGENAV_SOURCE_DIR +
             "/data/config/paper_filter.yaml");
  ASSERT_EQ(paper.exit_code, 0) << paper.output;
  EXPECT_THAT(paper.output,
              HasSubstr("warning: " + Path("fw/gnss.csv") + ": the filter diverged 1 time(s)"));
  EXPECT_THAT(paper.output, ::testing::Not(HasSubstr("ins_gnss_filter.cc")));
  const CliResult unconstrained = RunCli("run" + inputs + " --solution fs --constraints none --out " +
                                         Path("fs_none.csv") + " --output_rate_hz 1");
  ASSERT_EQ(unconstrained.exit_code, 0) << unconstrained.output;
  EXPECT_THAT(unconstrained.output, ::testing::Not(HasSubstr("the filter diverged")));
  r = RunCli("run" + inputs + " --solution fs --output_rate_hz 1 --out " + Path("fs.csv") +
             " --debug_out " + Path("dbg"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("fs: static alignment"));
  EXPECT_THAT(r.output, ::testing::Not(HasSubstr("the filter diverged")));
  std::ifstream dbg(Path("dbg/gnss_epochs.csv"));
  ASSERT_TRUE(dbg.good());
  int epochs = 0, off_neutral = 0;
  while (std::getline(dbg, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line.rfind("t_s,dim,accepted", 0) == 0) continue;
    ++epochs;
    // eta is column 24, mu_e column 18 (0-based); then the bias estimates
    // bg, ba and their std (12 columns).
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    ASSERT_EQ(f.size(), 37u) << line;
    EXPECT_EQ(f[1], "6");  // position and velocity at every simulated fix
    off_neutral += std::abs(std::stod(f[18]) - 1.0) > 1e-6;
  }
  // One row per 1 Hz fix after the motion start (35 s) to the end (704 s),
  // outside the 350 s of outages: 670 - 350 = 320 (+- the edge epochs).
  EXPECT_NEAR(epochs, 320, 3);
  // The FIS moves mu once its window (20 epochs) is full.
  EXPECT_GT(off_neutral, 100);
  // run's default constraints (auto: nhc,zupt,zaru) log the detected stops:
  // the freeway drive waits 5 s twice after the motion start (592.9-597.9 s
  // and 699.3-704.3 s); the detector needs half a second of evidence and the
  // flicker inside a stop is merged.
  EXPECT_THAT(r.output, HasSubstr("constraints nhc,zupt,zaru: NHC"));
  EXPECT_THAT(r.output, HasSubstr("2 stationary interval(s)"));
  std::ifstream st(Path("dbg/stationary.csv"));
  ASSERT_TRUE(st.good());
  int stops = 0;
  while (std::getline(st, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;
    ++stops;
    const double duration = std::stod(line.substr(line.rfind(',') + 1));
    EXPECT_GT(duration, 4.5) << line;
    EXPECT_LT(duration, 5.5) << line;
  }
  EXPECT_EQ(stops, 2);
}

// --outages cuts the GNSS input before the filter: the fixes inside the
// window are never offered to it (its GNSS epoch count drops by exactly the
// cut count), the per-outage table starts with the scheduled window and
// still lists the drive's own five outages; the same through --run_config
// (gnss.outages_file) and a flat --config file.
TEST_F(RunCliTest, OutageScheduleCutsTheGnssInputOnTheFly) {
  CliResult sim = SimulateFreeway(1, "fw");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::string inputs = DriveInputs("fw") + " --noise_model " +
                             Path("fw/noise_model_true.yaml") +
                             " --reference " + Path("fw/reference.csv") +
                             " --solution ekf-rw --init static --output_rate_hz 10"
                             " --minloglevel=1 --out " + Path("nav.csv");
  // 1 Hz fixes from t0; the window [40, 70) s after the first epoch holds
  // 30 of them, all open-sky fixes (the first outage starts at 80 s, its
  // 4-5 satellite ramp at 72 s) after the static alignment and the heading
  // from the course (35 s).
  const std::string schedule = Write(
      "cut.yaml", "relative_to_first_epoch: true\noutages:\n  - {start_s: 40, end_s: 70}\n");
  auto epochs = [](const std::string& out, const char* what) {
    return CountBefore(out, std::string(" GNSS ") + what);
  };
  const CliResult base = RunCli("run" + inputs);
  ASSERT_EQ(base.exit_code, 0) << base.output;
  EXPECT_GE(GateRejections(base.output), 0);
  EXPECT_LE(GateRejections(base.output), 2);
  const long base_epochs = epochs(base.output, "epochs,");
  const long base_updates = epochs(base.output, "updates");
  EXPECT_GT(base_epochs, 300);
  EXPECT_THAT(base.output, HasSubstr("| 1 | 80.0 | 30.0 |"));

  const std::string run_config = Write("run.yaml", "gnss:\n  outages_file: " + schedule + "\n");
  const std::string flat = Write("flat.yaml", "outages: " + schedule + "\n");
  for (const std::string& how :
       {" --outages " + schedule, " --run_config " + run_config, " --config " + flat}) {
    const CliResult cut = RunCli("run" + inputs + how);
    ASSERT_EQ(cut.exit_code, 0) << how << "\n" << cut.output;
    EXPECT_THAT(cut.output, HasSubstr("30 GNSS epochs cut in 1 outage windows")) << how;
    EXPECT_EQ(epochs(cut.output, "epochs,"), base_epochs - 30) << how;
    EXPECT_EQ(epochs(cut.output, "updates"), base_updates - 30) << how;
    // The scheduled window first, then the drive's own outages.
    EXPECT_THAT(cut.output, HasSubstr("| 1 | 40.0 | 30.0 |")) << how;
    EXPECT_THAT(cut.output, HasSubstr("| 2 | 80.0 | 30.0 |")) << how;
    EXPECT_THAT(cut.output, HasSubstr("| 6 | 610.0 | 30.0 |")) << how;
  }
  // A bad schedule names file, line and field; no trajectory is written.
  std::filesystem::remove(Path("nav.csv"));
  const std::string bad = Write(
      "bad.yaml", "relative_to_first_epoch: true\noutages:\n  - {start_s: 70, end_s: 40}\n");
  const CliResult r = RunCli("run" + inputs + " --outages " + bad);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr(bad + ":3: field 'outages[0].end_s'"));
  EXPECT_FALSE(std::filesystem::exists(Path("nav.csv")));
  const CliResult missing = RunCli("run" + inputs + " --outages " + Path("none.yaml"));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.output, HasSubstr("field 'gnss.outages_file': cannot open"));
}

// A two-component noise model (the simulator's noise_model_true_2gm.yaml):
// auto carries the second 1GMP as filter states and says so; false folds it
// into the 1GMP; true with a one-component model is an error before any
// output is written.
TEST_F(RunCliTest, SecondGmStatesFollowTheNoiseModel) {
  CliResult sim = SimulateFreeway(4, "fw2");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::string inputs = DriveInputs("fw2") + " --init static --constraints none" +
                             " --lever_arm_m 0,0.5,1.2 --out " + Path("nav.csv");
  const std::string two = " --noise_model " + Path("fw2/noise_model_true_2gm.yaml");
  const std::string one = " --noise_model " + Path("fw2/noise_model_true.yaml");
  const CliResult on = RunCli("run --solution fs" + inputs + two);
  ASSERT_EQ(on.exit_code, 0) << on.output;
  EXPECT_THAT(on.output, HasSubstr("second 1GMP as filter states on 6 of 6 axes"));
  const CliResult off = RunCli("run --solution fs" + inputs + two + " --run_config " +
                               Write("off.yaml", "filter:\n  second_gm_states: false\n"));
  ASSERT_EQ(off.exit_code, 0) << off.output;
  EXPECT_THAT(off.output, Not(HasSubstr("second 1GMP")));
  const CliResult rw = RunCli("run --solution ekf-rw" + inputs + two);
  ASSERT_EQ(rw.exit_code, 0) << rw.output;
  EXPECT_THAT(rw.output, Not(HasSubstr("second 1GMP")));
  std::filesystem::remove(Path("nav.csv"));
  const CliResult bad = RunCli("run --solution fs" + inputs + one + " --run_config " +
                               Write("on.yaml", "filter:\n  second_gm_states: true\n"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.output, HasSubstr("filter.second_gm_states: true needs a noise model"));
  EXPECT_FALSE(std::filesystem::exists(Path("nav.csv")));
}

}  // namespace
}  // namespace bridgenav
