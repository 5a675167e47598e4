// The IMU sequence policy shared by every IMU reader (docs/formats.md,
// "IMU sequence policy"):
//   - time equal to the previous kept sample -> duplicate, dropped, counted
//     (also when its values differ);
//   - time before the previous kept sample -> out of order, dropped, counted;
//   - a time-stamp difference above 1.5 x the nominal (median) dt, or above
//     the row's own dt_s by more than ImuIntervalTolerance (core/imu_source.h)
//     -> a gap (drop-out), counted. The sample keeps its own interval (its
//     dt_s, else the nominal dt) and the propagator bridges the missing time
//     holding the last rate (core/imu_propagator.h);
//   - a row's own dt_s longer than the time since the previous row by more
//     than the tolerance -> an error naming the line and field dt_s;
//   - sensor values equal to the previous row while time advances -> a real
//     sample, kept and counted in repeated_values.
// Rows given as rates get increments rate * dt with dt the row's own dt_s
// when it has one, else t_k - t_{k-1} (the nominal dt for the first sample
// and after a gap). Rows given as increments without their own dt get the
// same dt.
#ifndef BRIDGENAV_CORE_IO_IMU_SEQUENCE_H_
#define BRIDGENAV_CORE_IO_IMU_SEQUENCE_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/io/input_log.h"
#include "core/status.h"
#include "core/types.h"

namespace bridgenav::io {

// One parsed IMU row, already in the body frame (RFU) and SI units.
struct RawImuRow {
  double t = 0.0;  // GPS time [s]
  int line = 0;    // source line, for messages
  // kIncrement: dtheta [rad] and dvel [m/s]; kRate: w_ib_b [rad/s], f_ib_b [m/s^2].
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  double dt = kNaN;  // own interval [s] (rows with a dt column), else NaN
};

enum class ImuRowKind { kIncrement, kRate };

// Factor on the nominal dt above which an interval counts as a gap.
constexpr double kImuGapFactor = 1.5;
// Plausibility bounds (units check): beyond every MEMS/tactical IMU range
// (+-4000 deg/s = 70 rad/s, +-200 g); a larger value means wrong units (e.g.
// mg read as g) or a corrupt row, reported with its line.
constexpr double kMaxGyroRate = 100.0;        // [rad/s]
constexpr double kMaxSpecificForce = 2000.0;  // [m/s^2]

// The policy applied row by row (file order), for batch and streaming
// readers alike. nominal_dt > 0 is the median sampling interval (batch: of
// the whole record; stream: of a look-ahead window). Dropped rows
// (duplicates, out of order) are also reported to `log` (may be null; under
// strict a drop is an error); the log must outlive the sequencer.
class ImuSequencer {
 public:
  ImuSequencer(ImuRowKind kind, std::string path, double nominal_dt,
               ImuSequenceStats* stats, InputLog* log = nullptr);
  ImuSequencer(const ImuSequencer&) = delete;  // log_ may point at local_log_
  ImuSequencer& operator=(const ImuSequencer&) = delete;
  // Returns true and fills *sample when the row yields a sample, false when
  // the policy drops it, or a data error naming the row's line.
  StatusOr<bool> Add(const RawImuRow& row, ImuSample* sample);

 private:
  ImuRowKind kind_;
  std::string path_;
  double nominal_dt_;
  ImuSequenceStats* stats_;
  InputLog local_log_;
  InputLog* log_;
  bool has_prev_ = false;
  RawImuRow prev_;
};

// Median of the differences of the strictly increasing time stamps of `rows`
// (duplicates and out-of-order rows skipped), the nominal dt; 0 with fewer
// than two such rows.
double NominalImuInterval(const std::vector<RawImuRow>& rows);

// Applies the policy to `rows` (file order). `stats` may carry counters the
// reader already filled (rows_read, partial_lines_skipped); the rest is
// filled here. Fails with fewer than two usable samples (no nominal dt).
StatusOr<ImuData> BuildImuSequence(const std::vector<RawImuRow>& rows, ImuRowKind kind,
                                   const std::string& path, ImuSequenceStats stats,
                                   InputLog* log = nullptr);

}  // namespace bridgenav::io

#endif  // BRIDGENAV_CORE_IO_IMU_SEQUENCE_H_
