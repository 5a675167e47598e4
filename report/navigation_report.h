// The navigation part of `bridgenav report` (docs/report.md): one or more
// solutions against a reference, evaluated as `bridgenav evaluate` does
// (evaluation/alignment.h, metrics.h), drawn as a map in local ENU metres
// with the GNSS epochs and the outages, one zoomed map per outage, the
// horizontal error of each solution with its own 3-sigma band, per-outage
// bars with their table, heading / velocity / height errors, the position
// NEES against its chi-square band, and the filter internals of
// `run --debug_out` (NIS with gating decisions, FIS scales, bias
// estimates, smoother windows) where that directory is given.
#ifndef BRIDGENAV_REPORT_NAVIGATION_REPORT_H_
#define BRIDGENAV_REPORT_NAVIGATION_REPORT_H_

#include <string>
#include <vector>

#include "core/outages.h"
#include "core/status.h"
#include "core/types.h"
#include "evaluation/alignment.h"
#include "report/html_document.h"

namespace bridgenav::report {

struct ReportSolution {
  std::string name;       // legend label
  Trajectory trajectory;  // solution (strictly increasing time)
  std::string debug_dir;  // `run --debug_out` directory, "" = none
};

struct NavigationReportInput {
  std::vector<ReportSolution> solutions;
  Trajectory reference;  // >= 2 epochs; the map's origin is its first epoch
  std::string reference_name = "reference";
  GnssData gnss;                    // optional: dots on the maps
  std::vector<TimeWindow> outages;  // GPS time
  evaluation::AlignmentOptions alignment;
  // Zoomed maps: at most this many outages, each padded by
  // max(zoom_pad_min_s, zoom_pad_fraction x duration) on both sides.
  int max_zoom_panels = 24;
  double zoom_pad_min_s = 5.0;
  double zoom_pad_fraction = 0.25;
};

// Appends the navigation sections. Errors: no solution, a reference with
// fewer than two epochs, a solution with no epoch inside the reference's
// span (names it), unreadable or malformed debug files (file, line, field).
Status AppendNavigationSections(const NavigationReportInput& input, HtmlDocument* doc);

// The `run --debug_out` sections of one solution: NIS with the gate and the
// gate decisions, FIS mu / eta, bias estimates with 1-sigma (when the file
// has the bias columns) from gnss_epochs.csv, and the smoother windows from
// smoother_windows.csv; a file that is absent is skipped, one that does not
// read is an error. Times relative to t0 [s]; outages shaded.
Status AppendDebugSections(const std::string& name, const std::string& debug_dir, double t0,
                           const std::vector<TimeWindow>& outages, HtmlDocument* doc);

// 3-dof position NEES of an aligned epoch, NaN without positive finite std.
double PositionNees(const evaluation::AlignedEpoch& e);

}  // namespace bridgenav::report

#endif  // BRIDGENAV_REPORT_NAVIGATION_REPORT_H_
