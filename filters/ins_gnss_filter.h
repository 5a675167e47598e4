// The loosely coupled, closed-loop error-state GPS/INS filter (SPEC section 4,
// the paper's eqs. 20-22): 15 error states [dr dv psi dbg dba] of
// core/nav_state.h, biases as 1GMP processes (or random walks, KF-GINS
// style), GNSS position and velocity updates with the lever arm
// (filters/gnss_measurement.h), chi-square innovation gating, closed-loop
// feedback x = Plus(x, -dx) into the mechanization and the bias compensation.
//
// Propagation runs the one IMU propagator (core/imu_propagator.h); the
// covariance is propagated with the error-state model of
// core/error_state_model.h over intervals of covariance_interval_s (0 = every
// IMU step) using the mean specific force of the interval, and always up to
// an update. P is modified only by filters/covariance.h.
//
// TURN-ON BIAS. A 1GMP bias decays to zero mean, but a MEMS IMU also has a
// turn-on (run-to-run) bias that is constant over the drive (up to 0.5 deg/s
// and 30 mg for micro-iBB-like), and identification from a static record
// removes it with the mean. With kGaussMarkov the total bias is therefore
// b = c + g: a random constant c (the turn-on bias, initial estimate from the
// alignment, covariance the P0 bias block) plus the 1GMP g of the noise
// model (eq. 22; starts at 0 with its stationary variance sigma^2). The
// filter carries both: 21 error states [dr dv psi dg_g dg_a dc_g dc_a] (27
// with the GNSS error states and the vehicle states below), the
// state the mechanization sees holds g and the IMU is compensated by c
// before the propagator. Holding c fixed at the alignment value (the first
// version) left the accelerometer turn-on bias unmodelled: on the simulated
// freeway drive the GM-bias EKF then diverged after the 180 s outage (76 m
// RMSE outside outages, against 2.7 m for random-walk biases). covariance()
// and state() report the total bias (the 15 error states of nav_state.h,
// P15 = T P21 T^T with T summing g and c). Without 1GMP states (kRandomWalk,
// kNone) the c rows of P stay zero and cost only flops.
//
// SOEKF (second_order). At every covariance step the predicted error mean
// 1/2 tr(A_i P) (it is zero in the EKF, since the closed loop feeds every
// estimate back) is fed back into the state at once, x = Plus(x, -m), and
// 1/2 tr(A_i P A_j P) is added to Qd. At an update the predicted measurement
// gets its second-order mean (the innovation z - m) and R its covariance
// term: S = H P H^T + R + S2, K = P H^T S^-1, P = P - K S K^T (Joseph form
// with R + S2), the paper's eqs. 4-7 with its typos corrected (SPEC 4).
//
// DIVERGENCE. An epoch is divergent when the gate rejects it or its NIS
// exceeds divergence_nis_threshold; after divergence_count consecutive
// divergent epochs the filter re-initialises position and velocity from the
// GNSS fix (attitude and biases kept), with their covariance set from R and
// their cross-covariances cleared, counts it and logs it. When no update was
// accepted for divergence_gap_s (the first fixes after an outage) fewer,
// divergence_count_after_gap, epochs suffice: on the simulated freeway,
// seed 19, the 180 s outage ends 6 km off and the 10 rejected fixes before
// the reset made the RMS outside outages 1075 m (478 m with 3, 335 m with 2).
// The default is 1 with the fading factor below: rejecting the first fix
// after a long outage costs a second at the full drift (the downtown drive,
// docs/filters.md), and an outlier there moves an inflated P, not a reset.
// After a gap the filter first tries a fading factor: when lambda = NIS / dim
// <= divergence_inflation_max it multiplies P by lambda (ScaleCovariance,
// every correlation kept) and uses the fix; the position/velocity error then
// also corrects the attitude and biases through the cross-covariances a
// reset clears. Beyond the bound (far outside the linear error model) it
// re-initialises. Counted as a reset (stats().inflations of them).
#ifndef BRIDGENAV_FILTERS_INS_GNSS_FILTER_H_
#define BRIDGENAV_FILTERS_INS_GNSS_FILTER_H_

