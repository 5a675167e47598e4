#include "filters/initialization.h"

#include <cmath>

#include "core/earth.h"
#include "core/outages.h"
#include "core/rotation.h"
#include "core/time.h"
#include "core/units.h"
#include "filters/gnss_measurement.h"

namespace bridgenav::filters {
namespace {

// The first valid fix at or after t faster than min_speed.
const GnssSample* FirstMovingFix(const std::vector<GnssSample>& gnss, double t,
                                 double min_speed) {
  for (const GnssSample& g : gnss) {
    if (g.t < t || !IsValidFix(g) || !g.has_velocity) continue;
    if (g.v_n.head<2>().norm() >= min_speed) return &g;
  }
  return nullptr;
}

// IMU state at a GNSS fix: position moved from the antenna by the lever arm.
NavState<double> StateAtFix(const GnssSample& g, const Eigen::Quaterniond& q_nb,
                            const Eigen::Vector3d& lever) {
  NavState<double> x;
  x.t = g.t;
  x.q_nb = q_nb;
  x.lla = ImuPositionFromAntenna(g.lla, q_nb, lever);
  x.v_n = g.v_n;
  return x;
}

}  // namespace

void LevelFromSpecificForce(const Eigen::Vector3d& f, double* roll, double* pitch) {
  *pitch = std::atan2(f.y(), std::hypot(f.x(), f.z()));
  *roll = std::atan2(-f.x(), f.z());
}

StatusOr<StaticAlignment> AlignStatic(ImuSource* imu, double duration_s) {
  StaticAlignment a;
  ImuSample s;
  double sum_f2 = 0.0, sum_fn = 0.0, total_dt = 0.0;
  Eigen::Vector3d sum_w = Eigen::Vector3d::Zero(), sum_w2 = Eigen::Vector3d::Zero();
  while (true) {
    BRIDGENAV_ASSIGN_OR_RETURN(const bool more, imu->Next(&s));
    if (!more) break;
    if (a.samples == 0) a.t_start = s.t - s.dt;
    a.mean_rate += s.dtheta;
    a.mean_force += s.dvel;
    const double fn = s.dvel.norm() / s.dt;
    const Eigen::Vector3d w = s.dtheta / s.dt;
    sum_w += w;
    sum_w2 += w.cwiseAbs2();
    sum_fn += fn;
    sum_f2 += fn * fn;
    total_dt += s.dt;
    ++a.samples;
    a.t_end = s.t;
    if (s.t - a.t_start >= duration_s) break;
  }
  if (a.samples < 10 || total_dt <= 0.0) {
    return Status::Error("static alignment: fewer than 10 IMU samples in the first " +
                         std::to_string(duration_s) + " s");
  }
  a.mean_rate /= total_dt;
  a.mean_force /= total_dt;
  const double mean_fn = sum_fn / a.samples;
  const double n = static_cast<double>(a.samples);
  a.mean_rate_std =
      ((sum_w2 / n - (sum_w / n).cwiseAbs2()).cwiseMax(0.0) / n).cwiseSqrt();
  a.force_norm_std = std::sqrt(std::max(0.0, sum_f2 / a.samples - mean_fn * mean_fn));
  LevelFromSpecificForce(a.mean_force, &a.roll, &a.pitch);
  a.at_rest = a.force_norm_std < 0.5 && a.mean_rate.norm() < DegToRad(1.0);
  return a;
}

StatusOr<Initialization> Initialize(const InitOptions& o, ImuSource* imu,
                                    const std::vector<GnssSample>& gnss,
                                    const Trajectory* reference) {
  Initialization init;
  if (o.method == InitMethod::kReference) {
    if (reference == nullptr || reference->empty()) {
      return Status::Error("init reference: a reference trajectory is required");
    }
    ImuSample first;
    BRIDGENAV_ASSIGN_OR_RETURN(const bool any, imu->Next(&first));
    if (!any) return Status::Error("init reference: no IMU data");
    // The first sample is consumed here: start at or after its end, so the
    // propagator sees no missing interval.
    for (const TrajectoryPoint& p : *reference) {
      if (p.state.t < first.t - 1e-6) continue;
      if (!p.has_attitude) return Status::Error("init reference: the reference has no attitude");
      init.state = p.state;
      init.state.bg.setZero();
      init.state.ba.setZero();
      init.method_used = InitMethod::kReference;
      init.description = "reference state at " + FormatGpst(p.state.t);
      return init;
    }
    return Status::Error("init reference: the reference ends before the IMU starts");
  }
  StaticAlignment a;
  if (o.method != InitMethod::kMoving) {
    BRIDGENAV_ASSIGN_OR_RETURN(a, AlignStatic(imu, o.static_duration_s));
    if (o.method == InitMethod::kStatic && !a.at_rest) {
      return Status::Error("init static: the first " + std::to_string(o.static_duration_s) +
                           " s are not at rest (specific-force norm std " +
                           std::to_string(a.force_norm_std) + " m/s^2, mean rate " +
                           std::to_string(RadToDeg(a.mean_rate.norm())) +
                           " deg/s); use init moving");
    }
  }
  const bool use_static = o.method == InitMethod::kStatic || (o.method == InitMethod::kAuto && a.at_rest);
  // After an alignment window the IMU samples before its end are consumed.
  const double t_min = o.method == InitMethod::kMoving ? -1e300 : a.t_end;
  const GnssSample* g = FirstMovingFix(gnss, t_min, o.min_speed_mps);
  if (g == nullptr) {
    return Status::Error("init: no GNSS fix with velocity faster than " +
                         std::to_string(o.min_speed_mps) + " m/s");
  }
  const double heading = std::atan2(g->v_n.x(), g->v_n.y());
  if (use_static) {
    const Eigen::Quaterniond q_nb = AttitudeToQnb(a.roll, a.pitch, heading);
    init.state = StateAtFix(*g, q_nb, o.lever_arm_b_m);
    // The gyro senses the Earth rate at rest: bias = mean rate - C_bn w_ie.
    init.state.bg = a.mean_rate - q_nb.conjugate() * EarthRateEnu(init.state.lla.x());
    init.method_used = InitMethod::kStatic;
    init.static_duration_s = a.t_end - a.t_start;
    init.mean_rate_std = a.mean_rate_std;
    char buf[200];
    std::snprintf(buf, sizeof(buf),
                  "static alignment over %.1f s (roll %.2f, pitch %.2f deg, gyro bias %.3f "
                  "deg/s), heading %.2f deg from the GNSS course at %s",
                  a.t_end - a.t_start, RadToDeg(a.roll), RadToDeg(a.pitch),
                  RadToDeg(init.state.bg.norm()), RadToDeg(heading), FormatGpst(g->t).c_str());
    init.description = buf;
  } else {
    const double pitch = std::atan2(g->v_n.z(), g->v_n.head<2>().norm());
    init.state = StateAtFix(*g, AttitudeToQnb(0.0, pitch, heading), o.lever_arm_b_m);
    init.method_used = InitMethod::kMoving;
    init.description = "moving start: heading " + std::to_string(RadToDeg(heading)) +
                       " deg from the GNSS course at " + FormatGpst(g->t);
  }
  return init;
}

}  // namespace bridgenav::filters
