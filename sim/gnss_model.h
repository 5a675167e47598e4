// u-blox-7-like GNSS receiver model (standalone fix). Per epoch and ENU axis:
//   e_pos = s(n_sat) (g + w),  g a 1GMP (sim/gauss_markov.h, stepped by the
//   epoch interval also through outages), w white,
//   e_vel = s(n_sat) w_v,      w_v white,
// with the satellite-count inflation s = inflation_4_sats for 4 satellites,
// inflation_5_sats for 5 and 1 for 6 or more; fewer than
// min_satellites_for_fix gives no epoch. Optional outliers (multipath jumps):
// with probability p per epoch a horizontal jump of outlier_magnitude_m in a
// random direction (and half of it vertically) is added for
// outlier_duration_s, not reflected in the reported std.
// Antenna (lever arm l_ba_b in body RFU):
//   r_ant = r + C_nb l  (ENU offset applied with OffsetLla),
//   v_ant = v + C_nb (w_nb_b x l)  (the transport-rate term, < 1e-5 m/s for
//   a 1 m arm, is neglected).
// Reported 1-sigma: pos_std = s sqrt(sigma_gm^2 + sigma_w^2), vel_std = s sigma_v.
#ifndef BRIDGENAV_SIM_GNSS_MODEL_H_
#define BRIDGENAV_SIM_GNSS_MODEL_H_

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/status.h"
#include "core/types.h"
#include "sim/truth.h"

namespace bridgenav::sim {

struct GnssErrorProfile {
  std::string name = "custom";
  double rate_hz = 1.0;
  Eigen::Vector3d gm_sigma_m = Eigen::Vector3d::Zero();     // ENU
  Eigen::Vector3d gm_tc_s = Eigen::Vector3d::Constant(60.0);
  Eigen::Vector3d white_sigma_m = Eigen::Vector3d::Zero();  // ENU
  Eigen::Vector3d vel_white_sigma_mps = Eigen::Vector3d::Zero();
  double outlier_probability = 0.0;  // per epoch
  double outlier_magnitude_m = 0.0;
  double outlier_duration_s = 0.0;
  Eigen::Vector3d lever_arm_b_m = Eigen::Vector3d::Zero();  // l_ba_b, RFU
  int min_satellites_for_fix = 4;
  double inflation_4_sats = 1.0;
  double inflation_5_sats = 1.0;
  // Opt-in partial fixes inside the outage windows (default off: the paper's
  // outage windows and the anchors of issue 7 are defined as no fix). Each
  // window is cut into blocks of outage_partial_fix_block_s; each block is,
  // with this probability, a stretch of 4-5 satellites with a degraded fix:
  // reported and actual errors scaled by inflation_4/5_sats x
  // outage_partial_fix_dop_factor (a DOP factor). sim/satellites.h.
  double outage_partial_fix_probability = 0.0;
  double outage_partial_fix_block_s = 10.0;
  double outage_partial_fix_dop_factor = 2.0;

  Status Validate(const std::string& file = "gnss_profile") const;
  // Inflation factor s(n) (n >= min_satellites_for_fix).
  double Inflation(int num_satellites) const;
};

// Documented default (data/profiles/ublox7_like.yaml holds the same values).
GnssErrorProfile Ublox7LikeProfile();
// No error, no lever arm, no inflation.
GnssErrorProfile ZeroGnssErrorProfile();

StatusOr<GnssErrorProfile> LoadGnssErrorProfile(const std::string& path);
std::string GnssErrorProfileToYaml(const GnssErrorProfile& profile);

// Epoch times t0 + i / rate covering the truth span.
std::vector<double> GnssEpochTimes(const SimulatedTruth& truth, double rate_hz);

struct GnssSimulation {
  GnssData data;  // epochs with a fix only
  // Every epoch (fix or not): time, satellites, and the position error
  // actually applied to the fixes (ENU, at the antenna) [m].
  std::vector<double> epoch_t;
  std::vector<int> num_satellites;
  std::vector<Eigen::Vector3d> pos_error_enu;
  int no_fix_epochs = 0;
  int outlier_epochs = 0;
  int degraded_fix_epochs = 0;  // partial fixes inside outages (opt-in)
};

// `num_satellites` aligned with `epoch_t` (SimulateSatelliteCounts).
// `degraded` (optional, aligned): epochs of a partial fix inside an outage
// (PartialFixesInOutages), whose errors are further scaled by
// outage_partial_fix_dop_factor.
GnssSimulation SimulateGnss(const SimulatedTruth& truth, const GnssErrorProfile& profile,
                            const std::vector<double>& epoch_t,
                            const std::vector<int>& num_satellites, uint64_t seed,
                            const std::vector<bool>* degraded = nullptr);

}  // namespace bridgenav::sim

#endif  // BRIDGENAV_SIM_GNSS_MODEL_H_
