// End-to-end simulation: outputs written, readable by the project readers,
// deterministic per seed; outages appear as missing fixes.
#include "sim/simulation.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "core/geodesy.h"
#include "core/io/readers.h"
#include "core/outages.h"
#include "sim/outages.h"
#include "tests/test_util/files.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav::sim {
namespace {

using ::bridgenav::testing::ReadText;

TEST(Simulation, FreewayOutputsReadBackAndOutagesAreGaps) {
  const Scenario s = FreewayScenario();
  const SimulationResult r = RunSimulation(s, MicroIbbLikeProfile(), Ublox7LikeProfile(), 42);
  // One fix per second except inside the five outages (350 s in total).
  EXPECT_EQ(r.gnss.epoch_t.size(), static_cast<size_t>(s.profile.duration_s()) + 1);
  EXPECT_EQ(r.gnss.no_fix_epochs, 30 + 180 + 60 + 50 + 30);
  const std::vector<TimeWindow> detected = DetectOutages(r.gnss.data, 5.0);
  ASSERT_EQ(detected.size(), 5u);
  const std::vector<TimeWindow> expected = s.AbsoluteOutages();
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(detected[i].start, expected[i].start, 1e-6);
    EXPECT_NEAR(detected[i].end, expected[i].end, 1e-6);
  }

  const ::bridgenav::testing::TempDir temp_dir("bridgenav_sim");
  const std::string dir = temp_dir.File("sim_freeway");
  SimulationWriteOptions o;
  o.write_kfgins = true;
  ASSERT_TRUE(WriteSimulation(dir, s, MicroIbbLikeProfile(), Ublox7LikeProfile(), 42, r, o).ok());
  const StatusOr<ImuData> imu = io::ReadImuCsv(dir + "/imu.csv");
  ASSERT_TRUE(imu.ok()) << imu.status().message();
  ASSERT_EQ(imu->samples.size(), r.imu.size());
  EXPECT_NEAR(imu->samples[1000].dvel.z(), r.imu[1000].dvel.z(), 1e-12);
  const StatusOr<GnssData> gnss = io::ReadGnssCsv(dir + "/gnss.csv");
  ASSERT_TRUE(gnss.ok()) << gnss.status().message();
  ASSERT_EQ(gnss->samples.size(), r.gnss.data.samples.size());
  EXPECT_EQ(gnss->samples[10].num_satellites, r.gnss.data.samples[10].num_satellites);
  const StatusOr<Trajectory> ref = io::ReadTrajectoryCsv(dir + "/reference.csv");
  ASSERT_TRUE(ref.ok()) << ref.status().message();
  // 10 Hz reference over the whole drive, starting at the initial state.
  EXPECT_NEAR(static_cast<double>(ref->size()), s.profile.duration_s() * 10.0, 2.0);
  EXPECT_LT(EnuDifference(s.start_lla, ref->front().state.lla).norm(), 1e-6);
  EXPECT_LT(EnuDifference(r.truth.states.back().lla, ref->back().state.lla).norm(), 1e-6);
  // Profiles and schedule written beside the data are loadable.
  EXPECT_TRUE(LoadImuErrorProfile(dir + "/imu_profile.yaml").ok());
  EXPECT_TRUE(LoadGnssErrorProfile(dir + "/gnss_profile.yaml").ok());
  const StatusOr<OutageSchedule> sched = LoadOutageSchedule(dir + "/outages.yaml");
  ASSERT_TRUE(sched.ok()) << sched.status().message();
  EXPECT_EQ(sched->windows.size(), 5u);
  EXPECT_NE(ReadText(dir + "/scenario.yaml").find("#2 skyway"), std::string::npos);
  EXPECT_TRUE(io::ReadKfGinsTruth(dir + "/truth.nav").ok());
}

