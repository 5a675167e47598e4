#include "filters/ins_gnss_filter.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include <glog/logging.h>

#include "filters/chi_square.h"
#include "filters/rts_smoother.h"
#include "filters/second_order.h"

namespace bridgenav::filters {
namespace {

ImuPropagatorOptions PropagatorOptions(const InsGnssFilterOptions& o) {
  ImuPropagatorOptions p;
  if (o.bias_model == BiasModel::kGaussMarkov) p.bias_decay = BiasDecayFromModel(o.noise);
  return p;
}

// Both stochastic bias models take the bias PSD from the used 1GMP, q_b = 2
// beta sigma^2: the random-walk solution keeps its short-term growth and drops
// the decay (PropagatorOptions). The informative Allan random walk of the
// noise model overlaps the 1GMP and is never used (core/noise_model.h).
// kNone (random constants) has no bias process noise.
NoisePsd BiasPsd(const InsGnssFilterOptions& o) {
  NoisePsd q = ContinuousNoisePsd(o.noise);
  if (o.bias_model == BiasModel::kNone) q.segment<6>(kNoiseGyroBias).setZero();
  return q;
}

bool HoldsTurnOnOffset(const InsGnssFilterOptions& o) {
  return o.bias_model == BiasModel::kGaussMarkov;
}

// The second 1GMP of an axis (sensor 0 gyro, 1 accel), if the filter models it.
const SecondGaussMarkovTerm* SecondGm(const InsGnssFilterOptions& o, int sensor, int axis) {
  if (!o.second_gm_states || !HoldsTurnOnOffset(o)) return nullptr;
  const AxisNoiseModel& a = sensor == 0 ? o.noise.gyro[axis] : o.noise.accel[axis];
  return a.second_gm ? &*a.second_gm : nullptr;
}

bool UsesSecondGm(const InsGnssFilterOptions& o) {
  for (int s = 0; s < 2; ++s) {
    for (int i = 0; i < 3; ++i) {
      if (SecondGm(o, s, i) != nullptr) return true;
    }
  }
  return false;
}

// beta2 per axis of a sensor (0 where the axis has no second 1GMP).
Eigen::Vector3d SecondGmBeta(const InsGnssFilterOptions& o, int sensor) {
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    if (const SecondGaussMarkovTerm* g = SecondGm(o, sensor, i)) b[i] = g->gm_beta_per_s;
  }
  return b;
}

// The second 1GMP states start at 0 with their stationary variance.
AugStateMatrix WithSecondGmStates(const InsGnssFilterOptions& o, AugStateMatrix P) {
  for (int s = 0; s < 2; ++s) {
    for (int i = 0; i < 3; ++i) {
      if (const SecondGaussMarkovTerm* g = SecondGm(o, s, i)) {
        const int r = (s == 0 ? kSecondGmBg : kSecondGmBa) + i;
        P(r, r) = g->gm_sigma * g->gm_sigma;
      }
    }
  }
  return P;
}

// kGaussMarkov: the P0 bias block goes to the turn-on constants c and the
// 1GMP states start at their stationary variance sigma^2 (uncorrelated with
// the rest). Otherwise the augmented rows are zero.
AugStateMatrix InitialP(const InsGnssFilterOptions& o, const ErrorStateMatrix& P0) {
  AugStateMatrix P = AugStateMatrix::Zero();
  P.topLeftCorner<kErrorStateDim, kErrorStateDim>() = P0;
  if (!HoldsTurnOnOffset(o)) return P;
  // P = S P0 S^T, S moving the bias rows of P0 to the c rows.
  Eigen::Matrix<double, kAugStateDim, kErrorStateDim> S =
      Eigen::Matrix<double, kAugStateDim, kErrorStateDim>::Zero();
  S.topLeftCorner<kBg, kBg>().setIdentity();
  S.block<6, 6>(kTurnOnBg, kBg).setIdentity();
  P = S * P0 * S.transpose();
  for (int i = 0; i < 3; ++i) {
    P(kBg + i, kBg + i) = o.noise.gyro[i].gm_sigma * o.noise.gyro[i].gm_sigma;
    P(kBa + i, kBa + i) = o.noise.accel[i].gm_sigma * o.noise.accel[i].gm_sigma;
  }
  return P;
}

// The GNSS position-error 1GMP starts at 0 with its stationary variance.
AugStateMatrix WithGnssErrorStates(const InsGnssFilterOptions& o, AugStateMatrix P) {
  if (!o.gnss_error.enabled) return P;
  for (int i = 0; i < 3; ++i) {
    P(kGnssErr + i, kGnssErr + i) = o.gnss_error.gm_sigma_m[i] * o.gnss_error.gm_sigma_m[i];
  }
  return P;
}

// The vehicle states start at 0 with their sigma0 (uncorrelated).
AugStateMatrix WithVehicleStates(const InsGnssFilterOptions& o, AugStateMatrix P) {
  const VehicleStateOptions& v = o.vehicle;
  if (v.mounting) {
    P(kVehicleErr, kVehicleErr) = P(kVehicleErr + 1, kVehicleErr + 1) =
        v.mounting_sigma0_rad * v.mounting_sigma0_rad;
  }
  if (v.odometer_scale) {
    P(kVehicleErr + 2, kVehicleErr + 2) = v.odometer_scale_sigma0 * v.odometer_scale_sigma0;
  }
  return P;
}

// The body's heading from the vehicle's course: psi_z = e_course + dm_yaw
// (psi in ENU, estimate - truth; a positive psi_z turns the body's heading
// clockwise, as a positive m_yaw does the body in the vehicle frame, so the
// vehicle's heading error psi_z - dm_yaw keeps only e_course). The same for
// the pitch from the velocity about the body's right axis r_n, where a
// positive psi . r_n lowers the nose: psi . r_n = e_pitch - dm_pitch.
// Adds sigma0^2 s s^T to the (psi, dm) block for s = (+-dir, 1).
AugStateMatrix WithInitialMountingCorrelation(const InsGnssFilterOptions& o,
                                              const NavState<double>& x0, AugStateMatrix P) {
  const VehicleStateOptions& v = o.vehicle;
  if (!v.mounting) return P;
  const double var = v.mounting_sigma0_rad * v.mounting_sigma0_rad;
  auto correlate = [&](const Eigen::Vector3d& psi_dir, int m_row) {
    Eigen::Matrix<double, kAugStateDim, 1> s = Eigen::Matrix<double, kAugStateDim, 1>::Zero();
    s.segment<3>(kAtt) = psi_dir;
    s(m_row) = 1.0;
    P += var * s * s.transpose();
    // The mounting state's own variance was already var: keep it.
    P(m_row, m_row) -= var;
  };
  if (v.initial_heading_from_course) correlate(Eigen::Vector3d::UnitZ(), kVehicleErr + 1);
  if (v.initial_pitch_from_velocity) {
    const Eigen::Vector3d right_n = x0.q_nb.toRotationMatrix().col(0);
    correlate(-right_n, kVehicleErr);
  }
  return P;
}

NavState<double> WithoutBiases(NavState<double> x) {
  x.bg.setZero();
  x.ba.setZero();
  return x;
}

}  // namespace

