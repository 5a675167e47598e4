#include "core/run_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/conventions.h"
#include "core/units.h"
#include "tests/core/io_test_util.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav {
namespace {

using io::testing::WriteText;

// One directory per test under a process-wide TempDir, removed at exit.
std::string TestDir() {
  static const ::bridgenav::testing::TempDir root("bridgenav_run_config");
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string dir = root.File(std::string(info->test_suite_name()) + "_" + info->name());
  std::filesystem::create_directories(dir);
  return dir;
}
using ::testing::HasSubstr;

// Every field changed from its default, with values that need all 17 digits.
RunConfig AllFieldsChanged() {
  RunConfig c;
  c.imu.file = "imu data/a b.csv";
  c.imu.format = ImuFormat::kAdis16405;
  c.imu.rate_hz = 1.0 / 3.0 * 300.0;
  c.imu.gps_week = 2100;
  c.imu.tag_file = "x.tag";
  c.imu.columns_gyro = {3, 2, 1};
  c.imu.columns_acc = {10000, 0, 7};
  c.imu.columns_gyro_unit = ImuGyroUnit::kRadPerS;
  c.imu.columns_acc_unit = ImuAccUnit::kMps2;
  c.imu.columns_header_lines = 0;
  c.imu.columns_time = 12;
  c.imu.columns_time_unit_s = 0.1 + 0.2;
  c.imu.columns_delimiter = ColumnDelimiter::kSpace;
  c.imu.time_tag = ImuTimeTag::kStart;
  c.imu.axes = "y,x,-z";
  c.gnss = {"g.pos", GnssStdSource::kHdop, 0.1 + 0.2, 2.0 / 3.0, 1.7, 1e-300, "cut s.yaml"};
  c.sensor.lever_arm_m = {0.1, -0.2, 1.5e-17};
  c.sensor.mounting_rpy_deg = {180.0, -0.0, 359.99999999999994};
  c.sensor.imu_time_offset_s = -18.000000000000004;
  c.sensor.p0_pos_sigma_enu_m = {1, 2, 3};
  c.sensor.p0_vel_sigma_enu_mps = {0.01, 0.02, 0.03};
  c.sensor.p0_roll_pitch_sigma_deg = 0.7;
  c.sensor.p0_heading_sigma_deg = 45.5;
  c.sensor.p0_gyro_bias_sigma_dps = {0.25, 0.5, 1.0};
  c.sensor.p0_accel_bias_sigma_mg = {10, 20, 40};
  c.noise = {"noise_model.yaml", std::sqrt(2.0)};
  c.filter = {Solution::kEkfRw, 0.99, 0.005, 27.877, 3};
  c.fis = {30, "my rules.fll", 0.05, 20.0, 0.2, 5.0};
  c.init = {InitMode::kReference, 2.5, 4.5, "ref.asc"};
  c.smoother = {Backend::kFullSmoother, 12.5, 7.25, 0.2, LinearSolver::kDenseSchur, 7, 0.5, 2,
                RobustLoss::kCauchy, 2.5, 4.5, 3, 0.375, false, 0.25, 0.75, false, 0.5, false,
                "windows.csv", GnssErrorStatesMode::kOn};
  c.smoother.fis_r_scales = true;
  c.smoother.fis_q_scales = true;
  c.output = {"out/traj.csv", 10.0, "debug", false};
  return c;
}

StatusOr<RunConfig> RoundTrip(const RunConfig& c) {
  return ReadRunConfig(WriteText(TestDir(), "rt.yaml", RunConfigToYaml(c)));
}

TEST(RunConfigTest, DefaultsRoundTripThroughYaml) {
  const StatusOr<RunConfig> back = RoundTrip(RunConfig{});
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_TRUE(*back == RunConfig{}) << RunConfigToYaml(*back);
}

TEST(RunConfigTest, EveryChangedFieldRoundTripsBitExactly) {
  const RunConfig changed = AllFieldsChanged();
  ASSERT_TRUE(changed.Validate().ok()) << changed.Validate().message();
  ASSERT_FALSE(changed == RunConfig{});
  const StatusOr<RunConfig> back = RoundTrip(changed);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_TRUE(*back == changed) << RunConfigToYaml(*back);
  EXPECT_EQ(back->gnss.position_std_m, 0.1 + 0.2);  // not 0.3
  EXPECT_TRUE(std::signbit(back->sensor.mounting_rpy_deg[1]));
  EXPECT_EQ(back->imu.file, "imu data/a b.csv");
}

TEST(RunConfigTest, ShortestFormIsPrinted) {
  const std::string yaml = RunConfigToYaml(RunConfig{});
  EXPECT_THAT(yaml, HasSubstr("gating_probability: 0.999\n"));
  EXPECT_THAT(yaml, HasSubstr("t_pre_s: 30\n"));
  EXPECT_THAT(yaml, HasSubstr("solution: fs\n"));
}

TEST(RunConfigTest, ExampleFileHoldsTheDocumentedDefaults) {
  const StatusOr<RunConfig> example =
      ReadRunConfig(std::string(BRIDGENAV_SOURCE_DIR) + "/data/config/run_example.yaml");
  ASSERT_TRUE(example.ok()) << example.status().message();
  EXPECT_TRUE(*example == RunConfig{}) << RunConfigToYaml(*example);
  EXPECT_EQ(example->fis.window_epochs, 20);
  EXPECT_EQ(example->fis.rule_file, "data/fis/fis_soekf.fll");
  EXPECT_EQ(example->smoother.t_pre_s, 30.0);
  EXPECT_EQ(example->filter.solution, Solution::kFs);
}

TEST(RunConfigTest, EmptyFileAndEmptySectionsGiveDefaults) {
  const std::string dir = TestDir();
  StatusOr<RunConfig> c = ReadRunConfig(WriteText(dir, "a.yaml", "imu:\nsmoother: {}\n"));
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_TRUE(*c == RunConfig{});
}

// gnss.error_states: the former booleans still read, auto is the default,
// anything else names the field and the accepted values.
TEST(RunConfigTest, GnssErrorStatesReadsTrueFalseAndAuto) {
  const std::string dir = TestDir();
  for (const auto& [text, mode] :
       {std::pair{"true", GnssErrorStatesMode::kOn}, std::pair{"false", GnssErrorStatesMode::kOff},
        std::pair{"auto", GnssErrorStatesMode::kAuto}}) {
    const StatusOr<RunConfig> c = ReadRunConfig(
        WriteText(dir, "g.yaml", std::string("gnss:\n  error_states: ") + text + "\n"));
    ASSERT_TRUE(c.ok()) << c.status().message();
    EXPECT_EQ(c->gnss.error_states, mode) << text;
  }
  EXPECT_EQ(RunConfig{}.gnss.error_states, GnssErrorStatesMode::kAuto);
  const StatusOr<RunConfig> bad =
      ReadRunConfig(WriteText(dir, "g.yaml", "gnss:\n  error_states: maybe\n"));
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.status().message(), HasSubstr("error_states"));
  EXPECT_THAT(bad.status().message(), HasSubstr("false | true | auto"));
}

