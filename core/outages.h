// GNSS outages: time windows without a valid fix. Shared by the filters (no
// update), the smoother (one window per outage), the evaluation (per-outage
// metrics) and the simulator (scheduled outages, sim/outages.h).
#ifndef BRIDGENAV_CORE_OUTAGES_H_
#define BRIDGENAV_CORE_OUTAGES_H_

#include <string>
#include <vector>

#include "core/types.h"

namespace bridgenav {

// Half-open window [start, end) [s]: GPS seconds, or seconds after a
// reference epoch where the owner says so (e.g. the simulator's scenarios
// and relative outage schedules).
struct TimeWindow {
  double start = 0.0;
  double end = 0.0;
  std::string label;  // optional name ("#1 tunnel"); empty for detected outages
  double duration() const { return end - start; }
  bool Contains(double t) const { return t >= start && t < end; }
};

// A fix is valid when its quality is not 0 ("no fix") and, when the number of
// satellites is known, at least 4 satellites were used.
bool IsValidFix(const GnssSample& s);

// The shortest GNSS gap the commands detect as an outage (run, evaluate,
// compare) [s].
inline constexpr double kMinOutageDurationS = 5.0;

// Outages of at least `min_duration_s`: from the first missing epoch (last
// valid fix + nominal interval, the median spacing of valid fixes) to the
// next valid fix. A gap shorter than min_duration_s is a drop-out, not an
// outage.
std::vector<TimeWindow> DetectOutages(const GnssData& gnss, double min_duration_s);

// The scheduled windows (cut on purpose, e.g. `run --outages`) and the
// detected ones that overlap none of them (the record's own outages), in
// increasing start time (ties: scheduled first).
std::vector<TimeWindow> MergeOutages(const std::vector<TimeWindow>& scheduled,
                                     const std::vector<TimeWindow>& detected);

}  // namespace bridgenav

#endif  // BRIDGENAV_CORE_OUTAGES_H_