Status GnssErrorStates::Validate() const {
  if (!enabled) return Status::Ok();
  if (!(gm_sigma_m.array() > 0.0).all() || !(gm_tc_s.array() > 0.0).all() ||
      !(white_sigma_m.array() > 0.0).all() || !gm_sigma_m.allFinite() ||
      !gm_tc_s.allFinite() || !white_sigma_m.allFinite()) {
    return Status::Error("GNSS error states: sigmas and correlation times must be positive");
  }
  return Status::Ok();
}

Status VehicleStateOptions::Validate() const {
  if (!(mounting_sigma0_rad > 0.0) || !std::isfinite(mounting_sigma0_rad) ||
      !(mounting_rw_rad_per_sqrt_s >= 0.0) || !std::isfinite(mounting_rw_rad_per_sqrt_s) ||
      !(odometer_scale_sigma0 > 0.0) || !std::isfinite(odometer_scale_sigma0) ||
      !(odometer_scale_rw_per_sqrt_s >= 0.0) || !std::isfinite(odometer_scale_rw_per_sqrt_s)) {
    return Status::Error(
        "vehicle states: initial sigmas must be > 0 and random walks >= 0 (finite)");
  }
  return Status::Ok();
}

Status InsGnssFilterOptions::Validate() const {
  BRIDGENAV_RETURN_IF_ERROR(ValidateNoiseModel(noise, "noise model"));
  if (!lever_arm_b_m.allFinite()) return Status::Error("lever arm: not finite");
  if (!(gnss_std.position_std_m > 0.0) || !(gnss_std.vertical_std_ratio > 0.0) ||
      !(gnss_std.velocity_std_mps > 0.0)) {
    return Status::Error("GNSS std fallback: must be positive");
  }
  BRIDGENAV_RETURN_IF_ERROR(gnss_error.Validate());
  BRIDGENAV_RETURN_IF_ERROR(vehicle.Validate());
  if (!(gating_probability > 0.0 && gating_probability <= 1.0)) {
    return Status::Error("gating probability: must be in (0, 1]");
  }
  if (!(covariance_interval_s >= 0.0)) return Status::Error("covariance interval: must be >= 0");
  if (!(process_noise_scale > 0.0)) return Status::Error("process noise scale: must be > 0");
  if (!(divergence_nis_threshold > 0.0) || divergence_count < 1 ||
      divergence_count_after_gap < 1 || !(divergence_gap_s > 0.0) ||
      !(divergence_inflation_max >= 0.0)) {
    return Status::Error("divergence: threshold and gap must be > 0 and counts >= 1");
  }
  return Status::Ok();
}

