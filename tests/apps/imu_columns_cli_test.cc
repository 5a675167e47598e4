// Issue 10, defect 5, end to end: every subcommand that reads an IMU record
// (convert, run, identify, freeins, compare) takes the same `--format
// columns` flags. Each test feeds an FRD column file written in a foreign
// convention (GPS seconds of week, stamped at the start of each interval,
// rad/s and m/s^2, forward-right-down axes) from a simulated record, and
// checks what comes out against the same data in the project's own CSV.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/io/readers.h"
#include "core/noise_model.h"
#include "core/units.h"
#include "tests/apps/cli_runner.h"
#include "tests/test_util/files.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav {
namespace {

using ::bridgenav::testing::CliResult;
using ::bridgenav::testing::ReadText;
using ::bridgenav::testing::RunCli;
using ::testing::HasSubstr;
using ::testing::Not;

namespace fs = std::filesystem;

constexpr int kWeek =
    1995;  // the simulator's start: week 1995, 230400 s (docs/simulator.md)
constexpr double kSecondsPerWeek = 604800.0;
constexpr double kT0 = 1206806400.0;
constexpr double kDriveS = 70.0;  // the freeway's first 70 s: 30 s at rest, the on-ramp

// The flags of the FRD file WriteFrdColumns writes.
const char kFrdFlags[] =
    " --format columns --columns_time 0 --columns_gyro 1,2,3 --columns_acc 4,5,6"
    " --columns_gyro_unit rad_per_s --columns_acc_unit mps2 --gps_week 1995"
    " --imu_time_tag start --imu_axes y,x,-z";

// Lines of `text` up to the header plus the data rows with t_gps_s <= t_max
// (the first column), so the drive is cut to its first kDriveS seconds.
std::string CutAt(const std::string& text, double t_max) {
  std::istringstream in(text);
  std::string out, line;
  while (std::getline(in, line)) {
    const bool data =
        !line.empty() && (std::isdigit(static_cast<unsigned char>(line[0])));
    if (data && std::stod(line.substr(0, line.find(','))) > t_max) continue;
    out += line + "\n";
  }
  return out;
}

// The project IMU CSV `imu` (increments, RFU, stamps at the interval end,
// absolute GPS time) rewritten as the foreign column file: seconds of week
// at the start of the interval, w = dtheta / dt [rad/s], f = dvel / dt
// [m/s^2], FRD = (forward, right, down) = (y, x, -z) of RFU.
Status WriteFrdColumns(const std::string& imu, const std::string& path) {
  BRIDGENAV_ASSIGN_OR_RETURN(const ImuData data, io::ReadImuCsv(imu));
  std::ofstream out(path);
  out << "sow_start,gx_frd_radps,gy_frd_radps,gz_frd_radps,ax_frd_mps2,ay_frd_mps2,"
         "az_frd_mps2\n";
  char row[400];
  for (const ImuSample& s : data.samples) {
    const Eigen::Vector3d w = s.dtheta / s.dt, f = s.dvel / s.dt;
    std::snprintf(row, sizeof(row), "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                  s.t - s.dt - kWeek * kSecondsPerWeek, w.y(), w.x(), -w.z(), f.y(),
                  f.x(), -f.z());
    out << row;
  }
  return out.good() ? Status::Ok() : Status::Error(path + ": write failed");
}

// One simulated freeway drive (cut to kDriveS) and a static record, shared by
// the tests: each in the project CSV and as the FRD column file.
class ImuColumnsCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("bridgenav_ImuColumnsCliTest");
    const CliResult fw = RunCli("simulate --scenario freeway --seed 6 --out " + P("fw") +
                                " --minloglevel=1");
    ASSERT_EQ(fw.exit_code, 0) << fw.output;
    const CliResult st =
        RunCli("simulate --scenario static --duration_s 120 --seed 7 --out " + P("st") +
               " --minloglevel=1");
    ASSERT_EQ(st.exit_code, 0) << st.output;
    const double t_max = kT0 + kDriveS;
    for (const char* f : {"imu.csv", "gnss.csv", "reference.csv"}) {
      std::ofstream(P(f)) << CutAt(ReadText(P(std::string("fw/") + f)), t_max);
    }
    ASSERT_TRUE(WriteFrdColumns(P("imu.csv"), P("frd.csv")).ok());
    ASSERT_TRUE(WriteFrdColumns(P("st/imu.csv"), P("frd_static.csv")).ok());
    // One 12 s outage during the on-ramp (relative to the first GNSS epoch).
    std::ofstream(P("outages.yaml"))
        << "relative_to_first_epoch: true\noutages:\n  - {start_s: 48, end_s: 60}\n";
    // The FRD file converted once, for the comparisons "same data, project CSV".
    const CliResult c =
        RunCli("convert --imu " + P("frd.csv") + kFrdFlags + " --out " + P("conv"));
    ASSERT_EQ(c.exit_code, 0) << c.output;
    const CliResult cs = RunCli("convert --imu " + P("frd_static.csv") + kFrdFlags +
                                " --out " + P("conv_static"));
    ASSERT_EQ(cs.exit_code, 0) << cs.output;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string P(const std::string& name) { return dir_->File(name); }
  static testing::TempDir* dir_;
};
testing::TempDir* ImuColumnsCliTest::dir_ = nullptr;

