// Identification pipeline of `bridgenav identify`: the paper's Table 2
// (sections 3.1 and 4.1) for a static IMU record, the Allan curves, and the
// noise-model file the filters and the smoother read.
//
// For each of the six axes (gyro x, y, z, then acc x, y, z, the axis order of
// core/noise_model.h, the simulator and the readers; SI rates: rad/s and
// m/s^2) and each method x LOD it reports the 1GMP of eqs. 10-13:
//   beta = 1/Tc, the steady-state variance sigma^2 and the driving-noise
//   variance at the full sample interval dt,
//     sigma_w^2 = sigma^2 (1 - exp(-2 beta dt))      (eq. 12),
// which is the AR(1) noise variance for the AR methods.
//
// Methods:
//   acf      ACF-based 1GMP (the paper's "ACF-based" column) on the
//            LOD-denoised series: biased autocovariance, 1/e point with
//            sigma^2 = R(0) (gm_acf_fit.h, FitGmAcfOneOverE, reference lag 0).
//   acf_lsq  same autocovariance, least-squares exponential over the lag
//            window [1, lsq_window_factor * tau_1e / dt] (lag 0 excluded).
//   yw, burg, mcov  THE PAPER'S RECIPE: LOD denoising (approximation-only
//            wavelet reconstruction), then AR(1) at full rate and eq. 17,
//            beta = -ln(a1)/dt (ar_models.h, GaussMarkovByAr1).
//   ml       the statistically sound variant: exact Gaussian ML of the
//            block means of 1GMP + white noise (gm_white_ml.h; since issue
//            8 the restricted likelihood, with 95% intervals and the
//            record-length bounds) on the RAW series; it models the white
//            noise, so no denoising (LOD "raw").
//   allan    overlapping Allan variance of the raw series and the weighted
//            fit of quantisation, white, bias instability, rate random walk
//            and a correlated 1GMP term (allan.h, allan_fit.h); LOD "raw".
// Why the recipe is biased and the variant is not: docs/identification.md.
//
// Deterministic: the same record and options give the same result, whatever
// the number of threads (axes are independent and each is processed by one
// thread).
#ifndef BRIDGENAV_IDENTIFICATION_PIPELINE_H_
#define BRIDGENAV_IDENTIFICATION_PIPELINE_H_

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "core/noise_model.h"
#include "core/status.h"
#include "core/types.h"
#include "identification/allan.h"
#include "identification/allan_fit.h"
#include "identification/ar_models.h"
#include "identification/gm2_white_ml.h"
#include "identification/gm_white_ml.h"
#include "identification/wavelet.h"

namespace bridgenav::identification {

// An error about an option or a value that is not from a file line:
// "field 'name': what" (the FormatDataError layout without file and line).
Status FieldError(const std::string& field, const std::string& what);

enum class IdentMethod { kAcf, kAcfLsq, kYuleWalker, kBurg, kModifiedCovariance, kMl, kAllan };

// "acf", "acf_lsq", "yw", "burg", "mcov", "ml", "allan".
const char* IdentMethodName(IdentMethod method);
StatusOr<IdentMethod> ParseIdentMethod(const std::string& name);
// Comma-separated list ("acf,yw,burg"); duplicates and unknown names are
// errors naming `field`.
StatusOr<std::vector<IdentMethod>> ParseIdentMethodList(const std::string& list,
                                                        const std::string& field = "methods");
// Comma-separated positive LODs ("2,6,8").
StatusOr<std::vector<int>> ParseLodList(const std::string& list,
                                        const std::string& field = "lod");
// True for the methods that run on the LOD-denoised series.
bool MethodUsesLod(IdentMethod method);

// Axis index 0..5 <-> "Gyr x", "Gyr y", "Gyr z", "Acc x", "Acc y", "Acc z":
// gyro first, as everywhere in the project.
constexpr int kNumAxes = 6;
const char* AxisLabel(int axis);
// Axis index of gyro / accelerometer component i (0, 1, 2 = x, y, z).
constexpr int GyroAxis(int i) { return i; }
constexpr int AccelAxis(int i) { return 3 + i; }
constexpr bool IsGyroAxis(int axis) { return axis < 3; }
// Component (0, 1, 2 = x, y, z) of an axis index within its sensor.
constexpr int SensorComponent(int axis) { return axis % 3; }

struct PipelineOptions {
  std::vector<int> lods = {2, 6, 8};
  std::vector<IdentMethod> methods = {IdentMethod::kAcf, IdentMethod::kYuleWalker,
                                      IdentMethod::kBurg, IdentMethod::kModifiedCovariance,
                                      IdentMethod::kMl, IdentMethod::kAllan};
  std::string wavelet = "db4";
  WaveletMode wavelet_mode = WaveletMode::kSymmetric;
  // ACF: lags 0..acf_max_lag_s / dt (<= 0: N / 2) of the biased
  // autocovariance; least-squares window [1, lsq_window_factor * tau_1e].
  double acf_max_lag_s = 0.0;
  double acf_lsq_window_factor = 2.0;
  // AR conventions (ident_reference README): "yw" is the biased Yule-Walker
  // (statsmodels "mle"); Burg's noise variance per ArOptions.
  ArOptions ar;
  GmWhiteMlOptions ml;
  // Issue 8: with ml, also fit white + two 1GMPs (gm2_white_ml.h) and choose
  // one or two components per axis by BIC. Off by default (0.3-0.7 s per
  // axis on a 2 h / 200 Hz record).
  bool ml_two_components = false;
  TwoGmWhiteMlOptions ml2;
  // Allan: convention, cluster sizes (dense per decade; <= 0: octave) and
  // fit. The fit of the correlated term is on by default, with Tc >= 1 s:
  // a bias process. With Tc free down to the shortest tau, the 1GMP term
  // (whose AVAR is 2 sigma^2 Tc / tau for tau >> Tc, the white-noise line)
  // absorbs part of the white noise and of the quantisation of the first
  // octaves instead of the bias (seen on the ADIS16405 record and on
  // simulated micro-iBB-like logs: Tc at tau_min).
  AllanOptions allan;
  int allan_per_decade = 10;
  AllanFitOptions allan_fit = DefaultAllanFit();
  // Worker threads over axes (1 = run in the calling thread).
  int threads = 1;
  // Called with a short stage description and the fraction done in [0, 1];
  // serialised by the pipeline (never called concurrently).
  std::function<void(const std::string& stage, double fraction)> progress;

