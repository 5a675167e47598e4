#include "core/noise_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "core/error_state_model.h"
#include "core/sensor_setup.h"
#include "core/units.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav {
namespace {

using ::bridgenav::testing::TempDir;
using ::testing::HasSubstr;

ImuNoiseModel SampleModel() {
  ImuNoiseModel m;
  m.imu_name = "micro-iBB: L3GD20 + LSM303DLHC";  // ':' must survive quoting
  m.rate_hz = 200.0;
  for (int i = 0; i < 3; ++i) {
    AxisNoiseModel& g = m.gyro[i];
    g.white_noise_density = 5.235987755982988e-4 * (1 + 0.1 * i);
    g.gm_sigma = 1.0 / 3.0 * 1e-3;
    g.gm_beta_per_s = 1.0 / (100.0 + i);
    g.method = "burg";
    g.lod = 6;
    AxisNoiseModel& a = m.accel[i];
    a.white_noise_density = 2.2e-3 + i * 1e-17;
    a.gm_sigma = 0.0;  // no 1GMP on this axis
    a.gm_beta_per_s = 0.0;
    a.method = "";
    a.lod = 0;
  }
  m.gyro[0].informative.source = "allan_fit";
  m.gyro[0].informative.bias_instability = 4.8e-5;
  m.gyro[1].informative.random_walk = 1.234567890123456789e-6;
  m.gyro[2].informative.quantization = 3e-7;
  m.accel[2].informative.bias_instability = 0.0;
  return m;
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

void ExpectAxisEq(const AxisNoiseModel& a, const AxisNoiseModel& b) {
  EXPECT_EQ(a.white_noise_density, b.white_noise_density);  // bit-exact (17 digits)
  EXPECT_EQ(a.gm_sigma, b.gm_sigma);
  EXPECT_EQ(a.gm_beta_per_s, b.gm_beta_per_s);
  EXPECT_EQ(a.informative.source, b.informative.source);
  EXPECT_EQ(a.informative.bias_instability, b.informative.bias_instability);
  EXPECT_EQ(a.informative.random_walk, b.informative.random_walk);
  EXPECT_EQ(a.informative.quantization, b.informative.quantization);
  EXPECT_EQ(a.method, b.method);
  EXPECT_EQ(a.lod, b.lod);
}

TEST(NoiseModelTest, RoundTripIsExact) {
  const TempDir temp_dir("bridgenav_noise");
  const ImuNoiseModel m = SampleModel();
  const std::string path = temp_dir.File("noise_roundtrip.yaml");
  ASSERT_TRUE(WriteNoiseModel(m, path).ok());
  const auto back = ReadNoiseModel(path);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->imu_name, m.imu_name);
  EXPECT_EQ(back->rate_hz, m.rate_hz);
  EXPECT_EQ(back->axes, NoiseModelAxes::kSensor);
  for (int i = 0; i < 3; ++i) {
    ExpectAxisEq(back->gyro[i], m.gyro[i]);
    ExpectAxisEq(back->accel[i], m.accel[i]);
  }
  // Keys carry units.
  const std::string text = NoiseModelToYaml(m);
  EXPECT_THAT(text, HasSubstr("white_noise_rad_per_s_per_sqrt_hz"));
  EXPECT_THAT(text, HasSubstr("white_noise_mps2_per_sqrt_hz"));
  EXPECT_THAT(text, HasSubstr("gm_sigma_rad_per_s"));
  EXPECT_THAT(text, HasSubstr("gm_beta_per_s"));
  EXPECT_THAT(text, HasSubstr("rate_random_walk_rad_per_s_per_sqrt_s"));
}

// A valid file text to corrupt line by line (the line numbers of the error
// messages are those of this text, 1-based).
std::string ValidText() { return NoiseModelToYaml(SampleModel()); }

int LineOf(const std::string& text, const std::string& needle) {
  const size_t pos = text.find(needle);
  int line = 1;
  for (size_t i = 0; i < pos; ++i) line += text[i] == '\n';
  return line;
}

TEST(NoiseModelTest, UnknownKeyIsReportedWithFileAndLine) {
  const TempDir temp_dir("bridgenav_noise");
  std::string text = ValidText();
  const std::string anchor = "gm_beta_per_s";
  const size_t pos = text.find(anchor);  // first one: gyro.x
  text.insert(pos, "gm_beta_typo: 1\n      ");  // used_by_filters keys: indent 6
  const std::string path = temp_dir.File("noise_unknown.yaml");
  WriteText(path, text);
  const auto r = ReadNoiseModel(path);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(),
              HasSubstr(path + ":" + std::to_string(LineOf(text, "gm_beta_typo")) +
                        ": field 'gyro.x.used_by_filters.gm_beta_typo'"));
  EXPECT_THAT(r.status().message(), HasSubstr("unknown key"));
}