InsGnssFilter::InsGnssFilter(const InsGnssFilterOptions& options, const NavState<double>& initial,
                             const ErrorStateMatrix& P0, ImuSource* imu)
    : options_(options),
      second_gm_active_(UsesSecondGm(options)),
      offset_source_(imu, HoldsTurnOnOffset(options) ? initial.bg : Eigen::Vector3d::Zero(),
                     HoldsTurnOnOffset(options) ? initial.ba : Eigen::Vector3d::Zero()),
      propagator_(HoldsTurnOnOffset(options) ? WithoutBiases(initial) : initial, &offset_source_,
                  PropagatorOptions(options)),
      P_(WithInitialMountingCorrelation(
          options, initial,
          WithSecondGmStates(options, WithVehicleStates(options, WithGnssErrorStates(
                                                       options, InitialP(options, P0)))))),
      qc_(BiasPsd(options)),
      decay_(PropagatorOptions(options).bias_decay),
      eta_(options.process_noise_scale),
      interval_start_(propagator_.state()) {
  const Status valid = options.Validate();
  CHECK(valid.ok()) << valid.message();
  if (second_gm_active_) {
    offset_source_.EnableSecond(SecondGmBeta(options, 0), SecondGmBeta(options, 1));
  }
  UpdateTotalCovariance();
  gate_[0] = 0.0;
  for (int m = 1; m <= kMaxMeasDim; ++m) {
    gate_[m] = options.gating_probability < 1.0
                   ? ChiSquareQuantile(m, options.gating_probability)
                   : std::numeric_limits<double>::infinity();
  }
}

NavState<double> InsGnssFilter::state() const {
  NavState<double> x = propagator_.state();
  x.bg += offset_source_.bg_offset() + offset_source_.bg2();
  x.ba += offset_source_.ba_offset() + offset_source_.ba2();
  return x;
}