TEST(RunConfigTest, BackendReadsEveryChoiceIncludingRts) {
  const std::string dir = TestDir();
  for (const auto& [text, backend] :
       {std::pair{"filter", Backend::kFilter}, std::pair{"outage-smoother", Backend::kOutageSmoother},
        std::pair{"full-smoother", Backend::kFullSmoother}, std::pair{"rts", Backend::kRts}}) {
    const StatusOr<RunConfig> c = ReadRunConfig(
        WriteText(dir, "b.yaml", std::string("smoother:\n  backend: ") + text + "\n"));
    ASSERT_TRUE(c.ok()) << c.status().message();
    EXPECT_EQ(c->smoother.backend, backend) << text;
    EXPECT_STREQ(ToString(backend), text);
  }
  EXPECT_TRUE(SolvesWindows(Backend::kOutageSmoother));
  EXPECT_TRUE(SolvesWindows(Backend::kFullSmoother));
  EXPECT_FALSE(SolvesWindows(Backend::kRts));
  EXPECT_FALSE(SolvesWindows(Backend::kFilter));
  const StatusOr<RunConfig> bad =
      ReadRunConfig(WriteText(dir, "b.yaml", "smoother:\n  backend: rauch\n"));
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.status().message(), HasSubstr("smoother.backend"));
  EXPECT_THAT(bad.status().message(), HasSubstr("rts"));
}

