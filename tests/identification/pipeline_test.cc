#include "identification/pipeline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "identification/autocovariance.h"
#include "identification/gm_acf_fit.h"
#include "tests/test_util/temp_dir.h"
#include "sim/random.h"

namespace bridgenav::identification {
namespace {

// Six axes of 1GMP (sigma, Tc) + white (sigma_v) + constant, exact
// discretisation, 2^15 samples at 100 Hz (328 s): small enough for a unit
// test, long enough (T / Tc >= 30) for every method to find a 1GMP. The
// accelerometer axes are drawn first (Tc 4, 5, 6 s), then the gyros (Tc 7,
// 8, 9 s): the draw order of the record as first written, so its numbers do
// not depend on the axis order of the arrays.
std::array<std::vector<double>, kNumAxes> SmallRecord(uint64_t seed, double dt) {
  std::mt19937_64 gen(seed);
  bridgenav::sim::Normal normal(0.0, 1.0);
  const int n = 1 << 15;
  std::array<std::vector<double>, kNumAxes> s;
  int draw = 0;
  for (const bool gyro : {false, true}) {
    for (int i = 0; i < 3; ++i, ++draw) {
      const int a = gyro ? GyroAxis(i) : AccelAxis(i);
      const double sigma = gyro ? 1e-3 : 2e-3;
      const double tc = 4.0 + draw;
      const double sigma_v = gyro ? 3e-3 : 4e-3;
      const double offset = !gyro && i == 2 ? 9.8 : 0.01 * draw;
      const double phi = std::exp(-dt / tc);
      const double q = sigma * std::sqrt(1.0 - phi * phi);
      double x = sigma * normal(gen);
      s[a].resize(n);
      for (int k = 0; k < n; ++k) {
        x = phi * x + q * normal(gen);
        s[a][k] = offset + x + sigma_v * normal(gen);
      }
    }
  }
  return s;
}

PipelineOptions SmallOptions() {
  PipelineOptions o;
  o.lods = {2, 4};
  o.methods = {IdentMethod::kAcf, IdentMethod::kAcfLsq, IdentMethod::kYuleWalker,
               IdentMethod::kBurg, IdentMethod::kModifiedCovariance, IdentMethod::kMl,
               IdentMethod::kAllan};
  o.acf_max_lag_s = 100.0;
  return o;
}

TEST(Pipeline, EveryMethodLodAxisPresentFiniteAndEqualToBuildingBlocks) {
  const double dt = 0.01;
  const auto series = SmallRecord(11, dt);
  PipelineOptions o = SmallOptions();
  int progress_calls = 0;
  double last_fraction = 0.0;
  o.progress = [&](const std::string&, double f) {
    ++progress_calls;
    EXPECT_GE(f, last_fraction);
    last_fraction = f;
  };
  auto r = IdentifyRateSeries(series, dt, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  // 6 axes x (2 LODs + ml + allan) steps.
  EXPECT_EQ(progress_calls, 6 * 4);
  EXPECT_DOUBLE_EQ(last_fraction, 1.0);
  auto filters = MakeWavelet("db4");
  ASSERT_TRUE(filters.ok());
  for (int a = 0; a < kNumAxes; ++a) {
    for (IdentMethod m : o.methods) {
      for (int lod : MethodUsesLod(m) ? o.lods : std::vector<int>{0}) {
        const MethodEstimate* e = r->Find(a, m, lod);
        ASSERT_NE(e, nullptr) << AxisLabel(a) << " " << IdentMethodName(m) << " " << lod;
        ASSERT_TRUE(e->ok) << AxisLabel(a) << " " << IdentMethodName(m) << " " << lod << ": "
                           << e->error;
        EXPECT_TRUE(std::isfinite(e->sigma_w2) && e->sigma_w2 > 0.0);
        EXPECT_TRUE(std::isfinite(e->beta_per_s) && e->beta_per_s > 0.0);
        EXPECT_NEAR(e->tc_s * e->beta_per_s, 1.0, 1e-12);
        // Eq. 12 ties the three numbers together for every method.
        EXPECT_NEAR(e->sigma_w2 / (e->sigma2 * (1.0 - std::exp(-2.0 * e->beta_per_s * dt))),
                    1.0, 1e-9);
      }
    }
    // The paper's recipe equals the building blocks called directly
    // (bit-identical: same code path, same inputs).
    for (int lod : o.lods) {
      auto den = ApproximationOnly(series[a], *filters, WaveletMode::kSymmetric, lod);
      ASSERT_TRUE(den.ok());
      for (auto [im, am] : {std::pair{IdentMethod::kYuleWalker, ArMethod::kYuleWalker},
                            std::pair{IdentMethod::kBurg, ArMethod::kBurg},
                            std::pair{IdentMethod::kModifiedCovariance,
                                      ArMethod::kModifiedCovariance}}) {
        auto gm = GaussMarkovByAr1(*den, dt, am);
        ASSERT_TRUE(gm.ok());
        const MethodEstimate* e = r->Find(a, im, lod);
        EXPECT_EQ(e->beta_per_s, gm->beta_per_s);
        EXPECT_EQ(e->sigma_w2, gm->driving_noise_variance);
        EXPECT_EQ(e->sigma2, gm->sigma2);
      }
      auto acov = Autocovariance(*den, 10000);
      ASSERT_TRUE(acov.ok());
      auto fit = FitGmAcfOneOverE(*acov, dt, 0);
      ASSERT_TRUE(fit.ok());
      EXPECT_EQ(r->Find(a, IdentMethod::kAcf, lod)->beta_per_s, fit->beta_per_s);
      EXPECT_EQ(r->Find(a, IdentMethod::kAcf, lod)->sigma2, fit->sigma2);
    }
    auto ml = FitGaussMarkovWhiteMl(series[a], dt);
    ASSERT_TRUE(ml.ok());
    EXPECT_EQ(r->Find(a, IdentMethod::kMl, 0)->beta_per_s, ml->beta_per_s);
    EXPECT_EQ(r->Find(a, IdentMethod::kMl, 0)->sigma2, ml->sigma * ml->sigma);
    EXPECT_FALSE(r->axes[a].allan_curve.empty());
    EXPECT_TRUE(r->axes[a].allan_error.empty()) << r->axes[a].allan_error;
  }
}

// Threads only split the axes: the result is bit-identical.
TEST(Pipeline, ThreadsDoNotChangeTheResult) {
  const double dt = 0.01;
  const auto series = SmallRecord(5, dt);
  PipelineOptions o = SmallOptions();
  o.methods = {IdentMethod::kAcf, IdentMethod::kBurg, IdentMethod::kMl};
  auto r1 = IdentifyRateSeries(series, dt, o);
  o.threads = 3;
  auto r3 = IdentifyRateSeries(series, dt, o);
  ASSERT_TRUE(r1.ok() && r3.ok());
  EXPECT_EQ(Table2Csv(*r1), Table2Csv(*r3));
}

TEST(Pipeline, NoiseModelRoundTripAndChoice) {
  const double dt = 0.01;
  const auto series = SmallRecord(3, dt);
  auto r = IdentifyRateSeries(series, dt, SmallOptions());
  ASSERT_TRUE(r.ok()) << r.status().message();
  NoiseModelChoice choice;
  choice.imu_name = "test_imu";
  auto model = BuildNoiseModel(*r, choice);
  ASSERT_TRUE(model.ok()) << model.status().message();
  EXPECT_DOUBLE_EQ(model->rate_hz, 100.0);
  for (int i = 0; i < 3; ++i) {
    const MethodEstimate* acc = r->Find(AccelAxis(i), IdentMethod::kMl, 0);
    const MethodEstimate* gyr = r->Find(GyroAxis(i), IdentMethod::kMl, 0);
    EXPECT_DOUBLE_EQ(model->accel[i].gm_beta_per_s, acc->beta_per_s);
    EXPECT_DOUBLE_EQ(model->gyro[i].gm_sigma, std::sqrt(gyr->sigma2));
    EXPECT_EQ(model->gyro[i].method, "gm_white_ml");
    EXPECT_EQ(model->gyro[i].lod, 0);
    // White density from the Allan fit: the simulated sigma_v sqrt(dt)
    // (4e-4 acc, 3e-4 gyro) within 10% (the fit over 3e4 samples is good to
    // a few percent).
    EXPECT_NEAR(model->accel[i].white_noise_density / (4e-3 * std::sqrt(dt)), 1.0, 0.1);
    EXPECT_NEAR(model->gyro[i].white_noise_density / (3e-3 * std::sqrt(dt)), 1.0, 0.1);
  }
  const bridgenav::testing::TempDir tmp;
  const std::string path = tmp.File("model.yaml");
  ASSERT_TRUE(WriteNoiseModel(*model, path).ok());
  auto back = ReadNoiseModel(path);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(NoiseModelToYaml(*back), NoiseModelToYaml(*model));

  choice.gm_method = IdentMethod::kBurg;
  choice.lod = 4;
  auto burg = BuildNoiseModel(*r, choice);
  ASSERT_TRUE(burg.ok()) << burg.status().message();
  EXPECT_EQ(burg->accel[0].method, "burg");
  EXPECT_EQ(burg->accel[0].lod, 4);
  EXPECT_DOUBLE_EQ(burg->accel[0].gm_beta_per_s,
                   r->Find(AccelAxis(0), IdentMethod::kBurg, 4)->beta_per_s);
  choice.lod = 6;  // not run
  EXPECT_FALSE(BuildNoiseModel(*r, choice).ok());

  // Default choice: ml when it ran; without ml and allan, Burg.
  auto def = DefaultNoiseModelMethod(*r, 2);
  ASSERT_TRUE(def.ok());
  EXPECT_EQ(*def, IdentMethod::kMl);
  PipelineOptions o = SmallOptions();
  o.methods = {IdentMethod::kYuleWalker, IdentMethod::kBurg};
  auto r2 = IdentifyRateSeries(series, dt, o);
  ASSERT_TRUE(r2.ok());
  def = DefaultNoiseModelMethod(*r2, 4);
  ASSERT_TRUE(def.ok());
  EXPECT_EQ(*def, IdentMethod::kBurg);
  EXPECT_FALSE(DefaultNoiseModelMethod(*r2, 6).ok());  // LOD 6 not run
}

TEST(Pipeline, TablesHaveEveryRowAndColumn) {
  const double dt = 0.01;
  auto r = IdentifyRateSeries(SmallRecord(2, dt), dt, SmallOptions());
  ASSERT_TRUE(r.ok());
  const std::string md = Table2Markdown(*r);
  for (const char* s : {"Gyr x", "Gyr y", "Gyr z", "Acc x", "Acc y", "Acc z", "2 LODs", "4 LODs",
                        "ACF-based", "YW-ARP-based", "BURG's-ARP-based", "MCOV-ARP-based",
                        "ML 1GMP+white", "Allan fit"}) {
    EXPECT_NE(md.find(s), std::string::npos) << s << "\n" << md;
  }
  EXPECT_EQ(md.find("n/a"), std::string::npos) << md;
  const std::string csv = Table2Csv(*r);
  // Header + 6 axes x (5 LOD methods x 2 LODs + ml + allan).
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 6 * 12);
  const std::string allan = AllanCurvesCsv(*r);
  EXPECT_NE(allan.find("gyr_z,"), std::string::npos);
}

// Where `bridgenav identify` writes the Allan curves (--allan_csv).
TEST(Pipeline, AllanCurvesCsvPathBesideTheTableOrTheModel) {
  // Explicit path or "none" win; the path is kept even without allan (the
  // caller reports that error).
  EXPECT_EQ(AllanCurvesCsvPath("curves.csv", true, "t.md", "m.yaml"), "curves.csv");
  EXPECT_EQ(AllanCurvesCsvPath("curves.csv", false, "", ""), "curves.csv");
  EXPECT_EQ(AllanCurvesCsvPath("none", true, "t.md", "m.yaml"), "");
  // Default: beside the table, else beside the noise model, extension dropped.
  EXPECT_EQ(AllanCurvesCsvPath("", true, "out/table2.md", "out/model.yaml"),
            "out/table2_allan.csv");
  EXPECT_EQ(AllanCurvesCsvPath("", true, "", "out/model.yaml"), "out/model_allan.csv");
  EXPECT_EQ(AllanCurvesCsvPath("", true, "a.d/table2", ""), "a.d/table2_allan.csv");
  EXPECT_EQ(AllanCurvesCsvPath("", true, "table2.v1.md", ""), "table2.v1_allan.csv");
  // No allan method or nothing to sit beside: no file.
  EXPECT_EQ(AllanCurvesCsvPath("", false, "t.md", "m.yaml"), "");
  EXPECT_EQ(AllanCurvesCsvPath("", true, "", ""), "");
}

TEST(Pipeline, FieldErrorNamesTheField) {
  EXPECT_EQ(FieldError("lod", "no LOD given").message(), "field 'lod': no LOD given");
}

TEST(Pipeline, BetaFormattedLikeThePaper) {
  EXPECT_EQ(FormatBetaAsInverse(1.0 / 2600.0), "1/2600");
  EXPECT_EQ(FormatBetaAsInverse(1.0 / 2613.7), "1/2610");
  EXPECT_EQ(FormatBetaAsInverse(1.0 / 380.0), "1/380");
  EXPECT_EQ(FormatBetaAsInverse(1.0 / 38.24), "1/38.2");
  EXPECT_EQ(FormatBetaAsInverse(0.0), "n/a");
}

TEST(Pipeline, BadInputIsAnError) {
  const double dt = 0.01;
  auto s = SmallRecord(1, dt);
  PipelineOptions o = SmallOptions();
  EXPECT_FALSE(IdentifyRateSeries(s, -1.0, o).ok());
  o.lods = {20};  // beyond pywt.dwt_max_level for 2^15 samples and db4
  auto r = IdentifyRateSeries(s, dt, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("lod"), std::string::npos) << r.status().message();
  o = SmallOptions();
  s[GyroAxis(1)][77] = std::nan("");
  r = IdentifyRateSeries(s, dt, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("gyr_y[77]"), std::string::npos) << r.status().message();
  s[GyroAxis(1)].pop_back();
  EXPECT_FALSE(IdentifyRateSeries(s, dt, o).ok());
  EXPECT_FALSE(ParseIdentMethodList("acf,foo").ok());
  EXPECT_FALSE(ParseIdentMethodList("yw,yw").ok());
  EXPECT_FALSE(ParseLodList("2,x").ok());
  auto lods = ParseLodList("2, 6,8");
  ASSERT_TRUE(lods.ok());
  EXPECT_EQ(*lods, (std::vector<int>{2, 6, 8}));
}

// A record with two separable coloured components on every axis (0.02 at
// 60 s + 0.03 at 3 s, white 0.0424 per sample at 100 Hz, 2 h): BIC chooses
// two, the model carries the dominant one with the Wald interval of the
// two-component fit in its uncertainty section (gm2_white_ml.h), and the
// two-component table prints the intervals.
TEST(Pipeline, TwoComponentFitWritesItsIntervalsIntoTheModel) {
  const double dt = 0.01;
  std::mt19937_64 gen(23);
  bridgenav::sim::Normal normal(0.0, 1.0);
  const double s1 = 0.02, tc1 = 60.0, s2 = 0.03, tc2 = 3.0, white = 0.0424;
  const double p1 = std::exp(-dt / tc1), p2 = std::exp(-dt / tc2);
  std::array<std::vector<double>, kNumAxes> series;
  for (std::vector<double>& y : series) {
    double x1 = s1 * normal(gen), x2 = s2 * normal(gen);
    y.resize(720000);
    for (double& v : y) {
      x1 = p1 * x1 + s1 * std::sqrt(1 - p1 * p1) * normal(gen);
      x2 = p2 * x2 + s2 * std::sqrt(1 - p2 * p2) * normal(gen);
      v = x1 + x2 + white * normal(gen);
    }
  }
  PipelineOptions o;
  o.methods = {IdentMethod::kMl};
  o.ml_two_components = true;
  auto r = IdentifyRateSeries(series, dt, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  NoiseModelChoice choice;
  auto model = BuildNoiseModel(*r, choice);
  ASSERT_TRUE(model.ok()) << model.status().message();
  int two = 0;
  for (int a = 0; a < kNumAxes; ++a) {
    const AxisIdentification& ax = r->axes[a];
    ASSERT_TRUE(ax.has_ml2) << ax.ml2_error;
    if (!ax.ml2.two_selected) continue;
    ++two;
    const AxisNoiseModel& m = (IsGyroAxis(a) ? model->gyro : model->accel)[SensorComponent(a)];
    ASSERT_TRUE(m.second_gm.has_value()) << a;
    ASSERT_TRUE(ax.ml2.has_intervals) << a;
    // The dominant component is the fast one (0.03 > 0.02).
    EXPECT_EQ(m.gm_beta_per_s, ax.ml2.fast.beta_per_s) << a;
    const NoiseTermUncertainty& b = m.uncertainty->gm_beta_per_s;
    EXPECT_NEAR(b.lo95, m.gm_beta_per_s * std::exp(-1.959963984540054 * ax.ml2.se_log_beta_fast),
                1e-12 * m.gm_beta_per_s) << a;
    EXPECT_NEAR(b.hi95 * b.lo95, m.gm_beta_per_s * m.gm_beta_per_s,
                1e-9 * m.gm_beta_per_s * m.gm_beta_per_s) << a;
    EXPECT_NEAR(*GmLogBetaStdDev(m), ax.ml2.se_log_beta_fast, 1e-12) << a;
    EXPECT_LT(m.uncertainty->gm_sigma.lo95, m.gm_sigma);
    EXPECT_GT(m.uncertainty->gm_sigma.hi95, m.gm_sigma);
  }
  EXPECT_GE(two, 5);
  // Choice two_components = false: the one-component fit, as without ml2.
  choice.two_components = false;
  auto one = BuildNoiseModel(*r, choice);
  ASSERT_TRUE(one.ok());
  EXPECT_FALSE(one->gyro[0].second_gm.has_value());
  EXPECT_EQ(one->gyro[0].gm_beta_per_s, r->axes[GyroAxis(0)].ml.beta_per_s);
  const std::string table = TwoComponentMarkdown(*r);
  EXPECT_NE(table.find("slow beta [95%]"), std::string::npos);
  EXPECT_NE(table.find("| two |"), std::string::npos);
}

// Issue 8: the ml uncertainty table, the uncertainty section of the model
// and (with ml_two_components) the two-component table and second_gm.
TEST(Pipeline, MlUncertaintyAndTwoComponentsReachTableAndModel) {
  const double dt = 0.01;
  PipelineOptions o;
  o.methods = {IdentMethod::kMl};
  o.ml_two_components = true;
  auto r = IdentifyRateSeries(SmallRecord(17, dt), dt, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  const std::string table = Table2Markdown(*r);
  EXPECT_NE(table.find("### ml: 95% intervals and record length"), std::string::npos);
  EXPECT_NE(table.find("### ml: one or two coloured components (BIC)"), std::string::npos);
  NoiseModelChoice choice;
  choice.gm_method = IdentMethod::kMl;
  auto model = BuildNoiseModel(*r, choice);
  ASSERT_TRUE(model.ok()) << model.status().message();
  for (int a = 0; a < kNumAxes; ++a) {
    const AxisIdentification& ax = r->axes[a];
    ASSERT_TRUE(ax.has_ml2) << ax.ml2_error;
    const AxisNoiseModel& m = (IsGyroAxis(a) ? model->gyro : model->accel)[SensorComponent(a)];
    ASSERT_TRUE(m.uncertainty.has_value()) << a;
    EXPECT_EQ(m.uncertainty->source, ax.ml2.two_selected ? "gm2_white_ml" : "gm_white_ml");
    EXPECT_NEAR(m.uncertainty->record_correlation_times,
                m.gm_beta_per_s * static_cast<double>(r->n_samples) * dt, 1e-9);
    if (ax.ml2.two_selected) {
      ASSERT_TRUE(m.second_gm.has_value());
      EXPECT_EQ(m.method, "gm2_white_ml");
      EXPECT_EQ(GmLogBetaStdDev(m).has_value(), ax.ml2.has_intervals);
      EXPECT_EQ(m.uncertainty->gm_log_psd_sd, 0.0);  // of the one-component fit only
      continue;
    }
    // One component (the record has one): the ml estimate and its interval.
    EXPECT_FALSE(m.second_gm.has_value());
    EXPECT_EQ(m.gm_beta_per_s, ax.ml.beta_per_s);
    const NoiseTermUncertainty& b = m.uncertainty->gm_beta_per_s;
    EXPECT_LE(b.lo95, m.gm_beta_per_s);
    EXPECT_GE(b.hi95, m.gm_beta_per_s);
    EXPECT_GT(b.hi95, b.lo95);
    EXPECT_LE(m.uncertainty->gm_sigma.lo95, m.gm_sigma);
    EXPECT_GE(m.uncertainty->gm_sigma.hi95, m.gm_sigma);
    const auto sd = GmLogBetaStdDev(m);
    ASSERT_TRUE(sd.has_value());
    EXPECT_NEAR(*sd, std::log(b.hi95 / b.lo95) / (2.0 * 1.959963984540054), 1e-12);
    // 33-82 correlation times: sd(ln beta) between the noise-free bound and 1.
    EXPECT_GT(*sd, 0.5 * ax.ml.beta_crb_rel_noise_free);
    EXPECT_LT(*sd, 1.0);
    EXPECT_GE(ax.ml.beta_crb_rel, ax.ml.beta_crb_rel_noise_free);
    // The driving PSD's width and the correlation, as the fit gave them.
    EXPECT_GT(m.uncertainty->gm_log_psd_sd, 0.0);
    EXPECT_EQ(m.uncertainty->gm_log_psd_sd, ax.ml.log_psd_sd);
    EXPECT_EQ(m.uncertainty->gm_log_beta_log_sigma_corr, ax.ml.log_beta_log_sigma_corr);
  }
  EXPECT_NE(table.find("| q [95%] | sd(ln q) | corr |"), std::string::npos);
  // The white + one 1GMP record: two components chosen on at most one axis.
  int two = 0;
  for (const AxisIdentification& ax : r->axes) two += ax.ml2.two_selected;
  EXPECT_LE(two, 1);
}

}  // namespace
}  // namespace bridgenav::identification