// convert: the column file gives the project CSV's samples. Time stamps and
// intervals agree to the resolution of absolute GPS time (2^-22 s = 0.24 us
// at 1.2e9 s; a difference of two stamps carries up to two of them, so the
// increments, w * dt, to 2 x 0.24 us / 5 ms = 1e-4 relative).
TEST_F(ImuColumnsCliTest, ConvertGivesTheProjectCsvSamples) {
  const auto original = io::ReadImuCsv(P("imu.csv"));
  const auto converted = io::ReadImuCsv(P("conv/imu.csv"));
  ASSERT_TRUE(original.ok() && converted.ok());
  ASSERT_EQ(original->samples.size(), converted->samples.size());
  ASSERT_EQ(original->samples.size(), static_cast<size_t>(kDriveS * 200.0 + 0.5));
  const double resolution = std::ldexp(1.0, -22);  // ulp of t ~ 1.2e9 s
  double max_dt = 0.0, max_rel = 0.0;
  for (size_t k = 0; k < original->samples.size(); ++k) {
    const ImuSample& a = original->samples[k];
    const ImuSample& b = converted->samples[k];
    ASSERT_NEAR(b.t, a.t, 2.0 * resolution) << k;
    max_dt = std::max(max_dt, std::abs(b.dt - a.dt));
    for (int i = 0; i < 3; ++i) {
      const double tol_theta = 1e-4 * std::abs(a.dtheta[i]) + 1e-15;
      const double tol_vel = 1e-4 * std::abs(a.dvel[i]) + 1e-15;
      ASSERT_NEAR(b.dtheta[i], a.dtheta[i], tol_theta) << k << " " << i;
      ASSERT_NEAR(b.dvel[i], a.dvel[i], tol_vel) << k << " " << i;
      max_rel = std::max(max_rel, std::abs(b.dvel[i] - a.dvel[i]) / std::abs(a.dvel[i]));
    }
  }
  EXPECT_LE(max_dt, 3.0 * resolution);
  // The vertical specific force at rest (the first 10 s) is +g in RFU: the
  // FRD file held -g in its z column. Gravity at 45.5 deg latitude is 9.806
  // m/s^2; the simulated accelerometer's turn-on bias is at most 30 mg
  // (0.29 m/s^2, docs/simulator.md) and its noise averages out over 2000
  // samples.
  double f_up = 0.0;
  for (size_t k = 0; k < 2000; ++k) {
    f_up += converted->samples[k].dvel.z() / converted->samples[k].dt / 2000.0;
  }
  EXPECT_NEAR(f_up, 9.806, 0.35);  // 0.29 bias + 0.06 for the 1GMP and the tilt
}

