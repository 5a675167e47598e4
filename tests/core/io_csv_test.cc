// Tests of the project CSV readers/writers and the IMU sequence policy.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/io/readers.h"
#include "core/rotation.h"
#include "core/units.h"
#include "tests/core/io_test_util.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav::io {
namespace {

using ::bridgenav::testing::TempDir;
using ::testing::HasSubstr;
using testing::WriteText;

std::vector<ImuSample> MakeImu(int n, double t0, double dt) {
  std::vector<ImuSample> v;
  for (int k = 0; k < n; ++k) {
    ImuSample s;
    s.t = t0 + (k + 1) * dt;
    s.dt = dt;
    s.dtheta = Eigen::Vector3d(1e-4 * k, -2e-5, 3.3e-6 * std::sin(k));
    s.dvel = Eigen::Vector3d(0.001 * k, 0.002, 9.80665 * dt + 1e-7 * k);
    v.push_back(s);
  }
  return v;
}

TEST(IoCsvImuTest, IncrementRoundTripIsExact) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  const auto in = MakeImu(50, 1.4e9 + 0.123, 0.005);
  ASSERT_TRUE(WriteImuCsv(dir + "/imu.csv", in).ok());
  const auto out = ReadImuCsv(dir + "/imu.csv");
  ASSERT_TRUE(out.ok()) << out.status().message();
  ASSERT_EQ(out->samples.size(), in.size());
  // Shortest round-trip formatting: values come back bit-identical.
  for (size_t k = 0; k < in.size(); ++k) {
    EXPECT_EQ(out->samples[k].t, in[k].t);
    EXPECT_EQ(out->samples[k].dt, in[k].dt);
    EXPECT_EQ(out->samples[k].dtheta, in[k].dtheta);
    EXPECT_EQ(out->samples[k].dvel, in[k].dvel);
  }
  EXPECT_EQ(out->stats.rows_read, 50);
  EXPECT_EQ(out->stats.kept, 50);
  EXPECT_EQ(out->stats.gaps, 0);
  // Time stamps ~1.4e9 s have a double resolution (ulp) of 2.4e-7 s; a
  // difference of two stamps is off by up to one ulp.
  EXPECT_NEAR(out->stats.nominal_dt, 0.005, 2.5e-7);
  EXPECT_EQ(testing::CountFiles(dir), 1);  // no temporary left behind
}

TEST(IoCsvImuTest, RateFormAndSequencePolicy) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  // Rows: 0.01 0.02 0.02(dup, other values) 0.015(out of order) 0.03 0.04(repeat values)
  //       0.07 (gap of 0.03 > 1.5 x 0.01).
  const std::string path = WriteText(dir, "rate.csv",
                                     "# comment\n"
                                     "t_gps_s,gyro_x_radps,gyro_y_radps,gyro_z_radps,"
                                     "acc_x_mps2,acc_y_mps2,acc_z_mps2\n"
                                     "100.01,0.1,0,0,0,0,9.8\n"
                                     "100.02,0.2,0,0,0,0,9.8\n"
                                     "100.02,0.5,0,0,0,0,9.8\n"
                                     "100.015,0.3,0,0,0,0,9.8\n"
                                     "100.03,0.4,0,0,0,0,9.8\n"
                                     "100.04,0.4,0,0,0,0,9.8\n"
                                     "100.07,1.0,0,0,1,0,9.8\n");
  const auto out = ReadImuCsv(path);
  ASSERT_TRUE(out.ok()) << out.status().message();
  const ImuSequenceStats& st = out->stats;
  EXPECT_EQ(st.rows_read, 7);
  EXPECT_EQ(st.kept, 5);
  EXPECT_EQ(st.duplicates_dropped, 1);
  EXPECT_EQ(st.out_of_order_dropped, 1);
  EXPECT_EQ(st.repeated_values, 1);
  EXPECT_EQ(st.gaps, 1);
  // Differences 0.01 0.01 0.01 0.03: median 0.01 (binary rounding of the
  // decimal times is ~1e-14 s).
  EXPECT_NEAR(st.nominal_dt, 0.01, 1e-12);
  ASSERT_EQ(out->samples.size(), 5u);
  // First sample: dt = nominal, increment = rate * dt.
  EXPECT_NEAR(out->samples[0].dt, 0.01, 1e-12);
  EXPECT_NEAR(out->samples[0].dtheta.x(), 0.1 * 0.01, 1e-14);
  EXPECT_NEAR(out->samples[1].dtheta.x(), 0.2 * 0.01,
              1e-14);  // kept the first of the duplicates
  // The gap sample covers its nominal interval (the propagator bridges the
  // missing 0.02 s holding the previous rate, core/imu_propagator.h); its
  // time stamp stays.
  EXPECT_NEAR(out->samples[4].t, 100.07, 1e-12);
  EXPECT_NEAR(out->samples[4].dt, 0.01, 1e-12);
  EXPECT_NEAR(out->samples[4].dvel.x(), 1.0 * 0.01, 1e-12);
  EXPECT_NEAR(out->samples[4].dvel.z(), 9.8 * 0.01, 1e-12);
}

