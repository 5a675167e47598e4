// The paper's solution comparison (Figures 11 and 15) on one drive, the work
// of `bridgenav compare` for one seed: identify the IMU's noise from a static
// log with the pipeline of `bridgenav identify` (identification/pipeline.h,
// the same options and noise-model mapping), run every requested solution
// through filters::RunNavigation in-process, and evaluate each against the
// reference per outage (evaluation/). The Monte Carlo aggregation over seeds
// is evaluation/comparison.h. docs/evaluation.md, section 5.
//
// A solution that cannot run (its identification failed on an axis, the
// filter is not in this build, the navigation returned an error) is a failed
// SolutionRun with the message; the other solutions are unaffected.
//
// Deterministic: the same drive and options give the same numbers whatever
// `threads` is (solutions run in parallel into fixed slots; the
// identification pipeline is itself thread-count independent).
// filters::RunNavigation is therefore called concurrently from several
// threads, each call with its own options, IMU source and output: it must
// keep no shared mutable state (true of the EKF today).
#ifndef BRIDGENAV_COMPARE_COMPARE_H_
#define BRIDGENAV_COMPARE_COMPARE_H_

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/io/input_log.h"
#include "core/noise_model.h"
#include "core/run_config.h"
#include "core/status.h"
#include "core/types.h"
#include "evaluation/alignment.h"
#include "evaluation/comparison.h"
#include "evaluation/metrics.h"
#include "identification/pipeline.h"
#include "sim/gnss_model.h"
#include "sim/imu_error_model.h"
#include "sim/scenarios.h"

