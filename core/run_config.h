// The settings of `bridgenav run`: one options struct for the online filters
// (SPEC section 4), the outage smoother (section 5) and the output
// (section 6), read from a nested YAML file (--run_config) and from flat
// command-line flags. docs/configuration.md has the tables and an example;
// data/config/run_example.yaml lists every key with its default.
//
// Members carry the same names as the YAML keys, with their units (edge
// units such as deg, mg, deg/s: they are converted to SI once, by
// MakeSensorSetup). ALL DEFAULTS LIVE HERE, in the member initialisers.
// Relative paths are relative to the current working directory.
//
//   imu:                       IMU record (every subcommand that reads an IMU
//                              takes the same settings as flags, ImuFlagName)
//     file: ""                 path (required by `run`)
//     format: csv              csv (project CSV) | kfgins | drive0708 | columns
//                              (any column CSV, the keys below) | adis16405
//                              (docs/formats.md)
//     rate_hz: 0               IMU rate [Hz]: required by columns/adis16405
//                              without a time column; else 0 = from the time
//                              stamps, > 0 = checked against them (1 %)
//     gps_week: -1             kfgins: GPS week of its seconds-of-week (>= 0,
//                              required); columns: the time column is seconds of
//                              this week; -1 = absolute GPS seconds
//     tag_file: ""             drive0708 only: the RTKLIB .tag time-tag file
//                              ("" = the IMU file name + ".tag")
//     columns_gyro: [0, 1, 2]  columns: 0-based gyro x, y, z columns
//     columns_acc: [3, 4, 5]   columns: 0-based accelerometer x, y, z columns
//     columns_gyro_unit: dps   columns: dps | rad_per_s
//     columns_acc_unit: g      columns: g | mps2
//     columns_header_lines: 1  columns: lines before the data (>= 0)
//     columns_time: -1         columns: 0-based time column; -1 = none (rate_hz)
//     columns_time_unit_s: 1   columns: seconds per unit of the time column (> 0)
//     columns_delimiter: ","   columns: "," | ";" | tab | space (runs of blanks)
//     time_tag: end            columns/adis16405: the stamp names the end (the
//                              project's convention) or the start of the interval
//     axes: ""                 columns/adis16405: sensor axis and sign for body
//                              x, y, z (RFU), e.g. "y,x,-z" for a forward-right-
//                              down IMU; "" = the sensor is RFU
//   gnss:                      GNSS solution (.pos RTKLIB, .nmea NMEA, else CSV)
//     file: ""                 path (required by `run`)
//     position_std_source: fixed  fallback when the file gives no std: fixed
//                              (position_std_m) | hdop (NMEA HDOP: horizontal
//                              error HDOP x uere_m, sigma_E = sigma_N = that /
//                              sqrt(2); fixes without HDOP: position_std_m)
//     position_std_m: 5        horizontal 1-sigma of the fixed fallback [m]
//     uere_m: 3                user equivalent range error for hdop [m]
//     vertical_std_ratio: 1.5  vertical sigma = ratio x horizontal sigma
//     velocity_std_mps: 0.2    velocity 1-sigma fallback, per axis [m/s]
//     outages_file: ""         outage schedule YAML (sim/outages.h, the simulator's
//                              outages.yaml): its epochs are cut from the GNSS
//                              input before the filter sees it; "" = none
//   sensor:                    SensorSetup (core/sensor_setup.h)
//     lever_arm_m: [0, 0, 0]   l_ba_b, IMU -> antenna, body right/forward/up [m]
//     mounting_rpy_deg: [0, 0, 0]  C_bs from roll/pitch/yaw [deg]
//     imu_time_offset_s: 0     t_gps = t_imu + offset [s]
//     p0_pos_sigma_enu_m: [5, 5, 10]       P0 position E/N/U [m]
//     p0_vel_sigma_enu_mps: [0.5, 0.5, 0.5]  P0 velocity E/N/U [m/s]
//     p0_roll_pitch_sigma_deg: 2           P0 roll and pitch [deg]
//     p0_heading_sigma_deg: 10             P0 heading [deg]
//     p0_gyro_bias_sigma_dps: [0.5, 0.5, 0.5]  P0 gyro bias x/y/z [deg/s]
//                              (covers a micro-iBB-like turn-on bias)
//     p0_accel_bias_sigma_mg: [30, 30, 30]   P0 accel bias x/y/z [mg]
//   noise:
//     model_file: ""           `bridgenav identify` noise-model YAML (required by `run`)
//     process_noise_scale: 1   multiplies the process-noise PSDs (> 0)
//   filter:
//     solution: fs             fs (FIS-SOEKF) | soekf (no bias states) |
//                              soekf-gm (1GMP biases, no FIS) | ekf (1GMP) |
//                              ekf-rw (KF-GINS-style random-walk biases)
//     gating_probability: 0.999  chi-square innovation gate, (0, 1]; 1 = no gate
//     covariance_interval_s: 0.1 covariance propagation step [s]; 0 = every IMU sample
//     divergence_nis_threshold: 100  NIS above which an epoch counts as divergent (> 0)
//     divergence_count: 10     consecutive divergent epochs that reset the filter (>= 1)
//     divergence_count_after_gap: 2  the same when no update was accepted for
//                              divergence_gap_s (after an outage; >= 1)
//     divergence_gap_s: 10     [s] (> 0)
//     second_gm_states: auto   false | true | auto (on when the noise model has a
//                              second_gm): the second 1GMP of a two-component
//                              model as bias states; off folds it into the 1GMP
//   fis:                       FIS adaptation (used by solution fs)
//     window_epochs: 20        D, innovation window (>= 2)
//     rule_file: data/fis/fis_soekf.fll  fuzzylite FLL rule base
//     mu_min: 0.1, mu_max: 10  bounds of the measurement-noise scale mu
//                              (0 < min <= 1 <= max)
//     eta_min: 0.1, eta_max: 10  bounds of the process-noise scale eta (same rule)
//   init:
//     mode: auto               auto | static | moving | reference
//     static_duration_s: 10    coarse-alignment window at standstill [s] (> 0)
//     min_speed_mps: 3         GNSS speed for heading from its course [m/s] (> 0)
//     reference_file: ""       reference trajectory (required by mode reference)
//   smoother:                  Ceres smoother (estimation/smoothed_navigation.h)
//     backend: filter          filter (the online filter alone) | outage-smoother
//                              (filter + a window over each GNSS outage) |
//                              full-smoother (offline, the whole drive) |
//                              rts (filter + an RTS pass, the baseline)
//     t_pre_s: 30, t_post_s: 30   window before the outage / after GNSS back [s] (>= 0)
//     node_spacing_s: 1        node spacing inside the gap [s] (> 0)
//     linear_solver: sparse_normal_cholesky   | dense_schur
//     max_iterations: 50       (>= 1)
//     max_solver_time_s: 60    per window, over all its solves (> 0); a guard: a
//                              window takes well under 1 s on the bundled drives
//     num_threads: 1           (>= 1)
//     robust_loss: huber       none | huber | cauchy, on the GNSS factors
//     loss_scale: 2            loss scale on the whitened residual [sigma] (> 0)
//     min_outage_s: 3          a gap between valid fixes longer than this is an outage [s] (> 0)
//     max_relinearizations: 5  re-propagate and solve again up to this often (>= 1)
//     relinearize_scale: 1     scale on the re-linearization thresholds (>= 0; 0 = every
//                              segment after every solve)
//     estimate_stochastic: true  refine the 1GMP beta and sigma per axis
//     log_beta_prior_sd: 0.5   prior 1-sigma of log(beta) (> 0)
//     log_sigma_prior_sd: 0.5  prior 1-sigma of log(sigma) (> 0)
//     joint_stochastic_prior: true  where the noise model has identification's
//                              joint width of ln beta and ln sigma, one
//                              bivariate prior with its correlation
//     ar_weight: 1             weight of the AR(1) noise-fit residuals (>= 0; 0 = off)
//     compute_covariance: true std columns from ceres::Covariance (NaN when off)
//     summary_file: ""         per-window summary CSV; "" = none
//     gnss_error_states: auto  false | true | auto (on unless gnss.error_states is
//                              false): the GNSS position-error 1GMP as window states
//     white_filter_prior_shift: true  with those states after a filter without
//                              them: node 0's prior is the filter's state shifted by
//                              the receiver's error s g_0 (docs/smoother.md)
//     reinit_filter: false     outage-smoother: the filter continues from each
//                              window's end state (docs/smoother.md)
//     fis_r_scales: false      the GNSS factors' white variances times the filter's
//                              FIS R scale (mu) at each epoch
//     fis_q_scales: false      the IMU segments' white-noise PSDs times the filter's
//                              FIS Q scale (eta) over each interval
//   constraints:               land-vehicle pseudo-measurements (docs/constraints.md)
//     enabled: none            nhc,zupt,zaru (any subset, comma separated) | none
//     nhc_interval_s: 1        NHC (and ZUPT) update spacing [s] (> 0)
//     nhc_std_mps: 0.2         NHC lateral and vertical velocity sigma [m/s] (> 0)
//     nhc_aided_interval_s: 0.1  the NHC spacing while GNSS aids the filter [s] (0 = nhc_interval_s)
//     nhc_aided_std_mps: 0.03  the NHC sigma while GNSS aids the filter [m/s] (0 = nhc_std_mps)
//     nhc_smoother_std_mps: 0.05  the smoothers' NHC factor sigma [m/s] (0 = nhc_std_mps)
//     nhc_lever_arm_m: [0, 0, 0]  IMU to the rear axle, body RFU [m]
//     zupt_window_s: 0.5       stationary-detector window [s] (> 0)
//     zupt_threshold_scale: 1  on the detector's chi-square threshold (> 0)
//     zupt_std_mps: 0.02       ZUPT velocity sigma [m/s] (> 0)
//     zupt_max_speed_mps: 1    stationary only when the filter's speed is below this (> 0)
//     zaru_std_scale: 3        ZARU sigma over the window mean's white-noise sigma (> 0)
//     auto_mounting: false     estimate the body's pitch and heading in the vehicle frame
//                              from the first minutes of driving; NHC starts then
//     auto_mounting_s: 120     straight driving (above 5 m/s) used for it [s] (> 0)
//   output:
//     file: ""                 trajectory CSV (required by `run`)
//     rate_hz: 0               output rate [Hz]; 0 = IMU rate (>= 0)
//     debug_out: ""            directory for debug files; "" = none
//     write_std: true          write the 1-sigma columns
//
// Library code: no printing, no exit; every error is a Status.
#ifndef BRIDGENAV_CORE_RUN_CONFIG_H_
#define BRIDGENAV_CORE_RUN_CONFIG_H_

