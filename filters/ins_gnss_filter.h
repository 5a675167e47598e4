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
#ifndef BRIDGENAV_FILTERS_INS_GNSS_FILTER_H_
#define BRIDGENAV_FILTERS_INS_GNSS_FILTER_H_

#include <cstdint>

#include "core/error_state_model.h"
#include "core/imu_propagator.h"
#include "core/nav_state.h"
#include "core/noise_model.h"
#include "core/status.h"
#include "core/types.h"
#include "filters/covariance.h"
#include "filters/gnss_measurement.h"

namespace bridgenav::filters {

enum class BiasModel {
  kGaussMarkov,  // 1GMP with beta and sigma of the noise model (eq. 22)
  kRandomWalk,   // constant mean, driving PSD: the model's random walk, else 2 beta sigma^2
};

struct InsGnssFilterOptions {
  ImuNoiseModel noise;  // white noise + one 1GMP per axis (body RFU)
  BiasModel bias_model = BiasModel::kGaussMarkov;
  Eigen::Vector3d lever_arm_b_m = Eigen::Vector3d::Zero();  // l_ba_b, RFU [m]
  GnssStdFallback gnss_std;
  bool use_velocity = true;           // GNSS velocity updates when the sample has one
  double gating_probability = 0.999;  // chi-square gate on the NIS; 1 = no gate
  double covariance_interval_s = 0.0; // 0 = every propagation step
  double process_noise_scale = 1.0;   // Qc multiplier (eta starts here)
  Status Validate() const;
};

struct InsGnssFilterStats {
  int64_t gnss_epochs = 0;  // GNSS samples offered to Update
  int64_t updates = 0;      // accepted
  int64_t rejected = 0;     // failed the gate
  int64_t covariance_steps = 0;
  double max_accepted_nis = 0.0;
};

struct UpdateReport {
  bool accepted = false;
  int dim = 0;
  double nis = 0.0;   // z^T S^-1 z
  double gate = 0.0;  // chi-square quantile for dim (inf without a gate)
  MeasVector z;       // innovation
  MeasMatrix S;       // its predicted covariance
};

class InsGnssFilter {
 public:
  // `imu` is not owned; P0 in the error-state order of conventions.h.
  InsGnssFilter(const InsGnssFilterOptions& options, const NavState<double>& initial,
                const ErrorStateMatrix& P0, ImuSource* imu);

  // One IMU step that does not pass t (state and covariance); false at the
  // end of the IMU data. See ImuPropagator::StepUntil.
  StatusOr<bool> StepUntil(double t);
  StatusOr<bool> PropagateTo(double t);

  // GNSS update at the current time (PropagateTo(g.t) first; CHECKed to
  // 1 us). `r_scale` multiplies R per measurement component (the FIS mu;
  // empty = 1).
  UpdateReport Update(const GnssSample& g, const MeasVector& r_scale = MeasVector());

  // Process-noise multiplier from now on (the FIS eta).
  void SetProcessNoiseScale(double eta) { eta_ = eta; }

  const NavState<double>& state() const { return propagator_.state(); }
  const ErrorStateMatrix& covariance() const { return P_; }
  const InsGnssFilterStats& stats() const { return stats_; }
  const ImuPropagatorStats& imu_stats() const { return propagator_.stats(); }

 private:
  void AccumulateStep();
  Eigen::Vector3d CurrentBodyRate() const;
  void FlushCovariance();

  InsGnssFilterOptions options_;
  ImuPropagator propagator_;
  ErrorStateMatrix P_;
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
};

}  // namespace bridgenav::filters

#endif  // BRIDGENAV_FILTERS_INS_GNSS_FILTER_H_