// t, lat, lon, h of every epoch of a trajectory CSV.
std::vector<double> Positions(const std::string& path) {
  const auto t = io::ReadTrajectoryCsv(path);
  std::vector<double> out;
  if (!t.ok()) return out;
  for (const TrajectoryPoint& p : *t) {
    out.insert(out.end(), {p.state.t, p.state.lla.x(), p.state.lla.y(), p.state.lla.z()});
  }
  return out;
}

// run: on the column file, on its converted copy, through --run_config and
// through a flat --config the trajectory is byte-identical; against the
// original project CSV it agrees to the effect of the time-stamp
// resolution on the increments.
TEST_F(ImuColumnsCliTest, RunGivesTheSameTrajectoryEveryWay) {
  const std::string common =
      " --gnss " + P("gnss.csv") + " --noise_model " + P("fw/noise_model_true.yaml") +
      " --reference " + P("reference.csv") + " --outages " + P("outages.yaml") +
      " --solution ekf-rw --init static --lever_arm_m 0,0.5,1.2 --output_rate_hz 10"
      " --minloglevel=2";
  const std::string out_dir = dir_->File("run_");
  const CliResult cols = RunCli("run --imu " + P("frd.csv") + kFrdFlags + common +
                                " --out " + out_dir + "cols.csv");
  ASSERT_EQ(cols.exit_code, 0) << cols.output;
  const CliResult conv = RunCli("run --imu " + P("conv/imu.csv") + common + " --out " +
                                out_dir + "conv.csv");
  ASSERT_EQ(conv.exit_code, 0) << conv.output;
  const std::string rc = P("run_cols.yaml");
  std::ofstream(rc)
      << "imu:\n  file: " << P("frd.csv")
      << "\n  format: columns\n  columns_time: 0\n  columns_gyro: [1, 2, 3]\n"
         "  columns_acc: [4, 5, 6]\n  columns_gyro_unit: rad_per_s\n"
         "  columns_acc_unit: mps2\n  gps_week: 1995\n  time_tag: start\n"
         "  axes: y,x,-z\n";
  const CliResult nested =
      RunCli("run --run_config " + rc + common + " --out " + out_dir + "nested.csv");
  ASSERT_EQ(nested.exit_code, 0) << nested.output;
  const std::string flat = P("flat.yaml");
  std::ofstream(flat) << "imu: " << P("frd.csv")
                      << "\nformat: columns\ncolumns_time: 0\ncolumns_gyro: [1, 2, 3]\n"
                         "columns_acc: [4, 5, 6]\ncolumns_gyro_unit: rad_per_s\n"
                         "columns_acc_unit: mps2\ngps_week: 1995\nimu_time_tag: start\n"
                         "imu_axes: y,x,-z\n";
  const CliResult flat_run =
      RunCli("run --config " + flat + common + " --out " + out_dir + "flat.csv");
  ASSERT_EQ(flat_run.exit_code, 0) << flat_run.output;
  const std::string traj = ReadText(out_dir + "cols.csv");
  ASSERT_GT(traj.size(), 10000u);
  EXPECT_EQ(ReadText(out_dir + "conv.csv"), traj);
  EXPECT_EQ(ReadText(out_dir + "nested.csv"), traj);
  EXPECT_EQ(ReadText(out_dir + "flat.csv"), traj);
  // The per-outage table is the same too (run prints it with --reference).
  ASSERT_NE(cols.output.find('|'), std::string::npos) << cols.output;
  EXPECT_EQ(cols.output.substr(cols.output.find('|')),
            conv.output.substr(conv.output.find('|')));

  const CliResult orig =
      RunCli("run --imu " + P("imu.csv") + common + " --out " + out_dir + "orig.csv");
  ASSERT_EQ(orig.exit_code, 0) << orig.output;
  const std::vector<double> a = Positions(out_dir + "orig.csv");
  const std::vector<double> b = Positions(out_dir + "cols.csv");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 4u * 300u);  // 351 epochs: 35 s at 10 Hz
  // Horizontal position [deg -> m at 6.4e6 m] and height: the increments
  // differ by up to 1e-4 relative (time-stamp resolution, above), a
  // round-off that moves the solution by millimetres (measured: 3.0 mm at
  // most over the 35 s navigated, with the 12 s outage bridged by the
  // smoother, whose error against the reference is 12.7 m; a wrong axis, sign
  // or time tag moves it by metres).
  double max_m = 0.0;
  for (size_t i = 0; i < a.size(); i += 4) {
    ASSERT_EQ(a[i], b[i]) << i;  // the same output epochs
    const double dn = (b[i + 1] - a[i + 1]) * kDegToRad * 6.4e6;
    const double de =
        (b[i + 2] - a[i + 2]) * kDegToRad * 6.4e6 * std::cos(a[i + 1] * kDegToRad);
    const double du = b[i + 3] - a[i + 3];
    max_m = std::max(max_m, std::sqrt(dn * dn + de * de + du * du));
  }
  EXPECT_LT(max_m, 0.01) << "max position difference " << max_m << " m";
}

