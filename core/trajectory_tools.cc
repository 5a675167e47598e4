#include "core/trajectory_tools.h"

#include <algorithm>
#include <cmath>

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

StreamSampler::StreamSampler(std::vector<double> times)
    : order_(times.size()), samples_(times.size()) {
  for (size_t i = 0; i < order_.size(); ++i) order_[i] = i;
  std::sort(order_.begin(), order_.end(), [&](size_t a, size_t b) { return times[a] < times[b]; });
  times_.reserve(times.size());
  for (size_t i : order_) times_.push_back(times[i]);
}

void StreamSampler::Add(const NavState<double>& state) {
  // Times before the first state are never covered; times within 1 ns of a
  // state take it.
  constexpr double kSame = 1e-9;
  while (next_ < times_.size() && times_[next_] <= state.t + kSame) {
    const double t = times_[next_];
    if (std::abs(t - state.t) <= kSame) {
      samples_[order_[next_]] = state;
    } else if (last_ && t >= last_->t) {
      samples_[order_[next_]] = InterpolateNavState(*last_, state, t);
    }
    ++next_;
  }
  last_ = state;
}

StatusOr<ImuPropagatorStats> PropagateFreeInertial(
    const NavState<double>& initial, ImuSource* imu,
    const std::function<Status(const NavState<double>&)>& on_state) {
  ImuPropagator propagator(initial, imu);
  while (true) {
    BRIDGENAV_ASSIGN_OR_RETURN(const bool more, propagator.Step());
    if (!more) break;
    BRIDGENAV_RETURN_IF_ERROR(on_state(propagator.state()));
  }
  return propagator.stats();
}

StatusOr<Trajectory> RunFreeInertial(const NavState<double>& initial, ImuSource* imu,
                                     ImuPropagatorStats* stats) {
  Trajectory out;
  BRIDGENAV_ASSIGN_OR_RETURN(
      const ImuPropagatorStats s,
      PropagateFreeInertial(initial, imu, [&out](const NavState<double>& x) {
        TrajectoryPoint p;
        p.state = x;
        p.source = SolutionSource::kFreeInertial;
        out.push_back(p);
        return Status::Ok();
      }));
  if (stats != nullptr) *stats = s;
  return out;
}

StatusOr<Trajectory> RunFreeInertial(const NavState<double>& initial,
                                     const std::vector<ImuSample>& imu,
                                     ImuPropagatorStats* stats) {
  VectorImuSource source(imu);
  return RunFreeInertial(initial, &source, stats);
}

}  // namespace bridgenav