TEST(NoiseModelTest, MissingAxisAndMissingKeyAreErrors) {
  const TempDir temp_dir("bridgenav_noise");
  {
    std::string text = ValidText();
    const size_t pos = text.rfind('\n', text.find("white_noise_mps2_per_sqrt_hz")) + 1;
    const size_t end = text.find('\n', pos);
    text.erase(pos, end - pos + 1);  // the whole line
    const std::string path = temp_dir.File("noise_missing_key.yaml");
    WriteText(path, text);
    const auto r = ReadNoiseModel(path);
    ASSERT_FALSE(r.ok());
    EXPECT_THAT(r.status().message(),
                HasSubstr("accel.x.used_by_filters.white_noise_mps2_per_sqrt_hz"));
    EXPECT_THAT(r.status().message(), HasSubstr("missing required key"));
  }
  {
    const std::string text =
        "format: bridgenav_noise_model\nversion: 2\nimu_name: a\nrate_hz: 100\n"
        "axes: sensor\ngyro: {}\naccel: {}\n";
    const std::string path = temp_dir.File("noise_missing_axis.yaml");
    WriteText(path, text);
    const auto r = ReadNoiseModel(path);
    ASSERT_FALSE(r.ok());
    EXPECT_THAT(r.status().message(), HasSubstr("gyro.x"));
  }
}

// Replaces the value of the first `key:` line of text.
std::string ReplaceValue(std::string text, const std::string& key, const std::string& value) {
  const size_t pos = text.find(key + ":");
  EXPECT_NE(pos, std::string::npos) << key;
  const size_t start = pos + key.size() + 1;
  const size_t end = text.find('\n', start);
  text.replace(start, end - start, " " + value);
  return text;
}

TEST(NoiseModelTest, BadValuesAreErrorsNamingTheField) {
  const TempDir temp_dir("bridgenav_noise");
  struct Case {
    std::string key, value, field, what;
  };
  const std::vector<Case> cases = {
      {"white_noise_rad_per_s_per_sqrt_hz", "-1e-4",
       "gyro.x.used_by_filters.white_noise_rad_per_s_per_sqrt_hz", "must be finite and >= 0"},
      {"white_noise_rad_per_s_per_sqrt_hz", "abc",
       "gyro.x.used_by_filters.white_noise_rad_per_s_per_sqrt_hz", "cannot convert"},
      {"white_noise_rad_per_s_per_sqrt_hz", ".nan",
       "gyro.x.used_by_filters.white_noise_rad_per_s_per_sqrt_hz", "not finite"},
      {"gm_beta_per_s", "0", "gyro.x.used_by_filters.gm_beta_per_s", "both zero"},
      {"lod", "-2", "gyro.x.lod", "must be >= 0"},
      {"rate_hz", "0", "rate_hz", "must be positive"},
      {"version", "3", "version", "unsupported version 3 (this build reads 1 and 2)"},
      {"version", "0", "version", "unsupported version 0"},
      {"format", "something_else", "format", "expected 'bridgenav_noise_model'"},
      {"axes", "ned", "axes", "expected sensor or body_rfu, got 'ned'"},
      {"bias_instability_rad_per_s", "-3", "gyro.x.informative.bias_instability_rad_per_s",
       ">= 0"},
  };
  for (const Case& c : cases) {
    const std::string text = ReplaceValue(ValidText(), c.key, c.value);
    const std::string path = temp_dir.File("noise_bad.yaml");
    WriteText(path, text);
    const auto r = ReadNoiseModel(path);
    ASSERT_FALSE(r.ok()) << c.key << " = " << c.value;
    const std::string line = std::to_string(LineOf(text, c.key + ":"));
    EXPECT_THAT(r.status().message(), HasSubstr(path + ":" + line + ": field '" + c.field + "'"))
        << c.key << " = " << c.value;
    EXPECT_THAT(r.status().message(), HasSubstr(c.what)) << c.key << " = " << c.value;
  }
}

TEST(NoiseModelTest, UnreadableFilesAreErrors) {
  const TempDir temp_dir("bridgenav_noise");
  EXPECT_THAT(ReadNoiseModel(temp_dir.File("does_not_exist.yaml")).status().message(),
              HasSubstr("cannot open"));
  const std::string path = temp_dir.File("noise_syntax.yaml");
  WriteText(path, "format: bridgenav_noise_model\nversion: [1\n");
  const auto r = ReadNoiseModel(path);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr(path + ":"));
  WriteText(path, "- just a list\n");
  EXPECT_FALSE(ReadNoiseModel(path).ok());
}