#include <cmath>
#include <cstdint>

#include "core/error_state_model.h"
#include "core/imu_propagator.h"
#include "core/nav_state.h"
#include "core/noise_model.h"
#include "core/status.h"
#include "core/types.h"
#include "filters/constraints.h"
#include "filters/covariance.h"
#include "filters/gnss_measurement.h"

namespace bridgenav::filters {

class RtsRecorder;  // filters/rts_smoother.h

enum class BiasModel {
  kGaussMarkov,  // 1GMP with beta and sigma of the noise model (eq. 22)
  kRandomWalk,   // constant mean, driving PSD 2 beta sigma^2 of the model's 1GMP
  kNone,         // no stochastic bias model: random constants (P0, no process noise,
                 // no decay; the paper's SOEKF without stochastic modelling)
};

// The filter's augmented error state: the 15 of core/nav_state.h plus the
// turn-on bias constants dc_g, dc_a (kGaussMarkov only), the GNSS
// position-error 1GMP dg_gnss (GnssErrorStates, off by default), the
// vehicle states [dm_pitch dm_yaw dk_odo] (VehicleStateOptions, off by
// default) and the second 1GMP components of the biases dg2_g, dg2_a
// (InsGnssFilterOptions::second_gm_states, off by default). Unused rows
// stay zero and cost only flops.
constexpr int kTurnOnBg = kErrorStateDim;
constexpr int kTurnOnBa = kErrorStateDim + 3;
constexpr int kGnssErr = kErrorStateDim + 6;
constexpr int kVehicleErr = kErrorStateDim + 9;
constexpr int kSecondGmBg = kErrorStateDim + 12;
constexpr int kSecondGmBa = kErrorStateDim + 15;
constexpr int kAugStateDim = kErrorStateDim + 18;
using AugStateMatrix = Eigen::Matrix<double, kAugStateDim, kAugStateDim>;
using AugState = Eigen::Matrix<double, kAugStateDim, 1>;

// Covariance of the 15 error states with the total biases (turn-on + 1GMP
// + second 1GMP): T P T^T, T = [I_15 | (0; I_6) on the turn-on and the
// second-1GMP rows | 0 elsewhere].
ErrorStateMatrix TotalErrorCovariance(const AugStateMatrix& P);
// The same for an error vector: T e.
ErrorState TotalErrorVector(const AugState& e);
// The augmented covariance with the second 1GMP components folded into the
// 15-state bias rows (their rows then zero): the covariance of the state
// whose 1GMP parts are g1 + g2, for consumers that model one 1GMP (the
// outage smoother's prior).
AugStateMatrix FoldSecondGm(const AugStateMatrix& P);

// GNSS POSITION-ERROR STATES. A standalone receiver's position error is
// time-correlated (multipath, ionosphere, ephemeris: ~1.5 m over ~60 s for
// u-blox-7-like, sim/gnss_model.h), and a filter that takes it as white
// reads its slow wander as IMU error. With `enabled` the error is modelled as
// e = s (g + w) per ENU axis, as the simulator generates it: g a 1GMP of
// sigma gm_sigma_m and correlation time gm_tc_s (3 states, estimated), w
// white of white_sigma_m, and s = reported std / sqrt(gm_sigma^2 +
// white_sigma^2) the receiver's own inflation (s = 1 at the nominal std; a
// format without a reported std gives the fallback std). The position rows
// of H get -s on g and R keeps the white part s^2 white_sigma^2. Velocity
// errors stay white.
struct GnssErrorStates {
  bool enabled = false;
  Eigen::Vector3d gm_sigma_m = Eigen::Vector3d(1.5, 1.5, 3.0);     // ENU
  Eigen::Vector3d gm_tc_s = Eigen::Vector3d::Constant(60.0);       // ENU
  Eigen::Vector3d white_sigma_m = Eigen::Vector3d(0.7, 0.7, 1.4);  // ENU
  Status Validate() const;
  // s per axis for a fix whose position R diagonal (reported std squared)
  // is r_pos.
  Eigen::Vector3d Scale(const Eigen::Vector3d& r_pos) const {
    Eigen::Vector3d s;
    for (int i = 0; i < 3; ++i) {
      s[i] = std::sqrt(r_pos[i]) / std::hypot(gm_sigma_m[i], white_sigma_m[i]);
    }
    return s;
  }
};

// VEHICLE STATES (filters/constraints.h, docs/constraints.md). With
// `mounting`, the residual pitch and heading of the body in the vehicle
// frame, m = (m_pitch, m_yaw) on top of the configured (or automatically
// estimated) C_vb, are two slowly varying states (random walks), seen by the
// NHC and the odometer: C_vb_eff = AttitudeToCnb(0, m_pitch, m_yaw) C_vb.
// With `odometer_scale`, the odometer's scale-factor error k (y = (1 + k)
// v_forward) is a state (random walk). Each starts at 0 with its sigma0.
struct VehicleStateOptions {
  bool mounting = false;
  double mounting_sigma0_rad = 0.0174533;           // 1 deg
  double mounting_rw_rad_per_sqrt_s = 1.7453e-5;    // 1 deg after ~1 h
  bool odometer_scale = false;
  double odometer_scale_sigma0 = 0.02;              // 2 %
  double odometer_scale_rw_per_sqrt_s = 1.667e-5;   // 0.1 % after ~1 h
  // Where the initial attitude came from (RunNavigation sets these from the
  // initialisation): a heading from the GNSS course (static and moving
  // alignment) or a pitch from the velocity (moving) is the vehicle's, not
  // the body's. The body's error then equals the residual mounting error at
  // the start, and P0 says so (InitialMountingCorrelation): the heading
  // (pitch) variance gains mounting_sigma0^2, fully correlated with the
  // mounting state. Without it the filter trusts the course as the body's
  // heading and pulls the mounting yaw toward 0 until manoeuvres overrule it.
  bool initial_heading_from_course = false;
  bool initial_pitch_from_velocity = false;
  Status Validate() const;
};

struct InsGnssFilterOptions {
  // White noise + one 1GMP per axis (body RFU); with second_gm_states, the
  // axes' second_gm as well.
  ImuNoiseModel noise;
  BiasModel bias_model = BiasModel::kGaussMarkov;
  // SECOND 1GMP STATES (kGaussMarkov only). The bias of an axis whose noise
  // model carries second_gm (identify --ml_two_components; the simulator's
  // noise_model_true_2gm.yaml) is b = c + g1 + g2: the used 1GMP g1 (the
  // 15-state bias rows) and g2 of second_gm's sigma and beta (rows
  // kSecondGmBg/Ba, estimated; its mean decays as exp(-beta2 t), and it
  // enters the mechanization, F and H like g1). Axes without second_gm keep
  // zero rows. The covariance step is then dense over the 33 states (`fs`
  // 0.95 s per hour against 0.71 s, bench/filter_bench.cc). Off, or with a
  // bias model other than kGaussMarkov: a second_gm of the model is ignored
  // here; NavigationOptionsFromConfig folds it into the used 1GMP first
  // (CombineSecondGm, core/noise_model.h).
  bool second_gm_states = false;
  // SOEKF: the second-order mean and covariance terms of filters/
  // second_order.h in the propagation and the GNSS update (eqs. 2-7).
  bool second_order = false;
  Eigen::Vector3d lever_arm_b_m = Eigen::Vector3d::Zero();  // l_ba_b, RFU [m]
  GnssStdFallback gnss_std;
  GnssErrorStates gnss_error;
  VehicleStateOptions vehicle;
  bool use_velocity = true;           // GNSS velocity updates when the sample has one
  double gating_probability = 0.999;  // chi-square gate on the NIS; 1 = no gate
  double covariance_interval_s = 0.1; // 0 = every propagation step (10x slower)
  double process_noise_scale = 1.0;   // Qc multiplier (eta starts here)
  double divergence_nis_threshold = 100.0;
  int divergence_count = 10;
  // After divergence_gap_s without an accepted update (an outage), fewer
  // consecutive divergent epochs declare divergence.
  int divergence_count_after_gap = 1;
  double divergence_gap_s = 10.0;
  // Divergence after a gap: inflate P by lambda = NIS / dim and update when
  // lambda <= divergence_inflation_max (stds x 10 at 100), else re-initialise
  // from the fix; 0 = always re-initialise (the first version).
  double divergence_inflation_max = 100.0;
  Status Validate() const;
};

struct InsGnssFilterStats {
  int64_t gnss_epochs = 0;  // GNSS samples offered to Update
  int64_t updates = 0;      // accepted
  int64_t rejected = 0;     // failed the gate
  int64_t covariance_steps = 0;
  int64_t resets = 0;       // re-initialisations after divergence (inflations included)
  int64_t inflations = 0;   // of which covariance inflations after an outage
  double max_accepted_nis = 0.0;
};

struct UpdateReport {
  bool accepted = false;
  bool reset = false;  // this epoch re-initialised the filter
  int dim = 0;
  double nis = 0.0;   // z^T S^-1 z
  double gate = 0.0;  // chi-square quantile for dim (inf without a gate)
  MeasVector z;       // innovation
  MeasMatrix S;       // its predicted covariance
};

class InsGnssFilter {
 public:

  // `imu` is not owned; P0 in the error-state order of conventions.h (its
  // bias block is the turn-on uncertainty).
  InsGnssFilter(const InsGnssFilterOptions& options, const NavState<double>& initial,
                const ErrorStateMatrix& P0, ImuSource* imu);

  // One IMU step that does not pass t (state and covariance); false at the
  // end of the IMU data. See ImuPropagator::StepUntil. An error when the
  // state or P stops being finite (checked at every covariance step).
  StatusOr<bool> StepUntil(double t);
  StatusOr<bool> PropagateTo(double t);

  // GNSS update at the current time (PropagateTo(g.t) first; CHECKed to
  // 1 us). `r_scale` multiplies R per measurement component (the FIS mu;
  // empty = 1).
  UpdateReport Update(const GnssSample& g, const MeasVector& r_scale = MeasVector());

  // A pseudo-measurement at the current time (filters/constraints.h: NHC,
  // ZUPT, ZARU): the first-order EKF update with the same chi-square gate
  // as GNSS (the SOEKF's second-order terms are not applied: the
  // constraints are linear in v and nearly so in psi), no divergence
  // logic. Rejected when NIS exceeds the gate (a skid, a false stop).
  UpdateReport UpdatePseudo(const PseudoMeasurement& m);
  // The bias-corrected body rate at the current time [rad/s].
  Eigen::Vector3d body_rate() const { return CurrentBodyRate(); }

