#include "estimation/smoothed_navigation.h"

#include <algorithm>
#include <deque>
#include <utility>

#include <glog/logging.h>

#include "core/time.h"
#include "filters/rts_smoother.h"

namespace bridgenav::estimation {
namespace {

// A callback that runs the caller's `first` (if any), then `then`: the
// backends add their bookkeeping to the navigation callbacks the caller set.
template <typename Arg, typename Then>
std::function<Status(Arg)> After(std::function<Status(Arg)> first, Then then) {
  if (!first) return then;
  return [first = std::move(first), then = std::move(then)](Arg a) -> Status {
    BRIDGENAV_RETURN_IF_ERROR(first(a));
    return then(a);
  };
}

// Records every IMU sample the filter reads (the window's data).
class RecordingImuSource final : public ImuSource {
 public:
  explicit RecordingImuSource(ImuSource* inner) : inner_(inner) {}
  StatusOr<bool> Next(ImuSample* s) override {
    BRIDGENAV_ASSIGN_OR_RETURN(const bool more, inner_->Next(s));
    if (more) samples_.push_back(*s);
    return more;
  }
  // Drops samples ending before t, keeping the one that straddles it.
  void TrimBefore(double t) {
    while (samples_.size() > 1 && samples_[1].t <= t) samples_.pop_front();
  }
  const std::deque<ImuSample>& samples() const { return samples_; }

