#include "sim/truth.h"

#include <algorithm>
#include <cmath>

#include <glog/logging.h>

#include "core/mechanization.h"
#include "core/rotation.h"
#include "core/trajectory_tools.h"

namespace bridgenav::sim {
namespace {

// Index k and fraction a with t = t_k + a (t_{k+1} - t_k), k in [0, N-1].
void Locate(const std::vector<NavState<double>>& states, double rate_hz, double t, size_t* k,
            double* a) {
  CHECK_GE(states.size(), 2u);
  const double x = (t - states.front().t) * rate_hz;
  const double kmax = static_cast<double>(states.size() - 2);
  const double kf = std::clamp(std::floor(x), 0.0, kmax);
  *k = static_cast<size_t>(kf);
  *a = std::clamp(x - kf, 0.0, 1.0);
}

}  // namespace

SimulatedTruth GenerateTruth(const MotionProfile& profile, const TruthOptions& options) {
  CHECK_GT(options.imu_rate_hz, 0.0);
  const double dt = 1.0 / options.imu_rate_hz;
  const size_t n = static_cast<size_t>(std::llround(profile.duration_s() * options.imu_rate_hz));
  CHECK_GE(n, 2u) << "profile shorter than two IMU intervals";

  SimulatedTruth truth;
  truth.imu_rate_hz = options.imu_rate_hz;
  truth.states.resize(n + 1);
  truth.ideal_imu.resize(n);

  const VehicleDynamics& dyn = options.dynamics;
  const Vibration vibration(dyn, options.seed);
  auto state_at = [&](size_t k) {
    const double t_rel = static_cast<double>(k) * dt;
    const Kinematics kin = profile.Evaluate(t_rel);
    NavState<double> s;
    s.t = options.t0_gps_s + t_rel;
    if (!dyn.any()) {
      s.q_nb = AttitudeToQnb(kin.roll_rad, kin.pitch_rad, kin.heading_rad);
      s.v_n = s.q_nb * Eigen::Vector3d(0.0, kin.speed_mps, 0.0);  // non-holonomic
      return s;
    }
    // sim/vehicle.h: the velocity follows the road (course, grade), the body
    // is turned by the sideslip and pitched by the suspension and vibration.
    const double a_lat = kin.speed_mps * kin.yaw_rate_radps;
    const Eigen::Vector3d vib = dyn.vibration() ? vibration.Evaluate(t_rel, kin.speed_mps)
                                                : Eigen::Vector3d::Zero();
    s.q_nb = AttitudeToQnb(kin.roll_rad + vib[0],
                           kin.pitch_rad + dyn.pitch_rad_per_mps2 * kin.accel_mps2 + vib[1],
                           kin.heading_rad + dyn.sideslip_rad_per_mps2 * a_lat);
    s.v_n = AttitudeToQnb(0.0, kin.pitch_rad, kin.heading_rad) *
                Eigen::Vector3d(0.0, kin.speed_mps, 0.0) +
            s.q_nb * Eigen::Vector3d(0.0, 0.0, vib[2]);
    return s;
  };

  truth.states[0] = state_at(0);
  truth.states[0].lla = options.start_lla;
  ImuIncrement<double> prev_inc;  // zero previous increment at the first step
  prev_inc.dt = 0.0;
  for (size_t k = 1; k <= n; ++k) {
    const NavState<double>& prev = truth.states[k - 1];
    NavState<double> cur = state_at(k);
    cur.lla = PropagatePosition<double>(prev.lla, prev.v_n, cur.v_n, dt);
    truth.states[k] = cur;
    const ImuIncrement<double> inc = InverseStrapdownStep(prev, prev_inc, cur, dt);
    ImuSample& imu = truth.ideal_imu[k - 1];
    imu.t = cur.t;
    imu.dt = dt;
    imu.dtheta = inc.dtheta;
    imu.dvel = inc.dvel;
    prev_inc = inc;
  }

  // w_nb_b from q_nb: Log(q_a^-1 q_b) / (t_b - t_a).
  truth.w_nb_b.resize(n + 1);
  for (size_t k = 0; k <= n; ++k) {
    const size_t a = k == 0 ? 0 : k - 1;
    const size_t b = k == n ? n : k + 1;
    const Eigen::Quaterniond q_ab = truth.states[a].q_nb.conjugate() * truth.states[b].q_nb;
    truth.w_nb_b[k] = QuaternionLog(q_ab) / (static_cast<double>(b - a) * dt);
  }
  return truth;
}

NavState<double> SimulatedTruth::Interpolate(double t_gps_s) const {
  size_t k;
  double a;
  Locate(states, imu_rate_hz, t_gps_s, &k, &a);
  if (a == 0.0) return states[k];
  if (a == 1.0) return states[k + 1];
  return InterpolateNavState(states[k], states[k + 1], t_gps_s);
}

Eigen::Vector3d SimulatedTruth::InterpolateRate(double t_gps_s) const {
  size_t k;
  double a;
  Locate(states, imu_rate_hz, t_gps_s, &k, &a);
  return w_nb_b[k] + a * (w_nb_b[k + 1] - w_nb_b[k]);
}

Trajectory TruthToTrajectory(const SimulatedTruth& truth, int decimation) {
  CHECK_GE(decimation, 1);
  Trajectory out;
  out.reserve(truth.states.size() / decimation + 2);
  for (size_t k = 0; k < truth.states.size(); ++k) {
    if (k % decimation != 0 && k + 1 != truth.states.size()) continue;
    TrajectoryPoint p;
    p.state = truth.states[k];
    // Standard deviations stay NaN ("unknown"): the truth is exact, but
    // readers require a positive std when one is given.
    p.source = SolutionSource::kReference;
    out.push_back(p);
  }
  return out;
}

}  // namespace bridgenav::sim