void InsGnssFilter::ResetFromFix(const GnssSample& g, const GnssMeasurement& m) {
  NavState<double> x = propagator_.state();
  x.lla = ImuPositionFromAntenna(g.lla, x.q_nb, options_.lever_arm_b_m);
  if (m.has_velocity) x.v_n = g.v_n;
  propagator_.SetState(x);
  interval_start_ = x;
  // Position/velocity blocks from R, no correlation with the rest.
  P_.middleRows<6>(kPos).setZero();
  P_.middleCols<6>(kPos).setZero();
  P_.block<3, 3>(kPos, kPos) = m.R.topLeftCorner<3, 3>();
  P_.block<3, 3>(kVel, kVel) = m.has_velocity
                                   ? Eigen::Matrix3d(m.R.bottomRightCorner<3, 3>())
                                   : Eigen::Matrix3d(Eigen::Matrix3d::Identity() * 100.0);
  if (options_.gnss_error.enabled) {
    // The fix's whole error is in the position block (m.R is the reported
    // one here): the GNSS error state restarts at 0, uncorrelated.
    gnss_err_.setZero();
    P_.middleRows<3>(kGnssErr).setZero();
    P_.middleCols<3>(kGnssErr).setZero();
    for (int i = 0; i < 3; ++i) {
      P_(kGnssErr + i, kGnssErr + i) =
          options_.gnss_error.gm_sigma_m[i] * options_.gnss_error.gm_sigma_m[i];
    }
  }
  UpdateTotalCovariance();
  if (rts_ != nullptr) rts_->Reset(g.t, P_);
  ++stats_.resets;
  // User-facing: `run` prints the count and the output marks the epoch.
  VLOG(1) << "filter diverged (" << consecutive_divergent_
               << " consecutive rejected epochs): position and velocity re-initialised from "
                  "the GNSS fix at "
               << g.t;
}

Eigen::Vector3d InsGnssFilter::CurrentBodyRate() const {
  if (dt_prev_ <= 0.0) return rate_last_;
  return rate_last_ + (rate_last_ - rate_prev_) * (dt_last_ / (dt_last_ + dt_prev_));
}

void InsGnssFilter::AccumulateStep() {
  const ImuIncrement<double>& inc = propagator_.last_increment();
  rate_prev_ = rate_last_;
  dt_prev_ = dt_last_;
  rate_last_ = inc.dtheta / inc.dt;
  dt_last_ = inc.dt;
  interval_dt_ += inc.dt;
  interval_dvel_ += inc.dvel;
  if (interval_dt_ >= options_.covariance_interval_s) FlushCovariance();
}

ErrorStateMatrix TotalErrorCovariance(const AugStateMatrix& P) {
  // The c and g2 rows and columns are added to the bias rows and columns.
  Eigen::Matrix<double, kAugStateDim, kErrorStateDim> A = P.leftCols<kErrorStateDim>();
  A.rightCols<6>() += P.middleCols<6>(kTurnOnBg) + P.middleCols<6>(kSecondGmBg);
  ErrorStateMatrix P15 = A.topRows<kErrorStateDim>();
  P15.bottomRows<6>() += A.middleRows<6>(kTurnOnBg) + A.middleRows<6>(kSecondGmBg);
  return P15;
}

ErrorState TotalErrorVector(const AugState& e) {
  ErrorState e15 = e.head<kErrorStateDim>();
  e15.segment<6>(kBg) += e.segment<6>(kTurnOnBg) + e.segment<6>(kSecondGmBg);
  return e15;
}

AugStateMatrix FoldSecondGm(const AugStateMatrix& P) {
  AugStateMatrix Q = P;
  Q.middleCols<6>(kBg) += Q.middleCols<6>(kSecondGmBg);
  Q.middleRows<6>(kBg) += Q.middleRows<6>(kSecondGmBg);
  Q.middleRows<6>(kSecondGmBg).setZero();
  Q.middleCols<6>(kSecondGmBg).setZero();
  return Q;
}

void InsGnssFilter::UpdateTotalCovariance() { P15_ = TotalErrorCovariance(P_); }

void InsGnssFilter::SetRtsRecorder(RtsRecorder* recorder) {
  rts_ = recorder;
  if (rts_ != nullptr) {
    // Without second-1GMP states their rows stay zero: the nodes keep 27.
    rts_->SetDimension(second_gm_active_ ? kAugStateDim : kSecondGmBg);
    rts_->Start(propagator_.state().t, P_);
  }
}