TEST(RunConfigTest, PartialSectionKeepsOtherDefaults) {
  const std::string path = WriteText(TestDir(), "a.yaml",
                                     "smoother:\n  t_post_s: 45\n  reinit_filter: true\n"
                                     "  fis_q_scales: true\nsensor:\n"
                                     "  lever_arm_m: [0.1, 0.2, 1.5]\n");
  StatusOr<RunConfig> c = ReadRunConfig(path);
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->smoother.t_post_s, 45.0);
  EXPECT_TRUE(c->smoother.reinit_filter);
  EXPECT_FALSE(RunConfig().smoother.reinit_filter);
  EXPECT_TRUE(c->smoother.fis_q_scales);
  EXPECT_FALSE(c->smoother.fis_r_scales);
  EXPECT_FALSE(RunConfig().smoother.fis_q_scales);
  EXPECT_EQ(c->smoother.t_pre_s, 30.0);
  EXPECT_EQ(c->sensor.lever_arm_m, (std::array<double, 3>{0.1, 0.2, 1.5}));
}

TEST(RunConfigTest, UnknownNestedKeyNamesFileLineAndQualifiedKey) {
  const std::string path = WriteText(TestDir(), "typo.yaml",
                                     "filter:\n  solution: fs\nsmoother:\n"
                                     "  t_pre_s: 30\n  t_pree_s: 5\n");
  const StatusOr<RunConfig> c = ReadRunConfig(path);
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.status().message(), HasSubstr(path + ":5:"));
  EXPECT_THAT(c.status().message(), HasSubstr("'smoother.t_pree_s'"));
  EXPECT_THAT(c.status().message(), HasSubstr("unknown key"));
}

TEST(RunConfigTest, UnknownSectionIsAnError) {
  const std::string path = WriteText(TestDir(), "s.yaml",
                                     "imu:\n  rate_hz: 100\nsmoothr:\n"
                                     "  t_pre_s: 1\n");
  const StatusOr<RunConfig> c = ReadRunConfig(path);
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.status().message(), HasSubstr(path + ":3:"));
  EXPECT_THAT(c.status().message(), HasSubstr("'smoothr'"));
}

TEST(RunConfigTest, NegativeTPreIsAnErrorNamingTheKeyAndLine) {
  const std::string path =
      WriteText(TestDir(), "neg.yaml", "smoother:\n  backend: filter\n  t_pre_s: -1\n");
  const StatusOr<RunConfig> c = ReadRunConfig(path);
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.status().message(), HasSubstr(path + ":3: field 'smoother.t_pre_s'"));
  EXPECT_THAT(c.status().message(), HasSubstr(">= 0"));
}

TEST(RunConfigTest, BadSolutionNameIsAnErrorNamingTheKey) {
  const std::string path =
      WriteText(TestDir(), "sol.yaml", "filter:\n  solution: fis-ekf\n");
  const StatusOr<RunConfig> c = ReadRunConfig(path);
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.status().message(), HasSubstr(path + ":2: field 'filter.solution'"));
  EXPECT_THAT(c.status().message(), HasSubstr("'fis-ekf'"));
  EXPECT_THAT(c.status().message(), HasSubstr("soekf-gm"));  // lists the choices
}

TEST(RunConfigTest, WrongTypesAreErrorsNamingTheKey) {
  const std::string dir = TestDir();
  const std::pair<std::string, std::string> cases[] = {
      {"smoother:\n  max_iterations: 2.5\n", "smoother.max_iterations"},
      {"smoother:\n  backend: maybe\n", "smoother.backend"},
      {"sensor:\n  lever_arm_m: [0.1, 0.2]\n", "sensor.lever_arm_m"},
      {"sensor:\n  mounting_rpy_deg: 5\n", "sensor.mounting_rpy_deg"},
      {"output:\n  rate_hz: fast\n", "output.rate_hz"},
      {"fis: 20\n", "fis"},
  };
  for (const auto& [text, key] : cases) {
    const StatusOr<RunConfig> c = ReadRunConfig(WriteText(dir, "t.yaml", text));
    ASSERT_FALSE(c.ok()) << text;
    EXPECT_THAT(c.status().message(), HasSubstr("field '" + key + "'")) << text;
  }
}

