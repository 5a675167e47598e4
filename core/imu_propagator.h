// The one IMU propagator: a stateful stepper over a pull-style IMU source
// (core/imu_source.h) shared by free-inertial navigation, the filters and the
// smoother's re-propagation. It
//   - holds the navigation state (core/nav_state.h) and the previous
//     bias-corrected increment for the coning/sculling terms;
//   - applies the bias correction and the 1GMP bias mean decay (NavStep in
//     core/mechanization.h);
//   - checks time consistency on every sample: |t_k - t_{k-1} - dt_k| within
//     ImuIntervalTolerance(dt_k); a larger positive mismatch is a gap, bridged
//     explicitly over (t_{k-1}, t_k - dt_k] by holding the last measured rate
//     (angular rate and specific force of the previous sample, or of the
//     first sample at the very start) and counted; a negative one is an
//     error. The state's time is always the sample's time stamp (never a sum
//     of dt), so IMU and GNSS time cannot drift apart;
//   - splits an IMU interval at a requested time (PropagateTo, e.g. a GNSS
//     epoch) assuming a constant rate over the interval, as KF-GINS
//     interpolates its IMU; the rest of the interval is used by the next
//     step.
// A sample that straddles the initial time is used for its part after it.
#ifndef BRIDGENAV_CORE_IMU_PROPAGATOR_H_
#define BRIDGENAV_CORE_IMU_PROPAGATOR_H_

#include <cstdint>

#include "core/imu_source.h"
#include "core/mechanization.h"
#include "core/nav_state.h"
#include "core/status.h"

namespace bridgenav {

struct ImuPropagatorOptions {
  BiasDecay bias_decay;  // 1GMP beta per axis; zero keeps the biases constant
};

struct ImuPropagatorStats {
  int64_t samples = 0;       // IMU samples taken from the source
  int64_t steps = 0;         // mechanization steps (splits and bridges add steps)
  int64_t splits = 0;        // intervals split by PropagateTo
  int64_t gaps_bridged = 0;  // gaps bridged by holding the last rate
  double bridged_s = 0.0;    // total bridged time [s]
  double max_mismatch_s = 0.0;  // largest |t_k - t_{k-1} - dt_k| below the tolerance
};

class ImuPropagator {
 public:
  // `source` is not owned and must outlive the propagator.
  ImuPropagator(const NavState<double>& initial, ImuSource* source,
                const ImuPropagatorOptions& options = ImuPropagatorOptions());

  const NavState<double>& state() const { return state_; }
  // Replaces the state at the same time (closed-loop feedback, resets).
  void SetState(const NavState<double>& state);
  // Sets the previous bias-corrected increment (the coning/sculling history
  // of the first step), as if the propagator had run up to its start: the
  // smoother starts one propagator per segment and continues the drive's
  // history exactly.
  void SetHistory(const ImuIncrement<double>& prev_corrected) { prev_corrected_ = prev_corrected; }

  // One mechanization step: the rest of the current IMU interval, or a gap
  // bridge. Returns false at the end of the data.
  StatusOr<bool> Step();
  // Propagates to exactly time t >= state().t, splitting the interval that
  // contains t. Returns false when the data end before t (the state is then
  // at the last sample).
  StatusOr<bool> PropagateTo(double t);
  // One step that does not pass t: the rest of the current interval, a gap
  // bridge, or the part of the interval up to t (split). True without a step
  // when the state is already at t; false when the data end.
  StatusOr<bool> StepUntil(double t);

  // The bias-corrected increment of the last step (filters linearize on it).
  const ImuIncrement<double>& last_increment() const { return prev_corrected_; }
  const ImuPropagatorStats& stats() const { return stats_; }

 private:
  // Makes pending_ hold the next segment (covering (state_.t, pending_end_]).
  StatusOr<bool> Fetch();
  void Advance(const ImuIncrement<double>& raw, double t_end);
  void SetRate(const ImuSample& s);
  // Makes `fraction` of sample s (its end part) the pending segment; true.
  bool Begin(const ImuSample& s, double fraction);

  NavState<double> state_;
  ImuSource* source_;
  ImuPropagatorOptions options_;
  ImuIncrement<double> prev_corrected_;  // dt = 0 before the first step
  bool has_pending_ = false;
  ImuIncrement<double> pending_;
  double pending_end_ = 0.0;
  bool has_queued_ = false;  // a sample waiting behind a gap bridge
  ImuSample queued_;
  bool started_ = false;
  double last_sample_t_ = 0.0;
  Eigen::Vector3d rate_w_ = Eigen::Vector3d::Zero();  // last raw rates
  Eigen::Vector3d rate_f_ = Eigen::Vector3d::Zero();
  ImuPropagatorStats stats_;
};

}  // namespace bridgenav

#endif  // BRIDGENAV_CORE_IMU_PROPAGATOR_H_