#include <array>
#include <map>
#include <string>
#include <vector>

#include "core/sensor_setup.h"
#include "core/status.h"

namespace bridgenav {

enum class ImuFormat { kCsv, kKfGins, kDrive0708, kColumns, kAdis16405 };
enum class ImuGyroUnit { kDegPerS, kRadPerS };
enum class ImuAccUnit { kG, kMps2 };
enum class ColumnDelimiter { kComma, kSemicolon, kTab, kSpace };
enum class ImuTimeTag { kEnd, kStart };
enum class GnssStdSource { kFixed, kHdop };
// gnss.error_states: false | true | auto (= true; until commit 32d87c6 it meant
// "with the land-vehicle constraints", docs/constraints.md "Consistency of
// the reported std"); false is the paper's filter.
enum class GnssErrorStatesMode { kOff, kOn, kAuto };
enum class Solution { kFs, kSoekf, kSoekfGm, kEkf, kEkfRw };
enum class InitMode { kAuto, kStatic, kMoving, kReference };
enum class LinearSolver { kSparseNormalCholesky, kDenseSchur };
enum class RobustLoss { kNone, kHuber, kCauchy };
// What produces the output (estimation/smoothed_navigation.h).
// kRts: the filter with a Rauch-Tung-Striebel pass over its own linear
// model (filters/rts_smoother.h), the baseline of the Ceres smoothers.
enum class Backend { kFilter, kOutageSmoother, kFullSmoother, kRts };
// The backends that solve Ceres windows (estimation/window_smoother.h).
inline bool SolvesWindows(Backend b) {
  return b == Backend::kOutageSmoother || b == Backend::kFullSmoother;
}

// The YAML / flag spelling of each enum value ("soekf-gm", ...).
const char* ToString(ImuFormat v);
const char* ToString(ImuGyroUnit v);
const char* ToString(ImuAccUnit v);
const char* ToString(ColumnDelimiter v);
const char* ToString(ImuTimeTag v);
const char* ToString(GnssStdSource v);
const char* ToString(GnssErrorStatesMode v);
const char* ToString(Solution v);
const char* ToString(InitMode v);
const char* ToString(LinearSolver v);
const char* ToString(RobustLoss v);
const char* ToString(Backend v);

struct RunConfig {
  struct Imu {
    std::string file;
    ImuFormat format = ImuFormat::kCsv;
    double rate_hz = 0.0;
    int gps_week = -1;
    std::string tag_file;
    std::array<int, 3> columns_gyro = {0, 1, 2};
    std::array<int, 3> columns_acc = {3, 4, 5};
    ImuGyroUnit columns_gyro_unit = ImuGyroUnit::kDegPerS;
    ImuAccUnit columns_acc_unit = ImuAccUnit::kG;
    int columns_header_lines = 1;
    int columns_time = -1;
    double columns_time_unit_s = 1.0;
    ColumnDelimiter columns_delimiter = ColumnDelimiter::kComma;
    ImuTimeTag time_tag = ImuTimeTag::kEnd;
    std::string axes;
  };
  struct Gnss {
    std::string file;
    GnssStdSource position_std_source = GnssStdSource::kFixed;
    double position_std_m = 5.0;
    double uere_m = 3.0;
    double vertical_std_ratio = 1.5;
    double velocity_std_mps = 0.2;
    std::string outages_file;
    // GNSS position-error 1GMP states (filters/ins_gnss_filter.h,
    // GnssErrorStates) with the u-blox-7-like split of the simulator
    // (sim/gnss_model.h): auto = on (the reported std stays consistent with
    // a time-correlated receiver error); false = the paper's filter, which
    // takes the error as white (data/config/paper_filter.yaml).
    GnssErrorStatesMode error_states = GnssErrorStatesMode::kAuto;
    std::array<double, 3> error_gm_sigma_enu_m = {1.5, 1.5, 3.0};
    std::array<double, 3> error_gm_correlation_time_s = {60.0, 60.0, 60.0};
    std::array<double, 3> error_white_sigma_enu_m = {0.7, 0.7, 1.4};
  };
  struct Sensor {
    std::array<double, 3> lever_arm_m = {0.0, 0.0, 0.0};
    std::array<double, 3> mounting_rpy_deg = {0.0, 0.0, 0.0};
    double imu_time_offset_s = 0.0;
    std::array<double, 3> p0_pos_sigma_enu_m = {5.0, 5.0, 10.0};
    std::array<double, 3> p0_vel_sigma_enu_mps = {0.5, 0.5, 0.5};
    double p0_roll_pitch_sigma_deg = 2.0;
    double p0_heading_sigma_deg = 10.0;
    std::array<double, 3> p0_gyro_bias_sigma_dps = {0.5, 0.5, 0.5};
    std::array<double, 3> p0_accel_bias_sigma_mg = {30.0, 30.0, 30.0};
  };
  struct Noise {
    std::string model_file;
    double process_noise_scale = 1.0;
  };
  struct Filter {
    Solution solution = Solution::kFs;
    double gating_probability = 0.999;
    double covariance_interval_s = 0.1;
    double divergence_nis_threshold = 100.0;
    int divergence_count = 10;
    int divergence_count_after_gap = 1;
    double divergence_gap_s = 10.0;
    double divergence_inflation_max = 100.0;
    // The second 1GMP of a two-component noise model as filter states
    // (InsGnssFilterOptions::second_gm_states); spelled like
    // gnss.error_states. auto = on when the noise model carries a second_gm.
    GnssErrorStatesMode second_gm_states = GnssErrorStatesMode::kAuto;
  };
  struct Fis {
    int window_epochs = 20;
    std::string rule_file = "data/fis/fis_soekf.fll";
    double mu_min = 0.1;
    double mu_max = 10.0;
    double eta_min = 0.1;
    double eta_max = 10.0;
  };
  struct Init {
    InitMode mode = InitMode::kAuto;
    double static_duration_s = 10.0;
    double min_speed_mps = 3.0;
    std::string reference_file;
  };
  struct Smoother {
    Backend backend = Backend::kFilter;
    double t_pre_s = 30.0;
    double t_post_s = 30.0;
    double node_spacing_s = 1.0;
    LinearSolver linear_solver = LinearSolver::kSparseNormalCholesky;
    int max_iterations = 50;
    double max_solver_time_s = 60.0;
    int num_threads = 1;
    RobustLoss robust_loss = RobustLoss::kHuber;
    double loss_scale = 2.0;
    double min_outage_s = 3.0;
    int max_relinearizations = 5;
    double relinearize_scale = 1.0;
    bool estimate_stochastic = true;
    double log_beta_prior_sd = 0.5;
    double log_sigma_prior_sd = 0.5;
    bool joint_stochastic_prior = true;
    double ar_weight = 1.0;
    bool compute_covariance = true;
    std::string summary_file;
    GnssErrorStatesMode gnss_error_states = GnssErrorStatesMode::kAuto;
    bool white_filter_prior_shift = true;
    bool reinit_filter = false;
    bool fis_r_scales = false;
    bool fis_q_scales = false;
  };
  struct Output {
    std::string file;
    double rate_hz = 0.0;
    std::string debug_out;
    bool write_std = true;
  };

