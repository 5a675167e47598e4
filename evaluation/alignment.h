// Time alignment of a navigation solution with a reference trajectory
// (NovAtel SPAN, RTK, simulator truth): for each evaluated solution epoch the
// reference is interpolated at the same GPS time and the solution's errors
// (solution minus reference) are resolved in the reference's local ENU frame.
// Definitions and formulas: docs/evaluation.md.
#ifndef BRIDGENAV_EVALUATION_ALIGNMENT_H_
#define BRIDGENAV_EVALUATION_ALIGNMENT_H_

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "core/status.h"
#include "core/types.h"

namespace bridgenav::evaluation {

struct AlignmentOptions {
  // Rate at which solution epochs are evaluated [Hz]: on the regular grid
  // t_first + k / eval_rate_hz over the solution epochs inside the reference
  // span, the solution epoch nearest each grid time is taken (each epoch at
  // most once). A solution slower than the rate is evaluated at every epoch.
  // 0 = every solution epoch.
  double eval_rate_hz = 10.0;
  // Epochs whose bracketing reference epochs are more than this apart are
  // skipped (and counted) instead of interpolated across the gap [s].
  double max_reference_gap_s = 1.0;
  // Vector from the solution's point to the reference's point, body frame
  // (RFU) [m], e.g. solution = IMU, reference = GNSS antenna. The solution
  // is moved to the reference's point by r_ref_point = r_sol + C_nb l, with
  // the solution's attitude.
  Eigen::Vector3d lever_arm_b_m = Eigen::Vector3d::Zero();

  Status Validate() const;
};

// One evaluated epoch. Errors are solution minus reference.
struct AlignedEpoch {
  double t = 0.0;  // GPS time [s]
  // Position error in the ENU frame at the interpolated reference [m].
  Eigen::Vector3d pos_error = Eigen::Vector3d::Zero();
  // Velocity error, ENU [m/s]; NaN unless both carry velocity.
  Eigen::Vector3d vel_error = Eigen::Vector3d::Constant(kNaN);
  // Roll, pitch and heading differences wrapped to (-pi, pi] [rad]; NaN
  // unless both carry attitude.
  Eigen::Vector3d att_error = Eigen::Vector3d::Constant(kNaN);
  // The solution's 1-sigma standard deviations (NaN when unknown): position
  // ENU [m], velocity ENU [m/s], roll, pitch, heading [rad].
  Eigen::Vector3d pos_std = Eigen::Vector3d::Constant(kNaN);
  Eigen::Vector3d vel_std = Eigen::Vector3d::Constant(kNaN);
  Eigen::Vector3d att_std = Eigen::Vector3d::Constant(kNaN);

  double horizontal_error() const { return pos_error.head<2>().norm(); }
  double vertical_error() const { return pos_error.z(); }
  bool has_attitude() const { return att_error.allFinite(); }
};

struct Alignment {
  std::vector<AlignedEpoch> epochs;  // increasing time
  double reference_start_t = kNaN;   // first reference epoch [s]
  double reference_end_t = kNaN;     // last reference epoch [s]
  int64_t solution_epochs = 0;       // epochs of the solution
  int64_t outside_reference = 0;     // before the first or after the last reference epoch
  int64_t thinned = 0;               // inside the span but not selected by eval_rate_hz
  int64_t skipped_reference_gap = 0;  // selected but inside a reference gap
};

// Aligns `solution` with `reference` by GPS time. Both must be in strictly
// increasing time order; the reference needs at least two epochs. Errors
// (bad options, unordered input) carry no file context: callers add it.
StatusOr<Alignment> AlignToReference(const Trajectory& solution,
                                     const Trajectory& reference,
                                     const AlignmentOptions& options = {});

// Angle wrapped to (-pi, pi] [rad].
double WrapAngle(double angle);

}  // namespace bridgenav::evaluation

#endif  // BRIDGENAV_EVALUATION_ALIGNMENT_H_
