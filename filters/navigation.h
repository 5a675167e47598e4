// One drive through the online filter: initialisation, IMU propagation, GNSS
// updates at every valid fix, and the output trajectory at IMU rate (or
// thinned), streamed to a callback (e.g. io::TrajectoryCsvWriter) with
// standard deviations from P. Shared by `bridgenav run` and the tests.
#ifndef BRIDGENAV_FILTERS_NAVIGATION_H_
#define BRIDGENAV_FILTERS_NAVIGATION_H_

#include <functional>
#include <vector>

#include "core/imu_source.h"
#include "core/run_config.h"
#include "core/status.h"
#include "core/types.h"
#include "filters/fis_adapter.h"
#include "filters/initialization.h"
#include "filters/ins_gnss_filter.h"

namespace bridgenav::filters {

// One GNSS epoch as the filter saw it (the --debug_out record).
struct GnssEpochRecord {
  const GnssSample* sample = nullptr;
  const UpdateReport* report = nullptr;
  FisAdapter::AxisVector mu;  // the R scales this update used (1 without FIS)
  double eta = 1.0;           // the Q scale (FIS eta; 1 without FIS)
  // The filter after the update (state, covariance, turn-on biases): the
  // outage smoother (estimation/) takes its window priors from here.
  const InsGnssFilter* filter = nullptr;
};

struct NavigationOptions {
  InsGnssFilterOptions filter;
  InitOptions init;
  ErrorStateMatrix P0 = ErrorStateMatrix::Identity();
  double output_interval_s = 0.0;  // 0 = every propagation step
  // FIS adaptation of R and Q (solution fs): per measurement kind (position
  // only, position + velocity) the FIS mu scales R; eta multiplies the
  // configured process_noise_scale. Updates the gate rejected do not enter
  // the innovation windows; a divergence reset empties them.
  bool use_fis = false;
  FisOptions fis;
  // Land-vehicle constraints (filters/constraints.h; none by default).
  ConstraintOptions constraints;
  // Odometer samples for the odo constraint (not owned; must outlive the
  // run; strictly increasing time).
  const std::vector<OdometerSample>* odometer = nullptr;
  // Called after every GNSS epoch offered to the filter (optional).
  std::function<Status(const GnssEpochRecord&)> on_gnss_epoch;
  // Called once with the initialised filter, before its first IMU step
  // (optional): the outage smoother's prior for an outage that starts
  // before the filter's first GNSS update.
  std::function<Status(const InsGnssFilter&)> on_start;
  // Called after every output point has gone to on_output, with the filter
  // at that point's time (optional): the outage smoother replaces its
  // estimate there by a window's end state (smoother.reinit_filter).
  std::function<Status(InsGnssFilter*)> after_output;
  // Records the filter's linear model for an RTS pass (not owned; null =
  // off; filters/rts_smoother.h).
  RtsRecorder* rts = nullptr;
};

struct NavigationSummary {
  Initialization init;
  InsGnssFilterStats filter;
  ImuPropagatorStats imu;
  int64_t outputs = 0;
  double final_eta = 1.0;     // FIS Q scale at the end (1 without FIS)
  int64_t fis_rejected = 0;   // epochs the FIS could not use
  ConstraintStats constraints;
  double t_start = 0.0, t_end = 0.0;
};

// Standard deviations of a trajectory point from P: position and velocity
// (ENU) from the diagonal; roll, pitch and heading from the attitude block
// rotated into the body frame (roll about body y, pitch about body x) and its
// Up component (heading).
void SetStdFromCovariance(const ErrorStateMatrix& P, TrajectoryPoint* point);

// The options of a run configuration (core/run_config.h) with its noise
// model, mapped into body axes through the mounting as the IMU data is
// (NoiseModelInBodyAxes, core/noise_model.h). Solutions: fs = SOEKF + 1GMP
// bias states + FIS; soekf = SOEKF with random-constant biases; soekf-gm =
// SOEKF + 1GMP; ekf = EKF + 1GMP; ekf-rw = EKF + random-walk biases (KF-GINS
// style).
StatusOr<NavigationOptions> NavigationOptionsFromConfig(const RunConfig& config,
                                                        const ImuNoiseModel& noise);

StatusOr<NavigationSummary> RunNavigation(
    const NavigationOptions& options, ImuSource* imu, const std::vector<GnssSample>& gnss,
    const Trajectory* reference, const std::function<Status(const TrajectoryPoint&)>& on_output);

}  // namespace bridgenav::filters

#endif  // BRIDGENAV_FILTERS_NAVIGATION_H_
