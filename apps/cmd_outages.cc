// bridgenav outages: cut GNSS epochs of any record (simulated or real) by an
// outage schedule (sim/outages.h, docs/simulator.md). Thin.
#include <iomanip>
#include <iostream>
#include <string>

#include <gflags/gflags.h>

#include "apps/common_flags.h"
#include "apps/subcommand.h"
#include "core/io/readers.h"
#include "sim/outages.h"

DEFINE_string(schedule, "", "Outage schedule YAML (see docs/simulator.md)");

namespace bridgenav::apps {
namespace {

Status Outages() {
  if (FLAGS_gnss.empty() || FLAGS_schedule.empty() || FLAGS_out.empty()) {
    return Status::Error("--gnss, --schedule and --out are required");
  }
  BRIDGENAV_ASSIGN_OR_RETURN(const sim::OutageSchedule schedule,
                             sim::LoadOutageSchedule(FLAGS_schedule));
  BRIDGENAV_ASSIGN_OR_RETURN(GnssData gnss,
                             io::ReadGnssAnyFormat(FLAGS_gnss, FlagInputLog()));
  BRIDGENAV_ASSIGN_OR_RETURN(const sim::OutageReport report, sim::ApplyOutages(schedule, &gnss));
  BRIDGENAV_RETURN_IF_ERROR(io::WriteGnssCsv(FLAGS_out, gnss.samples));
  for (size_t i = 0; i < schedule.windows.size(); ++i) {
    const TimeWindow& w = schedule.windows[i];
    std::cout << std::fixed << std::setprecision(3) << "outage " << i + 1 << " ["
              << w.start << ", " << w.end << ") " << w.label << ": "
              << report.removed_per_window[i] << " epochs removed\n";
  }
  std::cout << report.removed << " epochs removed, " << report.kept << " kept -> " << FLAGS_out
            << "\n";
  return Status::Ok();
}

int RunOutages() { return ExitCode("outages", Outages()); }

BRIDGENAV_SUBCOMMAND(Subcommand{
    "outages",
    "cut GNSS epochs of any record (simulated or real) by an outage schedule",
    "bridgenav outages --gnss in.csv|in.pos|in.nmea --schedule outages.yaml --out "
    "out.csv",
    "cmd_outages.cc",
    &RunOutages,
    {"gnss", "out", "strict_input"}});

}  // namespace
}  // namespace bridgenav::apps
