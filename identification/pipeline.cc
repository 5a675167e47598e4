#include "identification/pipeline.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <sstream>
#include <thread>

#include "core/io/text_util.h"
#include "core/noise_discretization.h"
#include "identification/autocovariance.h"
#include "identification/gm_acf_fit.h"
#include "identification/series_ops.h"

namespace bridgenav::identification {

Status FieldError(const std::string& field, const std::string& what) {
  return Status::Error("field '" + field + "': " + what);
}

namespace {

constexpr const char* kAxisLabels[kNumAxes] = {"Gyr x", "Gyr y", "Gyr z",
                                               "Acc x", "Acc y", "Acc z"};
constexpr const char* kAxisKeys[kNumAxes] = {"gyr_x", "gyr_y", "gyr_z",
                                             "acc_x", "acc_y", "acc_z"};

std::vector<std::string> SplitCommas(const std::string& s) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, ',')) {
    const size_t b = item.find_first_not_of(" \t");
    const size_t e = item.find_last_not_of(" \t");
    out.push_back(b == std::string::npos ? "" : item.substr(b, e - b + 1));
  }
  return out;
}

MethodEstimate FromGm(IdentMethod method, int lod, double sigma2, double beta, double dt_s) {
  MethodEstimate e;
  e.method = method;
  e.lod = lod;
  if (!(sigma2 > 0.0) || !(beta > 0.0) || !std::isfinite(sigma2) || !std::isfinite(beta)) {
    e.ok = false;
    e.error = "no positive 1GMP (sigma2 " + std::to_string(sigma2) + ", beta " +
              std::to_string(beta) + ")";
    return e;
  }
  e.ok = true;
  e.sigma2 = sigma2;
  e.beta_per_s = beta;
  e.tc_s = 1.0 / beta;
  // Eq. 12 solved for the driving noise of the discrete 1GMP at dt.
  const GaussMarkovDiscrete d = DiscretizeGaussMarkov(std::sqrt(sigma2), beta, dt_s);
  e.sigma_w2 = d.qd;
  e.a1 = d.phi;
  return e;
}

MethodEstimate Failed(IdentMethod method, int lod, const Status& s) {
  MethodEstimate e;
  e.method = method;
  e.lod = lod;
  e.ok = false;
  e.error = s.message();
  return e;
}

bool Has(const std::vector<IdentMethod>& v, IdentMethod m) {
  return std::find(v.begin(), v.end(), m) != v.end();
}

// Serialises progress reports of the worker threads.
class Progress {
 public:
  Progress(const PipelineOptions& o, int total) : fn_(o.progress), total_(total) {}
  void Step(const std::string& stage) {
    if (!fn_) return;
    std::lock_guard<std::mutex> lock(mu_);
    ++done_;
    fn_(stage, total_ > 0 ? static_cast<double>(done_) / total_ : 1.0);
  }

 private:
  std::function<void(const std::string&, double)> fn_;
  std::mutex mu_;
  int total_ = 0;
  int done_ = 0;
};

int StepsPerAxis(const PipelineOptions& o) {
  bool lod_methods = false;
  for (IdentMethod m : o.methods) lod_methods = lod_methods || MethodUsesLod(m);
  return (lod_methods ? static_cast<int>(o.lods.size()) : 0) +
         (Has(o.methods, IdentMethod::kMl) ? 1 : 0) +
         (Has(o.methods, IdentMethod::kAllan) ? 1 : 0);
}

