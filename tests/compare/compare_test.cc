#include "compare/compare.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "core/units.h"
#include "sim/motion_profile.h"

namespace bridgenav::compare {
namespace {

using ::testing::HasSubstr;

// A 3.3-minute drive shaped like the freeway start (30 s at rest for the
// static alignment, on-ramp, cruise, a turn) with two outages, 20 s and
// 30 s, so that the whole comparison runs in a few seconds.
SimulationSetup ShortSetup() {
  sim::Scenario s = sim::FreewayScenario();
  sim::MotionProfileBuilder b(DegToRad(240.0));
  b.Wait(30.0)
      .Accelerate(15.0, 15.0)
      .TurnRadius(DegToRad(40.0), 120.0)
      .Accelerate(25.0, 15.0)
      .Cruise(60.0)
      .TurnRadius(DegToRad(-60.0), 300.0)
      .Cruise(40.0)
      .Stop(10.0);
  s.name = "short";
  s.profile = b.Build(s.profile.roll_per_lateral_accel());
  s.outages = {{80.0, 100.0, "#1"}, {140.0, 170.0, "#2"}};
  SimulationSetup setup(s);
  setup.static_duration_s = 900.0;
  return setup;
}

std::vector<SolutionSpec> Specs(const std::string& list) {
  StatusOr<std::vector<SolutionSpec>> s = ParseSolutionList(list);
  EXPECT_TRUE(s.ok()) << s.status().message();
  return s.ok() ? *s : std::vector<SolutionSpec>{};
}

TEST(SolutionListTest, AllIsThePapersTwelveThenMlThenTheTrueNoiseBaselinesThenSmootherRows) {
  std::vector<std::string> names;
  for (const SolutionSpec& s : AllSolutions()) names.push_back(s.name);
  EXPECT_EQ(names, (std::vector<std::string>{
                       "SOEKF", "FS(ACF2)", "FS(ACF6)", "FS(MCOV-ARP2)", "FS(MCOV-ARP6)",
                       "FS(MCOV-ARP8)", "FS(YW-ARP2)", "FS(YW-ARP6)", "FS(YW-ARP8)",
                       "FS(BURG-ARP2)", "FS(BURG-ARP6)", "FS(BURG-ARP8)", "FS(ML)",
                       "SOEKF-GM(true)", "EKF(true)", "EKF-RW(true)", "FS(true)",
                       "FS(BURG-ARP6)+smoother", "FS(ML)+smoother", "FS(true)+smoother",
                       "SOEKF-GM(true)+smoother", "EKF-RW(true)+smoother", "FS(ML)+full",
                       "FS(true)+full", "FS(ML)+nhc+zupt+zaru", "FS(true)+nhc+zupt+zaru",
                       "EKF-RW(true)+nhc+zupt+zaru", "FS(ML)+nhc+zupt+zaru+smoother",
                       "FS(true)+nhc+zupt+zaru+smoother", "FS(ML)+nhc+zupt+zaru+odo",
                       "FS(true)+nhc+zupt+zaru+odo", "EKF-RW(true)+nhc+zupt+zaru+odo",
                       "FS(ML)+nhc+zupt+zaru+odo+smoother",
                       "FS(true)+nhc+zupt+zaru+odo+smoother", "FS(BURG-ARP6)+rts", "FS(ML)+rts",
                       "FS(true)+rts",
                       "EKF-RW(true)+rts", "EKF-RW(true)+full", "FS(true, 2 GM)",
                       "EKF(true, 2 GM)", "FS(ML, 2 GM)"}));
  // The paper's rows are unconstrained; the constrained rows carry the set.
  for (size_t k = 0; k < 24; ++k) EXPECT_EQ(AllSolutions()[k].constraints, "none") << k;
  EXPECT_EQ(AllSolutions()[24].id, "fs-ml+nhc+zupt+zaru");
  EXPECT_EQ(AllSolutions()[24].constraints, "nhc,zupt,zaru");
  EXPECT_EQ(AllSolutions()[24].backend, Backend::kFilter);
  EXPECT_EQ(AllSolutions()[28].id, "fs-true+nhc+zupt+zaru+smoother");
  EXPECT_EQ(AllSolutions()[28].backend, Backend::kOutageSmoother);
  EXPECT_EQ(AllSolutions()[26].solution, Solution::kEkfRw);
  EXPECT_EQ(AllSolutions()[29].id, "fs-ml+nhc+zupt+zaru+odo");
  EXPECT_EQ(AllSolutions()[29].constraints, "nhc,zupt,zaru,odo");
  EXPECT_EQ(AllSolutions()[33].id, "fs-true+nhc+zupt+zaru+odo+smoother");
  EXPECT_EQ(AllSolutions()[33].backend, Backend::kOutageSmoother);
  EXPECT_EQ(AllSolutions()[17].id, "fs-burg6+smoother");
  EXPECT_EQ(AllSolutions()[17].backend, Backend::kOutageSmoother);
  EXPECT_EQ(AllSolutions()[17].method, identification::IdentMethod::kBurg);
  EXPECT_EQ(AllSolutions()[23].id, "fs-true+full");
  EXPECT_EQ(AllSolutions()[23].backend, Backend::kFullSmoother);
  EXPECT_EQ(AllSolutions()[37].id, "ekf-rw-true+rts");
  EXPECT_EQ(AllSolutions()[37].backend, Backend::kRts);
  EXPECT_EQ(AllSolutions()[37].constraints, "none");
  EXPECT_EQ(AllSolutions()[38].backend, Backend::kFullSmoother);
  EXPECT_EQ(AllSolutions()[16].backend, Backend::kFilter);
  const SolutionSpec& burg6 = AllSolutions()[10];
  EXPECT_EQ(burg6.id, "fs-burg6");
  EXPECT_EQ(burg6.solution, Solution::kFs);
  EXPECT_EQ(burg6.method, identification::IdentMethod::kBurg);
  EXPECT_EQ(burg6.lod, 6);
  EXPECT_EQ(AllSolutions()[0].solution, Solution::kSoekf);
  EXPECT_EQ(AllSolutions()[15].solution, Solution::kEkfRw);
  EXPECT_EQ(AllSolutions()[15].noise, NoiseSource::kTrue);
  EXPECT_EQ(AllSolutions()[39].id, "fs-true2");
  EXPECT_EQ(AllSolutions()[39].noise, NoiseSource::kTrueTwoComponents);
  EXPECT_EQ(AllSolutions()[40].solution, Solution::kEkf);
  EXPECT_EQ(AllSolutions()[41].id, "fs-ml2");
  EXPECT_TRUE(AllSolutions()[41].two_components);
  EXPECT_FALSE(AllSolutions()[12].two_components);  // fs-ml
}

TEST(SolutionListTest, ListsTakeIdsOrNamesInTableOrder) {
  const std::vector<SolutionSpec> s = Specs("ekf-rw-true, fs(burg-arp6),SOEKF");
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].name, "SOEKF");
  EXPECT_EQ(s[1].name, "FS(BURG-ARP6)");
  EXPECT_EQ(s[2].name, "EKF-RW(true)");
  EXPECT_EQ(Specs("all").size(), 42u);
  EXPECT_FALSE(NeedsIdentification(Specs("ekf-true,ekf-rw-true")));
  EXPECT_TRUE(NeedsIdentification(Specs("ekf-true,soekf")));
  EXPECT_THAT(ParseSolutionList("ekf-true,kalman").status().message(),
              HasSubstr("field 'solutions': unknown solution 'kalman'"));
  EXPECT_THAT(ParseSolutionList("ekf-true,EKF(true)").status().message(),
              HasSubstr("given twice"));
}

class CompareOnDriveTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const SimulationSetup setup = ShortSetup();
    drive_ = new DriveData(SimulateDrive(setup, 7, /*with_static_log=*/true));
    options_ = new CompareOptions;
    options_->config = SimulationRunConfig(RunConfig{}, setup);
  }
  static void TearDownTestSuite() {
    delete drive_;
    delete options_;
  }
  static DriveData* drive_;
  static CompareOptions* options_;
};
DriveData* CompareOnDriveTest::drive_ = nullptr;
CompareOptions* CompareOnDriveTest::options_ = nullptr;

TEST_F(CompareOnDriveTest, SimulatedDriveCarriesWhatTheComparisonNeeds) {
  EXPECT_EQ(drive_->outages.size(), 2u);
  EXPECT_DOUBLE_EQ(drive_->outages[1].start - drive_->reference.front().state.t, 140.0);
  ASSERT_TRUE(drive_->true_noise.has_value());
  EXPECT_EQ(drive_->true_noise->gyro[0].method, "truth_moment_matched");
  EXPECT_EQ(drive_->static_imu.samples.size(), 180000u);  // 900 s at 200 Hz
  EXPECT_DOUBLE_EQ(drive_->static_dt_s, 0.005);
  // No fix inside an outage (satellites < 4 there).
  for (const GnssSample& g : drive_->gnss) {
    for (const TimeWindow& w : drive_->outages) EXPECT_FALSE(w.Contains(g.t)) << g.t;
  }
  EXPECT_EQ(SimulationRunConfig(RunConfig{}, ShortSetup()).sensor.lever_arm_m,
            (std::array<double, 3>{0.0, 0.5, 1.2}));  // the u-blox-7-like antenna
}

