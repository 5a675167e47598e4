// End-to-end tests of `bridgenav identify`: a small simulated static log
// gives exit 0 and every output; bad input gives a non-zero exit, a message
// naming file:line or the flag, and no output file (not even a temporary).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>


#include <gtest/gtest.h>

#include "core/noise_model.h"
#include "tests/apps/cli_runner.h"
#include "tests/test_util/files.h"
#include "tests/test_util/temp_dir.h"

namespace {

using ::bridgenav::testing::ReadText;

namespace fs = std::filesystem;

using bridgenav::testing::CliResult;
using bridgenav::testing::RunCli;

// A fresh directory per test (tests/test_util/temp_dir.h).
class IdentifyCliTest : public ::testing::Test {
 protected:
  std::string Path(const std::string& name) const { return tmp_.File(name); }
  void ExpectOnlyFiles(std::initializer_list<std::string> names) const {
    for (const auto& e : fs::directory_iterator(tmp_.path())) {
      bool listed = false;
      for (const std::string& n : names) listed = listed || e.path().filename() == n;
      EXPECT_TRUE(listed) << "unexpected file " << e.path();
    }
  }
  const bridgenav::testing::TempDir tmp_;
};

TEST_F(IdentifyCliTest, SimulatedStaticLogGivesTableAllanCurvesAndNoiseModel) {
  const CliResult sim =
      RunCli("simulate --scenario static --duration_s 60 --out " + Path("sim"));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const CliResult r = RunCli("identify --imu " + Path("sim/imu.csv") +
                          " --rate 200 --lod 2,6,8 --methods acf,yw,burg,mcov,allan,ml --out " +
                          Path("model.yaml") + " --table " + Path("table2.md") +
                          " --table_csv " + Path("table2.csv") + " --allan_csv " +
                          Path("allan.csv") + " --imu_name sim_static");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Table 2 on stdout. Progress goes to stderr, and not at all for a run
  // this short when stderr is not a terminal (report/progress.h).
  for (const char* s : {"2 LODs of WDT", "6 LODs of WDT", "8 LODs of WDT", "YW-ARP-based",
                        "Gyr z", "ML 1GMP+white"}) {
    EXPECT_NE(r.output.find(s), std::string::npos) << s << "\n" << r.output;
  }
  EXPECT_EQ(r.output.find("elapsed, ETA"), std::string::npos) << r.output;
  EXPECT_NE(ReadText(Path("table2.md")).find("8 LODs of WDT"), std::string::npos);
  EXPECT_NE(ReadText(Path("table2.csv")).find("gyr_z,mcov,8,"), std::string::npos);
  EXPECT_NE(ReadText(Path("allan.csv")).find("\nacc_x,"), std::string::npos);
  auto model = bridgenav::ReadNoiseModel(Path("model.yaml"));
  ASSERT_TRUE(model.ok()) << model.status().message();
  EXPECT_EQ(model->imu_name, "sim_static");
  EXPECT_DOUBLE_EQ(model->rate_hz, 200.0);
  EXPECT_EQ(model->gyro[0].method, "gm_white_ml");
  // The gyro white noise of the micro-iBB-like profile is 0.03 deg/s/sqrt(Hz)
  // = 5.24e-4 rad/s/sqrt(Hz); 60 s at 200 Hz pins the Allan white term to a
  // few percent, 20% leaves room for the quantisation and bias terms.
  EXPECT_NEAR(model->gyro[2].white_noise_density / 5.236e-4, 1.0, 0.2);
}

// --format adis16405: the reader's column preset of the ADIS16405 record
// (gyro deg/s then acc g, one header line, no time column, rate from --rate).
TEST_F(IdentifyCliTest, Adis16405PresetReadsDegreesAndG) {
  {
    std::ofstream f(Path("adis.csv"));
    f << "gyro_x_dps,gyro_y_dps,gyro_z_dps,acc_x_g,acc_y_g,acc_z_g\n";
    unsigned state = 1;
    auto noise = [&state]() {  // deterministic, in [-0.5, 0.5)
      state = state * 1103515245u + 12345u;
      return static_cast<double>((state >> 8) & 0xffff) / 65536.0 - 0.5;
    };
    for (int k = 0; k < 2000; ++k) {
      f << 0.1 * noise() << "," << 0.1 * noise() << "," << 0.1 * noise() << ","
        << 1e-3 * noise() << "," << 1e-3 * noise() << "," << -1.0 + 1e-3 * noise()
        << "\n";
    }
  }
  CliResult r = RunCli(
      "identify --imu " + Path("adis.csv") +
      " --format adis16405 --rate 100 --lod 2 --methods yw --table_csv " + Path("t.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("2000 samples at 100 Hz"), std::string::npos) << r.output;
  EXPECT_NE(ReadText(Path("t.csv")).find("\ngyr_x,yw,2,1,"), std::string::npos);
  // No time column: --rate is required.
  r = RunCli("identify --imu " + Path("adis.csv") + " --format adis16405 --methods yw");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("field 'rate'"), std::string::npos) << r.output;
  r = RunCli("identify --imu " + Path("adis.csv") + " --format adis16404 --rate 100");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("field 'format': unknown value 'adis16404' (expected csv | "
                          "kfgins | drive0708 | columns | adis16405)"),
            std::string::npos)
      << r.output;
}

TEST_F(IdentifyCliTest, MalformedInputNamesFileLineFieldAndLeavesNoOutput) {
  std::ofstream(Path("imu.csv"))
      << "t_gps_s,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dvel_x_mps,dvel_y_mps,dvel_z_mps\n"
         "100.00,0.01,0,0,0,0,0,0.098\n"
         "100.01,0.01,0,0,abc,0,0,0.098\n";
  const CliResult r = RunCli("identify --imu " + Path("imu.csv") + " --rate 100 --out " +
                          Path("model.yaml") + " --table " + Path("table2.md"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find(Path("imu.csv") + ":3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("dtheta_z_rad"), std::string::npos) << r.output;
  ExpectOnlyFiles({"imu.csv"});
}

TEST_F(IdentifyCliTest, BadFlagsAreRejectedWithoutOutput) {
  const CliResult sim =
      RunCli("simulate --scenario static --duration_s 20 --out " + Path("sim"));
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const std::string base = "identify --imu " + Path("sim/imu.csv") + " --out " +
                           Path("model.yaml") + " --table " + Path("t.md");
  CliResult r = RunCli(base + " --rate 200 --methods acf,foo");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("methods"), std::string::npos) << r.output;
  r = RunCli(base + " --rate 200 --lod 2,40");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("lod"), std::string::npos) << r.output;
  r = RunCli(base + " --rate 100");  // the file is at 200 Hz
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("rate"), std::string::npos) << r.output;
  r = RunCli(base + " --rate 200 --format columns --columns_gyro 0,1");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("columns_gyro"), std::string::npos) << r.output;
  // The method list without ml: the model falls back to another method.
  r = RunCli("identify --imu " + Path("sim/imu.csv") +
             " --rate 200 --methods acf,yw,burg,mcov,allan --out " + Path("fallback.yaml"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("noise model 1GMP from"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(Path("fallback.yaml")));
  // Allan curves by default beside the noise model (no --table, no --allan_csv).
  EXPECT_TRUE(fs::exists(Path("fallback_allan.csv")));
  r = RunCli(base + " --rate 200 --methods yw --model_method ml");  // ml not run
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("model_method"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(Path("model.yaml")));
  EXPECT_FALSE(fs::exists(Path("t.md")));
  for (const auto& e : fs::directory_iterator(tmp_.path())) {
    EXPECT_EQ(e.path().filename().string().find("model.yaml"), std::string::npos) << e.path();
    EXPECT_EQ(e.path().filename().string().find("t.md"), std::string::npos) << e.path();
  }
}

}  // namespace
