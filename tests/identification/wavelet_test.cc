#include "identification/wavelet.h"

#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "tests/identification/reference_data.h"
#include "sim/random.h"

namespace bridgenav {
namespace identification {
namespace {

const std::string kRefDir = BRIDGENAV_SHARED_DATA_DIR "/ident_reference";

WaveletFilters Make(const std::string& name) {
  StatusOr<WaveletFilters> f = MakeWavelet(name);
  CHECK(f.ok()) << f.status().message();
  return *f;
}

std::vector<double> RandomSignal(size_t n, uint64_t seed) {
  std::mt19937_64 gen(seed);
  bridgenav::sim::Normal normal;
  std::vector<double> x(n);
  double walk = 0.0;
  for (size_t i = 0; i < n; ++i) {
    walk += 0.1 * normal(gen);
    x[i] = walk + normal(gen);  // a trend plus noise exercises both bands
  }
  return x;
}

// ---------------------------------------------------------------------------
// Filter properties.

double Cross(const std::vector<double>& a, const std::vector<double>& b, int shift) {
  double s = 0.0;
  for (int k = 0; k < static_cast<int>(a.size()); ++k) {
    const int j = k + shift;
    if (j >= 0 && j < static_cast<int>(b.size())) s += a[k] * b[j];
  }
  return s;
}

void CheckFilterProperties(const std::string& name, int p) {
  SCOPED_TRACE(name);
  const WaveletFilters f = Make(name);
  const int L = 2 * p;
  ASSERT_EQ(f.length(), static_cast<size_t>(L));
  ASSERT_EQ(f.vanishing_moments, p);
  // Tolerances: each coefficient is a double rounded from a long double
  // solution (|error| <= 2^-53 |h_k|); a double sum of L <= 40 such terms
  // (sum |h_k| < 4) then carries at most ~L * 4 * 1.1e-16 ~ 2e-14 of
  // rounding, typically a few 1e-16.
  double sum = 0.0;
  for (double v : f.rec_lo) sum += v;
  EXPECT_NEAR(sum, std::sqrt(2.0), 2e-15);
  for (int m = 0; m < p; ++m) {
    // Double-shift orthonormality of the low- and high-pass filters and
    // their mutual orthogonality (Daubechies 1992, eq. 5.1.39).
    EXPECT_NEAR(Cross(f.dec_lo, f.dec_lo, 2 * m), m == 0 ? 1.0 : 0.0, 1e-15) << "m " << m;
    EXPECT_NEAR(Cross(f.dec_hi, f.dec_hi, 2 * m), m == 0 ? 1.0 : 0.0, 1e-15) << "m " << m;
    EXPECT_NEAR(Cross(f.dec_lo, f.dec_hi, 2 * m), 0.0, 1e-15) << "m " << m;
    EXPECT_NEAR(Cross(f.dec_lo, f.dec_hi, -2 * m), 0.0, 1e-15) << "m " << m;
  }
  // Vanishing moments: sum_k t_k^q g_k = 0 for q < p, g = rec_hi, with the
  // centred t_k = k - (L-1)/2 (equivalent, since lower moments vanish, and
  // better conditioned). Relative to the size of the terms.
  const double centre = (L - 1) / 2.0;
  for (int q = 0; q < p; ++q) {
    double s = 0.0, scale = 0.0;
    for (int k = 0; k < L; ++k) {
      const double term = std::pow(k - centre, q) * f.rec_hi[k];
      s += term;
      scale += std::abs(term);
    }
    EXPECT_LE(std::abs(s), 1e-14 * scale) << "moment " << q;
  }
  // The p-th moment is not zero: exactly p vanishing moments (it is far
  // above the rounding level 1e-14 * scale of the vanishing ones).
  {
    double s = 0.0, scale = 0.0;
    for (int k = 0; k < L; ++k) {
      const double term = std::pow(k - centre, p) * f.rec_hi[k];
      s += term;
      scale += std::abs(term);
    }
    EXPECT_GT(std::abs(s), 1e-10 * scale);
  }
  // pywt filter bank relations.
  for (int k = 0; k < L; ++k) {
    EXPECT_EQ(f.dec_lo[k], f.rec_lo[L - 1 - k]);
    EXPECT_EQ(f.rec_hi[k], (k % 2 ? -1.0 : 1.0) * f.dec_lo[k]);
    EXPECT_EQ(f.dec_hi[k], f.rec_hi[L - 1 - k]);
  }
}

TEST(WaveletFiltersTest, DaubechiesProperties) {
  for (int p = 1; p <= 10; ++p) CheckFilterProperties("db" + std::to_string(p), p);
}

TEST(WaveletFiltersTest, SymletProperties) {
  for (int p = 2; p <= 10; ++p) CheckFilterProperties("sym" + std::to_string(p), p);
}

TEST(WaveletFiltersTest, HigherOrdersStayOrthonormal) {
  for (int p : {12, 15, 20}) {
    CheckFilterProperties("db" + std::to_string(p), p);
    CheckFilterProperties("sym" + std::to_string(p), p);
  }
}

TEST(WaveletFiltersTest, ClosedFormHaarAndDb2) {
  // Closed forms (Daubechies 1988, CPAM 41, Table 1 / eq. 4.29):
  // haar h = [1, 1]/sqrt(2); db2 h = [1+r3, 3+r3, 3-r3, 1-r3] / (4 sqrt(2)).
  const WaveletFilters haar = Make("haar");
  ASSERT_EQ(haar.length(), 2u);
  EXPECT_NEAR(haar.rec_lo[0], std::sqrt(0.5), 1e-16);
  EXPECT_NEAR(haar.rec_lo[1], std::sqrt(0.5), 1e-16);
  const double r3 = std::sqrt(3.0), d = 4.0 * std::sqrt(2.0);
  const WaveletFilters db2 = Make("db2");
  const double expected[4] = {(1 + r3) / d, (3 + r3) / d, (3 - r3) / d, (1 - r3) / d};
  // The closed form evaluated in double carries ~3 roundings (~3e-16).
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(db2.rec_lo[k], expected[k], 4e-16) << k;
}

TEST(WaveletFiltersTest, DbIsMinimumPhaseAndSymIsLessAsymmetric) {
  // A minimum-phase filter has the largest partial energies sum_{k<=K} h_k^2
  // of all filters with the same |H| (Oppenheim & Schafer, sec. 5.6.4), so
  // dbN dominates symN there; symN has its energy centre nearer the middle.
  for (int p = 4; p <= 10; ++p) {
    SCOPED_TRACE(p);
    const WaveletFilters db = Make("db" + std::to_string(p));
    const WaveletFilters sym = Make("sym" + std::to_string(p));
    double e_db = 0.0, e_sym = 0.0, c_db = 0.0, c_sym = 0.0;
    for (int k = 0; k < 2 * p; ++k) {
      e_db += db.rec_lo[k] * db.rec_lo[k];
      e_sym += sym.rec_lo[k] * sym.rec_lo[k];
      EXPECT_GE(e_db, e_sym - 1e-15) << k;
      c_db += k * db.rec_lo[k] * db.rec_lo[k];
      c_sym += k * sym.rec_lo[k] * sym.rec_lo[k];
    }
    const double middle = (2 * p - 1) / 2.0;
    EXPECT_LT(std::abs(c_sym - middle), std::abs(c_db - middle));
  }
  // With one zero group (p <= 3) there is no choice: symN = dbN.
  for (int p = 2; p <= 3; ++p) {
    const WaveletFilters db = Make("db" + std::to_string(p));
    const WaveletFilters sym = Make("sym" + std::to_string(p));
    for (int k = 0; k < 2 * p; ++k) EXPECT_NEAR(db.rec_lo[k], sym.rec_lo[k], 1e-16);
  }
}

TEST(WaveletFiltersTest, SymletSelectionMatchesPywt) {
  // Spot values of pywt.Wavelet('symN').dec_lo (PyWavelets 1.x tables, which
  // are accurate to ~1e-12 only: e.g. their sym4 sums to sqrt(2) - 1e-12),
  // hence the 1e-11 tolerance; a different root selection or orientation
  // changes these values at the 1e-3 level.
  struct Spot {
    const char* name;
    int index;  // into pywt's dec_lo
    double value;
    bool reversed;  // ours is pywt's filter reversed in time (sym7)
  };
  const Spot spots[] = {
      {"sym4", 0, -0.07576571478927333, false},   {"sym4", 3, 0.8037387518059161, false},
      {"sym8", 0, -0.0033824159510061256, false}, {"sym8", 7, 0.7771857517005235, false},
      {"sym7", 0, 0.002681814568257878, true},    {"sym7", 8, 0.767764317003164, true},
      {"sym9", 0, 0.0014009155259146807, false},  {"sym10", 19, -0.00045932942100465878, false},
  };
  for (const Spot& s : spots) {
    const WaveletFilters f = Make(s.name);
    const int k = s.reversed ? static_cast<int>(f.length()) - 1 - s.index : s.index;
    EXPECT_NEAR(f.dec_lo[k], s.value, 1e-11) << s.name << "[" << s.index << "]";
  }
}

TEST(WaveletFiltersTest, RejectsUnknownNames) {
  for (const char* bad : {"db0", "db21", "sym1", "coif3", "db", "db4x", "", "bior2.2"}) {
    EXPECT_FALSE(MakeWavelet(bad).ok()) << bad;
  }
  EXPECT_FALSE(ParseWaveletMode("zero").ok());
  EXPECT_EQ(*ParseWaveletMode("per"), WaveletMode::kPeriodization);
  EXPECT_EQ(*ParseWaveletMode("symmetric"), WaveletMode::kSymmetric);
}

// ---------------------------------------------------------------------------
// Transform properties.

TEST(WaveletTransformTest, CoefficientLengthsAndMaxLevel) {
  const WaveletFilters db4 = Make("db4");
  EXPECT_EQ(DwtCoeffLength(100000, 8, WaveletMode::kSymmetric), 50003u);
  EXPECT_EQ(DwtCoeffLength(50003, 8, WaveletMode::kSymmetric), 25005u);
  EXPECT_EQ(DwtCoeffLength(100001, 8, WaveletMode::kPeriodization), 50001u);
  // pywt.dwt_max_level(100000, 8) = floor(log2(100000 / 7)) = 13.
  EXPECT_EQ(MaxLevel(100000, db4), 13);
  EXPECT_EQ(MaxLevel(7, db4), 0);
  EXPECT_EQ(MaxLevel(14, db4), 1);
  EXPECT_EQ(MaxLevel(13, db4), 0);
  EXPECT_EQ(MaxLevel(1u << 20, Make("haar")), 20);
}

TEST(WaveletTransformTest, BadLevelIsAnError) {
  const WaveletFilters db4 = Make("db4");
  const std::vector<double> x = RandomSignal(1000, 1);
  for (int level : {0, -1, MaxLevel(x.size(), db4) + 1}) {
    StatusOr<WaveletDecomposition> d = Wavedec(x, db4, WaveletMode::kSymmetric, level);
    ASSERT_FALSE(d.ok()) << level;
    EXPECT_NE(d.status().message().find("level"), std::string::npos);
    EXPECT_FALSE(ApproximationOnly(x, db4, WaveletMode::kPeriodization, level).ok());
    EXPECT_FALSE(ThresholdDenoise(x, db4, WaveletMode::kSymmetric, level, {}).ok());
  }
}

TEST(WaveletTransformTest, PerfectReconstruction) {
  // Orthogonal filters reconstruct exactly up to rounding: each output
  // sample is a sum of ~2L products per level, so errors of a few 1e-15
  // relative to max|x| (here ~30) are expected; 1e-12 leaves ample room.
  for (const char* name : {"haar", "db2", "db4", "db7", "sym5", "sym8", "db10"}) {
    const WaveletFilters f = Make(name);
    for (size_t n : {size_t{1000}, size_t{1001}, size_t{1023}, size_t{4096}, size_t{777}}) {
      const std::vector<double> x = RandomSignal(n, n);
      for (WaveletMode mode : {WaveletMode::kSymmetric, WaveletMode::kPeriodization}) {
        const int max_level = MaxLevel(n, f);
        for (int level : {1, 2, max_level}) {
          SCOPED_TRACE(std::string(name) + " n=" + std::to_string(n) + " " +
                       WaveletModeName(mode) + " L=" + std::to_string(level));
          StatusOr<WaveletDecomposition> d = Wavedec(x, f, mode, level);
          ASSERT_TRUE(d.ok()) << d.status().message();
          ASSERT_EQ(d->lengths.back(), n);
          const std::vector<double> y = Waverec(*d, f);
          ASSERT_EQ(y.size(), n);
          double err = 0.0, scale = 0.0;
          for (size_t i = 0; i < n; ++i) {
            err = std::max(err, std::abs(y[i] - x[i]));
            scale = std::max(scale, std::abs(x[i]));
          }
          EXPECT_LE(err, 1e-12 * scale);
        }
      }
    }
  }
}

TEST(WaveletTransformTest, PeriodizationIsOrthogonal) {
  // For even N the periodized transform is an orthogonal map: energy is
  // preserved (Parseval) to rounding.
  const WaveletFilters f = Make("db4");
  const std::vector<double> x = RandomSignal(4096, 7);
  StatusOr<WaveletDecomposition> d = Wavedec(x, f, WaveletMode::kPeriodization, 5);
  ASSERT_TRUE(d.ok());
  double ex = 0.0, ec = 0.0;
  for (double v : x) ex += v * v;
  for (double v : d->approx) ec += v * v;
  for (const auto& band : d->details)
    for (double v : band) ec += v * v;
  EXPECT_NEAR(ec / ex, 1.0, 1e-13);
}

TEST(WaveletTransformTest, PolynomialsHaveZeroDetailsInTheInterior) {
  // db4 has 4 vanishing moments: a cubic gives zero detail coefficients
  // wherever the filter does not touch the boundary.
  const WaveletFilters f = Make("db4");
  std::vector<double> x(256);
  for (size_t i = 0; i < x.size(); ++i) {
    const double t = i / 256.0;
    x[i] = 1.0 - 2.0 * t + 3.0 * t * t - 0.5 * t * t * t;
  }
  std::vector<double> cA, cD;
  Dwt(x, f, WaveletMode::kSymmetric, &cA, &cD);
  // Coefficient o reads x[2o+1-7 .. 2o+1]: interior for 3 <= o <= 127.
  for (size_t o = 3; o <= 127; ++o) EXPECT_NEAR(cD[o], 0.0, 1e-14) << o;
}

TEST(WaveletTransformTest, ApproximationOnlyIsAProjection) {
  // Periodized, even length: approximation-only reconstruction is the
  // orthogonal projection on the approximation space, so applying it twice
  // changes nothing and the residual is orthogonal to the result.
  const WaveletFilters f = Make("sym6");
  const std::vector<double> x = RandomSignal(2048, 3);
  const std::vector<double> a = *ApproximationOnly(x, f, WaveletMode::kPeriodization, 4);
  const std::vector<double> aa = *ApproximationOnly(a, f, WaveletMode::kPeriodization, 4);
  double dot = 0.0, diff = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    dot += (x[i] - a[i]) * a[i];
    diff = std::max(diff, std::abs(aa[i] - a[i]));
  }
  EXPECT_LE(diff, 1e-12);
  EXPECT_NEAR(dot, 0.0, 1e-9);  // terms ~ 1..100, 2048 of them
}

TEST(WaveletTransformTest, ThresholdRules) {
  EXPECT_EQ(ApplyThreshold(3.0, 1.0, true), 2.0);
  EXPECT_EQ(ApplyThreshold(-3.0, 1.0, true), -2.0);
  EXPECT_EQ(ApplyThreshold(0.5, 1.0, true), 0.0);
  EXPECT_EQ(ApplyThreshold(-3.0, 1.0, false), -3.0);
  EXPECT_EQ(ApplyThreshold(1.0, 1.0, false), 0.0);
}

TEST(WaveletTransformTest, ThresholdDenoisingRemovesWhiteNoise) {
  // A slow sine plus white noise (sigma = 0.5): the MAD estimate on the
  // finest level recovers sigma within a few percent (its relative standard
  // error is ~1.1/sqrt(N/2) = 0.5 % for N = 2^16), and the denoised signal is
  // much closer to the clean one than the noisy input.
  const size_t n = 1 << 16;
  std::mt19937_64 gen(42);
  bridgenav::sim::Normal normal;
  std::vector<double> clean(n), x(n);
  for (size_t i = 0; i < n; ++i) {
    clean[i] = std::sin(2.0 * M_PI * i / 4096.0);
    x[i] = clean[i] + 0.5 * normal(gen);
  }
  const WaveletFilters f = Make("sym8");
  for (bool soft : {true, false}) {
    ThresholdOptions opt;
    opt.soft = soft;
    StatusOr<ThresholdResult> r = ThresholdDenoise(x, f, WaveletMode::kSymmetric, 6, opt);
    ASSERT_TRUE(r.ok());
    EXPECT_NEAR(r->sigma[0], 0.5, 0.5 * 0.03);
    // N in sqrt(2 ln N) is the number of wavedec coefficients (MATLAB wden).
    size_t n_coeffs = 0;
    const WaveletDecomposition d = *Wavedec(x, f, WaveletMode::kSymmetric, 6);
    for (size_t i = 0; i + 1 < d.lengths.size(); ++i) n_coeffs += d.lengths[i];
    EXPECT_GT(n_coeffs, n);
    EXPECT_NEAR(r->threshold[0],
                r->sigma[0] * std::sqrt(2.0 * std::log(double(n_coeffs))), 1e-15);
    double mse_in = 0.0, mse_out = 0.0;
    for (size_t i = 0; i < n; ++i) {
      mse_in += (x[i] - clean[i]) * (x[i] - clean[i]);
      mse_out += (r->denoised[i] - clean[i]) * (r->denoised[i] - clean[i]);
    }
    EXPECT_LT(mse_out, 0.02 * mse_in) << "soft " << soft;
  }
  ThresholdOptions each;
  each.noise_scale = ThresholdOptions::NoiseScale::kEachLevel;
  StatusOr<ThresholdResult> r = ThresholdDenoise(x, f, WaveletMode::kSymmetric, 6, each);
  ASSERT_TRUE(r.ok());
  // White noise has the same level in every band of an orthogonal DWT.
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(r->sigma[j], 0.5, 0.5 * 0.1) << j;
}

TEST(WaveletTransformTest, IntoVariantsEqualValueVariants) {
  // Reused buffers and workspace (from a longer signal, other mode) must not
  // change any result.
  const WaveletFilters f = Make("db6");
  WaveletWorkspace ws;
  WaveletDecomposition dec;
  std::vector<double> out;
  const std::vector<double> big = RandomSignal(5000, 5);
  ASSERT_TRUE(WavedecInto(big, f, WaveletMode::kPeriodization, 7, &dec, &ws).ok());
  WaverecInto(dec, f, &out, &ws);
  const std::vector<double> x = RandomSignal(1999, 6);
  for (WaveletMode mode : {WaveletMode::kSymmetric, WaveletMode::kPeriodization}) {
    ASSERT_TRUE(WavedecInto(x, f, mode, 4, &dec, &ws).ok());
    const WaveletDecomposition ref = *Wavedec(x, f, mode, 4);
    EXPECT_EQ(dec.lengths, ref.lengths);
    EXPECT_EQ(dec.approx, ref.approx);
    EXPECT_EQ(dec.details, ref.details);
    WaverecInto(dec, f, &out, &ws);
    EXPECT_EQ(out, Waverec(ref, f));
    ASSERT_TRUE(ApproximationOnlyInto(x, f, mode, 4, &out, &ws).ok());
    // Approximation-only equals waverec with the details zeroed.
    WaveletDecomposition zeroed = ref;
    for (auto& band : zeroed.details) band.assign(band.size(), 0.0);
    const std::vector<double> expect = Waverec(zeroed, f);
    ASSERT_EQ(out.size(), expect.size());
    for (size_t i = 0; i < out.size(); ++i) EXPECT_NEAR(out[i], expect[i], 1e-15) << i;
  }
}

// ---------------------------------------------------------------------------
// Reference values (PyWavelets 1.1.1, see ident_reference/README.md).

class WaveletReferenceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!testing::IdentReferenceAvailable()) return;
    y_ = new std::vector<double>(testing::LoadReferenceSignal().y);
    ref_ = new YAML::Node(testing::ReferenceResults());
  }
  static void TearDownTestSuite() {
    delete y_;
    delete ref_;
    y_ = nullptr;
    ref_ = nullptr;
  }
  void SetUp() override {
    if (y_ == nullptr) GTEST_SKIP() << "reference data absent: " << kRefDir;
    ASSERT_EQ(y_->size(), 100000u);
  }
  static std::vector<double> Ref(const std::string& key) {
    const YAML::Node n = (*ref_)[key];
    CHECK(n) << "missing reference key " << key;
    return n.as<std::vector<double>>();
  }
  static std::vector<double>* y_;
  static YAML::Node* ref_;
};
std::vector<double>* WaveletReferenceTest::y_ = nullptr;
YAML::Node* WaveletReferenceTest::ref_ = nullptr;

