#include "sim/satellites.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <glog/logging.h>

#include "sim/random.h"

namespace bridgenav::sim {

std::vector<int> SimulateSatelliteCounts(const std::vector<double>& t_s,
                                         const std::vector<TimeWindow>& outages,
                                         const SatelliteCountOptions& options,
                                         uint64_t seed) {
  CHECK_GE(options.open_sky_min, 6) << "open sky must give a normal (6+) fix";
  CHECK_GE(options.open_sky_max, options.open_sky_min);
  std::mt19937_64 rng = MakeStream(seed, /*stream=*/101);
  Uniform uniform(0.0, 1.0);
  int open_sky = (options.open_sky_min + options.open_sky_max + 1) / 2;
  std::vector<int> counts(t_s.size());
  for (size_t k = 0; k < t_s.size(); ++k) {
    const double t = t_s[k];
    // Open-sky random walk (runs at every epoch so it is continuous).
    if (uniform(rng) < options.open_sky_change_probability) {
      open_sky += uniform(rng) < 0.5 ? -1 : 1;
      open_sky = std::clamp(open_sky, options.open_sky_min, options.open_sky_max);
    }
    const double draw = uniform(rng);
    const TimeWindow* inside = nullptr;
    double edge_distance = std::numeric_limits<double>::infinity();
    for (const TimeWindow& w : outages) {
      if (w.Contains(t)) inside = &w;
      edge_distance =
          std::min({edge_distance, std::abs(t - w.start), std::abs(t - w.end)});
    }
    int n;
    if (inside != nullptr) {
      const double u = (t - inside->start) / inside->duration();
      if (u < 1.0 / 6.0 || u > 5.0 / 6.0) {
        n = 1 + static_cast<int>(draw * 3.0);  // 1..3
      } else {
        n = draw < 0.6 ? 0 : (draw < 0.8 ? 1 : (draw < 0.9 ? 2 : 3));
      }
      n = std::min(n, 3);
    } else if (edge_distance < options.edge_ramp_s) {
      n = draw < 0.5 ? 4 : 5;
    } else if (edge_distance < 2.0 * options.edge_ramp_s) {
      n = std::min(5 + static_cast<int>(draw * 3.0), 7);  // 5..7
    } else {
      n = open_sky;
    }
    counts[k] = n;
  }
  return counts;
}

std::vector<bool> PartialFixesInOutages(const std::vector<double>& t_s,
                                        const std::vector<TimeWindow>& outages,
                                        double probability, double block_s, uint64_t seed,
                                        std::vector<int>* counts) {
  CHECK_EQ(t_s.size(), counts->size());
  CHECK_GT(block_s, 0.0);
  std::vector<bool> degraded(t_s.size(), false);
  if (!(probability > 0.0)) return degraded;
  std::mt19937_64 rng_block = MakeStream(seed, /*stream=*/102);
  std::mt19937_64 rng_count = MakeStream(seed, /*stream=*/103);
  Uniform uniform(0.0, 1.0);
  for (const TimeWindow& w : outages) {
    const int blocks = static_cast<int>(std::ceil(w.duration() / block_s - 1e-9));
    for (int b = 0; b < blocks; ++b) {
      const bool on = uniform(rng_block) < probability;
      if (!on) continue;
      const double start = w.start + b * block_s;
      const double end = std::min(start + block_s, w.end);
      for (size_t k = 0; k < t_s.size(); ++k) {
        if (t_s[k] >= start && t_s[k] < end) {
          degraded[k] = true;
          (*counts)[k] = uniform(rng_count) < 0.5 ? 4 : 5;
        }
      }
    }
  }
  return degraded;
}

}  // namespace bridgenav::sim
