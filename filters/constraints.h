// Land-vehicle constraints as filter pseudo-measurements (issue 11, first
// part: the online filter; docs/constraints.md): the non-holonomic
// constraint (NHC), the zero-velocity update (ZUPT) and the zero angular-rate
// update (ZARU), with a stationary detector on the IMU.
//
// CONVENTIONS. As every filter measurement (filters/covariance.h): the
// innovation z = h(x_hat) - y ~ H dx + n, dx = Minus(x_hat, x_true) the 15
// error states [dr dv psi dbg dba] of core/nav_state.h, C_nb_hat =
// Exp(-psi) C_nb (so C_bn_hat = C_bn (I + [psi x]) to first order).
//
// NHC. The vehicle frame is the body frame (RFU: x right, y forward, z up)
// after the mounting rotation that `run` applies to the IMU data. At the
// point where the constraint holds (the rear axle, lever arm l from the IMU
// in body axes) the lateral and vertical velocity are zero:
//   h = S (C_bn v_n + w x l),  y = 0,  S = rows x and z,
//   w = the bias-corrected body rate (w_nb ~ w_ib: the transport and Earth
//       rates, ~1e-4 rad/s, are dropped, 1e-4 m/s per metre of lever arm),
//   H_v = S C_bn,  H_psi = -S C_bn [v_n x],  H_bg = S [l x]
// (w = w_raw - bg: d(w x l) = -dbg x l = [l x] dbg).
// ZUPT (stationary): h = v_n, y = 0, H_v = I.
// ZARU (stationary): the mean bias-corrected rate over the detector window
// equals the Earth rate: h = w_mean - C_bn w_ie_n, y = 0,
//   H_bg = -I,  H_psi = C_bn [w_ie_n x]
// (w_mean = w_raw - bg; w_ie_n = (0, W cos lat, W sin lat) ENU).
//
// STATIONARY DETECTOR (the SHOE / GLRT test of Skog et al. 2010 on the
// bias-corrected specific force f_k and rate w_k of the last N samples):
//   T = (1/N) sum_k ( |f_k - g u|^2 / sigma_f^2 + |w_k|^2 / sigma_w^2 ),
//   u = mean(f) / |mean(f)|,
// sigma_f, sigma_w the per-sample white noise of the noise model (density x
// sqrt(rate)). At rest with white noise only, N T is chi-square with about
// 6N degrees of freedom; the detector declares rest when T is below
// threshold_scale x ChiSquareQuantile(6N, 0.99) / N. threshold_scale > 1
// admits vibration the noise model does not hold (an idling engine).
// A vehicle cruising at constant velocity on a smooth road gives the IMU the
// same signal as standing still (the simulator has no road vibration), so
// the filter also requires its speed estimate below zupt_max_speed_mps
// (filters/navigation.cc).
#ifndef BRIDGENAV_FILTERS_CONSTRAINTS_H_
#define BRIDGENAV_FILTERS_CONSTRAINTS_H_

#include <deque>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/nav_state.h"
#include "core/noise_model.h"
#include "core/status.h"
#include "filters/covariance.h"