// Everything for one axis (raw rate series y at dt_s).
AxisIdentification ProcessAxis(int axis, const std::vector<double>& y, double dt_s,
                               const PipelineOptions& o, const WaveletFilters& filters,
                               Progress* progress) {
  AxisIdentification out;
  out.axis = axis;
  out.mean = Mean(y);
  const std::string label = kAxisLabels[axis];
  {
    // Half the mean squared first difference: sigma_v^2 + sigma^2 (1 - phi0)
    // (gm_white_ml.h); for a slow 1GMP the second term is negligible.
    long double s = 0.0L;
    for (size_t k = 1; k < y.size(); ++k) {
      const double d = y[k] - y[k - 1];
      s += static_cast<long double>(d) * d;
    }
    out.white_sigma_first_diff =
        std::sqrt(static_cast<double>(s / (2.0L * static_cast<long double>(y.size() - 1))));
  }
  const bool want_acf = Has(o.methods, IdentMethod::kAcf) || Has(o.methods, IdentMethod::kAcfLsq);
  bool lod_methods = false;
  for (IdentMethod m : o.methods) lod_methods = lod_methods || MethodUsesLod(m);
  if (lod_methods) {
    const int n = static_cast<int>(y.size());
    int max_lag = o.acf_max_lag_s > 0.0
                      ? static_cast<int>(std::llround(o.acf_max_lag_s / dt_s))
                      : n / 2;
    max_lag = std::clamp(max_lag, 2, n - 1);
    WaveletWorkspace workspace;
    std::vector<double> denoised;
    for (int lod : o.lods) {
      const Status s =
          ApproximationOnlyInto(y, filters, o.wavelet_mode, lod, &denoised, &workspace);
      if (!s.ok()) {
        for (IdentMethod m : o.methods) {
          if (MethodUsesLod(m)) out.estimates.push_back(Failed(m, lod, s));
        }
        progress->Step(label + " LOD " + std::to_string(lod));
        continue;
      }
      StatusOr<std::vector<double>> acov = Status::Error("not computed");
      StatusOr<GmAcfFit> one_over_e = Status::Error("not computed");
      if (want_acf) {
        AutocovarianceOptions ao;
        ao.normalization = AcovNormalization::kBiased;
        acov = Autocovariance(denoised, max_lag, ao);
        if (acov.ok()) {
          one_over_e = FitGmAcfOneOverE(*acov, dt_s, /*reference_lag=*/0);
        } else {
          one_over_e = acov.status();
        }
      }
      for (IdentMethod m : o.methods) {
        switch (m) {
          case IdentMethod::kAcf:
            out.estimates.push_back(
                one_over_e.ok() ? FromGm(m, lod, one_over_e->sigma2, one_over_e->beta_per_s, dt_s)
                                : Failed(m, lod, one_over_e.status()));
            break;
          case IdentMethod::kAcfLsq: {
            if (!one_over_e.ok()) {
              out.estimates.push_back(Failed(m, lod, one_over_e.status()));
              break;
            }
            GmAcfLsqOptions lo;
            lo.lag_min = 1;
            lo.lag_max = std::clamp(
                static_cast<int>(std::ceil(o.acf_lsq_window_factor * one_over_e->tc_s / dt_s)), 3,
                max_lag);
            const StatusOr<GmAcfFit> lsq = FitGmAcfLeastSquares(*acov, dt_s, lo);
            out.estimates.push_back(lsq.ok()
                                        ? FromGm(m, lod, lsq->sigma2, lsq->beta_per_s, dt_s)
                                        : Failed(m, lod, lsq.status()));
            break;
          }
          case IdentMethod::kYuleWalker:
          case IdentMethod::kBurg:
          case IdentMethod::kModifiedCovariance: {
            const ArMethod am = m == IdentMethod::kYuleWalker ? ArMethod::kYuleWalker
                                : m == IdentMethod::kBurg     ? ArMethod::kBurg
                                                              : ArMethod::kModifiedCovariance;
            const StatusOr<GaussMarkovParams> gm = GaussMarkovByAr1(denoised, dt_s, am, o.ar);
            if (!gm.ok()) {
              out.estimates.push_back(Failed(m, lod, gm.status()));
              break;
            }
            MethodEstimate e;
            e.method = m;
            e.lod = lod;
            e.ok = true;
            e.sigma_w2 = gm->driving_noise_variance;  // AR(1) noise variance (eq. 12)
            e.beta_per_s = gm->beta_per_s;            // eq. 17
            e.tc_s = gm->tc_s;
            e.sigma2 = gm->sigma2;
            e.a1 = gm->a1;
            out.estimates.push_back(e);
            break;
          }
          default:
            break;
        }
      }
      progress->Step(label + " LOD " + std::to_string(lod));
    }
  }
  if (Has(o.methods, IdentMethod::kMl)) {
    const StatusOr<GmWhiteMlResult> ml = FitGaussMarkovWhiteMl(y, dt_s, o.ml);
    if (ml.ok()) {
      out.has_ml = true;
      out.ml = *ml;
      out.estimates.push_back(
          FromGm(IdentMethod::kMl, 0, ml->sigma * ml->sigma, ml->beta_per_s, dt_s));
    } else {
      out.estimates.push_back(Failed(IdentMethod::kMl, 0, ml.status()));
    }
    if (o.ml_two_components) {
      const StatusOr<TwoGmWhiteMlResult> two =
          FitTwoGaussMarkovWhiteMl(y, dt_s, o.ml2, ml.ok() ? ml->beta_per_s : 0.0);
      if (two.ok()) {
        out.has_ml2 = true;
        out.ml2 = *two;
      } else {
        out.ml2_error = two.status().message();
      }
    }
    progress->Step(label + " ml");
  }
  if (Has(o.methods, IdentMethod::kAllan)) {
    const int64_t n = static_cast<int64_t>(y.size());
    const std::vector<int64_t> m = o.allan_per_decade > 0
                                       ? DenseClusterSizes(n, o.allan_per_decade)
                                       : OctaveClusterSizes(n);
    StatusOr<std::vector<AllanPoint>> curve = OverlappingAllanVariance(y, dt_s, m, o.allan);
    if (curve.ok()) {
      out.has_allan = true;
      out.allan_curve = *curve;
      const StatusOr<AllanNoiseTerms> terms = FitAllanNoiseTerms(*curve, o.allan_fit);
      if (terms.ok()) {
        out.allan_terms = *terms;
        if (o.allan_fit.fit_gauss_markov && terms->gm_sigma > 0.0 && terms->gm_tc_s > 0.0) {
          out.estimates.push_back(FromGm(IdentMethod::kAllan, 0,
                                         terms->gm_sigma * terms->gm_sigma,
                                         1.0 / terms->gm_tc_s, dt_s));
        } else {
          out.estimates.push_back(Failed(
              IdentMethod::kAllan, 0,
              Status::Error("the Allan fit has no correlated (1GMP) term")));
        }
      } else {
        out.allan_error = terms.status().message();
        out.estimates.push_back(Failed(IdentMethod::kAllan, 0, terms.status()));
      }
    } else {
      out.allan_error = curve.status().message();
      out.estimates.push_back(Failed(IdentMethod::kAllan, 0, curve.status()));
    }
    progress->Step(label + " allan");
  }
  return out;
}