  // Records the linear model for an RTS pass from now on (not owned; null
  // = off): filters/rts_smoother.h.
  void SetRtsRecorder(RtsRecorder* recorder);

  // Process-noise multiplier from now on (the FIS eta).
  void SetProcessNoiseScale(double eta) { eta_ = eta; }

  // Replaces the estimate at the current time by x (total biases, x.t the
  // filter's time, CHECKed to 1 us) and, with GnssErrorStates and a non-null
  // gnss_error_m, the GNSS error estimate: the outage smoother's
  // re-initialisation from a window's end state (smoother.reinit_filter).
  // The turn-on constants stay; the bias change goes to the 1GMP parts. P,
  // the vehicle states and the FIS state stay: at a window's end the
  // smoothed estimate has the filtered one's covariance (a smoother
  // improves the past, not the last state), so the filter's P describes the
  // replaced estimate as well as its own. Not for runs with an RTS recorder
  // (its chain would break without a reset).
  void ReplaceEstimate(const NavState<double>& x, const Eigen::Vector3d* gnss_error_m);

  // The navigation state with the total biases (turn-on + 1GMP).
  NavState<double> state() const;
  // Covariance of the 15 error states of state() (total biases).
  const ErrorStateMatrix& covariance() const { return P15_; }
  // The augmented covariance (turn-on constants in rows 15..20, the GNSS
  // position-error states in rows 21..23, the vehicle states in 24..26, the
  // second 1GMP components in 27..32).
  const AugStateMatrix& augmented_covariance() const { return P_; }
  // The GNSS position-error estimate g (ENU, at the nominal std) [m]; zero
  // without GnssErrorStates.
  const Eigen::Vector3d& gnss_error_estimate() const { return gnss_err_; }
  const InsGnssFilterStats& stats() const { return stats_; }
  // The vehicle-state estimates (zero while disabled): the residual mounting
  // angles (pitch, yaw) [rad] and the odometer scale-factor error [-].
  const VehicleEstimate& vehicle_estimate() const { return vehicle_; }
  // The vehicle frame the constraints use: the base mounting C_vb (set by
  // the constraint runner: the configured one, or the automatic estimate
  // once it exists) with the vehicle-state estimates. known = false while
  // an automatic mounting estimate is pending (no NHC yet).
  VehicleFrame vehicle_frame() const {
    VehicleFrame f;
    f.C_vb = C_vb_base_;
    f.estimate = vehicle_;
    return f;
  }
  bool vehicle_frame_known() const { return vehicle_frame_known_; }
  void SetVehicleFrameBase(const Eigen::Matrix3d& C_vb, bool known) {
    C_vb_base_ = C_vb;
    vehicle_frame_known_ = known;
  }
  // 1-sigma of the three vehicle states.
  Eigen::Vector3d vehicle_std() const {
    return P_.diagonal().segment<3>(kVehicleErr).cwiseMax(0.0).cwiseSqrt();
  }
  // The turn-on bias estimates c (zero without 1GMP states): state() =
  // the 1GMP parts g plus these plus the second 1GMP parts.
  Eigen::Vector3d turn_on_gyro_bias() const { return offset_source_.bg_offset(); }
  Eigen::Vector3d turn_on_accel_bias() const { return offset_source_.ba_offset(); }
  // The second 1GMP estimates g2 (zero without second_gm_states).
  Eigen::Vector3d second_gm_gyro_bias() const { return offset_source_.bg2(); }
  Eigen::Vector3d second_gm_accel_bias() const { return offset_source_.ba2(); }
  // Whether the second 1GMP rows are in use (second_gm_states and a
  // second_gm on at least one axis).
  bool has_second_gm_states() const { return second_gm_active_; }
  // The last bias-corrected IMU increment (coning/sculling history).
  const ImuIncrement<double>& last_increment() const { return propagator_.last_increment(); }
  const ImuPropagatorStats& imu_stats() const { return propagator_.stats(); }

