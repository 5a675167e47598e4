#include "core/imu_propagator.h"

#include <algorithm>
#include <cmath>

#include "core/time.h"

namespace bridgenav {
namespace {

// Time stamps closer than this are the same instant (GPS seconds carry
// ~0.24 us of round-off; this is far below it and any IMU interval).
constexpr double kSameTime_s = 1e-9;

ImuIncrement<double> Scaled(const ImuIncrement<double>& inc, double f) {
  ImuIncrement<double> s;
  s.dt = inc.dt * f;
  s.dtheta = inc.dtheta * f;
  s.dvel = inc.dvel * f;
  return s;
}

ImuIncrement<double> FromSample(const ImuSample& s) {
  ImuIncrement<double> inc;
  inc.dt = s.dt;
  inc.dtheta = s.dtheta;
  inc.dvel = s.dvel;
  return inc;
}

}  // namespace

ImuPropagator::ImuPropagator(const NavState<double>& initial, ImuSource* source,
                             const ImuPropagatorOptions& options)
    : state_(initial), source_(source), options_(options) {
  CHECK(source != nullptr);
  prev_corrected_.dt = 0.0;
}

void ImuPropagator::SetState(const NavState<double>& state) {
  CHECK_EQ(state.t, state_.t) << "SetState keeps the time of the propagator";
  state_ = state;
}

void ImuPropagator::SetRate(const ImuSample& s) {
  rate_w_ = s.dtheta / s.dt;
  rate_f_ = s.dvel / s.dt;
}

bool ImuPropagator::Begin(const ImuSample& s, double fraction) {
  pending_ = Scaled(FromSample(s), fraction);
  pending_end_ = s.t;
  last_sample_t_ = s.t;
  SetRate(s);
  has_pending_ = true;
  return true;
}

StatusOr<bool> ImuPropagator::Fetch() {
  if (has_pending_) return true;
  if (has_queued_) {
    has_queued_ = false;
    return Begin(queued_, 1.0);
  }
  ImuSample s;
  while (true) {
    BRIDGENAV_ASSIGN_OR_RETURN(const bool more, source_->Next(&s));
    if (!more) return false;
    if (!(s.dt > 0.0)) {
      return Status::Error("IMU sample at " + FormatGpst(s.t) + ": interval dt " +
                           std::to_string(s.dt) + " s is not positive");
    }
    if (started_ && s.t <= last_sample_t_) {
      return Status::Error("IMU sample at " + FormatGpst(s.t) +
                           " does not follow the previous one in time");
    }
    if (!started_ && s.t <= state_.t + kSameTime_s) continue;  // before the start
    break;
  }
  ++stats_.samples;
  const double t_start = s.t - s.dt;
  const double tol = ImuIntervalTolerance(s.dt);
  const double t_prev = started_ ? last_sample_t_ : state_.t;
  const double mismatch = t_start - t_prev;
  if (!started_ && mismatch < 0.0) {
    // The first sample straddles the initial time: use its part after it.
    started_ = true;
    return Begin(s, (s.t - state_.t) / s.dt);
  }
  if (!started_) SetRate(s);  // a gap at the start holds the first rate
  started_ = true;
  if (mismatch < -tol) {
    return Status::Error("IMU sample at " + FormatGpst(s.t) + ": interval " +
                         std::to_string(s.dt) + " s overlaps the previous sample by " +
                         std::to_string(-mismatch) + " s (tolerance " + std::to_string(tol) +
                         " s)");
  }
  if (mismatch > tol) {
    // A gap: bridge (t_prev, t_start] at the last rate, then the sample.
    ++stats_.gaps_bridged;
    stats_.bridged_s += mismatch;
    pending_.dt = mismatch;
    pending_.dtheta = rate_w_ * mismatch;
    pending_.dvel = rate_f_ * mismatch;
    pending_end_ = t_start;
    queued_ = s;
    has_queued_ = true;
    has_pending_ = true;
    return true;
  }
  stats_.max_mismatch_s = std::max(stats_.max_mismatch_s, std::abs(mismatch));
  return Begin(s, 1.0);
}

void ImuPropagator::Advance(const ImuIncrement<double>& raw, double t_end) {
  NavState<double> next;
  ImuIncrement<double> corrected;
  NavStep(state_, prev_corrected_, raw, options_.bias_decay, &next, &corrected);
  next.t = t_end;  // the time stamp, not a sum of intervals
  state_ = next;
  prev_corrected_ = corrected;
  ++stats_.steps;
}

StatusOr<bool> ImuPropagator::Step() {
  BRIDGENAV_ASSIGN_OR_RETURN(const bool more, Fetch());
  if (!more) return false;
  has_pending_ = false;
  Advance(pending_, pending_end_);
  return true;
}

StatusOr<bool> ImuPropagator::StepUntil(double t) {
  if (t < state_.t - kSameTime_s) {
    return Status::Error("cannot propagate back from " + FormatGpst(state_.t) + " to " +
                         FormatGpst(t));
  }
  if (state_.t >= t - kSameTime_s) return true;  // already there
  BRIDGENAV_ASSIGN_OR_RETURN(const bool more, Fetch());
  if (!more) return false;
  if (pending_end_ <= t + kSameTime_s) {
    has_pending_ = false;
    Advance(pending_, pending_end_);
    return true;
  }
  // Split at t: constant rate over the interval.
  const double f = (t - state_.t) / (pending_end_ - state_.t);
  const ImuIncrement<double> first = Scaled(pending_, f);
  pending_ = Scaled(pending_, 1.0 - f);
  ++stats_.splits;
  Advance(first, t);
  return true;
}

StatusOr<bool> ImuPropagator::PropagateTo(double t) {
  while (true) {
    BRIDGENAV_ASSIGN_OR_RETURN(const bool more, StepUntil(t));
    if (!more) return false;
    if (state_.t >= t - kSameTime_s) return true;
  }
}

}  // namespace bridgenav
