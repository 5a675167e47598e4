// One smoother window: a Ceres batch problem over nodes from the first node
// t0 (a GNSS epoch, with the filter's state and covariance as its prior) to
// t_end, that jointly refines the trajectory, the biases and the 1GMP
// parameters (beta, sigma per axis), then re-propagates the refined
// trajectory at IMU rate. docs/smoother.md has the equations.
//
// NODES at every GNSS epoch of the window and, where consecutive epochs are
// more than 1.5 node spacings apart (an outage), every node_spacing_s at the
// IMU sample times in between; a last node at t_end when it is past the last
// epoch. Initial values: the filter's state at each epoch; inside a gap the
// propagation from the epoch before it, with the mismatch to the filter at
// the epoch after it spread linearly in time (an initial value only).
//
// FACTORS (factors/): the prior on node 0; an IMU factor per consecutive
// pair; GNSS position (and velocity) factors at every epoch after node 0
// with the robust loss; with gnss_error, a GNSS position-error 1GMP g per
// node (factors/gnss_error_factor.h: the position factors take the white
// part, a GM chain, a conditional prior on node 0's g); NHC, odometer,
// ZUPT and ZARU factors with the constraints; per bias model
//   kGaussMarkov: node biases are the 1GMP parts g, the window has turn-on
//     constants c (in the prior); per axis the GmBiasFactor chain; the EM
//     step's problem has per axis ExpectedGmFactor, GmLogDetFactor, the
//     ArFitFactor chain (ar_weight > 0) and the priors on log beta and log
//     sigma from identification;
//   kRandomWalk: RandomWalkBiasFactor chains (PSD 2 beta sigma^2 of the
//     model, the filter's ekf-rw), c = 0 held;
//   kConstant: one bias block for the window (the soekf's random constants).
// SOLVE: Levenberg-Marquardt with the configured linear solver, then every
// IMU segment whose start node moved from its linearization point by more
// than the re-linearization thresholds (RelinearizeThresholds, times
// relinearize_scale) is re-propagated from the new estimate and the problem
// solved again, until no segment needs it or max_relinearizations is
// reached. Below the thresholds the factor's first-order error in d_i is
// negligible (the dominant second-order term, the specific force rotated by
// the attitude change, is |f| |psi|^2 / 2 per second: 2e-7 m/s at the
// 2e-4 rad threshold, against a white-noise velocity sigma of ~1e-3 m/s per
// 1 s segment). relinearize_scale 0 re-propagates every segment after every
// solve (and stops only at max_relinearizations). With estimate_stochastic, beta and sigma
// are constant in those solves and an EM step after each of the first
// em_iterations solves re-estimates them (factors/gm_bias_factor.h).
//
// FAILURE (WindowResult::ok false, with the reason): an IMU segment that
// cannot be propagated, a solve Ceres reports as failed or unusable, a last
// solve that did not converge (iteration or time limit), a non-finite
// result, or a smoothed trajectory whose fit to the window's GNSS (sum of
// whitened position and velocity residuals squared, no robust loss) is worse
// than the filter's (the same sum over its pre-update innovations).
#ifndef BRIDGENAV_ESTIMATION_WINDOW_SMOOTHER_H_
#define BRIDGENAV_ESTIMATION_WINDOW_SMOOTHER_H_

#include <array>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/mechanization.h"
#include "core/nav_state.h"
#include "core/noise_model.h"
#include "core/run_config.h"
#include "core/status.h"
#include "core/types.h"
#include "filters/gnss_measurement.h"
#include "filters/ins_gnss_filter.h"