std::string Sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2e", v);
  return buf;
}

// Every digit of a double in the CSV tables (round-trips exactly).
std::string Full(double v) { return io::FormatSignificant(v, 17); }

const char* ColumnTitle(IdentMethod m) {
  switch (m) {
    case IdentMethod::kAcf: return "ACF-based";
    case IdentMethod::kAcfLsq: return "ACF-LSQ";
    case IdentMethod::kYuleWalker: return "YW-ARP-based";
    case IdentMethod::kBurg: return "BURG's-ARP-based";
    case IdentMethod::kModifiedCovariance: return "MCOV-ARP-based";
    case IdentMethod::kMl: return "ML 1GMP+white (sound)";
    case IdentMethod::kAllan: return "Allan fit";
  }
  return "?";
}

void AppendTable(const IdentificationResult& r, const std::vector<IdentMethod>& methods,
                 int lod, const std::string& title, std::ostringstream* os) {
  *os << "### " << title << "\n\n| Axis |";
  for (IdentMethod m : methods) *os << " " << ColumnTitle(m) << " sigma_w^2 | beta (1/s) |";
  *os << "\n|---|";
  for (size_t i = 0; i < methods.size(); ++i) *os << "---:|---:|";
  *os << "\n";
  for (int a = 0; a < kNumAxes; ++a) {
    *os << "| " << kAxisLabels[a] << " |";
    for (IdentMethod m : methods) {
      const MethodEstimate* e = r.Find(a, m, lod);
      if (e == nullptr || !e->ok) {
        *os << " n/a | n/a |";
      } else {
        *os << " " << Sci(e->sigma_w2) << " | " << Sci(e->beta_per_s) << " = "
            << FormatBetaAsInverse(e->beta_per_s) << " |";
      }
    }
    *os << "\n";
  }
  *os << "\n";
}

}  // namespace

const char* IdentMethodName(IdentMethod method) {
  switch (method) {
    case IdentMethod::kAcf: return "acf";
    case IdentMethod::kAcfLsq: return "acf_lsq";
    case IdentMethod::kYuleWalker: return "yw";
    case IdentMethod::kBurg: return "burg";
    case IdentMethod::kModifiedCovariance: return "mcov";
    case IdentMethod::kMl: return "ml";
    case IdentMethod::kAllan: return "allan";
  }
  return "?";
}

StatusOr<IdentMethod> ParseIdentMethod(const std::string& name) {
  for (IdentMethod m : {IdentMethod::kAcf, IdentMethod::kAcfLsq, IdentMethod::kYuleWalker,
                        IdentMethod::kBurg, IdentMethod::kModifiedCovariance, IdentMethod::kMl,
                        IdentMethod::kAllan}) {
    if (name == IdentMethodName(m)) return m;
  }
  return FieldError("method",
                   "unknown identification method '" + name +
                       "' (acf, acf_lsq, yw, burg, mcov, ml, allan)");
}

StatusOr<std::vector<IdentMethod>> ParseIdentMethodList(const std::string& list,
                                                        const std::string& field) {
  std::vector<IdentMethod> out;
  for (const std::string& item : SplitCommas(list)) {
    StatusOr<IdentMethod> m = ParseIdentMethod(item);
    if (!m.ok()) {
      return FieldError(field,
                       "unknown identification method '" + item +
                           "' (acf, acf_lsq, yw, burg, mcov, ml, allan)");
    }
    if (Has(out, *m)) return FieldError(field, "method '" + item + "' listed twice");
    out.push_back(*m);
  }
  if (out.empty()) return FieldError(field, "no method given");
  return out;
}

StatusOr<std::vector<int>> ParseLodList(const std::string& list, const std::string& field) {
  std::vector<int> out;
  for (const std::string& item : SplitCommas(list)) {
    char* end = nullptr;
    const long v = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || end == nullptr || *end != '\0' || v < 1 || v > 30) {
      return FieldError(field, "'" + item + "' is not a level of decomposition in 1..30");
    }
    if (std::find(out.begin(), out.end(), static_cast<int>(v)) != out.end()) {
      return FieldError(field, "LOD " + item + " listed twice");
    }
    out.push_back(static_cast<int>(v));
  }
  if (out.empty()) return FieldError(field, "no LOD given");
  return out;
}