// The +odo rows use the simulated odometer; on a drive without one they are
// failed runs that say so, and the other rows still run.
TEST_F(CompareOnDriveTest, OdometerRowsNeedAnOdometer) {
  ASSERT_FALSE(drive_->odometer.empty());
  // Table order: EKF-RW(true), then its +odo row.
  const std::vector<SolutionSpec> specs = Specs("ekf-rw-true+nhc+zupt+zaru+odo,ekf-rw-true");
  ASSERT_EQ(specs[1].constraints, "nhc,zupt,zaru,odo");
  StatusOr<DriveResult> r = CompareOnDrive(*drive_, specs, *options_);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_TRUE(r->runs[1].ok) << r->runs[1].error;
  DriveData without = *drive_;
  without.odometer.clear();
  r = CompareOnDrive(without, specs, *options_);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_FALSE(r->runs[1].ok);
  EXPECT_THAT(r->runs[1].error, HasSubstr("no odometer data"));
  EXPECT_TRUE(r->runs[0].ok) << r->runs[0].error;
}

TEST_F(CompareOnDriveTest, EkfBaselinesRunAndTheOthersRunOrFailWithTheirMessage) {
  // Table order: SOEKF, FS(BURG-ARP6), FS(ML), EKF(true), EKF-RW(true).
  const std::vector<SolutionSpec> specs =
      Specs("soekf,fs-ml,fs-burg6,ekf-true,ekf-rw-true");
  StatusOr<DriveResult> r = CompareOnDrive(*drive_, specs, *options_);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->runs.size(), 5u);
  EXPECT_TRUE(r->identification_error.empty()) << r->identification_error;
  // The identified models exist (the identification ran, as `identify` does) ...
  ASSERT_TRUE(r->noise_models[0].has_value());
  EXPECT_EQ(r->noise_models[0]->gyro[0].method,
            "gm_white_ml");  // SOEKF: ML's white noise
  ASSERT_TRUE(r->noise_models[1].has_value());
  EXPECT_EQ(r->noise_models[1]->accel[2].method, "burg");
  EXPECT_EQ(r->noise_models[1]->accel[2].lod, 6);
  ASSERT_TRUE(r->noise_models[2].has_value());
  EXPECT_EQ(r->noise_models[2]->gyro[1].method, "gm_white_ml");
  // Every identified model has the same white noise (from the Allan fit).
  EXPECT_EQ(r->noise_models[1]->gyro[2].white_noise_density,
            r->noise_models[2]->gyro[2].white_noise_density);
  // ... and the solutions either run or, while SOEKF and FIS are not in
  // filters/ (today), are failed runs with the filter's message.
  for (int i : {0, 1, 2}) {
    if (r->runs[i].ok) {
      EXPECT_LT(r->runs[i].report.outside[evaluation::kRmseH], 10.0) << specs[i].name;
    } else {
      EXPECT_THAT(r->runs[i].error, HasSubstr("not in this build")) << specs[i].name;
    }
  }
  // EKF-RW with the true noise: a 20 s and a 30 s outage on a MEMS IMU
  // bridged to tens of metres (the freeway's 30 s outages: 7-13 m over
  // seeds 1-5, docs/results.md), a few metres with GNSS (freeway 2.3-3.6 m).
  for (int i : {3, 4}) {
    ASSERT_TRUE(r->runs[i].ok) << specs[i].name << ": " << r->runs[i].error;
    const evaluation::EvaluationReport& e = r->runs[i].report;
    ASSERT_EQ(e.outages.size(), 2u);
    for (const evaluation::WindowMetrics& w : e.outages) {
      EXPECT_GT(w.epochs, 190);  // 10 Hz over 20 s and 30 s
      EXPECT_GT(w[evaluation::kRmseH], 0.1) << specs[i].name;
      EXPECT_LT(w[evaluation::kRmseH], 40.0) << specs[i].name;
    }
    EXPECT_LT(e.outside[evaluation::kRmseH], 5.0) << specs[i].name;
  }
}

