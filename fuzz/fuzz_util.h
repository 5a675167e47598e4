// Helpers of the libFuzzer targets (fuzz/fuzz_*.cc, docs/reliability.md).
// The readers take file names (zlib gzopen), so each input is written to a
// per-process file in /dev/shm (RAM) first. Besides the sanitizers, every
// target checks what a reader promises: an error names the file, and a
// successful read holds only finite, time-ordered data; a broken promise
// aborts, which libFuzzer reports as a crash with the input.
#ifndef BRIDGENAV_FUZZ_FUZZ_UTIL_H_
#define BRIDGENAV_FUZZ_FUZZ_UTIL_H_

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "core/status.h"
#include "core/types.h"

namespace bridgenav::fuzz {

#define BRIDGENAV_FUZZ_CHECK(cond, what)                                       \
  do {                                                                         \
    if (!(cond)) {                                                             \
      std::fprintf(stderr, "fuzz invariant failed: %s (%s)\n", #cond, (what)); \
      std::abort();                                                            \
    }                                                                          \
  } while (0)

// Writes the input to /dev/shm/bridgenav_fuzz_<pid>_<name> (or $TMPDIR when
// /dev/shm is missing) and returns the path.
inline std::string InputFile(const uint8_t* data, size_t size, const std::string& name) {
  static const std::string dir = [] {
    if (access("/dev/shm", W_OK) == 0) return std::string("/dev/shm");
    const char* t = std::getenv("TMPDIR");
    return std::string(t != nullptr ? t : "/tmp");
  }();
  const std::string path =
      dir + "/bridgenav_fuzz_" + std::to_string(getpid()) + "_" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// A reader's error must say which file it is about (file:line: field ...).
inline void CheckError(const Status& status, const std::string& path) {
  BRIDGENAV_FUZZ_CHECK(!status.message().empty(), "empty error message");
  BRIDGENAV_FUZZ_CHECK(status.message().find(path) != std::string::npos,
                       status.message().c_str());
}

inline void CheckImu(const ImuData& imu) {
  BRIDGENAV_FUZZ_CHECK(imu.samples.size() >= 2, "fewer than two IMU samples accepted");
  BRIDGENAV_FUZZ_CHECK(imu.stats.kept == static_cast<int64_t>(imu.samples.size()),
                       "kept");
  BRIDGENAV_FUZZ_CHECK(std::isfinite(imu.stats.nominal_dt) && imu.stats.nominal_dt > 0.0,
                       "nominal dt");
  for (size_t k = 0; k < imu.samples.size(); ++k) {
    const ImuSample& s = imu.samples[k];
    BRIDGENAV_FUZZ_CHECK(std::isfinite(s.t), "IMU time not finite");
    BRIDGENAV_FUZZ_CHECK(std::isfinite(s.dt) && s.dt > 0.0, "IMU dt not finite and > 0");
    BRIDGENAV_FUZZ_CHECK(s.dtheta.allFinite() && s.dvel.allFinite(), "IMU increment");
    if (k > 0)
      BRIDGENAV_FUZZ_CHECK(s.t > imu.samples[k - 1].t, "IMU time not increasing");
  }
}

inline void CheckGnss(const GnssData& gnss) {
  for (size_t k = 0; k < gnss.samples.size(); ++k) {
    const GnssSample& s = gnss.samples[k];
    BRIDGENAV_FUZZ_CHECK(std::isfinite(s.t), "GNSS time not finite");
    BRIDGENAV_FUZZ_CHECK(s.lla.allFinite(), "GNSS position not finite");
    BRIDGENAV_FUZZ_CHECK(std::abs(s.lla[0]) <= M_PI / 2 + 1e-12, "latitude range");
    for (int i = 0; i < 3; ++i) {
      BRIDGENAV_FUZZ_CHECK(std::isnan(s.pos_std[i]) || s.pos_std[i] > 0.0,
                           "position std");
    }
    if (s.has_velocity) BRIDGENAV_FUZZ_CHECK(s.v_n.allFinite(), "GNSS velocity");
    if (k > 0)
      BRIDGENAV_FUZZ_CHECK(s.t > gnss.samples[k - 1].t, "GNSS time not increasing");
  }
}

inline void CheckTrajectory(const Trajectory& traj) {
  for (size_t k = 0; k < traj.size(); ++k) {
    const TrajectoryPoint& p = traj[k];
    BRIDGENAV_FUZZ_CHECK(std::isfinite(p.state.t), "trajectory time not finite");
    BRIDGENAV_FUZZ_CHECK(p.state.lla.allFinite(), "trajectory position not finite");
    if (p.has_velocity)
      BRIDGENAV_FUZZ_CHECK(p.state.v_n.allFinite(), "trajectory velocity");
    if (p.has_attitude) {
      BRIDGENAV_FUZZ_CHECK(std::abs(p.state.q_nb.norm() - 1.0) < 1e-9,
                           "attitude not unit");
    }
    if (k > 0)
      BRIDGENAV_FUZZ_CHECK(p.state.t > traj[k - 1].state.t, "time not increasing");
  }
}

// Runs a reader returning StatusOr<T> on `path` and checks the result.
template <typename Result, typename Check>
void CheckRead(const Result& result, const std::string& path, Check check) {
  if (result.ok()) {
    check(*result);
  } else {
    CheckError(result.status(), path);
  }
}

}  // namespace bridgenav::fuzz

#endif  // BRIDGENAV_FUZZ_FUZZ_UTIL_H_