TEST(NoiseModelTest, InvalidModelIsNotWritten) {
  const TempDir temp_dir("bridgenav_noise");
  ImuNoiseModel m = SampleModel();
  m.gyro[1].gm_sigma = -1.0;
  const std::string path = temp_dir.File("noise_invalid_out.yaml");
  std::remove(path.c_str());
  const Status st = WriteNoiseModel(m, path);
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.message(), HasSubstr("gyro.y.used_by_filters.gm_sigma_rad_per_s"));
  struct stat info;
  EXPECT_NE(stat(path.c_str(), &info), 0) << "no file may be left behind";
  m = SampleModel();
  m.rate_hz = -5;
  EXPECT_FALSE(ValidateNoiseModel(m).ok());
  EXPECT_TRUE(ValidateNoiseModel(SampleModel()).ok());
  EXPECT_FALSE(WriteNoiseModel(SampleModel(), "/nonexistent_dir_xyz/model.yaml").ok());
}

// The file says which terms the filters use: a `used_by_filters` section with
// exactly the white noise and the 1GMP, the Allan terms apart, and the axes.
TEST(NoiseModelTest, FileSeparatesUsedAndInformativeTermsAndRecordsAxes) {
  const std::string text = NoiseModelToYaml(SampleModel());
  EXPECT_THAT(text, HasSubstr("version: 2\n"));
  EXPECT_THAT(text, HasSubstr("axes: sensor"));
  EXPECT_THAT(text, HasSubstr("used_by_filters:\n      white_noise_rad_per_s_per_sqrt_hz: "));
  EXPECT_THAT(text, HasSubstr("informative:\n      source: \"allan_fit\"\n"
                              "      bias_instability_rad_per_s: "));
  // The used section of gyro x holds three keys and nothing else.
  const size_t used = text.find("used_by_filters:");
  const size_t method = text.find("method:", used);
  const std::string section = text.substr(used, method - used);
  EXPECT_EQ(std::count(section.begin(), section.end(), '\n'), 4) << section;
  EXPECT_THAT(section, HasSubstr("gm_sigma_rad_per_s"));
  EXPECT_THAT(section, HasSubstr("gm_beta_per_s"));
  // An axis without Allan terms has no informative section.
  ImuNoiseModel m = SampleModel();
  for (auto& a : m.gyro) a.informative = InformativeNoiseTerms();
  for (auto& a : m.accel) a.informative = InformativeNoiseTerms();
  EXPECT_THAT(NoiseModelToYaml(m), ::testing::Not(HasSubstr("informative:")));
  m.axes = NoiseModelAxes::kBodyRfu;
  EXPECT_THAT(NoiseModelToYaml(m), HasSubstr("axes: body_rfu"));
}

// A version-2 file with a term outside its section says where it belongs.
TEST(NoiseModelTest, FlatTermInVersionTwoFileNamesItsSection) {
  const TempDir temp_dir("bridgenav_noise");
  for (const auto& [key, section] :
       std::vector<std::pair<std::string, std::string>>{
           {"rate_random_walk_rad_per_s_per_sqrt_s", "'informative' section"},
           {"gm_sigma_rad_per_s", "'used_by_filters' section"}}) {
    std::string text = ValidText();
    const size_t pos = text.find("    method:");  // gyro.x, axis level (indent 4)
    text.insert(pos, "    " + key + ": 1e-6\n");
    const std::string path = temp_dir.File("noise_flat.yaml");
    WriteText(path, text);
    const auto r = ReadNoiseModel(path);
    ASSERT_FALSE(r.ok()) << key;
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
    EXPECT_THAT(r.status().message(),
                HasSubstr(path + ":" + std::to_string(line) + ": field 'gyro.x." + key + "'"));
    EXPECT_THAT(r.status().message(), HasSubstr(section));
  }
}