TEST_F(CompareOnDriveTest, ThreadsDoNotChangeTheNumbers) {
  const std::vector<SolutionSpec> specs = Specs("fs-ml,ekf-true,ekf-rw-true");
  CompareOptions one = *options_, two = *options_;
  one.threads = 1;
  two.threads = 2;
  StatusOr<DriveResult> a = CompareOnDrive(*drive_, specs, one);
  StatusOr<DriveResult> b = CompareOnDrive(*drive_, specs, two);
  ASSERT_TRUE(a.ok() && b.ok());
  for (size_t i = 0; i < specs.size(); ++i) {
    ASSERT_EQ(a->runs[i].ok, b->runs[i].ok);
    EXPECT_EQ(a->runs[i].error, b->runs[i].error);
    ASSERT_EQ(a->noise_models[i].has_value(), b->noise_models[i].has_value());
    if (a->noise_models[i]) {
      EXPECT_EQ(NoiseModelToYaml(*a->noise_models[i]),
                NoiseModelToYaml(*b->noise_models[i]));
    }
    if (!a->runs[i].ok) continue;
    const auto& ra = a->runs[i].report;
    const auto& rb = b->runs[i].report;
    for (size_t k = 0; k < ra.outages.size(); ++k) {
      EXPECT_EQ(ra.outages[k].values, rb.outages[k].values) << specs[i].name << " #" << k;
    }
    EXPECT_EQ(ra.outside.values[evaluation::kRmseH],
              rb.outside.values[evaluation::kRmseH]);
  }
}

TEST_F(CompareOnDriveTest, WithoutStaticLogOrTrueModelTheDependentSolutionsFail) {
  DriveData bare = *drive_;
  bare.static_imu.samples.clear();
  bare.true_noise.reset();
  StatusOr<DriveResult> r = CompareOnDrive(bare, Specs("fs-ml,ekf-true"), *options_);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_FALSE(r->runs[0].ok);
  EXPECT_THAT(r->runs[0].error, HasSubstr("no static log"));
  EXPECT_FALSE(r->runs[1].ok);
  EXPECT_THAT(r->runs[1].error, HasSubstr("no true noise model"));
}

TEST_F(CompareOnDriveTest, BadOptionsAreAnError) {
  CompareOptions bad = *options_;
  bad.threads = 0;
  EXPECT_THAT(CompareOnDrive(*drive_, Specs("ekf-true"), bad).status().message(),
              HasSubstr("threads"));
}

// compare.md's beta table: per smoother row and axis the true, the
// identified and each window's refined beta as medians over the seeds
// whose window was smoothed; a filter row gets no table, a row without
// refined beta a note.
TEST(SmootherBetaMarkdownTest, MediansOverTheSeedsOfTheSmoothedWindows) {
  const std::vector<SolutionSpec> specs = Specs("fs-ml,fs-ml+smoother,ekf-rw-true+smoother");
  ASSERT_EQ(specs.size(), 3u);
  auto row = [](bool ok, double identified, double refined) {
    SmootherWindowRow r;
    r.ok = ok;
    r.beta_identified.fill(identified);
    r.beta_refined.fill(refined);
    return r;
  };
  const double nan = std::nan("");
  // Seed 1: two windows; seed 2: the second fell back; seed 3: one window.
  std::vector<std::vector<std::vector<SmootherWindowRow>>> w(3);
  w[0] = {{}, {row(true, 0.01, 0.011), row(true, 0.01, 0.02)}, {row(true, nan, nan)}};
  w[1] = {{}, {row(true, 0.02, 0.013), row(false, 0.02, 0.5)}, {row(true, nan, nan)}};
  w[2] = {{}, {row(true, 0.03, 0.012)}, {row(true, nan, nan)}};
  ImuNoiseModel truth;
  for (int a = 0; a < 3; ++a) {
    truth.gyro[a].gm_beta_per_s = 0.001 * (a + 1);
    truth.accel[a].gm_beta_per_s = 0.0005;
  }
  const std::string md = SmootherBetaMarkdown(specs, w, truth);
  EXPECT_THAT(md, HasSubstr("### Refined 1GMP beta per smoother window [1/s]"));
  EXPECT_THAT(md, HasSubstr("FS(ML)+smoother\n\n| axis | true | identified | window 1 | "
                            "window 2 |\n|---|---:|---:|---:|---:|\n"));
  // Window 1: median of 0.011, 0.013, 0.012; window 2: seed 1's only (the
  // fallback's 0.5 is left out); identified: median of 0.01, 0.02, 0.03.
  EXPECT_THAT(md, HasSubstr("| gyro x | 0.001 | 0.02 | 0.012 | 0.02 |\n"));
  EXPECT_THAT(md, HasSubstr("| gyro z | 0.003 | 0.02 | 0.012 | 0.02 |\n"));
  EXPECT_THAT(md, HasSubstr("| accel y | 0.0005 | 0.02 | 0.012 | 0.02 |\n"));
  EXPECT_THAT(md, HasSubstr("EKF-RW(true)+smoother: no refined beta"));
  EXPECT_EQ(md.find("FS(ML)\n"), std::string::npos);  // the filter row
  // No smoother windows at all: no section.
  EXPECT_EQ(SmootherBetaMarkdown(Specs("fs-ml"), {{{}}}, std::nullopt), "");
  // Without a true model the column reads "-".
  EXPECT_THAT(SmootherBetaMarkdown(specs, w, std::nullopt),
              HasSubstr("| gyro x | - | 0.02 | 0.012 | 0.02 |\n"));
}

