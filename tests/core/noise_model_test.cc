#include "core/noise_model.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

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
  m.gyro[0].bias_instability = 4.8e-5;
  m.gyro[1].random_walk = 1.234567890123456789e-6;
  m.gyro[2].quantization = 3e-7;
  m.accel[2].bias_instability = 0.0;
  return m;
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

void ExpectAxisEq(const AxisNoiseModel& a, const AxisNoiseModel& b) {
  EXPECT_EQ(a.white_noise_density, b.white_noise_density);  // bit-exact (17 digits)
  EXPECT_EQ(a.gm_sigma, b.gm_sigma);
  EXPECT_EQ(a.gm_beta_per_s, b.gm_beta_per_s);
  EXPECT_EQ(a.bias_instability, b.bias_instability);
  EXPECT_EQ(a.random_walk, b.random_walk);
  EXPECT_EQ(a.quantization, b.quantization);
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
  text.insert(pos, "gm_beta_typo: 1\n    ");  // axis keys are indented by 4
  const std::string path = temp_dir.File("noise_unknown.yaml");
  WriteText(path, text);
  const auto r = ReadNoiseModel(path);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(),
              HasSubstr(path + ":" + std::to_string(LineOf(text, "gm_beta_typo")) +
                        ": field 'gyro.x.gm_beta_typo'"));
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
    EXPECT_THAT(r.status().message(), HasSubstr("accel.x.white_noise_mps2_per_sqrt_hz"));
    EXPECT_THAT(r.status().message(), HasSubstr("missing required key"));
  }
  {
    const std::string text =
        "format: bridgenav_noise_model\nversion: 1\nimu_name: a\nrate_hz: 100\n"
        "gyro: {}\naccel: {}\n";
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
      {"white_noise_rad_per_s_per_sqrt_hz", "-1e-4", "gyro.x.white_noise_rad_per_s_per_sqrt_hz",
       "must be finite and >= 0"},
      {"white_noise_rad_per_s_per_sqrt_hz", "abc", "gyro.x.white_noise_rad_per_s_per_sqrt_hz",
       "cannot convert"},
      {"white_noise_rad_per_s_per_sqrt_hz", ".nan", "gyro.x.white_noise_rad_per_s_per_sqrt_hz",
       "not finite"},
      {"gm_beta_per_s", "0", "gyro.x.gm_beta_per_s", "both zero"},
      {"lod", "-2", "gyro.x.lod", "must be >= 0"},
      {"rate_hz", "0", "rate_hz", "must be positive"},
      {"version", "2", "version", "unsupported version 2"},
      {"format", "something_else", "format", "expected 'bridgenav_noise_model'"},
      {"bias_instability_rad_per_s", "-3", "gyro.x.bias_instability_rad_per_s", ">= 0"},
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
  EXPECT_THAT(st.message(), HasSubstr("gyro.y.gm_sigma_rad_per_s"));
  struct stat info;
  EXPECT_NE(stat(path.c_str(), &info), 0) << "no file may be left behind";
  m = SampleModel();
  m.rate_hz = -5;
  EXPECT_FALSE(ValidateNoiseModel(m).ok());
  EXPECT_TRUE(ValidateNoiseModel(SampleModel()).ok());
  EXPECT_FALSE(WriteNoiseModel(SampleModel(), "/nonexistent_dir_xyz/model.yaml").ok());
}

}  // namespace
}  // namespace bridgenav