TEST(RunConfigTest, CrossFieldRulesUseTheKeyLineWhenPresent) {
  const std::string path = WriteText(TestDir(), "x.yaml", "fis:\n  mu_min: 2\n");
  const StatusOr<RunConfig> c = ReadRunConfig(path);
  ASSERT_FALSE(c.ok());
  EXPECT_THAT(c.status().message(), HasSubstr(path + ":2: field 'fis.mu_min'"));
  const std::string ref = WriteText(TestDir(), "r.yaml", "init:\n  mode: reference\n");
  const StatusOr<RunConfig> r = ReadRunConfig(ref);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("field 'init.reference_file'"));
}

TEST(RunConfigTest, ValidateNamesTheKey) {
  EXPECT_TRUE(RunConfig{}.Validate().ok());
  RunConfig c;
  c.smoother.t_pre_s = -0.5;
  EXPECT_THAT(c.Validate().message(), HasSubstr("field 'smoother.t_pre_s'"));
  c = RunConfig{};
  c.fis.window_epochs = 1;
  EXPECT_THAT(c.Validate().message(), HasSubstr("field 'fis.window_epochs'"));
  c = RunConfig{};
  c.filter.gating_probability = 1.5;
  EXPECT_THAT(c.Validate().message(), HasSubstr("field 'filter.gating_probability'"));
  c = RunConfig{};
  c.sensor.p0_gyro_bias_sigma_dps[2] = 0.0;
  EXPECT_THAT(c.Validate().message(), HasSubstr("field 'sensor.p0_gyro_bias_sigma_dps'"));
  c = RunConfig{};
  c.sensor.lever_arm_m[0] = std::nan("");
  EXPECT_THAT(c.Validate().message(), HasSubstr("field 'sensor.lever_arm_m'"));
  c = RunConfig{};
  c.constraints.nhc_aided_std_mps = -0.03;
  EXPECT_THAT(c.Validate().message(), HasSubstr("field 'constraints.nhc_aided_std_mps'"));
  c = RunConfig{};
  c.constraints.nhc_aided_interval_s = 0.0;  // 0 = the outage spacing
  EXPECT_TRUE(c.Validate().ok());
}