namespace bridgenav::estimation {

enum class SmootherBiasModel { kGaussMarkov, kRandomWalk, kConstant };

struct WindowInput;

// A segment is re-linearized when Minus(node state, segment's xbar_i)
// exceeds one of these (header comment; norms of the 3-vectors).
struct RelinearizeThresholds {
  double position_m = 0.05;
  double velocity_mps = 5e-3;
  double attitude_rad = 2e-4;
  double gyro_bias_radps = 1e-5;
  double accel_bias_mps2 = 1e-3;
};

struct SmootherOptions {
  ImuNoiseModel noise;  // body axes, as the filter's
  SmootherBiasModel bias_model = SmootherBiasModel::kGaussMarkov;
  double process_noise_scale = 1.0;  // multiplies the white-noise PSDs (the filter's)
  Eigen::Vector3d lever_arm_b_m = Eigen::Vector3d::Zero();
  filters::GnssStdFallback gnss_std;
  bool use_velocity = true;
  double node_spacing_s = 1.0;
  double covariance_interval_s = 0.1;  // error-state steps inside an IMU segment
  RobustLoss robust_loss = RobustLoss::kHuber;
  double loss_scale = 2.0;  // on the whitened GNSS residual [sigma]
  // The FIS's adaptation carried into the window (off by default;
  // docs/smoother.md "The FIS's scales in the window"): fis_r_scales
  // multiplies each GNSS factor's white variances by the filter's mu at that
  // epoch; fis_q_scales multiplies each IMU segment's white-noise PSDs by
  // the filter's eta over that interval.
  bool fis_r_scales = false;
  bool fis_q_scales = false;
  LinearSolver linear_solver = LinearSolver::kSparseNormalCholesky;
  int max_iterations = 50;
  double max_solver_time_s = 60.0;
  int num_threads = 1;
  int max_relinearizations = 5;
  double relinearize_scale = 1.0;  // on RelinearizeThresholds; 0 = every segment, every solve
  // 1GMP parameters: refine beta and sigma per axis (kGaussMarkov) by up
  // to em_iterations EM steps between the state solves.
  bool estimate_stochastic = true;
  int em_iterations = 1;
  // Prior standard deviations of log(beta) (where the noise model has no
  // uncertainty for the axis, GmLogBetaStdDev of core/noise_model.h: the
  // identification's 95% interval) and of log(sigma) (0.5: a factor e^0.5 = 1.65 at 1 sigma, the +-50% of
  // beta that identification from a 2 h record allows, issue 8).
  double log_beta_prior_sd = 0.5;
  double log_sigma_prior_sd = 0.5;
  // Where the noise model carries identification's joint width of ln beta
  // and ln sigma (GmLogJointStdDev: written by `identify` for `ml`), one
  // bivariate prior with those sds and their correlation in place of the
  // two independent ones above (docs/smoother.md).
  bool joint_stochastic_prior = true;
  double ar_weight = 1.0;  // weight of the AR(1) noise-fit residuals; 0 = off
  bool compute_covariance = true;
  // Non-holonomic constraint factor at every node (factors/nhc_factor.h):
  // its sigma [m/s] (0 = off) and the IMU-to-rear-axle lever arm (body RFU).
  double nhc_std_mps = 0.0;
  Eigen::Vector3d nhc_lever_arm_b_m = Eigen::Vector3d::Zero();
  // Zero-velocity factor (factors/zupt_factor.h) at every node the
  // stationary detector of filters/constraints.h marks as at rest on the
  // window's IMU samples before it (bias-corrected by the node's initial
  // estimate; the filter's speed there, WindowInput::filter_speed, or the
  // node's initial one, below zupt_max_speed_mps): its sigma
  // [m/s] (0 = off) and the detector settings.
  double zupt_std_mps = 0.0;
  double zupt_window_s = 0.5;
  double zupt_threshold_scale = 1.0;
  double zupt_max_speed_mps = 1.0;
  // Zero-angular-rate factor (factors/zaru_factor.h) at the same nodes
  // (found by the same detector): sigma = zaru_std_scale times the white
  // noise of the detector window's mean rate, the filter's (0 = off).
  double zaru_std_scale = 0.0;
  // Odometer factor (factors/odometer_factor.h) at every node with an
  // odometer reading: the samples (not owned; nullptr = off), the sigma when
  // a sample has none, the IMU-to-wheel lever arm (body RFU). The window
  // has one scale-factor block with the filter's estimate and sigma as prior.
  const std::vector<OdometerSample>* odometer = nullptr;
  double odo_std_mps = 0.05;
  Eigen::Vector3d odo_lever_arm_b_m = Eigen::Vector3d::Zero();
  // GNSS position-error states (factors/gnss_error_factor.h): with
  // `enabled` (the filter's, filters/ins_gnss_filter.h) every node carries
  // the 1GMP g of the fix's error, the position factors take the white part
  // only, and node 0's g has the filter's estimate and joint covariance as
  // prior.
  filters::GnssErrorStates gnss_error;
  // With gnss_error on after a filter without GNSS error states: node 0's
  // prior is the filter's state shifted by s g_0
  // (factors/gnss_error_factor.h, NodePriorOfWhiteFilterFactor); false:
  // the plain node prior (the window's g_0 then only has its N(0, sigma^2)).
  bool white_filter_prior_shift = true;
  // Test hook: called with the window index before solving; true forces a
  // solver failure (the fallback tests).
  std::function<bool(int)> inject_failure;
  // Test hook: called with each window's input before it is solved (the
  // outage smoother and the offline refinement, estimation/
  // smoothed_navigation.h); may change it.
  std::function<void(WindowInput*)> edit_input;
  Status Validate() const;
};

// The filter at one GNSS epoch, after its update.
struct FilterEpoch {
  GnssSample fix;
  NavState<double> state;  // total biases
  Eigen::Vector3d turn_on_bg = Eigen::Vector3d::Zero(), turn_on_ba = Eigen::Vector3d::Zero();
  filters::AugStateMatrix P = filters::AugStateMatrix::Zero();  // augmented covariance
  Eigen::Vector3d gnss_error = Eigen::Vector3d::Zero();  // the filter's g (GnssErrorStates)
  ImuIncrement<double> history;  // the filter's last bias-corrected increment
  // The filter's vehicle frame (mounting and vehicle-state estimates) and
  // whether it is known (an automatic mounting estimate may be pending).
  filters::VehicleFrame frame;
  bool frame_known = true;
  double innovation_chi2 = 0.0;  // filter's pre-update innovation, whitened by R
  // The FIS's scales at this update (filters::GnssEpochRecord): mu of R, one
  // per measurement row (3 or 6; empty without FIS), and eta of Q over the
  // propagation that led to this epoch (1 without FIS).
  filters::MeasVector fis_r_scale;
  double fis_q_scale = 1.0;
  bool used = true;              // the fix enters the window (valid)
};

struct WindowInput {
  int index = 0;
  // IMU samples covering (epochs[0].fix.t, t_end].
  const ImuSample* imu_begin = nullptr;
  const ImuSample* imu_end = nullptr;
  // epochs[0] is the first node (its prior); the others are the window's
  // GNSS epochs, in time order.
  std::vector<FilterEpoch> epochs;
  double t_end = 0.0;
  // The filter's speed |v_n| at its output times over the window, in time
  // order (may be empty): the speed gate of the stationary factors.
  std::vector<std::pair<double, double>> filter_speed;
};

struct WindowResult {
  bool ok = false;
  std::string reason;  // why the smoothed segment was rejected
  double t0 = 0.0, t_end = 0.0;
  int nodes = 0, gnss_epochs = 0, imu_steps = 0;
  int iterations = 0, relinearizations = 0, em_steps = 0;
  int relinearized_segments = 0;  // re-propagations after the first (all solves)
  int zupt_nodes = 0;             // stationary nodes (zero-velocity and -rate factors)
  int odometer_nodes = 0;         // nodes with an odometer factor
  // The window's refined vehicle block (m_pitch, m_yaw [rad], odometer scale
  // factor k; the filter's values where it does not estimate them).
  Eigen::Vector3d vehicle = Eigen::Vector3d::Zero();
  double initial_cost = 0.0, final_cost = 0.0;
  std::string termination;
  double solve_time_s = 0.0, total_time_s = 0.0;
  double gnss_chi2_filter = 0.0, gnss_chi2_smoother = 0.0;
  // Per axis gyro x, y, z, accel x, y, z: identified and refined 1GMP (NaN
  // where not estimated).
  std::array<double, 6> beta_identified{}, beta_refined{}, sigma_identified{}, sigma_refined{};
  std::string full_report;  // Ceres FullReport of the last solve
  bool covariance_ok = false;
  // The refined trajectory at IMU rate over (t0, t_end] (source smoother;
  // biases are the total biases).
  Trajectory trajectory;
  // The refined GNSS position-error state g at t_end (ENU, at the nominal
  // std, as the filter's; zero without the GNSS error states).
  Eigen::Vector3d end_gnss_error_m = Eigen::Vector3d::Zero();
};

// Solves one window; an error only for inconsistent input (a failed solve
// is a WindowResult with ok false).
StatusOr<WindowResult> SmoothWindow(const SmootherOptions& options, const WindowInput& input);

// The per-window summary file (smoother.summary_file, --debug_out
// smoother_windows.csv): a header line and one row per window: index, times,
// status and reason, sizes, iterations, costs, termination, times, the GNSS
// fits, per axis the identified and refined beta [1/s] and sigma (rad/s,
// m/s^2), then the odometer nodes and the refined vehicle block (mounting
// pitch and heading [deg], odometer scale-factor error).
std::string WindowSummaryCsvHeader();
std::string WindowSummaryCsvRow(int index, const WindowResult& r);

// Sum of squared whitened GNSS residuals of state x (total biases) at fix
// g, with the smoother's R (the filter's, filters/gnss_measurement.h, the
// reported std). With the GNSS error states the predicted fix includes s
// gnss_error_m (the filter's innovation does the same).
double GnssChi2(const NavState<double>& x, const Eigen::Vector3d& w_ib_b, const GnssSample& g,
                const SmootherOptions& options,
                const Eigen::Vector3d& gnss_error_m = Eigen::Vector3d::Zero());
// The same for an innovation z (measured - predicted; 3 or 6 rows) at g.
double InnovationChi2(const Eigen::VectorXd& z, const GnssSample& g,
                      const SmootherOptions& options);

}  // namespace bridgenav::estimation

#endif  // BRIDGENAV_ESTIMATION_WINDOW_SMOOTHER_H_