// Rate rows with their own dt_s: the interval comes from the column, not from
// the difference of absolute time stamps (which at t ~ 1.2e9 s is off by up
// to ~2.4e-7 s, i.e. 5e-5 of a 5 ms interval).
TEST(IoCsvImuTest, RateFormUsesItsOwnDtColumn) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  const std::string path = WriteText(dir, "rate_dt.csv",
                                     "t_gps_s,dt_s,gyro_x_radps,gyro_y_radps,gyro_z_radps,"
                                     "acc_x_mps2,acc_y_mps2,acc_z_mps2\n"
                                     "1206806400.005,0.005,0.1,0,0,0,0,9.8\n"
                                     "1206806400.010,0.005,0.1,0,0,0,0,9.8\n"
                                     "1206806400.015,0.005,0.1,0,0,0,0,9.8\n");
  const auto out = ReadImuCsv(path);
  ASSERT_TRUE(out.ok()) << out.status().message();
  ASSERT_EQ(out->samples.size(), 3u);
  for (const ImuSample& x : out->samples) {
    EXPECT_EQ(x.dt, 0.005);  // exactly the column's value
    EXPECT_EQ(x.dvel.z(), 9.8 * 0.005);
  }
  // Without the column the differences are used, with their round-off.
  const std::string p2 = WriteText(dir, "rate_nodt.csv",
                                   "t_gps_s,gyro_x_radps,gyro_y_radps,gyro_z_radps,"
                                   "acc_x_mps2,acc_y_mps2,acc_z_mps2\n"
                                   "1206806400.005,0.1,0,0,0,0,9.8\n"
                                   "1206806400.010,0.1,0,0,0,0,9.8\n");
  const auto o2 = ReadImuCsv(p2);
  ASSERT_TRUE(o2.ok()) << o2.status().message();
  EXPECT_NEAR(o2->samples[1].dt, 0.005, 3e-7);
}

TEST(IoCsvImuTest, MalformedInputsNameFileLineAndField) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  const std::string header =
      "t_gps_s,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dvel_x_mps,dvel_y_mps,dvel_z_"
      "mps\n";
  struct Case {
    std::string body, expect;
  };
  const Case cases[] = {
      {header + "1,0.01,0,0,0,0,0,0.1\n2,0.01,0,nan,0,0,0,0.1\n",
       ":3: field 'dtheta_y_rad': value is not finite"},
      {header + "1,0.01,0,0,0,0,0,0.1\n2,0.01,0,0,0,0,0\n",
       ":3: expected 8 comma-separated fields"},
      {header + "1,0.01,0,0,0,0,0,abc\n", ":2: field 'dvel_z_mps': not a number: 'abc'"},
      {header + "1,-0.01,0,0,0,0,0,1\n", ":2: field 'dt_s': must be > 0"},
      {"t_gps_s,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dvel_x_mps,dvel_y_mps,dvel_"
       "zz\n",
       ":1: field 'dvel_zz': unknown column"},
      {header + "1,0.01,0,0,0,0,0,0.1\n", "fewer than two IMU samples"},
      {"# only a comment\n", "no header line"},
      // 5 rad per 0.01 s = 500 rad/s: a units error (deg read as rad, say).
      {header + "1,0.01,5,0,0,0,0,0.1\n1.01,0.01,0,0,0,0,0,0.1\n",
       ":2: field 'gyro': implausible angular rate 500 rad/s"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string path = WriteText(dir, "bad" + std::to_string(i++) + ".csv", c.body);
    const auto out = ReadImuCsv(path);
    ASSERT_FALSE(out.ok()) << c.body;
    EXPECT_THAT(out.status().message(), HasSubstr(path)) << c.body;
    EXPECT_THAT(out.status().message(), HasSubstr(c.expect)) << c.body;
  }
  EXPECT_THAT(ReadImuCsv(dir + "/missing.csv").status().message(),
              HasSubstr("cannot open"));
}