 private:
  void AccumulateStep();
  Eigen::Vector3d CurrentBodyRate() const;
  void FlushCovariance();
  void UpdateTotalCovariance();
  Status CheckFinite() const;

  // Removes the turn-on bias estimate c and the second 1GMP estimate g2
  // from the IMU increments; g2 decays by exp(-beta2 dt) per sample (beta2
  // = 0: held).
  class OffsetSource final : public ImuSource {
   public:
    OffsetSource(ImuSource* inner, const Eigen::Vector3d& bg, const Eigen::Vector3d& ba)
        : inner_(inner), bg_(bg), ba_(ba) {}
    StatusOr<bool> Next(ImuSample* s) override {
      BRIDGENAV_ASSIGN_OR_RETURN(const bool more, inner_->Next(s));
      if (more) {
        if (second_) {
          // The mean over the sample of g2 exp(-beta2 (t - t0)), to first
          // order g2 (1 - beta2 dt / 2), then the decay.
          for (int i = 0; i < 3; ++i) {
            const double ag = std::exp(-beta2_g_[i] * s->dt);
            const double aa = std::exp(-beta2_a_[i] * s->dt);
            s->dtheta[i] -= bg2_[i] * 0.5 * (1.0 + ag) * s->dt;
            s->dvel[i] -= ba2_[i] * 0.5 * (1.0 + aa) * s->dt;
            bg2_[i] *= ag;
            ba2_[i] *= aa;
          }
        }
        s->dtheta -= bg_ * s->dt;
        s->dvel -= ba_ * s->dt;
      }
      return more;
    }
    Eigen::Vector3d bg_offset() const { return bg_; }
    Eigen::Vector3d ba_offset() const { return ba_; }
    Eigen::Vector3d bg2() const { return bg2_; }
    Eigen::Vector3d ba2() const { return ba2_; }
    void Correct(const Eigen::Vector3d& dbg, const Eigen::Vector3d& dba) {
      bg_ -= dbg;
      ba_ -= dba;
    }
    void EnableSecond(const Eigen::Vector3d& beta2_g, const Eigen::Vector3d& beta2_a) {
      second_ = true;
      beta2_g_ = beta2_g;
      beta2_a_ = beta2_a;
    }
    void CorrectSecond(const Eigen::Vector3d& dbg2, const Eigen::Vector3d& dba2) {
      bg2_ -= dbg2;
      ba2_ -= dba2;
    }

