// End-to-end tests of the `bridgenav` binary: exit codes, error messages that
// name file/line/field, and no partial output files after a failure.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/apps/cli_runner.h"

namespace {

namespace fs = std::filesystem;

using bridgenav::testing::CliResult;
using bridgenav::testing::RunCli;

class CliTest : public bridgenav::testing::TempDirTest {
 protected:
  void Write(const std::string& name, const std::string& content) const {
    std::ofstream(Path(name)) << content;
  }
};

TEST_F(CliTest, TopLevelHelpListsSubcommands) {
  const CliResult r = RunCli("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("freeins"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("simulate"), std::string::npos) << r.output;
}

TEST_F(CliTest, UnknownSubcommandFails) {
  const CliResult r = RunCli("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown subcommand 'frobnicate'"), std::string::npos) << r.output;
}

TEST_F(CliTest, SubcommandHelpShowsOnlyItsFlags) {
  const CliResult r = RunCli("freeins --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("--reference"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("--scenario"), std::string::npos) << r.output;
}

TEST_F(CliTest, FlagOfAnotherSubcommandIsRejected) {
  const CliResult r = RunCli("freeins --scenario freeway --imu a --reference b");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--scenario does not apply"), std::string::npos) << r.output;
}

TEST_F(CliTest, MalformedInputNamesFileLineFieldAndLeavesNoOutput) {
  Write("imu.csv",
        "t_gps_s,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dvel_x_mps,dvel_y_mps,dvel_z_mps\n"
        "100.00,0.01,0,0,0,0,0,0.098\n"
        "100.01,0.01,0,0,abc,0,0,0.098\n");
  Write("ref.csv",
        "t_gps_s,lat_deg,lon_deg,h_m,ve_mps,vn_mps,vu_mps,roll_deg,pitch_deg,heading_deg\n"
        "100.0,45.0,-73.0,10.0,0,0,0,0,0,0\n");
  const std::string out = Path("traj.csv");
  const CliResult r = RunCli("freeins --imu " + Path("imu.csv") + " --reference " +
                       Path("ref.csv") + " --out " + out);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find(Path("imu.csv") + ":3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("dtheta_z_rad"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  // No temporary file left behind either.
  for (const auto& e : fs::directory_iterator(dir_)) {
    EXPECT_EQ(e.path().filename().string().find("traj.csv"), std::string::npos)
        << e.path();
  }
}

// --config: keys are the subcommand's flags; the command line wins; unknown
// keys and bad values name file, line and key, and nothing is written.
TEST_F(CliTest, ConfigFileSetsFlagsStrictly) {
  Write("sim.yaml", "# static log\nscenario: static\nduration_s: 2\n");
  const CliResult ok = RunCli("simulate --config " + Path("sim.yaml") + " --out " +
                              Path("s") + " --minloglevel=1");
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("scenario static: 2 s"), std::string::npos) << ok.output;
  // The command line overrides the file.
  const CliResult over = RunCli("simulate --config " + Path("sim.yaml") +
                                " --duration_s 3 --out " + Path("s3") + " --minloglevel=1");
  ASSERT_EQ(over.exit_code, 0) << over.output;
  EXPECT_NE(over.output.find("scenario static: 3 s"), std::string::npos) << over.output;

  Write("bad.yaml", "scenario: static\nlod: [2, 6]\n");
  const CliResult bad = RunCli("simulate --config " + Path("bad.yaml") + " --out " + Path("b"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find(Path("bad.yaml") + ":2: field 'lod': unknown key"),
            std::string::npos)
      << bad.output;
  Write("val.yaml", "duration_s: abc\n");
  const CliResult val = RunCli("simulate --config " + Path("val.yaml") + " --out " + Path("v"));
  EXPECT_EQ(val.exit_code, 2);
  EXPECT_NE(val.output.find(Path("val.yaml") + ":1: field 'duration_s': invalid value"),
            std::string::npos)
      << val.output;
  EXPECT_FALSE(fs::exists(Path("b")));
  EXPECT_FALSE(fs::exists(Path("v")));
}

// convert: the real drive_0708 files into the project's formats; a request
// that cannot be met (truth.nav needs attitude, an RTK .pos has none) writes
// nothing at all.
TEST_F(CliTest, ConvertDrive0708AllOrNothing) {
  const std::string d = BRIDGENAV_SHARED_DATA_DIR "/drive_0708/";
  if (!fs::exists(d + "imu_1934.csv")) GTEST_SKIP() << "drive_0708 absent: " << d;
  const std::string in = "--imu " + d + "imu_1934.csv --format drive0708 --gnss " + d +
                         "gnss_1934_sf.pos --reference " + d + "gnss_1934_sf.pos";
  const CliResult ok = RunCli("convert " + in + " --to_kml --out " + Path("c"));
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("imu: 54860 samples"), std::string::npos) << ok.output;
  EXPECT_NE(ok.output.find("gnss: 2197 epochs"), std::string::npos) << ok.output;
  for (const char* f : {"imu.csv", "gnss.csv", "reference.csv", "gnss.kml", "reference.kml"}) {
    EXPECT_TRUE(fs::exists(Path("c") + "/" + f)) << f;
  }
  const CliResult bad = RunCli("convert " + in + " --to_kfgins --out " + Path("k"));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("truth.nav needs both"), std::string::npos) << bad.output;
  // Issue 10, defect 8: the message names the final path, not the staging
  // directory, and no (empty) output directory is left.
  EXPECT_NE(bad.output.find(Path("k") + "/truth.nav"), std::string::npos) << bad.output;
  EXPECT_EQ(bad.output.find(".staging"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(Path("k"))) << "output directory left: " << Path("k");
}

// The main job of scripts/demo.sh: simulate the freeway drive and run
// free-inertial navigation with the ideal IMU. The simulator builds the IMU
// by exact inverse mechanization, so the drift after the whole drive
// (704 s, 14.4 km) must stay far below 1 cm.
TEST_F(CliTest, SimulateThenFreeInertialWithIdealImuDoesNotDrift) {
  const std::string dir = Path("fw");
  const CliResult sim = RunCli("simulate --scenario freeway --seed 3 --ideal_imu --out " + dir +
                            " --minloglevel=1");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  for (const char* f : {"imu.csv", "imu_ideal.csv", "gnss.csv", "reference.csv",
                        "imu_profile.yaml", "gnss_profile.yaml", "scenario.yaml",
                        "noise_model_true.yaml"}) {
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  }
  const CliResult ins = RunCli("freeins --imu " + dir + "/imu_ideal.csv --reference " + dir +
                            "/reference.csv --gnss " + dir + "/gnss.csv --minloglevel=1");
  ASSERT_EQ(ins.exit_code, 0) << ins.output;
  // Five outage rows, then the final drift on the "end" row.
  int outage_rows = 0;
  double end_drift = -1.0;
  std::istringstream lines(ins.output);
  std::string line;
  while (std::getline(lines, line)) {
    int idx;
    double a, b, c, d;
    if (std::sscanf(line.c_str(), "%d %lf %lf %lf %lf", &idx, &a, &b, &c, &d) == 5) {
      ++outage_rows;
      EXPECT_LT(d, 0.01) << line;
    }
    if (line.rfind("end", 0) == 0) std::sscanf(line.c_str(), "end %lf %lf", &a, &end_drift);
  }
  EXPECT_EQ(outage_rows, 5) << ins.output;
  EXPECT_GE(end_drift, 0.0) << ins.output;
  EXPECT_LT(end_drift, 0.01) << ins.output;
}

// Issue 6's gap input through the command a user runs: 200 rows at 5 ms, a
// 1 s jump, 200 rows, all dt_s = 0.005 and zero increments (free fall).
// freeins bridges the gap and its trajectory at t = 3 s has v_up = -g t
// (before the fix: -19.66 m/s, 2.005 s integrated).
TEST_F(CliTest, FreeinsBridgesAnImuGapSoTheTrajectoryKeepsTime) {
  std::string imu =
      "t_gps_s,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dvel_x_mps,dvel_y_mps,dvel_z_mps\n";
  char line[96];
  for (int k = 1; k <= 400; ++k) {
    const double t = k <= 200 ? 0.005 * k : 2.0 + 0.005 * (k - 200);
    std::snprintf(line, sizeof(line), "%.3f,0.005,0,0,0,0,0,0\n", t);
    imu += line;
  }
  Write("imu.csv", imu);
  Write("ref.csv",
        "t_gps_s,lat_deg,lon_deg,h_m,ve_mps,vn_mps,vu_mps,roll_deg,pitch_deg,"
        "heading_deg\n0,45,-73,100,0,0,0,0,0,0\n3,45,-73,100,0,0,0,0,0,0\n");
  const CliResult r = RunCli("freeins --imu " + Path("imu.csv") + " --reference " +
                             Path("ref.csv") + " --out " + Path("nav.csv") +
                             " --freeins_output_rate_hz 10 --minloglevel=1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("IMU gaps bridged at the last rate: 1 (1.000 s in all)"),
            std::string::npos)
      << r.output;
  // Decimated to 10 Hz: 0.005, 0.105, ..., 0.905 s (10), the bridge step
  // ending at 2.0 s, then 2.1 ... 3.0 s (10): 21 epochs.
  std::ifstream in(Path("nav.csv"));
  std::string row, last;
  int rows = 0;
  while (std::getline(in, row)) {
    if (!row.empty() && row[0] != '#' && row[0] != 't') {
      last = row;
      ++rows;
    }
  }
  EXPECT_EQ(rows, 21) << r.output;
  std::stringstream ss(last);
  std::string field;
  std::vector<double> v;
  while (v.size() < 7 && std::getline(ss, field, ',')) v.push_back(std::stod(field));
  ASSERT_GE(v.size(), 7u);
  EXPECT_DOUBLE_EQ(v[0], 3.0);
  // g(45 deg, ~80 m) = 9.8060 m/s^2; -g t within 1e-3 m/s.
  EXPECT_NEAR(v[6], -9.8060 * 3.0, 2e-3) << last;
}

}  // namespace