namespace bridgenav::compare {

// Where a solution's noise model comes from.
enum class NoiseSource {
  kIdentified,  // BuildNoiseModel(identification, {method, lod}) on the static log
  kTrue,        // the drive's true (or user-given) noise model
  // The drive's true model with both coloured components
  // (sim::TrueNoiseModelTwoComponents; a user-given model as it is), so
  // that the filter carries the second as states (filter.second_gm_states).
  kTrueTwoComponents,
};

struct SolutionSpec {
  std::string id;    // --solutions token: "fs-burg6", "ekf-rw-true", ...
  std::string name;  // table row: "FS(BURG-ARP6)", "EKF-RW(true)", ...
  Solution solution = Solution::kFs;
  NoiseSource noise = NoiseSource::kIdentified;
  identification::IdentMethod method = identification::IdentMethod::kMl;
  int lod = 0;  // LOD of a denoised method; 0 for ml
  // filter, or the solution's filter followed by the outage smoother
  // ("+smoother" rows) or the offline refinement ("+full" rows).
  Backend backend = Backend::kFilter;
  // Land-vehicle constraints of the filter (docs/constraints.md): "none" for
  // the paper's solutions, "nhc,zupt,zaru" for the "+nhc+zupt+zaru" rows.
  std::string constraints = "none";
  // kIdentified with ml: the two-component fit where BIC selects it
  // (identify --ml_two_components), its second 1GMP as filter states.
  bool two_components = false;
};

// Name of the baseline of the improvement columns (the paper's SOEKF).
inline constexpr char kBaselineName[] = "SOEKF";

// The paper's twelve (SOEKF, FS(ACF2), FS(ACF6), FS(MCOV-ARP2/6/8),
// FS(YW-ARP2/6/8), FS(BURG-ARP2/6/8)), FS(ML), and the baselines with the true
// noise model: SOEKF-GM(true), EKF(true), EKF-RW(true), FS(true); in table
// order; then the smoother rows (estimation/smoothed_navigation.h):
// FS(BURG-ARP6), FS(ML), FS(true), SOEKF-GM(true) and EKF-RW(true) with
// "+smoother" (the outage smoother after the same filter) and FS(ML),
// FS(true) with "+full" (the offline whole-drive refinement). SOEKF has no
// stochastic bias states; it reads only the white noise
// of its model, the ML-identified one (every identified model has the same
// white noise: BuildNoiseModel takes it from the Allan fit).
const std::vector<SolutionSpec>& AllSolutions();

// "all" or a comma-separated list of ids or names (case-insensitive);
// unknown and duplicate entries are errors naming the field `field`. The
// result keeps the table order of AllSolutions.
StatusOr<std::vector<SolutionSpec>> ParseSolutionList(
    const std::string& list, const std::string& field = "solutions");

// One drive with what the comparison needs.
struct DriveData {
  std::vector<ImuSample> imu;  // sensor frame; the config's mounting applies
  std::vector<GnssSample> gnss;
  Trajectory reference;
  std::vector<TimeWindow> outages;  // GPS time
  std::vector<OdometerSample> odometer;  // empty: the +odo rows fail ("no odometer")
  std::optional<ImuNoiseModel> true_noise;
  std::optional<ImuNoiseModel> true_noise_2gm;  // the *-true2 rows; else true_noise
  // Static record for identification at static_dt_s; no samples: the
  // identified solutions fail ("no static log").
  ImuData static_imu;
  double static_dt_s = 0.0;
};

// A simulated seed (sim/): the drive, the reference at 10 Hz, the scenario's
// outages, the true noise model (sim::TrueNoiseModel, noise_model_true.yaml)
// and, when `with_static_log`, a level static log of static_duration_s at the
// scenario's start point with seed StaticLogSeed(seed) (its own error
// realisation, not the drive's).
struct SimulationSetup {
  explicit SimulationSetup(sim::Scenario s) : scenario(std::move(s)) {}
  sim::Scenario scenario;
  sim::ImuErrorProfile imu_profile = sim::MicroIbbLikeProfile();
  sim::GnssErrorProfile gnss_profile = sim::Ublox7LikeProfile();
  double static_duration_s = 7200.0;
};
DriveData SimulateDrive(const SimulationSetup& setup, uint64_t seed,
                        bool with_static_log);
uint64_t StaticLogSeed(uint64_t seed);

// A drive from files (user data): the IMU and the static record in the
// format `imu_layout` describes (its file is ignored: both records are read
// with the same format settings, io::ReadImuInput; the project CSV by
// default), GNSS and reference in any format the readers know
// (core/io/readers.h); skipped input goes to `log` (may be null). Outages:
// the windows of the schedule `outages` when given (its epochs are cut from
// the GNSS, as `run --outages` does) and the GNSS's own gaps of at least 5 s
// (MergeOutages). `true_noise` ("" = none) feeds the *-true baselines;
// `static_imu` ("" = none) the identification, at the record's nominal
// interval. Reader errors name file, line and field.
struct DriveFiles {
  std::string imu, gnss, reference, static_imu, outages, true_noise;
  std::string odometer;  // optional (docs/formats.md, odometer.csv)
  double odometer_distance_per_tick_m = 0.0;
};
StatusOr<DriveData> LoadDrive(const DriveFiles& files,
                              const RunConfig::Imu& imu_layout = RunConfig::Imu(),
                              ImuFieldNames names = ImuFieldNames::kFlags,
                              io::InputLog* log = nullptr);

// The run configuration for simulated drives: `base` with the GNSS
// profile's lever arm, its position-error split for gnss.error_states, and
// static initialisation (the scenarios start at rest).
RunConfig SimulationRunConfig(const RunConfig& base, const SimulationSetup& setup);

struct CompareOptions {
  // Every filter setting; filter.solution and noise.model_file are replaced
  // per solution, output.rate_hz by the evaluation rate (trajectories are
  // kept in memory at alignment.eval_rate_hz, IMU rate when 0).
  RunConfig config;
  identification::PipelineOptions identification;  // identify's defaults
  evaluation::AlignmentOptions alignment;
  evaluation::MetricsOptions metrics;
  int threads = 1;  // solutions in parallel (and identification threads)
  // Called once after the identification (when it ran, "identification")
  // and once per solution when it is done (its name), from the worker
  // threads, possibly concurrently: for a progress display (optional).
  std::function<void(const std::string& step)> on_step_done;
  Status Validate() const;
};

// One smoother window of a smoother row: the refined 1GMP next to the one
// identified (the solution's noise model), per axis gyro x y z, accel x y z.
struct SmootherWindowRow {
  double t0 = 0.0, t_end = 0.0;
  bool ok = false;
  std::string reason;
  std::array<double, 6> beta_identified{}, beta_refined{}, sigma_identified{}, sigma_refined{};
};

struct DriveResult {
  std::vector<evaluation::SolutionRun> runs;  // one per spec, in spec order
  // The smoother windows of each smoother row (empty for filter rows).
  std::vector<std::vector<SmootherWindowRow>> windows;
  // The noise model each solution ran with (nullopt when it had none).
  std::vector<std::optional<ImuNoiseModel>> noise_models;
  std::string identification_error;  // non-empty when the pipeline failed
};

// Errors: invalid options only; everything else is a failed run.
StatusOr<DriveResult> CompareOnDrive(const DriveData& drive,
                                     const std::vector<SolutionSpec>& solutions,
                                     const CompareOptions& options);

// The noise models the solutions ran with, one row per seed, solution with a
// model and sensor axis: "seed,solution,sensor,axis,white_noise_density,
// gm_sigma,gm_beta_per_s,method,lod" (SI as core/noise_model.h: gyro rad/s,
// accel m/s^2; densities per sqrt(Hz); numbers %.17g, so they read back bit
// for bit). `models[i]` are seed `seeds[i]`'s DriveResult::noise_models.
std::string NoiseModelsCsv(
    const std::vector<SolutionSpec>& solutions, const std::vector<int>& seeds,
    const std::vector<std::vector<std::optional<ImuNoiseModel>>>& models);

// The smoother windows of every smoother row: "seed,solution,window,t0_s,
// t_end_s,status,sensor,axis,beta_identified,beta_refined,beta_true,
// sigma_identified,sigma_refined,sigma_true" (the true 1GMP from the
// drive's true noise model, NaN without one; SI units, %.9g).
std::string SmootherWindowsCsv(const std::vector<SolutionSpec>& solutions,
                               const std::vector<int>& seeds,
                               const std::vector<std::vector<std::vector<SmootherWindowRow>>>& w,
                               const std::optional<ImuNoiseModel>& true_noise);

// The same windows as Markdown (compare.md and stdout): per smoother row, a
// table of beta [1/s] per axis with the true value, the identified one and
// the refined one of each window (window k of every seed; on the simulated
// drives window k is outage k unless outages joined), as medians over the
// seeds ("-" where no seed's window k was smoothed, or the row refines no
// beta: random-walk and constant bias models). Empty without smoother rows.
std::string SmootherBetaMarkdown(const std::vector<SolutionSpec>& solutions,
                                 const std::vector<std::vector<std::vector<SmootherWindowRow>>>& w,
                                 const std::optional<ImuNoiseModel>& true_noise);

// Smoother rows against their own filter (compare.md and stdout): for every
// row whose backend is not the filter ("+smoother", "+full", "+rts") and
// whose filter row (the same solution, noise model and constraints) is in
// the comparison, the ratio of the horizontal RMSE to the filter's per
// outage and seed where both ran and the filter's is positive: their
// number, geometric mean, worst (with its seed and outage), how many are
// above 0.4x (issue 9's rule) and above 1x. `seeds` labels the runs (empty:
// one drive, labelled "drive"). Empty when no row has its filter row.
std::string SmootherRatioMarkdown(const std::vector<SolutionSpec>& solutions,
                                  const std::vector<evaluation::SolutionRuns>& runs,
                                  const std::vector<int>& seeds);

// True when some solution needs the static log.
bool NeedsIdentification(const std::vector<SolutionSpec>& solutions);

}  // namespace bridgenav::compare

#endif  // BRIDGENAV_COMPARE_COMPARE_H_