// identify: the same noise model from the column file as from its converted
// copy (byte-identical) and as from the project CSV, whose rates
// w = dtheta / dt differ by an ulp or two. The white noise follows them
// (measured: 4e-10 relative at most; the three gyro axes differ by 0.3-0.8 %,
// so a wrong axis mapping shows); the 1GMP's ML optimum moves more where its
// likelihood is flat (Gyr z, beta dt = 0.13: measured 7e-5 relative).
TEST_F(ImuColumnsCliTest, IdentifyGivesTheSameNoiseModel) {
  const std::string args = " --methods allan,ml --minloglevel=2 --out ";
  const CliResult cols = RunCli("identify --imu " + P("frd_static.csv") + kFrdFlags +
                                args + P("nm_cols.yaml"));
  ASSERT_EQ(cols.exit_code, 0) << cols.output;
  EXPECT_THAT(cols.output, HasSubstr("24000 samples at 200 Hz"));
  const CliResult conv =
      RunCli("identify --imu " + P("conv_static/imu.csv") + args + P("nm_conv.yaml"));
  ASSERT_EQ(conv.exit_code, 0) << conv.output;
  EXPECT_EQ(ReadText(P("nm_cols.yaml")), ReadText(P("nm_conv.yaml")));
  const CliResult orig =
      RunCli("identify --imu " + P("st/imu.csv") + args + P("nm_orig.yaml"));
  ASSERT_EQ(orig.exit_code, 0) << orig.output;
  const auto a = ReadNoiseModel(P("nm_orig.yaml"));
  const auto b = ReadNoiseModel(P("nm_cols.yaml"));
  ASSERT_TRUE(a.ok() && b.ok());
  for (int i = 0; i < 3; ++i) {
    for (const auto& [x, y] :
         {std::pair{a->gyro[i], b->gyro[i]}, std::pair{a->accel[i], b->accel[i]}}) {
      EXPECT_NEAR(y.white_noise_density, x.white_noise_density,
                  1e-8 * x.white_noise_density)
          << i;
      EXPECT_NEAR(y.gm_sigma, x.gm_sigma, 1e-3 * x.gm_sigma) << i;
      EXPECT_NEAR(y.gm_beta_per_s, x.gm_beta_per_s, 1e-3 * x.gm_beta_per_s) << i;
    }
  }
}

