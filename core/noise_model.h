// Per-IMU stochastic sensor error model, the output of `bridgenav identify`
// and the input of the filters and the smoother.
//
// What the filters use, per gyro and accelerometer axis: a white-noise
// density and ONE first-order Gauss-Markov process (steady-state sigma,
// beta = 1/Tc; paper eqs. 10-13, eq. 22). Nothing else. The Allan fit's
// bias instability B, random walk K and quantisation Q describe the same
// low-frequency power as the 1GMP in another parametrisation: added to it
// they double-count (measured on held-out records, issue 7: the sum's Allan
// deviation exceeded the measured one by 33-149% at 10-2000 s). They are
// kept in a separate `informative` section that no filter reads.
//
// Everything is SI inside. The YAML file (version 2) stores SI values with
// unit suffixes (conventions.h, UNITS):
//
//   format: bridgenav_noise_model
//   version: 2
//   imu_name: "micro_ibb"
//   rate_hz: 200
//   axes: sensor            # sensor | body_rfu (NoiseModelAxes)
//   gyro:
//     x:
//       used_by_filters:    # white noise + one 1GMP: all the filters read
//         white_noise_rad_per_s_per_sqrt_hz: 5.2e-4   # = ARW in rad/sqrt(s)
//         gm_sigma_rad_per_s: 1.7e-4                   # 1GMP steady-state std
//         gm_beta_per_s: 0.01                          # 1/Tc
//       method: "gm_white_ml"  # how the 1GMP was found
//       lod: 0                 # wavelet LOD, 0 = none
//       informative:        # optional; never read by the filters
//         source: "allan_fit"
//         bias_instability_rad_per_s: 2e-5             # optional (Allan B)
//         rate_random_walk_rad_per_s_per_sqrt_s: 1e-6  # optional (Allan K)
//         quantization_rad: 1e-6                       # optional (Allan Q)
//       uncertainty:        # optional (issue 8): how well the record fixed the used terms
//         source: "gm_white_ml"
//         gm_beta_per_s_se: 0.004            # 1-sigma standard error
//         gm_beta_per_s_ci95: [0.005, 0.02]  # 95% interval (profile likelihood)
//         gm_sigma_rad_per_s_se: ...          # optional pair, same layout
//         gm_sigma_rad_per_s_ci95: [lo, hi]
//         white_noise_rad_per_s_per_sqrt_hz_se: ...      # optional pair
//         white_noise_rad_per_s_per_sqrt_hz_ci95: [lo, hi]
//         gm_log_beta_sd: 0.35               # optional: sd of ln(beta), prior width
//         record_correlation_times: 24       # optional: record length x beta
//         gm_beta_crb_rel: 0.33              # optional: Cramer-Rao bound of sd(beta)/beta
//       second_gm:          # optional (issue 8): the other 1GMP of a two-component fit
//         gm_sigma_rad_per_s: 1e-4   # (accel: gm_sigma_mps2)
//         gm_beta_per_s: 0.05
//     y: ...
//     z: ...
//   accel:
//     x:
//       used_by_filters:
//         white_noise_mps2_per_sqrt_hz: ...   # = VRW in m/s/sqrt(s)
//         gm_sigma_mps2: ...
//         gm_beta_per_s: ...
//       method: ...
//       lod: ...
//       informative:
//         bias_instability_mps2: ...
//         random_walk_mps2_per_sqrt_s: ...
//         quantization_mps: ...
//       uncertainty:  # keys as for the gyro with the accel unit suffixes:
//         # gm_beta_per_s_*, gm_sigma_mps2_*, white_noise_mps2_per_sqrt_hz_*
//
// The `uncertainty` section is never used to change the filters' terms; the
// smoother reads gm_log_beta_sd (GmLogBetaStdDev) as the width of its prior
// on beta. `second_gm`: when identification selected two coloured
// components ("white + 1GMP + 1GMP", identification/gm2_white_ml.h),
// used_by_filters holds the dominant one (larger variance) and second_gm
// the other. The filters carry it as a second set of bias states with
// filter.second_gm_states (auto: whenever the model has one); with the
// states off it is folded into the used 1GMP (CombineSecondGm).
// Files without these sections (older ones) read as before.
//
// Reading is strict: unknown or missing keys, negative values and an
// inconsistent 1GMP are errors naming file:line:key. Version-1 files (the
// same terms flat in each axis, no `axes`) are still read: their Allan terms
// go to `informative` and their axes are `kUnrecorded` (usable with an
// identity mounting only); a warning says how to convert them.
#ifndef BRIDGENAV_CORE_NOISE_MODEL_H_
#define BRIDGENAV_CORE_NOISE_MODEL_H_

#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "core/status.h"