void InsGnssFilter::FlushCovariance() {
  if (interval_dt_ <= 0.0) {
    interval_start_ = propagator_.state();
    return;
  }
  const ErrorStateModel model =
      LinearizeErrorState(interval_start_, interval_dvel_ / interval_dt_, decay_);
  ErrorStateMatrix Phi, Qd;
  DiscretizeErrorState(model, qc_ * eta_, interval_dt_, &Phi, &Qd);
  if (options_.second_order) {
    // Terms at the interval start, with the prior P (eqs. 2-3).
    const SecondOrderTerms t =
        ProcessSecondOrderTerms(interval_start_, interval_dvel_ / interval_dt_, interval_dt_);
    const auto mean = SecondOrderMean(t, P15_);
    const auto cov = SecondOrderCovariance(t, P15_);
    ErrorState m = ErrorState::Zero();
    for (int i = 0; i < t.rows; ++i) {
      m(t.row[i]) = mean[i];
      for (int j = 0; j < t.rows; ++j) Qd(t.row[i], t.row[j]) += cov(i, j);
    }
    propagator_.SetState(Plus(propagator_.state(), ErrorState(-m)));
  }
  // Augmented transition: the turn-on constants enter like the biases (the F
  // columns of the bias states, without the 1GMP decay rows) and stay
  // constant; Phi_c = B dt + F B dt^2 / 2 to the order of Phi, no noise.
  // The GNSS-error and vehicle states (the tail) evolve on their own with a
  // diagonal transition: PropagateCovarianceDiagonalTail.
  constexpr int kHead = kGnssErr;  // [dr dv psi dg c]
  constexpr int kTail = kAugStateDim - kHead;
  SquareMatrix<kHead> PhiH = SquareMatrix<kHead>::Identity();
  SquareMatrix<kHead> QdH = SquareMatrix<kHead>::Zero();
  PhiH.topLeftCorner<kErrorStateDim, kErrorStateDim>() = Phi;
  QdH.topLeftCorner<kErrorStateDim, kErrorStateDim>() = Qd;
  if (HoldsTurnOnOffset(options_)) {
    Eigen::Matrix<double, kErrorStateDim, 6> B = model.F.middleCols<6>(kBg);
    B.middleRows<6>(kBg).setZero();
    const double dt = interval_dt_;
    PhiH.block<kErrorStateDim, 6>(0, kTurnOnBg) = B * dt + model.F * B * (0.5 * dt * dt);
  }
  Eigen::Matrix<double, kTail, 1> d = Eigen::Matrix<double, kTail, 1>::Ones();
  Eigen::Matrix<double, kTail, 1> q = Eigen::Matrix<double, kTail, 1>::Zero();
  if (options_.gnss_error.enabled) {
    // Exact 1GMP discretisation; the estimate decays with its mean.
    for (int i = 0; i < 3; ++i) {
      const double a = std::exp(-interval_dt_ / options_.gnss_error.gm_tc_s[i]);
      const double sigma = options_.gnss_error.gm_sigma_m[i];
      d(kGnssErr - kHead + i) = a;
      q(kGnssErr - kHead + i) = sigma * sigma * (1.0 - a * a);
      gnss_err_[i] *= a;
    }
  }
  // Vehicle states: random walks.
  const VehicleStateOptions& veh = options_.vehicle;
  if (veh.mounting) {
    const double qm = veh.mounting_rw_rad_per_sqrt_s * veh.mounting_rw_rad_per_sqrt_s;
    q(kVehicleErr - kHead) = q(kVehicleErr - kHead + 1) = qm * interval_dt_;
  }
  if (veh.odometer_scale) {
    const double qk = veh.odometer_scale_rw_per_sqrt_s * veh.odometer_scale_rw_per_sqrt_s;
    q(kVehicleErr - kHead + 2) = qk * interval_dt_;
  }
  if (second_gm_active_) {
    // The second 1GMP components couple into the navigation rows like the
    // biases, with their own decay: a dense step over all states.
    AugStateMatrix Phi_full = AugStateMatrix::Zero();
    AugStateMatrix Qd_full = AugStateMatrix::Zero();
    Phi_full.topLeftCorner<kHead, kHead>() = PhiH;
    Qd_full.topLeftCorner<kHead, kHead>() = QdH;
    Phi_full.bottomRightCorner<kTail, kTail>().diagonal() = d;
    Qd_full.bottomRightCorner<kTail, kTail>().diagonal() = q;
    // The turn-on constants' columns of PhiH (second_gm_active_ implies
    // kGaussMarkov): the bias coupling without decay.
    const Eigen::Matrix<double, kErrorStateDim, 6> coupling =
        PhiH.block<kErrorStateDim, 6>(0, kTurnOnBg);
    const double dt = interval_dt_;
    for (int s = 0; s < 2; ++s) {
      for (int i = 0; i < 3; ++i) {
        const SecondGaussMarkovTerm* g = SecondGm(options_, s, i);
        if (g == nullptr) continue;
        const int col = (s == 0 ? kSecondGmBg : kSecondGmBa) + i;
        const double a = std::exp(-g->gm_beta_per_s * dt);
        // The mean of the decaying g2 over the interval: (1 + a) / 2.
        Phi_full.block<kErrorStateDim, 1>(0, col) = coupling.col(3 * s + i) * (0.5 * (1.0 + a));
        Phi_full(col, col) = a;
        Qd_full(col, col) = eta_ * g->gm_sigma * g->gm_sigma * (1.0 - a * a);
      }
    }
    PropagateCovariance<kAugStateDim>(Phi_full, Qd_full, &P_);
    UpdateTotalCovariance();
    if (rts_ != nullptr) rts_->Transition(Phi_full, propagator_.state().t, P_);
  } else {
    // The second-1GMP rows are zero and stay so: propagate the leading
    // states alone.
    constexpr int kLead = kSecondGmBg;
    SquareMatrix<kLead> P = P_.topLeftCorner<kLead, kLead>();
    PropagateCovarianceDiagonalTail<kLead, kHead>(PhiH, QdH, d.head<kLead - kHead>(),
                                                  q.head<kLead - kHead>(), &P);
    P_.topLeftCorner<kLead, kLead>() = P;
    UpdateTotalCovariance();
    if (rts_ != nullptr) rts_->Transition(PhiH, d, propagator_.state().t, P_);
  }
  ++stats_.covariance_steps;
  interval_start_ = propagator_.state();
  interval_dt_ = 0.0;
  interval_dvel_.setZero();
}