// freeins: the same drift table from the column file and its converted copy,
// and the project CSV's to the time-stamp round-off.
TEST_F(ImuColumnsCliTest, FreeinsGivesTheSameDrift) {
  const std::string args = " --reference " + P("reference.csv") + " --gnss " +
                           P("gnss.csv") + " --minloglevel=2";
  const CliResult cols = RunCli("freeins --imu " + P("frd.csv") + kFrdFlags + args);
  ASSERT_EQ(cols.exit_code, 0) << cols.output;
  const CliResult conv = RunCli("freeins --imu " + P("conv/imu.csv") + args);
  ASSERT_EQ(conv.exit_code, 0) << conv.output;
  EXPECT_EQ(cols.output, conv.output);
  // The drift at the end against the project CSV's: the increments differ by
  // up to 1e-4 relative (time-stamp resolution), random in sign; measured
  // 2777.17729 m against 2777.17783 m (2e-7 relative).
  const CliResult orig = RunCli("freeins --imu " + P("imu.csv") + args);
  ASSERT_EQ(orig.exit_code, 0) << orig.output;
  auto end_drift = [](const std::string& out) {
    const size_t at = out.find("\nend ");
    if (at == std::string::npos) return -1.0;
    std::istringstream row(out.substr(at + 5, out.find('\n', at + 1) - at - 5));
    double t = 0.0, drift = -1.0;
    row >> t >> drift;
    return drift;
  };
  const double d_cols = end_drift(cols.output), d_orig = end_drift(orig.output);
  ASSERT_GT(d_orig, 0.0) << orig.output;
  EXPECT_NEAR(d_cols, d_orig, 1e-6 * d_orig) << cols.output << orig.output;
}

// compare on user data: the drive and the static record as column files give
// the tables of their converted copies.
TEST_F(ImuColumnsCliTest, CompareOnUserDataGivesTheSameTables) {
  const std::string cfg = P("compare_run.yaml");
  std::ofstream(cfg) << "init:\n  mode: static\n";
  const std::string args = " --gnss " + P("gnss.csv") + " --reference " +
                           P("reference.csv") + " --outages " + P("outages.yaml") +
                           " --true_noise_model " + P("fw/noise_model_true.yaml") +
                           " --lever_arm_m 0,0.5,1.2 --run_config " + cfg +
                           " --solutions ekf-rw-true,fs-ml --minloglevel=2 --out ";
  const CliResult cols = RunCli("compare --imu " + P("frd.csv") + " --static_imu " +
                                P("frd_static.csv") + kFrdFlags + args + P("cmp_cols"));
  ASSERT_EQ(cols.exit_code, 0) << cols.output;
  const CliResult conv = RunCli("compare --imu " + P("conv/imu.csv") + " --static_imu " +
                                P("conv_static/imu.csv") + args + P("cmp_conv"));
  ASSERT_EQ(conv.exit_code, 0) << conv.output;
  for (const char* f : {"summary.csv", "runs.csv", "noise_models.csv"}) {
    const std::string a = ReadText(P(std::string("cmp_cols/") + f));
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, ReadText(P(std::string("cmp_conv/") + f))) << f;
  }
  EXPECT_THAT(ReadText(P("cmp_cols/runs.csv")), HasSubstr("EKF-RW(true),ok"));
  EXPECT_THAT(ReadText(P("cmp_cols/runs.csv")), HasSubstr("FS(ML),ok"));
}

