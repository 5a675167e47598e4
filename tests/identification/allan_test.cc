#include "identification/allan.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "tests/identification/reference_data.h"
#include "sim/random.h"

namespace bridgenav::identification {
namespace {

const std::string kRefDir = std::string(BRIDGENAV_SHARED_DATA_DIR) +
                            "/ident_reference";
const std::string kAdisDir = std::string(BRIDGENAV_SHARED_DATA_DIR) +
                             "/adis16405_static";

std::vector<double> AsVector(const YAML::Node& node) {
  std::vector<double> v;
  for (const auto& e : node) v.push_back(e.as<double>());
  return v;
}

// Loaded once: the 100000-sample y column of signal.txt.gz and the JSON.
struct IdentReference {
  bool ok = false;
  std::vector<double> y;
  YAML::Node json;
};

const IdentReference& Reference() {
  static const IdentReference* ref = [] {
    auto* r = new IdentReference;
    if (!testing::IdentReferenceAvailable()) return r;
    r->json = testing::ReferenceResults();
    r->y = testing::LoadReferenceSignal().y;
    r->ok = r->y.size() == 100000;
    return r;
  }();
  return *ref;
}

// Reference ADEV from allantools 2024.06 / the MATLAB allanvar formula
// (ident_reference/README.md). 1e-9 relative is the requirement; our
// compensated sums are good to ~1e-13, the reference's own double cumsum to
// ~1e-12.
constexpr double kRefRelTol = 1e-9;

TEST(AllanReference, AllantoolsOadevAtDecadeTaus) {
  const IdentReference& ref = Reference();
  if (!ref.ok) GTEST_SKIP() << "ident_reference absent in " << kRefDir;
  const auto taus = AsVector(
      ref.json["allantools.oadev(y,rate=200,data_type='freq').taus"]);
  const auto adev = AsVector(ref.json["allantools.oadev(y,...).adev"]);
  const auto n_terms = AsVector(ref.json["allantools.oadev(y,...).n_terms"]);
  const auto m = ClusterSizesForTaus(taus, 0.005, ref.y.size());
  ASSERT_EQ(m.size(), 5u);
  auto curve = OverlappingAllanVariance(ref.y, 0.005, m);
  ASSERT_TRUE(curve.ok()) << curve.status().message();
  for (size_t i = 0; i < m.size(); ++i) {
    EXPECT_NEAR((*curve)[i].tau_s, taus[i], 1e-12);
    EXPECT_EQ((*curve)[i].n_terms, static_cast<int64_t>(n_terms[i]));
    EXPECT_NEAR((*curve)[i].adev / adev[i] - 1.0, 0.0, kRefRelTol)
        << "tau " << taus[i];
  }
}

TEST(AllanReference, MatlabConventionEqualsAllantoolsOnTail) {
  const IdentReference& ref = Reference();
  if (!ref.ok) GTEST_SKIP() << "ident_reference absent in " << kRefDir;
  const auto adev = AsVector(ref.json["matlab_allanvar_formula(y).adev"]);
  const auto adev_tail =
      AsVector(ref.json["allantools.oadev(y[1:]) (== MATLAB convention)"]);
  const auto m = ClusterSizesForTaus({0.01, 0.1, 1.0, 10.0, 100.0}, 0.005,
                                     ref.y.size());
  AllanOptions options;
  options.convention = AllanConvention::kMatlab;
  auto curve = OverlappingAllanVariance(ref.y, 0.005, m, options);
  ASSERT_TRUE(curve.ok()) << curve.status().message();
  for (size_t i = 0; i < m.size(); ++i) {
    EXPECT_NEAR((*curve)[i].adev / adev[i] - 1.0, 0.0, kRefRelTol);
    EXPECT_NEAR((*curve)[i].adev / adev_tail[i] - 1.0, 0.0, kRefRelTol);
    // N - 2m terms: one fewer than allantools on the full record.
    EXPECT_EQ((*curve)[i].n_terms, 100000 - 2 * m[i]);
  }
}

TEST(AllanReference, OctaveAvarList) {
  const IdentReference& ref = Reference();
  if (!ref.ok) GTEST_SKIP() << "ident_reference absent in " << kRefDir;
  const auto avar =
      AsVector(ref.json["allantools.oadev(y) octave m=2..2^15 AVAR"]);
  auto m = OctaveClusterSizes(ref.y.size());
  // 1, 2, ..., 2^15 (2^16 leaves no term in 100000 samples).
  ASSERT_EQ(m.size(), 16u);
  EXPECT_EQ(m.back(), 32768);
  m.erase(m.begin());  // the reference list starts at m = 2
  auto curve = OverlappingAllanVariance(ref.y, 0.005, m);
  ASSERT_TRUE(curve.ok()) << curve.status().message();
  ASSERT_EQ(curve->size(), avar.size());
  for (size_t i = 0; i < avar.size(); ++i) {
    EXPECT_NEAR((*curve)[i].avar / avar[i] - 1.0, 0.0, kRefRelTol)
        << "m " << m[i];
  }
}

TEST(AllanReference, ConfidenceIsIeee952Formula) {
  const IdentReference& ref = Reference();
  if (!ref.ok) GTEST_SKIP() << "ident_reference absent in " << kRefDir;
  auto curve = OverlappingAllanVariance(ref.y, 0.005, {200, 20000});
  ASSERT_TRUE(curve.ok());
  // K = N/m = 500 and 5 clusters: 1/sqrt(2(K-1)).
  EXPECT_DOUBLE_EQ((*curve)[0].adev_rel_sigma, 1.0 / std::sqrt(2.0 * 499.0));
  EXPECT_DOUBLE_EQ((*curve)[1].adev_rel_sigma, 1.0 / std::sqrt(2.0 * 4.0));
  // edf = K - 1 under the IEEE model; the interval brackets the estimate.
  EXPECT_DOUBLE_EQ((*curve)[1].edf, 4.0);
  EXPECT_LT((*curve)[1].avar_lo, (*curve)[1].avar);
  EXPECT_GT((*curve)[1].avar_hi, (*curve)[1].avar);
}

// The ADIS16405 record (1e6 samples at 100 Hz) and its published
// maximal-overlap AVAR (18 dyadic tau per channel).
TEST(AllanAdis16405, PublishedMaximalOverlapAvarAtEveryTau) {
  const std::string csv = kAdisDir + "/adis16405_imu1_100hz.csv.gz";
  const auto data = testing::ReadGzTable(csv, 6);
  std::ifstream ref_file(kAdisDir + "/adis16405_imu1_allan_reference.csv");
  if (data.empty() || !ref_file) GTEST_SKIP() << "ADIS16405 absent: " << csv;
  ASSERT_EQ(data[0].size(), 1000000u);
  const std::vector<std::string> names = {"gyro_x", "gyro_y", "gyro_z",
                                          "acc_x",  "acc_y",  "acc_z"};
  std::vector<std::vector<double>> taus(6), avars(6);
  std::string line;
  std::getline(ref_file, line);  // header
  while (std::getline(ref_file, line)) {
    std::stringstream ss(line);
    std::string channel, tau, avar;
    std::getline(ss, channel, ',');
    std::getline(ss, tau, ',');
    std::getline(ss, avar, ',');
    for (int j = 0; j < 6; ++j) {
      if (names[j] == channel) {
        taus[j].push_back(std::stod(tau));
        avars[j].push_back(std::stod(avar));
      }
    }
  }
  AllanOptions mo;
  mo.convention = AllanConvention::kMaximalOverlapSmac;
  int compared = 0;
  double worst_mo = 0.0, worst_textbook = 0.0;
  for (int j = 0; j < 6; ++j) {
    ASSERT_EQ(taus[j].size(), 18u) << names[j];
    const auto m = ClusterSizesForTaus(taus[j], 0.01, 1000000);
    ASSERT_EQ(m.size(), 18u);
    auto curve = OverlappingAllanVariance(data[j], 0.01, m, mo);
    auto textbook = OverlappingAllanVariance(data[j], 0.01, m);
    ASSERT_TRUE(curve.ok() && textbook.ok());
    for (size_t i = 0; i < m.size(); ++i) {
      const double rel = (*curve)[i].avar / avars[j][i] - 1.0;
      // Issue requirement: 1e-5 relative at every tau and channel. The
      // normalisation found matches to ~1e-13; the textbook (allantools)
      // divisor is off by up to ~1.7e-5 (one dropped term), so the test
      // also pins which convention is in use via a tighter 1e-9 bound.
      EXPECT_NEAR(rel, 0.0, 1e-9) << names[j] << " tau " << taus[j][i];
      worst_mo = std::max(worst_mo, std::fabs(rel));
      worst_textbook = std::max(
          worst_textbook, std::fabs((*textbook)[i].avar / avars[j][i] - 1.0));
      ++compared;
    }
  }
  EXPECT_EQ(compared, 108);
  // The textbook estimator differs measurably: proves the option matters.
  EXPECT_GT(worst_textbook, 1e-7);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3e", worst_mo);
  RecordProperty("worst_rel_smac_mo", buf);
  std::snprintf(buf, sizeof(buf), "%.3e", worst_textbook);
  RecordProperty("worst_rel_allantools", buf);
}

// White noise of variance s2 at dt: AVAR(m dt) = s2 / m exactly in
// expectation; with N = 2e5 samples and m = 10 the estimate's relative
// standard deviation is ~sqrt(2/edf) ~ 0.8%, so 4 sigma = 3.5%.
TEST(AllanSynthetic, WhiteNoiseFollowsMinusOneSlope) {
  std::mt19937_64 gen(12345);
  bridgenav::sim::Normal normal(0.0, 1.0);
  std::vector<double> y(200000);
  for (double& v : y) v = 0.3 * normal(gen) + 5.0;  // offset: mean removal
  auto curve = OverlappingAllanVariance(y, 0.01, {1, 10, 100});
  ASSERT_TRUE(curve.ok());
  const double s2 = 0.09;
  for (const AllanPoint& p : *curve) {
    const double expected = s2 / p.m;
    const double edf = AllanEdf(AllanEdfModel::kWhiteNoiseOverlapping,
                                200000, p.m);
    EXPECT_NEAR(p.avar / expected - 1.0, 0.0, 4.0 * std::sqrt(2.0 / edf))
        << "m " << p.m;
  }
}

TEST(AllanClusterSizes, DenseAndOctaveSets) {
  const auto dense = DenseClusterSizes(1440000, 10);
  ASSERT_FALSE(dense.empty());
  EXPECT_EQ(dense.front(), 1);
  EXPECT_EQ(dense.back(), (1440000 - 1) / 2);
  for (size_t i = 1; i < dense.size(); ++i) EXPECT_GT(dense[i], dense[i - 1]);
  // log10(719999) = 5.86 decades at 10 per decade: 59 points, all distinct
  // above m = 10 (the rounding merges 1.0, 1.26, 1.58 ... below 10).
  EXPECT_GE(dense.size(), 50u);
  EXPECT_LE(dense.size(), 60u);
  const auto octave = OctaveClusterSizes(1000);
  EXPECT_EQ(octave.back(), 256);  // 2 * 512 > 999
}

TEST(AllanChiSquare, QuantilesAgainstTables) {
  // chi2 tables (Abramowitz & Stegun 1964, Table 26.8): dof 10: 0.025 ->
  // 3.24697, 0.975 -> 20.4832; dof 100: 0.05 -> 77.9295, 0.95 -> 124.342.
  // Wilson-Hilferty is within 1% at dof 10 (lower tail 0.75% low, upper
  // 0.01%) and 0.01% at dof 100.
  EXPECT_NEAR(ChiSquareQuantile(0.025, 10) / 3.24697, 1.0, 1e-2);
  EXPECT_NEAR(ChiSquareQuantile(0.975, 10) / 20.4832, 1.0, 1e-3);
  EXPECT_NEAR(ChiSquareQuantile(0.05, 100) / 77.9295, 1.0, 1e-4);
  EXPECT_NEAR(ChiSquareQuantile(0.95, 100) / 124.342, 1.0, 1e-4);
}

TEST(AllanErrors, BadInputGivesStatus) {
  std::vector<double> y = {1.0, 2.0, 3.0, 4.0, 5.0};
  EXPECT_FALSE(OverlappingAllanVariance(y, 0.0, {1}).ok());
  EXPECT_FALSE(OverlappingAllanVariance(y, 0.01, {3}).ok());  // 2m > N-1
  EXPECT_FALSE(OverlappingAllanVariance(y, 0.01, {0}).ok());
  y[2] = std::nan("");
  auto bad = OverlappingAllanVariance(y, 0.01, {1});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("y[2]"), std::string::npos);
  EXPECT_TRUE(ParseAllanConvention("smac_mo").ok());
  EXPECT_FALSE(ParseAllanConvention("textbook").ok());
}

}  // namespace
}  // namespace bridgenav::identification