Status InsGnssFilter::CheckFinite() const {
  const NavState<double>& x = propagator_.state();
  if (P_.allFinite() && x.lla.allFinite() && x.v_n.allFinite() && x.q_nb.coeffs().allFinite() &&
      x.bg.allFinite() && x.ba.allFinite()) {
    return Status::Ok();
  }
  char buf[160];
  std::snprintf(buf, sizeof(buf),
                "filter: the state or its covariance is no longer finite at t = %.3f s (GPS) "
                "after %lld covariance steps; check the noise model",
                x.t, static_cast<long long>(stats_.covariance_steps));
  return Status::Error(buf);
}

StatusOr<bool> InsGnssFilter::StepUntil(double t) {
  const double before = propagator_.state().t;
  const int64_t steps = stats_.covariance_steps;
  BRIDGENAV_ASSIGN_OR_RETURN(const bool more, propagator_.StepUntil(t));
  if (more && propagator_.state().t > before) AccumulateStep();
  // After every covariance step (and the updates before it): cheap, and a
  // non-finite number never reaches the output.
  if (stats_.covariance_steps != steps) BRIDGENAV_RETURN_IF_ERROR(CheckFinite());
  return more;
}

StatusOr<bool> InsGnssFilter::PropagateTo(double t) {
  while (propagator_.state().t < t - 1e-9) {
    BRIDGENAV_ASSIGN_OR_RETURN(const bool more, StepUntil(t));
    if (!more) return false;
  }
  return true;
}