// Version-1 files (every term flat, no axes; what `identify` wrote before)
// are read: the Allan terms become informative and no longer reach Qc (the
// old random walk here is 100x the 1GMP's), the axes are unrecorded.
TEST(NoiseModelTest, VersionOneFileIsReadWithAllanTermsInformative) {
  const TempDir temp_dir("bridgenav_noise");
  std::string text =
      "format: bridgenav_noise_model\nversion: 1\nimu_name: old\nrate_hz: 200\n";
  for (const char* sensor : {"gyro", "accel"}) {
    const bool g = std::string(sensor) == "gyro";
    text += std::string(sensor) + ":\n";
    for (const char* axis : {"x", "y", "z"}) {
      text += std::string("  ") + axis + ":\n";
      text += g ? "    white_noise_rad_per_s_per_sqrt_hz: 5e-4\n    gm_sigma_rad_per_s: 1e-4\n"
                  "    gm_beta_per_s: 0.01\n    bias_instability_rad_per_s: 5e-5\n"
                  "    rate_random_walk_rad_per_s_per_sqrt_s: 1.4e-4\n"
                  "    quantization_rad: 3e-7\n"
                : "    white_noise_mps2_per_sqrt_hz: 2e-3\n    gm_sigma_mps2: 1e-2\n"
                  "    gm_beta_per_s: 0.001\n    random_walk_mps2_per_sqrt_s: 4.5e-3\n";
      text += "    method: \"gm_white_ml\"\n    lod: 0\n";
    }
  }
  const std::string path = temp_dir.File("noise_v1.yaml");
  WriteText(path, text);
  const auto r = ReadNoiseModel(path);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->axes, NoiseModelAxes::kUnrecorded);
  EXPECT_EQ(r->gyro[1].white_noise_density, 5e-4);
  EXPECT_EQ(r->gyro[1].gm_sigma, 1e-4);
  EXPECT_EQ(r->accel[2].gm_beta_per_s, 0.001);
  EXPECT_EQ(r->gyro[0].informative.source, "allan_fit");
  EXPECT_EQ(r->gyro[0].informative.bias_instability, 5e-5);
  EXPECT_EQ(r->gyro[2].informative.random_walk, 1.4e-4);
  EXPECT_EQ(r->gyro[2].informative.quantization, 3e-7);
  EXPECT_EQ(r->accel[0].informative.random_walk, 4.5e-3);
  EXPECT_FALSE(r->accel[0].informative.bias_instability.has_value());
  const NoisePsd q = ContinuousNoisePsd(*r);
  EXPECT_DOUBLE_EQ(q(kNoiseGyroBias + 2), 2.0 * 0.01 * 1e-8);
  EXPECT_DOUBLE_EQ(q(kNoiseAccelBias + 0), 2.0 * 0.001 * 1e-4);
  // A version-1 model is not written back without its axes.
  const Status st = WriteNoiseModel(*r, temp_dir.File("noise_v1_out.yaml"));
  ASSERT_FALSE(st.ok());
  EXPECT_THAT(st.message(), HasSubstr("field 'axes'"));
  // Version 1 with version-2 keys is an error, not a silent mix.
  WriteText(path, text + "axes: sensor\n");
  EXPECT_THAT(ReadNoiseModel(path).status().message(), HasSubstr("version 1 has no 'axes'"));
  WriteText(path, ReplaceValue(ValidText(), "version", "1"));
  EXPECT_THAT(ReadNoiseModel(path).status().message(), HasSubstr("version 1 has no 'axes'"));
  std::string no_axes = ReplaceValue(ValidText(), "version", "1");
  no_axes.erase(no_axes.find("axes: sensor"), no_axes.find('\n', no_axes.find("axes: sensor")) -
                                                   no_axes.find("axes: sensor") + 1);
  WriteText(path, no_axes);
  EXPECT_THAT(ReadNoiseModel(path).status().message(),
              HasSubstr("field 'gyro.x.used_by_filters': a version-2 section in a version-1 file"));
}

// ---- NoiseModelInBodyAxes ----------------------------------------------------

// Distinct values on every axis, sensor axes.
ImuNoiseModel Anisotropic() {
  ImuNoiseModel m;
  m.imu_name = "aniso";
  m.rate_hz = 100.0;
  m.axes = NoiseModelAxes::kSensor;
  for (int j = 0; j < 3; ++j) {
    m.gyro[j].white_noise_density = 1e-4 * (1 + j);
    m.gyro[j].gm_sigma = 1e-5 * (1 + 2 * j);
    m.gyro[j].gm_beta_per_s = 1.0 / (100.0 * (1 + j));
    m.gyro[j].method = "g" + std::to_string(j);
    m.gyro[j].lod = j;
    m.accel[j].white_noise_density = 2e-3 * (3 - j);
    m.accel[j].gm_sigma = 1e-3 * (1 + j);
    m.accel[j].gm_beta_per_s = 1.0 / (50.0 + 500.0 * j);
    m.accel[j].method = "a" + std::to_string(j);
  }
  m.gyro[0].informative.bias_instability = 1e-5;
  return m;
}

TEST(NoiseModelAxesTest, IdentityMountingKeepsTheUsedTerms) {
  const ImuNoiseModel m = Anisotropic();
  const auto b = NoiseModelInBodyAxes(m, Eigen::Matrix3d::Identity());
  ASSERT_TRUE(b.ok()) << b.status().message();
  EXPECT_EQ(b->axes, NoiseModelAxes::kBodyRfu);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(b->gyro[i].white_noise_density, m.gyro[i].white_noise_density);
    EXPECT_DOUBLE_EQ(b->gyro[i].gm_sigma, m.gyro[i].gm_sigma);
    EXPECT_DOUBLE_EQ(b->gyro[i].gm_beta_per_s, m.gyro[i].gm_beta_per_s);
    EXPECT_DOUBLE_EQ(b->accel[i].gm_beta_per_s, m.accel[i].gm_beta_per_s);
    EXPECT_EQ(b->gyro[i].method, m.gyro[i].method);
  }
  EXPECT_TRUE(b->gyro[0].informative.empty());  // not carried into body axes
}