namespace bridgenav::filters {

struct ConstraintOptions {
  bool nhc = false, zupt = false, zaru = false, odo = false;
  double nhc_interval_s = 1.0;              // NHC (and ZUPT) update spacing [s]
  double nhc_std_mps = 0.2;                 // lateral and vertical [m/s] (docs/constraints.md)
  // While GNSS aids the filter (an accepted fix at most kNhcAidedAgeS old,
  // filters/navigation.cc), the NHC runs at nhc_aided_interval_s with
  // nhc_aided_std_mps instead: tight and frequent, for the mounting states
  // and the attitude. In outages the weak values above hold (a tight NHC
  // without GNSS diverges: docs/constraints.md). 0 = as in outages.
  double nhc_aided_interval_s = 0.1;
  double nhc_aided_std_mps = 0.03;
  Eigen::Vector3d nhc_lever_arm_b_m = Eigen::Vector3d::Zero();  // IMU -> rear axle, body RFU
  double zupt_window_s = 0.5;               // detector window [s]
  double zupt_threshold_scale = 1.0;        // on the chi-square threshold (>= 1 for vibration)
  double zupt_std_mps = 0.02;               // ZUPT noise [m/s]
  double zupt_max_speed_mps = 1.0;          // the filter's speed must be below this
  double zaru_std_scale = 3.0;              // on the window mean's white-noise sigma
  // Vehicle frame: C_vb maps body vectors into the vehicle frame (RFU) in
  // which the NHC holds (identity: the body is the vehicle). With
  // auto_mounting, the pitch and heading of the body in the vehicle frame
  // are estimated from the first auto_mounting_s of straight driving above
  // auto_mounting_min_speed_mps (MountingEstimator), and the NHC starts then.
  Eigen::Matrix3d C_vb = Eigen::Matrix3d::Identity();
  bool auto_mounting = false;
  double auto_mounting_s = 120.0;
  double auto_mounting_min_speed_mps = 5.0;
  // Odometer: the std used when a sample has none, the lever arm from the
  // IMU to the measuring wheel (body RFU). Samples farther apart than
  // odo_max_interval_s are applied as instantaneous speeds.
  double odo_std_mps = 0.05;
  Eigen::Vector3d odo_lever_arm_b_m = Eigen::Vector3d::Zero();
  double odo_max_interval_s = 1.0;
  bool any() const { return nhc || zupt || zaru || odo; }
  Status Validate() const;
};

// "nhc,zupt,zaru,odo" (any subset, comma separated) or "none"; an error
// names the unknown item.
Status ParseConstraintList(const std::string& list, ConstraintOptions* o);
std::string ConstraintListName(const ConstraintOptions& o);

// The filter's vehicle-state estimates (filters/ins_gnss_filter.h,
// VehicleStateOptions): residual mounting angles and odometer scale factor.
struct VehicleEstimate {
  double mount_pitch = 0.0, mount_yaw = 0.0;  // [rad]
  double odo_scale = 0.0;                     // k of y = (1 + k) v_forward
};

// The vehicle frame a measurement sees: the base mounting C_vb (config or
// MountingEstimator) turned by the residual estimate,
//   C_vb_eff = C_m C_vb,  C_m = AttitudeToCnb(0, m_pitch, m_yaw)
//            = Rz(-m_yaw) Rx(m_pitch).
struct VehicleFrame {
  Eigen::Matrix3d C_vb = Eigen::Matrix3d::Identity();
  VehicleEstimate estimate;
  Eigen::Matrix3d residual_rotation() const;  // C_m
};

// Columns of H for the vehicle states [dm_pitch dm_yaw dk_odo].
using VehicleJacobian = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxMeasDim, 3>;

// A pseudo-measurement (z = h(x_hat) - y, H over the 15 error states and
// H_vehicle over the vehicle states; errors = estimate - truth).
struct PseudoMeasurement {
  int dim = 0;
  MeasVector z;
  MeasJacobian H;
  VehicleJacobian H_vehicle;  // dim x 3
  MeasMatrix R;
};

// NHC (header comment). With the vehicle frame's residual rotation, u0 =
// C_vb (C_bn v_n + w x l) and u = C_m u0 the axle velocity in the vehicle
// frame: H_mpitch = S C_m (e_x x u0), H_myaw = -S (e_z x u) (from
// d Rx(p)/dp = Rx(p) [e_x x], d Rz(-y)/dy = -[e_z x] Rz(-y)), and the
// 15-state blocks get C_m C_vb in place of C_vb.
PseudoMeasurement NhcMeasurement(const NavState<double>& x, const Eigen::Vector3d& w_b,
                                 const Eigen::Vector3d& lever_b, double std_mps,
                                 const VehicleFrame& frame = VehicleFrame());

// ODOMETER. The forward speed at the measuring wheel (lever arm l_odo from
// the IMU, body axes), averaged over the sample's interval T (OdometerSample:
// the interval ending now), with the scale-factor error k:
//   h = (1 + k) u_y,  y = the odometer speed,
//   u = C_m C_vb (C_bn v' + w x l_odo - (T/2) f_b),  v' = v_n - (T/2) g_n:
// the velocity T/2 ago, v - a T/2, with the body acceleration a = f_b +
// C_bn g_n (g_n = (0, 0, -g); the Coriolis and rotation terms, < 0.01
// m/s^2 x T/2, are dropped; the rate's change over T/2 too). Jacobians:
//   H_v = (1 + k) e_y^T C_m C_vb C_bn,  H_psi = -(1 + k) e_y^T C_m C_vb C_bn [v' x],
//   H_bg = (1 + k) e_y^T C_m C_vb [l x],  H_ba = (1 + k) (T/2) e_y^T C_m C_vb,
//   H_k = u_y,  H_m = (1 + k) e_y^T (C_m (e_x x u0), -(e_z x u)), u0 = C_m^T u.
// `f_b` is the bias-corrected specific force, `interval_s` the averaging
// interval (0 = an instantaneous speed).
PseudoMeasurement OdometerMeasurement(const NavState<double>& x, const Eigen::Vector3d& w_b,
                                      const Eigen::Vector3d& f_b, double speed_mps,
                                      double interval_s, const Eigen::Vector3d& lever_b,
                                      double std_mps, const VehicleFrame& frame = VehicleFrame());
PseudoMeasurement ZuptMeasurement(const NavState<double>& x, double std_mps);
PseudoMeasurement ZaruMeasurement(const NavState<double>& x, const Eigen::Vector3d& mean_rate_b,
                                  double std_radps);

// The stationary detector over a sliding window of bias-corrected IMU
// increments (header comment).
class StationaryDetector {
 public:
  // sigma per sample from the noise model's white-noise densities at the
  // nominal rate.
  StationaryDetector(const ImuNoiseModel& noise, double rate_hz, double window_s,
                     double threshold_scale);
  void Push(const Eigen::Vector3d& f_b, const Eigen::Vector3d& w_b);
  // The local gravity magnitude [m/s^2] (NormalGravity at the position).
  void SetGravity(double g);
  bool full() const { return static_cast<int>(f_.size()) == n_; }
  // The test statistic T of the current window (NaN until full).
  double statistic() const;
  double threshold() const { return threshold_; }
  bool stationary() const { return full() && statistic() < threshold_; }
  Eigen::Vector3d mean_rate() const;
  int window_samples() const { return n_; }
  // White-noise sigma of one rate sample (mean over the window: / sqrt(N)).
  double rate_sigma() const { return sigma_w_; }

