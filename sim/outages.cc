#include "sim/outages.h"

#include <sstream>

#include "core/io/yaml_util.h"
#include "sim/profile_yaml.h"

namespace bridgenav::sim {

Status OutageSchedule::Validate(const std::string& file) const {
  for (size_t i = 0; i < windows.size(); ++i) {
    const TimeWindow& w = windows[i];
    if (!(w.end > w.start)) {
      return DataError(file, 0, "outages[" + std::to_string(i) + "]",
                       "end_s must be greater than start_s");
    }
  }
  return Status::Ok();
}

std::vector<TimeWindow> AbsoluteWindows(const OutageSchedule& schedule, double first_epoch_t) {
  std::vector<TimeWindow> windows = schedule.windows;
  if (schedule.relative_to_first_epoch) {
    for (TimeWindow& w : windows) w.start += first_epoch_t, w.end += first_epoch_t;
  }
  return windows;
}

StatusOr<OutageReport> ApplyOutages(const OutageSchedule& schedule, GnssData* gnss) {
  BRIDGENAV_RETURN_IF_ERROR(schedule.Validate());
  OutageReport report;
  report.removed_per_window.assign(schedule.windows.size(), 0);
  if (gnss->samples.empty()) return report;
  const double offset = schedule.relative_to_first_epoch ? gnss->samples.front().t : 0.0;
  std::vector<GnssSample> kept;
  kept.reserve(gnss->samples.size());
  for (const GnssSample& s : gnss->samples) {
    bool removed = false;
    for (size_t i = 0; i < schedule.windows.size(); ++i) {
      if (schedule.windows[i].Contains(s.t - offset)) {
        ++report.removed_per_window[i];
        removed = true;
      }
    }
    if (removed) {
      ++report.removed;
    } else {
      kept.push_back(s);
    }
  }
  report.kept = static_cast<int>(kept.size());
  gnss->samples = std::move(kept);
  return report;
}

StatusOr<CutOutages> CutScheduledOutages(const std::string& schedule_file,
                                         double min_outage_s, GnssData* gnss) {
  CutOutages out;
  std::vector<TimeWindow> scheduled;
  if (!schedule_file.empty()) {
    BRIDGENAV_ASSIGN_OR_RETURN(const OutageSchedule schedule, LoadOutageSchedule(schedule_file));
    // Relative windows count from the first epoch of the record before the cut.
    scheduled =
        AbsoluteWindows(schedule, gnss->samples.empty() ? 0.0 : gnss->samples.front().t);
    BRIDGENAV_ASSIGN_OR_RETURN(out.report, ApplyOutages(schedule, gnss));
    out.cut = true;
    out.scheduled = schedule.windows.size();
  }
  out.outages = MergeOutages(scheduled, DetectOutages(*gnss, min_outage_s));
  return out;
}

StatusOr<OutageSchedule> LoadOutageSchedule(const std::string& path) {
  BRIDGENAV_ASSIGN_OR_RETURN(io::YamlMap m, io::LoadYamlMap(path));
  OutageSchedule schedule;
  BRIDGENAV_RETURN_IF_ERROR(
      m.GetOptional("relative_to_first_epoch", &schedule.relative_to_first_epoch));
  if (!m.Has("outages")) return m.Error("outages", "missing required key");
  const YAML::Node list = m.node()["outages"];
  if (!list.IsSequence()) return m.Error("outages", "expected a list of {start_s, end_s}");
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string ctx = "outages[" + std::to_string(i) + "]";
    if (!list[i].IsMap()) return DataError(path, list[i].Mark().line + 1, ctx, "expected a mapping");
    io::YamlMap w(list[i], path, ctx);
    TimeWindow win;
    BRIDGENAV_RETURN_IF_ERROR(w.Get("start_s", &win.start));
    BRIDGENAV_RETURN_IF_ERROR(w.Get("end_s", &win.end));
    BRIDGENAV_RETURN_IF_ERROR(w.GetOptional("label", &win.label));
    BRIDGENAV_RETURN_IF_ERROR(w.CheckNoUnknownKeys());
    if (!(win.end > win.start)) return w.Error("end_s", "must be greater than start_s");
    schedule.windows.push_back(win);
  }
  // Top-level keys: only the two above (YamlMap cannot mark a list consumed).
  for (const auto& kv : m.node()) {
    // A complex key ("? - {...}", a sequence or mapping) has no string form:
    // as<std::string>() would throw (found by fuzz_outage_schedule).
    if (!kv.first.IsScalar()) {
      return DataError(path, kv.first.Mark().line + 1, "outages", "a key must be a plain name");
    }
    const std::string key = kv.first.as<std::string>();
    if (key != "relative_to_first_epoch" && key != "outages") {
      return DataError(path, kv.first.Mark().line + 1, key, "unknown key");
    }
  }
  return schedule;
}

std::string OutageScheduleToYaml(const OutageSchedule& schedule) {
  std::ostringstream os;
  os << "relative_to_first_epoch: " << (schedule.relative_to_first_epoch ? "true" : "false")
     << "\noutages:\n";
  for (const TimeWindow& w : schedule.windows) {
    os << "  - {start_s: " << io::FormatSignificant(w.start, kNumberDigits)
       << ", end_s: " << io::FormatSignificant(w.end, kNumberDigits);
    if (!w.label.empty()) os << ", label: \"" << w.label << "\"";
    os << "}\n";
  }
  return os.str();
}

}  // namespace bridgenav::sim
