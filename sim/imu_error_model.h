// "micro-iBB-like" MEMS IMU error model (LSM303DLHC accelerometer + L3GD20
// gyro at 200 Hz, the paper's sensor), usable on any ideal IMU record
// (simulated trajectory or a static log). Per axis i of each triad, with the
// true rate/specific force x (gyro rad/s, accel m/s^2) over interval k:
//
//   y_k = (I + diag(s) + M) x_k + b_on + b1_k + b2_k + n_k
//   b_on       turn-on bias, drawn once: uniform in [-b_max, b_max] or
//              normal with sigma = b_max / 3 clipped to +-b_max
//   b1, b2     two independent 1GMP per axis (sim/gauss_markov.h): b1 with
//              the long correlation times of the paper's Table 2 (ACF
//              column), b2 a shorter coloured component, so the bias ACF is
//              a sum of two exponentials and not a pure 1GMP
//   n_k        white noise of density N: in increment form
//              std(n_k dt) = N sqrt(dt) (N in unit/sqrt(s) = unit/sqrt(Hz))
//   s, M       optional scale factor and misalignment (small angles,
//              off-diagonal)
// The increment y_k dt is then quantised with the rate LSB q: "accumulated"
// (default) rounds the running sum like an integrating sensor, carrying the
// residual, so the summed increments never drift from the truth by more than
// q dt/2; "rounding" rounds each sample independently; "none" skips it.
// The biases are constant over one interval and step afterwards (dt of each
// sample, so irregular records are handled).
#ifndef BRIDGENAV_SIM_IMU_ERROR_MODEL_H_
#define BRIDGENAV_SIM_IMU_ERROR_MODEL_H_

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/noise_model.h"
#include "core/status.h"
#include "core/types.h"
#include "sim/vehicle.h"

namespace bridgenav::sim {

enum class QuantizationMode { kNone, kRounding, kAccumulated };
enum class TurnOnBiasDistribution { kUniform, kNormal };

// Errors of one sensor triad, SI: gyro rad/s, accel m/s^2.
struct TriadErrorParams {
  double white_noise = 0.0;      // density [unit/sqrt(Hz)]
  double quantization_lsb = 0.0; // [unit] per LSB, 0 = none
  double turn_on_bias_max = 0.0; // [unit]
  Eigen::Vector3d gm_sigma = Eigen::Vector3d::Zero();    // [unit]
  Eigen::Vector3d gm_tc_s = Eigen::Vector3d::Ones();     // [s]
  Eigen::Vector3d gm2_sigma = Eigen::Vector3d::Zero();   // [unit]
  Eigen::Vector3d gm2_tc_s = Eigen::Vector3d::Ones();    // [s]
  Eigen::Vector3d scale_factor = Eigen::Vector3d::Zero();  // [-]
  // Off-diagonal small angles [rad]: m_xy, m_xz, m_yx, m_yz, m_zx, m_zy.
  Eigen::Matrix<double, 6, 1> misalignment = Eigen::Matrix<double, 6, 1>::Zero();

  // I + diag(s) + M.
  Eigen::Matrix3d SensitivityMatrix() const;
};

struct ImuErrorProfile {
  std::string name = "custom";
  double sample_rate_hz = 200.0;
  QuantizationMode quantization_mode = QuantizationMode::kAccumulated;
  TurnOnBiasDistribution turn_on_bias_distribution = TurnOnBiasDistribution::kUniform;
  TriadErrorParams gyro;
  TriadErrorParams accel;
  // The vehicle and its other sensors (sim/vehicle.h; YAML sections
  // `vehicle:` and `odometer:`): optional truth dynamics, all off by default,
  // and the wheel-speed sensor (off when the section is absent).
  VehicleDynamics vehicle;
  OdometerProfile odometer;

  // Error naming the field for an invalid value (negative sigma, Tc <= 0, ...).
  Status Validate(const std::string& file = "imu_profile") const;
};

// The documented default (data/profiles/micro_ibb_like.yaml holds the same
// values; a test keeps them equal).
ImuErrorProfile MicroIbbLikeProfile();
// All errors off (ideal IMU).
ImuErrorProfile ZeroImuErrorProfile();

// The true stochastic model of a profile as a noise-model file
// (core/noise_model.h), the one documented conversion from the simulator's
// units (correlation times, per-triad white noise, two coloured components)
// to the filters' (beta = 1/Tc, SI, one 1GMP per axis):
//   white_noise_density = white noise of the triad;
//   the two 1GMP components b1 + b2 become the one 1GMP that keeps their
//   total variance and their zero-frequency PSD (the area of the ACF, which
//   sets how the integrated bias grows over long outages):
//     sigma^2 = s1^2 + s2^2,  Tc = (s1^2 Tc1 + s2^2 Tc2) / sigma^2;
//   quantisation Q = LSB * dt / sqrt(12) (IEEE 952 angle / velocity
//   quantisation; informative, Allan term);
//   method "truth_moment_matched", lod 0, rate = the profile's rate.
// The turn-on bias is not a stochastic term: it belongs to the initial
// covariance (TurnOnBiasSigma, core/sensor_setup.h).
ImuNoiseModel TrueNoiseModel(const ImuErrorProfile& profile);
// The same with both coloured components as they are, for the filters'
// second 1GMP states (filter.second_gm_states): on an axis with two, the
// one of larger variance is the used 1GMP (sigma, beta = 1/Tc) and the
// other its second_gm; method "truth_two_components". Axes with one
// component are TrueNoiseModel's. (noise_model_true_2gm.yaml)
ImuNoiseModel TrueNoiseModelTwoComponents(const ImuErrorProfile& profile);
// 1-sigma of the turn-on bias per triad [rad/s], [m/s^2]: b_max / sqrt(3)
// for the uniform distribution, b_max / 3 for the clipped normal one.
double TurnOnBiasSigma(const ImuErrorProfile& profile, const TriadErrorParams& triad);

// Strict YAML (unknown keys are errors; keys carry units, e.g.
// gyro.white_noise_dps_per_sqrt_hz). See docs/simulator.md.
StatusOr<ImuErrorProfile> LoadImuErrorProfile(const std::string& path);
std::string ImuErrorProfileToYaml(const ImuErrorProfile& profile);

// Per-sample error components, for tests and identification truth. Biases
// in rate units (rad/s, m/s^2); white noise as increments (rad, m/s).
struct ImuErrorComponents {
  Eigen::Vector3d gyro_turn_on = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_turn_on = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> gyro_gm, gyro_gm2, accel_gm, accel_gm2;
  std::vector<Eigen::Vector3d> gyro_white_dtheta, accel_white_dvel;
};

class ImuErrorModel {
 public:
  // The profile must be valid (CHECKed; use Validate() on user input first).
  explicit ImuErrorModel(ImuErrorProfile profile);

  // Corrupted copy of `ideal`; same seed, same output. If components is not
  // null it receives every component sample by sample.
  std::vector<ImuSample> Corrupt(const std::vector<ImuSample>& ideal, uint64_t seed,
                                 ImuErrorComponents* components = nullptr) const;

  const ImuErrorProfile& profile() const { return profile_; }

 private:
  ImuErrorProfile profile_;
};

}  // namespace bridgenav::sim

#endif  // BRIDGENAV_SIM_IMU_ERROR_MODEL_H_
