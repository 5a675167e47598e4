#include "filters/navigation.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include <glog/logging.h>

#include "core/earth.h"
#include "core/outages.h"
#include "core/sensor_setup.h"
#include "core/time.h"
#include "core/units.h"

namespace bridgenav::filters {

void SetStdFromCovariance(const ErrorStateMatrix& P, TrajectoryPoint* p) {
  for (int i = 0; i < 3; ++i) {
    p->pos_std[i] = std::sqrt(P(kPos + i, kPos + i));
    p->vel_std[i] = std::sqrt(P(kVel + i, kVel + i));
  }
  const Eigen::Matrix3d C_bn = p->state.q_nb.conjugate().toRotationMatrix();
  const Eigen::Matrix3d P_att_b = C_bn * P.block<3, 3>(kAtt, kAtt) * C_bn.transpose();
  p->att_std = Eigen::Vector3d(std::sqrt(P_att_b(1, 1)), std::sqrt(P_att_b(0, 0)),
                               std::sqrt(P(kAtt + 2, kAtt + 2)));
}

StatusOr<NavigationOptions> NavigationOptionsFromConfig(const RunConfig& c,
                                                        const ImuNoiseModel& noise) {
  NavigationOptions o;
  switch (c.filter.solution) {
    case Solution::kFs:
      o.filter.bias_model = BiasModel::kGaussMarkov;
      o.filter.second_order = true;
      o.use_fis = true;
      o.fis = FisOptionsFromConfig(c.fis);
      BRIDGENAV_RETURN_IF_ERROR(o.fis.Validate());
      break;
    case Solution::kSoekf:
      o.filter.bias_model = BiasModel::kNone;
      o.filter.second_order = true;
      break;
    case Solution::kSoekfGm:
      o.filter.bias_model = BiasModel::kGaussMarkov;
      o.filter.second_order = true;
      break;
    case Solution::kEkf:
      o.filter.bias_model = BiasModel::kGaussMarkov;
      break;
    case Solution::kEkfRw:
      o.filter.bias_model = BiasModel::kRandomWalk;
      break;
  }
  const SensorSetup sensor = MakeSensorSetup(c.sensor);
  // The data is rotated into the body frame (MountedImuSource): so is the model.
  BRIDGENAV_ASSIGN_OR_RETURN(o.filter.noise, NoiseModelInBodyAxes(noise, sensor.C_bs));
  // A two-component model's second 1GMP: bias states (auto: whenever the
  // model has one and the solution has 1GMP states), else folded into the
  // used 1GMP.
  o.filter.second_gm_states = o.filter.bias_model == BiasModel::kGaussMarkov &&
                              c.filter.second_gm_states != GnssErrorStatesMode::kOff &&
                              HasSecondGm(o.filter.noise);
  if (c.filter.second_gm_states == GnssErrorStatesMode::kOn && !o.filter.second_gm_states) {
    return Status::Error(
        "filter.second_gm_states: true needs a noise model with a second_gm (`bridgenav "
        "identify --ml_two_components`, or the simulator's noise_model_true_2gm.yaml) and a "
        "solution with 1GMP bias states (fs, soekf-gm, ekf)");
  }
  if (!o.filter.second_gm_states) o.filter.noise = CombineSecondGm(o.filter.noise);
  o.filter.lever_arm_b_m = sensor.l_ba_b;
  o.filter.gnss_std.position_std_m = c.gnss.position_std_m;
  o.filter.gnss_std.vertical_std_ratio = c.gnss.vertical_std_ratio;
  o.filter.gnss_std.velocity_std_mps = c.gnss.velocity_std_mps;
  if (c.gnss.position_std_source == GnssStdSource::kHdop) {
    o.filter.gnss_std.hdop_uere_m = c.gnss.uere_m;
  }
  for (int i = 0; i < 3; ++i) {
    o.filter.gnss_error.gm_sigma_m[i] = c.gnss.error_gm_sigma_enu_m[i];
    o.filter.gnss_error.gm_tc_s[i] = c.gnss.error_gm_correlation_time_s[i];
    o.filter.gnss_error.white_sigma_m[i] = c.gnss.error_white_sigma_enu_m[i];
  }
  o.filter.gating_probability = c.filter.gating_probability;
  o.filter.covariance_interval_s = c.filter.covariance_interval_s;
  o.filter.process_noise_scale = c.noise.process_noise_scale;
  o.filter.divergence_nis_threshold = c.filter.divergence_nis_threshold;
  o.filter.divergence_count = c.filter.divergence_count;
  o.filter.divergence_count_after_gap = c.filter.divergence_count_after_gap;
  o.filter.divergence_gap_s = c.filter.divergence_gap_s;
  o.filter.divergence_inflation_max = c.filter.divergence_inflation_max;
  BRIDGENAV_RETURN_IF_ERROR(o.filter.Validate());
  switch (c.init.mode) {
    case InitMode::kAuto: o.init.method = InitMethod::kAuto; break;
    case InitMode::kStatic: o.init.method = InitMethod::kStatic; break;
    case InitMode::kMoving: o.init.method = InitMethod::kMoving; break;
    case InitMode::kReference: o.init.method = InitMethod::kReference; break;
  }
  o.init.static_duration_s = c.init.static_duration_s;
  o.init.min_speed_mps = c.init.min_speed_mps;
  o.init.lever_arm_b_m = sensor.l_ba_b;
  o.P0 = InitialCovariance(sensor);
  BRIDGENAV_RETURN_IF_ERROR(
      ParseConstraintList(EffectiveConstraintList(c.constraints), &o.constraints));
  // A receiver's position error is time-correlated; taken as white it makes
  // the filter's position std 3-5x too small without constraints and 3-8x
  // with them (NEES 24-180 against 2.4-7.9, docs/constraints.md), so auto
  // models it. false is the paper's filter (data/config/paper_filter.yaml).
  o.filter.gnss_error.enabled = c.gnss.error_states != GnssErrorStatesMode::kOff;
  o.constraints.nhc_interval_s = c.constraints.nhc_interval_s;
  o.constraints.nhc_std_mps = c.constraints.nhc_std_mps;
  o.constraints.nhc_aided_interval_s = c.constraints.nhc_aided_interval_s;
  o.constraints.nhc_aided_std_mps = c.constraints.nhc_aided_std_mps;
  o.constraints.nhc_lever_arm_b_m = Eigen::Vector3d(c.constraints.nhc_lever_arm_m[0],
                                                    c.constraints.nhc_lever_arm_m[1],
                                                    c.constraints.nhc_lever_arm_m[2]);
  o.constraints.zupt_window_s = c.constraints.zupt_window_s;
  o.constraints.zupt_threshold_scale = c.constraints.zupt_threshold_scale;
  o.constraints.zupt_std_mps = c.constraints.zupt_std_mps;
  o.constraints.zupt_max_speed_mps = c.constraints.zupt_max_speed_mps;
  o.constraints.zaru_std_scale = c.constraints.zaru_std_scale;
  o.constraints.auto_mounting = c.constraints.auto_mounting;
  o.constraints.auto_mounting_s = c.constraints.auto_mounting_s;
  o.constraints.odo_std_mps = c.constraints.odo_std_mps;
  o.constraints.odo_lever_arm_b_m = Eigen::Vector3d(c.constraints.odo_lever_arm_m[0],
                                                    c.constraints.odo_lever_arm_m[1],
                                                    c.constraints.odo_lever_arm_m[2]);
  BRIDGENAV_RETURN_IF_ERROR(o.constraints.Validate());
  // The vehicle states exist for the measurements that see them.
  o.filter.vehicle.mounting =
      c.constraints.mounting_states && (o.constraints.nhc || o.constraints.odo);
  o.filter.vehicle.mounting_sigma0_rad = DegToRad(c.constraints.mounting_sigma0_deg);
  o.filter.vehicle.odometer_scale = o.constraints.odo;
  o.filter.vehicle.odometer_scale_sigma0 = c.constraints.odo_scale_sigma0;
  BRIDGENAV_RETURN_IF_ERROR(o.filter.vehicle.Validate());  // the rest of o.filter is checked above
  o.output_interval_s = c.output.rate_hz > 0.0 ? 1.0 / c.output.rate_hz : 0.0;
  return o;
}

namespace {

// Applies the land-vehicle constraints after every IMU step
// (filters/constraints.h): NHC every nhc_interval_s; while the detector and
// the filter's speed say stationary, ZUPT at the same spacing and ZARU once
// per detector window (non-overlapping windows: independent means).
class ConstraintRunner {
 public:
  ConstraintRunner(const NavigationOptions& o, InsGnssFilter* f, ConstraintStats* stats)
      : c_(o.constraints), noise_(o.filter.noise), filter_(f), stats_(stats),
        odometer_(o.constraints.odo ? o.odometer : nullptr),
        mounting_pending_(o.constraints.auto_mounting) {
    filter_->SetVehicleFrameBase(o.constraints.C_vb, !mounting_pending_);
  }

