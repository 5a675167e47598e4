// The navigation run with a smoother backend (SPEC section 5, "Modes"):
//
// kFilter: filters::RunNavigation as it is.
//
// kOutageSmoother (online with smoothing fallback): the online filter runs
// through the drive and its output stands, except over GNSS outages. An
// outage is a gap of more than min_outage_s between consecutive valid fixes
// the filter was given. Once GNSS has been back for t_post_s, one window
// (estimation/window_smoother.h) from the filter's epoch t_pre_s before the
// outage to t_post_s after it is solved, and its refined trajectory replaces
// the filter's output over (last fix before the outage, window end]:
// `source` reads `smoother` there. When the solve fails, does not converge
// or fits the GNSS worse than the filter, the filter's segment is kept and
// marked `filter-fallback`, and the reason goes to the window's report.
// Outages that start before a pending window ends join it. Output is
// therefore delayed: by up to min_outage_s normally, and until t_post_s after
// an outage. Memory holds the IMU samples, filter epochs and output points
// since t_pre_s before the pending outage only (flat in the drive length).
//
// kFullSmoother (offline refinement): the filter runs first, then one
// window over the whole drive, from the first GNSS epoch to the end of the
// IMU data, with the same factors; its trajectory replaces the filter's
// after the first epoch (all of it marked `filter-fallback` if the solve
// fails). Holds the drive in memory.
//
// kRts (the baseline): the filter with a Rauch-Tung-Striebel pass over its
// own linear model (filters/rts_smoother.h); every point after the start is
// the pass's. Holds the drive in memory.
#ifndef BRIDGENAV_ESTIMATION_SMOOTHED_NAVIGATION_H_
#define BRIDGENAV_ESTIMATION_SMOOTHED_NAVIGATION_H_

#include <functional>
#include <vector>

#include "core/imu_source.h"
#include "core/run_config.h"
#include "core/status.h"
#include "core/types.h"
#include "estimation/window_smoother.h"
#include "filters/navigation.h"

namespace bridgenav::estimation {

struct SmoothedNavigationOptions {
  filters::NavigationOptions nav;
  SmootherOptions smoother;
  Backend backend = Backend::kOutageSmoother;
  double t_pre_s = 30.0;
  double t_post_s = 30.0;
  double min_outage_s = 3.0;
  // kOutageSmoother: after a window that replaced the filter's segment, the
  // filter continues from the window's end state (ReplaceEstimate: the
  // navigation state, biases and GNSS error estimate; its P stays). The
  // window then ends at the filter's time (the output point that triggered
  // it). Off by default: docs/smoother.md, "Re-initialising the filter".
  bool reinit_filter = false;
  // Called after every window with its result (summary files, logs).
  std::function<Status(const WindowResult&)> on_window;
};

struct SmoothedNavigationSummary {
  filters::NavigationSummary nav;
  int windows = 0;    // windows solved
  int smoothed = 0;   // windows whose trajectory replaced the filter's
  int fallbacks = 0;  // windows where the filter's segment was kept
  double solve_time_s = 0.0;  // total of the windows' total_time_s
  int64_t smoothed_points = 0, fallback_points = 0;
  int reinits = 0;  // kOutageSmoother with reinit_filter: filter re-initialisations
  // kRts: the pass's nodes and its restarts at filter re-initialisations.
  int64_t rts_nodes = 0;
  int rts_restarts = 0;
};

// The smoother's options for a navigation run: the filter's noise model,
// lever arm, GNSS sigmas and process-noise scale, the bias model of the
// filter's solution (1GMP for fs, soekf-gm, ekf; random walk for ekf-rw;
// constants for soekf), and the run configuration's smoother section.
SmoothedNavigationOptions SmoothedOptionsFromConfig(const RunConfig& config,
                                                    const filters::NavigationOptions& nav);

// The window's view of the filter at one GNSS epoch (after its update).
// The filter's initial state as a window's first epoch (no fix: used = false).
FilterEpoch MakeStartEpoch(const filters::InsGnssFilter& filter);

FilterEpoch MakeFilterEpoch(const filters::GnssEpochRecord& record,
                            const SmootherOptions& options);

StatusOr<SmoothedNavigationSummary> RunSmoothedNavigation(
    const SmoothedNavigationOptions& options, ImuSource* imu, const std::vector<GnssSample>& gnss,
    const Trajectory* reference, const std::function<Status(const TrajectoryPoint&)>& on_output);

}  // namespace bridgenav::estimation

#endif  // BRIDGENAV_ESTIMATION_SMOOTHED_NAVIGATION_H_