 private:
  int n_;
  double sigma_f_, sigma_w_, threshold_;
  double gravity_ = 9.80665;
  std::deque<Eigen::Vector3d> f_, w_;
  Eigen::Vector3d sum_f_ = Eigen::Vector3d::Zero(), sum_w_ = Eigen::Vector3d::Zero();
  // Running sums of |f|^2 and |w|^2 over the window: the statistic in O(1)
  // per sample. Recomputed from the window every n_ pushes, so that the
  // rounding of the running updates does not accumulate over a drive.
  double sum_f2_ = 0.0, sum_w2_ = 0.0;
  int pushes_since_exact_ = 0;
};

// The body's pitch and heading in the vehicle frame from the direction of
// the body-frame velocity u = C_bn v_n / |v_n| while driving straight: with
// C_vb = AttitudeToCnb(0, pitch, yaw) (the --mounting_rpy_deg convention,
// core/sensor_setup.h) the vehicle's forward axis in body axes is
//   u = (-sin yaw, cos yaw cos pitch, -cos yaw sin pitch),
// so yaw = atan2(-u_x, |(u_y, u_z)|), pitch = atan2(-u_z, u_y), from the
// mean of the samples' u. Roll about the forward axis leaves u unchanged
// and is not observable this way (0). The standard errors are the samples'
// scatter over sqrt(N / 10) (consecutive 1 s samples are correlated through
// the filter's attitude error).
class MountingEstimator {
 public:
  void Add(const Eigen::Vector3d& v_b);
  int samples() const { return n_; }
  double pitch() const;
  double yaw() const;
  double pitch_std() const;
  double yaw_std() const;
  Eigen::Matrix3d C_vb() const;

 private:
  int n_ = 0;
  Eigen::Vector3d sum_u_ = Eigen::Vector3d::Zero();
  double sum_p_ = 0.0, sum_p2_ = 0.0, sum_y_ = 0.0, sum_y2_ = 0.0;
};

struct ConstraintStats {
  // Automatic mounting (auto_mounting): estimated when mounting_t > 0.
  double mounting_t = 0.0;
  double mounting_pitch = 0.0, mounting_yaw = 0.0;  // [rad]
  double mounting_pitch_std = 0.0, mounting_yaw_std = 0.0;
  int64_t nhc_updates = 0, nhc_rejected = 0;
  int64_t zupt_updates = 0, zupt_rejected = 0;
  int64_t zaru_updates = 0, zaru_rejected = 0;
  int64_t odo_updates = 0, odo_rejected = 0;
  // The vehicle states at the end of the run (VehicleStateOptions; zero
  // when off): residual mounting pitch and yaw [rad], odometer scale-factor
  // error [-], and their 1-sigma.
  VehicleEstimate vehicle;
  Eigen::Vector3d vehicle_std = Eigen::Vector3d::Zero();
  // Detected stationary intervals [t_start, t_end] (GPS time).
  std::vector<std::pair<double, double>> stationary;
  double stationary_s() const;
};

}  // namespace bridgenav::filters

#endif  // BRIDGENAV_FILTERS_CONSTRAINTS_H_
