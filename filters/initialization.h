// Filter initialisation (SPEC section 4, "Initialisation"):
//   static    coarse alignment over the first static_duration_s of IMU data:
//             roll and pitch from the mean specific force, then heading from
//             the GNSS course at the first fix faster than min_speed_mps,
//             and the gyro bias from the mean rate minus the Earth rate
//             (all three axes, once the heading is known). Accelerometer
//             biases are not separable from the tilt at rest: 0.
//   moving    at the first fix faster than min_speed_mps: heading from the
//             course, pitch from the velocity (atan2(vU, horizontal speed)),
//             roll 0, biases 0.
//   reference the state of a reference trajectory at its first epoch inside
//             the IMU data (side-by-side tests), biases 0.
//   auto      static if the alignment window is at rest (specific-force norm
//             std < 0.5 m/s^2, above engine-idle vibration: 0.13 m/s^2 on
//             drive_0708; and mean rate < 1 deg/s), else moving.
// Position and velocity come from the GNSS fix (antenna moved to the IMU
// with the lever arm) except for `reference`.
#ifndef BRIDGENAV_FILTERS_INITIALIZATION_H_
#define BRIDGENAV_FILTERS_INITIALIZATION_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/imu_source.h"
#include "core/nav_state.h"
#include "core/status.h"
#include "core/types.h"

namespace bridgenav::filters {

enum class InitMethod { kAuto, kStatic, kMoving, kReference };

struct InitOptions {
  InitMethod method = InitMethod::kAuto;
  double static_duration_s = 10.0;
  double min_speed_mps = 3.0;
  Eigen::Vector3d lever_arm_b_m = Eigen::Vector3d::Zero();
};

struct StaticAlignment {
  double t_start = 0.0, t_end = 0.0;
  int64_t samples = 0;
  Eigen::Vector3d mean_rate = Eigen::Vector3d::Zero();   // w_ib_b [rad/s]
  // Standard error of mean_rate from the sample scatter: std / sqrt(N).
  Eigen::Vector3d mean_rate_std = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_force = Eigen::Vector3d::Zero();  // f_ib_b [m/s^2]
  double force_norm_std = 0.0;                           // [m/s^2]
  double roll = 0.0, pitch = 0.0;                        // [rad]
  bool at_rest = false;
};

// Roll and pitch of a level-frame specific force f_b = C_bn (0, 0, g) (RFU
// body, ENU navigation; conventions.h): pitch = atan2(f_y, sqrt(f_x^2 +
// f_z^2)), roll = atan2(-f_x, f_z).
void LevelFromSpecificForce(const Eigen::Vector3d& f_b, double* roll, double* pitch);

// Reads the first duration_s of the source (its samples are consumed).
StatusOr<StaticAlignment> AlignStatic(ImuSource* imu, double duration_s);

struct Initialization {
  NavState<double> state;
  InitMethod method_used = InitMethod::kStatic;
  std::string description;  // one line for the log and the summary
  // Static alignment only: the duration and standard error of its mean rate,
  // from which RunNavigation narrows the P0 of the gyro bias.
  double static_duration_s = 0.0;
  Eigen::Vector3d mean_rate_std = Eigen::Vector3d::Zero();
};

// The initial state by `options.method` (see the header comment). `imu` is
// consumed only for the static alignment window; `reference` may be null
// unless the method is kReference.
StatusOr<Initialization> Initialize(const InitOptions& options, ImuSource* imu,
                                    const std::vector<GnssSample>& gnss,
                                    const Trajectory* reference);

}  // namespace bridgenav::filters

#endif  // BRIDGENAV_FILTERS_INITIALIZATION_H_
