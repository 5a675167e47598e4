// One complete simulation run: truth from a scenario, ideal and corrupted
// IMU, satellite counts, GNSS fixes, reference trajectory; and the writer of
// the output directory of `bridgenav simulate` (docs/simulator.md).
#ifndef BRIDGENAV_SIM_SIMULATION_H_
#define BRIDGENAV_SIM_SIMULATION_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/sensor_setup.h"
#include "core/status.h"
#include "core/types.h"
#include "sim/gnss_model.h"
#include "sim/imu_error_model.h"
#include "sim/scenarios.h"
#include "sim/truth.h"

namespace bridgenav::sim {

struct SimulationResult {
  SimulatedTruth truth;
  std::vector<ImuSample> imu;  // corrupted
  GnssSimulation gnss;
  // Wheel speed (sim/vehicle.h), empty when the profile has no odometer.
  std::vector<OdometerSample> odometer;
  ImuErrorComponents imu_errors;  // filled only if requested
};

// The IMU rate is the profile's sample_rate_hz, the GNSS rate the GNSS
// profile's rate_hz. Profiles must be valid (Validate()).
SimulationResult RunSimulation(const Scenario& scenario, const ImuErrorProfile& imu_profile,
                               const GnssErrorProfile& gnss_profile, uint64_t seed,
                               bool keep_imu_error_components = false);

// Static, level IMU log for identification (hours at 200 Hz): the ideal
// static IMU at the freeway start point (gravity and Earth rate only)
// corrupted by `imu_profile`. `components` (optional) receives the error
// components sample by sample (memory: ~150 bytes per sample).
std::vector<ImuSample> SimulateStaticImuLog(const ImuErrorProfile& imu_profile,
                                            double duration_s, double heading_rad, uint64_t seed,
                                            ImuErrorComponents* components = nullptr);

// The sensor setup of a simulated run (core/sensor_setup.h): the GNSS
// profile's lever arm, identity mounting (the simulator generates body-frame
// IMU data), zero time offset, and bias sigmas of P0 that cover the turn-on
// bias and the in-run coloured bias: sqrt(TurnOnBiasSigma^2 + sigma_gm^2)
// per axis with the moment-matched 1GMP of TrueNoiseModel. The other P0
// sigmas keep their defaults.
SensorSetup TrueSensorSetup(const ImuErrorProfile& imu_profile,
                            const GnssErrorProfile& gnss_profile);

struct SimulationWriteOptions {
  double reference_rate_hz = 10.0;  // reference.csv decimation (IMU rate if larger)
  bool write_ideal_imu = false;     // imu_ideal.csv
  bool write_kfgins = false;        // imu.txt, gnss.txt, truth.nav (KF-GINS formats)
  int kfgins_gnss_columns = 0;  // io::WriteKfGinsGnss: 7, 13 or 0 (auto)
};

// Writes into `dir` (created if needed): imu.csv, gnss.csv, odometer.csv
// (when the IMU profile has an odometer), reference.csv, satellites.csv, imu_profile.yaml, gnss_profile.yaml, scenario.yaml,
// outages.yaml (+ optional files). Each file is written atomically.
Status WriteSimulation(const std::string& dir, const Scenario& scenario,
                       const ImuErrorProfile& imu_profile, const GnssErrorProfile& gnss_profile,
                       uint64_t seed, const SimulationResult& result,
                       const SimulationWriteOptions& options);

// scenario.yaml content: name, start, t0, duration, distance, initial
// state, seed and the outage schedule (absolute and relative times).
std::string ScenarioToYaml(const Scenario& scenario, const SimulationResult& result,
                           uint64_t seed);

}  // namespace bridgenav::sim

#endif  // BRIDGENAV_SIM_SIMULATION_H_