// A 90-degree yaw mounting permutes the axes: the mapping is exact.
TEST(NoiseModelAxesTest, NinetyDegreeMountingPermutesAxesExactly) {
  const ImuNoiseModel m = Anisotropic();
  const Eigen::Matrix3d C_bs = MountingFromRpy(0.0, 0.0, DegToRad(90.0));
  const auto b = NoiseModelInBodyAxes(m, C_bs);
  ASSERT_TRUE(b.ok()) << b.status().message();
  int moved = 0;
  for (int i = 0; i < 3; ++i) {
    int j = 0;
    C_bs.row(i).cwiseAbs().maxCoeff(&j);
    moved += j != i;
    for (const auto* s : {&m.gyro, &m.accel}) {
      const auto& body = s == &m.gyro ? b->gyro : b->accel;
      EXPECT_NEAR(body[i].white_noise_density, (*s)[j].white_noise_density,
                  1e-12 * (*s)[j].white_noise_density);
      EXPECT_NEAR(body[i].gm_sigma, (*s)[j].gm_sigma, 1e-12 * (*s)[j].gm_sigma);
      EXPECT_NEAR(body[i].gm_beta_per_s, (*s)[j].gm_beta_per_s, 1e-12 * (*s)[j].gm_beta_per_s);
      EXPECT_EQ(body[i].method, (*s)[j].method);
    }
  }
  EXPECT_EQ(moved, 2);  // x and y swap, z stays
}

// 45 degrees about z: body x and y each see half of the power of sensor x and
// y (weights C^2 = 1/2), the 1GMP Tc is the variance-weighted mean (zero-
// frequency PSD 2 sigma^2 Tc kept), z is untouched; and under any rotation
// the totals over the axes of white PSD, 1GMP variance and 2 sigma^2 Tc are
// kept (the columns of C^2 sum to 1 too).
TEST(NoiseModelAxesTest, RotationMapsVariancesThroughSquaredElements) {
  const ImuNoiseModel m = Anisotropic();
  const Eigen::Matrix3d C45 =
      Eigen::AngleAxisd(DegToRad(45.0), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const auto b = NoiseModelInBodyAxes(m, C45);
  ASSERT_TRUE(b.ok()) << b.status().message();
  const AxisNoiseModel &gx = m.gyro[0], &gy = m.gyro[1];
  const double n2 = 0.5 * (gx.white_noise_density * gx.white_noise_density +
                           gy.white_noise_density * gy.white_noise_density);
  const double v = 0.5 * (gx.gm_sigma * gx.gm_sigma + gy.gm_sigma * gy.gm_sigma);
  const double vtc = 0.5 * (gx.gm_sigma * gx.gm_sigma / gx.gm_beta_per_s +
                            gy.gm_sigma * gy.gm_sigma / gy.gm_beta_per_s);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(b->gyro[i].white_noise_density, std::sqrt(n2), 1e-12 * std::sqrt(n2));
    EXPECT_NEAR(b->gyro[i].gm_sigma, std::sqrt(v), 1e-12 * std::sqrt(v));
    EXPECT_NEAR(1.0 / b->gyro[i].gm_beta_per_s, vtc / v, 1e-9 * vtc / v);
  }
  // Numbers: sigma^2 = (1e-10 + 9e-10) / 2, Tc = (1e-10 100 + 9e-10 200) / 1e-9 = 190 s.
  EXPECT_NEAR(1.0 / b->gyro[0].gm_beta_per_s, 190.0, 1e-9);
  EXPECT_DOUBLE_EQ(b->gyro[2].gm_sigma, m.gyro[2].gm_sigma);
  EXPECT_DOUBLE_EQ(b->gyro[2].gm_beta_per_s, m.gyro[2].gm_beta_per_s);

  const Eigen::Matrix3d C =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, -2.0, 0.5).normalized()).toRotationMatrix();
  const auto r = NoiseModelInBodyAxes(m, C);
  ASSERT_TRUE(r.ok()) << r.status().message();
  for (const auto* s : {&m.accel, &m.gyro}) {
    const auto& body = s == &m.gyro ? r->gyro : r->accel;
    double n_in = 0, n_out = 0, v_in = 0, v_out = 0, a_in = 0, a_out = 0;
    for (int i = 0; i < 3; ++i) {
      n_in += std::pow((*s)[i].white_noise_density, 2);
      n_out += std::pow(body[i].white_noise_density, 2);
      v_in += std::pow((*s)[i].gm_sigma, 2);
      v_out += std::pow(body[i].gm_sigma, 2);
      a_in += std::pow((*s)[i].gm_sigma, 2) / (*s)[i].gm_beta_per_s;
      a_out += std::pow(body[i].gm_sigma, 2) / body[i].gm_beta_per_s;
      EXPECT_GT(body[i].gm_sigma, 0.0);
    }
    EXPECT_NEAR(n_out / n_in, 1.0, 1e-12);
    EXPECT_NEAR(v_out / v_in, 1.0, 1e-12);
    EXPECT_NEAR(a_out / a_in, 1.0, 1e-12);
  }
  // An isotropic model is unchanged by any rotation.
  ImuNoiseModel iso = m;
  for (int i = 0; i < 3; ++i) iso.gyro[i] = iso.gyro[0];
  const auto ri = NoiseModelInBodyAxes(iso, C);
  ASSERT_TRUE(ri.ok());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(ri->gyro[i].gm_beta_per_s, iso.gyro[0].gm_beta_per_s, 1e-15);
    EXPECT_NEAR(ri->gyro[i].white_noise_density, iso.gyro[0].white_noise_density, 1e-15);
  }
}