TEST(RunConfigTest, FlatSettingsOverrideTheFile) {
  const std::string path = WriteText(TestDir(), "f.yaml",
                                     "filter:\n  solution: ekf\nsensor:\n"
                                     "  lever_arm_m: [1, 2, 3]\noutput:\n  rate_hz: 1\n");
  StatusOr<RunConfig> c = ReadRunConfig(path);
  ASSERT_TRUE(c.ok()) << c.status().message();
  const std::map<std::string, std::string> flat = {{"imu", "imu.txt"},
                                                   {"imu_format", "kfgins"},
                                                   {"gnss", "gnss.nmea"},
                                                   {"noise_model", "nm.yaml"},
                                                   {"solution", "soekf-gm"},
                                                   {"init", "moving"},
                                                   {"reference", "truth.nav"},
                                                   {"lever_arm_m", "0.1,0.2,1.5"},
                                                   {"mounting_rpy_deg", "0, 180 ,-90"},
                                                   {"out", "t.csv"},
                                                   {"output_rate_hz", "10"},
                                                   {"debug_out", "dbg"},
                                                   {"outages", "cut.yaml"},
                                                   {"backend", "full-smoother"},
                                                   {"constraints", "nhc,zaru"},
                                                   {"odometer", "odo.csv"},
                                                   {"format", "kfgins"},
                                                   {"rate", "200"},
                                                   {"gps_week", "2370"},
                                                   {"tag", "t.tag"},
                                                   {"columns_gyro", "4,5,6"},
                                                   {"columns_acc", "1,2,3"},
                                                   {"columns_gyro_unit", "rad_per_s"},
                                                   {"columns_acc_unit", "mps2"},
                                                   {"columns_header_lines", "2"},
                                                   {"columns_time", "0"},
                                                   {"columns_time_unit_s", "0.001"},
                                                   {"columns_delimiter", "tab"},
                                                   {"imu_time_tag", "start"},
                                                   {"imu_axes", "y,x,-z"}};
  ASSERT_EQ(flat.size(), FlatSettingNames().size());
  ASSERT_TRUE(ApplyFlatSettings(flat, &*c).ok());
  EXPECT_EQ(c->smoother.backend, Backend::kFullSmoother);
  EXPECT_EQ(c->constraints.enabled, "nhc,zaru");
  EXPECT_EQ(c->constraints.odometer_file, "odo.csv");
  EXPECT_EQ(c->imu.file, "imu.txt");
  EXPECT_EQ(c->imu.format, ImuFormat::kKfGins);
  EXPECT_EQ(c->gnss.file, "gnss.nmea");
  EXPECT_EQ(c->noise.model_file, "nm.yaml");
  EXPECT_EQ(c->filter.solution, Solution::kSoekfGm);
  EXPECT_EQ(c->init.mode, InitMode::kMoving);
  EXPECT_EQ(c->init.reference_file, "truth.nav");
  EXPECT_EQ(c->sensor.lever_arm_m, (std::array<double, 3>{0.1, 0.2, 1.5}));
  EXPECT_EQ(c->sensor.mounting_rpy_deg, (std::array<double, 3>{0.0, 180.0, -90.0}));
  EXPECT_EQ(c->output.file, "t.csv");
  EXPECT_EQ(c->output.rate_hz, 10.0);
  EXPECT_EQ(c->output.debug_out, "dbg");
  EXPECT_EQ(c->gnss.outages_file, "cut.yaml");
  EXPECT_EQ(c->imu.rate_hz, 200.0);
  EXPECT_EQ(c->imu.gps_week, 2370);
  EXPECT_EQ(c->imu.tag_file, "t.tag");
  EXPECT_EQ(c->imu.columns_gyro, (std::array<int, 3>{4, 5, 6}));
  EXPECT_EQ(c->imu.columns_acc, (std::array<int, 3>{1, 2, 3}));
  EXPECT_EQ(c->imu.columns_gyro_unit, ImuGyroUnit::kRadPerS);
  EXPECT_EQ(c->imu.columns_acc_unit, ImuAccUnit::kMps2);
  EXPECT_EQ(c->imu.columns_header_lines, 2);
  EXPECT_EQ(c->imu.columns_time, 0);
  EXPECT_EQ(c->imu.columns_time_unit_s, 0.001);
  EXPECT_EQ(c->imu.columns_delimiter, ColumnDelimiter::kTab);
  EXPECT_EQ(c->imu.time_tag, ImuTimeTag::kStart);
  EXPECT_EQ(c->imu.axes, "y,x,-z");
  EXPECT_EQ(c->smoother.t_pre_s, 30.0);  // untouched
}

// The IMU input flags of every subcommand: --format and run's older
// --imu_format must agree; bad values name the flag.
TEST(RunConfigTest, ImuInputFlagsAreCheckedByName) {
  RunConfig c;
  EXPECT_THAT(
      ApplyFlatSettings({{"format", "columns"}, {"imu_format", "csv"}}, &c).message(),
      HasSubstr("field 'imu_format': 'csv' disagrees with --format 'columns'"));
  EXPECT_THAT(ApplyFlatSettings({{"columns_gyro", "1,2"}}, &c).message(),
              HasSubstr("field 'columns_gyro': expected three comma-separated column "
                        "indices 0..10000, got '1,2'"));
  EXPECT_THAT(ApplyFlatSettings({{"columns_acc", "1,-2,3"}}, &c).message(),
              HasSubstr("field 'columns_acc'"));
  EXPECT_THAT(ApplyFlatSettings({{"columns_gyro_unit", "deg"}}, &c).message(),
              HasSubstr("field 'columns_gyro_unit': unknown value 'deg' (expected dps | "
                        "rad_per_s)"));
  EXPECT_THAT(ApplyFlatSettings({{"imu_time_tag", "middle"}}, &c).message(),
              HasSubstr("field 'imu_time_tag': unknown value 'middle' (expected end | "
                        "start)"));
  EXPECT_THAT(ApplyFlatSettings({{"gps_week", "23.5"}}, &c).message(),
              HasSubstr("field 'gps_week': expected an integer, got '23.5'"));
  EXPECT_THAT(ApplyFlatSettings({{"columns_delimiter", "|"}}, &c).message(),
              HasSubstr("field 'columns_delimiter': unknown value '|' (expected , | ; | "
                        "tab | space)"));
}