TEST(IoCsvGnssTest, RoundTripWithAndWithoutVelocity) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  std::vector<GnssSample> in(3);
  for (int k = 0; k < 3; ++k) {
    in[k].t = 1.4e9 + k;
    in[k].lla =
        Eigen::Vector3d(DegToRad(45.509023 + 1e-5 * k), DegToRad(-73.557511), 35.25);
    in[k].pos_std = Eigen::Vector3d(1.5, 1.6, 3.1);
    in[k].num_satellites = 7 + k;
    in[k].quality = k == 2 ? 4 : 1;
  }
  in[1].has_velocity = true;
  in[1].v_n = Eigen::Vector3d(10.5, -2.25, 0.125);
  in[1].vel_std = Eigen::Vector3d(0.1, 0.1, 0.2);
  in[2].num_satellites = -1;
  ASSERT_TRUE(WriteGnssCsv(dir + "/g.csv", in).ok());
  const auto out = ReadGnssCsv(dir + "/g.csv");
  ASSERT_TRUE(out.ok()) << out.status().message();
  ASSERT_EQ(out->samples.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const GnssSample& a = in[k];
    const GnssSample& b = out->samples[k];
    EXPECT_EQ(b.t, a.t);
    // deg <-> rad conversion: at most a couple of ulps (1e-15 rad ~ 6 nm).
    EXPECT_NEAR(b.lla[0], a.lla[0], 1e-15);
    EXPECT_NEAR(b.lla[1], a.lla[1], 1e-15);
    EXPECT_EQ(b.lla[2], a.lla[2]);
    EXPECT_EQ(b.pos_std, a.pos_std);
    EXPECT_EQ(b.has_velocity, a.has_velocity);
    EXPECT_EQ(b.num_satellites, a.num_satellites);
    EXPECT_EQ(b.quality, a.quality);
  }
  EXPECT_EQ(out->samples[1].v_n, in[1].v_n);
  EXPECT_EQ(out->samples[1].vel_std, in[1].vel_std);
  EXPECT_TRUE(out->samples[0].vel_std.array().isNaN().all());
  // No HDOP anywhere: no hdop column (files stay as they were).
  EXPECT_EQ(testing::ReadText(dir + "/g.csv").find("hdop"), std::string::npos);
  EXPECT_TRUE(std::isnan(out->samples[0].hdop));
  // HDOP (NMEA input) survives the round trip; a sample without one stays NaN.
  in[0].hdop = 0.9;
  in[2].hdop = 2.25;
  ASSERT_TRUE(WriteGnssCsv(dir + "/h.csv", in).ok());
  const auto with_hdop = ReadGnssCsv(dir + "/h.csv");
  ASSERT_TRUE(with_hdop.ok()) << with_hdop.status().message();
  EXPECT_EQ(with_hdop->samples[0].hdop, 0.9);
  EXPECT_TRUE(std::isnan(with_hdop->samples[1].hdop));
  EXPECT_EQ(with_hdop->samples[2].hdop, 2.25);
}

TEST(IoCsvGnssTest, MalformedInputs) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  const std::string header = "t_gps_s,lat_deg,lon_deg,h_m,std_e_m,std_n_m,std_u_m\n";
  struct Case {
    std::string body, expect;
  };
  const Case cases[] = {
      {header + "10,45,-73,30,1,1,2\n10,45,-73,30,1,1,2\n",
       ":3: field 't_gps_s': time 10 s is not after the previous 10 s"},
      {header + "10,45,-73,30,1,0,2\n", ":2: field 'std_n_m': must be > 0"},
      {header + "10,95,-73,30,1,1,2\n", ":2: field 'lat_deg': outside [-90, 90]"},
      {"t_gps_s,lat_deg,h_m\n", ":1: field 'lon_deg': required column missing"},
      {"t_gps_s,lat_deg,lon_deg,h_m,ve_mps,vn_mps,vu_mps\n1,45,-73,30,1,,2\n",
       ":2: field 'vn_mps': empty while the other two"},
      {"t_gps_s,lat_deg,lon_deg,h_m,quality\n1,45,-73,30,3\n",
       ":2: field 'quality': must be"},
      {header + "10,45,-73,1601474,1,1,2\n", ":2: field 'h_m': height 1601474 m outside"},
      {"t_gps_s,lat_deg,lon_deg,h_m,hdop\n1,45,-73,30,0\n", ":2: field 'hdop': must be > 0"},
      {"t_gps_s,lat_deg,lon_deg,h_m,hdop\n1,45,-73,30,x\n", ":2: field 'hdop': not a number"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string path = WriteText(dir, "bad" + std::to_string(i++) + ".csv", c.body);
    const auto out = ReadGnssCsv(path);
    ASSERT_FALSE(out.ok()) << c.body;
    EXPECT_THAT(out.status().message(), HasSubstr(path + c.expect))
        << out.status().message();
  }
}

