// Optional vehicle dynamics of the truth trajectory (sideslip in turns,
// suspension pitch, vibration) and the wheel-speed / odometer sensor model.
// Both are sections of the IMU error profile YAML (`vehicle:`, `odometer:`;
// docs/simulator.md). Everything in `vehicle:` is off by default, so the
// truth of the default profiles is the non-holonomic body of
// sim/motion_profile.h.
//
// With the profile's course chi (clockwise from north), speed v, road pitch
// theta_r, course rate chi', a_lat = v chi' (toward the turn centre for a
// right turn), a_long = dv/dt:
//   heading   psi   = chi + beta,   beta = k_slip a_lat   (sideslip: the nose
//                     points into the turn, the velocity has the body lateral
//                     component -v sin(beta))
//   pitch     theta = theta_r + k_pitch a_long + p_vib(t)  (nose down when braking)
//   roll      phi   = -k_roll a_lat + r_vib(t)
//   velocity  v_n   = C(chi, theta_r) [0, v, 0] + C_nb [0, 0, w_vib(t)]
// where C(chi, theta_r) is the attitude of the road (no roll), and the
// vibration terms are g(v) times a sum of three sinusoids per channel with
// random frequencies in [f_min, f_max] and random phases (amplitude a/sqrt(3)
// each: RMS a/sqrt(2), like one sinusoid of amplitude a); w_vib is the
// vertical velocity whose derivative has the amplitude of
// vibration_vertical_mps2. g(v) = smoothstep(min(|v| / v_full, 1)): zero at
// standstill (a stopped car is still), C1 in time. Frequencies and phases come
// from their own random stream (kVibrationStream), so enabling vibration
// changes no other noise.
#ifndef BRIDGENAV_SIM_VEHICLE_H_
#define BRIDGENAV_SIM_VEHICLE_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/io/yaml_util.h"
#include "core/status.h"
#include "core/types.h"

namespace bridgenav::sim {

struct SimulatedTruth;

struct VehicleDynamics {
  double sideslip_rad_per_mps2 = 0.0;  // k_slip
  double pitch_rad_per_mps2 = 0.0;     // k_pitch (suspension pitch gradient)
  double vibration_roll_rad = 0.0;     // amplitude a of the roll vibration
  double vibration_pitch_rad = 0.0;
  double vibration_vertical_mps2 = 0.0;  // amplitude of the vertical acceleration
  double vibration_min_hz = 10.0, vibration_max_hz = 20.0;
  double vibration_full_speed_mps = 5.0;  // v_full of the gate g(v)

  bool any() const {
    return sideslip_rad_per_mps2 != 0.0 || pitch_rad_per_mps2 != 0.0 || vibration();
  }
  bool vibration() const {
    return vibration_roll_rad != 0.0 || vibration_pitch_rad != 0.0 ||
           vibration_vertical_mps2 != 0.0;
  }
  Status Validate(const std::string& file) const;
};

// The vibration signals of one run (frequencies and phases drawn once).
class Vibration {
 public:
  Vibration(const VehicleDynamics& d, uint64_t seed);
  // Roll, pitch [rad] and vertical body velocity [m/s] at time t (relative
  // to the profile start) for the speed v.
  Eigen::Vector3d Evaluate(double t_s, double speed_mps) const;

 private:
  static constexpr int kComponents = 3;
  struct Channel {
    double amplitude = 0.0;  // per component
    std::array<double, kComponents> omega{}, phase{};
  };
  std::array<Channel, 3> channels_;  // roll, pitch, vertical velocity
  double full_speed_;
};

// Wheel-speed sensor at the rear axle: the forward (body y) component of the
// vehicle's velocity at the wheel point l (lever arm from the IMU, body RFU),
// v_f = (C_bn v_n + w_nb_b x l)_y, integrated to the distance D(t); the
// sensor counts N(t) = floor((1 + s) D(t) / d) ticks and reports at t_k = t0
// + k / rate the speed over (t_{k-1}, t_k]:
//   speed_k = (N_k - N_{k-1}) d / (t_k - t_{k-1}) + n_k,  n_k ~ N(0, sigma^2)
// (n_k only while the wheel turns: a stopped wheel reads exactly 0), with the
// reported std_k = sqrt(sigma^2 + d^2 / (6 dt^2)) (white noise plus the
// difference of two uniform tick-phase errors). d = 0: no quantisation.
struct OdometerProfile {
  double rate_hz = 0.0;  // 0 = no odometer
  double distance_per_tick_m = 0.0;
  double scale_factor = 0.0;  // s, fixed (YAML scale_factor_percent)
  double white_noise_mps = 0.0;
  Eigen::Vector3d lever_arm_b_m = Eigen::Vector3d::Zero();  // IMU -> rear axle, RFU

  bool enabled() const { return rate_hz > 0.0; }
  Status Validate(const std::string& file) const;
  double ReportedStd() const;
};

// The documented defaults (docs/simulator.md): 10 Hz, 0.02 m per tick,
// +0.3 % scale factor, 0.02 m/s white noise, lever arm zero.
OdometerProfile DefaultOdometerProfile();

// YAML sections of the IMU profile: `vehicle:` and `odometer:` (strict, units
// in the key names). An absent section leaves *out unchanged.
Status ReadVehicleSection(io::YamlMap* parent, VehicleDynamics* out);
Status ReadOdometerSection(io::YamlMap* parent, OdometerProfile* out);
std::string VehicleSectionToYaml(const VehicleDynamics& d);
std::string OdometerSectionToYaml(const OdometerProfile& p);

// The odometer record of a truth (own random stream kOdometerStream).
// `true_forward_mps` (optional) receives the true mean forward speed of each
// interval (D(t_k) - D(t_{k-1})) / dt, for tests.
std::vector<OdometerSample> SimulateOdometer(const SimulatedTruth& truth,
                                             const OdometerProfile& profile, uint64_t seed,
                                             std::vector<double>* true_forward_mps = nullptr);

}  // namespace bridgenav::sim

#endif  // BRIDGENAV_SIM_VEHICLE_H_