bool MethodUsesLod(IdentMethod method) {
  return method != IdentMethod::kMl && method != IdentMethod::kAllan;
}

const char* AxisLabel(int axis) {
  CHECK(axis >= 0 && axis < kNumAxes);
  return kAxisLabels[axis];
}

Status PipelineOptions::Validate() const {
  if (methods.empty()) return FieldError("methods", "no method given");
  bool lod_methods = false;
  for (IdentMethod m : methods) lod_methods = lod_methods || MethodUsesLod(m);
  if (lod_methods && lods.empty()) return FieldError("lod", "no LOD given");
  for (int l : lods) {
    if (l < 1) return FieldError("lod", "LOD must be >= 1, got " + std::to_string(l));
  }
  if (!(acf_lsq_window_factor > 0.0)) {
    return FieldError("acf_lsq_window_factor", "must be > 0");
  }
  if (threads < 1) return FieldError("threads", "must be >= 1");
  if (const Status s = ml.Validate(); !s.ok()) return FieldError("ml", s.message());
  if (const Status s = ml2.Validate(); !s.ok()) return FieldError("ml2", s.message());
  if (const Status s = allan.Validate(); !s.ok()) return FieldError("allan", s.message());
  if (const Status s = allan_fit.Validate(); !s.ok())
    return FieldError("allan_fit", s.message());
  return Status::Ok();
}

const MethodEstimate* IdentificationResult::Find(int axis, IdentMethod method, int lod) const {
  if (axis < 0 || axis >= kNumAxes) return nullptr;
  const int want_lod = MethodUsesLod(method) ? lod : 0;
  for (const MethodEstimate& e : axes[axis].estimates) {
    if (e.method == method && e.lod == want_lod) return &e;
  }
  return nullptr;
}

StatusOr<IdentificationResult> IdentifyRateSeries(
    const std::array<std::vector<double>, kNumAxes>& series, double dt_s,
    const PipelineOptions& options) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    return FieldError("rate", "sample interval must be positive and finite");
  }
  BRIDGENAV_RETURN_IF_ERROR(options.Validate());
  const size_t n = series[0].size();
  for (int a = 0; a < kNumAxes; ++a) {
    if (series[a].size() != n) {
      return FieldError(kAxisKeys[a], "series lengths differ (" +
                                                std::to_string(series[a].size()) + " vs " +
                                                std::to_string(n) + ")");
    }
    for (size_t k = 0; k < n; ++k) {
      if (!std::isfinite(series[a][k])) {
        return FieldError(std::string(kAxisKeys[a]) + "[" + std::to_string(k) + "]",
                         "non-finite sample");
      }
    }
  }
  StatusOr<WaveletFilters> filters = MakeWavelet(options.wavelet);
  if (!filters.ok()) return filters.status().WithContext("wavelet");
  bool lod_methods = false;
  for (IdentMethod m : options.methods) lod_methods = lod_methods || MethodUsesLod(m);
  if (n < 64) return FieldError("imu", "record too short: " + std::to_string(n) + " samples");
  if (lod_methods) {
    const int max_level = MaxLevel(n, *filters);
    for (int l : options.lods) {
      if (l > max_level) {
        return FieldError("lod",
                         "LOD " + std::to_string(l) + " exceeds the maximum level " +
                             std::to_string(max_level) + " for " + std::to_string(n) +
                             " samples and " + options.wavelet);
      }
    }
  }

  IdentificationResult result;
  result.dt_s = dt_s;
  result.n_samples = n;
  result.options = options;
  result.options.progress = nullptr;
  Progress progress(options, StepsPerAxis(options) * kNumAxes);
  std::atomic<int> next{0};
  auto worker = [&]() {
    for (int a = next.fetch_add(1); a < kNumAxes; a = next.fetch_add(1)) {
      result.axes[a] = ProcessAxis(a, series[a], dt_s, options, *filters, &progress);
    }
  };
  const int threads = std::min(options.threads, kNumAxes);
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
  }
  return result;
}

std::array<std::vector<double>, kNumAxes> RateSeriesFromImu(const ImuData& imu) {
  std::array<std::vector<double>, kNumAxes> s;
  for (auto& v : s) v.reserve(imu.samples.size());
  for (const ImuSample& x : imu.samples) {
    const Eigen::Vector3d w = x.gyro_rate();
    const Eigen::Vector3d f = x.specific_force();
    for (int i = 0; i < 3; ++i) {
      s[GyroAxis(i)].push_back(w[i]);
      s[AccelAxis(i)].push_back(f[i]);
    }
  }
  return s;
}

StatusOr<IdentificationResult> IdentifyImu(const ImuData& imu, double dt_s,
                                           const PipelineOptions& options) {
  return IdentifyRateSeries(RateSeriesFromImu(imu), dt_s, options);
}