// Value rules (Validate) and what reading needs (CheckImuInput), named by
// schema key or by flag.
TEST(RunConfigTest, ImuInputRulesNameTheKeyOrTheFlag) {
  RunConfig::Imu imu;
  imu.file = "imu.csv";
  imu.axes = "x,y,-z";
  EXPECT_THAT(ValidateImuSettings(imu, ImuFieldNames::kFlags).message(),
              HasSubstr("field 'imu_axes': 'x,y,-z' is a mirror image"));
  EXPECT_THAT(ValidateImuSettings(imu, ImuFieldNames::kSchema).message(),
              HasSubstr("field 'imu.axes': 'x,y,-z' is a mirror image"));
  imu.axes = "y,x,-z";
  EXPECT_TRUE(ValidateImuSettings(imu, ImuFieldNames::kFlags).ok());
  EXPECT_THAT(CheckImuInput(imu, ImuFieldNames::kFlags).message(),
              HasSubstr("field 'imu_axes': applies to imu formats columns and adis16405 "
                        "only (format 'csv' has its own fixed axes)"));
  imu.format = ImuFormat::kColumns;
  EXPECT_THAT(CheckImuInput(imu, ImuFieldNames::kFlags).message(),
              HasSubstr("field 'rate': required (> 0) by imu format 'columns' when the "
                        "file has no time column (columns_time -1)"));
  EXPECT_THAT(
      CheckImuInput(imu, ImuFieldNames::kSchema).message(),
      HasSubstr("field 'imu.rate_hz': required (> 0) by imu format 'columns' when "
                "the file has no time column (imu.columns_time -1)"));
  imu.rate_hz = 100.0;
  EXPECT_TRUE(CheckImuInput(imu, ImuFieldNames::kFlags).ok());
  imu.gps_week = 2370;
  EXPECT_THAT(CheckImuInput(imu, ImuFieldNames::kFlags).message(),
              HasSubstr("field 'gps_week': seconds of week need a time column "
                        "(columns_time)"));
  imu.columns_time = 0;
  imu.rate_hz = 0.0;
  EXPECT_TRUE(CheckImuInput(imu, ImuFieldNames::kFlags).ok());
  imu.format = ImuFormat::kKfGins;
  imu.axes.clear();
  imu.gps_week = -1;
  EXPECT_THAT(CheckImuInput(imu, ImuFieldNames::kFlags).message(),
              HasSubstr("field 'gps_week': required (>= 0) by imu format 'kfgins'"));
  imu.format = ImuFormat::kCsv;
  imu.time_tag = ImuTimeTag::kStart;
  EXPECT_THAT(CheckImuInput(imu, ImuFieldNames::kSchema).message(),
              HasSubstr("field 'imu.time_tag': applies to imu formats columns and "
                        "adis16405 only"));
  imu.time_tag = ImuTimeTag::kEnd;
  imu.columns_time_unit_s = 0.0;
  EXPECT_THAT(ValidateImuSettings(imu, ImuFieldNames::kFlags).message(),
              HasSubstr("field 'columns_time_unit_s': must be > 0, got 0"));
}