TEST(NoiseModelAxesTest, BodyModelIsKeptAndUnrecordedAxesNeedIdentityMounting) {
  const Eigen::Matrix3d C_bs = MountingFromRpy(DegToRad(180.0), 0.0, DegToRad(90.0));
  ImuNoiseModel m = Anisotropic();
  m.axes = NoiseModelAxes::kBodyRfu;
  auto b = NoiseModelInBodyAxes(m, C_bs);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b->gyro[0].white_noise_density, m.gyro[0].white_noise_density);
  EXPECT_EQ(b->gyro[1].gm_sigma, m.gyro[1].gm_sigma);
  m.axes = NoiseModelAxes::kUnrecorded;
  b = NoiseModelInBodyAxes(m, Eigen::Matrix3d::Identity());
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b->axes, NoiseModelAxes::kBodyRfu);
  b = NoiseModelInBodyAxes(m, C_bs);
  ASSERT_FALSE(b.ok());
  EXPECT_THAT(b.status().message(), HasSubstr("field 'axes'"));
  EXPECT_THAT(b.status().message(), HasSubstr("axes: sensor"));
}

// Issue 8: the optional uncertainty and second_gm sections.
ImuNoiseModel WithUncertainty() {
  ImuNoiseModel m = Anisotropic();
  AxisNoiseUncertainty u;
  u.source = "gm_white_ml";
  u.gm_beta_per_s = {0.0011, 1.0 / 900.0, 1.0 / 130.0};
  u.gm_sigma = {1e-5, 1.5e-4, 2.5e-4};
  u.white_noise_density = {1e-7, 5.2e-4, 5.3e-4};
  u.gm_log_beta_sd = 0.4123456789012345;
  u.record_correlation_times = 24.0;
  u.gm_beta_crb_rel = 0.3333333333333333;
  u.gm_log_psd_sd = 0.1234567890123457;
  u.gm_log_beta_log_sigma_corr = -0.8765432109876543;
  m.gyro[0].uncertainty = u;
  AxisNoiseUncertainty beta_only;
  beta_only.source = "gm_white_ml";
  beta_only.gm_beta_per_s = {2e-4, 1e-3, 4e-3};
  m.accel[1].uncertainty = beta_only;
  m.gyro[0].second_gm = AxisNoiseModel::SecondGaussMarkov{1e-4, 0.05};
  return m;
}