// Relative difference with a floor of 1e-3 on the scale, so that values near
// zero are compared absolutely (the signal is ~1e-2 in size).
double RelDiff(double a, double b) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-3});
}

// pywt and this code differ only in summation order, so agreement is at the
// 1e-14 level; the brief requires 1e-10 (coefficients) and the issue ~1e-12.
constexpr double kRefTol = 1e-12;

TEST_F(WaveletReferenceTest, Db4AllLevelsAndModes) {
  const WaveletFilters db4 = Make("db4");
  const std::vector<double>& y = *y_;
  for (WaveletMode mode : {WaveletMode::kSymmetric, WaveletMode::kPeriodization}) {
    for (int level : {2, 6, 8}) {
      const std::string key = std::string("pywt.wavedec(y,'db4',mode='") +
                              WaveletModeName(mode) + "',level=" + std::to_string(level) + ")";
      SCOPED_TRACE(key);
      StatusOr<WaveletDecomposition> d = Wavedec(y, db4, mode, level);
      ASSERT_TRUE(d.ok());
      const std::vector<double> lengths = Ref(key + ".lengths");
      // pywt lists the band lengths (no signal length at the end).
      ASSERT_EQ(d->lengths.size(), lengths.size() + 1);
      for (size_t i = 0; i < lengths.size(); ++i) EXPECT_EQ(double(d->lengths[i]), lengths[i]);
      EXPECT_EQ(d->lengths.back(), y.size());
      const std::vector<double> ca = Ref(key + ".cA[0:3]");
      for (int i = 0; i < 3; ++i) EXPECT_LE(RelDiff(d->approx[i], ca[i]), kRefTol) << i;

      const std::vector<double> ya = *ApproximationOnly(y, db4, mode, level);
      ASSERT_EQ(ya.size(), y.size());
      const std::vector<double> samples = Ref(key + ".approx_only[0,1,2,50000,N-1]");
      const size_t idx[5] = {0, 1, 2, 50000, y.size() - 1};
      for (int i = 0; i < 5; ++i) EXPECT_LE(RelDiff(ya[idx[i]], samples[i]), kRefTol) << i;
      double sum = 0.0, sumsq = 0.0, res = 0.0;
      for (size_t i = 0; i < y.size(); ++i) {
        sum += ya[i];
        sumsq += ya[i] * ya[i];
        res += (y[i] - ya[i]) * (y[i] - ya[i]);
      }
      const std::vector<double> stats = Ref(key + ".approx_only.sum,sumsq,rms(y-ya)");
      // Sums of 1e5 terms: relative rounding of the sum itself ~1e-13.
      EXPECT_NEAR(sum, stats[0], 1e-10 * std::abs(stats[0]));
      EXPECT_NEAR(sumsq, stats[1], 1e-11 * stats[1]);
      EXPECT_NEAR(std::sqrt(res / y.size()), stats[2], 1e-11 * stats[2]);
    }
  }
}

