// Trajectory utilities shared by the filters, the smoother, the simulator and
// the evaluation: time interpolation, free-inertial propagation.
#ifndef BRIDGENAV_CORE_TRAJECTORY_TOOLS_H_
#define BRIDGENAV_CORE_TRAJECTORY_TOOLS_H_

#include <functional>
#include <optional>
#include <vector>

#include "core/imu_propagator.h"
#include "core/imu_source.h"
#include "core/nav_state.h"
#include "core/status.h"
#include "core/types.h"

namespace bridgenav {

// The state at time t between a (at a.t) and b (at b.t > a.t), w = (t - a.t)
// / (b.t - a.t): position along the straight line in a's local ENU tangent
// plane (GeographicLib), velocity and biases linearly, attitude by slerp. w = 0 and w = 1 return a and b exactly (with time t).
NavState<double> InterpolateNavState(const NavState<double>& a, const NavState<double>& b,
                                     double t);

// State at time t by interpolation between the two bracketing epochs
// (InterpolateNavState). Fails outside the time span of the trajectory (with
// a tolerance of `tolerance_s`).
StatusOr<NavState<double>> InterpolateTrajectory(const Trajectory& trajectory, double t,
                                                 double tolerance_s = 1e-6);

// Samples a trajectory that arrives state by state (a filter's or the
// propagator's output) at given times, by InterpolateNavState between the
// two states that bracket each time, without holding the trajectory.
class StreamSampler {
 public:
  explicit StreamSampler(std::vector<double> times);
  void Add(const NavState<double>& state);
  // The state at times()[i], when the stream covered it.
  const std::vector<std::optional<NavState<double>>>& samples() const { return samples_; }
  const std::vector<double>& times() const { return times_; }
  // The last state added (the end of the stream so far).
  const std::optional<NavState<double>>& last() const { return last_; }

 private:
  std::vector<double> times_;  // sorted
  std::vector<size_t> order_;  // times_ index -> caller's index
  std::vector<std::optional<NavState<double>>> samples_;
  size_t next_ = 0;
  std::optional<NavState<double>> last_;
};

// Free-inertial navigation, streaming: propagates `initial` through every IMU
// sample of `imu` after initial.t and calls on_state after each step (one per
// sample, plus one at each bridged gap); an error from on_state stops it.
// Returns the propagator's statistics.
StatusOr<ImuPropagatorStats> PropagateFreeInertial(
    const NavState<double>& initial, ImuSource* imu,
    const std::function<Status(const NavState<double>&)>& on_state);

// Free-inertial navigation through an ImuPropagator: propagates `initial`
// (at initial.t) through all IMU samples after initial.t, returning one point
// per propagation step (one per IMU sample, plus one at each bridged gap),
// source kFreeInertial. The propagator's statistics go to *stats (may be
// nullptr).
StatusOr<Trajectory> RunFreeInertial(const NavState<double>& initial, ImuSource* imu,
                                     ImuPropagatorStats* stats = nullptr);
StatusOr<Trajectory> RunFreeInertial(const NavState<double>& initial,
                                     const std::vector<ImuSample>& imu,
                                     ImuPropagatorStats* stats = nullptr);

}  // namespace bridgenav

#endif  // BRIDGENAV_CORE_TRAJECTORY_TOOLS_H_