TEST(NoiseModelUncertaintyTest, RoundTripIsExact) {
  const TempDir temp_dir("bridgenav_noise");
  const ImuNoiseModel m = WithUncertainty();
  const std::string path = temp_dir.File("noise_unc.yaml");
  ASSERT_TRUE(WriteNoiseModel(m, path).ok());
  const auto back = ReadNoiseModel(path);
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_TRUE(back->gyro[0].uncertainty.has_value());
  const AxisNoiseUncertainty& u = *back->gyro[0].uncertainty;
  const AxisNoiseUncertainty& w = *m.gyro[0].uncertainty;
  EXPECT_EQ(u.source, w.source);
  for (const auto& [a, b] : {std::pair{&u.gm_beta_per_s, &w.gm_beta_per_s},
                             std::pair{&u.gm_sigma, &w.gm_sigma},
                             std::pair{&u.white_noise_density, &w.white_noise_density}}) {
    EXPECT_EQ(a->se, b->se);
    EXPECT_EQ(a->lo95, b->lo95);
    EXPECT_EQ(a->hi95, b->hi95);
  }
  EXPECT_EQ(u.gm_log_beta_sd, w.gm_log_beta_sd);
  EXPECT_EQ(u.record_correlation_times, w.record_correlation_times);
  EXPECT_EQ(u.gm_beta_crb_rel, w.gm_beta_crb_rel);
  EXPECT_EQ(u.gm_log_psd_sd, w.gm_log_psd_sd);
  EXPECT_EQ(u.gm_log_beta_log_sigma_corr, w.gm_log_beta_log_sigma_corr);
  ASSERT_TRUE(back->accel[1].uncertainty.has_value());
  // Not given: neither key is written, and both read back as 0.
  EXPECT_EQ(back->accel[1].uncertainty->gm_log_psd_sd, 0.0);
  EXPECT_EQ(back->accel[1].uncertainty->gm_log_beta_log_sigma_corr, 0.0);
  EXPECT_FALSE(back->accel[1].uncertainty->gm_sigma.known());
  EXPECT_EQ(back->accel[1].uncertainty->gm_beta_per_s.hi95, 4e-3);
  EXPECT_FALSE(back->gyro[1].uncertainty.has_value());
  ASSERT_TRUE(back->gyro[0].second_gm.has_value());
  EXPECT_EQ(back->gyro[0].second_gm->gm_sigma, 1e-4);
  EXPECT_EQ(back->gyro[0].second_gm->gm_beta_per_s, 0.05);
  const std::string text = NoiseModelToYaml(m);
  EXPECT_THAT(text, HasSubstr("gm_beta_per_s_ci95: ["));
  EXPECT_THAT(text, HasSubstr("gm_sigma_rad_per_s_se"));
  EXPECT_THAT(text, HasSubstr("white_noise_mps2_per_sqrt_hz") );
  EXPECT_THAT(text, HasSubstr("second_gm:"));
  EXPECT_THAT(text, HasSubstr("gm_log_psd_sd: 0.1234567890123457"));
  EXPECT_EQ(text.find("gm_log_psd_sd"), text.rfind("gm_log_psd_sd"));  // gyro x only
}

// The smoother's prior width: the file's value first, then the interval,
// then the standard error; nothing without an uncertainty or a 1GMP.
TEST(NoiseModelUncertaintyTest, LogBetaStdDevAccessor) {
  ImuNoiseModel m = WithUncertainty();
  EXPECT_EQ(GmLogBetaStdDev(m.gyro[0]), 0.4123456789012345);
  const auto from_ci = GmLogBetaStdDev(m.accel[1]);
  ASSERT_TRUE(from_ci.has_value());
  EXPECT_NEAR(*from_ci, std::log(4.0) / (2.0 * 1.959963984540054), 1e-15);
  m.accel[1].uncertainty->gm_beta_per_s.lo95 = 0.0;
  m.accel[1].uncertainty->gm_beta_per_s.hi95 = 0.0;
  const auto from_se = GmLogBetaStdDev(m.accel[1]);
  ASSERT_TRUE(from_se.has_value());
  EXPECT_NEAR(*from_se, 2e-4 / m.accel[1].gm_beta_per_s, 1e-15);
  EXPECT_FALSE(GmLogBetaStdDev(m.gyro[1]).has_value());
  AxisNoiseModel no_gm = m.gyro[0];
  no_gm.gm_sigma = no_gm.gm_beta_per_s = 0.0;
  EXPECT_FALSE(GmLogBetaStdDev(no_gm).has_value());
}

TEST(NoiseModelUncertaintyTest, BadSectionsAreErrorsNamingFieldAndLine) {
  const TempDir temp_dir("bridgenav_noise");
  const std::string good = NoiseModelToYaml(WithUncertainty());
  struct Edit {
    std::string from, to, field, what;
  };
  const std::vector<Edit> edits = {
      {"gm_beta_per_s_ci95: [", "gm_beta_per_s_ci95: [0.5, 0.1]", "gm_beta_per_s_ci95",
       "lo <= hi"},
      {"gm_sigma_rad_per_s_ci95", "gm_sigma_rad_per_s_ci_typo: [1e-4, 2e-4]",
       "gm_sigma_rad_per_s_se", "give both"},
      {"record_correlation_times: 24", "record_correlation_times: -24",
       "record_correlation_times", "must be finite and >= 0"},
      {"gm_beta_per_s: 0.050", "gm_beta_per_s: -0.05", "second_gm.gm_beta_per_s", "> 0"},
      {"gm_log_beta_log_sigma_corr:", "gm_log_beta_log_sigma_corr: -1.5",
       "gm_log_beta_log_sigma_corr", "must be in [-1, 1]"},
      {"gm_log_psd_sd:", "gm_log_psd_sd: -0.1", "gm_log_psd_sd", "must be finite and >= 0"},
      {"gm_log_psd_sd:", "gm_log_psd_typo: 0.1", "gm_log_beta_log_sigma_corr",
       "given without gm_log_psd_sd"},
  };
  for (const Edit& e : edits) {
    std::string text = good;
    const size_t pos = text.find(e.from);
    ASSERT_NE(pos, std::string::npos) << e.from;
    // The edit replaces `from` up to the end of its line.
    const size_t eol = text.find('\n', pos);
    text.replace(pos, eol - pos, e.to);
    const std::string path = temp_dir.File("noise_bad_unc.yaml");
    WriteText(path, text);
    const auto r = ReadNoiseModel(path);
    ASSERT_FALSE(r.ok()) << e.from;
    EXPECT_THAT(r.status().message(), HasSubstr(path + ":")) << e.from;
    EXPECT_THAT(r.status().message(), HasSubstr(e.field)) << r.status().message();
    EXPECT_THAT(r.status().message(), HasSubstr(e.what)) << r.status().message();
  }
}