namespace {

// The Allan fit succeeded on the axis but found no correlated term: the curve
// is explained by white noise, bias instability, random walk and
// quantisation. That is a result (the model gets no 1GMP on the axis), not a
// failure of the method.
bool AllanFitWithoutGm(const AxisIdentification& ax, const MethodEstimate* e) {
  return e != nullptr && e->method == IdentMethod::kAllan && !e->ok && ax.has_allan &&
         ax.allan_error.empty();
}

}  // namespace

StatusOr<ImuNoiseModel> BuildNoiseModel(const IdentificationResult& result,
                                        const NoiseModelChoice& choice) {
  ImuNoiseModel model;
  model.imu_name = choice.imu_name;
  model.rate_hz = 1.0 / result.dt_s;
  model.axes = NoiseModelAxes::kSensor;  // the axes of the record, as read
  const int lod = MethodUsesLod(choice.gm_method) ? choice.lod : 0;
  for (int a = 0; a < kNumAxes; ++a) {
    const AxisIdentification& ax = result.axes[a];
    const MethodEstimate* e = result.Find(a, choice.gm_method, lod);
    if (e == nullptr) {
      return FieldError("model_method",
                       std::string("method ") + IdentMethodName(choice.gm_method) +
                           (MethodUsesLod(choice.gm_method) ? " at LOD " + std::to_string(lod)
                                                            : std::string()) +
                           " was not run");
    }
    const bool no_gm = AllanFitWithoutGm(ax, e);
    if (!e->ok && !no_gm) {
      return FieldError("model_method",
                       std::string(AxisLabel(a)) + ": " + IdentMethodName(choice.gm_method) +
                           " found no 1GMP: " + e->error);
    }
    AxisNoiseModel m;
    m.gm_sigma = no_gm ? 0.0 : std::sqrt(e->sigma2);  // sigma 0 = no correlated term
    m.gm_beta_per_s = no_gm ? 0.0 : e->beta_per_s;
    m.method = choice.gm_method == IdentMethod::kMl ? "gm_white_ml" : IdentMethodName(e->method);
    m.lod = lod;
    const bool allan_ok = ax.has_allan && ax.allan_error.empty();
    // The white density: the Allan N when the fit found it (N [u sqrt(s)] =
    // white-noise density [u / sqrt(Hz)], allan_fit.h), fitted beside the
    // quantisation Q; the ML white density absorbs the quantisation's
    // per-sample variance (accelerometer at 50 Hz: +17 % ADEV at 1 s,
    // tests/identification/noise_model_allan_stat_test.cc), which does not
    // integrate like white noise. Else ml, else the first-difference estimate.
    if (allan_ok && ax.allan_terms.white > 0.0) {
      m.white_noise_density = ax.allan_terms.white;
    } else if (ax.has_ml) {
      m.white_noise_density = ax.ml.white_density;
    } else {
      m.white_noise_density = ax.white_sigma_first_diff * std::sqrt(result.dt_s);
    }
    // Issue 8: how well the record fixed the terms (ml only; the white
    // density's only when it is the ml one).
    if (choice.gm_method == IdentMethod::kMl && ax.has_ml) {
      const GmWhiteMlResult& ml = ax.ml;
      AxisNoiseUncertainty u;
      u.source = "gm_white_ml";
      u.gm_beta_per_s = {ml.beta_se, ml.beta_ci95.lo, ml.beta_ci95.hi};
      u.gm_sigma = {ml.sigma_se, ml.sigma_ci95.lo, ml.sigma_ci95.hi};
      if (m.white_noise_density == ml.white_density) {
        u.white_noise_density = {ml.white_density_se, ml.white_density_ci95.lo,
                                 ml.white_density_ci95.hi};
      }
      u.gm_log_beta_sd = ml.log_beta_sd;
      u.record_correlation_times = ml.correlation_times;
      u.gm_beta_crb_rel = ml.beta_crb_rel;
      u.gm_log_psd_sd = ml.log_psd_sd;
      u.gm_log_beta_log_sigma_corr = ml.log_beta_log_sigma_corr;
      if (choice.two_components && ax.has_ml2 && ax.ml2.two_selected) {
        // Two components: the dominant one is used, the other carried.
        const TwoGmWhiteMlResult& two = ax.ml2;
        const bool slow_dominant = two.slow.sigma2 >= two.fast.sigma2;
        const GmComponent& used = slow_dominant ? two.slow : two.fast;
        const GmComponent& other = slow_dominant ? two.fast : two.slow;
        m.gm_sigma = std::sqrt(used.sigma2);
        m.gm_beta_per_s = used.beta_per_s;
        m.second_gm = AxisNoiseModel::SecondGaussMarkov{std::sqrt(other.sigma2),
                                                        other.beta_per_s};
        m.method = "gm2_white_ml";
        u.source = "gm2_white_ml";
        u.gm_beta_per_s = {};
        u.gm_sigma = {};
        u.gm_log_beta_sd = 0.0;
        u.gm_beta_crb_rel = 0.0;
        u.gm_log_psd_sd = 0.0;
        u.gm_log_beta_log_sigma_corr = 0.0;
        if (two.has_intervals) {
          // The used component's Wald intervals in log (gm2_white_ml.h).
          const double sb = slow_dominant ? two.se_log_beta_slow : two.se_log_beta_fast;
          const double ss = slow_dominant ? two.se_log_sigma_slow : two.se_log_sigma_fast;
          u.gm_beta_per_s = {m.gm_beta_per_s * sb, m.gm_beta_per_s * std::exp(-kZ975 * sb),
                             m.gm_beta_per_s * std::exp(kZ975 * sb)};
          u.gm_sigma = {m.gm_sigma * ss, m.gm_sigma * std::exp(-kZ975 * ss),
                        m.gm_sigma * std::exp(kZ975 * ss)};
          u.gm_log_beta_sd = sb;
        }
        u.record_correlation_times =
            used.beta_per_s * static_cast<double>(result.n_samples) * result.dt_s;
      }
      m.uncertainty = u;
    }
    // The Allan B, K and Q describe the same low-frequency power as the 1GMP
    // (and Q the short-tau end): informative only, never used terms.
    if (allan_ok) {
      const AllanNoiseTerms& t = ax.allan_terms;
      InformativeNoiseTerms& info = m.informative;
      if (t.bias_instability > 0.0) info.bias_instability = t.bias_instability;
      if (t.rate_random_walk > 0.0) info.random_walk = t.rate_random_walk;
      if (t.quantization > 0.0) info.quantization = t.quantization;
      if (!info.empty()) info.source = "allan_fit";
    }
    (IsGyroAxis(a) ? model.gyro : model.accel)[SensorComponent(a)] = m;
  }
  BRIDGENAV_RETURN_IF_ERROR(ValidateNoiseModel(model, "noise model"));
  return model;
}