UpdateReport InsGnssFilter::Update(const GnssSample& g, const MeasVector& r_scale) {
  CHECK_LT(std::abs(g.t - propagator_.state().t), 1e-6)
      << "Update at " << g.t << " with the state at " << propagator_.state().t;
  FlushCovariance();
  ++stats_.gnss_epochs;
  const NavState<double> x = state();  // with the total bias, for w_ib
  GnssMeasurement m = BuildGnssMeasurement(x, CurrentBodyRate(), g, options_.lever_arm_b_m,
                                           options_.gnss_std, options_.use_velocity);
  // GNSS error states: the position error is s (g + w); R keeps the white
  // part, the prediction gets s g_hat and H the column -s (see the header).
  Eigen::Vector3d s_gnss = Eigen::Vector3d::Zero();
  const GnssErrorStates& ge = options_.gnss_error;
  if (ge.enabled) {
    s_gnss = ge.Scale(m.R.diagonal().head<3>());
    for (int i = 0; i < 3; ++i) {
      m.R(i, i) = s_gnss[i] * s_gnss[i] * ge.white_sigma_m[i] * ge.white_sigma_m[i];
      m.z(i) -= s_gnss[i] * gnss_err_[i];
    }
  }
  if (r_scale.size() == m.dim) {
    for (int i = 0; i < m.dim; ++i) m.R(i, i) *= r_scale[i];
  }
  if (options_.second_order) {
    // Predicted measurement + 1/2 tr(H_xx P); R + 1/2 tr(H_xx P H_xx P).
    const SecondOrderTerms t =
        MeasurementSecondOrderTerms(x, CurrentBodyRate(), options_.lever_arm_b_m, m.has_velocity);
    const auto mean = SecondOrderMean(t, P15_);
    const auto cov = SecondOrderCovariance(t, P15_);
    for (int i = 0; i < t.rows; ++i) {
      m.z(t.row[i]) -= mean[i];
      for (int j = 0; j < t.rows; ++j) m.R(t.row[i], t.row[j]) += cov(i, j);
    }
  }
  MeasJacobianN<kAugStateDim> H21 = AugmentJacobian(m.H);
  for (int i = 0; i < 3; ++i) H21(i, kGnssErr + i) = -s_gnss[i];
  UpdateReport report;
  report.dim = m.dim;
  report.z = m.z;
  report.S = ge.enabled ? InnovationCovariance(P_, H21, m.R)
                        : InnovationCovariance(P15_, m.H, m.R);
  report.nis = m.z.dot(report.S.ldlt().solve(m.z));
  report.gate = gate_[m.dim];
  const bool rejected = !(report.nis <= report.gate);
  if (rejected || report.nis > options_.divergence_nis_threshold) {
    ++consecutive_divergent_;
  } else {
    consecutive_divergent_ = 0;
  }
  const bool after_gap = g.t - t_last_accepted_ > options_.divergence_gap_s;
  const bool divergent =
      consecutive_divergent_ >=
      (after_gap ? options_.divergence_count_after_gap : options_.divergence_count);
  const double lambda = report.nis / m.dim;
  bool inflated = false;
  if (divergent && after_gap && lambda <= options_.divergence_inflation_max) {
    // After an outage the drift exceeded P: inflate P so this innovation is
    // consistent (NIS ~ dim) and update, keeping the correlations between
    // the position/velocity error and the attitude and biases that a reset
    // would clear (see the header).
    if (rts_ != nullptr) {
      rts_prior_ = P_;  // the model's prior for the RTS pass (rts_smoother.h)
      rts_prior_saved_ = true;
    }
    ScaleCovariance(lambda, &P_);
    UpdateTotalCovariance();
    report.S = ge.enabled ? InnovationCovariance(P_, H21, m.R)
                          : InnovationCovariance(P15_, m.H, m.R);
    consecutive_divergent_ = 0;
    ++stats_.resets;
    ++stats_.inflations;
    report.reset = true;
    inflated = true;
  } else if (divergent) {
    if (ge.enabled) {
      // Reset to the fix with its whole reported error.
      for (int i = 0; i < 3; ++i) {
        m.R(i, i) += s_gnss[i] * s_gnss[i] * ge.gm_sigma_m[i] * ge.gm_sigma_m[i];
      }
    }
    ResetFromFix(g, m);
    consecutive_divergent_ = 0;
    t_last_accepted_ = g.t;
    report.reset = true;
    return report;
  }
  if (rejected && !inflated) {
    ++stats_.rejected;
    VLOG(1) << "GNSS at " << g.t << " rejected: NIS " << report.nis << " > " << report.gate;
    return report;
  }
  CorrectWith(m.z, H21, m.R, report.S);
  report.accepted = true;
  t_last_accepted_ = g.t;
  ++stats_.updates;
  stats_.max_accepted_nis = std::max(stats_.max_accepted_nis, report.nis);
  return report;
}