 private:
  ImuSource* inner_;
  std::deque<ImuSample> samples_;
};

}  // namespace

namespace {

// The filter's state, turn-on biases, augmented covariance, last increment
// and vehicle frame: what both kinds of epoch carry.
FilterEpoch EpochFromFilter(const filters::InsGnssFilter& f) {
  FilterEpoch e;
  e.state = f.state();
  e.turn_on_bg = f.turn_on_gyro_bias();
  e.turn_on_ba = f.turn_on_accel_bias();
  // The smoother models one 1GMP per axis: the second components, if the
  // filter carries them, are folded into it (their sum is the 1GMP part).
  e.P = f.has_second_gm_states() ? filters::FoldSecondGm(f.augmented_covariance())
                                 : f.augmented_covariance();
  e.gnss_error = f.gnss_error_estimate();
  e.history = f.last_increment();
  e.frame = f.vehicle_frame();
  e.frame_known = f.vehicle_frame_known();
  return e;
}

}  // namespace

FilterEpoch MakeFilterEpoch(const filters::GnssEpochRecord& r, const SmootherOptions& o) {
  FilterEpoch e = EpochFromFilter(*r.filter);
  e.fix = *r.sample;
  e.state.t = r.sample->t;
  e.innovation_chi2 = InnovationChi2(r.report->z, *r.sample, o);
  e.fis_r_scale = r.mu;
  e.fis_q_scale = r.eta;
  return e;
}

FilterEpoch MakeStartEpoch(const filters::InsGnssFilter& f) {
  FilterEpoch e = EpochFromFilter(f);
  e.fix.t = e.state.t;
  e.fix.lla = e.state.lla;
  e.used = false;  // not a fix: the first node's prior only
  return e;
}

namespace {

// Solves the window [epochs from first_epoch_t, t_end] and replaces the
// points of `points` in (replace_from, t_end] by the smoothed ones (or marks
// them filter-fallback).
template <typename Points>
StatusOr<WindowResult> SolveAndReplace(const SmoothedNavigationOptions& o, int index,
                                       const std::deque<ImuSample>& imu,
                                       const std::deque<FilterEpoch>& epochs,
                                       double first_epoch_t, double replace_from, double t_end,
                                       Points* points, SmoothedNavigationSummary* summary) {
  WindowInput in;
  in.index = index;
  for (const FilterEpoch& e : epochs) {
    if (e.fix.t + 1e-9 >= first_epoch_t && e.fix.t <= t_end + 1e-9) in.epochs.push_back(e);
  }
  std::vector<ImuSample> samples;
  for (const ImuSample& s : imu) {
    if (s.t > first_epoch_t - 1.0 && s.t - s.dt < t_end + 1e-9) samples.push_back(s);
  }
  for (const TrajectoryPoint& p : *points) {
    if (p.state.t + 1e-9 >= first_epoch_t && p.state.t <= t_end + 1e-9) {
      in.filter_speed.emplace_back(p.state.t, p.state.v_n.norm());
    }
  }
  StatusOr<WindowResult> res_or = Status::Error("no window");
  if (in.epochs.empty() || samples.empty()) {
    WindowResult r;
    r.ok = false;
    r.reason = "no filter epoch or IMU data at the window start";
    r.t0 = first_epoch_t;
    r.t_end = t_end;
    res_or = r;
  } else {
    in.imu_begin = samples.data();
    in.imu_end = samples.data() + samples.size();
    in.t_end = std::min(t_end, samples.back().t);
    if (o.smoother.edit_input) o.smoother.edit_input(&in);
    res_or = SmoothWindow(o.smoother, in);
  }
  if (!res_or.ok()) {
    // Inconsistent input to the window is a failed window, not a failed run.
    WindowResult r;
    r.ok = false;
    r.reason = res_or.status().message();
    r.t0 = first_epoch_t;
    r.t_end = t_end;
    res_or = r;
  }
  WindowResult& res = *res_or;
  ++summary->windows;
  summary->solve_time_s += res.total_time_s;
  if (res.ok) {
    ++summary->smoothed;
  } else {
    ++summary->fallbacks;
    LOG(WARNING) << "smoother window " << index << " (" << FormatGpst(res.t0) << " - "
                 << FormatGpst(res.t_end) << "): keeping the filter's segment: " << res.reason;
  }
  const Trajectory& smoothed = res.trajectory;
  size_t k = 0;
  for (TrajectoryPoint& p : *points) {
    const double t = p.state.t;
    if (t <= replace_from + 1e-9 || t > t_end + 1e-9) continue;
    bool replaced = false;
    if (res.ok) {
      while (k < smoothed.size() && smoothed[k].state.t < t - 1e-6) ++k;
      if (k < smoothed.size() && std::abs(smoothed[k].state.t - t) <= 1e-6) {
        p = smoothed[k];
        p.state.t = t;
        replaced = true;
        ++summary->smoothed_points;
      }
    }
    if (!replaced) {
      p.source = SolutionSource::kFilterFallback;
      ++summary->fallback_points;
    }
  }
  if (o.on_window) BRIDGENAV_RETURN_IF_ERROR(o.on_window(res));
  return res;
}

StatusOr<SmoothedNavigationSummary> RunOutageSmoother(
    const SmoothedNavigationOptions& o, ImuSource* imu, const std::vector<GnssSample>& gnss,
    const Trajectory* reference, const std::function<Status(const TrajectoryPoint&)>& on_output) {
  SmoothedNavigationSummary summary;
  RecordingImuSource recorder(imu);
  std::deque<FilterEpoch> epochs;
  std::deque<TrajectoryPoint> queue;
  double t_last_fix = -1e300;
  bool window_active = false;
  double win_t_a = 0.0, win_t_end = 0.0;
  int index = 0;

  auto keep_from = [&]() { return (window_active ? win_t_a : t_last_fix) - o.t_pre_s - 2.0; };
  auto release = [&](double up_to) -> Status {
    while (!queue.empty() && queue.front().state.t <= up_to + 1e-9) {
      BRIDGENAV_RETURN_IF_ERROR(on_output(queue.front()));
      queue.pop_front();
    }
    return Status::Ok();
  };
  // The window end state the filter continues from (reinit_filter).
  bool reinit_pending = false;
  NavState<double> reinit_state;
  Eigen::Vector3d reinit_gnss_error = Eigen::Vector3d::Zero();
  auto solve = [&](double t_end) -> Status {
    // The first node: the earliest epoch at or after t_a - t_pre.
    double first_t = win_t_a;
    for (const FilterEpoch& e : epochs) {
      if (e.fix.t >= win_t_a - o.t_pre_s - 1e-9) {
        first_t = e.fix.t;
        break;
      }
    }
    BRIDGENAV_ASSIGN_OR_RETURN(const WindowResult res,
                               SolveAndReplace(o, index++, recorder.samples(), epochs, first_t,
                                               win_t_a, t_end, &queue, &summary));
    if (o.reinit_filter && res.ok && !res.trajectory.empty()) {
      reinit_pending = true;
      reinit_state = res.trajectory.back().state;
      reinit_gnss_error = res.end_gnss_error_m;
    }
    window_active = false;
    return Status::Ok();
  };

  filters::NavigationOptions nav = o.nav;
  nav.on_start = After(nav.on_start, [&](const filters::InsGnssFilter& f) -> Status {
    // The initial state anchors a window over an outage that starts before
    // the first GNSS update (drive_0708 outage 1).
    epochs.push_back(MakeStartEpoch(f));
    t_last_fix = f.state().t;
    return Status::Ok();
  });
  nav.on_gnss_epoch = After(nav.on_gnss_epoch, [&](const filters::GnssEpochRecord& r) -> Status {
    const double t = r.sample->t;
    if (t - t_last_fix > o.min_outage_s && t_last_fix > -1e299) {
      if (!window_active) {
        window_active = true;
        win_t_a = t_last_fix;
      }
      win_t_end = t + o.t_post_s;
    }
    epochs.push_back(MakeFilterEpoch(r, o.smoother));
    t_last_fix = t;
    while (!epochs.empty() && epochs.front().fix.t < keep_from()) epochs.pop_front();
    recorder.TrimBefore(keep_from());
    return Status::Ok();
  });
  auto on_point = [&](const TrajectoryPoint& p) -> Status {
    queue.push_back(p);
    if (window_active && p.state.t >= win_t_end - 1e-9) {
      // With the re-initialisation the window ends at the filter's time.
      BRIDGENAV_RETURN_IF_ERROR(solve(o.reinit_filter ? p.state.t : win_t_end));
    }
    return release(window_active ? win_t_a : t_last_fix);
  };
  if (o.reinit_filter) {
    nav.after_output = After(nav.after_output, [&](filters::InsGnssFilter* f) -> Status {
      if (!reinit_pending) return Status::Ok();
      reinit_pending = false;
      // The window ends at the filter's time unless the IMU data ended
      // first (the last window of a drive): nothing to continue then.
      if (std::abs(reinit_state.t - f->state().t) > 1e-6) return Status::Ok();
      f->ReplaceEstimate(reinit_state, &reinit_gnss_error);
      ++summary.reinits;
      VLOG(1) << "filter re-initialised from smoother window " << index - 1 << " at "
              << FormatGpst(reinit_state.t);
      return Status::Ok();
    });
  }
  BRIDGENAV_ASSIGN_OR_RETURN(summary.nav,
                             filters::RunNavigation(nav, &recorder, gnss, reference, on_point));
  if (window_active && !queue.empty()) {
    BRIDGENAV_RETURN_IF_ERROR(solve(queue.back().state.t));
  }
  BRIDGENAV_RETURN_IF_ERROR(release(1e300));
  return summary;
}

StatusOr<SmoothedNavigationSummary> RunFullSmoother(
    const SmoothedNavigationOptions& o, ImuSource* imu, const std::vector<GnssSample>& gnss,
    const Trajectory* reference, const std::function<Status(const TrajectoryPoint&)>& on_output) {
  SmoothedNavigationSummary summary;
  RecordingImuSource recorder(imu);
  std::deque<FilterEpoch> epochs;
  std::vector<TrajectoryPoint> points;
  filters::NavigationOptions nav = o.nav;
  nav.on_start = After(nav.on_start, [&](const filters::InsGnssFilter& f) -> Status {
    epochs.push_back(MakeStartEpoch(f));  // the drive from the initial state on
    return Status::Ok();
  });
  nav.on_gnss_epoch = After(nav.on_gnss_epoch, [&](const filters::GnssEpochRecord& r) -> Status {
    epochs.push_back(MakeFilterEpoch(r, o.smoother));
    return Status::Ok();
  });
  BRIDGENAV_ASSIGN_OR_RETURN(
      summary.nav, filters::RunNavigation(nav, &recorder, gnss, reference,
                                          [&](const TrajectoryPoint& p) -> Status {
                                            points.push_back(p);
                                            return Status::Ok();
                                          }));
  if (!epochs.empty() && !points.empty()) {
    const double t0 = epochs.front().fix.t;
    BRIDGENAV_ASSIGN_OR_RETURN(const WindowResult res,
                               SolveAndReplace(o, 0, recorder.samples(), epochs, t0, t0,
                                               points.back().state.t, &points, &summary));
    (void)res;
  }
  for (const TrajectoryPoint& p : points) BRIDGENAV_RETURN_IF_ERROR(on_output(p));
  return summary;
}

}  // namespace

SmoothedNavigationOptions SmoothedOptionsFromConfig(const RunConfig& c,
                                                    const filters::NavigationOptions& nav) {
  SmoothedNavigationOptions o;
  o.nav = nav;
  o.backend = c.smoother.backend;
  o.t_pre_s = c.smoother.t_pre_s;
  o.t_post_s = c.smoother.t_post_s;
  o.min_outage_s = c.smoother.min_outage_s;
  o.reinit_filter = c.smoother.reinit_filter;
  SmootherOptions& s = o.smoother;
  // One 1GMP per axis: a second one (the filter's second_gm_states) folded in.
  s.noise = CombineSecondGm(nav.filter.noise);
  switch (nav.filter.bias_model) {
    case filters::BiasModel::kGaussMarkov: s.bias_model = SmootherBiasModel::kGaussMarkov; break;
    case filters::BiasModel::kRandomWalk: s.bias_model = SmootherBiasModel::kRandomWalk; break;
    case filters::BiasModel::kNone: s.bias_model = SmootherBiasModel::kConstant; break;
  }
  s.process_noise_scale = nav.filter.process_noise_scale;
  s.lever_arm_b_m = nav.filter.lever_arm_b_m;
  s.gnss_std = nav.filter.gnss_std;
  s.use_velocity = nav.filter.use_velocity;
  // The window's GNSS error states (docs/smoother.md): on unless
  // gnss.error_states is false, or as smoother.gnss_error_states says (true
  // after the paper's white filter, data/config/paper_filter.yaml). Without
  // the filter's states node 0's g has the 1GMP's stationary prior.
  s.gnss_error = nav.filter.gnss_error;
  s.gnss_error.enabled = c.smoother.gnss_error_states == GnssErrorStatesMode::kAuto
                             ? c.gnss.error_states != GnssErrorStatesMode::kOff
                             : c.smoother.gnss_error_states == GnssErrorStatesMode::kOn;
  s.white_filter_prior_shift = c.smoother.white_filter_prior_shift;
  s.node_spacing_s = c.smoother.node_spacing_s;
  s.covariance_interval_s = nav.filter.covariance_interval_s;
  s.robust_loss = c.smoother.robust_loss;
  s.loss_scale = c.smoother.loss_scale;
  s.fis_r_scales = c.smoother.fis_r_scales;
  s.fis_q_scales = c.smoother.fis_q_scales;
  s.linear_solver = c.smoother.linear_solver;
  s.max_iterations = c.smoother.max_iterations;
  s.max_solver_time_s = c.smoother.max_solver_time_s;
  s.num_threads = c.smoother.num_threads;
  s.max_relinearizations = c.smoother.max_relinearizations;
  s.relinearize_scale = c.smoother.relinearize_scale;
  // The NHC factor holds in the filter's vehicle frame at the window start
  // (FilterEpoch::frame); windows that start before an automatic mounting
  // estimate exists have none. Its sigma is the smoothers' own (a batch
  // problem re-linearizes: the tight value does not diverge as the filter's
  // outage NHC does; docs/constraints.md).
  if (nav.constraints.nhc) {
    s.nhc_std_mps = c.constraints.nhc_smoother_std_mps > 0.0 ? c.constraints.nhc_smoother_std_mps
                                                               : nav.constraints.nhc_std_mps;
    s.nhc_lever_arm_b_m = nav.constraints.nhc_lever_arm_b_m;
  }
  if (nav.constraints.odo) {
    s.odometer = nav.odometer;
    s.odo_std_mps = nav.constraints.odo_std_mps;
    s.odo_lever_arm_b_m = nav.constraints.odo_lever_arm_b_m;
  }
  // ZUPT and ZARU share the stationary detector and its speed gate.
  if (nav.constraints.zupt || nav.constraints.zaru) {
    s.zupt_window_s = nav.constraints.zupt_window_s;
    s.zupt_threshold_scale = nav.constraints.zupt_threshold_scale;
    s.zupt_max_speed_mps = nav.constraints.zupt_max_speed_mps;
  }
  if (nav.constraints.zupt) s.zupt_std_mps = nav.constraints.zupt_std_mps;
  if (nav.constraints.zaru) s.zaru_std_scale = nav.constraints.zaru_std_scale;
  s.estimate_stochastic = c.smoother.estimate_stochastic;
  s.log_beta_prior_sd = c.smoother.log_beta_prior_sd;
  s.log_sigma_prior_sd = c.smoother.log_sigma_prior_sd;
  s.joint_stochastic_prior = c.smoother.joint_stochastic_prior;
  s.ar_weight = c.smoother.ar_weight;
  s.compute_covariance = c.smoother.compute_covariance;
  return o;
}

StatusOr<SmoothedNavigationSummary> RunSmoothedNavigation(
    const SmoothedNavigationOptions& options, ImuSource* imu, const std::vector<GnssSample>& gnss,
    const Trajectory* reference, const std::function<Status(const TrajectoryPoint&)>& on_output) {
  switch (options.backend) {
    case Backend::kFilter: {
      SmoothedNavigationSummary summary;
      BRIDGENAV_ASSIGN_OR_RETURN(summary.nav, filters::RunNavigation(options.nav, imu, gnss,
                                                                     reference, on_output));
      return summary;
    }
    case Backend::kOutageSmoother:
      BRIDGENAV_RETURN_IF_ERROR(options.smoother.Validate());
      return RunOutageSmoother(options, imu, gnss, reference, on_output);
    case Backend::kFullSmoother:
      BRIDGENAV_RETURN_IF_ERROR(options.smoother.Validate());
      return RunFullSmoother(options, imu, gnss, reference, on_output);
    case Backend::kRts: {
      BRIDGENAV_ASSIGN_OR_RETURN(
          const filters::RtsNavigationSummary rts,
          filters::RunRtsNavigation(options.nav, imu, gnss, reference, on_output));
      SmoothedNavigationSummary summary;
      summary.nav = rts.nav;
      summary.rts_nodes = rts.nodes;
      summary.rts_restarts = rts.restarts;
      summary.smoothed_points = rts.smoothed_points;
      return summary;
    }
  }
  return Status::Error("unknown backend");
}

}  // namespace bridgenav::estimation