TEST(NoiseModelUncertaintyTest, NinetyDegreeMountingCarriesItExactly) {
  const ImuNoiseModel m = WithUncertainty();
  const Eigen::Matrix3d C_bs = MountingFromRpy(0.0, 0.0, DegToRad(90.0));
  const auto b = NoiseModelInBodyAxes(m, C_bs);
  ASSERT_TRUE(b.ok()) << b.status().message();
  int j = 0;  // the body axis that sees sensor gyro x
  C_bs.col(0).cwiseAbs().maxCoeff(&j);
  ASSERT_TRUE(b->gyro[j].uncertainty.has_value());
  EXPECT_NEAR(b->gyro[j].uncertainty->gm_beta_per_s.hi95, 1.0 / 130.0, 1e-15);
  EXPECT_NEAR(*GmLogBetaStdDev(b->gyro[j]), 0.4123456789012345, 1e-15);
  ASSERT_TRUE(b->gyro[j].second_gm.has_value());
  EXPECT_EQ(b->gyro[j].second_gm->gm_beta_per_s, 0.05);
}

// CombineSecondGm: the moment matching of the simulator's
// noise_model_true.yaml (variance and zero-frequency PSD 2 sigma^2 Tc kept);
// NoiseModelInBodyAxes folds a second_gm the same way under a mounting that
// mixes the axes (it is carried as it is under a permutation, above).
TEST(NoiseModelUncertaintyTest, SecondGmIsFoldedByMomentMatching) {
  AxisNoiseModel a;
  a.white_noise_density = 5e-4;
  a.gm_sigma = 2e-4;
  a.gm_beta_per_s = 1.0 / 1500.0;
  a.second_gm = AxisNoiseModel::SecondGaussMarkov{1e-4, 1.0 / 20.0};
  const AxisNoiseModel c = CombineSecondGm(a);
  EXPECT_FALSE(c.second_gm.has_value());
  EXPECT_NEAR(c.gm_sigma * c.gm_sigma, 5e-8, 1e-22);
  EXPECT_NEAR(1.0 / c.gm_beta_per_s, (4e-8 * 1500.0 + 1e-8 * 20.0) / 5e-8, 1e-9);
  EXPECT_EQ(c.white_noise_density, a.white_noise_density);
  a.second_gm.reset();
  EXPECT_EQ(CombineSecondGm(a).gm_sigma, a.gm_sigma);

  ImuNoiseModel m = WithUncertainty();  // second_gm on sensor gyro x
  EXPECT_TRUE(HasSecondGm(m));
  EXPECT_FALSE(HasSecondGm(CombineSecondGm(m)));
  const Eigen::Matrix3d C_bs = MountingFromRpy(0.0, 0.0, DegToRad(30.0));
  const auto b = NoiseModelInBodyAxes(m, C_bs);
  ASSERT_TRUE(b.ok()) << b.status().message();
  const auto folded = NoiseModelInBodyAxes(CombineSecondGm(m), C_bs);
  ASSERT_TRUE(folded.ok()) << folded.status().message();
  for (int i = 0; i < 3; ++i) {
    EXPECT_FALSE(b->gyro[i].second_gm.has_value()) << i;
    EXPECT_NEAR(b->gyro[i].gm_sigma, folded->gyro[i].gm_sigma, 1e-18) << i;
    EXPECT_NEAR(b->gyro[i].gm_beta_per_s, folded->gyro[i].gm_beta_per_s, 1e-15) << i;
  }
  // Body x and y see sensor x's second component: their variance grew.
  const auto without = NoiseModelInBodyAxes(Anisotropic(), C_bs);
  ASSERT_TRUE(without.ok());
  EXPECT_GT(b->gyro[0].gm_sigma, without->gyro[0].gm_sigma);
  EXPECT_GT(b->gyro[1].gm_sigma, without->gyro[1].gm_sigma);
}

}  // namespace
}  // namespace bridgenav