  Imu imu;
  Gnss gnss;
  Sensor sensor;
  Noise noise;
  Filter filter;
  Fis fis;
  Init init;
  Smoother smoother;
  struct Constraints {
    // auto (the land-vehicle default, docs/constraints.md): nhc,zupt,zaru,
    // plus odo when odometer_file is given (EffectiveConstraintList).
    std::string enabled = "auto";  // auto | nhc,zupt,zaru,odo (any subset) | none
    double nhc_interval_s = 1.0;
    double nhc_std_mps = 0.2;
    double nhc_aided_interval_s = 0.1;
    double nhc_aided_std_mps = 0.03;
    double nhc_smoother_std_mps = 0.05;
    std::array<double, 3> nhc_lever_arm_m = {0.0, 0.0, 0.0};
    double zupt_window_s = 0.5;
    double zupt_threshold_scale = 1.0;
    double zupt_std_mps = 0.02;
    double zupt_max_speed_mps = 1.0;
    double zaru_std_scale = 3.0;
    bool auto_mounting = false;
    double auto_mounting_s = 120.0;
    // Residual mounting pitch and heading as filter states (VehicleStateOptions).
    bool mounting_states = true;
    double mounting_sigma0_deg = 1.0;
    // Odometer (constraint `odo`): the file (docs/formats.md, odometer.csv),
    // the speed noise when the file has none, the lever arm from the IMU to
    // the measuring wheel (body RFU), the distance per tick for a ticks file
    // (0 = the file has speeds), the initial sigma of the scale-factor state.
    std::string odometer_file;
    double odo_std_mps = 0.05;
    std::array<double, 3> odo_lever_arm_m = {0.0, 0.0, 0.0};
    double odo_distance_per_tick_m = 0.0;
    double odo_scale_sigma0 = 0.02;
  };
  Constraints constraints;
  Output output;

