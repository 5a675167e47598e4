// Truth recovery of the identification pipeline on simulated static logs
// with KNOWN parameters (sim/imu_error_model.h on an error-free static
// record, fixed seeds). Prints, for every axis, method and LOD, the relative
// error of beta and sigma (the table of docs/identification.md:
//   identification_tests_statistical --gtest_filter='TruthRecovery*'
// ) and asserts
//  * the sound variant (ml: 1GMP + white ML on the raw series) within three
//    theoretical standard errors on records with beta T >= 100 and the
//    micro-iBB-like white noise;
//  * the bias of the paper's recipe (LOD denoising, AR(1) at full rate,
//    eq. 17) on the same records.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/types.h"
#include "identification/pipeline.h"
#include "sim/imu_error_model.h"
#include "tests/identification/static_record.h"

namespace bridgenav::identification {
namespace {

constexpr double kDt = 1.0 / 200.0;

struct TrueAxis {
  double sigma = 0.0;  // 1GMP steady-state std [u]
  double tc_s = 0.0;
};

std::array<TrueAxis, kNumAxes> Truth(const sim::ImuErrorProfile& p) {
  std::array<TrueAxis, kNumAxes> t;
  for (int i = 0; i < 3; ++i) {
    t[GyroAxis(i)] = {p.gyro.gm_sigma[i], p.gyro.gm_tc_s[i]};
    t[AccelAxis(i)] = {p.accel.gm_sigma[i], p.accel.gm_tc_s[i]};
  }
  return t;
}

// Prints one Markdown block: a row per method x LOD, per axis the relative
// errors beta/beta_true - 1 and sigma/sigma_true - 1 ("n/a": no 1GMP found).
void PrintTable(const std::string& title, const IdentificationResult& r,
                const std::array<TrueAxis, kNumAxes>& truth, double duration_s) {
  std::printf("\n#### %s (T = %.0f s, %zu samples per axis at %.0f Hz)\n\n", title.c_str(),
              duration_s, r.n_samples, 1.0 / r.dt_s);
  std::printf("| method | LOD |");
  for (int a = 0; a < kNumAxes; ++a) {
    std::printf(" %s beta err | %s sigma err |", AxisLabel(a), AxisLabel(a));
  }
  std::printf("\n|---|---|");
  for (int a = 0; a < kNumAxes; ++a) std::printf("---:|---:|");
  std::printf("\n| *true Tc (s), beta T* | |");
  for (int a = 0; a < kNumAxes; ++a) {
    std::printf(" %.0f s | %.0f |", truth[a].tc_s, duration_s / truth[a].tc_s);
  }
  std::printf("\n| *3 SE = 3 sqrt(2/(beta T))* | |");
  for (int a = 0; a < kNumAxes; ++a) {
    std::printf(" %.3f | |", 3.0 * std::sqrt(2.0 * truth[a].tc_s / duration_s));
  }
  std::printf("\n");
  for (const MethodEstimate& proto : r.axes[0].estimates) {
    const std::string lod = proto.lod == 0 ? "raw" : std::to_string(proto.lod);
    std::printf("| %s | %s |", IdentMethodName(proto.method), lod.c_str());
    for (int a = 0; a < kNumAxes; ++a) {
      const MethodEstimate* e = r.Find(a, proto.method, proto.lod);
      if (e == nullptr || !e->ok) {
        std::printf(" n/a | n/a |");
      } else {
        std::printf(" %+.3f | %+.3f |", e->beta_per_s * truth[a].tc_s - 1.0,
                    std::sqrt(e->sigma2) / truth[a].sigma - 1.0);
      }
    }
    std::printf("\n");
  }
  std::fflush(stdout);
}

PipelineOptions AllMethods() {
  PipelineOptions o;
  o.lods = {2, 6, 8};
  o.methods = {IdentMethod::kAcf, IdentMethod::kAcfLsq, IdentMethod::kYuleWalker,
               IdentMethod::kBurg, IdentMethod::kModifiedCovariance, IdentMethod::kMl,
               IdentMethod::kAllan};
  o.threads = 2;
  return o;
}

// White + one 1GMP per axis: the micro-iBB-like white noise, quantisation
// and turn-on bias, its 1GMP sigmas, no second coloured component, and
// correlation times short enough that a 2-hour record has beta T >= 100.
TEST(TruthRecovery, WhitePlusGaussMarkovSoundVariantWithinThreeSe) {
  sim::ImuErrorProfile p = sim::MicroIbbLikeProfile();
  p.name = "micro_ibb_like_single_gm";
  p.gyro.gm2_sigma.setZero();
  p.accel.gm2_sigma.setZero();
  p.gyro.gm_tc_s = Eigen::Vector3d(40.0, 55.0, 70.0);
  p.accel.gm_tc_s = Eigen::Vector3d(45.0, 60.0, 72.0);
  ASSERT_TRUE(p.Validate().ok());
  const double duration_s = 7200.0;
  const auto series = SimulateStaticRates(p, duration_s, 20261213);
  auto r = IdentifyRateSeries(series, kDt, AllMethods());
  ASSERT_TRUE(r.ok()) << r.status().message();
  const auto truth = Truth(p);
  PrintTable("White + 1GMP, micro-iBB-like white noise", *r, truth, duration_s);
  for (int a = 0; a < kNumAxes; ++a) {
    const double beta_t = duration_s / truth[a].tc_s;
    ASSERT_GE(beta_t, 100.0);
    // Relative standard error of beta of a 1GMP observed over T:
    // sqrt(2 / (beta T)) (asymptotic variance of the AR(1) pole, Brockwell &
    // Davis 1991, example 8.8.1: var(phi) = (1 - phi^2) / n, with phi =
    // exp(-beta dt), n = T / dt). For sigma^2 the same order holds (variance
    // of the sample variance of a 1GMP, 2 sigma^4 / (beta T)), so sigma has
    // half of it; we use the beta figure for both (conservative for sigma,
    // which also carries the white-noise separation).
    const double se = std::sqrt(2.0 / beta_t);
    const MethodEstimate* ml = r->Find(a, IdentMethod::kMl, 0);
    ASSERT_NE(ml, nullptr);
    ASSERT_TRUE(ml->ok) << ml->error;
    const double beta_err = ml->beta_per_s * truth[a].tc_s - 1.0;
    const double sigma_err = std::sqrt(ml->sigma2) / truth[a].sigma - 1.0;
    EXPECT_LT(std::fabs(beta_err), 3.0 * se) << AxisLabel(a);
    EXPECT_LT(std::fabs(sigma_err), 3.0 * se) << AxisLabel(a);
    // The paper's recipe on the same record: at LOD 2 the residual white
    // noise (3/4 of its band removed, the rest kept) pulls a1 far below
    // exp(-beta dt), so beta comes out many times too large (the white
    // noise here is ~40x the 1GMP per sample). Asserted: over 5x too large,
    // far outside the 3-SE band.
    for (IdentMethod m : {IdentMethod::kYuleWalker, IdentMethod::kBurg,
                          IdentMethod::kModifiedCovariance}) {
      const MethodEstimate* e = r->Find(a, m, 2);
      ASSERT_NE(e, nullptr);
      ASSERT_TRUE(e->ok) << e->error;
      EXPECT_GT(e->beta_per_s * truth[a].tc_s, 5.0) << AxisLabel(a) << " " << IdentMethodName(m);
      // At LOD 8 (band below 200 / 2^9 = 0.39 Hz) the smoothing itself
      // correlates successive samples: a1 is pulled towards 1. For the
      // accelerometers (white noise ~2-3x the 1GMP per sample) that wins and
      // beta comes out more than 50% low (measured: -93..-99%); for the gyros
      // (white ~40x) the two effects partly cancel (measured -35..-77% at
      // seed 20261213), so only the accelerometers are asserted.
      if (!IsGyroAxis(a)) {
        const MethodEstimate* e8 = r->Find(a, m, 8);
        ASSERT_NE(e8, nullptr);
        ASSERT_TRUE(e8->ok) << e8->error;
        EXPECT_LT(e8->beta_per_s * truth[a].tc_s - 1.0, -0.5)
            << AxisLabel(a) << " " << IdentMethodName(m);
      }
    }
  }
}

// The full micro-iBB-like profile: 1GMP with the paper's long correlation
// times (beta T = 3..9 on 2 h) plus a second, faster coloured component.
// No 1GMP model is exact here; the table shows what every method reports.
// Asserted: every estimate is finite, and the single 1GMP the sound variant
// fits to the sum of two exponentials has a correlation time between the
// two components' (measured: 3-50x shorter than the long one on 2 h).
TEST(TruthRecovery, FullMicroIbbLikeProfileTable) {
  const sim::ImuErrorProfile p = sim::MicroIbbLikeProfile();
  const double duration_s = 7200.0;
  const auto series = SimulateStaticRates(p, duration_s, 7);
  auto r = IdentifyRateSeries(series, kDt, AllMethods());
  ASSERT_TRUE(r.ok()) << r.status().message();
  const auto truth = Truth(p);
  PrintTable("Full micro-iBB-like profile (two coloured components)", *r, truth, duration_s);
  for (int a = 0; a < kNumAxes; ++a) {
    const MethodEstimate* ml = r->Find(a, IdentMethod::kMl, 0);
    ASSERT_NE(ml, nullptr);
    ASSERT_TRUE(ml->ok) << ml->error;
    const double tc2 = (IsGyroAxis(a) ? p.gyro.gm2_tc_s : p.accel.gm2_tc_s)[SensorComponent(a)];
    EXPECT_GT(ml->tc_s, tc2) << AxisLabel(a);
    EXPECT_LT(ml->tc_s, truth[a].tc_s) << AxisLabel(a);
    for (const MethodEstimate& e : r->axes[a].estimates) {
      if (e.ok) {
        EXPECT_TRUE(std::isfinite(e.beta_per_s) && std::isfinite(e.sigma2));
      }
    }
  }
}

}  // namespace
}  // namespace bridgenav::identification