  Status Step() {
    if (!c_.any()) return Status::Ok();
    const ImuIncrement<double>& inc = filter_->last_increment();
    const NavState<double> x = filter_->state();
    const double t = x.t;
    if ((c_.zupt || c_.zaru) && inc.dt > 0.0) {
      if (!detector_) {
        detector_.emplace(noise_, std::round(1.0 / inc.dt), c_.zupt_window_s,
                          c_.zupt_threshold_scale);
        detector_->SetGravity(NormalGravity<double>(x.lla.x(), x.lla.z()));
      }
      detector_->Push(inc.dvel / inc.dt, inc.dtheta / inc.dt);
      // A recent odometer reading must say standstill too (wheels at rest),
      // and so must a recent GNSS velocity.
      const bool odo_still = !(t - odo_last_t_ <= c_.odo_max_interval_s) ||
                             std::abs(odo_last_speed_) < kOdometerStillMps;
      const bool gnss_still =
          !(t - gnss_last_t_ <= kGnssVetoAgeS) || gnss_last_speed_ < c_.zupt_max_speed_mps;
      const bool still = detector_->stationary() && x.v_n.norm() < c_.zupt_max_speed_mps &&
                         odo_still && gnss_still;
      // The interval starts a window back (the detector's evidence), but not
      // before the previous interval ended: intervals never overlap.
      if (still && !still_) still_from_ = std::max(t - c_.zupt_window_s, last_end_);
      if (!still && still_) {
        last_end_ = t_prev_;
        AddStationary(still_from_, t_prev_);
      }
      still_ = still;
      if (still && c_.zupt && t >= next_zupt_) {
        Count(filter_->UpdatePseudo(ZuptMeasurement(filter_->state(), c_.zupt_std_mps)),
              &stats_->zupt_updates, &stats_->zupt_rejected);
        next_zupt_ = t + c_.nhc_interval_s - 1e-9;
      }
      if (still && c_.zaru && t >= next_zaru_) {
        const double sd = c_.zaru_std_scale * detector_->rate_sigma() /
                          std::sqrt(static_cast<double>(detector_->window_samples()));
        Count(filter_->UpdatePseudo(ZaruMeasurement(filter_->state(), detector_->mean_rate(), sd)),
              &stats_->zaru_updates, &stats_->zaru_rejected);
        next_zaru_ = t + c_.zupt_window_s - 1e-9;
      }
    }
    if (c_.nhc && mounting_pending_ && t >= next_mounting_) {
      next_mounting_ = t + c_.nhc_interval_s - 1e-9;
      // Straight driving above the speed: one sample of the forward axis per
      // nhc_interval_s. The filter's own attitude error goes straight into
      // the estimate (the tilt absorbs accelerometer bias; the heading needs
      // manoeuvres to converge): docs/constraints.md.
      const Eigen::Vector3d w = filter_->body_rate();
      if (x.v_n.norm() > c_.auto_mounting_min_speed_mps && w.norm() < 0.02) {
        mounting_.Add(x.q_nb.conjugate() * x.v_n);
      }
      if (mounting_.samples() * c_.nhc_interval_s >= c_.auto_mounting_s) {
        filter_->SetVehicleFrameBase(mounting_.C_vb(), true);
        mounting_pending_ = false;
        stats_->mounting_t = t;
        stats_->mounting_pitch = mounting_.pitch();
        stats_->mounting_yaw = mounting_.yaw();
        stats_->mounting_pitch_std = mounting_.pitch_std();
        stats_->mounting_yaw_std = mounting_.yaw_std();
      }
    } else if (c_.nhc && !mounting_pending_) {
      // Aided by GNSS: the tight, frequent NHC; in outages the weak one.
      const bool aided = t - gnss_accepted_t_ <= kNhcAidedAgeS;
      const double interval =
          aided && c_.nhc_aided_interval_s > 0.0 ? c_.nhc_aided_interval_s : c_.nhc_interval_s;
      const double sd =
          aided && c_.nhc_aided_std_mps > 0.0 ? c_.nhc_aided_std_mps : c_.nhc_std_mps;
      if (t >= last_nhc_ + interval - 1e-9) {
        last_nhc_ = t;
        Count(filter_->UpdatePseudo(NhcMeasurement(filter_->state(), filter_->body_rate(),
                                                   c_.nhc_lever_arm_b_m, sd,
                                                   filter_->vehicle_frame())),
              &stats_->nhc_updates, &stats_->nhc_rejected);
      }
    }
    if (odometer_ != nullptr) ApplyOdometer(t);
    t_prev_ = t;
    return Status::Ok();
  }
  void Finish() {
    if (still_) AddStationary(still_from_, t_prev_);
    still_ = false;
    stats_->vehicle = filter_->vehicle_estimate();
    stats_->vehicle_std = filter_->vehicle_std();
  }
  // The latest GNSS fix (its speed vetoes the stationary detector; an
  // accepted one switches the NHC to its aided rate and noise).
  void NoteGnss(const GnssSample& g, bool accepted) {
    if (accepted) gnss_accepted_t_ = g.t;
    if (!g.has_velocity) return;
    gnss_last_t_ = g.t;
    gnss_last_speed_ = g.v_n.norm();
  }

