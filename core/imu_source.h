// Pull-style IMU input: a source yields samples one at a time, so that a
// filter can run through a drive without holding it in memory. Readers that
// stream (io::OpenImuCsvStream) and in-memory records (VectorImuSource) both
// implement it; core/imu_propagator.h consumes it.
//
// TIME CONSISTENCY
// Sample k covers (t_k - dt_k, t_k]. Consecutive samples must satisfy
//   |t_k - t_{k-1} - dt_k| <= ImuIntervalTolerance(dt_k)
// (10 us + 0.1 % of dt: above the ~0.5 us round-off of printed or absolute
// GPS time stamps, below any real sampling irregularity). Where
// t_k - t_{k-1} - dt_k exceeds it, the data have a gap: the propagator
// bridges the missing interval (t_{k-1}, t_k - dt_k] holding the last
// measured rate, and counts it. A negative mismatch beyond it (dt_k longer
// than the time since the previous sample) is inconsistent data: readers
// report it with file and line, the propagator as an error.
#ifndef BRIDGENAV_CORE_IMU_SOURCE_H_
#define BRIDGENAV_CORE_IMU_SOURCE_H_

#include <cstddef>
#include <vector>

#include "core/status.h"
#include "core/types.h"

namespace bridgenav {

inline double ImuIntervalTolerance(double dt_s) { return 1e-5 + 1e-3 * dt_s; }

class ImuSource {
 public:
  virtual ~ImuSource() = default;
  // Writes the next sample (strictly increasing t) and returns true; returns
  // false at the end of the data; an error for unreadable input.
  virtual StatusOr<bool> Next(ImuSample* sample) = 0;
};

// Samples held in memory (not owned; must outlive the source).
class VectorImuSource final : public ImuSource {
 public:
  explicit VectorImuSource(const std::vector<ImuSample>& samples) : samples_(&samples) {}
  StatusOr<bool> Next(ImuSample* sample) override {
    if (next_ >= samples_->size()) return false;
    *sample = (*samples_)[next_++];
    return true;
  }

 private:
  const std::vector<ImuSample>* samples_;
  size_t next_ = 0;
};

// Samples [begin, end) of an array held elsewhere (not owned; must outlive
// the source): a window of a recorded drive (the smoother's segments).
class SpanImuSource final : public ImuSource {
 public:
  SpanImuSource(const ImuSample* begin, const ImuSample* end) : next_(begin), end_(end) {}
  StatusOr<bool> Next(ImuSample* sample) override {
    if (next_ >= end_) return false;
    *sample = *next_++;
    return true;
  }

 private:
  const ImuSample* next_;
  const ImuSample* end_;
};

// Applies the IMU mounting and time offset of a SensorSetup to another
// source: dtheta_b = C_bs dtheta_s, dvel_b = C_bs dvel_s, t_gps = t + offset.
class MountedImuSource final : public ImuSource {
 public:
  MountedImuSource(ImuSource* inner, const Eigen::Matrix3d& C_bs, double time_offset_s)
      : inner_(inner), C_bs_(C_bs), offset_(time_offset_s) {}
  StatusOr<bool> Next(ImuSample* sample) override {
    BRIDGENAV_ASSIGN_OR_RETURN(const bool more, inner_->Next(sample));
    if (!more) return false;
    sample->t += offset_;
    sample->dtheta = C_bs_ * sample->dtheta;
    sample->dvel = C_bs_ * sample->dvel;
    return true;
  }

 private:
  ImuSource* inner_;
  Eigen::Matrix3d C_bs_;
  double offset_;
};

}  // namespace bridgenav

#endif  // BRIDGENAV_CORE_IMU_SOURCE_H_
