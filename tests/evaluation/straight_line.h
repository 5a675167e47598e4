// Synthetic trajectories for the evaluation tests: a straight drive due east
// at 20 m/s sampled at 10 Hz, and solutions displaced from it by a known
// error profile.
#ifndef BRIDGENAV_TESTS_EVALUATION_STRAIGHT_LINE_H_
#define BRIDGENAV_TESTS_EVALUATION_STRAIGHT_LINE_H_

#include <Eigen/Core>
#include <cmath>
#include <functional>

#include "core/geodesy.h"
#include "core/rotation.h"
#include "core/types.h"

namespace bridgenav::testing {

// GPS time of the first epoch (2024) [s]: realistic magnitude, so the
// tests see the round-off of absolute GPS seconds.
constexpr double kT0 = 1.4e9;

// Epoch i at kT0 + i / rate_hz, moving east at 20 m/s, heading 90 deg.
inline Trajectory StraightLine(int epochs, double rate_hz = 10.0,
                               double heading = M_PI / 2) {
  const Eigen::Vector3d origin(0.5323, 1.9954, 25.0);  // ~30.5 N, 114.3 E [rad, m]
  Trajectory out(epochs);
  for (int i = 0; i < epochs; ++i) {
    const double dt = i / rate_hz;
    TrajectoryPoint& p = out[i];
    p.state.t = kT0 + dt;
    p.state.lla = OffsetLla(origin, Eigen::Vector3d(20.0 * dt, 0.0, 0.0));
    p.state.v_n = Eigen::Vector3d(20.0, 0.0, 0.0);
    p.state.q_nb = AttitudeToQnb(0.0, 0.0, heading);
    p.source = SolutionSource::kReference;
  }
  return out;
}

// `reference` with every position moved by error(i) (ENU at the reference
// point) [m].
inline Trajectory Displaced(const Trajectory& reference,
                            const std::function<Eigen::Vector3d(size_t)>& error) {
  Trajectory out = reference;
  for (size_t i = 0; i < out.size(); ++i) {
    out[i].state.lla = OffsetLla(reference[i].state.lla, error(i));
    out[i].source = SolutionSource::kFilter;
  }
  return out;
}

}  // namespace bridgenav::testing

#endif  // BRIDGENAV_TESTS_EVALUATION_STRAIGHT_LINE_H_
