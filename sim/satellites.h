// Visible-satellite count per GNSS epoch, shaped like the paper's Figs. 10
// and 14: open sky 7-11 satellites (slow random walk), a drop to 5-7 and
// then 4-5 satellites over the `edge_ramp_s` before an outage (and the
// mirror image after it), and fewer than 4 inside every outage window: 1-3
// satellites in its first and last sixth, mostly none in the middle two
// thirds (the tunnel of Fig. 10(a) had "no satellite for about two-thirds of
// the duration"). Fewer than 4 satellites = no fix, which is how the
// simulated outages happen; 4-5 satellites inflate the GNSS error.
#ifndef BRIDGENAV_SIM_SATELLITES_H_
#define BRIDGENAV_SIM_SATELLITES_H_

#include <cstdint>
#include <vector>

#include "sim/outages.h"

namespace bridgenav::sim {

struct SatelliteCountOptions {
  int open_sky_min = 7;
  int open_sky_max = 11;
  double edge_ramp_s = 8.0;  // 4-5 satellites within this distance of an outage edge
  // Probability per epoch that the open-sky count moves by +-1.
  double open_sky_change_probability = 0.05;
};

// Count at each time of `t_s`; windows and times in the same time base.
std::vector<int> SimulateSatelliteCounts(const std::vector<double>& t_s,
                                         const std::vector<TimeWindow>& outages,
                                         const SatelliteCountOptions& options,
                                         uint64_t seed);

// Opt-in partial fixes inside outages (GnssErrorProfile::
// outage_partial_fix_*): every window is cut into consecutive blocks of
// block_s (the last one shorter); each block is degraded with probability p
// (one draw per block of every window, in order, from its own stream), and
// its epochs get 4 or 5 satellites (equally likely) instead of 0-3. Returns
// the degraded flag per epoch; *counts is modified in place. p = 0 changes
// nothing.
std::vector<bool> PartialFixesInOutages(const std::vector<double>& t_s,
                                        const std::vector<TimeWindow>& outages,
                                        double probability, double block_s, uint64_t seed,
                                        std::vector<int>* counts);

}  // namespace bridgenav::sim

#endif  // BRIDGENAV_SIM_SATELLITES_H_