// compare.md's ratio table: each smoother row against its own filter row,
// per outage and seed; failed runs and NaN outages are left out, and a row
// whose filter is absent gets no line.
TEST(SmootherRatioMarkdownTest, GeometricMeanWorstAndCountsPerSmootherRow) {
  const std::vector<SolutionSpec> specs =
      Specs("fs-ml,fs-ml+smoother,ekf-rw-true+smoother,fs-true+smoother,fs-true");
  ASSERT_EQ(specs.size(), 5u);
  auto run = [](std::vector<double> rmse) {
    evaluation::SolutionRun r;
    r.ok = true;
    for (double v : rmse) {
      evaluation::WindowMetrics w;
      w.values[evaluation::kRmseH] = v;
      r.report.outages.push_back(w);
    }
    return r;
  };
  evaluation::SolutionRun failed;
  const double nan = std::nan("");
  const std::map<std::string, std::vector<evaluation::SolutionRun>> by_name = {
      {"FS(ML)", {run({10.0, 2.0}), run({4.0, 8.0}), run({1.0, 1.0})}},
      {"FS(ML)+smoother", {run({1.0, 1.0}), run({2.0, nan}), failed}},
      {"EKF-RW(true)+smoother", {run({1.0}), run({1.0}), run({1.0})}},  // no filter row
      {"FS(true)+smoother", {run({3.0}), run({1.0}), run({1.0})}},
      {"FS(true)", {run({2.0}), run({2.0}), run({2.0})}}};
  std::vector<evaluation::SolutionRuns> runs;  // in the specs' (table) order
  for (const SolutionSpec& spec : specs) runs.push_back({spec.name, by_name.at(spec.name)});
  const std::string md = SmootherRatioMarkdown(specs, runs, {1, 2, 3});
  EXPECT_THAT(md, HasSubstr("### Smoother / filter horizontal RMSE per outage"));
  // 0.1, 0.5 (seed 1) and 0.5 (seed 2 #1): geometric mean (0.025)^(1/3) = 0.292.
  EXPECT_THAT(md, HasSubstr("| FS(ML)+smoother | FS(ML) | 3 | 0.292x | 0.500x (seed 1 #2) | 2 | 0 |\n"));
  // 1.5, 0.5, 0.5: the filter row may come after the smoother row.
  EXPECT_THAT(md, HasSubstr("| FS(true)+smoother | FS(true) | 3 | 0.721x | 1.500x (seed 1 #1) | 3 | 1 |\n"));
  EXPECT_EQ(md.find("EKF-RW(true)+smoother"), std::string::npos);
  // One drive (no seeds) is labelled "drive"; without filter rows, no section.
  EXPECT_THAT(SmootherRatioMarkdown(specs, runs, {}), HasSubstr("(drive #1)"));
  EXPECT_EQ(SmootherRatioMarkdown(Specs("ekf-rw-true+smoother"),
                                  {{"EKF-RW(true)+smoother", by_name.at("EKF-RW(true)+smoother")}},
                                  {1, 2, 3}),
            "");
}

TEST(LoadDriveTest, MissingInputsNameTheFlagOrFile) {
  EXPECT_THAT(LoadDrive({"", "g.csv", "r.csv", "", "", "", "", 0.0}).status().message(),
              HasSubstr("field 'imu'"));
  EXPECT_THAT(LoadDrive({"/nonexistent/imu.csv", "g.csv", "r.csv", "", "", "", "", 0.0})
                  .status()
                  .message(),
              HasSubstr("/nonexistent/imu.csv"));
}

}  // namespace
}  // namespace bridgenav::compare
