// The real drive ../shared/data/drive_0708 with its protocol_v1 GNSS input
// (1 Hz, 2 m / 4 m noise, eight 15 s outages) through `bridgenav run` and
// `bridgenav evaluate`, as scripts/drive0708_protocol_v1.sh does. Skipped
// when the shared data are absent.
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/apps/cli_runner.h"

namespace {

using bridgenav::testing::CliResult;
using bridgenav::testing::RunCli;

class Drive0708CliTest : public bridgenav::testing::TempDirTest {};

// Per-outage horizontal RMSE rows ("| k | start | dur | rmse_h | ...") and
// the "outside" row of evaluate's Markdown table.
void ParseTable(const std::string& md, std::vector<double>* rmse, double* outside) {
  std::istringstream in(md);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("| ", 0) != 0) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '|')) f.push_back(cell);
    if (f.size() < 5) continue;
    if (f[1].find("outside") != std::string::npos) {
      *outside = std::stod(f[4]);
    } else if (!f[1].empty() && std::isdigit(static_cast<unsigned char>(f[1][1]))) {
      rmse->push_back(std::stod(f[4]));
    }
  }
}

// Target of issue 7: mean outage RMSE at most 9.5 m (the best causal public
// anchor on this protocol, rtklibexplorer GNSS_IMU causal, is 9.52 m; KF-GINS
// with the measured noise 17.3 m). Measured with the bundled configuration
// (process noise x30 chosen on this drive, docs/results.md): fs 7.68 m mean,
// 1.22 m outside the outages; ekf-rw 7.39 m, 1.12 m. Limits: the target, and
// 2 m outside (the degraded GNSS input itself has 2.79 m).
class Drive0708SolutionTest : public Drive0708CliTest,
                              public ::testing::WithParamInterface<const char*> {};