TEST_F(WaveletReferenceTest, PeriodizationPowerOfTwoLength) {
  // "pywt periodization N=65536 approx-only first3,sum": y[0:65536], db4,
  // level 6 (the only level whose first samples match; the sum, i.e. the
  // mean, is preserved by every periodized approximation).
  const std::vector<double> y2(y_->begin(), y_->begin() + 65536);
  const std::vector<double> ya =
      *ApproximationOnly(y2, Make("db4"), WaveletMode::kPeriodization, 6);
  const std::vector<double> ref = Ref("pywt periodization N=65536 approx-only first3,sum");
  for (int i = 0; i < 3; ++i) EXPECT_LE(RelDiff(ya[i], ref[i]), kRefTol) << i;
  double sum = 0.0;
  for (double v : ya) sum += v;
  EXPECT_NEAR(sum, ref[3], 1e-10 * std::abs(ref[3]));
}

TEST_F(WaveletReferenceTest, FullLevel6SymmetricReconstruction) {
  const auto cols = testing::ReadGzTable(kRefDir + "/pywt_db4_L6_symmetric_approx.txt.gz", 1);
  ASSERT_FALSE(cols.empty());
  const std::vector<double>& ref = cols[0];
  ASSERT_EQ(ref.size(), y_->size());
  const std::vector<double> ya = *ApproximationOnly(*y_, Make("db4"), WaveletMode::kSymmetric, 6);
  double worst_abs = 0.0, worst_rel = 0.0;
  for (size_t i = 0; i < ref.size(); ++i) {
    worst_abs = std::max(worst_abs, std::abs(ya[i] - ref[i]));
    worst_rel = std::max(worst_rel, RelDiff(ya[i], ref[i]));
  }
  RecordProperty("max_abs_diff", std::to_string(worst_abs));
  EXPECT_LE(worst_abs, 1e-14);  // |values| < 0.1; rounding differences only
  EXPECT_LE(worst_rel, kRefTol);
}

