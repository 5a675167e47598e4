// GNSS outage schedules and their injection into any GNSS record (simulated
// or real): every epoch with start <= t < end of a window is removed.
#ifndef BRIDGENAV_SIM_OUTAGES_H_
#define BRIDGENAV_SIM_OUTAGES_H_

#include <string>
#include <vector>

#include "core/outages.h"
#include "core/status.h"
#include "core/types.h"

namespace bridgenav::sim {

struct OutageSchedule {
  // true: window times are seconds after the first GNSS epoch of the record;
  // false: absolute GPS time [s]. The file keys are start_s and end_s.
  bool relative_to_first_epoch = true;
  std::vector<TimeWindow> windows;

  // end > start for every window (file names the source in errors).
  Status Validate(const std::string& file = "outage schedule") const;
};

struct OutageReport {
  std::vector<int> removed_per_window;  // same order as the schedule
  int removed = 0;  // epochs removed (an epoch in two windows counts once)
  int kept = 0;
};

// The schedule's windows in GPS time: relative windows are shifted by
// `first_epoch_t`, the first GNSS epoch of the record the schedule applies to
// (before any epoch is cut); absolute windows are returned as they are.
std::vector<TimeWindow> AbsoluteWindows(const OutageSchedule& schedule, double first_epoch_t);

// Removes the scheduled epochs from *gnss in place.
StatusOr<OutageReport> ApplyOutages(const OutageSchedule& schedule, GnssData* gnss);

// The GNSS input of a run with an optional outage schedule file (`run
// --outages`, `compare --outages`): the schedule's epochs are removed from
// *gnss ("" = no schedule), and the outage windows in GPS time are the
// schedule's plus the record's own gaps of at least min_outage_s outside them
// (MergeOutages). Errors of the schedule file name file, line and key.
struct CutOutages {
  std::vector<TimeWindow> outages;
  bool cut = false;      // a schedule was applied
  size_t scheduled = 0;  // its windows
  OutageReport report;   // what it removed
};
StatusOr<CutOutages> CutScheduledOutages(const std::string& schedule_file,
                                         double min_outage_s, GnssData* gnss);

// YAML:
//   relative_to_first_epoch: true      # optional, default true
//   outages:
//     - {start_s: 120, end_s: 150, label: tunnel}   # label optional
// Strict: unknown keys are errors.
StatusOr<OutageSchedule> LoadOutageSchedule(const std::string& path);
std::string OutageScheduleToYaml(const OutageSchedule& schedule);

}  // namespace bridgenav::sim

#endif  // BRIDGENAV_SIM_OUTAGES_H_