// A --run_config file holds the column format; written before the column
// keys existed, a file still reads (every new key has its default).
TEST(RunConfigTest, ImuColumnKeysReadFromTheFileWithLines) {
  const std::string dir = TestDir();
  StatusOr<RunConfig> c = ReadRunConfig(WriteText(
      dir, "cols.yaml",
      "imu:\n  file: frd.csv\n  format: columns\n  gps_week: 2370\n  columns_time: 0\n"
      "  columns_gyro: [1, 2, 3]\n  columns_acc: [4, 5, 6]\n  columns_gyro_unit: "
      "rad_per_s\n"
      "  columns_acc_unit: mps2\n  time_tag: start\n  axes: y,x,-z\n"));
  ASSERT_TRUE(c.ok()) << c.status().message();
  EXPECT_EQ(c->imu.format, ImuFormat::kColumns);
  EXPECT_EQ(c->imu.columns_gyro, (std::array<int, 3>{1, 2, 3}));
  EXPECT_EQ(c->imu.columns_acc, (std::array<int, 3>{4, 5, 6}));
  EXPECT_EQ(c->imu.columns_header_lines, 1);  // default
  EXPECT_EQ(c->imu.time_tag, ImuTimeTag::kStart);
  EXPECT_EQ(c->imu.axes, "y,x,-z");
  EXPECT_TRUE(CheckImuInput(c->imu, ImuFieldNames::kSchema).ok());
  const std::string bad =
      WriteText(dir, "bad.yaml",
                "imu:\n  format: columns\n  columns_gyro: [1, 2.5, 3]\n"
                "  axes: y,y,z\n");
  EXPECT_THAT(ReadRunConfig(bad).status().message(),
              HasSubstr(bad + ":3: field 'imu.columns_gyro'"));
  const std::string axes = WriteText(dir, "axes.yaml", "imu:\n  axes: x,y,-z\n");
  EXPECT_THAT(ReadRunConfig(axes).status().message(),
              HasSubstr(axes + ":2: field 'imu.axes': 'x,y,-z' is a mirror image"));
  const std::string old =
      WriteText(dir, "old.yaml",
                "imu:\n  file: a.txt\n  format: kfgins\n  rate_hz: 0\n"
                "  gps_week: 2100\n  tag_file: \"\"\n");
  StatusOr<RunConfig> o = ReadRunConfig(old);
  ASSERT_TRUE(o.ok()) << o.status().message();
  EXPECT_EQ(o->imu.format, ImuFormat::kKfGins);
  EXPECT_EQ(o->imu.columns_gyro_unit, ImuGyroUnit::kDegPerS);
}

TEST(RunConfigTest, BadFlatSettingsNameTheFlag) {
  RunConfig c;
  EXPECT_THAT(ApplyFlatSettings({{"lever_arm_m", "0.1,0.2"}}, &c).message(),
              HasSubstr("field 'lever_arm_m'"));
  EXPECT_THAT(ApplyFlatSettings({{"lever_arm_m", "0.1,0.2,0.3,0.4"}}, &c).message(),
              HasSubstr("field 'lever_arm_m'"));
  EXPECT_THAT(ApplyFlatSettings({{"output_rate_hz", "10Hz"}}, &c).message(),
              HasSubstr("field 'output_rate_hz'"));
  EXPECT_THAT(ApplyFlatSettings({{"solution", "kalman"}}, &c).message(),
              HasSubstr("field 'solution'"));
  EXPECT_THAT(ApplyFlatSettings({{"t_pre_s", "3"}}, &c).message(),
              HasSubstr("unknown setting"));
  EXPECT_TRUE(c == RunConfig{});
}

TEST(RunConfigTest, CheckRunInputsNamesMissingAndUnreadableFiles) {
  const std::string dir = TestDir();
  RunConfig c;
  EXPECT_THAT(CheckRunInputs(c).message(),
              HasSubstr("field 'imu.file': required (--imu)"));
  c.imu.file = WriteText(dir, "imu.csv", "x\n");
  c.gnss.file = WriteText(dir, "gnss.csv", "x\n");
  c.noise.model_file = dir + "/missing.yaml";
  c.output.file = dir + "/traj.csv";
  EXPECT_THAT(CheckRunInputs(c).message(),
              HasSubstr("field 'noise.model_file': cannot open"));
  c.noise.model_file = WriteText(dir, "nm.yaml", "x\n");
  EXPECT_TRUE(CheckRunInputs(c).ok()) << CheckRunInputs(c).message();
  c.gnss.outages_file = dir + "/no_schedule.yaml";
  EXPECT_THAT(CheckRunInputs(c).message(),
              HasSubstr("field 'gnss.outages_file': cannot open"));
  c.gnss.outages_file = WriteText(dir, "schedule.yaml", "x\n");
  EXPECT_TRUE(CheckRunInputs(c).ok()) << CheckRunInputs(c).message();
  c.imu.format = ImuFormat::kKfGins;
  EXPECT_THAT(CheckRunInputs(c).message(), HasSubstr("field 'imu.gps_week'"));
}