StatusOr<IdentMethod> DefaultNoiseModelMethod(const IdentificationResult& result, int lod) {
  for (IdentMethod m : {IdentMethod::kMl, IdentMethod::kAllan, IdentMethod::kBurg,
                        IdentMethod::kModifiedCovariance, IdentMethod::kYuleWalker,
                        IdentMethod::kAcfLsq, IdentMethod::kAcf}) {
    bool all_ok = true;
    for (int a = 0; a < kNumAxes && all_ok; ++a) {
      const MethodEstimate* e = result.Find(a, m, lod);
      all_ok = e != nullptr && e->ok;
    }
    if (all_ok) return m;
  }
  // Second choice: an Allan fit on every axis, some without a correlated term
  // (issue 10: `--methods allan --out` failed when one axis had none).
  bool allan_fits = true;
  for (int a = 0; a < kNumAxes && allan_fits; ++a) {
    const MethodEstimate* e = result.Find(a, IdentMethod::kAllan, 0);
    allan_fits = e != nullptr && (e->ok || AllanFitWithoutGm(result.axes[a], e));
  }
  if (allan_fits) return IdentMethod::kAllan;
  return FieldError("model_method",
                   "no method found a 1GMP on every axis (LOD " + std::to_string(lod) + ")");
}

std::string FormatBetaAsInverse(double beta_per_s) {
  if (!(beta_per_s > 0.0) || !std::isfinite(beta_per_s)) return "n/a";
  const double tc = 1.0 / beta_per_s;
  char buf[48];
  if (tc >= 100.0) {
    const double p = std::pow(10.0, std::floor(std::log10(tc)) - 2.0);
    std::snprintf(buf, sizeof(buf), "1/%.0f", std::round(tc / p) * p);
  } else {
    std::snprintf(buf, sizeof(buf), "1/%.3g", tc);
  }
  return buf;
}

std::string AllanCurvesCsvPath(const std::string& requested, bool has_allan,
                               const std::string& table_path,
                               const std::string& model_path) {
  if (requested == "none") return "";
  if (!requested.empty()) return requested;
  const std::string& base = !table_path.empty() ? table_path : model_path;
  if (!has_allan || base.empty()) return "";
  const size_t slash = base.find_last_of('/');
  const size_t dot = base.find_last_of('.');
  const bool has_ext =
      dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return (has_ext ? base.substr(0, dot) : base) + "_allan.csv";
}

