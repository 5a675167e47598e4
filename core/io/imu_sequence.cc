#include "core/io/imu_sequence.h"

#include <algorithm>
#include <cmath>

#include "core/imu_source.h"
#include "core/io/text_util.h"

namespace bridgenav::io {

double NominalImuInterval(const std::vector<RawImuRow>& rows) {
  std::vector<double> diffs;
  diffs.reserve(rows.size());
  bool has_prev = false;
  double t_prev = 0.0;
  for (const RawImuRow& r : rows) {
    if (has_prev && r.t <= t_prev) continue;  // duplicate or out of order
    if (has_prev) diffs.push_back(r.t - t_prev);
    t_prev = r.t;
    has_prev = true;
  }
  if (diffs.empty()) return 0.0;
  const size_t mid = diffs.size() / 2;
  std::nth_element(diffs.begin(), diffs.begin() + mid, diffs.end());
  double nominal = diffs[mid];
  if (diffs.size() % 2 == 0) {
    const double lower = *std::max_element(diffs.begin(), diffs.begin() + mid);
    nominal = 0.5 * (nominal + lower);
  }
  return nominal;
}

ImuSequencer::ImuSequencer(ImuRowKind kind, std::string path, double nominal_dt,
                           ImuSequenceStats* stats, InputLog* log)
    : kind_(kind),
      path_(std::move(path)),
      nominal_dt_(nominal_dt),
      stats_(stats),
      log_(log != nullptr ? log : &local_log_) {
  CHECK_GT(nominal_dt, 0.0);
  stats_->nominal_dt = nominal_dt;
}

StatusOr<bool> ImuSequencer::Add(const RawImuRow& r, ImuSample* s) {
  const bool own_dt = !std::isnan(r.dt);
  double t_diff = nominal_dt_;
  bool gap = false;
  if (has_prev_) {
    if (r.t == prev_.t) {
      ++stats_->duplicates_dropped;
      BRIDGENAV_RETURN_IF_ERROR(log_->Skip(
          path_, r.line, "time", "IMU row with the time of the previous row dropped",
          "t = " + FormatDouble(r.t) + " s"));
      return false;
    }
    if (r.t < prev_.t) {
      ++stats_->out_of_order_dropped;
      BRIDGENAV_RETURN_IF_ERROR(log_->Skip(
          path_, r.line, "time", "IMU row before the previous row dropped",
          "t = " + FormatDouble(r.t) + " s < " + FormatDouble(prev_.t) + " s"));
      return false;
    }
    t_diff = r.t - prev_.t;
    if (own_dt && t_diff < r.dt - ImuIntervalTolerance(r.dt)) {
      return DataError(path_, r.line, "dt_s",
                       "interval " + FormatDouble(r.dt) +
                           " s is longer than the time since the previous sample (" +
                           FormatDouble(t_diff) +
                           " s): dt_s disagrees with the time stamps (drop the dt_s "
                           "column to use time-stamp differences)");
    }
    gap = t_diff > kImuGapFactor * nominal_dt_ ||
          (own_dt && t_diff > r.dt + ImuIntervalTolerance(r.dt));
    if (gap && stats_->gaps++ == 0) stats_->first_gap_line = r.line;
    if (r.gyro == prev_.gyro && r.acc == prev_.acc) ++stats_->repeated_values;
  }
  // A row's own interval wins over the time-stamp difference, which carries
  // ~0.24 us of round-off at absolute GPS times (conventions.h). Across a gap
  // the sample covers its nominal interval; the propagator bridges the rest.
  s->t = r.t;
  s->dt = own_dt ? r.dt : (gap ? nominal_dt_ : t_diff);
  // Units check on the rates (increments divided by their interval).
  const double to_rate = kind_ == ImuRowKind::kRate ? 1.0 : 1.0 / s->dt;
  const double w = r.gyro.norm() * to_rate;
  const double f = r.acc.norm() * to_rate;
  if (w > kMaxGyroRate) {
    return DataError(path_, r.line, "gyro",
                     "implausible angular rate " + FormatDouble(w) +
                         " rad/s (limit 100): check the units of the columns");
  }
  if (f > kMaxSpecificForce) {
    return DataError(path_, r.line, "acc",
                     "implausible specific force " + FormatDouble(f) +
                         " m/s^2 (limit 2000): check the units of the columns");
  }
  if (kind_ == ImuRowKind::kRate) {
    s->dtheta = r.gyro * s->dt;
    s->dvel = r.acc * s->dt;
  } else {
    s->dtheta = r.gyro;
    s->dvel = r.acc;
  }
  prev_ = r;
  has_prev_ = true;
  ++stats_->kept;
  return true;
}

StatusOr<ImuData> BuildImuSequence(const std::vector<RawImuRow>& rows, ImuRowKind kind,
                                   const std::string& path, ImuSequenceStats stats,
                                   InputLog* log) {
  const double nominal = NominalImuInterval(rows);
  if (!(nominal > 0.0)) {
    return DataError(path, 0, "",
                     "fewer than two IMU samples with increasing time: no sampling interval");
  }
  ImuData out;
  out.samples.reserve(rows.size());
  stats.kept = 0;
  ImuSequencer sequencer(kind, path, nominal, &stats, log);
  ImuSample s;
  for (const RawImuRow& r : rows) {
    BRIDGENAV_ASSIGN_OR_RETURN(const bool produced, sequencer.Add(r, &s));
    if (produced) out.samples.push_back(s);
  }
  out.stats = stats;
  return out;
}

}  // namespace bridgenav::io
