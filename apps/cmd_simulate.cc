// bridgenav simulate: paper-shaped scenarios (freeway, downtown) and static
// IMU logs with the micro-iBB-like IMU and u-blox-7-like GNSS models
// (docs/simulator.md). Thin: the work is in sim/.
#include <iostream>
#include <string>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "apps/common_flags.h"
#include "apps/subcommand.h"
#include "core/io/atomic_file.h"
#include "core/io/readers.h"
#include "core/units.h"
#include "sim/simulation.h"

DEFINE_double(duration_s, 7200.0, "Duration of the static scenario [s]");
DEFINE_double(static_heading_deg, 0.0, "Heading of the static scenario [deg, clockwise from north]");
DEFINE_string(imu_profile, "", "IMU error profile YAML (default: built-in micro_ibb_like)");
DEFINE_string(gnss_profile, "", "GNSS error profile YAML (default: built-in ublox7_like)");
DEFINE_bool(ideal_imu, false, "Also write imu_ideal.csv (error-free IMU)");
DEFINE_bool(kfgins, false, "Also write KF-GINS files imu.txt, gnss.txt, truth.nav");
DEFINE_double(reference_rate_hz, 10.0, "Rate of reference.csv [Hz] (at most the IMU rate)");

namespace bridgenav::apps {
namespace {

Status Simulate() {
  if (FLAGS_out.empty()) return Status::Error("--out DIR is required");
  if (FLAGS_seed < 0) return Status::Error("--seed: must be >= 0");
  BRIDGENAV_ASSIGN_OR_RETURN(
      const sim::Scenario scenario,
      sim::ScenarioByName(FLAGS_scenario, FLAGS_duration_s, DegToRad(FLAGS_static_heading_deg),
                          "--scenario"));
  sim::ImuErrorProfile imu_profile = sim::MicroIbbLikeProfile();
  if (!FLAGS_imu_profile.empty()) {
    BRIDGENAV_ASSIGN_OR_RETURN(imu_profile, sim::LoadImuErrorProfile(FLAGS_imu_profile));
  }
  sim::GnssErrorProfile gnss_profile = sim::Ublox7LikeProfile();
  if (!FLAGS_gnss_profile.empty()) {
    BRIDGENAV_ASSIGN_OR_RETURN(gnss_profile, sim::LoadGnssErrorProfile(FLAGS_gnss_profile));
  }
  VLOG(1) << "effective IMU profile:\n" << sim::ImuErrorProfileToYaml(imu_profile);
  VLOG(1) << "effective GNSS profile:\n" << sim::GnssErrorProfileToYaml(gnss_profile);
  const uint64_t seed = static_cast<uint64_t>(FLAGS_seed);
  const sim::SimulationResult result =
      sim::RunSimulation(scenario, imu_profile, gnss_profile, seed);
  sim::SimulationWriteOptions options;
  options.reference_rate_hz = FLAGS_reference_rate_hz;
  options.write_ideal_imu = FLAGS_ideal_imu;
  options.write_kfgins = FLAGS_kfgins;
  options.kfgins_gnss_columns = FLAGS_kfgins_gnss_columns;
  // All files appear together or not at all (staged, then moved into --out).
  io::StagedDirectory staged;
  BRIDGENAV_RETURN_IF_ERROR(staged.Open(FLAGS_out));
  BRIDGENAV_RETURN_IF_ERROR(sim::WriteSimulation(staged.staging_dir(), scenario, imu_profile,
                                                 gnss_profile, seed, result, options));
  BRIDGENAV_RETURN_IF_ERROR(staged.CommitAll());
  std::cout << "scenario " << scenario.name << ": " << scenario.profile.duration_s() << " s, "
            << scenario.profile.distance_m() << " m, " << result.imu.size() << " IMU samples, "
            << result.gnss.data.samples.size() << " GNSS fixes (" << result.gnss.no_fix_epochs
            << " epochs without fix), " << scenario.outages.size() << " outages -> "
            << FLAGS_out << "\n";
  return Status::Ok();
}

int RunSimulate() { return ExitCode("simulate", Simulate()); }

BRIDGENAV_SUBCOMMAND(Subcommand{
    "simulate",
    "simulate IMU, GNSS, odometer and reference for the freeway/freeway-v1/downtown/static "
    "scenarios",
    "bridgenav simulate --scenario freeway|freeway-v1|downtown|static --seed N --out DIR "
    "[--imu_profile p.yaml] [--gnss_profile p.yaml] [--duration_s S] [--kfgins]",
    "cmd_simulate.cc", &RunSimulate, {"out", "seed", "kfgins_gnss_columns", "scenario"}});

}  // namespace
}  // namespace bridgenav::apps