TEST_P(Drive0708SolutionTest, ProtocolV1MeanOutageRmseBelowTarget) {
  const std::string d = std::string(BRIDGENAV_SHARED_DATA_DIR) + "/drive_0708";
  if (!std::filesystem::exists(d + "/protocol_v1/gnss_1hz_noisy_outages.pos")) {
    GTEST_SKIP() << "shared data absent: " << d;
  }
  const std::string src = BRIDGENAV_SOURCE_DIR;
  CliResult r = RunCli("run --run_config " + src + "/data/config/drive0708_protocol_v1.yaml" +
                       " --noise_model " + src + "/data/noise_models/drive0708_effective.yaml" +
                       " --imu " + d + "/imu_1934.csv --gnss " + d +
                       "/protocol_v1/gnss_1hz_noisy_outages.pos --out " + Path("nav.csv") +
                       " --solution " + GetParam() + " --minloglevel=1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunCli("evaluate --solution " + Path("nav.csv") + " --reference " + d +
             "/gnss_1934_sf.pos --outages " + d +
             "/protocol_v1/outages.yaml --lever_arm_m -0.05,0,0 --minloglevel=1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<double> rmse;
  double outside = -1.0;
  ParseTable(r.output, &rmse, &outside);
  ASSERT_EQ(rmse.size(), 8u) << r.output;
  double mean = 0.0;
  for (double v : rmse) mean += v / rmse.size();
  EXPECT_LT(mean, 9.5) << r.output;
  EXPECT_GT(outside, 0.0);
  EXPECT_LT(outside, 2.0) << r.output;
}

// Issue 9 on the same protocol: the outage smoother after fs. Target: mean
// outage RMSE at most 2.5 m (the anchor, rtklibexplorer GNSS_IMU's
// non-causal default mode, 5.51 m). Measured (docs/results.md): 0.98 m, every
// outage below the filter's (fs 7.53 m mean), outage 1 (which starts one
// second after the filter's first epoch, anchored by its initial state)
// 1.66 m against 3.30 m; 8 windows, none kept the filter's segment. Limits:
// the target; every outage below the filter's; 2 m outside (as above).
TEST_F(Drive0708CliTest, OutageSmootherProtocolV1BelowTargetAndTheFilter) {
  const std::string d = std::string(BRIDGENAV_SHARED_DATA_DIR) + "/drive_0708";
  if (!std::filesystem::exists(d + "/protocol_v1/gnss_1hz_noisy_outages.pos")) {
    GTEST_SKIP() << "shared data absent: " << d;
  }
  const std::string src = BRIDGENAV_SOURCE_DIR;
  std::vector<double> rmse[2];
  double outside[2] = {-1.0, -1.0};
  const char* backends[2] = {"filter", "outage-smoother"};
  for (int b = 0; b < 2; ++b) {
    const std::string nav = Path(std::string(backends[b]) + ".csv");
    CliResult r = RunCli("run --run_config " + src + "/data/config/drive0708_protocol_v1.yaml" +
                         " --noise_model " + src + "/data/noise_models/drive0708_effective.yaml" +
                         " --imu " + d + "/imu_1934.csv --gnss " + d +
                         "/protocol_v1/gnss_1hz_noisy_outages.pos --out " + nav +
                         " --backend " + backends[b] + " --minloglevel=1");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    if (b == 1) {
      EXPECT_NE(r.output.find("8 window(s), 8 smoothed, 0 kept"), std::string::npos) << r.output;
    }
    r = RunCli("evaluate --solution " + nav + " --reference " + d +
               "/gnss_1934_sf.pos --outages " + d +
               "/protocol_v1/outages.yaml --lever_arm_m -0.05,0,0 --minloglevel=1");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    ParseTable(r.output, &rmse[b], &outside[b]);
    ASSERT_EQ(rmse[b].size(), 8u) << r.output;
  }
  double mean = 0.0;
  for (size_t k = 0; k < 8; ++k) {
    mean += rmse[1][k] / 8.0;
    EXPECT_LT(rmse[1][k], rmse[0][k]) << "outage " << k + 1;
  }
  EXPECT_LT(mean, 2.5);
  EXPECT_LT(outside[1], 2.0);
}

// Issue 11 on the same protocol: fs with nhc,zupt,zaru (docs/constraints.md).
// Target: mean outage RMSE at most 7.5 m. Measured: 3.36 m (NHC alone 3.38 m;
// unconstrained 7.53 m), 8 stationary intervals, 35.6 s at rest. Limits: the
// target, and 2 m outside the outages as for the filter.
TEST_F(Drive0708CliTest, ConstrainedFilterProtocolV1BelowTarget) {
  const std::string d = std::string(BRIDGENAV_SHARED_DATA_DIR) + "/drive_0708";
  if (!std::filesystem::exists(d + "/protocol_v1/gnss_1hz_noisy_outages.pos")) {
    GTEST_SKIP() << "shared data absent: " << d;
  }
  const std::string src = BRIDGENAV_SOURCE_DIR;
  CliResult r = RunCli("run --run_config " + src + "/data/config/drive0708_protocol_v1.yaml" +
                       " --noise_model " + src + "/data/noise_models/drive0708_effective.yaml" +
                       " --imu " + d + "/imu_1934.csv --gnss " + d +
                       "/protocol_v1/gnss_1hz_noisy_outages.pos --out " + Path("nav.csv") +
                       " --constraints nhc,zupt,zaru --minloglevel=1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("constraints nhc,zupt,zaru: NHC"), std::string::npos) << r.output;
  r = RunCli("evaluate --solution " + Path("nav.csv") + " --reference " + d +
             "/gnss_1934_sf.pos --outages " + d +
             "/protocol_v1/outages.yaml --lever_arm_m -0.05,0,0 --minloglevel=1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<double> rmse;
  double outside = -1.0;
  ParseTable(r.output, &rmse, &outside);
  ASSERT_EQ(rmse.size(), 8u) << r.output;
  double mean = 0.0;
  for (double v : rmse) mean += v / rmse.size();
  EXPECT_LT(mean, 7.5) << r.output;
  EXPECT_LT(outside, 2.0) << r.output;
}

INSTANTIATE_TEST_SUITE_P(Solutions, Drive0708SolutionTest, ::testing::Values("fs", "ekf-rw"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           return std::string(info.param == std::string("fs") ? "fs" : "ekf_rw");
                         });

}  // namespace