  static AllanFitOptions DefaultAllanFit() {
    AllanFitOptions o;
    o.fit_gauss_markov = true;
    o.gm_tc_min_s = 1.0;
    // Issue 8: the robust fit (allan_fit.h): terms by significance, the
    // overlapping estimator's EDF, dense points decorrelated.
    o.select_terms = true;
    o.decorrelate_dense = true;
    o.edf_model = AllanEdfModel::kWhiteNoiseOverlapping;
    return o;
  }
  Status Validate() const;
};

// One cell pair of Table 2.
struct MethodEstimate {
  IdentMethod method = IdentMethod::kAcf;
  int lod = 0;         // 0 = raw series (ml, allan)
  bool ok = false;     // false: the method found no valid 1GMP (see error)
  std::string error;
  double sigma_w2 = 0.0;    // driving-noise variance at dt (eq. 12) [u^2]
  double beta_per_s = 0.0;  // 1 / Tc
  double tc_s = 0.0;
  double sigma2 = 0.0;      // steady-state 1GMP variance [u^2]
  double a1 = 0.0;          // AR(1) coefficient (AR methods), exp(-beta dt) otherwise
};

struct AxisIdentification {
  int axis = 0;
  double mean = 0.0;  // turn-on bias / gravity component removed [u]
  std::vector<MethodEstimate> estimates;  // methods x LODs (LOD methods) + raw methods
  bool has_ml = false;
  GmWhiteMlResult ml;
  bool has_ml2 = false;  // ml_two_components ran and succeeded
  TwoGmWhiteMlResult ml2;
  std::string ml2_error;
  bool has_allan = false;
  std::vector<AllanPoint> allan_curve;
  AllanNoiseTerms allan_terms;
  std::string allan_error;  // non-empty when the Allan fit failed
  // Full-rate white noise std from first differences (gm_white_ml.h
  // definition), available with or without the ml method [u].
  double white_sigma_first_diff = 0.0;
};

struct IdentificationResult {
  double dt_s = 0.0;
  size_t n_samples = 0;
  PipelineOptions options;  // as used (progress callback cleared)
  std::array<AxisIdentification, kNumAxes> axes;
  // Estimate of (axis, method, lod) or null.
  const MethodEstimate* Find(int axis, IdentMethod method, int lod) const;
};

// Runs the pipeline on six rate series of equal length at interval dt_s, in
// axis order (gyro x, y, z [rad/s], acc x, y, z [m/s^2]). Errors: unequal
// or too short series, non-finite samples (axis and index), bad options.
StatusOr<IdentificationResult> IdentifyRateSeries(
    const std::array<std::vector<double>, kNumAxes>& series, double dt_s,
    const PipelineOptions& options);

// Rates of an IMU record (increments / dt of each sample), axis order (gyro
// first).
std::array<std::vector<double>, kNumAxes> RateSeriesFromImu(const ImuData& imu);

// The record's sampling rate [Hz]: the mean interval over the record,
// rounded to the nearest integer rate when it is that rate to within the
// time-stamp resolution (an absolute GPS time of 1.4e9 s resolves 0.24 us,
// printed stamps typically 1 us), so that 200 Hz does not print as
// 199.99999981373549 Hz; a real clock error (tens of ppm) stays visible.
// `bridgenav identify` and `bridgenav compare` on user data use it.
double RecordRateHz(const ImuData& imu);

// IdentifyRateSeries on an IMU record at dt_s (the nominal rate of the
// record; the caller checks it against the user's --rate).
StatusOr<IdentificationResult> IdentifyImu(const ImuData& imu, double dt_s,
                                           const PipelineOptions& options);

// One or two coloured components per axis (ml_two_components): both fits,
// the likelihood-ratio statistic, the BICs and the choice; empty when it did
// not run.
std::string TwoComponentMarkdown(const IdentificationResult& result);

// Which estimate feeds the noise model's 1GMP. The white-noise density and
// the Allan terms (bias instability, random walk, quantisation) come from
// the Allan fit when it ran and found them; otherwise the white density is
// the full-rate first-difference estimate.
struct NoiseModelChoice {
  IdentMethod gm_method = IdentMethod::kMl;
  int lod = 0;  // for LOD methods
  std::string imu_name = "imu";
  // With ml: take the two-component fit where ml_two_components ran and
  // selected it (below); false = the one-component fit on every axis.
  bool two_components = true;
};
// With ml and ml_two_components, an axis where two components were
// selected gets the dominant one (larger variance) in used_by_filters and
// the other as second_gm; its uncertainty then holds the used component's
// Wald intervals of the two-component fit (source "gm2_white_ml";
// TwoGmWhiteMlResult::se_log_*), or no beta/sigma entries when that fit has
// none.
// Errors: the chosen method/LOD was not run, or failed on some axis. An
// Allan fit that succeeded without a correlated term gives that axis no
// 1GMP (gm_sigma = gm_beta = 0).
StatusOr<ImuNoiseModel> BuildNoiseModel(const IdentificationResult& result,
                                        const NoiseModelChoice& choice);

// The 1GMP source used when the user does not choose one: ml if it ran and
// found a 1GMP on every axis, else the first of allan, burg, mcov, yw,
// acf_lsq, acf that did (LOD methods at `lod`), else allan when its fit
// succeeded on every axis (some without a 1GMP). Error if none did.
StatusOr<IdentMethod> DefaultNoiseModelMethod(const IdentificationResult& result, int lod);

// Table 2 in the paper's layout: one Markdown table per LOD (and one for the
// raw-series methods), rows Gyr x..Acc z, per method the pair sigma_w^2 and
// beta, beta printed in 1/s and as 1/Tc like the paper (e.g. "3.85e-04 =
// 1/2600"). SI units.
std::string Table2Markdown(const IdentificationResult& result);
// The ml estimates' 95% intervals, correlation times in the record and
// Cramer-Rao bounds (issue 8), one row per axis; part of Table2Markdown
// when ml ran.
std::string MlUncertaintyMarkdown(const IdentificationResult& result);
// Long format: axis,method,lod,ok,sigma_w2,beta_per_s,tc_s,sigma2,a1; one
// row per axis (gyr_x, gyr_y, gyr_z, acc_x, acc_y, acc_z, in this order) and
// estimate (LOD methods x LODs, then ml, allan), lod "raw" for the raw-series
// methods, ok 0/1, numbers %.17g.
std::string Table2Csv(const IdentificationResult& result);
// "axis,tau_s,avar,adev,n_terms,adev_rel_sigma,edf,avar_lo,avar_hi" for all
// axes that have an Allan curve, axis by axis in axis order (axis as "gyr_x"
// ... "acc_z"), tau increasing.
std::string AllanCurvesCsv(const IdentificationResult& result);
// Allan noise terms in datasheet units (VRW m/s/sqrt(h), ARW deg/sqrt(h),
// bias instability ug and deg/h, ...) as a Markdown table.
std::string AllanTermsMarkdown(const IdentificationResult& result);

// Where `bridgenav identify` writes the Allan curves. `requested` is the
// --allan_csv value: a path (returned as is), "none" (no file) or empty: the
// default, which, when the allan method ran (`has_allan`), is beside the
// table (`table_path`, or without a table the noise model `model_path`) as
// "<stem>_allan.csv", the stem being that path without the extension of its
// file name ("out/t2.md" -> "out/t2_allan.csv"). "" means no file.
std::string AllanCurvesCsvPath(const std::string& requested, bool has_allan,
                               const std::string& table_path,
                               const std::string& model_path);

// "1/2600" style: 1/Tc with Tc rounded to 3 significant digits.
std::string FormatBetaAsInverse(double beta_per_s);

}  // namespace bridgenav::identification

#endif  // BRIDGENAV_IDENTIFICATION_PIPELINE_H_
