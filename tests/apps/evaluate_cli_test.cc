// End-to-end tests of `bridgenav evaluate` on the simulated freeway drive
// (simulated once for the suite, ~0.5 s): the reference against itself has
// zero error, a copy shifted by a known offset has exactly that error, and
// bad input names the flag or the file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/geodesy.h"
#include "core/io/readers.h"
#include "tests/apps/cli_runner.h"
#include "tests/test_util/files.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav {
namespace {

using ::bridgenav::testing::ReadText;
using testing::CliResult;
using ::testing::HasSubstr;
using ::testing::Not;
using testing::RunCli;

class EvaluateCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<testing::TempDir>("bridgenav_evaluate_cli");
    const CliResult sim =
        RunCli("simulate --scenario freeway --seed 1 --out " + dir_->File("sim"));
    ASSERT_EQ(sim.exit_code, 0) << sim.output;
    // The reference moved 3 m east and 4 m north: 5 m horizontal, 0 vertical.
    StatusOr<Trajectory> ref = io::ReadTrajectoryCsv(File("reference.csv"));
    ASSERT_TRUE(ref.ok()) << ref.status().message();
    for (TrajectoryPoint& p : *ref) p.state.lla = OffsetLla(p.state.lla, {3.0, 4.0, 0.0});
    ASSERT_TRUE(io::WriteTrajectoryCsv(dir_->File("shifted.csv"), *ref).ok());
  }
  static void TearDownTestSuite() { dir_.reset(); }
  static std::string File(const std::string& name) { return dir_->File("sim/" + name); }
  static inline std::unique_ptr<testing::TempDir> dir_;
};

TEST_F(EvaluateCliTest, ReferenceAgainstItselfHasZeroErrorInEveryOutage) {
  const std::string json = dir_->File("self.json"), csv = dir_->File("self.csv");
  const CliResult r =
      RunCli("evaluate --solution " + File("reference.csv") + " --reference " +
             File("reference.csv") + " --outages " + File("outages.yaml") +
             " --out_json " + json + " --out_csv " + csv);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The freeway's five outages (docs/simulator.md), seconds after the start.
  EXPECT_THAT(r.output,
              HasSubstr("| 1 | 80.0 | 30.0 | 0.000 | 0.000 | 0.000 | 0.000 | 0.000 |"));
  EXPECT_THAT(r.output, HasSubstr("| 2 | 190.0 | 180.0 | 0.000 | 0.000 |"));
  EXPECT_THAT(r.output, HasSubstr("| 5 | 610.0 | 30.0 | 0.000 |"));
  EXPECT_THAT(r.output, HasSubstr("| outside | 0.0 |"));
  EXPECT_THAT(ReadText(json), HasSubstr("\"label\": \"#2 skyway\""));
  EXPECT_THAT(ReadText(csv), HasSubstr("\n5,#5 urban canyon,610,640,30,300,"));
}

TEST_F(EvaluateCliTest, ShiftedCopyHasTheShiftAsErrorWithDetectedOutages) {
  const std::string md = dir_->File("shift.md");
  const CliResult r =
      RunCli("evaluate --solution " + dir_->File("shifted.csv") + " --reference " +
             File("reference.csv") + " --gnss " + File("gnss.csv") + " --out_md " + md);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // 5.000 m horizontal (to the mm of the table), 0 vertical, recovery never
  // (the error never falls below 5 m).
  EXPECT_THAT(r.output, HasSubstr("5 outages"));
  EXPECT_THAT(r.output, HasSubstr("| 5.000 | 5.000 | 5.000 | 0.000 | 0.000 | - |"));
  EXPECT_THAT(r.output,
              HasSubstr("| outside | 0.0 | 704.3 | 5.000 | 5.000 | - | 0.000 |"));
  EXPECT_EQ(ReadText(md), r.output.substr(r.output.find("| #")));
}

// --out_errors: every evaluated epoch (10 Hz over the 704.3 s drive) with
// the shift as its error, and the outage column counting the freeway's
// windows (the 180 s skyway: 1800 epochs at 10 Hz).
TEST_F(EvaluateCliTest, ErrorSeriesHasEveryEvaluatedEpochWithItsOutage) {
  const std::string errors = dir_->File("shift_errors.csv");
  const CliResult r =
      RunCli("evaluate --solution " + dir_->File("shifted.csv") + " --reference " +
             File("reference.csv") + " --outages " + File("outages.yaml") + " --out_errors " +
             errors);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::istringstream in(ReadText(errors));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("# bridgenav evaluate --out_errors", 0), 0u);
  std::getline(in, line);
  EXPECT_EQ(line.rfind("t_gps_s,t_s,outage,err_e_m,err_n_m,err_u_m,err_h_m,", 0), 0u);
  int rows = 0, in_outage_2 = 0;
  double worst = 0.0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::string cell;
    for (std::istringstream cells(line); std::getline(cells, cell, ',');) f.push_back(cell);
    ASSERT_GE(f.size(), 7u) << line;
    ++rows;
    if (f[2] == "2") ++in_outage_2;
    worst = std::max(worst, std::abs(std::stod(f[6]) - 5.0));
  }
  EXPECT_THAT(r.output, HasSubstr(std::to_string(rows) + " epochs evaluated"));
  EXPECT_EQ(rows, 7044);
  EXPECT_EQ(in_outage_2, 1800);
  EXPECT_LT(worst, 1e-6);
}

TEST_F(EvaluateCliTest, LeverArmMovesTheSolutionPoint) {
  // A 5 m lever arm straight up in the body frame on a level car is 5 m up.
  const CliResult r =
      RunCli("evaluate --solution " + File("reference.csv") + " --reference " +
             File("reference.csv") + " --lever_arm_m 0,0,5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("0 outages"));
  EXPECT_THAT(r.output, Not(HasSubstr("| 1 |")));
  EXPECT_THAT(r.output, HasSubstr("| outside | 0.0 | 704.3 |"));
  EXPECT_THAT(r.output, HasSubstr("| - | 5.000 |"));  // rmse_v ~5 m (roll/pitch small)
}

TEST_F(EvaluateCliTest, BadInputNamesTheFlagOrTheFile) {
  const std::string out = dir_->File("bad.json");
  CliResult r = RunCli("evaluate --reference " + File("reference.csv"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("--solution and --reference are required"));
  r = RunCli("evaluate --solution " + File("reference.csv") + " --reference " +
             File("reference.csv") + " --lever_arm_m 1,2 --out_json " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("--lever_arm_m: expected x,y,z"));
  r = RunCli("evaluate --solution " + File("gnss.csv") + " --reference " +
             File("reference.csv") + " --out_json " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("gnss.csv:2: field 'num_sats': unknown column"));
  EXPECT_FALSE(std::filesystem::exists(out));
  r = RunCli("evaluate --solution x.csv --reference y.csv --schedule s.yaml");
  EXPECT_EQ(r.exit_code, 2);  // another subcommand's flag
}

}  // namespace
}  // namespace bridgenav
