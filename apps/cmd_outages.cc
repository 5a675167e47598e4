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

int RunOutages() {
  if (FLAGS_gnss.empty() || FLAGS_schedule.empty() || FLAGS_out.empty()) {
    return Fail("outages", Status::Error("--gnss, --schedule and --out are required"));
  }
  StatusOr<sim::OutageSchedule> schedule = sim::LoadOutageSchedule(FLAGS_schedule);
  if (!schedule.ok()) return Fail("outages", schedule.status());
  StatusOr<GnssData> gnss = io::ReadGnssAnyFormat(FLAGS_gnss);
  if (!gnss.ok()) return Fail("outages", gnss.status());
  StatusOr<sim::OutageReport> report = sim::ApplyOutages(*schedule, &*gnss);
  if (!report.ok()) return Fail("outages", report.status());
  const Status s = io::WriteGnssCsv(FLAGS_out, gnss->samples);
  if (!s.ok()) return Fail("outages", s);
  for (size_t i = 0; i < schedule->windows.size(); ++i) {
    const TimeWindow& w = schedule->windows[i];
    std::cout << std::fixed << std::setprecision(3) << "outage " << i + 1 << " ["
              << w.start << ", " << w.end << ") " << w.label << ": "
              << report->removed_per_window[i] << " epochs removed\n";
  }
  std::cout << report->removed << " epochs removed, " << report->kept << " kept -> " << FLAGS_out
            << "\n";
  return 0;
}

BRIDGENAV_SUBCOMMAND(Subcommand{
    "outages",
    "cut GNSS epochs of any record (simulated or real) by an outage schedule",
    "bridgenav outages --gnss in.csv|in.pos|in.nmea --schedule outages.yaml --out out.csv",
    "cmd_outages.cc", &RunOutages, {"gnss", "out"}});

}  // namespace
}  // namespace bridgenav::apps