TEST_F(WaveletReferenceTest, UniversalSoftThresholdMatchesWden) {
  // wden(y, 'sqtwolog', 's', 'sln', 6, 'db4') with symmetric extension.
  StatusOr<ThresholdResult> r =
      ThresholdDenoise(*y_, Make("db4"), WaveletMode::kSymmetric, 6, ThresholdOptions{});
  ASSERT_TRUE(r.ok());
  const std::vector<double> st = Ref("wden-like(sqtwolog,soft,sln,L6,db4,symmetric).sigma,thr");
  // sigma is a median of 50003 |cD1| values divided by 0.6745, thr =
  // sqrt(2 ln 100000) sigma: exact up to rounding of one coefficient.
  EXPECT_LE(RelDiff(r->sigma[0], st[0]), 1e-13);
  EXPECT_LE(RelDiff(r->threshold[0], st[1]), 1e-13);
  const std::vector<double> samples = Ref("wden-like(...).denoised[0,1,2,50000,N-1]");
  const size_t idx[5] = {0, 1, 2, 50000, y_->size() - 1};
  for (int i = 0; i < 5; ++i) EXPECT_LE(RelDiff(r->denoised[idx[i]], samples[i]), kRefTol) << i;
  const std::vector<double> stats = Ref("wden-like(...).sum,sumsq");
  double sum = 0.0, sumsq = 0.0;
  for (double v : r->denoised) {
    sum += v;
    sumsq += v * v;
  }
  EXPECT_NEAR(sum, stats[0], 1e-10 * std::abs(stats[0]));
  EXPECT_NEAR(sumsq, stats[1], 1e-11 * stats[1]);
}

}  // namespace
}  // namespace identification
}  // namespace bridgenav
