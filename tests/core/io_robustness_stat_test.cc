// Robustness of every text reader (long: one file write per case, so it is
// in the statistical/long suite): each prefix of a good file (a truncated
// download or a logger killed mid-write) and deterministic random byte
// corruptions must give either a result or a status naming the file, never
// a crash or a hang.
#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <string>

#include "core/io/readers.h"
#include "tests/core/io_test_util.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav::io {
namespace {

using Reader = std::function<Status(const std::string&)>;

template <typename T>
Status StatusOf(const StatusOr<T>& r) {
  return r.ok() ? Status::Ok() : r.status();
}

void CheckAllPrefixesAndCorruptions(const std::string& good, const Reader& read) {
  const ::bridgenav::testing::TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  const std::string path = dir + "/f";
  // The good file itself reads.
  testing::WriteText(dir, "f", good);
  const Status ok = read(path);
  ASSERT_TRUE(ok.ok()) << ok.message();
  int errors = 0;
  for (size_t n = 0; n < good.size(); ++n) {
    testing::WriteText(dir, "f", good.substr(0, n));
    const Status s = read(path);
    if (!s.ok()) {
      ++errors;
      EXPECT_NE(s.message().find(path), std::string::npos) << s.message();
    }
  }
  EXPECT_GT(errors, 0);  // at least the empty file is refused
  std::mt19937_64 gen{12345};
  std::uniform_int_distribution<size_t> pos(0, good.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int trial = 0; trial < 300; ++trial) {
    std::string bad = good;
    for (int k = 0; k < 3; ++k) bad[pos(gen)] = static_cast<char>(byte(gen));
    testing::WriteText(dir, "f", bad);
    const Status s = read(path);
    if (!s.ok()) {
      EXPECT_NE(s.message().find(path), std::string::npos) << s.message();
    }
  }
}

TEST(IoRobustnessTest, ProjectCsv) {
  CheckAllPrefixesAndCorruptions(
      "t_gps_s,dt_s,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad,dvel_x_mps,dvel_y_mps,dvel_z_"
      "mps\n"
      "1.01,0.01,1e-4,2e-4,3e-4,0.001,0.002,0.098\n"
      "1.02,0.01,1e-4,2e-4,3e-4,0.001,0.002,0.098\n"
      "1.03,0.01,1e-4,2e-4,3e-4,0.001,0.002,0.098\n",
      [](const std::string& p) { return StatusOf(ReadImuCsv(p)); });
  CheckAllPrefixesAndCorruptions(
      "t_gps_s,lat_deg,lon_deg,h_m,std_e_m,std_n_m,std_u_m,ve_mps,vn_mps,vu_mps,num_"
      "sats\n"
      "10,45.5,-73.5,30,1,1,2,1,2,0,7\n"
      "11,45.5,-73.5,30,1,1,2,,,,8\n",
      [](const std::string& p) { return StatusOf(ReadGnssCsv(p)); });
  CheckAllPrefixesAndCorruptions(
      "t_gps_s,lat_deg,lon_deg,h_m,roll_deg,pitch_deg,heading_deg,source\n"
      "10,45.5,-73.5,30,1,2,3,filter\n"
      "11,45.5,-73.5,30,,,,filter\n",
      [](const std::string& p) { return StatusOf(ReadTrajectoryCsv(p)); });
}

TEST(IoRobustnessTest, ForeignFormats) {
  CheckAllPrefixesAndCorruptions(
      "%  GPST  latitude(deg) longitude(deg)  height(m)   Q  ns   sdn(m)   sde(m)   "
      "sdu(m)  "
      "sdne(m)  sdeu(m)  sdun(m) age(s)  ratio\n"
      "2025/07/08 19:34:18.499 40.0966268 -105.1474483 1601.474 1 21 0.0099 0.0099 0.01 "
      "0 0 0 "
      "0 0\n",
      [](const std::string& p) { return StatusOf(ReadRtklibPos(p)); });
  CheckAllPrefixesAndCorruptions(
      "$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A\n"
      "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\n",
      [](const std::string& p) { return StatusOf(ReadNmea(p)); });
  CheckAllPrefixesAndCorruptions(
      "#INSPVAXA,COM1,0,73.5,FINESTEERING,1695,309428.000,00000040,4e77,43562;INS_"
      "SOLUTION_GOOD,"
      "INS_PSRSP,51.11637873403,-114.03825114994,1063.6093,-16.9000,-0.0845,-0.0464,-0."
      "0127,"
      "0.138023492,0.069459386,90.000923268,0.9428,0.6688,1.4746,0.0430,0.0518,0.0521,"
      "0.944295466,0.944567084,1.000131845,3,0*e877c178\n",
      [](const std::string& p) { return StatusOf(ReadNovatelInspva(p)); });
  CheckAllPrefixesAndCorruptions(
      "356400.005 1e-5 2e-5 3e-5 0.001 0.002 -0.049\n"
      "356400.010 1e-5 2e-5 3e-5 0.001 0.002 -0.049\n",
      [](const std::string& p) { return StatusOf(ReadKfGinsImu(p, 2374)); });
  CheckAllPrefixesAndCorruptions(
      "2374 356400.0 30.0 114.0 20.0 1.0 2.0 -0.5 10 5 90\n",
      [](const std::string& p) { return StatusOf(ReadKfGinsTruth(p)); });
}

}  // namespace
}  // namespace bridgenav::io