 private:
  // Odometer speeds below this say the wheels stand still [m/s].
  static constexpr double kOdometerStillMps = 0.05;
  // A GNSS velocity at most this old vetoes rest above zupt_max_speed_mps [s].
  static constexpr double kGnssVetoAgeS = 1.5;
  // An accepted GNSS fix at most this old makes the NHC "aided" [s]: 1 Hz
  // GNSS with one epoch lost or gated.
  static constexpr double kNhcAidedAgeS = 2.5;

  // The logged intervals: the detector flickers at its threshold inside a
  // stop, so intervals less than kMergeGapS apart are one stop (the updates
  // are not affected: they follow the detector sample by sample).
  static constexpr double kMergeGapS = 0.25;
  void AddStationary(double t0, double t1) {
    std::vector<std::pair<double, double>>& v = stats_->stationary;
    if (!v.empty() && t0 - v.back().second <= kMergeGapS) {
      v.back().second = std::max(v.back().second, t1);
    } else {
      v.emplace_back(t0, t1);
    }
  }

  // Every odometer sample up to t, at t: its mean over (t_k - T, t_k] is
  // compared with the speed now shifted back by T / 2 + (t - t_k) through
  // the acceleration (OdometerMeasurement); T = 0 for the first sample and
  // after a gap longer than odo_max_interval_s.
  void ApplyOdometer(double t) {
    const std::vector<OdometerSample>& odo = *odometer_;
    if (!(next_odo_ < odo.size() && odo[next_odo_].t <= t + 1e-9)) return;
    const ImuIncrement<double>& inc = filter_->last_increment();
    const Eigen::Vector3d f_b =
        inc.dt > 0.0 ? Eigen::Vector3d(inc.dvel / inc.dt) : Eigen::Vector3d::Zero();
    while (next_odo_ < odo.size() && odo[next_odo_].t <= t + 1e-9) {
      const OdometerSample& s = odo[next_odo_];
      const double interval = next_odo_ > 0 ? s.t - odo[next_odo_ - 1].t : 0.0;
      const double mean_interval = interval <= c_.odo_max_interval_s ? interval : 0.0;
      const double shift = mean_interval + 2.0 * (t - s.t);  // OdometerMeasurement halves it
      const double sd = std::isnan(s.std_mps) ? c_.odo_std_mps : s.std_mps;
      if (t - s.t <= c_.odo_max_interval_s) {
        Count(filter_->UpdatePseudo(OdometerMeasurement(filter_->state(), filter_->body_rate(),
                                                        f_b, s.speed_mps, shift,
                                                        c_.odo_lever_arm_b_m, sd,
                                                        filter_->vehicle_frame())),
              &stats_->odo_updates, &stats_->odo_rejected);
      }
      odo_last_t_ = s.t;
      odo_last_speed_ = s.speed_mps;
      ++next_odo_;
    }
  }

