// Discrete wavelet transform with pywt conventions; see wavelet.h.
//
// Memory note: the kernels write into caller-owned buffers, and the
// multi-level routines ping-pong between the two buffers of a
// WaveletWorkspace, so repeated calls on long records touch no fresh memory
// (first-touch page faults cost ~9 ms per MB on the project machine, far
// more than the arithmetic: one db4 level on 1.44 M samples takes ~2 ms).
#include "identification/wavelet.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <glog/logging.h>

namespace bridgenav {
namespace identification {
namespace {

// Index into the half-sample symmetric extension of a length-n signal
// (x[-1] = x[0], x[n] = x[n-1]); period 2n, so any offset is valid.
inline long long SymmetricIndex(long long i, long long n) {
  const long long period = 2 * n;
  long long m = i % period;
  if (m < 0) m += period;
  return m < n ? m : period - 1 - m;
}

inline long long PeriodicIndex(long long i, long long n) {
  long long m = i % n;
  if (m < 0) m += n;
  return m;
}

// ----------------------------------------------------------------------------
// Analysis: a[o] = sum_j lo[j] x~[i0 + 2o - j], d[o] likewise with hi
// (pywt downsampling convolution), x~ the extended signal, i0 = 1
// ('symmetric') or L/2 ('periodization').

// Interior outputs (all taps inside x); F is a compile-time constant for the
// usual lengths so that the tap loop unrolls. hi == nullptr: low band only.
template <int F>
void AnalysisInterior(const double* x, const double* lo, const double* hi, long long i0,
                      long long o_begin, long long o_end, double* a, double* d) {
  for (long long o = o_begin; o < o_end; ++o) {
    const double* xi = x + i0 + 2 * o;
    double sa = 0.0;
    for (int j = 0; j < F; ++j) sa += lo[j] * xi[-j];
    a[o] = sa;
  }
  if (hi == nullptr) return;
  for (long long o = o_begin; o < o_end; ++o) {
    const double* xi = x + i0 + 2 * o;
    double sd = 0.0;
    for (int j = 0; j < F; ++j) sd += hi[j] * xi[-j];
    d[o] = sd;
  }
}

void AnalysisInteriorAnyLength(int F, const double* x, const double* lo, const double* hi,
                               long long i0, long long o_begin, long long o_end, double* a,
                               double* d) {
  for (long long o = o_begin; o < o_end; ++o) {
    const double* xi = x + i0 + 2 * o;
    double sa = 0.0, sd = 0.0;
    for (int j = 0; j < F; ++j) sa += lo[j] * xi[-j];
    a[o] = sa;
    if (hi == nullptr) continue;
    for (int j = 0; j < F; ++j) sd += hi[j] * xi[-j];
    d[o] = sd;
  }
}

// One analysis step of x[0..n) into a[0..out_len) (and d if hi != nullptr).
void AnalysisStep(const double* x, long long n, const double* lo, const double* hi, int F,
                  WaveletMode mode, double* a, double* d) {
  const long long out_len =
      static_cast<long long>(DwtCoeffLength(static_cast<size_t>(n), F, mode));
  const long long i0 = mode == WaveletMode::kSymmetric ? 1 : F / 2;
  const long long n_ext = mode == WaveletMode::kPeriodization ? n + (n % 2) : n;
  // Interior: i0 + 2o - (F-1) >= 0 and i0 + 2o <= n - 1.
  const long long o_begin = std::min(out_len, std::max(0LL, (F - i0) / 2));
  const long long o_end =
      std::max(o_begin, std::min(out_len, n - 1 - i0 >= 0 ? (n - 1 - i0) / 2 + 1 : 0));
  switch (F) {
#define BRIDGENAV_ANALYSIS_CASE(K)                              \
  case K:                                                       \
    AnalysisInterior<K>(x, lo, hi, i0, o_begin, o_end, a, d); \
    break;
    BRIDGENAV_ANALYSIS_CASE(2)
    BRIDGENAV_ANALYSIS_CASE(4)
    BRIDGENAV_ANALYSIS_CASE(6)
    BRIDGENAV_ANALYSIS_CASE(8)
    BRIDGENAV_ANALYSIS_CASE(10)
    BRIDGENAV_ANALYSIS_CASE(12)
    BRIDGENAV_ANALYSIS_CASE(14)
    BRIDGENAV_ANALYSIS_CASE(16)
    BRIDGENAV_ANALYSIS_CASE(18)
    BRIDGENAV_ANALYSIS_CASE(20)
#undef BRIDGENAV_ANALYSIS_CASE
    default:
      AnalysisInteriorAnyLength(F, x, lo, hi, i0, o_begin, o_end, a, d);
  }
  // Outputs near the ends read the extension.
  auto boundary = [&](long long o) {
    const long long i = i0 + 2 * o;
    double sa = 0.0, sd = 0.0;
    for (int j = 0; j < F; ++j) {
      // Periodization extends the padded signal (x[n] = x[n-1] if n odd).
      const long long k = mode == WaveletMode::kSymmetric
                               ? SymmetricIndex(i - j, n)
                               : std::min(PeriodicIndex(i - j, n_ext), n - 1);
      sa += lo[j] * x[k];
      if (hi != nullptr) sd += hi[j] * x[k];
    }
    a[o] = sa;
    if (hi != nullptr) d[o] = sd;
  };
  for (long long o = 0; o < o_begin; ++o) boundary(o);
  for (long long o = o_end; o < out_len; ++o) boundary(o);
}

// ----------------------------------------------------------------------------
// Synthesis as a gather over output samples m = 2p + r (r = 0, 1):
//   out[2p + r] = sum_{u<H} c[(p + t0[r] - u) mod n] rec[idx0[r] + 2u],
// summed over the approximation (rec_lo) and, if given, the detail (rec_hi)
// band; H = L/2.
//  - symmetric (pywt upsampling_convolution_valid_sf, the adjoint of the
//    analysis restricted to its "valid" part, x[m] = sum_k c[k]
//    rec[m + L - 2 - 2k]): t0 = H - 1, idx0 = r, indices never wrap;
//  - periodization (inverse = adjoint of the orthogonal periodized analysis,
//    x[m] = sum_o c[o mod n] rec[H - 1 + m - 2o]): with e = H - 1 + r,
//    idx0 = e mod 2 and t0 = (e - idx0) / 2.
struct SynthesisPlan {
  long long t0[2];
  int idx0[2];
};

SynthesisPlan PlanSynthesis(int H, WaveletMode mode) {
  SynthesisPlan plan;
  for (int r = 0; r < 2; ++r) {
    if (mode == WaveletMode::kSymmetric) {
      plan.t0[r] = H - 1;
      plan.idx0[r] = r;
    } else {
      const int e = H - 1 + r;
      plan.idx0[r] = e % 2;
      plan.t0[r] = (e - plan.idx0[r]) / 2;
    }
  }
  return plan;
}

template <int H>
void SynthesisInterior(const double* c, const double* dd, const double* rec_lo,
                       const double* rec_hi, long long p_begin, long long p_end,
                       const SynthesisPlan& plan, double* out) {
  for (long long p = p_begin; p < p_end; ++p) {
    for (int r = 0; r < 2; ++r) {
      const double* cp = c + p + plan.t0[r];
      const double* lo = rec_lo + plan.idx0[r];
      double s = 0.0;
      for (int u = 0; u < H; ++u) s += cp[-u] * lo[2 * u];
      if (dd != nullptr) {
        const double* dp = dd + p + plan.t0[r];
        const double* hi = rec_hi + plan.idx0[r];
        for (int u = 0; u < H; ++u) s += dp[-u] * hi[2 * u];
      }
      out[2 * p + r] = s;
    }
  }
}

void SynthesisInteriorAnyLength(int H, const double* c, const double* dd,
                                const double* rec_lo, const double* rec_hi, long long p_begin,
                                long long p_end, const SynthesisPlan& plan, double* out) {
  for (long long p = p_begin; p < p_end; ++p) {
    for (int r = 0; r < 2; ++r) {
      double s = 0.0;
      for (int u = 0; u < H; ++u) s += c[p + plan.t0[r] - u] * rec_lo[plan.idx0[r] + 2 * u];
      if (dd != nullptr) {
        for (int u = 0; u < H; ++u) s += dd[p + plan.t0[r] - u] * rec_hi[plan.idx0[r] + 2 * u];
      }
      out[2 * p + r] = s;
    }
  }
}

// Number of samples one synthesis step produces from n coefficients.
long long IdwtLength(long long n, int F, WaveletMode mode) {
  return mode == WaveletMode::kSymmetric ? 2 * n - F + 2 : 2 * n;
}

// One synthesis step from c (and dd if not null), n coefficients each,
// writing the first out_count (<= IdwtLength) samples of the result.
void SynthesisStep(const double* c, const double* dd, long long n, const WaveletFilters& f,
                   WaveletMode mode, long long out_count, double* out) {
  const int F = static_cast<int>(f.length());
  const int H = F / 2;
  CHECK_LE(out_count, IdwtLength(n, F, mode));
  const SynthesisPlan plan = PlanSynthesis(H, mode);
  const double* rec_lo = f.rec_lo.data();
  const double* rec_hi = f.rec_hi.data();
  // Interior pairs: every index p + t0[r] - u, u < H, inside [0, n).
  const long long full_pairs = out_count / 2;
  const long long t_min = std::min(plan.t0[0], plan.t0[1]);
  const long long t_max = std::max(plan.t0[0], plan.t0[1]);
  const long long p_begin = std::min(full_pairs, std::max(0LL, H - 1 - t_min));
  const long long p_end = std::max(p_begin, std::min(full_pairs, n - t_max));
  switch (H) {
#define BRIDGENAV_SYNTHESIS_CASE(K)                                                   \
  case K:                                                                             \
    SynthesisInterior<K>(c, dd, rec_lo, rec_hi, p_begin, p_end, plan, out); \
    break;
    BRIDGENAV_SYNTHESIS_CASE(1)
    BRIDGENAV_SYNTHESIS_CASE(2)
    BRIDGENAV_SYNTHESIS_CASE(3)
    BRIDGENAV_SYNTHESIS_CASE(4)
    BRIDGENAV_SYNTHESIS_CASE(5)
    BRIDGENAV_SYNTHESIS_CASE(6)
    BRIDGENAV_SYNTHESIS_CASE(7)
    BRIDGENAV_SYNTHESIS_CASE(8)
    BRIDGENAV_SYNTHESIS_CASE(9)
    BRIDGENAV_SYNTHESIS_CASE(10)
#undef BRIDGENAV_SYNTHESIS_CASE
    default:
      SynthesisInteriorAnyLength(H, c, dd, rec_lo, rec_hi, p_begin, p_end, plan, out);
  }
  // Remaining samples with wrapped indices (identity for valid indices).
  auto sample = [&](long long m) {
    const long long p = m / 2;
    const int r = static_cast<int>(m % 2);
    double s = 0.0;
    for (int u = 0; u < H; ++u) {
      const long long k = PeriodicIndex(p + plan.t0[r] - u, n);
      s += c[k] * rec_lo[plan.idx0[r] + 2 * u];
      if (dd != nullptr) s += dd[k] * rec_hi[plan.idx0[r] + 2 * u];
    }
    out[m] = s;
  };
  for (long long m = 0; m < 2 * p_begin; ++m) sample(m);
  for (long long m = 2 * p_end; m < out_count; ++m) sample(m);
}

// Band lengths of a level-`level` decomposition: len[0] = n, len[l] = band
// length at level l.
std::vector<long long> LevelLengths(size_t n, int F, WaveletMode mode, int level) {
  std::vector<long long> len(level + 1);
  len[0] = static_cast<long long>(n);
  for (int l = 1; l <= level; ++l) {
    len[l] = static_cast<long long>(DwtCoeffLength(static_cast<size_t>(len[l - 1]), F, mode));
  }
  return len;
}

// Scratch buffer holding the level-l approximation: levels alternate
// between the two workspace buffers, level 1 (the longest) in buffer 0.
std::vector<double>& LevelBuffer(WaveletWorkspace* ws, int l) { return ws->buffer[(l + 1) % 2]; }

// Sizes the workspace once, before any pointer into it is taken, so that
// later resizes within the capacity never move the buffers.
void ReserveWorkspace(const std::vector<long long>& len, WaveletWorkspace* ws) {
  if (len.size() > 1) ws->buffer[0].reserve(len[1]);
  if (len.size() > 2) ws->buffer[1].reserve(len[2]);
}

// Synthesis from the level-`level` approximation `approx` with detail bands
// details(l) (nullptr = zero) up to level 0, written to out (n samples).
// pywt.waverec trims an approximation one longer than the next band; here
// each step directly writes only len[l-1] samples, which is the same.
template <typename DetailFn>
void Reconstruct(const double* approx, const std::vector<long long>& len,
                 const WaveletFilters& f, WaveletMode mode, DetailFn details,
                 std::vector<double>* out, WaveletWorkspace* ws) {
  const int level = static_cast<int>(len.size()) - 1;
  out->resize(len[0]);
  const double* a = approx;
  for (int l = level; l >= 1; --l) {
    double* dst;
    if (l == 1) {
      dst = out->data();
    } else {
      std::vector<double>& buf = LevelBuffer(ws, l - 1);
      buf.resize(len[l - 1]);
      dst = buf.data();
    }
    CHECK_NE(dst, a) << "synthesis would overwrite its input";
    SynthesisStep(a, details(l), len[l], f, mode, len[l - 1], dst);
    a = dst;
  }
}

double Median(std::vector<double> v) {
  CHECK(!v.empty());
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  const double upper = v[mid];
  if (v.size() % 2) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + mid);
  return 0.5 * (lower + upper);
}

// Robust noise level of a detail band (Donoho & Johnstone 1994, sec. 4.2;
// MATLAB wnoisest uses the rounded constant 0.6745).
double NoiseSigma(const std::vector<double>& d) {
  std::vector<double> a(d.size());
  for (size_t i = 0; i < d.size(); ++i) a[i] = std::abs(d[i]);
  return Median(std::move(a)) / 0.6745;
}

Status CheckLevel(size_t n, const WaveletFilters& filters, int level) {
  const int max_level = MaxLevel(n, filters);
  if (level < 1 || level > max_level) {
    return Status::Error("field 'level': decomposition level " + std::to_string(level) + " outside [1, " +
                         std::to_string(max_level) + "] for " + std::to_string(n) +
                         " samples and wavelet " + filters.name);
  }
  return Status::Ok();
}

}  // namespace

StatusOr<WaveletMode> ParseWaveletMode(const std::string& name) {
  if (name == "symmetric" || name == "sym") return WaveletMode::kSymmetric;
  if (name == "periodization" || name == "per") return WaveletMode::kPeriodization;
  return Status::Error("field 'mode': unknown wavelet mode '" + name +
                       "' (expected symmetric or periodization)");
}

const char* WaveletModeName(WaveletMode mode) {
  return mode == WaveletMode::kSymmetric ? "symmetric" : "periodization";
}

int MaxLevel(size_t n, const WaveletFilters& filters) {
  const size_t L = filters.length();
  if (L <= 1 || n < L - 1) return 0;
  // floor(log2(n / (L-1))) by integer halving (exact, no rounding issue).
  int level = 0;
  size_t q = n / (L - 1);
  while (q > 1) {
    q /= 2;
    ++level;
  }
  return level;
}

size_t DwtCoeffLength(size_t n, size_t filter_length, WaveletMode mode) {
  if (mode == WaveletMode::kPeriodization) return (n + 1) / 2;
  return (n + filter_length - 1) / 2;
}

void Dwt(const std::vector<double>& x, const WaveletFilters& filters, WaveletMode mode,
         std::vector<double>* cA, std::vector<double>* cD) {
  CHECK(!x.empty()) << "Dwt of an empty signal";
  const int F = static_cast<int>(filters.length());
  CHECK_GE(F, 2);
  const size_t out_len = DwtCoeffLength(x.size(), F, mode);
  cA->resize(out_len);
  if (cD != nullptr) cD->resize(out_len);
  AnalysisStep(x.data(), static_cast<long long>(x.size()), filters.dec_lo.data(),
               cD != nullptr ? filters.dec_hi.data() : nullptr, F, mode, cA->data(),
               cD != nullptr ? cD->data() : nullptr);
}

std::vector<double> Idwt(const std::vector<double>& cA, const std::vector<double>& cD,
                         const WaveletFilters& filters, WaveletMode mode) {
  CHECK(cD.empty() || cD.size() == cA.size())
      << "Idwt band lengths differ: " << cA.size() << " vs " << cD.size();
  const int F = static_cast<int>(filters.length());
  const long long n = static_cast<long long>(cA.size());
  const long long out_len = IdwtLength(n, F, mode);
  CHECK_GT(out_len, 0) << "Idwt: " << n << " coefficients are too few for " << filters.name;
  std::vector<double> out(out_len);
  SynthesisStep(cA.data(), cD.empty() ? nullptr : cD.data(), n, filters, mode, out_len,
                out.data());
  return out;
}

Status WavedecInto(const std::vector<double>& x, const WaveletFilters& filters,
                   WaveletMode mode, int level, WaveletDecomposition* out,
                   WaveletWorkspace* workspace) {
  BRIDGENAV_RETURN_IF_ERROR(CheckLevel(x.size(), filters, level));
  WaveletWorkspace local;
  WaveletWorkspace* ws = workspace != nullptr ? workspace : &local;
  const int F = static_cast<int>(filters.length());
  const std::vector<long long> len = LevelLengths(x.size(), F, mode, level);
  ReserveWorkspace(len, ws);
  out->signal_length = x.size();
  out->mode = mode;
  out->details.resize(level);
  const double* a = x.data();
  for (int l = 1; l <= level; ++l) {
    std::vector<double>& d = out->details[level - l];
    d.resize(len[l]);
    double* dst;
    if (l == level) {
      out->approx.resize(len[l]);
      dst = out->approx.data();
    } else {
      std::vector<double>& buf = LevelBuffer(ws, l);
      buf.resize(len[l]);
      dst = buf.data();
    }
    AnalysisStep(a, len[l - 1], filters.dec_lo.data(), filters.dec_hi.data(), F, mode, dst,
                 d.data());
    a = dst;
  }
  out->lengths.assign(len.rbegin(), len.rend());
  out->lengths.insert(out->lengths.begin(), len[level]);
  return Status::Ok();
}

StatusOr<WaveletDecomposition> Wavedec(const std::vector<double>& x,
                                       const WaveletFilters& filters, WaveletMode mode,
                                       int level) {
  WaveletDecomposition dec;
  BRIDGENAV_RETURN_IF_ERROR(WavedecInto(x, filters, mode, level, &dec, nullptr));
  return dec;
}

void WaverecInto(const WaveletDecomposition& dec, const WaveletFilters& filters,
                 std::vector<double>* out, WaveletWorkspace* workspace) {
  const int level = dec.level();
  CHECK_GE(level, 1);
  CHECK_EQ(dec.lengths.size(), static_cast<size_t>(level) + 2) << "inconsistent decomposition";
  CHECK_EQ(dec.approx.size(), dec.lengths[0]);
  const int F = static_cast<int>(filters.length());
  const std::vector<long long> len = LevelLengths(dec.signal_length, F, dec.mode, level);
  for (int l = 1; l <= level; ++l) {
    const std::vector<double>& d = dec.details[level - l];
    CHECK_EQ(static_cast<long long>(dec.lengths[level - l + 1]), len[l])
        << "band lengths do not belong to " << dec.signal_length << " samples";
    CHECK(d.empty() || static_cast<long long>(d.size()) == len[l])
        << "detail band of level " << l << " has the wrong length";
  }
  WaveletWorkspace local;
  WaveletWorkspace* ws = workspace != nullptr ? workspace : &local;
  ReserveWorkspace(len, ws);
  Reconstruct(
      dec.approx.data(), len, filters, dec.mode,
      [&dec, level](int l) -> const double* {
        const std::vector<double>& d = dec.details[level - l];
        return d.empty() ? nullptr : d.data();
      },
      out, ws);
}

std::vector<double> Waverec(const WaveletDecomposition& dec, const WaveletFilters& filters) {
  std::vector<double> out;
  WaverecInto(dec, filters, &out, nullptr);
  return out;
}

Status ApproximationOnlyInto(const std::vector<double>& x, const WaveletFilters& filters,
                             WaveletMode mode, int level, std::vector<double>* out,
                             WaveletWorkspace* workspace) {
  CHECK(out != &x) << "ApproximationOnlyInto: output aliases the input";
  BRIDGENAV_RETURN_IF_ERROR(CheckLevel(x.size(), filters, level));
  WaveletWorkspace local;
  WaveletWorkspace* ws = workspace != nullptr ? workspace : &local;
  const int F = static_cast<int>(filters.length());
  const std::vector<long long> len = LevelLengths(x.size(), F, mode, level);
  ReserveWorkspace(len, ws);
  // Low band only on the way down; zero details on the way up.
  const double* a = x.data();
  for (int l = 1; l <= level; ++l) {
    std::vector<double>& buf = LevelBuffer(ws, l);
    buf.resize(len[l]);
    AnalysisStep(a, len[l - 1], filters.dec_lo.data(), nullptr, F, mode, buf.data(), nullptr);
    a = buf.data();
  }
  Reconstruct(
      a, len, filters, mode, [](int) -> const double* { return nullptr; }, out, ws);
  return Status::Ok();
}

StatusOr<std::vector<double>> ApproximationOnly(const std::vector<double>& x,
                                                const WaveletFilters& filters,
                                                WaveletMode mode, int level) {
  std::vector<double> out;
  BRIDGENAV_RETURN_IF_ERROR(ApproximationOnlyInto(x, filters, mode, level, &out, nullptr));
  return out;
}

double ApplyThreshold(double v, double t, bool soft) {
  const double a = std::abs(v);
  if (soft) return a <= t ? 0.0 : std::copysign(a - t, v);
  return a > t ? v : 0.0;
}

StatusOr<ThresholdResult> ThresholdDenoise(const std::vector<double>& x,
                                           const WaveletFilters& filters, WaveletMode mode,
                                           int level, const ThresholdOptions& options) {
  BRIDGENAV_ASSIGN_OR_RETURN(WaveletDecomposition dec,
                             Wavedec(x, filters, mode, level));  // error: bad level
  // Universal threshold sqrt(2 ln N). MATLAB wden applies thselect
  // ('sqtwolog') to the wavedec coefficient vector C, so N is the total
  // number of coefficients (approximation + details), slightly above the
  // signal length in symmetric mode (100039 for 100000 samples, db4, L6).
  size_t n_coeffs = dec.approx.size();
  for (const auto& d : dec.details) n_coeffs += d.size();
  const double universal = std::sqrt(2.0 * std::log(static_cast<double>(n_coeffs)));
  ThresholdResult result;
  result.sigma.assign(level, 1.0);
  result.threshold.assign(level, universal);
  const double sigma_first = NoiseSigma(dec.details[level - 1]);
  for (int j = 1; j <= level; ++j) {  // j = decomposition level, 1 = finest
    std::vector<double>& d = dec.details[level - j];
    double sigma = 1.0;
    switch (options.noise_scale) {
      case ThresholdOptions::NoiseScale::kFirstLevel:
        sigma = sigma_first;
        break;
      case ThresholdOptions::NoiseScale::kEachLevel:
        sigma = NoiseSigma(d);
        break;
      case ThresholdOptions::NoiseScale::kNone:
        break;
    }
    const double thr = universal * sigma;
    result.sigma[j - 1] = sigma;
    result.threshold[j - 1] = thr;
    for (double& v : d) {
      v = ApplyThreshold(v, thr, options.soft);
      if (v != 0.0) ++result.kept_coefficients;
    }
    result.total_coefficients += d.size();
  }
  result.denoised = Waverec(dec, filters);
  return result;
}

}  // namespace identification
}  // namespace bridgenav
