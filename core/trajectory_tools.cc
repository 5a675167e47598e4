#include "core/trajectory_tools.h"

#include <algorithm>

#include "core/geodesy.h"
#include "core/time.h"

namespace bridgenav {

NavState<double> InterpolateNavState(const NavState<double>& a, const NavState<double>& b,
                                     double t) {
  const double w = (t - a.t) / (b.t - a.t);
  NavState<double> s;
  if (w <= 0.0) {
    s = a;
  } else if (w >= 1.0) {
    s = b;
  } else {
    s.lla = OffsetLla(a.lla, w * EnuDifference(a.lla, b.lla));
    s.v_n = (1.0 - w) * a.v_n + w * b.v_n;
    s.q_nb = a.q_nb.slerp(w, b.q_nb);
    s.bg = (1.0 - w) * a.bg + w * b.bg;
    s.ba = (1.0 - w) * a.ba + w * b.ba;
  }
  s.t = t;
  return s;
}

StatusOr<NavState<double>> InterpolateTrajectory(const Trajectory& traj, double t,
                                                 double tolerance_s) {
  if (traj.empty()) return Status::Error("empty trajectory");
  if (t < traj.front().state.t - tolerance_s || t > traj.back().state.t + tolerance_s) {
    return Status::Error("time " + FormatGpst(t) + " is outside the trajectory span " +
                         FormatGpst(traj.front().state.t) + " .. " +
                         FormatGpst(traj.back().state.t));
  }
  auto it = std::lower_bound(
      traj.begin(), traj.end(), t,
      [](const TrajectoryPoint& p, double tt) { return p.state.t < tt; });
  if (it == traj.end()) return traj.back().state;
  if (it == traj.begin() || it->state.t == t) {
    NavState<double> s = it->state;
    s.t = t;
    return s;
  }
  return InterpolateNavState(std::prev(it)->state, it->state, t);
}

StatusOr<Trajectory> RunFreeInertial(const NavState<double>& initial, ImuSource* imu,
                                     ImuPropagatorStats* stats) {
  ImuPropagator propagator(initial, imu);
  Trajectory out;
  while (true) {
    BRIDGENAV_ASSIGN_OR_RETURN(const bool more, propagator.Step());
    if (!more) break;
    TrajectoryPoint p;
    p.state = propagator.state();
    p.source = "free-inertial";
    out.push_back(p);
  }
  if (stats != nullptr) *stats = propagator.stats();
  return out;
}

StatusOr<Trajectory> RunFreeInertial(const NavState<double>& initial,
                                     const std::vector<ImuSample>& imu,
                                     ImuPropagatorStats* stats) {
  VectorImuSource source(imu);
  return RunFreeInertial(initial, &source, stats);
}

}  // namespace bridgenav
