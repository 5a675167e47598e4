// The noise model that `bridgenav identify` writes, judged by what the
// filters take from it: the Allan deviation computed analytically from its
// used terms (white noise + one 1GMP per axis, NoiseModelAvar) against the
// measured Allan deviation of a HELD-OUT simulated static record (same
// profile, another seed), whose truth is known (sim::TrueNoiseModel, the
// noise_model_true.yaml of `bridgenav simulate`). Label: statistical.
//
// Tolerance (derived, not tuned): at each tau the measured ADEV has the
// relative 1-sigma error s(tau) = 1/sqrt(2 (K - 1)), K = T / tau clusters
// (IEEE 952 annex C; conservative for the overlapping estimator). The model
// was identified on a record of the same length; its ML estimate uses the
// whole record, so its ADEV error at tau is taken as at most that of one
// ADEV point of such a record: s(tau) again. Independent records: the ratio
// model / measured - 1 has 1-sigma sqrt(2) s(tau); the test allows 3 of
// those, tol(tau) = 3 sqrt(2) s(tau), over tau = 1 s .. T/20 (K >= 20).
// Below 1 s the quantisation (informative, not a filter term) shows: for the
// accelerometer at 50 Hz 3 Q^2 / tau^2 is 8 % of the AVAR at 0.1 s, 0.08 %
// at 1 s.
//
// Power of the check: a 1GMP sigma 33 % too large (the smallest excess that
// issue 7 measured for the old files, which added the Allan B and K to the
// 1GMP) must fail it.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/noise_model.h"
#include "core/types.h"
#include "identification/allan.h"
#include "identification/allan_fit.h"
#include "identification/pipeline.h"
#include "sim/imu_error_model.h"
#include "tests/identification/static_record.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav::identification {
namespace {

const AxisNoiseModel& Axis(const ImuNoiseModel& m, int a) {
  return (IsGyroAxis(a) ? m.gyro : m.accel)[SensorComponent(a)];
}

// The AVAR of the file as identify wrote it before version 2: the used terms
// plus the Allan bias instability and random walk (now informative).
double OldFileAvar(const AxisNoiseModel& axis, double tau_s) {
  AllanNoiseTerms t;
  t.bias_instability = axis.informative.bias_instability.value_or(0.0);
  t.rate_random_walk = axis.informative.random_walk.value_or(0.0);
  return NoiseModelAvar(axis, tau_s) + AllanModelAvar(t, tau_s);
}

struct Worst {
  double excess = -1e300;  // max over tau of |ratio - 1| - tol
  double ratio_m1 = 0.0;   // ratio - 1 there
  double tau_s = 0.0;
};

void Track(double ratio_m1, double tol, double tau_s, Worst* w) {
  if (std::fabs(ratio_m1) - tol > w->excess) *w = {std::fabs(ratio_m1) - tol, ratio_m1, tau_s};
}

struct Check {
  Worst used, old_file, truth, inflated;
  double used_sum_log2 = 0.0, old_sum_log2 = 0.0;  // sum over tau of log(ratio)^2
};

// Compares, per axis, the model's analytic ADEV with the held-out curve and
// prints a row per octave of tau.
std::array<Check, kNumAxes> CompareWithHeldOut(
    const ImuNoiseModel& model, const ImuNoiseModel& truth,
    const std::array<std::vector<double>, kNumAxes>& held_out, double dt, double duration_s,
    double tau_min_s, double tau_max_s, const std::string& title) {
  std::array<Check, kNumAxes> out;
  const double tau_max = std::min(tau_max_s, duration_s / 20.0);
  std::printf("\n#### %s: model ADEV / held-out ADEV - 1 (T = %.0f s)\n\n", title.c_str(),
              duration_s);
  std::printf("| axis | tau [s] | tol | used terms | old file (+B+K) | truth file |\n");
  std::printf("|---|---:|---:|---:|---:|---:|\n");
  for (int a = 0; a < kNumAxes; ++a) {
    const int64_t n = static_cast<int64_t>(held_out[a].size());
    const auto curve =
        OverlappingAllanVariance(held_out[a], dt, DenseClusterSizes(n, 10), AllanOptions());
    EXPECT_TRUE(curve.ok()) << curve.status().message();
    if (!curve.ok()) continue;
    double next_print = tau_min_s;
    for (const AllanPoint& p : *curve) {
      if (p.tau_s < tau_min_s * (1.0 - 1e-9) || p.tau_s > tau_max) continue;
      const double s = 1.0 / std::sqrt(2.0 * (duration_s / p.tau_s - 1.0));
      const double tol = 3.0 * std::sqrt(2.0) * s;
      const double used = std::sqrt(NoiseModelAvar(Axis(model, a), p.tau_s) / p.avar) - 1.0;
      const double old = std::sqrt(OldFileAvar(Axis(model, a), p.tau_s) / p.avar) - 1.0;
      const double tru = std::sqrt(NoiseModelAvar(Axis(truth, a), p.tau_s) / p.avar) - 1.0;
      AxisNoiseModel inflated = Axis(model, a);
      inflated.gm_sigma *= 1.33;
      Track(used, tol, p.tau_s, &out[a].used);
      Track(old, tol, p.tau_s, &out[a].old_file);
      Track(std::sqrt(NoiseModelAvar(inflated, p.tau_s) / p.avar) - 1.0, tol, p.tau_s,
            &out[a].inflated);
      out[a].used_sum_log2 += std::pow(std::log1p(used), 2);
      out[a].old_sum_log2 += std::pow(std::log1p(old), 2);
      // The truth file is not identified from a record: only the held-out
      // curve's own error, 3 s(tau).
      Track(tru, 3.0 * s, p.tau_s, &out[a].truth);
      if (p.tau_s >= next_print * (1.0 - 1e-9)) {
        std::printf("| %s | %.1f | %.3f | %+.3f | %+.3f | %+.3f |\n", AxisLabel(a), p.tau_s, tol,
                    used, old, tru);
        next_print = p.tau_s * 3.16;  // two rows per decade
      }
    }
  }
  std::fflush(stdout);
  return out;
}

PipelineOptions MlAndAllan() {
  PipelineOptions o;
  o.lods = {};
  o.methods = {IdentMethod::kMl, IdentMethod::kAllan};
  o.threads = 2;
  return o;
}

// The model `identify` writes (default method ml), through the file.
ImuNoiseModel IdentifyAndWrite(const std::array<std::vector<double>, kNumAxes>& series,
                               double dt, IdentMethod method = IdentMethod::kMl) {
  const auto r = IdentifyRateSeries(series, dt, MlAndAllan());
  EXPECT_TRUE(r.ok()) << r.status().message();
  NoiseModelChoice choice;
  choice.gm_method = method;
  choice.imu_name = "held_out_check";
  const auto model = BuildNoiseModel(*r, choice);
  EXPECT_TRUE(model.ok()) << model.status().message();
  const bridgenav::testing::TempDir tmp("bridgenav_nm_allan");
  EXPECT_TRUE(WriteNoiseModel(*model, tmp.File("model.yaml")).ok());
  const auto back = ReadNoiseModel(tmp.File("model.yaml"));
  EXPECT_TRUE(back.ok()) << back.status().message();
  return *back;
}

// White + one 1GMP per axis (the class the filters use) with the micro-iBB-
// like white noise, quantisation and 1GMP sigmas, correlation times that a
// 4-hour record resolves (beta T >= 36), at 50 Hz (the low-frequency terms
// that matter here do not depend on the rate; 720 k samples per axis).
TEST(NoiseModelAllan, UsedTermsMatchHeldOutAllanDeviationWithinStatistics) {
  sim::ImuErrorProfile p = sim::MicroIbbLikeProfile();
  p.name = "micro_ibb_like_single_gm_50hz";
  p.sample_rate_hz = 50.0;
  p.gyro.gm2_sigma.setZero();
  p.accel.gm2_sigma.setZero();
  p.gyro.gm_tc_s = Eigen::Vector3d(100.0, 200.0, 400.0);
  p.accel.gm_tc_s = Eigen::Vector3d(150.0, 300.0, 250.0);
  ASSERT_TRUE(p.Validate().ok());
  const double dt = 1.0 / p.sample_rate_hz, duration_s = 4.0 * 3600.0;
  const ImuNoiseModel model = IdentifyAndWrite(SimulateStaticRates(p, duration_s, 20261218), dt);
  const auto held_out = SimulateStaticRates(p, duration_s, 20261219);
  const auto checks = CompareWithHeldOut(model, sim::TrueNoiseModel(p), held_out, dt, duration_s,
                                         1.0, 1e300, "White + 1GMP profile, 50 Hz");
  int inflated_fails = 0;
  for (int a = 0; a < kNumAxes; ++a) {
    const Check& c = checks[a];
    std::printf("%s: used %+.3f at %.0f s (excess over tol %+.3f); old file %+.3f at %.0f s; "
                "truth %+.3f\n",
                AxisLabel(a), c.used.ratio_m1, c.used.tau_s, c.used.excess, c.old_file.ratio_m1,
                c.old_file.tau_s, c.truth.ratio_m1);
    // The held-out curve agrees with the truth within its own error: the
    // statistical part of the tolerance is right.
    EXPECT_LE(c.truth.excess, 0.0) << AxisLabel(a) << " truth " << c.truth.ratio_m1 << " at "
                                   << c.truth.tau_s << " s";
    EXPECT_LE(c.used.excess, 0.0) << AxisLabel(a) << " used " << c.used.ratio_m1 << " at "
                                  << c.used.tau_s << " s";
    inflated_fails += c.inflated.excess > 0.0;
  }
  // The check sees a 33 % too large 1GMP sigma.
  EXPECT_GE(inflated_fails, 3);

  // --model_method allan: the white noise and the 1GMP of the Allan fit.
  const ImuNoiseModel allan =
      IdentifyAndWrite(SimulateStaticRates(p, duration_s, 20261218), dt, IdentMethod::kAllan);
  const auto allan_checks = CompareWithHeldOut(allan, sim::TrueNoiseModel(p), held_out, dt,
                                               duration_s, 1.0, 1e300, "Same, allan model");
  for (int a = 0; a < kNumAxes; ++a) {
    EXPECT_LE(allan_checks[a].used.excess, 0.0)
        << AxisLabel(a) << " allan " << allan_checks[a].used.ratio_m1 << " at "
        << allan_checks[a].used.tau_s << " s";
  }
}

// The full micro-iBB-like profile at 200 Hz over 2 h (the paper's long
// correlation times plus a second, faster component: no single 1GMP is
// exact). Printed for docs/identification.md. The single 1GMP that ML fits
// is a compromise between the two components, so no statistical tolerance
// holds over the hump (measured at seeds 31/32: up to +58 % at 100 s for
// acc x, a model-class error, not double counting; adding B and K makes it
// worse on five axes and, by chance, better on gyro y, where the 1GMP is
// 10 % low at 40 s). Asserted: where the white noise dominates (tau <= 4 s)
// the used terms agree within the statistical tolerance.
TEST(NoiseModelAllan, FullMicroIbbLikeProfileTable) {
  const sim::ImuErrorProfile p = sim::MicroIbbLikeProfile();
  const double dt = 1.0 / p.sample_rate_hz, duration_s = 7200.0;
  const ImuNoiseModel model = IdentifyAndWrite(SimulateStaticRates(p, duration_s, 31), dt);
  const auto held_out = SimulateStaticRates(p, duration_s, 32);
  const auto checks = CompareWithHeldOut(model, sim::TrueNoiseModel(p), held_out, dt, duration_s,
                                         1.0, 1e300, "Full micro-iBB-like profile, 200 Hz");
  const auto white = CompareWithHeldOut(model, sim::TrueNoiseModel(p), held_out, dt, duration_s,
                                        1.0, 4.0 * 1.0001, "Same, white-noise region");
  for (int a = 0; a < kNumAxes; ++a) {
    const Check& c = checks[a];
    std::printf("%s: used %+.3f at %.0f s (excess %+.3f); old file %+.3f at %.0f s (excess "
                "%+.3f); truth %+.3f at %.0f s; sum log^2 used %.3f old %.3f\n",
                AxisLabel(a), c.used.ratio_m1, c.used.tau_s, c.used.excess, c.old_file.ratio_m1,
                c.old_file.tau_s, c.old_file.excess, c.truth.ratio_m1, c.truth.tau_s,
                c.used_sum_log2, c.old_sum_log2);
    EXPECT_LE(white[a].used.excess, 0.0) << AxisLabel(a) << " used " << white[a].used.ratio_m1
                                         << " at " << white[a].used.tau_s << " s";
  }
}

}  // namespace
}  // namespace bridgenav::identification
