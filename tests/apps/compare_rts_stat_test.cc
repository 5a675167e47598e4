// The Ceres outage smoother against the RTS baseline (--backend rts) after
// the paper's FS(BURG-ARP6) filter, as a user runs it: `bridgenav compare
// --scenario freeway-v1 --seeds 5 --solutions fs-burg6+smoother,fs-burg6+rts
// --run_config data/config/paper_filter.yaml` (identification from each
// seed's simulated static log). That model's 1GMP has far too much process
// noise, its filter drifts 1.4x further than with the true model, and an
// RTS pass linearized around it keeps that model; the Ceres window
// re-linearizes and refines beta and sigma.
//
// Measured after the paper's white filter (docs/results.md, "The RTS
// baseline" and "The GNSS factors' robust loss"; this printout): mean
// outage RMSE 8.34 m against 16.12 m; geometric mean of the per-outage ratio
// 0.468, the Ceres smoother lower in 22 of 25 outages (7.71 m, 0.48 and 24 of
// 25 with the Huber loss at 1 sigma; 8.80 m, 0.71 and 20 of 25 before the
// windows modelled the receiver's correlated error). Asserted: both at most
// 0.6 (about a quarter above the measured 0.468-0.48, for the fixed seeds'
// sensitivity to the solver's path; the earlier 0.71 would fail) and the
// smoother lower in at least 22 of 25 outages.
//
// After the default filter, which carries the receiver's error as GNSS
// error states, the RTS pass is better (12.82 m) and the Ceres smoother's
// lead smaller: 8.14 m, geometric mean 0.735, lower in 17 of 25. Asserted
// with the same quarter of margin: the mean and the geometric mean at most
// 0.8 and 0.9 of the pass's, lower in at least 15 of 25.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <utility>

#include "tests/apps/cli_runner.h"
#include "tests/test_util/files.h"

namespace bridgenav {
namespace {

using ::bridgenav::testing::ReadText;
using testing::CliResult;
using testing::RunCli;

// rmse_h_m per (seed, outage) of one solution in runs.csv
// (seed,solution,status,error,window,rmse_h_m,...).
std::map<std::pair<int, int>, double> OutageRmse(const std::string& csv,
                                                const std::string& solution) {
  std::map<std::pair<int, int>, double> out;
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::istringstream fields(line);
    std::string cell;
    while (std::getline(fields, cell, ',')) f.push_back(cell);
    if (f.size() < 6 || f[1] != solution || f[2] != "ok") continue;
    if (f[4].empty() || !std::isdigit(static_cast<unsigned char>(f[4][0]))) continue;
    out[{std::stoi(f[0]), std::stoi(f[4])}] = std::stod(f[5]);
  }
  return out;
}

class CompareRtsTest : public testing::TempDirTest {};

struct CeresAgainstRts {
  double geometric_mean = 0.0, mean_ratio = 0.0;
  int lower = 0;
};

CeresAgainstRts Compare(const std::string& runs, const char* label) {
  const auto ceres = OutageRmse(runs, "FS(BURG-ARP6)+smoother");
  const auto rts = OutageRmse(runs, "FS(BURG-ARP6)+rts");
  EXPECT_EQ(ceres.size(), 25u) << runs;
  EXPECT_EQ(rts.size(), 25u);
  double log_sum = 0.0, sum_c = 0.0, sum_r = 0.0;
  CeresAgainstRts out;
  for (const auto& [key, c] : ceres) {
    const double b = rts.at(key);
    log_sum += std::log(c / b);
    if (c < b) ++out.lower;
    sum_c += c;
    sum_r += b;
  }
  out.geometric_mean = std::exp(log_sum / 25.0);
  out.mean_ratio = sum_c / sum_r;
  std::printf("FS(BURG-ARP6), %s: outage smoother %.2f m, rts %.2f m mean; geometric mean "
              "%.3f; lower in %d of 25\n",
              label, sum_c / 25.0, sum_r / 25.0, out.geometric_mean, out.lower);
  return out;
}

const char kCompare[] =
    "compare --scenario freeway-v1 --seeds 5 --solutions fs-burg6+smoother,fs-burg6+rts "
    "--threads 2 --minloglevel=2 --out ";

TEST_F(CompareRtsTest, CeresOutageSmootherBeatsTheRtsPassWithThePapersBurgModel) {
  const CliResult r = RunCli(kCompare + Path("c") + " --run_config " + BRIDGENAV_SOURCE_DIR +
                             "/data/config/paper_filter.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const CeresAgainstRts paper = Compare(ReadText(Path("c/runs.csv")), "the paper's filter");
  EXPECT_LE(paper.geometric_mean, 0.6);
  EXPECT_LE(paper.mean_ratio, 0.6);
  EXPECT_GE(paper.lower, 22);
  const CliResult d = RunCli(kCompare + Path("d"));
  ASSERT_EQ(d.exit_code, 0) << d.output;
  const CeresAgainstRts def = Compare(ReadText(Path("d/runs.csv")), "default filter");
  EXPECT_LE(def.geometric_mean, 0.9);
  EXPECT_LE(def.mean_ratio, 0.8);
  EXPECT_GE(def.lower, 15);
  // compare.md (as printed) shows the smoother row's refined beta per
  // window (five windows, one per outage) beside the identified and true
  // values; the RTS row has no windows.
  const std::string md = ReadText(Path("c/compare.md"));
  EXPECT_NE(md.find("### Refined 1GMP beta per smoother window [1/s]"), std::string::npos);
  EXPECT_NE(md.find("FS(BURG-ARP6)+smoother\n\n| axis | true | identified | window 1 | "
                    "window 2 | window 3 | window 4 | window 5 |\n"),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("FS(BURG-ARP6)+rts\n"), std::string::npos);
  EXPECT_NE(r.output.find(md), std::string::npos);
}

}  // namespace
}  // namespace bridgenav
