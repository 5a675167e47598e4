// RunConfig -> NavigationOptions: the noise model reaches the filter in the
// body frame, mapped through the mounting as the IMU data is
// (NoiseModelInBodyAxes, core/noise_model.h; the rule itself is tested in
// tests/core/noise_model_test.cc).
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/run_config.h"
#include "core/sensor_setup.h"
#include "core/units.h"
#include "filters/navigation.h"

namespace bridgenav::filters {
namespace {

// Distinct per axis, in the IMU's own axes.
ImuNoiseModel SensorAxesModel() {
  ImuNoiseModel m;
  m.rate_hz = 200.0;
  m.axes = NoiseModelAxes::kSensor;
  for (int j = 0; j < 3; ++j) {
    m.gyro[j].white_noise_density = 1e-4 * (1 + j);
    m.gyro[j].gm_sigma = 1e-5 * (1 + j);
    m.gyro[j].gm_beta_per_s = 1e-3 * (1 + j);
    m.accel[j].white_noise_density = 1e-3 * (1 + j);
    m.accel[j].gm_sigma = 1e-2 * (1 + j);
    m.accel[j].gm_beta_per_s = 2e-3 * (1 + j);
  }
  return m;
}

RunConfig Config(double yaw_deg) {
  RunConfig c;
  c.constraints.enabled = "none";
  c.filter.solution = Solution::kEkf;
  c.sensor.mounting_rpy_deg = {0.0, 0.0, yaw_deg};
  return c;
}

// IMU x axis along the vehicle's right, rotated by 90 deg of yaw: body x is
// sensor y (up to sign) and so is its noise; z stays.
TEST(NavigationOptionsTest, SensorAxesModelIsMappedThroughTheMounting) {
  const ImuNoiseModel m = SensorAxesModel();
  const auto o = NavigationOptionsFromConfig(Config(90.0), m);
  ASSERT_TRUE(o.ok()) << o.status().message();
  const ImuNoiseModel& b = o->filter.noise;
  EXPECT_EQ(b.axes, NoiseModelAxes::kBodyRfu);
  for (const auto& [body, sensor] : {std::pair{0, 1}, std::pair{1, 0}, std::pair{2, 2}}) {
    EXPECT_NEAR(b.gyro[body].white_noise_density, m.gyro[sensor].white_noise_density, 1e-16);
    EXPECT_NEAR(b.gyro[body].gm_sigma, m.gyro[sensor].gm_sigma, 1e-17);
    EXPECT_NEAR(b.accel[body].gm_beta_per_s, m.accel[sensor].gm_beta_per_s, 1e-15);
  }
  // Without a mounting rotation the model is the file's.
  const auto same = NavigationOptionsFromConfig(Config(0.0), m);
  ASSERT_TRUE(same.ok()) << same.status().message();
  EXPECT_EQ(same->filter.noise.gyro[0].white_noise_density, m.gyro[0].white_noise_density);
  EXPECT_EQ(same->filter.noise.accel[2].gm_sigma, m.accel[2].gm_sigma);
}

// gnss.error_states auto (the default): the GNSS position-error states are
// on with and without the land-vehicle constraints; false (the paper's
// filter, data/config/paper_filter.yaml) and true force them.
TEST(NavigationOptionsTest, GnssErrorStatesAreOnInAutoWithAndWithoutConstraints) {
  const ImuNoiseModel m = SensorAxesModel();
  RunConfig c = Config(0.0);
  ASSERT_EQ(c.gnss.error_states, GnssErrorStatesMode::kAuto);
  EXPECT_TRUE(NavigationOptionsFromConfig(c, m)->filter.gnss_error.enabled);  // none
  c.constraints.enabled = "auto";
  EXPECT_TRUE(NavigationOptionsFromConfig(c, m)->filter.gnss_error.enabled);
  c.gnss.error_states = GnssErrorStatesMode::kOff;
  EXPECT_FALSE(NavigationOptionsFromConfig(c, m)->filter.gnss_error.enabled);
  c.constraints.enabled = "none";
  EXPECT_FALSE(NavigationOptionsFromConfig(c, m)->filter.gnss_error.enabled);
  c.gnss.error_states = GnssErrorStatesMode::kOn;
  EXPECT_TRUE(NavigationOptionsFromConfig(c, m)->filter.gnss_error.enabled);
}

// filter.second_gm_states: auto carries a model's second_gm as filter states
// when the solution has 1GMP states; false, and the random-walk solution,
// fold it into the used 1GMP (CombineSecondGm); true without a second_gm is
// an error. The smoother always gets the folded model.
TEST(NavigationOptionsTest, SecondGmStatesFollowTheModelAndTheSolution) {
  ImuNoiseModel m = SensorAxesModel();
  m.gyro[2].second_gm = AxisNoiseModel::SecondGaussMarkov{3e-5, 0.05};
  RunConfig c = Config(0.0);
  ASSERT_EQ(c.filter.second_gm_states, GnssErrorStatesMode::kAuto);
  auto o = NavigationOptionsFromConfig(c, m);
  ASSERT_TRUE(o.ok()) << o.status().message();
  EXPECT_TRUE(o->filter.second_gm_states);
  ASSERT_TRUE(o->filter.noise.gyro[2].second_gm.has_value());
  EXPECT_EQ(o->filter.noise.gyro[2].gm_sigma, m.gyro[2].gm_sigma);
  // Off: folded, sigma^2 = s1^2 + s2^2, Tc = (s1^2 Tc1 + s2^2 Tc2) / sigma^2.
  const double v1 = 3e-5 * 3e-5, v2 = 3e-5 * 3e-5;
  const double beta = (v1 + v2) / (v1 / 3e-3 + v2 / 0.05);
  for (const auto mode : {GnssErrorStatesMode::kOff, GnssErrorStatesMode::kAuto}) {
    c.filter.second_gm_states = mode;
    c.filter.solution = mode == GnssErrorStatesMode::kOff ? Solution::kEkf : Solution::kEkfRw;
    o = NavigationOptionsFromConfig(c, m);
    ASSERT_TRUE(o.ok()) << o.status().message();
    EXPECT_FALSE(o->filter.second_gm_states);
    EXPECT_FALSE(o->filter.noise.gyro[2].second_gm.has_value());
    EXPECT_NEAR(o->filter.noise.gyro[2].gm_sigma, std::sqrt(v1 + v2), 1e-18);
    EXPECT_NEAR(o->filter.noise.gyro[2].gm_beta_per_s, beta, 1e-15);
    EXPECT_EQ(o->filter.noise.gyro[1].gm_sigma, m.gyro[1].gm_sigma);  // no second_gm
  }
  c.filter.second_gm_states = GnssErrorStatesMode::kOn;
  c.filter.solution = Solution::kEkf;
  EXPECT_TRUE(NavigationOptionsFromConfig(c, m)->filter.second_gm_states);
  const auto no_second = NavigationOptionsFromConfig(c, SensorAxesModel());
  ASSERT_FALSE(no_second.ok());
  EXPECT_THAT(no_second.status().message(), ::testing::HasSubstr("filter.second_gm_states"));
}

TEST(NavigationOptionsTest, BodyModelIsKeptAndUnrecordedAxesNeedIdentityMounting) {
  ImuNoiseModel m = SensorAxesModel();
  m.axes = NoiseModelAxes::kBodyRfu;
  const auto body = NavigationOptionsFromConfig(Config(90.0), m);
  ASSERT_TRUE(body.ok()) << body.status().message();
  EXPECT_EQ(body->filter.noise.gyro[0].white_noise_density, m.gyro[0].white_noise_density);
  m.axes = NoiseModelAxes::kUnrecorded;  // a version-1 file
  EXPECT_TRUE(NavigationOptionsFromConfig(Config(0.0), m).ok());
  const auto bad = NavigationOptionsFromConfig(Config(90.0), m);
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.status().message(), ::testing::HasSubstr("field 'axes'"));
}

}  // namespace
}  // namespace bridgenav::filters