   private:
    ImuSource* inner_;
    Eigen::Vector3d bg_, ba_;
    bool second_ = false;
    Eigen::Vector3d bg2_ = Eigen::Vector3d::Zero(), ba2_ = Eigen::Vector3d::Zero();
    Eigen::Vector3d beta2_g_ = Eigen::Vector3d::Zero(), beta2_a_ = Eigen::Vector3d::Zero();
  };
  void ResetFromFix(const GnssSample& g, const GnssMeasurement& m);
  // H over the augmented state from H over the 15 error states: the turn-on
  // constants enter like the biases (GNSS error-state columns zero).
  static MeasJacobianN<kAugStateDim> AugmentJacobian(const MeasJacobian& H);
  // The Kalman update of P_ and the closed-loop feedback of its estimate
  // into the mechanization, the turn-on constants and the GNSS error states.
  void CorrectWith(const MeasVector& z, const MeasJacobianN<kAugStateDim>& H,
                   const MeasMatrix& R, const MeasMatrix& S);

  InsGnssFilterOptions options_;
  bool second_gm_active_ = false;
  OffsetSource offset_source_;
  ImuPropagator propagator_;
  int consecutive_divergent_ = 0;
  double t_last_accepted_ = -1e300;  // last accepted update (or reset)
  AugStateMatrix P_;
  ErrorStateMatrix P15_;  // T P_ T^T
  NoisePsd qc_;
  BiasDecay decay_;
  double eta_;
  // Covariance interval being accumulated: its start state, length and the
  // sum of the corrected velocity increments.
  NavState<double> interval_start_;
  double interval_dt_ = 0.0;
  Eigen::Vector3d interval_dvel_ = Eigen::Vector3d::Zero();
  // Bias-corrected body rates of the last two steps (interval means) and
  // their lengths: the rate at the current time is extrapolated linearly
  // from them for the lever-arm velocity (the interval mean lags by dt / 2).
  Eigen::Vector3d rate_last_ = Eigen::Vector3d::Zero(), rate_prev_ = Eigen::Vector3d::Zero();
  double dt_last_ = 0.0, dt_prev_ = 0.0;
  double gate_[kMaxMeasDim + 1];
  InsGnssFilterStats stats_;
  Eigen::Vector3d gnss_err_ = Eigen::Vector3d::Zero();  // g of GnssErrorStates
  VehicleEstimate vehicle_;
  RtsRecorder* rts_ = nullptr;
  // The model's prior of the correction being made, saved before a fading
  // factor scales P (rts_ only).
  bool rts_prior_saved_ = false;
  AugStateMatrix rts_prior_;
  Eigen::Matrix3d C_vb_base_ = Eigen::Matrix3d::Identity();
  bool vehicle_frame_known_ = true;
};

}  // namespace bridgenav::filters

#endif  // BRIDGENAV_FILTERS_INS_GNSS_FILTER_H_
