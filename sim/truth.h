// Truth trajectory and ideal IMU from a motion profile.
//
// At t_k = t0 + k / rate (k = 0..N) the attitude q_nb = AttitudeToQnb(roll,
// pitch, heading) and the velocity v_n = C_nb [0, speed, 0] come from the
// profile; the position is built with the mechanization's own position
// update PropagatePosition(lla_{k-1}, v_{k-1}, v_k, dt) from the start point.
// The ideal increments of (t_{k-1}, t_k] are InverseStrapdownStep(state_{k-1},
// increment_{k-1}, state_k, dt) (zero previous increment at the first step),
// so StrapdownStep over the ideal IMU reproduces the truth to round-off on
// the same earth model (core/mechanization.h).
#ifndef BRIDGENAV_SIM_TRUTH_H_
#define BRIDGENAV_SIM_TRUTH_H_

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/types.h"
#include "sim/motion_profile.h"
#include "sim/vehicle.h"

namespace bridgenav::sim {

struct TruthOptions {
  double imu_rate_hz = 200.0;
  double t0_gps_s = 0.0;
  Eigen::Vector3d start_lla = Eigen::Vector3d::Zero();  // [rad, rad, m]
  // Optional sideslip, suspension pitch and vibration (sim/vehicle.h); the
  // seed draws the vibration's frequencies and phases (only they depend on it).
  VehicleDynamics dynamics;
  uint64_t seed = 0;
};

struct SimulatedTruth {
  double imu_rate_hz = 0.0;
  // states[k] at t0 + k / rate, k = 0..N.
  std::vector<NavState<double>> states;
  // ideal_imu[k] covers (states[k].t, states[k + 1].t]; size N.
  std::vector<ImuSample> ideal_imu;
  // Body angular rate with respect to the navigation frame at states[k]
  // (central difference of q_nb, one-sided at the ends), for the GNSS lever
  // arm velocity [rad/s].
  std::vector<Eigen::Vector3d> w_nb_b;

  // Truth at an arbitrary time inside the span: exact at sample times,
  // linear in position/velocity and slerp in attitude in between.
  NavState<double> Interpolate(double t_gps_s) const;
  Eigen::Vector3d InterpolateRate(double t_gps_s) const;
};

SimulatedTruth GenerateTruth(const MotionProfile& profile, const TruthOptions& options);

// Converts the truth into reference trajectory epochs, every `decimation`-th
// state (1 = IMU rate); the last state is always included.
Trajectory TruthToTrajectory(const SimulatedTruth& truth, int decimation);

}  // namespace bridgenav::sim

#endif  // BRIDGENAV_SIM_TRUTH_H_
