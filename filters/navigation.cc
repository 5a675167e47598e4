#include "filters/navigation.h"

#include <cmath>

#include <glog/logging.h>

#include "core/outages.h"
#include "core/sensor_setup.h"

namespace bridgenav::filters {

void SetStdFromCovariance(const ErrorStateMatrix& P, TrajectoryPoint* p) {
  for (int i = 0; i < 3; ++i) {
    p->pos_std[i] = std::sqrt(P(kPos + i, kPos + i));
    p->vel_std[i] = std::sqrt(P(kVel + i, kVel + i));
  }
  const Eigen::Matrix3d C_bn = p->state.q_nb.conjugate().toRotationMatrix();
  const Eigen::Matrix3d P_att_b = C_bn * P.block<3, 3>(kAtt, kAtt) * C_bn.transpose();
  p->att_std = Eigen::Vector3d(std::sqrt(P_att_b(1, 1)), std::sqrt(P_att_b(0, 0)),
                               std::sqrt(P(kAtt + 2, kAtt + 2)));
}

StatusOr<NavigationOptions> NavigationOptionsFromConfig(const RunConfig& c,
                                                        const ImuNoiseModel& noise) {
  NavigationOptions o;
  switch (c.filter.solution) {
    case Solution::kEkf:
      o.filter.bias_model = BiasModel::kGaussMarkov;
      break;
    case Solution::kEkfRw:
      o.filter.bias_model = BiasModel::kRandomWalk;
      break;
    default:
      return Status::Error(std::string("field 'filter.solution': '") + ToString(c.filter.solution) +
                           "' needs the SOEKF / FIS, which are not in this build yet; "
                           "available: ekf, ekf-rw");
  }
  const SensorSetup sensor = MakeSensorSetup(c.sensor);
  // The data is rotated into the body frame (MountedImuSource): so is the model.
  BRIDGENAV_ASSIGN_OR_RETURN(o.filter.noise, NoiseModelInBodyAxes(noise, sensor.C_bs));
  o.filter.lever_arm_b_m = sensor.l_ba_b;
  o.filter.gnss_std.position_std_m = c.gnss.position_std_m;
  o.filter.gnss_std.vertical_std_ratio = c.gnss.vertical_std_ratio;
  o.filter.gnss_std.velocity_std_mps = c.gnss.velocity_std_mps;
  if (c.gnss.position_std_source == GnssStdSource::kHdop) {
    o.filter.gnss_std.hdop_uere_m = c.gnss.uere_m;
  }
  o.filter.gating_probability = c.filter.gating_probability;
  o.filter.covariance_interval_s = c.filter.covariance_interval_s;
  o.filter.process_noise_scale = c.noise.process_noise_scale;
  o.filter.divergence_nis_threshold = c.filter.divergence_nis_threshold;
  o.filter.divergence_count = c.filter.divergence_count;
  BRIDGENAV_RETURN_IF_ERROR(o.filter.Validate());
  switch (c.init.mode) {
    case InitMode::kAuto: o.init.method = InitMethod::kAuto; break;
    case InitMode::kStatic: o.init.method = InitMethod::kStatic; break;
    case InitMode::kMoving: o.init.method = InitMethod::kMoving; break;
    case InitMode::kReference: o.init.method = InitMethod::kReference; break;
  }
  o.init.static_duration_s = c.init.static_duration_s;
  o.init.min_speed_mps = c.init.min_speed_mps;
  o.init.lever_arm_b_m = sensor.l_ba_b;
  o.P0 = InitialCovariance(sensor);
  o.output_interval_s = c.output.rate_hz > 0.0 ? 1.0 / c.output.rate_hz : 0.0;
  return o;
}

StatusOr<NavigationSummary> RunNavigation(
    const NavigationOptions& options, ImuSource* imu, const std::vector<GnssSample>& gnss,
    const Trajectory* reference, const std::function<Status(const TrajectoryPoint&)>& on_output) {
  NavigationSummary summary;
  BRIDGENAV_ASSIGN_OR_RETURN(summary.init, Initialize(options.init, imu, gnss, reference));
  LOG(INFO) << "init: " << summary.init.description;
  InsGnssFilter filter(options.filter, summary.init.state, options.P0, imu);
  summary.t_start = filter.state().t;
  double last_output_t = -1e300;
  auto emit = [&](bool force) -> Status {
    const double t = filter.state().t;
    if (!force && t < last_output_t + options.output_interval_s - 1e-9) return Status::Ok();
    TrajectoryPoint p;
    p.state = filter.state();
    p.source = SolutionSource::kFilter;
    SetStdFromCovariance(filter.covariance(), &p);
    last_output_t = t;
    ++summary.outputs;
    return on_output(p);
  };
  BRIDGENAV_RETURN_IF_ERROR(emit(true));
  size_t next = 0;
  bool more = true;
  while (more) {
    while (next < gnss.size() && (gnss[next].t <= filter.state().t + 1e-9 ||
                                  !IsValidFix(gnss[next]))) {
      ++next;
    }
    const double t_limit = next < gnss.size() ? gnss[next].t : 1e300;
    BRIDGENAV_ASSIGN_OR_RETURN(more, filter.StepUntil(t_limit));
    if (!more) break;
    const bool at_fix = next < gnss.size() && std::abs(filter.state().t - t_limit) < 1e-9;
    if (at_fix) filter.Update(gnss[next]);
    BRIDGENAV_RETURN_IF_ERROR(emit(false));
  }
  if (last_output_t < filter.state().t) BRIDGENAV_RETURN_IF_ERROR(emit(true));
  summary.filter = filter.stats();
  summary.imu = filter.imu_stats();
  summary.t_end = filter.state().t;
  return summary;
}

}  // namespace bridgenav::filters
