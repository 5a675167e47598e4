// Plain data types shared by readers, the simulator, the filters and the
// smoother. Frames and units: see conventions.h.
#ifndef BRIDGENAV_CORE_TYPES_H_
#define BRIDGENAV_CORE_TYPES_H_

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/nav_state.h"

namespace bridgenav {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One IMU sample: angular and velocity increments over (t - dt, t], body
// frame (RFU), after the reader applied the mounting rotation C_bs.
struct ImuSample {
  double t = 0.0;   // GPS time at the end of the interval [s]
  double dt = 0.0;  // interval length [s], > 0
  Eigen::Vector3d dtheta = Eigen::Vector3d::Zero();  // [rad]
  Eigen::Vector3d dvel = Eigen::Vector3d::Zero();    // [m/s]

  Eigen::Vector3d gyro_rate() const { return dtheta / dt; }  // [rad/s]
  Eigen::Vector3d specific_force() const { return dvel / dt; }  // [m/s^2]
};

// What a reader did to the raw time stamps (policy in docs/formats.md).
struct ImuSequenceStats {
  int64_t rows_read = 0;          // data rows parsed
  int64_t kept = 0;               // samples returned
  int64_t duplicates_dropped = 0; // same time stamp as the previous sample
  int64_t out_of_order_dropped = 0;  // time stamp before the previous one
  int64_t partial_lines_skipped = 0; // truncated first/last line
  int64_t gaps = 0;               // dt > 1.5 x nominal (drop-outs), kept
  int first_gap_line = 0;         // source line of the first gap (0: none)
  int64_t repeated_values = 0;    // sensor values equal to the previous row
  double nominal_dt = 0.0;        // median dt [s]
};

struct ImuData {
  std::vector<ImuSample> samples;
  ImuSequenceStats stats;
};

// One GNSS solution (antenna phase centre).
struct GnssSample {
  double t = 0.0;  // GPS time [s]
  Eigen::Vector3d lla = Eigen::Vector3d::Zero();  // lat [rad], lon [rad], h [m] (ellipsoidal)
  Eigen::Vector3d pos_std = Eigen::Vector3d::Constant(kNaN);  // ENU 1-sigma [m]
  bool has_velocity = false;
  Eigen::Vector3d v_n = Eigen::Vector3d::Zero();              // ENU [m/s]
  Eigen::Vector3d vel_std = Eigen::Vector3d::Constant(kNaN);  // ENU 1-sigma [m/s]
  int num_satellites = -1;  // -1 unknown
  // Horizontal dilution of precision (NMEA GGA), NaN unknown. Used for R only
  // when pos_std is unknown and the run asks for it (gnss.position_std_source:
  // hdop, filters/gnss_measurement.h).
  double hdop = kNaN;
  // Solution quality: 0 none, 1 single/standalone, 2 DGNSS, 4 RTK fixed,
  // 5 RTK float, 6 dead reckoning (NMEA GGA fix-quality numbering).
  int quality = 1;
};

struct GnssData {
  std::vector<GnssSample> samples;
};

// One odometer / wheel-speed measurement (docs/formats.md, `odometer.csv`):
// the vehicle's forward speed at the measuring wheel, averaged over the
// interval since the previous sample (a tick count differenced over the
// interval gives exactly that), signed (negative when reversing).
struct OdometerSample {
  double t = 0.0;          // GPS time at the END of the averaging interval [s]
  double speed_mps = 0.0;  // forward speed [m/s]
  double std_mps = kNaN;   // 1-sigma, NaN = unknown (the filter's configured value)
};

// Which estimator produced a trajectory epoch: one byte per epoch instead of
// a string (a 2 h drive at 200 Hz has 1.44 M epochs). The names are those of
// the `source` column of the trajectory CSV (docs/formats.md).
enum class SolutionSource : uint8_t {
  kUnknown,       // ""
  kReference,     // "reference" (SPAN, RTK, simulator truth)
  kGnss,          // "gnss" (a GNSS solution as a trajectory)
  kFreeInertial,  // "free-inertial"
  kFilter,        // "filter"
  kSmoother,      // "smoother"
  kFilterReset,   // "filter-reset": the filter's epoch at a divergence re-initialisation
  kFilterFallback,  // "filter-fallback": the filter's epoch where the smoother's
                    // solve failed or was rejected (estimation/)
};
const char* SolutionSourceName(SolutionSource source);
// false for a name that is not one of the above.
bool ParseSolutionSource(const std::string& name, SolutionSource* source);

// A trajectory epoch, e.g. reference (SPAN, RTK, simulator truth) or a
// solution. Standard deviations are NaN when unknown. 240 bytes: hold a long
// drive in memory only when needed; writers stream (io::TrajectoryCsvWriter).
struct TrajectoryPoint {
  NavState<double> state;  // biases zero unless the source estimates them
  Eigen::Vector3d pos_std = Eigen::Vector3d::Constant(kNaN);  // ENU [m]
  Eigen::Vector3d vel_std = Eigen::Vector3d::Constant(kNaN);  // ENU [m/s]
  Eigen::Vector3d att_std = Eigen::Vector3d::Constant(kNaN);  // roll, pitch, heading [rad]
  bool has_attitude = true;   // false for position/velocity-only sources
  bool has_velocity = true;
  SolutionSource source = SolutionSource::kUnknown;
};

using Trajectory = std::vector<TrajectoryPoint>;

}  // namespace bridgenav

#endif  // BRIDGENAV_CORE_TYPES_H_