namespace bridgenav {

// Allan-variance terms (IEEE 952) of one axis, kept for the record: bias
// instability B (rad/s, m/s^2), rate / acceleration random walk K (rad/s/
// sqrt(s), m/s^2/sqrt(s)), quantisation Q (rad, m/s). No filter reads them.
struct InformativeNoiseTerms {
  std::string source;  // e.g. "allan_fit"
  std::optional<double> bias_instability;
  std::optional<double> random_walk;
  std::optional<double> quantization;
  bool empty() const {
    return source.empty() && !bias_instability && !random_walk && !quantization;
  }
};

// A standard error and a 95% interval [lo95, hi95] of one term; all zero
// when unknown (`known()` false).
struct NoiseTermUncertainty {
  double se = 0.0;
  double lo95 = 0.0, hi95 = 0.0;
  bool known() const { return hi95 > 0.0; }
};

// The 97.5% quantile of the standard normal: the z of every 95% interval of
// the uncertainty below (and of identification's, which fills it).
inline constexpr double kZ975 = 1.959963984540054;

// How well the identification record determined the used terms (issue 8).
struct AxisNoiseUncertainty {
  std::string source;  // e.g. "gm_white_ml"
  NoiseTermUncertainty gm_beta_per_s;        // 1/s
  NoiseTermUncertainty gm_sigma;             // rad/s, m/s^2
  NoiseTermUncertainty white_noise_density;  // rad/s/sqrt(Hz), m/s^2/sqrt(Hz)
  double gm_log_beta_sd = 0.0;        // sd of ln(beta); 0 = not given
  double record_correlation_times = 0.0;  // T beta; 0 = not given
  double gm_beta_crb_rel = 0.0;       // Cramer-Rao bound of sd(beta)/beta; 0 = not given
  // The 1GMP's driving-noise PSD 2 beta sigma^2 (the filters' Q): sd of its
  // ln (0 = not given), and the correlation of ln beta and ln sigma (in
  // [-1, 1]; written and meaningful with gm_log_psd_sd only).
  double gm_log_psd_sd = 0.0;
  double gm_log_beta_log_sigma_corr = 0.0;
};

// A second, weaker 1GMP of an axis (AxisNoiseModel::second_gm). At namespace
// scope: nested in AxisNoiseModel, clang 14 takes it as not default-
// constructible inside the enclosing class (std::optional::emplace() failed
// to compile in the fuzz build).
struct SecondGaussMarkovTerm {
  double gm_sigma = 0.0;
  double gm_beta_per_s = 0.0;
};

// One sensor axis. Units: gyro in rad, rad/s; accelerometer in m/s, m/s^2.
struct AxisNoiseModel {
  // Used by the filters. White-noise PSD^(1/2): gyro rad/s/sqrt(Hz) (= angle
  // random walk N in rad/sqrt(s)), accel m/s^2/sqrt(Hz) (= velocity random
  // walk in m/s/sqrt(s)). A sample at rate f has std white_noise_density *
  // sqrt(f).
  double white_noise_density = 0.0;
  // Used by the filters. 1GMP: steady-state std sigma (rad/s, m/s^2) and
  // beta = 1/Tc (1/s). sigma = 0 means no correlated term (then beta must be
  // 0 too). Its driving-noise PSD is 2 beta sigma^2.
  double gm_sigma = 0.0;
  double gm_beta_per_s = 0.0;
  std::string method;  // e.g. "burg", "acf_lsq", "gm_white_ml", "allan"
  int lod = 0;         // wavelet level of decomposition used; 0 = none
  InformativeNoiseTerms informative;  // never used by the filters
  std::optional<AxisNoiseUncertainty> uncertainty;  // never used by the filters
  // The other component of a two-component fit (sigma > 0, beta > 0). Used
  // by the filters with filter.second_gm_states (as states), else folded
  // into the used 1GMP (CombineSecondGm).
  using SecondGaussMarkov = SecondGaussMarkovTerm;
  std::optional<SecondGaussMarkov> second_gm;
};

// The standard deviation of ln(beta) of an axis's 1GMP, the width of a
// log-normal prior on beta (the smoother's): gm_log_beta_sd when the file
// gives it, else (ln hi95 - ln lo95) / (2 * 1.959964) of the beta interval,
// else se / beta. Empty when the axis has no 1GMP or no uncertainty.
std::optional<double> GmLogBetaStdDev(const AxisNoiseModel& axis);

// The joint width of ln(beta) and ln(sigma) that identification gave: the
// sd of ln(sigma) from the sigma interval ((ln hi95 - ln lo95) / (2 *
// 1.959964), else se / sigma), and the correlation of ln beta and ln sigma
// (gm_log_beta_log_sigma_corr). Empty unless the axis has a 1GMP, a beta
// width (GmLogBetaStdDev), a sigma width and gm_log_psd_sd > 0 (the mark
// that the correlation was written).
struct GmLogJointWidth {
  double log_beta_sd = 0.0, log_sigma_sd = 0.0, corr = 0.0;
};
std::optional<GmLogJointWidth> GmLogJointStdDev(const AxisNoiseModel& axis);

// The axes the per-axis terms refer to.
enum class NoiseModelAxes {
  // "sensor": the IMU's own axes as the reader delivers the record (frame s
  // of core/sensor_setup.h). What `identify` and the simulator know. `run`
  // maps the model into the body frame with the mounting C_bs, together with
  // the data (NoiseModelInBodyAxes).
  kSensor,
  // "body_rfu": the vehicle body frame right-forward-up (already mounted).
  kBodyRfu,
  // Version-1 files, which did not record their axes. Accepted only with an
  // identity mounting.
  kUnrecorded,
};
const char* NoiseModelAxesName(NoiseModelAxes axes);  // "sensor", "body_rfu", "unrecorded"

struct ImuNoiseModel {
  std::string imu_name;
  double rate_hz = 0.0;
  NoiseModelAxes axes = NoiseModelAxes::kSensor;
  std::array<AxisNoiseModel, 3> gyro;   // x, y, z of `axes`
  std::array<AxisNoiseModel, 3> accel;  // x, y, z
};

// The one 1GMP that stands for an axis's 1GMP and its second_gm together,
// with the moment matching of the simulator's noise_model_true.yaml and of
// NoiseModelInBodyAxes: sigma^2 = s1^2 + s2^2 and Tc = (s1^2 Tc1 + s2^2 Tc2)
// / sigma^2 (the total variance and the zero-frequency PSD 2 sigma^2 Tc
// kept); second_gm cleared. Axes without second_gm are returned as they
// are; the uncertainty section is kept (it describes the fit's dominant
// component).
AxisNoiseModel CombineSecondGm(const AxisNoiseModel& axis);
ImuNoiseModel CombineSecondGm(const ImuNoiseModel& model);
// Whether any axis carries a second_gm.
bool HasSecondGm(const ImuNoiseModel& model);

// The YAML text of the model, version 2 (doubles with 17 significant digits,
// so that reading it back gives the same values bit for bit).
std::string NoiseModelToYaml(const ImuNoiseModel& model);

// Writes the model atomically (core/io/atomic_file.h). Validates first.
// A kUnrecorded model is not written (choose its axes).
Status WriteNoiseModel(const ImuNoiseModel& model, const std::string& path);

// Reads and validates a noise-model file (version 2, or version 1 as above).
StatusOr<ImuNoiseModel> ReadNoiseModel(const std::string& path);

// Consistency checks (non-negative terms, rate > 0, 1GMP sigma and beta both
// zero or both positive, lod >= 0). `context` prefixes the message.
Status ValidateNoiseModel(const ImuNoiseModel& model, const std::string& context = "");

// The model in body axes for an IMU mounted with C_bs (w_b = C_bs w_s,
// core/sensor_setup.h), so that it describes the rotated data the filter
// sees. kBodyRfu models are returned as they are; kUnrecorded models only
// when C_bs is the identity (else an error that says how to fix the file).
// kSensor models: with the sensor axes independent, body component i is
// y_b,i = sum_j C_ij y_s,j, so with weights w_ij = C_ij^2 (each row sums to
// 1; |R|^2 elementwise):
//   white PSD     N_b,i^2   = sum_j w_ij N_j^2          (exact)
//   1GMP variance s_b,i^2   = sum_j w_ij s_j^2          (exact)
//   1GMP Tc       Tc_b,i    = sum_j w_ij s_j^2 Tc_j / s_b,i^2
// The sum of 1GMPs with different Tc is not a 1GMP; the Tc rule keeps the
// zero-frequency PSD 2 s^2 Tc (the long-term random walk of the integrated
// bias) exact besides the variance, the same moment matching as the
// simulator's noise_model_true.yaml. The cross-axis covariances that a
// rotation creates are dropped (the filters' Qc is diagonal); under a
// permutation of the axes (90-degree mountings) the mapping is exact.
// method/lod come from the sensor axis of largest weight; informative terms
// are not carried over. The uncertainty is the dominant sensor axis's: exact
// under a permutation; otherwise its intervals and standard errors are
// scaled by (mapped value / sensor value) term by term (relative widths
// kept, an approximation). second_gm is carried over from the dominant
// axis under a permutation; otherwise each sensor axis's second_gm is
// folded into the mapped 1GMP by the same rule (as CombineSecondGm does).
// The result has axes kBodyRfu.
StatusOr<ImuNoiseModel> NoiseModelInBodyAxes(const ImuNoiseModel& model,
                                             const Eigen::Matrix3d& C_bs);

}  // namespace bridgenav

#endif  // BRIDGENAV_CORE_NOISE_MODEL_H_
