// Tests of report/noise_report.h: the block-mean autocovariance of a 1GMP
// against the exact sum of a sampled AR(1), and the noise-model section
// (one Allan and one autocorrelation figure per axis, ranges that contain
// the model's ADEV, the measured curve from identify's Allan CSV).
#include "report/noise_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "core/units.h"
#include "tests/report/svg_test_util.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav::report {
namespace {

using ::testing::HasSubstr;

// Exact covariance of the means of blocks of m samples, k blocks apart, of
// an AR(1) x[n] = phi x[n-1] + w with variance sigma2:
// sigma2 / m^2 sum_{i,j} phi^(k m + j - i) = sigma2 phi^(k m) S(phi) S(1/phi) / m^2
// with S(q) = sum_{j<m} q^j.
double ExactAr1BlockAcov(double sigma2, double phi, int m, int k) {
  double s_up = 0, s_down = 0;
  for (int j = 0; j < m; ++j) {
    s_up += std::pow(phi, j);
    s_down += std::pow(phi, -j);
  }
  return sigma2 * std::pow(phi, k * m) * s_up * s_down / (static_cast<double>(m) * m);
}

TEST(GaussMarkovBlockMeanAcovTest, MatchesTheSampledAr1) {
  const double dt = 0.005, sigma2 = 2.5e-7;
  for (double beta : {0.002, 0.05, 1.0}) {
    for (int k : {1, 3, 40}) {
      const int m = 200;  // 1 s blocks at 200 Hz
      const double exact = ExactAr1BlockAcov(sigma2, std::exp(-beta * dt), m, k);
      // The continuous-time formula differs from the sampled process by
      // O((beta dt)^2) relative: < 1e-5 for beta <= 1/s at 200 Hz.
      EXPECT_NEAR(GaussMarkovBlockMeanAcov(sigma2, beta, m * dt, k) / exact, 1.0, 1e-5)
          << "beta " << beta << " k " << k;
    }
  }
}

ImuNoiseModel Model() {
  ImuNoiseModel m;
  m.imu_name = "test";
  m.rate_hz = 200;
  for (int i = 0; i < 3; ++i) {
    m.gyro[i].white_noise_density = 1e-3;
    m.gyro[i].gm_sigma = 5e-4;
    m.gyro[i].gm_beta_per_s = 0.01;
    m.gyro[i].method = "gm_white_ml";
    m.accel[i].white_noise_density = 2e-3;
    m.accel[i].gm_sigma = 1e-3;
    m.accel[i].gm_beta_per_s = 0.02;
    m.accel[i].method = "gm_white_ml";
  }
  m.gyro[0].informative.bias_instability = 2e-4;
  m.gyro[0].informative.source = "allan_fit";
  return m;
}

TEST(NoiseReportTest, ModelSectionHasAnAllanAndAnAcfFigurePerAxis) {
  HtmlDocument doc("t");
  ASSERT_TRUE(AppendNoiseModelSections(Model(), "nm.yaml", nullptr, &doc).ok());
  const std::string html = doc.Html();
  const std::vector<std::string> svgs = SvgElements(html);
  ASSERT_EQ(svgs.size(), 12u);
  EXPECT_EQ(CountOf(html, "Allan deviation: "), 12u);  // title + <title> per axis
  // Gyro x: ADEV at tau = 1/200 s is sqrt(N^2 / tau + 1GMP) ~ N / sqrt(tau)
  // = 1e-3 * sqrt(200) rad/s = 2917 deg/h: the top of the axis is above it.
  const double top = RadPerSToDegPerHour(1e-3 * std::sqrt(200.0));
  EXPECT_GE(SvgAttr(svgs[0], "data-y-max"), top);
  EXPECT_LE(SvgAttr(svgs[0], "data-y-max"), 10 * top);  // a decade at most above
  EXPECT_NEAR(SvgAttr(svgs[0], "data-x-min"), 1e-3, 1e-12);  // decade below 0.005 s
  EXPECT_NEAR(SvgAttr(svgs[0], "data-x-max"), 1e4, 1e-6);
  EXPECT_THAT(svgs[0], HasSubstr("B (informative)"));
  EXPECT_THAT(svgs[1], ::testing::Not(HasSubstr("B (informative)")));
  // ACF of the 1GMP: from 1 at lag 0 down over 5 Tc = 500 s.
  EXPECT_THAT(html, HasSubstr("Tc = 100 s"));
  ExpectNoNonFiniteCoordinates(html);
}

// The model table carries identification's uncertainty where the model has
// it: the Tc interval (from the beta interval) and the 95% factor of the
// driving PSD 2 beta sigma^2, exp(1.96 gm_log_psd_sd); "-" elsewhere.
TEST(NoiseReportTest, ModelTableShowsTheTcIntervalAndTheDrivingPsdFactor) {
  ImuNoiseModel m = Model();
  AxisNoiseUncertainty u;
  u.source = "gm_white_ml";
  u.gm_beta_per_s = {0.002, 0.005, 0.02};  // Tc 50..200 s around 100 s
  u.gm_log_psd_sd = std::log(1.5) / 1.959963984540054;
  u.gm_log_beta_log_sigma_corr = -0.9;
  m.gyro[1].uncertainty = u;
  HtmlDocument doc("t");
  ASSERT_TRUE(AppendNoiseModelSections(m, "nm.yaml", nullptr, &doc).ok());
  const std::string html = doc.Html();
  EXPECT_THAT(html, HasSubstr("Tc 95% [s]"));
  EXPECT_THAT(html, HasSubstr("[50, 200]"));
  EXPECT_THAT(html, HasSubstr("x/ 1.5"));
  EXPECT_EQ(CountOf(html, "x/ "), 1u);  // gyro y only
}

TEST(NoiseReportTest, MeasuredCurvesFromIdentifysAllanCsv) {
  testing::TempDir dir("bridgenav_noise_report");
  std::ofstream(dir.File("a.csv"))
      << "axis,tau_s,avar,adev,n_terms,adev_rel_sigma,edf,avar_lo,avar_hi\n"
         "gyr_x,0.005,4e-4,0.02,10,0.01,100,3.8e-4,4.2e-4\n"
         "gyr_x,1,1e-6,1e-3,10,0.01,100,0.9e-6,1.1e-6\n"
         "gyr_x,100,1e-8,1e-4,10,0.1,10,0.5e-8,2e-8\n"
         "acc_x,0.005,4e-4,0.02,10,0.01,100,3.8e-4,4.2e-4\n";
  const StatusOr<CsvTable> t = CsvTable::Read(dir.File("a.csv"));
  ASSERT_TRUE(t.ok()) << t.status().message();
  HtmlDocument doc("t");
  ASSERT_TRUE(AppendNoiseModelSections(Model(), "nm.yaml", &*t, &doc).ok());
  const std::vector<std::string> svgs = SvgElements(doc.Html());
  EXPECT_THAT(svgs[0], HasSubstr("data-n=\"3\""));  // three measured gyro x points
  EXPECT_THAT(svgs[0], HasSubstr("measured"));
  // The measured range sets tau: 0.005 .. 100 s -> decades 1e-3 .. 100.
  EXPECT_NEAR(SvgAttr(svgs[0], "data-x-max"), 100.0, 1e-9);
  std::ofstream(dir.File("b.csv")) << "axis,tau_s\ngyr_x,1\n";
  const StatusOr<CsvTable> bad = CsvTable::Read(dir.File("b.csv"));
  ASSERT_TRUE(bad.ok());
  EXPECT_THAT(AppendNoiseModelSections(Model(), "nm.yaml", &*bad, &doc).message(),
              HasSubstr("b.csv:1: field 'adev': missing column"));
}

}  // namespace
}  // namespace bridgenav::report
