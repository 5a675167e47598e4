#include "sim/simulation.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <glog/logging.h>

#include "core/io/atomic_file.h"
#include "core/io/readers.h"
#include "core/rotation.h"
#include "core/time.h"
#include "core/units.h"
#include "sim/profile_yaml.h"
#include "sim/satellites.h"

namespace bridgenav::sim {

SimulationResult RunSimulation(const Scenario& scenario, const ImuErrorProfile& imu_profile,
                               const GnssErrorProfile& gnss_profile, uint64_t seed,
                               bool keep_imu_error_components) {
  SimulationResult r;
  TruthOptions truth_options;
  truth_options.imu_rate_hz = imu_profile.sample_rate_hz;
  truth_options.t0_gps_s = scenario.t0_gps_s;
  truth_options.start_lla = scenario.start_lla;
  truth_options.dynamics = imu_profile.vehicle;
  truth_options.seed = seed;
  r.truth = GenerateTruth(scenario.profile, truth_options);
  VLOG(1) << "truth: " << scenario.name << ", " << r.truth.ideal_imu.size()
          << " IMU samples, " << scenario.profile.duration_s() << " s, "
          << scenario.profile.distance_m() << " m";

  const ImuErrorModel imu_model(imu_profile);
  r.imu = imu_model.Corrupt(r.truth.ideal_imu, seed,
                            keep_imu_error_components ? &r.imu_errors : nullptr);

  const std::vector<double> epochs = GnssEpochTimes(r.truth, gnss_profile.rate_hz);
  std::vector<int> sats =
      SimulateSatelliteCounts(epochs, scenario.AbsoluteOutages(), scenario.satellites, seed);
  const std::vector<bool> degraded = PartialFixesInOutages(
      epochs, scenario.AbsoluteOutages(), gnss_profile.outage_partial_fix_probability,
      gnss_profile.outage_partial_fix_block_s, seed, &sats);
  r.gnss = SimulateGnss(r.truth, gnss_profile, epochs, sats, seed, &degraded);
  if (imu_profile.odometer.enabled()) {
    r.odometer = SimulateOdometer(r.truth, imu_profile.odometer, seed);
  }
  VLOG(1) << "gnss: " << r.gnss.data.samples.size() << " fixes, " << r.gnss.no_fix_epochs
          << " epochs without fix, " << r.gnss.outlier_epochs << " outlier epochs";
  return r;
}

std::vector<ImuSample> SimulateStaticImuLog(const ImuErrorProfile& imu_profile,
                                            double duration_s, double heading_rad, uint64_t seed,
                                            ImuErrorComponents* components) {
  const Scenario s = StaticScenario(duration_s, heading_rad);
  TruthOptions o;
  o.imu_rate_hz = imu_profile.sample_rate_hz;
  o.t0_gps_s = s.t0_gps_s;
  o.start_lla = s.start_lla;
  const SimulatedTruth truth = GenerateTruth(s.profile, o);
  return ImuErrorModel(imu_profile).Corrupt(truth.ideal_imu, seed, components);
}

std::string ScenarioToYaml(const Scenario& scenario, const SimulationResult& result,
                           uint64_t seed) {
  std::ostringstream os;
  const NavState<double>& x0 = result.truth.states.front();
  const Eigen::Vector3d att0 = QnbToAttitude(x0.q_nb);
  os << "# bridgenav simulated scenario (docs/simulator.md)\n"
     << "name: " << scenario.name << "\n"
     << "description: \"" << scenario.description << "\"\n"
     << "seed: " << seed << "\n"
     << "start_lat_deg: "
     << io::FormatSignificant(RadToDeg(scenario.start_lla[0]), kNumberDigits) << "\n"
     << "start_lon_deg: "
     << io::FormatSignificant(RadToDeg(scenario.start_lla[1]), kNumberDigits) << "\n"
     << "start_h_m: " << io::FormatSignificant(scenario.start_lla[2], kNumberDigits)
     << "\n"
     << "t0_gps_s: " << io::FormatSignificant(scenario.t0_gps_s, kNumberDigits) << "\n"
     << "t0_gpst: \"" << FormatGpst(scenario.t0_gps_s) << "\"\n"
     << "duration_s: "
     << io::FormatSignificant(scenario.profile.duration_s(), kNumberDigits) << "\n"
     << "distance_m: "
     << io::FormatSignificant(scenario.profile.distance_m(), kNumberDigits) << "\n"
     << "imu_rate_hz: " << io::FormatSignificant(result.truth.imu_rate_hz, kNumberDigits)
     << "\n"
     << "initial_state:\n"
     << "  v_enu_mps: " << FormatVec3(x0.v_n, 1.0) << "\n"
     << "  roll_pitch_heading_deg: " << FormatVec3(att0, kRadToDeg) << "\n"
     << "satellites:\n"
     << "  open_sky_min: " << scenario.satellites.open_sky_min << "\n"
     << "  open_sky_max: " << scenario.satellites.open_sky_max << "\n"
     << "  edge_ramp_s: "
     << io::FormatSignificant(scenario.satellites.edge_ramp_s, kNumberDigits) << "\n"
     << "  no_fix_epochs: " << result.gnss.no_fix_epochs << "\n";
  if (result.gnss.degraded_fix_epochs > 0) {  // opt-in partial fixes inside outages
    os << "  degraded_fix_epochs: " << result.gnss.degraded_fix_epochs << "\n";
  }
  os
     << "outages:\n";
  for (const TimeWindow& w : scenario.outages) {
    os << "  - {label: \"" << w.label
       << "\", start_s: " << io::FormatSignificant(w.start, kNumberDigits)
       << ", end_s: " << io::FormatSignificant(w.end, kNumberDigits) << ", start_gps_s: "
       << io::FormatSignificant(w.start + scenario.t0_gps_s, kNumberDigits)
       << ", end_gps_s: "
       << io::FormatSignificant(w.end + scenario.t0_gps_s, kNumberDigits)
       << ", duration_s: " << io::FormatSignificant(w.duration(), kNumberDigits) << "}\n";
  }
  os << "segments:\n";
  for (const MotionSegment& s : scenario.profile.segments()) {
    os << "  - {kind: " << s.kind
       << ", t_start_s: " << io::FormatSignificant(s.t_start_s, kNumberDigits)
       << ", duration_s: " << io::FormatSignificant(s.duration_s, kNumberDigits)
       << ", end_speed_mps: " << io::FormatSignificant(s.end_speed_mps, kNumberDigits)
       << ", heading_change_deg: "
       << io::FormatSignificant(RadToDeg(s.heading_change_rad), kNumberDigits)
       << ", end_pitch_deg: "
       << io::FormatSignificant(RadToDeg(s.end_pitch_rad), kNumberDigits) << "}\n";
  }
  return os.str();
}

SensorSetup TrueSensorSetup(const ImuErrorProfile& imu_profile,
                            const GnssErrorProfile& gnss_profile) {
  SensorSetup setup;
  setup.l_ba_b = gnss_profile.lever_arm_b_m;
  const ImuNoiseModel noise = TrueNoiseModel(imu_profile);
  const double gyro_on = TurnOnBiasSigma(imu_profile, imu_profile.gyro);
  const double accel_on = TurnOnBiasSigma(imu_profile, imu_profile.accel);
  for (int i = 0; i < 3; ++i) {
    setup.p0_gyro_bias_sigma[i] = std::hypot(gyro_on, noise.gyro[i].gm_sigma);
    setup.p0_accel_bias_sigma[i] = std::hypot(accel_on, noise.accel[i].gm_sigma);
  }
  return setup;
}

Status WriteSimulation(const std::string& dir, const Scenario& scenario,
                       const ImuErrorProfile& imu_profile, const GnssErrorProfile& gnss_profile,
                       uint64_t seed, const SimulationResult& result,
                       const SimulationWriteOptions& options) {
  if (!(options.reference_rate_hz > 0.0)) {
    return Status::Error("reference_rate_hz: must be > 0");
  }
  BRIDGENAV_RETURN_IF_ERROR(io::MakeDirectories(dir));
  const std::string p = dir + "/";
  BRIDGENAV_RETURN_IF_ERROR(io::WriteImuCsv(p + "imu.csv", result.imu));
  if (options.write_ideal_imu) {
    BRIDGENAV_RETURN_IF_ERROR(io::WriteImuCsv(p + "imu_ideal.csv", result.truth.ideal_imu));
  }
  BRIDGENAV_RETURN_IF_ERROR(io::WriteGnssCsv(p + "gnss.csv", result.gnss.data.samples));
  if (!result.odometer.empty()) {
    BRIDGENAV_RETURN_IF_ERROR(io::WriteOdometerCsv(p + "odometer.csv", result.odometer));
  }
  const int decimation = std::max(
      1, static_cast<int>(std::lround(result.truth.imu_rate_hz / options.reference_rate_hz)));
  const Trajectory reference = TruthToTrajectory(result.truth, decimation);
  BRIDGENAV_RETURN_IF_ERROR(io::WriteTrajectoryCsv(p + "reference.csv", reference));

  std::ostringstream sats;
  sats << "# visible satellites per GNSS epoch; fix = num_satellites >= "
       << gnss_profile.min_satellites_for_fix << "\nt_gps_s,num_satellites,fix\n";
  for (size_t k = 0; k < result.gnss.epoch_t.size(); ++k) {
    const int n = result.gnss.num_satellites[k];
    sats << io::FormatSignificant(result.gnss.epoch_t[k], kNumberDigits) << "," << n
         << "," << (n >= gnss_profile.min_satellites_for_fix ? 1 : 0) << "\n";
  }
  BRIDGENAV_RETURN_IF_ERROR(io::WriteFileAtomically(p + "satellites.csv", sats.str()));
  BRIDGENAV_RETURN_IF_ERROR(
      io::WriteFileAtomically(p + "imu_profile.yaml", ImuErrorProfileToYaml(imu_profile)));
  BRIDGENAV_RETURN_IF_ERROR(WriteNoiseModel(TrueNoiseModel(imu_profile), p + "noise_model_true.yaml"));
  BRIDGENAV_RETURN_IF_ERROR(WriteNoiseModel(TrueNoiseModelTwoComponents(imu_profile),
                                            p + "noise_model_true_2gm.yaml"));
  BRIDGENAV_RETURN_IF_ERROR(
      io::WriteFileAtomically(p + "gnss_profile.yaml", GnssErrorProfileToYaml(gnss_profile)));
  BRIDGENAV_RETURN_IF_ERROR(
      io::WriteFileAtomically(p + "scenario.yaml", ScenarioToYaml(scenario, result, seed)));
  OutageSchedule schedule;
  schedule.relative_to_first_epoch = false;
  schedule.windows = scenario.AbsoluteOutages();
  BRIDGENAV_RETURN_IF_ERROR(
      io::WriteFileAtomically(p + "outages.yaml", OutageScheduleToYaml(schedule)));

  if (options.write_kfgins) {
    BRIDGENAV_RETURN_IF_ERROR(io::WriteKfGinsImu(p + "imu.txt", result.imu));
    BRIDGENAV_RETURN_IF_ERROR(io::WriteKfGinsGnss(p + "gnss.txt", result.gnss.data.samples,
                                                    options.kfgins_gnss_columns));
    BRIDGENAV_RETURN_IF_ERROR(io::WriteKfGinsTruth(p + "truth.nav", reference));
  }
  return Status::Ok();
}

}  // namespace bridgenav::sim