// Bad option combinations: the same error in every subcommand, before any
// output is written.
TEST_F(ImuColumnsCliTest, BadCombinationsAreRefusedAlike) {
  struct Case {
    std::string flags;
    std::string error;
  };
  const std::string frd = " --imu " + P("frd.csv");
  const std::vector<Case> cases = {
      {frd + " --format columns --columns_gyro 1,2,3 --columns_acc 4,5,6",
       "field 'rate': required (> 0) by imu format 'columns' when the file has no time "
       "column (columns_time -1)"},
      {frd + " --format columns --rate 200 --gps_week 1995",
       "field 'gps_week': seconds of week need a time column (columns_time)"},
      {" --imu " + P("imu.csv") + " --gps_week 1995",
       "field 'gps_week': applies to imu formats kfgins and columns only (format 'csv' "
       "has "
       "absolute GPS time)"},
      {" --imu " + P("imu.csv") + " --imu_axes y,x,-z",
       "field 'imu_axes': applies to imu formats columns and adis16405 only (format "
       "'csv' "
       "has its own fixed axes)"},
      {" --imu " + P("imu.csv") + " --imu_time_tag start",
       "field 'imu_time_tag': applies to imu formats columns and adis16405 only"},
      {" --imu " + P("imu.csv") + " --format kfgins",
       "field 'gps_week': required (>= 0) by imu format 'kfgins'"},
      {std::string(frd) + kFrdFlags + " --imu_axes x,y,-z",
       "field 'imu_axes': 'x,y,-z' is a mirror image"},
      {std::string(frd) + kFrdFlags + " --imu_time_tag middle",
       "field 'imu_time_tag': unknown value 'middle' (expected end | start)"},
      {std::string(frd) + kFrdFlags + " --columns_gyro 1,2",
       "field 'columns_gyro': expected three comma-separated column indices"},
      {std::string(frd) + kFrdFlags + " --columns_acc_unit G",
       "field 'columns_acc_unit': unknown value 'G' (expected g | mps2)"},
      {std::string(frd) + kFrdFlags + " --rate 100",
       P("frd.csv") + ": field 'rate': 100 Hz disagrees with the record's 200 Hz"},
      {std::string(frd) + kFrdFlags + " --columns_gyro 1,2,9",
       P("frd.csv") + ":2: row has 7 fields; the column options need 10"},
  };
  const std::vector<std::string> commands = {
      "convert --out " + P("bad_conv"),
      "identify --methods allan --out " + P("bad_nm.yaml"),
      "freeins --reference " + P("reference.csv") + " --out " + P("bad_free.csv"),
      "compare --gnss " + P("gnss.csv") + " --reference " + P("reference.csv") +
          " --solutions ekf-rw-true --out " + P("bad_cmp"),
  };
  for (const Case& c : cases) {
    for (const std::string& cmd : commands) {
      const CliResult r = RunCli(cmd + c.flags);
      EXPECT_EQ(r.exit_code, 1) << cmd << c.flags << "\n" << r.output;
      EXPECT_THAT(r.output, HasSubstr(c.error)) << cmd << c.flags;
    }
  }
  for (const char* f : {"bad_conv", "bad_nm.yaml", "bad_free.csv", "bad_cmp"}) {
    EXPECT_FALSE(fs::exists(P(f))) << f;
  }
  // run: the same rules, the field named by its schema key (the flags
  // overlay the run configuration), and the line of a --run_config file.
  const std::string run = "run --gnss " + P("gnss.csv") + " --noise_model " +
                          P("fw/noise_model_true.yaml") + " --out " + P("bad_run.csv");
  CliResult r = RunCli(run + frd + " --format columns --columns_gyro 1,2,3");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("field 'imu.rate_hz': required (> 0) by imu format "
                                  "'columns' when the file has no time column "
                                  "(imu.columns_time -1)"));
  r = RunCli(run + " --imu " + P("imu.csv") + " --imu_axes y,x,-z");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output,
              HasSubstr("field 'imu.axes': applies to imu formats columns and "
                        "adis16405 only (format 'csv' has its own fixed axes)"));
  r = RunCli(run + frd + " --format columns --imu_format csv");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output,
              HasSubstr("field 'imu_format': 'csv' disagrees with --format 'columns'"));
  const std::string bad_cfg = P("bad_axes.yaml");
  std::ofstream(bad_cfg) << "imu:\n  format: columns\n  axes: x,y,-z\n";
  r = RunCli(run + frd + " --run_config " + bad_cfg);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output,
              HasSubstr(bad_cfg + ":3: field 'imu.axes': 'x,y,-z' is a mirror"));
  r = RunCli(run + std::string(frd) + kFrdFlags + " --rate 100");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output,
              HasSubstr(P("frd.csv") + ": field 'imu.rate_hz': 100 Hz disagrees "
                                       "with the record's 200 Hz"));
  // The project CSV streams in run: --rate is checked on its first 201 rows.
  r = RunCli(run + " --imu " + P("imu.csv") + " --rate 100");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output,
              HasSubstr(P("imu.csv") + ": field 'imu.rate_hz': 100 Hz disagrees "
                                       "with the record's 200 Hz"));
  EXPECT_FALSE(fs::exists(P("bad_run.csv")));
  // Simulated compare has no user IMU to describe.
  r = RunCli("compare --scenario freeway --format columns");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output,
              HasSubstr("field 'format': describes the user's IMU records: needs "
                        "--imu"));
}

}  // namespace
}  // namespace bridgenav
