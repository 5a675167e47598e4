// Trajectory utilities shared by the filters, the smoother, the simulator and
// the evaluation: time interpolation, free-inertial propagation.
#ifndef BRIDGENAV_CORE_TRAJECTORY_TOOLS_H_
#define BRIDGENAV_CORE_TRAJECTORY_TOOLS_H_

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