TEST(IoCsvTrajectoryTest, RoundTripKeepsAttitudeAndFlags) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  Trajectory in(2);
  in[0].state.t = 1000.5;
  in[0].state.lla = Eigen::Vector3d(DegToRad(45.5), DegToRad(-73.55), 20.0);
  in[0].state.v_n = Eigen::Vector3d(1, 2, 3);
  in[0].state.q_nb = AttitudeToQnb(DegToRad(2.0), DegToRad(-3.0), DegToRad(271.0));
  in[0].pos_std = Eigen::Vector3d(0.5, 0.6, 0.7);
  in[0].att_std = Eigen::Vector3d(0.01, 0.02, 0.03);
  in[0].source = SolutionSource::kFilter;
  in[1] = in[0];
  in[1].state.t = 1001.0;
  in[1].has_attitude = false;
  in[1].has_velocity = false;
  in[1].source = SolutionSource::kSmoother;
  ASSERT_TRUE(WriteTrajectoryCsv(dir + "/t.csv", in).ok());
  const auto out = ReadTrajectoryCsv(dir + "/t.csv");
  ASSERT_TRUE(out.ok()) << out.status().message();
  ASSERT_EQ(out->size(), 2u);
  const TrajectoryPoint& a = (*out)[0];
  EXPECT_EQ(a.state.t, 1000.5);
  EXPECT_EQ(a.state.v_n, in[0].state.v_n);
  // Quaternion -> Euler -> quaternion: double round-off only (~1e-15 rad).
  EXPECT_LT(a.state.q_nb.angularDistance(in[0].state.q_nb), 1e-12);
  EXPECT_EQ(a.pos_std, in[0].pos_std);
  EXPECT_NEAR((a.att_std - in[0].att_std).norm(), 0.0, 1e-15);
  EXPECT_TRUE(a.vel_std.array().isNaN().all());
  EXPECT_TRUE(a.has_attitude);
  EXPECT_EQ(a.source, SolutionSource::kFilter);
  EXPECT_FALSE((*out)[1].has_attitude);
  EXPECT_FALSE((*out)[1].has_velocity);
  EXPECT_EQ((*out)[1].source, SolutionSource::kSmoother);
}

TEST(IoCsvWriterTest, WritersRefuseWhatTheReadersWouldRefuse) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  auto imu = MakeImu(3, 100.0, 0.01);
  imu[1].dt = 0.0;
  Status s = WriteImuCsv(dir + "/imu.csv", imu);
  EXPECT_THAT(s.message(),
              HasSubstr(dir + "/imu.csv: sample 1 (t = 100.02 s): dt must be"));
  imu[1].dt = 0.01;
  imu[2].t = imu[1].t;
  EXPECT_THAT(WriteKfGinsImu(dir + "/imu.txt", imu).message(),
              HasSubstr("sample 2 (t = 100.02 s): time is not after"));
  std::vector<GnssSample> g(1);
  g[0].lla[0] = kNaN;
  EXPECT_THAT(WriteGnssCsv(dir + "/g.csv", g).message(),
              HasSubstr("position is not finite"));
  Trajectory t(1);
  t[0].has_attitude = false;
  EXPECT_TRUE(WriteTrajectoryCsv(dir + "/t.csv", t).ok());
  EXPECT_THAT(WriteKfGinsTruth(dir + "/t.nav", t).message(),
              HasSubstr("has no velocity or no attitude"));
  // Only the one good file exists: the refused ones left nothing behind.
  EXPECT_EQ(testing::CountFiles(dir), 1);
}