  // Ranges and cross-field rules of the table above (not file existence:
  // see CheckRunInputs). Errors read "field 'section.key': what".
  Status Validate() const;
};

// The constraints.enabled list: "none" (or empty) or any of nhc, zupt,
// zaru, odo, comma separated. An error names the unknown item (no field
// prefix: the callers add theirs).
struct ConstraintNames {
  bool nhc = false, zupt = false, zaru = false, odo = false;
};
Status ParseConstraintNames(const std::string& list, ConstraintNames* names);
// constraints.enabled with `auto` resolved: "nhc,zupt,zaru", with ",odo"
// when an odometer file is given; any other value unchanged.
std::string EffectiveConstraintList(const RunConfig::Constraints& c);

bool operator==(const RunConfig& a, const RunConfig& b);
inline bool operator!=(const RunConfig& a, const RunConfig& b) { return !(a == b); }

// Reads a nested run-configuration file. Strict: unknown keys at any level,
// wrong types and out-of-range values are errors "file:line: field
// 'section.key': what". Every section and key is optional (defaults above).
StatusOr<RunConfig> ReadRunConfig(const std::string& path);

// The effective configuration as YAML, every section and key; doubles in the
// shortest form that reads back to the same value, so
// ReadRunConfig(RunConfigToYaml(c)) == c bit for bit.
std::string RunConfigToYaml(const RunConfig& config);

// Applies flat command-line settings (name -> text value) onto the schema:
//   imu -> imu.file, imu_format -> imu.format, gnss -> gnss.file,
//   noise_model -> noise.model_file, solution -> filter.solution,
//   init -> init.mode, reference -> init.reference_file,
//   lever_arm_m "x,y,z" -> sensor.lever_arm_m,
//   mounting_rpy_deg "r,p,y" -> sensor.mounting_rpy_deg, out -> output.file,
//   output_rate_hz -> output.rate_hz, debug_out -> output.debug_out,
//   outages -> gnss.outages_file, backend -> smoother.backend,
// and the IMU input flags of every IMU-reading subcommand (ImuFlagName):
//   format -> imu.format (the same as imu_format; both given must agree),
//   rate -> imu.rate_hz, gps_week -> imu.gps_week, tag -> imu.tag_file,
//   columns_gyro "0,1,2" / columns_acc -> imu.columns_gyro / columns_acc,
//   columns_gyro_unit, columns_acc_unit, columns_header_lines, columns_time,
//   columns_time_unit_s, columns_delimiter -> imu.<the same name>,
//   imu_time_tag -> imu.time_tag, imu_axes -> imu.axes.
// Unknown names and unparsable values are errors naming the flag. Does not
// call Validate.
Status ApplyFlatSettings(const std::map<std::string, std::string>& flat,
                         RunConfig* config);

// The flat names ApplyFlatSettings accepts, in the order above.
const std::vector<const char*>& FlatSettingNames();
// The IMU input flags among them (format ... imu_axes, without imu and
// imu_format): the common flags of every IMU-reading subcommand.
const std::vector<const char*>& ImuInputFlagNames();

// How the rules of the imu section name a field: by its schema key
// ("imu.axes": run, --run_config) or by its flag ("imu_axes": the
// subcommands that take the IMU from flags only).
enum class ImuFieldNames { kSchema, kFlags };
// "imu.<key>" or the flag of imu.<key> (file -> imu, rate_hz -> rate,
// tag_file -> tag, time_tag -> imu_time_tag, axes -> imu_axes, else the key).
std::string ImuFieldName(const std::string& key, ImuFieldNames names);
// The value rules of the imu section (part of RunConfig::Validate): rate_hz
// >= 0, gps_week -1..9999, column indices 0..10000, columns_header_lines >= 0,
// columns_time >= -1, columns_time_unit_s > 0, axes a rotation ("y,x,-z").
// Errors "field '<name>': what".
Status ValidateImuSettings(const RunConfig::Imu& imu, ImuFieldNames names);
// What reading the record needs beyond the value rules (not part of
// Validate, so a --run_config file may leave it to the flags): a file;
// kfgins: gps_week >= 0; columns/adis16405: either a time column or
// rate_hz > 0, gps_week only with a time column; time_tag start and axes only
// for columns/adis16405 (the other formats define their own).
Status CheckImuInput(const RunConfig::Imu& imu, ImuFieldNames names);

// What `run` needs before it starts: imu.file, gnss.file, noise.model_file
// and output.file set, CheckImuInput, and every input file named (imu, tag,
// gnss, outage schedule, noise model, reference) readable. Does not read
// their contents.
Status CheckRunInputs(const RunConfig& config);

// The drive0708 time-tag file: imu.tag_file, or imu.file + ".tag" when empty.
std::string ImuTagFile(const RunConfig::Imu& imu);

// SI SensorSetup of the sensor section (deg -> rad, mg -> m/s^2, ...).
SensorSetup MakeSensorSetup(const RunConfig::Sensor& sensor);

}  // namespace bridgenav

#endif  // BRIDGENAV_CORE_RUN_CONFIG_H_