std::string Table2Markdown(const IdentificationResult& r) {
  std::ostringstream os;
  const PipelineOptions& o = r.options;
  std::vector<IdentMethod> lod_methods, raw_methods;
  for (IdentMethod m : o.methods) (MethodUsesLod(m) ? lod_methods : raw_methods).push_back(m);
  char head[256];
  std::snprintf(head, sizeof(head),
                "Table 2: 1GMP parameters per method (%zu samples at %.6g Hz, %.6g s). "
                "sigma_w^2 = driving-noise variance at the sample interval (eq. 12), "
                "gyro in (rad/s)^2, acc in (m/s^2)^2; beta = 1/Tc in 1/s.\n\n",
                r.n_samples, 1.0 / r.dt_s, r.n_samples * r.dt_s);
  os << head;
  if (!lod_methods.empty()) {
    for (int lod : o.lods) {
      AppendTable(r, lod_methods, lod,
                  std::to_string(lod) + " LODs of WDT (" + o.wavelet + ", " +
                      WaveletModeName(o.wavelet_mode) + "): paper's recipe (AR(1) at full rate)",
                  &os);
    }
  }
  if (!raw_methods.empty()) {
    AppendTable(r, raw_methods, 0, "Raw series (no denoising): white noise modelled", &os);
  }
  if (Has(o.methods, IdentMethod::kMl)) os << MlUncertaintyMarkdown(r);
  if (Has(o.methods, IdentMethod::kMl) && o.ml_two_components) os << TwoComponentMarkdown(r);
  return os.str();
}

std::string TwoComponentMarkdown(const IdentificationResult& r) {
  std::ostringstream os;
  os << "### ml: one or two coloured components (BIC)\n\n"
        "Exact likelihood of block means (gm2_white_ml.h); LR = 2 (l_two - l_one); two "
        "components when BIC_two < BIC_one. beta in 1/s, sigma in SI. 95% intervals of the "
        "two-component betas: Wald in log from the observed information.\n\n"
        "| Axis | one: beta, sigma | two: slow beta, sigma | two: fast beta, sigma | "
        "slow beta [95%] | fast beta [95%] | LR | BIC_one - BIC_two | choice |\n"
        "|---|---|---|---|---|---|---:|---:|---|\n";
  char buf[512];
  for (int a = 0; a < kNumAxes; ++a) {
    const AxisIdentification& ax = r.axes[a];
    if (!ax.has_ml2) {
      os << "| " << kAxisLabels[a] << " | n/a | n/a | n/a | n/a | n/a | n/a | n/a | "
         << (ax.ml2_error.empty() ? "n/a" : ax.ml2_error) << " |\n";
      continue;
    }
    const TwoGmWhiteMlResult& t = ax.ml2;
    auto interval = [&t](double beta, double se) {
      if (!t.has_intervals) return std::string("n/a");
      char b[64];
      std::snprintf(b, sizeof(b), "[%.3g, %.3g]", beta * std::exp(-kZ975 * se),
                    beta * std::exp(kZ975 * se));
      return std::string(b);
    };
    std::snprintf(buf, sizeof(buf),
                  "| %s | %.3g, %.3g | %.3g, %.3g | %.3g, %.3g | %s | %s | %.1f | %.1f | %s |\n",
                  kAxisLabels[a], t.one.beta_per_s, std::sqrt(t.one.sigma2), t.slow.beta_per_s,
                  std::sqrt(t.slow.sigma2), t.fast.beta_per_s, std::sqrt(t.fast.sigma2),
                  interval(t.slow.beta_per_s, t.se_log_beta_slow).c_str(),
                  interval(t.fast.beta_per_s, t.se_log_beta_fast).c_str(), t.lr_statistic,
                  t.bic_one - t.bic_two, t.two_selected ? "two" : "one");
    os << buf;
  }
  os << "\n";
  return os.str();
}

std::string MlUncertaintyMarkdown(const IdentificationResult& r) {
  std::ostringstream os;
  const double T = static_cast<double>(r.n_samples) * r.dt_s;
  os << "### ml: 95% intervals and record length\n\n"
        "beta and sigma: profile-likelihood intervals; white density: Wald interval in log. "
        "T/Tc = correlation times in the record; CRB = asymptotic Cramer-Rao bound of "
        "sd(beta)/beta with the white noise (without it: sqrt(2/(beta T))); q = 2 beta sigma^2, "
        "the 1GMP's driving PSD (the filters' Q), Wald interval in log; corr = correlation of "
        "ln beta and ln sigma. SI units.\n\n"
        "| Axis | beta (1/s) [95%] | sigma [95%] | white density [95%] | T/Tc | "
        "CRB sd(beta)/beta (noise-free) | sd(ln beta) | q [95%] | sd(ln q) | corr |\n"
        "|---|---|---|---|---:|---:|---:|---|---:|---:|\n";
  char buf[512];
  for (int a = 0; a < kNumAxes; ++a) {
    const AxisIdentification& ax = r.axes[a];
    if (!ax.has_ml) {
      os << "| " << kAxisLabels[a] << " | n/a | n/a | n/a | n/a | n/a | n/a | n/a | n/a | n/a |\n";
      continue;
    }
    const GmWhiteMlResult& m = ax.ml;
    auto interval = [](const LikelihoodInterval& i) {
      char b[96];
      std::snprintf(b, sizeof(b), "[%s%.3g, %.3g%s]", i.lo_at_bound ? "<=" : "", i.lo, i.hi,
                    i.hi_at_bound ? "+" : "");
      return std::string(b);
    };
    std::snprintf(buf, sizeof(buf),
                  "| %s | %.3g %s | %.3g %s | %.3g %s | %.1f | %.0f%% (%.0f%%) | %.2f | %.3g %s | "
                  "%.2f | %+.2f |\n",
                  kAxisLabels[a], m.beta_per_s, interval(m.beta_ci95).c_str(), m.sigma,
                  interval(m.sigma_ci95).c_str(), m.white_density,
                  interval(m.white_density_ci95).c_str(), m.beta_per_s * T,
                  100.0 * m.beta_crb_rel, 100.0 * m.beta_crb_rel_noise_free, m.log_beta_sd,
                  m.gm_psd, interval(m.psd_ci95).c_str(), m.log_psd_sd,
                  m.log_beta_log_sigma_corr);
    os << buf;
  }
  os << "\n";
  return os.str();
}