TEST(IoCsvTrajectoryTest, NonMonotonicTimeIsAnError) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  const std::string path = WriteText(dir, "t.csv",
                                     "t_gps_s,lat_deg,lon_deg,h_m\n"
                                     "5,45,-73,1\n"
                                     "4,45,-73,1\n");
  const auto out = ReadTrajectoryCsv(path);
  ASSERT_FALSE(out.ok());
  EXPECT_THAT(out.status().message(), HasSubstr(path + ":3: field 't_gps_s'"));
}

}  // namespace
}  // namespace bridgenav::io

namespace bridgenav::io {
namespace {

Trajectory Line(int n, double t0, double dt) {
  Trajectory traj(n);
  for (int k = 0; k < n; ++k) {
    traj[k].state.t = t0 + k * dt;
    traj[k].state.lla = Eigen::Vector3d(DegToRad(45.0), DegToRad(-73.0 + 1e-6 * k), 10.0);
    traj[k].source = SolutionSource::kFilter;
  }
  return traj;
}

// Streaming writer: decimation keeps the first point, one point per interval
// and always the last; nothing is at the path before Commit; a bad point
// leaves no file.
TEST(TrajectoryCsvWriterTest, DecimatesStreamsAtomicallyAndRejectsBadPoints) {
  const ::bridgenav::testing::TempDir tmp("bridgenav_io");
  const std::string path = tmp.File("t.csv");
  const Trajectory in = Line(1001, 100.0, 0.005);  // 5 s at 200 Hz
  {
    TrajectoryCsvWriter w;
    ASSERT_TRUE(w.Open(path, 1.0 / 10.0).ok());
    for (const TrajectoryPoint& p : in) ASSERT_TRUE(w.Append(p).ok());
    EXPECT_FALSE(std::filesystem::exists(path));  // atomic: not before Commit
    ASSERT_TRUE(w.Commit().ok());
    EXPECT_EQ(w.written(), 51);  // 100.0, 100.1, ..., 105.0
  }
  auto out = ReadTrajectoryCsv(path);
  ASSERT_TRUE(out.ok()) << out.status().message();
  ASSERT_EQ(out->size(), 51u);
  EXPECT_EQ(out->front().state.t, 100.0);
  EXPECT_NEAR((*out)[1].state.t, 100.1, 1e-9);
  EXPECT_EQ(out->back().state.t, in.back().state.t);
  EXPECT_EQ(out->back().source, SolutionSource::kFilter);

  // Rate 3 Hz over 200 Hz: the last point (not on the 1/3 s grid) is kept.
  {
    TrajectoryCsvWriter w;
    ASSERT_TRUE(w.Open(path, 1.0 / 3.0).ok());
    for (int k = 0; k < 301; ++k) ASSERT_TRUE(w.Append(in[k]).ok());  // to 101.5 s
    ASSERT_TRUE(w.Commit().ok());
  }
  out = ReadTrajectoryCsv(path);
  ASSERT_TRUE(out.ok());
  EXPECT_EQ(out->back().state.t, in[300].state.t);

  // A point that goes back in time: error naming the sample, no file left.
  const std::string bad = tmp.File("bad.csv");
  {
    TrajectoryCsvWriter w;
    ASSERT_TRUE(w.Open(bad).ok());
    ASSERT_TRUE(w.Append(in[5]).ok());
    const Status s = w.Append(in[4]);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("sample 1"), std::string::npos) << s.message();
    TrajectoryPoint nan = in[6];
    nan.state.lla.x() = kNaN;
    EXPECT_NE(w.Append(nan).message().find("position is not finite"), std::string::npos);
  }  // destroyed without Commit
  EXPECT_FALSE(std::filesystem::exists(bad));
}

TEST(TrajectoryCsvWriterTest, UnknownSourceNameIsAnErrorWithLine) {
  const ::bridgenav::testing::TempDir tmp("bridgenav_io");
  const std::string path = WriteText(tmp.path(), "s.csv",
                                     "t_gps_s,lat_deg,lon_deg,h_m,source\n"
                                     "1,45,-73,0,filter\n"
                                     "2,45,-73,0,kalman\n");
  const auto out = ReadTrajectoryCsv(path);
  ASSERT_FALSE(out.ok());
  EXPECT_NE(out.status().message().find("s.csv:3: field 'source': unknown source 'kalman'"),
            std::string::npos)
      << out.status().message();
}

}  // namespace
}  // namespace bridgenav::io