MeasJacobianN<kAugStateDim> InsGnssFilter::AugmentJacobian(const MeasJacobian& H) {
  MeasJacobianN<kAugStateDim> H21 = MeasJacobianN<kAugStateDim>::Zero(H.rows(), kAugStateDim);
  H21.leftCols<kErrorStateDim>() = H;
  H21.middleCols<6>(kTurnOnBg) = H.middleCols<6>(kBg);
  H21.middleCols<6>(kSecondGmBg) = H.middleCols<6>(kBg);
  return H21;
}

void InsGnssFilter::CorrectWith(const MeasVector& z, const MeasJacobianN<kAugStateDim>& H,
                                const MeasMatrix& R, const MeasMatrix& S) {
  if (rts_ != nullptr && !rts_prior_saved_) rts_prior_ = P_;
  AugState dx = AugState::Zero();
  if (second_gm_active_) {
    dx = KalmanUpdate(z, H, R, S, &P_);
  } else {
    // The second-1GMP rows are zero: update the leading states alone (the
    // same numbers, a third fewer flops at the constraints' 10 Hz).
    constexpr int kLead = kSecondGmBg;
    SquareMatrix<kLead> P = P_.topLeftCorner<kLead, kLead>();
    const MeasJacobianN<kLead> Hl = H.leftCols<kLead>();
    dx.head<kLead>() = KalmanUpdate(z, Hl, R, S, &P);
    P_.topLeftCorner<kLead, kLead>() = P;
  }
  UpdateTotalCovariance();
  if (rts_ != nullptr) {
    rts_->Correction(propagator_.state().t, rts_prior_, dx, P_);
    rts_prior_saved_ = false;
  }
  propagator_.SetState(Plus(propagator_.state(), ErrorState(-dx.head<kErrorStateDim>())));
  offset_source_.Correct(dx.segment<3>(kTurnOnBg), dx.segment<3>(kTurnOnBa));
  if (second_gm_active_) {
    offset_source_.CorrectSecond(dx.segment<3>(kSecondGmBg), dx.segment<3>(kSecondGmBa));
  }
  gnss_err_ -= dx.segment<3>(kGnssErr);
  vehicle_.mount_pitch -= dx(kVehicleErr);
  vehicle_.mount_yaw -= dx(kVehicleErr + 1);
  vehicle_.odo_scale -= dx(kVehicleErr + 2);
  interval_start_ = propagator_.state();
}

void InsGnssFilter::ReplaceEstimate(const NavState<double>& x,
                                    const Eigen::Vector3d* gnss_error_m) {
  CHECK_LT(std::abs(x.t - propagator_.state().t), 1e-6)
      << "ReplaceEstimate at " << x.t << " with the state at " << propagator_.state().t;
  CHECK(rts_ == nullptr) << "ReplaceEstimate with an RTS recorder";
  FlushCovariance();
  NavState<double> y = x;
  y.t = propagator_.state().t;
  y.bg -= offset_source_.bg_offset() + offset_source_.bg2();
  y.ba -= offset_source_.ba_offset() + offset_source_.ba2();
  propagator_.SetState(y);
  if (options_.gnss_error.enabled && gnss_error_m != nullptr) gnss_err_ = *gnss_error_m;
  interval_start_ = propagator_.state();
}

UpdateReport InsGnssFilter::UpdatePseudo(const PseudoMeasurement& m) {
  FlushCovariance();
  MeasJacobianN<kAugStateDim> H21 = AugmentJacobian(m.H);
  if (m.H_vehicle.rows() == m.dim) H21.middleCols<3>(kVehicleErr) = m.H_vehicle;
  UpdateReport report;
  report.dim = m.dim;
  report.z = m.z;
  report.S = InnovationCovariance(P_, H21, m.R);
  report.nis = m.z.dot(report.S.ldlt().solve(m.z));
  report.gate = gate_[m.dim];
  if (!(report.nis <= report.gate)) return report;
  CorrectWith(m.z, H21, m.R, report.S);
  report.accepted = true;
  return report;
}

}  // namespace bridgenav::filters