std::string Table2Csv(const IdentificationResult& r) {
  std::ostringstream os;
  os << "axis,method,lod,ok,sigma_w2,beta_per_s,tc_s,sigma2,a1\n";
  for (int a = 0; a < kNumAxes; ++a) {
    for (const MethodEstimate& e : r.axes[a].estimates) {
      os << kAxisKeys[a] << "," << IdentMethodName(e.method) << ","
         << (e.lod == 0 ? std::string("raw") : std::to_string(e.lod)) << "," << (e.ok ? 1 : 0)
         << "," << Full(e.sigma_w2) << "," << Full(e.beta_per_s) << "," << Full(e.tc_s) << ","
         << Full(e.sigma2) << "," << Full(e.a1) << "\n";
    }
  }
  return os.str();
}

std::string AllanCurvesCsv(const IdentificationResult& r) {
  std::ostringstream os;
  os << "axis,tau_s,avar,adev,n_terms,adev_rel_sigma,edf,avar_lo,avar_hi\n";
  for (int a = 0; a < kNumAxes; ++a) {
    for (const AllanPoint& p : r.axes[a].allan_curve) {
      os << kAxisKeys[a] << "," << Full(p.tau_s) << "," << Full(p.avar) << "," << Full(p.adev)
         << "," << p.n_terms << "," << Full(p.adev_rel_sigma) << "," << Full(p.edf) << ","
         << Full(p.avar_lo) << "," << Full(p.avar_hi) << "\n";
    }
  }
  return os.str();
}

std::string AllanTermsMarkdown(const IdentificationResult& r) {
  std::ostringstream os;
  os << "| Axis | white (ARW deg/sqrt(h) or VRW m/s/sqrt(h)) "
        "| bias instability (deg/h or ug) | random walk (deg/h/sqrt(h) or m/s/h/sqrt(h)) "
        "| 1GMP sigma (deg/h or ug) | 1GMP Tc (s) |\n"
        "|---|---:|---:|---:|---:|---:|\n";
  char buf[256];
  for (int a = 0; a < kNumAxes; ++a) {
    const AxisIdentification& ax = r.axes[a];
    if (!ax.has_allan || !ax.allan_error.empty()) {
      os << "| " << kAxisLabels[a] << " | n/a | n/a | n/a | n/a | n/a |\n";
      continue;
    }
    if (IsGyroAxis(a)) {
      const GyroNoiseTermsPhysical p = GyroTermsToPhysical(ax.allan_terms);
      std::snprintf(buf, sizeof(buf), "| %s | %.4g | %.4g | %.4g | %.4g | %.4g |\n",
                    kAxisLabels[a], p.arw_deg_per_sqrt_h, p.bias_instability_deg_per_h,
                    p.rrw_deg_per_h_per_sqrt_h, p.gm_sigma_deg_per_h, p.gm_tc_s);
    } else {
      const AccelNoiseTermsPhysical p = AccelTermsToPhysical(ax.allan_terms);
      std::snprintf(buf, sizeof(buf), "| %s | %.4g | %.4g | %.4g | %.4g | %.4g |\n",
                    kAxisLabels[a], p.vrw_m_per_s_per_sqrt_h, p.bias_instability_ug,
                    p.rrw_m_per_s_per_h_per_sqrt_h, p.gm_sigma_ug, p.gm_tc_s);
    }
    os << buf;
  }
  return os.str();
}

double RecordRateHz(const ImuData& imu) {
  const std::vector<ImuSample>& s = imu.samples;
  const double span = s.back().t - s.front().t;
  const double n = static_cast<double>(s.size() - 1);
  if (!(span > 0.0)) return 1.0 / imu.stats.nominal_dt;
  const double t_abs = std::max(std::abs(s.front().t), std::abs(s.back().t));
  const double resolution =
      std::max(1e-6, 2.0 * (std::nextafter(t_abs, 2.0 * t_abs + 1.0) - t_abs));
  const double rate = n / span;
  const double rounded = std::round(rate);
  // span = n / rate_true +- 2 resolutions (two stamps).
  if (rounded >= 1.0 && std::abs(span - n / rounded) <= 2.0 * resolution) return rounded;
  return rate;
}

}  // namespace bridgenav::identification
