// ReadGnssAnyFormat picks the reader from the file name.
#include <fstream>

#include <gtest/gtest.h>

#include "core/io/readers.h"
#include "core/time.h"
#include "tests/core/io_test_util.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav::io {
namespace {

using ::bridgenav::testing::TempDir;
using testing::ReadText;
using testing::WriteText;

TEST(IoGnssAnyFormatTest, DispatchesByExtension) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  // Project CSV (any other name).
  const std::string csv = WriteText(dir, "g.csv",
                                    "t_gps_s,lat_deg,lon_deg,h_m\n"
                                    "100,45.0,-73.0,10\n101,45.0,-73.0,10\n");
  auto a = ReadGnssAnyFormat(csv);
  ASSERT_TRUE(a.ok()) << a.status().message();
  EXPECT_EQ(a->samples.size(), 2u);
  // NMEA by .nmea (textbook GGA/RMC with their published checksums).
  const std::string nmea =
      WriteText(dir, "g.nmea",
                "$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A\n"
                "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\n");
  auto b = ReadGnssAnyFormat(nmea);
  ASSERT_TRUE(b.ok()) << b.status().message();
  ASSERT_EQ(b->samples.size(), 1u);
  EXPECT_EQ(b->samples[0].num_satellites, 8);
  // The NMEA text is not a CSV: read as .csv it must fail, naming the file.
  const std::string wrong = WriteText(dir, "g2.csv", ReadText(nmea));
  auto c = ReadGnssAnyFormat(wrong);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find(wrong), std::string::npos) << c.status().message();
}

TEST(IoGnssAnyFormatTest, RtklibPosOfDrive0708) {
  const std::string pos = BRIDGENAV_SHARED_DATA_DIR "/drive_0708/gnss_1934_sf.pos";
  if (!std::ifstream(pos).good()) GTEST_SKIP() << "drive_0708 absent: " << pos;
  auto g = ReadGnssAnyFormat(pos);
  ASSERT_TRUE(g.ok()) << g.status().message();
  EXPECT_EQ(g->samples.size(), 2197u);
}

}  // namespace
}  // namespace bridgenav::io
