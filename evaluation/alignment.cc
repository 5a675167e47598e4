#include "evaluation/alignment.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/geodesy.h"
#include "core/io/text_util.h"
#include "core/rotation.h"
#include "core/trajectory_tools.h"

namespace bridgenav::evaluation {
namespace {

// Solution epochs this close to the reference span ends count as inside,
// and this close to a reference epoch use it without interpolation [s]
// (far below any sampling interval, above the round-off of GPS seconds).
constexpr double kTimeTolerance = 1e-6;

Status CheckIncreasing(const Trajectory& trajectory, const char* what) {
  for (size_t i = 1; i < trajectory.size(); ++i) {
    if (!(trajectory[i].state.t > trajectory[i - 1].state.t)) {
      return Status::Error(std::string(what) + ": epoch " + std::to_string(i) +
                           " at t = " + io::FormatDouble(trajectory[i].state.t) +
                           " s is not after the previous one");
    }
  }
  return Status::Ok();
}

// Indices of `candidates` (solution epoch indices, increasing time) nearest
// to the grid t0 + k / rate, each at most once.
std::vector<size_t> ThinToGrid(const Trajectory& solution,
                               const std::vector<size_t>& candidates, double rate_hz) {
  std::vector<size_t> selected;
  if (candidates.empty()) return selected;
  const double t0 = solution[candidates.front()].state.t;
  const double t1 = solution[candidates.back()].state.t;
  auto time = [&](size_t j) { return solution[candidates[j]].state.t; };
  size_t j = 0;
  const auto steps = static_cast<int64_t>(std::floor((t1 - t0) * rate_hz + 0.5));
  for (int64_t k = 0; k <= steps; ++k) {
    const double g = t0 + static_cast<double>(k) / rate_hz;
    while (j + 1 < candidates.size() && std::abs(time(j + 1) - g) < std::abs(time(j) - g))
      ++j;
    if (selected.empty() || selected.back() != candidates[j])
      selected.push_back(candidates[j]);
  }
  return selected;
}

}  // namespace

double WrapAngle(double angle) {
  return angle - 2.0 * M_PI * std::ceil((angle - M_PI) / (2.0 * M_PI));
}

Status AlignmentOptions::Validate() const {
  if (!(eval_rate_hz >= 0.0) || !std::isfinite(eval_rate_hz)) {
    return Status::Error("eval_rate_hz must be finite and >= 0, got " +
                         io::FormatDouble(eval_rate_hz));
  }
  if (!(max_reference_gap_s > 0.0)) {
    return Status::Error("max_reference_gap_s must be > 0, got " +
                         io::FormatDouble(max_reference_gap_s));
  }
  if (!lever_arm_b_m.allFinite()) return Status::Error("lever_arm_b_m must be finite");
  return Status::Ok();
}

StatusOr<Alignment> AlignToReference(const Trajectory& solution,
                                     const Trajectory& reference,
                                     const AlignmentOptions& options) {
  BRIDGENAV_RETURN_IF_ERROR(options.Validate());
  if (reference.size() < 2) return Status::Error("reference: fewer than two epochs");
  BRIDGENAV_RETURN_IF_ERROR(CheckIncreasing(reference, "reference"));
  BRIDGENAV_RETURN_IF_ERROR(CheckIncreasing(solution, "solution"));

  Alignment out;
  out.reference_start_t = reference.front().state.t;
  out.reference_end_t = reference.back().state.t;
  out.solution_epochs = static_cast<int64_t>(solution.size());
  std::vector<size_t> inside;
  for (size_t i = 0; i < solution.size(); ++i) {
    const double t = solution[i].state.t;
    if (t >= out.reference_start_t - kTimeTolerance &&
        t <= out.reference_end_t + kTimeTolerance) {
      inside.push_back(i);
    }
  }
  out.outside_reference = out.solution_epochs - static_cast<int64_t>(inside.size());
  const std::vector<size_t> selected =
      options.eval_rate_hz > 0.0 ? ThinToGrid(solution, inside, options.eval_rate_hz)
                                 : inside;
  out.thinned = static_cast<int64_t>(inside.size() - selected.size());
  const bool use_lever_arm = !options.lever_arm_b_m.isZero(0.0);

  out.epochs.reserve(selected.size());
  for (const size_t i : selected) {
    const TrajectoryPoint& sol = solution[i];
    const double t = sol.state.t;
    // Bracketing reference epochs lo < hi with ref[lo].t <= t < ref[hi].t
    // (the last interval for t at the end of the span).
    auto it = std::upper_bound(
        reference.begin(), reference.end(), t,
        [](double x, const TrajectoryPoint& p) { return x < p.state.t; });
    size_t hi = static_cast<size_t>(it - reference.begin());
    hi = std::clamp<size_t>(hi, 1, reference.size() - 1);
    const size_t lo = hi - 1;
    const TrajectoryPoint& a = reference[lo];
    const TrajectoryPoint& b = reference[hi];
    const bool at_a = std::abs(t - a.state.t) <= kTimeTolerance;
    const bool at_b = std::abs(t - b.state.t) <= kTimeTolerance;
    if (!at_a && !at_b && b.state.t - a.state.t > options.max_reference_gap_s) {
      ++out.skipped_reference_gap;
      continue;
    }
    BRIDGENAV_ASSIGN_OR_RETURN(const NavState<double> ref,
                               InterpolateTrajectory(reference, t, kTimeTolerance));
    const bool ref_attitude =
        at_a ? a.has_attitude
             : (at_b ? b.has_attitude : a.has_attitude && b.has_attitude);
    const bool ref_velocity =
        at_a ? a.has_velocity
             : (at_b ? b.has_velocity : a.has_velocity && b.has_velocity);

    AlignedEpoch e;
    e.t = t;
    e.pos_std = sol.pos_std;
    if (sol.has_velocity) e.vel_std = sol.vel_std;
    if (sol.has_attitude) e.att_std = sol.att_std;
    Eigen::Vector3d lla = sol.state.lla;
    if (use_lever_arm) {
      if (!sol.has_attitude) {
        return Status::Error("solution epoch at t = " + io::FormatDouble(t) +
                             " s has no attitude: the lever arm cannot be applied");
      }
      lla = OffsetLla(lla, sol.state.q_nb.toRotationMatrix() * options.lever_arm_b_m);
    }
    e.pos_error = EnuDifference(ref.lla, lla);
    if (sol.has_velocity && ref_velocity) e.vel_error = sol.state.v_n - ref.v_n;
    if (sol.has_attitude && ref_attitude) {
      const Eigen::Vector3d d =
          QnbToAttitude(sol.state.q_nb) - QnbToAttitude(ref.q_nb.normalized());
      for (int k = 0; k < 3; ++k) e.att_error[k] = WrapAngle(d[k]);
    }
    out.epochs.push_back(e);
  }
  return out;
}

}  // namespace bridgenav::evaluation
