// The real drive ../shared/data/drive_0708 with its protocol_v1 GNSS input
// (1 Hz, 2 m / 4 m noise, eight 15 s outages) through `bridgenav run` and
// `bridgenav evaluate`, as scripts/drive0708_protocol_v1.sh does. Skipped
// when the shared data are absent.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/apps/cli_runner.h"

namespace {

using bridgenav::testing::CliResult;
using bridgenav::testing::RunCli;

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

// One protocol-v1 run (scripts/drive0708_protocol_v1.sh: its configuration
// and noise model, `flags` added) scored by `evaluate` at the antenna.
struct Scored {
  std::string run_output;
  std::vector<double> rmse;  // per outage
  double outside = -1.0;
  double mean() const {
    double m = 0.0;
    for (double v : rmse) m += v / rmse.size();
    return m;
  }
};

class Drive0708CliTest : public bridgenav::testing::TempDirTest {
 protected:
  void SetUp() override {
    bridgenav::testing::TempDirTest::SetUp();
    if (!std::filesystem::exists(data_ + "/protocol_v1/gnss_1hz_noisy_outages.pos")) {
      GTEST_SKIP() << "shared data absent: " << data_;
    }
  }
  // Fails the test (ASSERT) on a non-zero exit or a table without 8 outages.
  void RunAndScore(const std::string& name, const std::string& flags, Scored* out) {
    const std::string src = BRIDGENAV_SOURCE_DIR;
    const std::string nav = Path(name + ".csv");
    CliResult r = RunCli("run --run_config " + src + "/data/config/drive0708_protocol_v1.yaml" +
                         " --noise_model " + src + "/data/noise_models/drive0708_effective.yaml" +
                         " --imu " + data_ + "/imu_1934.csv --gnss " + data_ +
                         "/protocol_v1/gnss_1hz_noisy_outages.pos --out " + nav + " " + flags +
                         " --minloglevel=1");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    out->run_output = r.output;
    r = RunCli("evaluate --solution " + nav + " --reference " + data_ +
               "/gnss_1934_sf.pos --outages " + data_ +
               "/protocol_v1/outages.yaml --lever_arm_m -0.05,0,0 --minloglevel=1");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    ParseTable(r.output, &out->rmse, &out->outside);
    ASSERT_EQ(out->rmse.size(), 8u) << r.output;
  }
  // Issue 9's limits for a smoothed run: every outage below the filter's,
  // a mean outage RMSE under the 2.5 m target, and 2 m outside the outages.
  static void ExpectBelowTargetAndTheFilter(const Scored& smoothed, const Scored& filter) {
    for (size_t k = 0; k < 8; ++k) {
      EXPECT_LT(smoothed.rmse[k], filter.rmse[k]) << "outage " << k + 1;
    }
    EXPECT_LT(smoothed.mean(), 2.5);
    EXPECT_LT(smoothed.outside, 2.0);
  }
  const std::string data_ = std::string(BRIDGENAV_SHARED_DATA_DIR) + "/drive_0708";
};

// Target of issue 7: mean outage RMSE at most 9.5 m (the best causal public
// anchor on this protocol, rtklibexplorer GNSS_IMU causal, is 9.52 m; KF-GINS
// with the measured noise 17.3 m). Measured with the bundled configuration
// (process noise x30 chosen on this drive, docs/results.md): fs 7.68 m mean,
// 1.22 m outside the outages; ekf-rw 7.39 m, 1.12 m. Limits: the target, and
// 2 m outside (the degraded GNSS input itself has 2.79 m).
class Drive0708SolutionTest : public Drive0708CliTest,
                              public ::testing::WithParamInterface<const char*> {};

TEST_P(Drive0708SolutionTest, ProtocolV1MeanOutageRmseBelowTarget) {
  Scored r;
  ASSERT_NO_FATAL_FAILURE(RunAndScore("nav", std::string("--solution ") + GetParam(), &r));
  EXPECT_LT(r.mean(), 9.5) << r.run_output;
  EXPECT_GT(r.outside, 0.0);
  EXPECT_LT(r.outside, 2.0);
}

// Issue 9 on the same protocol: the outage smoother after fs. Target: mean
// outage RMSE at most 2.5 m (the anchor, rtklibexplorer GNSS_IMU's
// non-causal default mode, 5.51 m). Measured (docs/results.md): 0.98 m, every
// outage below the filter's (fs 7.53 m mean), outage 1 (which starts one
// second after the filter's first epoch, anchored by its initial state)
// 1.66 m against 3.30 m; 8 windows, none kept the filter's segment. Limits:
// the target; every outage below the filter's; 2 m outside (as above).
TEST_F(Drive0708CliTest, OutageSmootherProtocolV1BelowTargetAndTheFilter) {
  Scored filter, smoother;
  ASSERT_NO_FATAL_FAILURE(RunAndScore("filter", "--backend filter", &filter));
  ASSERT_NO_FATAL_FAILURE(RunAndScore("smoother", "--backend outage-smoother", &smoother));
  EXPECT_NE(smoother.run_output.find("8 window(s), 8 smoothed, 0 kept"), std::string::npos)
      << smoother.run_output;
  ExpectBelowTargetAndTheFilter(smoother, filter);
}

// The RTS baseline (--backend rts, filters/rts_smoother.h) on the same
// protocol after fs. Measured (docs/results.md): 0.86 m mean outage RMSE,
// every outage below the filter's, 0.74 m outside, 505 nodes, no restart;
// every output epoch is the pass's (source=smoother). Limits: the issue-9
// target 2.5 m, every outage below the filter's, 2 m outside.
TEST_F(Drive0708CliTest, RtsBaselineProtocolV1BelowTargetAndTheFilter) {
  Scored filter, rts;
  ASSERT_NO_FATAL_FAILURE(RunAndScore("filter", "--backend filter", &filter));
  ASSERT_NO_FATAL_FAILURE(RunAndScore("rts", "--backend rts", &rts));
  EXPECT_NE(rts.run_output.find("0 restart(s) at filter re-initialisations"), std::string::npos)
      << rts.run_output;
  ExpectBelowTargetAndTheFilter(rts, filter);
  // The source column: `smoother` on every epoch (none is `filter`).
  std::ifstream csv(Path("rts.csv"));
  std::string line;
  int smoother = 0, filter_rows = 0;
  while (std::getline(csv, line)) {
    if (line.size() > 9 && line.compare(line.size() - 9, 9, ",smoother") == 0) ++smoother;
    if (line.size() > 7 && line.compare(line.size() - 7, 7, ",filter") == 0) ++filter_rows;
  }
  EXPECT_GT(smoother, 50000);
  EXPECT_EQ(filter_rows, 0);
}

// Issue 11 on the same protocol: fs with nhc,zupt,zaru (docs/constraints.md).
// Target: mean outage RMSE at most 7.5 m. Measured: 3.36 m (NHC alone 3.38 m;
// unconstrained 7.53 m), 8 stationary intervals, 35.6 s at rest. Limits: the
// target, and 2 m outside the outages as for the filter.
TEST_F(Drive0708CliTest, ConstrainedFilterProtocolV1BelowTarget) {
  Scored r;
  ASSERT_NO_FATAL_FAILURE(RunAndScore("nav", "--constraints nhc,zupt,zaru", &r));
  EXPECT_NE(r.run_output.find("constraints nhc,zupt,zaru: NHC"), std::string::npos)
      << r.run_output;
  EXPECT_LT(r.mean(), 7.5) << r.run_output;
  EXPECT_LT(r.outside, 2.0);
}

INSTANTIATE_TEST_SUITE_P(Solutions, Drive0708SolutionTest, ::testing::Values("fs", "ekf-rw"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           return std::string(info.param == std::string("fs") ? "fs" : "ekf_rw");
                         });

}  // namespace
