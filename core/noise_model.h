// Per-IMU stochastic sensor error model, the output of `bridgenav identify`
// and the input of the filters and the smoother: for each gyro and
// accelerometer axis a white-noise density, a first-order Gauss-Markov
// process (steady-state sigma, beta = 1/Tc; paper eqs. 10-13) and optional
// Allan-variance terms, with the identification method and wavelet LOD.
//
// Everything is SI inside. The YAML file stores SI values with unit suffixes
// (conventions.h, UNITS), one mapping per axis:
//
//   format: bridgenav_noise_model
//   version: 1
//   imu_name: micro_ibb
//   rate_hz: 200
//   gyro:
//     x:
//       white_noise_rad_per_s_per_sqrt_hz: 5.2e-4   # = ARW in rad/sqrt(s)
//       gm_sigma_rad_per_s: 1.7e-4                   # 1GMP steady-state std
//       gm_beta_per_s: 0.01                          # 1/Tc
//       bias_instability_rad_per_s: 2e-5             # optional (Allan B)
//       rate_random_walk_rad_per_s_per_sqrt_s: 1e-6  # optional (Allan K)
//       quantization_rad: 1e-6                       # optional (Allan Q)
//       method: burg                                 # how the GM terms were found
//       lod: 6                                       # wavelet LOD, 0 = none
//     y: ...
//     z: ...
//   accel:
//     x:
//       white_noise_mps2_per_sqrt_hz: ...            # = VRW in m/s/sqrt(s)
//       gm_sigma_mps2: ...
//       gm_beta_per_s: ...
//       bias_instability_mps2: ...                   # optional
//       random_walk_mps2_per_sqrt_s: ...             # optional (Allan K)
//       quantization_mps: ...                        # optional (Allan Q)
//       method: ...
//       lod: ...
//
// Reading is strict: unknown or missing keys, negative values and an
// inconsistent 1GMP are errors naming file:line:key.
#ifndef BRIDGENAV_CORE_NOISE_MODEL_H_
#define BRIDGENAV_CORE_NOISE_MODEL_H_

#include <array>
#include <optional>
#include <string>

#include "core/status.h"

namespace bridgenav {

// One sensor axis. Units: gyro in rad, rad/s; accelerometer in m/s, m/s^2.
struct AxisNoiseModel {
  // White-noise PSD^(1/2): gyro rad/s/sqrt(Hz) (= angle random walk N in
  // rad/sqrt(s)), accel m/s^2/sqrt(Hz) (= velocity random walk in m/s/sqrt(s)).
  // A sample at rate f has std white_noise_density * sqrt(f).
  double white_noise_density = 0.0;
  // 1GMP: steady-state std sigma (rad/s, m/s^2) and beta = 1/Tc (1/s).
  // sigma = 0 means no correlated term (then beta must be 0 too).
  double gm_sigma = 0.0;
  double gm_beta_per_s = 0.0;
  // Allan-variance terms (IEEE 952): bias instability B (rad/s, m/s^2), rate /
  // acceleration random walk K (rad/s/sqrt(s), m/s^2/sqrt(s)), quantisation
  // Q (rad, m/s).
  std::optional<double> bias_instability;
  std::optional<double> random_walk;
  std::optional<double> quantization;
  std::string method;  // e.g. "burg", "acf_lsq", "gm_white_ml", "allan"
  int lod = 0;         // wavelet level of decomposition used; 0 = none
};

struct ImuNoiseModel {
  std::string imu_name;
  double rate_hz = 0.0;
  std::array<AxisNoiseModel, 3> gyro;   // x, y, z (body RFU axes)
  std::array<AxisNoiseModel, 3> accel;  // x, y, z
};

// The YAML text of the model (doubles with 17 significant digits, so that
// reading it back gives the same values bit for bit).
std::string NoiseModelToYaml(const ImuNoiseModel& model);

// Writes the model atomically (core/io/atomic_file.h). Validates first.
Status WriteNoiseModel(const ImuNoiseModel& model, const std::string& path);

// Reads and validates a noise-model file.
StatusOr<ImuNoiseModel> ReadNoiseModel(const std::string& path);

// Consistency checks (non-negative terms, rate > 0, 1GMP sigma and beta both
// zero or both positive, lod >= 0). `context` prefixes the message.
Status ValidateNoiseModel(const ImuNoiseModel& model, const std::string& context = "");

}  // namespace bridgenav

#endif  // BRIDGENAV_CORE_NOISE_MODEL_H_
