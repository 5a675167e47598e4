// Long-run behaviour of filters/fis_adapter.cc (label "statistical"): a
// consistent filter for 20000 GNSS epochs (5.6 h at 1 Hz) must not let mu or
// eta wander off. Printed numbers are quoted in docs/fis.md:
//   build/tests/filters_tests_statistical
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "filters/fis_adapter.h"
#include "sim/random.h"

namespace bridgenav::filters {
namespace {

TEST(FisAdapterStatTest, ConsistentFilterDoesNotDriftOverLongRuns) {
  FisOptions o;
  o.rule_file = std::string(BRIDGENAV_SOURCE_DIR) + "/data/fis/fis_soekf.fll";
  StatusOr<FisAdapter> made = FisAdapter::Create(o);
  ASSERT_TRUE(made.ok()) << made.status().message();
  FisAdapter& fis = *made;

  const Eigen::Vector3d s_true(4.0, 9.0, 1.0);
  std::mt19937 gen{12345};
  bridgenav::sim::Normal normal(0.0, 1.0);
  Eigen::Vector3d mu = Eigen::Vector3d::Ones();
  constexpr int kEpochs = 20000;
  constexpr int kBlock = 2000;
  double mu_min = 1e300, mu_max = 0.0, eta_min = 1e300, eta_max = 0.0;
  double block_log_mu = 0.0, block_log_eta = 0.0, worst_block_log_mu = 0.0,
         worst_block_log_eta = 0.0;
  for (int k = 0; k < kEpochs; ++k) {
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v(i) = std::sqrt(s_true(i)) * normal(gen);
    const FisAdapter::Scales s =
        fis.Update(0, v, s_true.cwiseProduct(mu).asDiagonal().toDenseMatrix());
    mu = s.mu;
    if (k < o.window_epochs) continue;
    mu_min = std::min(mu_min, mu.minCoeff());
    mu_max = std::max(mu_max, mu.maxCoeff());
    eta_min = std::min(eta_min, s.eta);
    eta_max = std::max(eta_max, s.eta);
    block_log_mu += mu.array().log().mean();
    block_log_eta += std::log(s.eta);
    if ((k + 1) % kBlock == 0) {
      const int n = k < kBlock ? kBlock - o.window_epochs : kBlock;
      worst_block_log_mu = std::max(worst_block_log_mu, std::abs(block_log_mu / n));
      worst_block_log_eta = std::max(worst_block_log_eta, std::abs(block_log_eta / n));
      block_log_mu = block_log_eta = 0.0;
    }
  }
  std::printf(
      "consistent, %d epochs: mu in [%.3f, %.3f], eta in [%.3f, %.3f]; "
      "worst %d-epoch mean |ln mu| %.3f, |ln eta| %.3f\n",
      kEpochs, mu_min, mu_max, eta_min, eta_max, kBlock, worst_block_log_mu,
      worst_block_log_eta);
  // Bands of the fast test, one factor wider for the 40x longer record (the
  // extremes of ~3000 independent windows instead of ~70); the block means
  // show there is no drift: ~100 independent windows per block, std ~0.03.
  EXPECT_GE(mu_min, 0.2);
  EXPECT_LE(mu_max, 4.0);
  EXPECT_GE(eta_min, 0.5);
  EXPECT_LE(eta_max, 2.0);
  EXPECT_LT(worst_block_log_mu, 0.15);
  EXPECT_LT(worst_block_log_eta, 0.15);
}

}  // namespace
}  // namespace bridgenav::filters
