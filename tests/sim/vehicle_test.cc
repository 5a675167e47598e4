// Tests of the vehicle and odometer sections of the IMU profile, the
// simulated odometer's deterministic properties, and the opt-in partial
// fixes inside outages (issue 11, "Simulator").
#include "sim/vehicle.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/io/readers.h"
#include "core/units.h"
#include "sim/gnss_model.h"
#include "sim/imu_error_model.h"
#include "sim/satellites.h"
#include "sim/scenarios.h"
#include "sim/simulation.h"
#include "tests/test_util/files.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav::sim {
namespace {

using ::bridgenav::testing::TempDir;

std::string Write(const TempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = dir.File(name);
  std::ofstream(path) << text;
  return path;
}

TEST(VehicleProfileYaml, RoundTripOfTheVehicleAndOdometerSections) {
  const TempDir dir("bridgenav_sim");
  ImuErrorProfile p = MicroIbbLikeProfile();
  p.vehicle.sideslip_rad_per_mps2 = 0.2 * kDegToRad;
  p.vehicle.pitch_rad_per_mps2 = 0.15 * kDegToRad;
  p.vehicle.vibration_roll_rad = 0.03 * kDegToRad;
  p.vehicle.vibration_vertical_mps2 = 0.2;
  p.vehicle.vibration_min_hz = 12.0;
  p.odometer.scale_factor = -0.005;
  p.odometer.lever_arm_b_m = Eigen::Vector3d(0.0, -1.2, -0.3);
  const StatusOr<ImuErrorProfile> q =
      LoadImuErrorProfile(Write(dir, "p.yaml", ImuErrorProfileToYaml(p)));
  ASSERT_TRUE(q.ok()) << q.status().message();
  EXPECT_NEAR(q->vehicle.sideslip_rad_per_mps2, p.vehicle.sideslip_rad_per_mps2, 1e-15);
  EXPECT_NEAR(q->vehicle.pitch_rad_per_mps2, p.vehicle.pitch_rad_per_mps2, 1e-15);
  EXPECT_NEAR(q->vehicle.vibration_roll_rad, p.vehicle.vibration_roll_rad, 1e-15);
  EXPECT_EQ(q->vehicle.vibration_pitch_rad, 0.0);
  EXPECT_EQ(q->vehicle.vibration_vertical_mps2, 0.2);
  EXPECT_EQ(q->vehicle.vibration_min_hz, 12.0);
  EXPECT_EQ(q->vehicle.vibration_max_hz, 20.0);
  EXPECT_EQ(q->odometer.rate_hz, 10.0);
  EXPECT_EQ(q->odometer.distance_per_tick_m, 0.02);
  EXPECT_NEAR(q->odometer.scale_factor, -0.005, 1e-15);
  EXPECT_EQ(q->odometer.white_noise_mps, 0.02);
  EXPECT_EQ(q->odometer.lever_arm_b_m, p.odometer.lever_arm_b_m);
  // The bundled file holds the built-in odometer and no dynamics.
  const StatusOr<ImuErrorProfile> f = LoadImuErrorProfile(
      std::string(BRIDGENAV_SOURCE_DIR) + "/data/profiles/micro_ibb_like.yaml");
  ASSERT_TRUE(f.ok()) << f.status().message();
  const OdometerProfile o = DefaultOdometerProfile();
  EXPECT_EQ(f->odometer.rate_hz, o.rate_hz);
  EXPECT_EQ(f->odometer.distance_per_tick_m, o.distance_per_tick_m);
  EXPECT_NEAR(f->odometer.scale_factor, o.scale_factor, 1e-15);
  EXPECT_EQ(f->odometer.white_noise_mps, o.white_noise_mps);
  EXPECT_FALSE(f->vehicle.any());
  // A profile without the sections: no odometer, no dynamics.
  const StatusOr<ImuErrorProfile> bare = LoadImuErrorProfile(Write(dir, "bare.yaml", "name: x\n"));
  ASSERT_TRUE(bare.ok());
  EXPECT_FALSE(bare->odometer.enabled());
  EXPECT_FALSE(bare->vehicle.any());
}

TEST(VehicleProfileYaml, StrictErrorsNameFileLineAndKey) {
  const TempDir dir("bridgenav_sim");
  struct Case {
    std::string text, expect;
  };
  const Case cases[] = {
      {"vehicle:\n  sideslip_deg: 0.2\n", "bad0.yaml:2: field 'vehicle.sideslip_deg': unknown"},
      {"odometer:\n  rate_hz: 10\n  ticks_m: 0.02\n", "bad1.yaml:3: field 'odometer.ticks_m'"},
      {"odometer:\n  distance_per_tick_m: 0.02\n", "field 'odometer.rate_hz'"},
      {"odometer:\n  rate_hz: -1\n", "field 'odometer.rate_hz': must be in [0, 1000]"},
      {"odometer:\n  rate_hz: 10\n  scale_factor_percent: 30\n",
       "field 'odometer.scale_factor_percent': implausible"},
      {"odometer:\n  rate_hz: 10\n  white_noise_mps: -0.1\n", "field 'odometer.white_noise_mps'"},
      {"odometer:\n  rate_hz: 10\n  lever_arm_rfu_m: [0, 1]\n", "bad6.yaml:3"},
      {"vehicle:\n  vibration_frequency_hz: [20, 10]\n", "field 'vehicle.vibration_frequency_hz'"},
      {"vehicle:\n  vibration_roll_deg: 5\n", "field 'vehicle.vibration_roll_deg': must be in"},
      {"vehicle:\n  pitch_deg_per_mps2: x\n", "bad9.yaml:2: field 'vehicle.pitch_deg_per_mps2'"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string path = Write(dir, "bad" + std::to_string(i++) + ".yaml", c.text);
    const StatusOr<ImuErrorProfile> p = LoadImuErrorProfile(path);
    ASSERT_FALSE(p.ok()) << c.text;
    EXPECT_NE(p.status().message().find(c.expect), std::string::npos) << p.status().message();
  }
}

SimulationResult Simulate(const Scenario& s, const ImuErrorProfile& imu,
                          const GnssErrorProfile& gnss, uint64_t seed) {
  return RunSimulation(s, imu, gnss, seed);
}

// The odometer's deterministic properties: a stopped wheel reads exactly 0,
// the summed speeds are whole ticks of the scaled true distance, and the
// odometer changes no other output.
TEST(SimulatedOdometer, TicksStandstillAndIndependence) {
  const Scenario s = FreewayScenario();
  ImuErrorProfile with = MicroIbbLikeProfile();
  ImuErrorProfile without = with;
  without.odometer = OdometerProfile();
  const SimulationResult a = Simulate(s, with, Ublox7LikeProfile(), 3);
  const SimulationResult b = Simulate(s, without, Ublox7LikeProfile(), 3);
  EXPECT_TRUE(b.odometer.empty());
  // 10 Hz over the 704.3 s drive, the first sample 0.1 s after the start.
  ASSERT_EQ(a.odometer.size(),
            static_cast<size_t>(std::floor(s.profile.duration_s() * 10.0 + 1e-9)));
  // Same IMU and GNSS with and without the odometer (own random stream).
  ASSERT_EQ(a.imu.size(), b.imu.size());
  for (size_t k = 0; k < a.imu.size(); k += 101) EXPECT_EQ(a.imu[k].dvel, b.imu[k].dvel);
  ASSERT_EQ(a.gnss.data.samples.size(), b.gnss.data.samples.size());
  for (size_t k = 0; k < a.gnss.data.samples.size(); ++k) {
    EXPECT_EQ(a.gnss.data.samples[k].lla, b.gnss.data.samples[k].lla);
  }
  std::vector<double> truth;
  const OdometerProfile& o = with.odometer;
  const std::vector<OdometerSample> noiseless = [&] {
    OdometerProfile q = o;
    q.white_noise_mps = 0.0;
    return SimulateOdometer(a.truth, q, 3, &truth);
  }();
  double sum_ticks = 0.0, sum_truth = 0.0;
  int standstill = 0;
  for (size_t k = 0; k < noiseless.size(); ++k) {
    const double dist = noiseless[k].speed_mps * 0.1;
    // A whole number of ticks per interval.
    EXPECT_NEAR(dist / o.distance_per_tick_m, std::round(dist / o.distance_per_tick_m), 1e-6);
    sum_ticks += dist;
    sum_truth += truth[k] * 0.1;
    if (truth[k] == 0.0) {
      EXPECT_EQ(a.odometer[k].speed_mps, 0.0);
      ++standstill;
    }
    EXPECT_NEAR(a.odometer[k].std_mps, o.ReportedStd(), 1e-15);
  }
  // 30 s alignment + two 5 s waits (+ the first intervals of each stop).
  EXPECT_GE(standstill, 390);
  // The tick count is floor((1 + s) D / d): within one tick of the scaled distance.
  EXPECT_NEAR(sum_ticks, (1.0 + o.scale_factor) * sum_truth, o.distance_per_tick_m);
  EXPECT_NEAR(sum_truth, s.profile.distance_m(), 0.5);
}

// Opt-in partial fixes inside outages: off by default (no change to the
// satellite counts); on, part of each window has 4-5 satellites and a fix
// whose reported and actual errors are scaled by the DOP factor.
TEST(PartialFixInOutages, DegradesPartOfEachWindowWhenOn) {
  const Scenario s = DowntownScenario();
  GnssErrorProfile g = Ublox7LikeProfile();
  const ImuErrorProfile imu = MicroIbbLikeProfile();
  const SimulationResult off = Simulate(s, imu, g, 5);
  EXPECT_EQ(off.gnss.degraded_fix_epochs, 0);
  g.outage_partial_fix_probability = 0.4;
  g.outage_partial_fix_block_s = 10.0;
  g.outage_partial_fix_dop_factor = 3.0;
  const SimulationResult on = Simulate(s, imu, g, 5);
  const std::vector<TimeWindow> windows = s.AbsoluteOutages();
  int outage_epochs = 0;
  for (double t : on.gnss.epoch_t) {
    for (const TimeWindow& w : windows) outage_epochs += w.Contains(t) ? 1 : 0;
  }
  EXPECT_EQ(outage_epochs, 810);
  // 81 blocks of 10 s, p = 0.4: 32 +- 4.4 expected; [20, 45] is 3 sigma.
  EXPECT_GT(on.gnss.degraded_fix_epochs, 200);
  EXPECT_LT(on.gnss.degraded_fix_epochs, 450);
  EXPECT_EQ(off.gnss.no_fix_epochs - on.gnss.no_fix_epochs, on.gnss.degraded_fix_epochs);
  // Every window keeps some epochs without a fix and gets no fix outside
  // the blocks; the degraded fixes carry 4-5 satellites and the scaled std.
  const double base_h = std::hypot(g.gm_sigma_m[0], g.white_sigma_m[0]);
  int degraded = 0;
  for (const GnssSample& f : on.gnss.data.samples) {
    bool inside = false;
    for (const TimeWindow& w : windows) inside = inside || w.Contains(f.t);
    if (!inside) continue;
    ++degraded;
    ASSERT_TRUE(f.num_satellites == 4 || f.num_satellites == 5);
    EXPECT_NEAR(f.pos_std[0], g.Inflation(f.num_satellites) * 3.0 * base_h, 1e-12);
  }
  EXPECT_EQ(degraded, on.gnss.degraded_fix_epochs);
  // Actual errors scaled as reported: RMS of the east error over the
  // degraded epochs / reported std within [0.5, 1.5] (the 1GMP part is
  // correlated over 60 s, so few independent values: a loose band that still
  // fails for a missing factor 3).
  double ss = 0.0, ss_std = 0.0;
  for (size_t k = 0; k < on.gnss.epoch_t.size(); ++k) {
    const int n = on.gnss.num_satellites[k];
    bool inside = false;
    for (const TimeWindow& w : windows) inside = inside || w.Contains(on.gnss.epoch_t[k]);
    if (!inside || n < 4) continue;
    ss += on.gnss.pos_error_enu[k].head<2>().squaredNorm() / 2.0;
    const double sd = g.Inflation(n) * 3.0 * base_h;
    ss_std += sd * sd;
  }
  const double ratio = std::sqrt(ss / ss_std);
  std::printf("degraded fixes: %d epochs, error RMS / reported std %.2f\n",
              on.gnss.degraded_fix_epochs, ratio);
  EXPECT_GT(ratio, 0.5);
  EXPECT_LT(ratio, 1.5);
  // Outside the outages nothing changes.
  for (size_t k = 0; k < on.gnss.epoch_t.size(); ++k) {
    bool inside = false;
    for (const TimeWindow& w : windows) inside = inside || w.Contains(on.gnss.epoch_t[k]);
    if (!inside) {
      ASSERT_EQ(on.gnss.num_satellites[k], off.gnss.num_satellites[k]);
    }
  }
  // YAML: the keys reload, and are written only when on.
  const TempDir dir("bridgenav_sim");
  EXPECT_EQ(GnssErrorProfileToYaml(Ublox7LikeProfile()).find("outage_partial"), std::string::npos);
  const StatusOr<GnssErrorProfile> q =
      LoadGnssErrorProfile(Write(dir, "g.yaml", GnssErrorProfileToYaml(g)));
  ASSERT_TRUE(q.ok()) << q.status().message();
  EXPECT_EQ(q->outage_partial_fix_probability, 0.4);
  EXPECT_EQ(q->outage_partial_fix_dop_factor, 3.0);
  const StatusOr<GnssErrorProfile> bad = LoadGnssErrorProfile(
      Write(dir, "bad.yaml", "outage_partial_fix_probability: 1.5\n"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("outage_partial_fix_probability"), std::string::npos);
}

TEST(SimulationOutput, WritesTheOdometerFileThatReadsBack) {
  const TempDir dir("bridgenav_sim");
  const Scenario s = FreewayScenario();
  const ImuErrorProfile imu = MicroIbbLikeProfile();
  const GnssErrorProfile gnss = Ublox7LikeProfile();
  const SimulationResult r = Simulate(s, imu, gnss, 1);
  ASSERT_TRUE(WriteSimulation(dir.path(), s, imu, gnss, 1, r, SimulationWriteOptions()).ok());
  const auto odo = io::ReadOdometerCsv(dir.File("odometer.csv"));
  ASSERT_TRUE(odo.ok()) << odo.status().message();
  ASSERT_EQ(odo->size(), r.odometer.size());
  for (size_t k = 0; k < odo->size(); ++k) {
    EXPECT_EQ((*odo)[k].t, r.odometer[k].t);
    EXPECT_EQ((*odo)[k].speed_mps, r.odometer[k].speed_mps);
  }
  const StatusOr<ImuErrorProfile> p = LoadImuErrorProfile(dir.File("imu_profile.yaml"));
  ASSERT_TRUE(p.ok()) << p.status().message();
  EXPECT_EQ(p->odometer.rate_hz, 10.0);
}

}  // namespace
}  // namespace bridgenav::sim