  void Count(const UpdateReport& r, int64_t* accepted, int64_t* rejected) const {
    ++*(r.accepted ? accepted : rejected);
    VLOG(3) << "constraint at " << FormatGpst(filter_->state().t) << ": dim " << r.dim << " z "
            << r.z.transpose() << " sqrt(S) " << r.S.diagonal().cwiseSqrt().transpose()
            << (r.accepted ? "" : " gated out");
  }
  const ConstraintOptions& c_;
  const ImuNoiseModel& noise_;
  InsGnssFilter* filter_;
  ConstraintStats* stats_;
  const std::vector<OdometerSample>* odometer_;
  size_t next_odo_ = 0;
  double odo_last_t_ = -1e300, odo_last_speed_ = 0.0;
  double gnss_last_t_ = -1e300, gnss_last_speed_ = 0.0;
  std::optional<StationaryDetector> detector_;
  bool still_ = false;
  double still_from_ = 0.0, t_prev_ = 0.0, last_end_ = -1e300;
  double next_mounting_ = -1e300, next_zupt_ = -1e300, next_zaru_ = -1e300;
  double last_nhc_ = -1e300, gnss_accepted_t_ = -1e300;
  bool mounting_pending_;
  MountingEstimator mounting_;
};

}  // namespace

StatusOr<NavigationSummary> RunNavigation(
    const NavigationOptions& options, ImuSource* imu, const std::vector<GnssSample>& gnss,
    const Trajectory* reference, const std::function<Status(const TrajectoryPoint&)>& on_output) {
  NavigationSummary summary;
  BRIDGENAV_ASSIGN_OR_RETURN(summary.init, Initialize(options.init, imu, gnss, reference));
  VLOG(1) << "init: " << summary.init.description;
  ErrorStateMatrix P0 = options.P0;
  if (summary.init.method_used == InitMethod::kStatic && summary.init.static_duration_s > 0.0) {
    // The alignment measured the gyro bias (turn-on + the coloured bias at
    // the start) to the standard error of its mean rate: the larger of the
    // scatter's and the white-noise model's (N / sqrt(T)), plus the 1GMP's
    // stationary sigma for the coloured part. Keeps P0 if that is smaller.
    for (int i = 0; i < 3; ++i) {
      const AxisNoiseModel& a = options.filter.noise.gyro[i];
      const double model_se = a.white_noise_density / std::sqrt(summary.init.static_duration_s);
      const double se = std::max(summary.init.mean_rate_std[i], model_se);
      const double var = se * se + a.gm_sigma * a.gm_sigma;
      P0(kBg + i, kBg + i) = std::min(P0(kBg + i, kBg + i), var);
    }
  }
  // The static and moving alignments take the heading from the GNSS course,
  // the moving one the pitch from the velocity: the vehicle's angles, which
  // the residual mounting separates from the body's (VehicleStateOptions).
  InsGnssFilterOptions filter_options = options.filter;
  const InitMethod used = summary.init.method_used;
  filter_options.vehicle.initial_heading_from_course =
      used == InitMethod::kStatic || used == InitMethod::kMoving;
  filter_options.vehicle.initial_pitch_from_velocity = used == InitMethod::kMoving;
  InsGnssFilter filter(filter_options, summary.init.state, P0, imu);
  if (options.rts != nullptr) filter.SetRtsRecorder(options.rts);
  // Before on_start: the runner sets the filter's vehicle frame.
  ConstraintRunner constraints(options, &filter, &summary.constraints);
  if (options.on_start) BRIDGENAV_RETURN_IF_ERROR(options.on_start(filter));
  std::optional<FisAdapter> fis;
  if (options.use_fis) {
    BRIDGENAV_ASSIGN_OR_RETURN(FisAdapter created, FisAdapter::Create(options.fis));
    fis.emplace(std::move(created));
  }
  // R scales per measurement kind: 0 = position, 1 = position + velocity.
  FisAdapter::AxisVector mu[2];
  for (int k = 0; k < 2; ++k) mu[k].setOnes(3 * (k + 1));
  double eta = 1.0;
  bool reset_pending = false;  // the next output marks a divergence reset
  auto update = [&](const GnssSample& g) -> Status {
    const bool with_velocity = options.filter.use_velocity && g.has_velocity;
    const int kind = with_velocity ? 1 : 0;
    const UpdateReport report = filter.Update(g, mu[kind]);
    constraints.NoteGnss(g, report.accepted);
    reset_pending = reset_pending || report.reset;
    if (options.on_gnss_epoch) {
      GnssEpochRecord record;
      record.sample = &g;
      record.report = &report;
      record.mu = mu[kind];
      record.eta = eta;
      record.filter = &filter;
      BRIDGENAV_RETURN_IF_ERROR(options.on_gnss_epoch(record));
    }
    if (!fis) return Status::Ok();
    if (report.reset) {
      fis->Reset();
      for (int k = 0; k < 2; ++k) mu[k].setOnes(3 * (k + 1));
    } else if (report.accepted) {
      const FisAdapter::Scales scales = fis->Update(kind, report.z, report.S);
      mu[kind] = scales.mu;
    }
    eta = fis->eta();
    filter.SetProcessNoiseScale(options.filter.process_noise_scale * eta);
    return Status::Ok();
  };
  summary.t_start = filter.state().t;
  double last_output_t = -1e300;
  auto emit = [&](bool force) -> Status {
    const double t = filter.state().t;
    if (!force && !reset_pending && t < last_output_t + options.output_interval_s - 1e-9) {
      return Status::Ok();
    }
    TrajectoryPoint p;
    p.state = filter.state();
    p.source = reset_pending ? SolutionSource::kFilterReset : SolutionSource::kFilter;
    reset_pending = false;
    SetStdFromCovariance(filter.covariance(), &p);
    last_output_t = t;
    ++summary.outputs;
    BRIDGENAV_RETURN_IF_ERROR(on_output(p));
    return options.after_output ? options.after_output(&filter) : Status::Ok();
  };
  BRIDGENAV_RETURN_IF_ERROR(emit(true));
  size_t next = 0;
  bool more = true;
  while (more) {
    while (next < gnss.size() && (gnss[next].t <= filter.state().t + 1e-9 ||
                                  !IsValidFix(gnss[next]))) {
      ++next;
    }
    const double t_limit = next < gnss.size() ? gnss[next].t : 1e300;
    BRIDGENAV_ASSIGN_OR_RETURN(more, filter.StepUntil(t_limit));
    if (!more) break;
    BRIDGENAV_RETURN_IF_ERROR(constraints.Step());
    const bool at_fix = next < gnss.size() && std::abs(filter.state().t - t_limit) < 1e-9;
    if (at_fix) BRIDGENAV_RETURN_IF_ERROR(update(gnss[next]));
    BRIDGENAV_RETURN_IF_ERROR(emit(false));
  }
  if (last_output_t < filter.state().t) BRIDGENAV_RETURN_IF_ERROR(emit(true));
  constraints.Finish();
  summary.filter = filter.stats();
  summary.imu = filter.imu_stats();
  summary.final_eta = eta;
  if (fis) summary.fis_rejected = fis->rejected_updates();
  summary.t_end = filter.state().t;
  return summary;
}

}  // namespace bridgenav::filters