TEST(SensorSetupTest, InitialCovariancePutsEachSigmaSquaredOnItsIndex) {
  SensorSetup s;
  s.p0_pos_sigma = {1, 2, 3};
  s.p0_vel_sigma = {4, 5, 6};
  s.p0_roll_pitch_sigma = 7;
  s.p0_heading_sigma = 8;
  s.p0_gyro_bias_sigma = {9, 10, 11};
  s.p0_accel_bias_sigma = {12, 13, 14};
  ASSERT_TRUE(s.Validate().ok()) << s.Validate().message();
  const Eigen::Matrix<double, 15, 15> P = InitialCovariance(s);
  const double expected[15] = {1, 2, 3, 4, 5, 6, 7, 7, 8, 9, 10, 11, 12, 13, 14};
  for (int i = 0; i < 15; ++i) {
    for (int j = 0; j < 15; ++j) {
      EXPECT_EQ(P(i, j), i == j ? expected[i] * expected[i] : 0.0) << i << "," << j;
    }
  }
  EXPECT_EQ(P(kAtt + 2, kAtt + 2), 64.0);  // heading on psi_U
  EXPECT_EQ(P(kBa, kBa), 144.0);
}

TEST(SensorSetupTest, DefaultsCoverMicroIbbTurnOnBias) {
  const SensorSetup s;
  EXPECT_TRUE(s.Validate().ok());
  EXPECT_GE(s.p0_gyro_bias_sigma.minCoeff(), DegToRad(0.5) * (1 - 1e-15));
  EXPECT_GE(s.p0_accel_bias_sigma.minCoeff(), MilliGToMps2(30.0) * (1 - 1e-15));
  EXPECT_TRUE(MakeSensorSetup(RunConfig::Sensor{})
                  .p0_gyro_bias_sigma.isApprox(s.p0_gyro_bias_sigma, 1e-15));
}

TEST(SensorSetupTest, MakeSensorSetupConvertsToSi) {
  RunConfig::Sensor in;
  in.lever_arm_m = {0.1, 0.2, 1.5};
  in.mounting_rpy_deg = {0.0, 0.0, 90.0};
  in.imu_time_offset_s = -0.25;
  in.p0_roll_pitch_sigma_deg = 180.0;
  in.p0_heading_sigma_deg = 90.0;
  in.p0_gyro_bias_sigma_dps = {180.0, 1.0, 1.0};
  in.p0_accel_bias_sigma_mg = {1000.0, 1.0, 1.0};
  const SensorSetup s = MakeSensorSetup(in);
  ASSERT_TRUE(s.Validate().ok()) << s.Validate().message();
  EXPECT_EQ(s.l_ba_b, Eigen::Vector3d(0.1, 0.2, 1.5));
  EXPECT_EQ(s.imu_time_offset_s, -0.25);
  EXPECT_DOUBLE_EQ(s.p0_roll_pitch_sigma, kPi);
  EXPECT_DOUBLE_EQ(s.p0_heading_sigma, kPi / 2);
  EXPECT_DOUBLE_EQ(s.p0_gyro_bias_sigma[0], kPi);
  EXPECT_DOUBLE_EQ(s.p0_accel_bias_sigma[0], kStandardGravity);
  // Yaw 90 deg (clockwise): the sensor's forward axis y points to the body's right x.
  EXPECT_TRUE(
      (s.C_bs * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitX(), 1e-15));
  EXPECT_TRUE(
      (s.C_bs * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitZ(), 1e-15));
}

TEST(SensorSetupTest, ValidateRejectsBadSetups) {
  SensorSetup s;
  s.p0_heading_sigma = 0.0;
  EXPECT_FALSE(s.Validate().ok());
  s = SensorSetup{};
  s.C_bs(0, 0) = 2.0;
  EXPECT_THAT(s.Validate().message(), HasSubstr("C_bs"));
  s = SensorSetup{};
  s.C_bs = -Eigen::Matrix3d::Identity();  // a reflection, det -1
  EXPECT_FALSE(s.Validate().ok());
  s = SensorSetup{};
  s.l_ba_b[1] = std::nan("");
  EXPECT_THAT(s.Validate().message(), HasSubstr("l_ba_b"));
}

}  // namespace
}  // namespace bridgenav
