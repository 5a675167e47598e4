#include "core/outages.h"

#include <algorithm>

namespace bridgenav {

bool IsValidFix(const GnssSample& s) {
  return s.quality != 0 && (s.num_satellites < 0 || s.num_satellites >= 4);
}

std::vector<TimeWindow> DetectOutages(const GnssData& gnss, double min_duration_s) {
  std::vector<double> t;
  for (const GnssSample& s : gnss.samples) {
    if (IsValidFix(s)) t.push_back(s.t);
  }
  std::vector<TimeWindow> out;
  if (t.size() < 2) return out;
  std::vector<double> dt(t.size() - 1);
  for (size_t i = 1; i < t.size(); ++i) dt[i - 1] = t[i] - t[i - 1];
  std::vector<double> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double nominal = sorted[sorted.size() / 2];
  for (size_t i = 0; i < dt.size(); ++i) {
    const TimeWindow w{t[i] + nominal, t[i + 1], /*label=*/""};
    if (dt[i] > 1.5 * nominal && w.duration() >= min_duration_s) out.push_back(w);
  }
  return out;
}

std::vector<TimeWindow> MergeOutages(const std::vector<TimeWindow>& scheduled,
                                     const std::vector<TimeWindow>& detected) {
  std::vector<TimeWindow> out = scheduled;
  for (const TimeWindow& d : detected) {
    const bool overlaps = std::any_of(scheduled.begin(), scheduled.end(), [&d](const TimeWindow& s) {
      return d.start < s.end && s.start < d.end;
    });
    if (!overlaps) out.push_back(d);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const TimeWindow& a, const TimeWindow& b) { return a.start < b.start; });
  return out;
}

}  // namespace bridgenav