TEST(Simulation, SameSeedSameFilesDifferentSeedDifferent) {
  const Scenario s = StaticScenario(30.0, 0.5);
  const ::bridgenav::testing::TempDir temp_dir("bridgenav_sim");
  const std::string a = temp_dir.File("sim_a"), b = temp_dir.File("sim_b"),
                    c = temp_dir.File("sim_c");
  for (const auto& [dir, seed] : {std::make_pair(a, 1), std::make_pair(b, 1), std::make_pair(c, 2)}) {
    const SimulationResult r = RunSimulation(s, MicroIbbLikeProfile(), Ublox7LikeProfile(), seed);
    ASSERT_TRUE(WriteSimulation(dir, s, MicroIbbLikeProfile(), Ublox7LikeProfile(), seed, r,
                                SimulationWriteOptions())
                    .ok());
  }
  for (const char* f : {"/imu.csv", "/gnss.csv", "/reference.csv", "/satellites.csv"}) {
    EXPECT_EQ(ReadText(a + f), ReadText(b + f)) << f;
  }
  EXPECT_NE(ReadText(a + "/imu.csv"), ReadText(c + "/imu.csv"));
  EXPECT_NE(ReadText(a + "/gnss.csv"), ReadText(c + "/gnss.csv"));
  EXPECT_EQ(ReadText(a + "/reference.csv"), ReadText(c + "/reference.csv"));  // truth has no noise
}

TEST(Simulation, InjectOutagesIntoASimulatedRecordByRelativeSchedule) {
  const Scenario s = StaticScenario(120.0, 0.0);
  SimulationResult r = RunSimulation(s, ZeroImuErrorProfile(), Ublox7LikeProfile(), 3);
  ASSERT_EQ(r.gnss.data.samples.size(), 121u);
  OutageSchedule sched;
  sched.windows = {{30.0, 60.0, "cut"}};
  const StatusOr<OutageReport> rep = ApplyOutages(sched, &r.gnss.data);
  ASSERT_TRUE(rep.ok());
  EXPECT_EQ(rep->removed, 30);
  const std::vector<TimeWindow> gaps = DetectOutages(r.gnss.data, 5.0);
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_NEAR(gaps[0].start - s.t0_gps_s, 30.0, 1e-6);
  EXPECT_NEAR(gaps[0].duration(), 30.0, 1e-6);
}

TEST(Simulation, StaticImuLogForIdentification) {
  // 60 s at 200 Hz with only the white noise on: mean specific force is
  // gravity (the white-noise mean over 12000 samples has std
  // 220 ug sqrt(200 Hz) / sqrt(12000) = 0.028 mg = 2.8e-4 m/s^2), and the
  // record is level; tolerance 5 sigma = 1.4e-3 m/s^2.
  ImuErrorProfile p = ZeroImuErrorProfile();
  p.accel.white_noise = MicroIbbLikeProfile().accel.white_noise;
  ImuErrorComponents c;
  const std::vector<ImuSample> log = SimulateStaticImuLog(p, 60.0, 0.0, 9, &c);
  ASSERT_EQ(log.size(), 12000u);
  ASSERT_EQ(c.accel_white_dvel.size(), 12000u);
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (const ImuSample& s : log) f += s.dvel / s.dt;
  f /= static_cast<double>(log.size());
  const Scenario s = StaticScenario(1.0, 0.0);
  EXPECT_NEAR(f.z(), GeographicLibNormalGravity(s.start_lla.x(), s.start_lla.z()), 1.4e-3);
  EXPECT_NEAR(f.x(), 0.0, 1.4e-3);
  EXPECT_NEAR(f.y(), 0.0, 1.4e-3);
}

}  // namespace
}  // namespace bridgenav::sim

namespace bridgenav::sim {
namespace {

// The simulator's truth in the estimators' terms: the GNSS profile's lever
// arm and P0 bias sigmas that cover turn-on plus in-run bias.
TEST(TrueSensorSetupTest, LeverArmAndBiasSigmasComeFromTheProfiles) {
  const ImuErrorProfile imu = MicroIbbLikeProfile();
  GnssErrorProfile gnss = Ublox7LikeProfile();
  gnss.lever_arm_b_m = Eigen::Vector3d(0.1, 1.2, 1.5);
  const SensorSetup s = TrueSensorSetup(imu, gnss);
  EXPECT_EQ(s.l_ba_b, gnss.lever_arm_b_m);
  EXPECT_TRUE(s.C_bs.isIdentity(0.0));
  // Gyro x: turn-on 0.5 dps uniform -> 0.2887 dps; in-run 0.0117 dps.
  const double on = DegToRad(0.5) / std::sqrt(3.0);
  const double gm = TrueNoiseModel(imu).gyro[0].gm_sigma;
  EXPECT_NEAR(s.p0_gyro_bias_sigma[0], std::sqrt(on * on + gm * gm), 1e-15);
  EXPECT_GT(s.p0_accel_bias_sigma[2], MilliGToMps2(30.0) / std::sqrt(3.0));
  EXPECT_TRUE(s.Validate().ok());
}

}  // namespace
}  // namespace bridgenav::sim
