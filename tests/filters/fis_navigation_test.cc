// The FIS in the loop of the FIS-SOEKF (solution fs through RunNavigation):
// on a simulated drive whose GNSS reports its true error std, the R scales
// stay near neutral; with R inflated 10x (the reported std x sqrt(10)) the
// FIS lowers mu toward 1/10 and the innovations become consistent again,
// where the SOEKF without FIS stays pessimistic (NIS ~ 6 / 10).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "core/run_config.h"
#include "core/sensor_setup.h"
#include "filters/navigation.h"
#include "sim/scenarios.h"
#include "sim/simulation.h"

namespace bridgenav::filters {
namespace {

struct Epochs {
  std::vector<double> t, nis;
  std::vector<Eigen::Matrix<double, 6, 1>> mu;
  std::vector<double> eta;
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

Epochs RunDrive(Solution solution, double r_factor) {
  sim::ImuErrorProfile imu = sim::MicroIbbLikeProfile();
  imu.quantization_mode = sim::QuantizationMode::kNone;
  imu.gyro.gm2_sigma.setZero();
  imu.accel.gm2_sigma.setZero();
  sim::GnssErrorProfile gp = sim::ZeroGnssErrorProfile();
  gp.white_sigma_m = Eigen::Vector3d(1.0, 1.0, 2.0);
  gp.vel_white_sigma_mps = Eigen::Vector3d::Constant(0.05);
  sim::Scenario sc = sim::FreewayScenario();
  sc.outages.clear();
  const sim::SimulationResult r = sim::RunSimulation(sc, imu, gp, 11);
  std::vector<GnssSample> gnss = r.gnss.data.samples;
  for (GnssSample& g : gnss) {
    g.pos_std *= std::sqrt(r_factor);
    g.vel_std *= std::sqrt(r_factor);
  }
  RunConfig c;
  c.constraints.enabled = "none";  // the FIS alone
  // The drive's GNSS error is white with the reported std, so R is right
  // only without the GNSS error states: with them R keeps the 0.42 white
  // share of the std (filters/ins_gnss_filter.h) and the FIS raises mu to
  // about 5, as it should for an R that is 5x too small.
  c.gnss.error_states = GnssErrorStatesMode::kOff;
  c.filter.solution = solution;
  c.fis.rule_file = std::string(BRIDGENAV_SOURCE_DIR) + "/data/fis/fis_soekf.fll";
  NavigationOptions o = NavigationOptionsFromConfig(c, sim::TrueNoiseModel(imu)).value();
  o.init.method = InitMethod::kStatic;
  o.P0 = InitialCovariance(sim::TrueSensorSetup(imu, gp));
  o.output_interval_s = 1.0;
  Epochs e;
  o.on_gnss_epoch = [&e](const GnssEpochRecord& rec) {
    if (!rec.report->accepted) return Status::Ok();
    e.t.push_back(rec.sample->t);
    e.nis.push_back(rec.report->nis);
    Eigen::Matrix<double, 6, 1> mu = Eigen::Matrix<double, 6, 1>::Ones();
    for (int i = 0; i < rec.mu.size(); ++i) mu[i] = rec.mu[i];
    e.mu.push_back(mu);
    e.eta.push_back(rec.eta);
    return Status::Ok();
  };
  VectorImuSource src(r.imu);
  EXPECT_TRUE(RunNavigation(o, &src, gnss, nullptr, [](const TrajectoryPoint&) {
                return Status::Ok();
              }).ok());
  return e;
}

struct LastHalf {
  double mean_nis = 0.0;
  double median_mu[6] = {};
  double median_eta = 0.0;
};

LastHalf Summarise(const Epochs& e) {
  LastHalf s;
  const size_t from = e.t.size() / 2;
  std::vector<double> nis(e.nis.begin() + from, e.nis.end());
  for (double v : nis) s.mean_nis += v / nis.size();
  for (int i = 0; i < 6; ++i) {
    std::vector<double> mu;
    for (size_t k = from; k < e.mu.size(); ++k) mu.push_back(e.mu[k][i]);
    s.median_mu[i] = Median(mu);
  }
  s.median_eta = Median(std::vector<double>(e.eta.begin() + from, e.eta.end()));
  std::printf("mean NIS %.2f, median mu %.2f %.2f %.2f %.2f %.2f %.2f, median eta %.2f\n",
              s.mean_nis, s.median_mu[0], s.median_mu[1], s.median_mu[2], s.median_mu[3],
              s.median_mu[4], s.median_mu[5], s.median_eta);
  return s;
}

TEST(FisNavigationTest, WellTunedFilterStaysNearNeutral) {
  const LastHalf s = Summarise(RunDrive(Solution::kFs, 1.0));
  for (double mu : s.median_mu) {
    EXPECT_GT(mu, 0.5);
    EXPECT_LT(mu, 2.0);
  }
  EXPECT_GT(s.median_eta, 0.5);
  EXPECT_LT(s.median_eta, 2.0);
  // NIS of a consistent 6-dim update is 6.
  EXPECT_GT(s.mean_nis, 4.0);
  EXPECT_LT(s.mean_nis, 8.0);
}

TEST(FisNavigationTest, RecoversFromTenTimesInflatedR) {
  const LastHalf fixed = Summarise(RunDrive(Solution::kSoekfGm, 10.0));
  const LastHalf fs = Summarise(RunDrive(Solution::kFs, 10.0));
  // Without the FIS the innovations are 1/10 of what the filter expects.
  EXPECT_LT(fixed.mean_nis, 1.5);
  // The FIS brings mu to ~1/10 (the bound mu_min = 0.1 allows exactly the
  // correction) and the NIS back toward 6.
  for (double mu : fs.median_mu) {
    EXPECT_LT(mu, 0.3);
  }
  EXPECT_GT(fs.mean_nis, 3.0);
}

}  // namespace
}  // namespace bridgenav::filters
