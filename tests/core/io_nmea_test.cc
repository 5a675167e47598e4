// NMEA reader: checksums, epoch assembly, dates, UTC -> GPS, satellite counts.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/io/readers.h"
#include "core/time.h"
#include "core/units.h"
#include "tests/core/io_test_util.h"
#include "tests/test_util/nmea_text.h"
#include "tests/test_util/temp_dir.h"

namespace bridgenav::io {
namespace {

using ::bridgenav::testing::Nmea;
using ::bridgenav::testing::TempDir;
using ::testing::HasSubstr;
using testing::WriteText;

TEST(IoNmeaTest, ClassicSentencesWithPublishedChecksums) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  // The textbook GGA/RMC pair (checksums 47 and 6A as published with the
  // NMEA 0183 examples). 1994-03-23 12:35:19 UTC; GPS - UTC = 9 s then
  // (10 s only from 1994-07-01, IERS Bulletin C).
  const std::string path =
      WriteText(dir, "a.nmea",
                "$GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W*6A\n"
                "$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\n");
  NmeaReadStats stats;
  const auto epochs = ReadNmeaEpochs(path, -1.0, &stats);
  ASSERT_TRUE(epochs.ok()) << epochs.status().message();
  EXPECT_EQ(stats.bad_checksum, 0);
  EXPECT_EQ(stats.sentences_used, 2);
  ASSERT_EQ(epochs->size(), 1u);
  const NmeaEpoch& e = (*epochs)[0];
  EXPECT_TRUE(e.has_fix);
  EXPECT_DOUBLE_EQ(e.sample.t, GpsSecondsFromCalendar({1994, 3, 23, 12, 35, 28.0}));
  EXPECT_NEAR(RadToDeg(e.sample.lla[0]), 48.0 + 7.038 / 60.0, 1e-12);
  EXPECT_NEAR(RadToDeg(e.sample.lla[1]), 11.0 + 31.0 / 60.0, 1e-12);
  EXPECT_NEAR(e.sample.lla[2], 545.4 + 46.9, 1e-9);  // MSL altitude + geoid separation
  EXPECT_EQ(e.sample.quality, 1);
  EXPECT_EQ(e.sample.num_satellites, 8);
  EXPECT_DOUBLE_EQ(e.sample.hdop, 0.9);
  ASSERT_TRUE(e.has_horizontal_velocity);
  EXPECT_NEAR(e.speed_mps, 22.4 * 1852.0 / 3600.0, 1e-12);
  EXPECT_NEAR(e.course_rad, DegToRad(84.4), 1e-12);
  EXPECT_FALSE(e.sample.has_velocity);
}

TEST(IoNmeaTest, BadChecksumsAreCountedAndSkipped) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  std::string text;
  text += Nmea("GNRMC,235959.00,A,4530.5414,N,07333.4507,W,0.0,,311224,,,A");
  text +=
      Nmea("GNGGA,235959.00,4530.5414,N,07333.4507,W,4,12,0.7,30.0,M,-32.0,M,1.0,0000");
  // Corrupted copy of the next GGA (a digit changed after the checksum was computed).
  std::string bad =
      Nmea("GNGGA,000000.00,4530.5415,N,07333.4507,W,4,12,0.7,30.0,M,-32.0,M,1.0,0000");
  bad[20] = '9';
  text += bad;
  text +=
      "$GNGGA,000000.00,4530.5415,N,07333.4507,W,4,12,0.7,30.0,M,-32.0,M,1.0,0000\n";  // no *HH
  text += "\xb5\x62\x01\x07 binary junk\n";
  text +=
      Nmea("GNGGA,000000.00,4530.5415,N,07333.4507,W,5,11,0.8,30.0,M,-32.0,M,1.0,0000");
  text += Nmea("GNZDA,000000.00,01,01,2025,00,00");
  const std::string path = WriteText(dir, "b.nmea", text);
  NmeaReadStats stats;
  const auto epochs = ReadNmeaEpochs(path, -1.0, &stats);
  ASSERT_TRUE(epochs.ok()) << epochs.status().message();
  EXPECT_EQ(stats.bad_checksum, 2);
  EXPECT_EQ(stats.non_nmea_lines, 1);
  EXPECT_EQ(stats.other_sentences, 1);  // ZDA
  ASSERT_EQ(epochs->size(), 2u);
  // Midnight rollover: the second epoch is on 2025-01-01 (no RMC for it).
  // 2024-12-31 23:59:59 UTC = 2025-01-01 00:00:17 GPST (18 leap seconds).
  EXPECT_DOUBLE_EQ((*epochs)[0].sample.t,
                   GpsSecondsFromCalendar({2025, 1, 1, 0, 0, 17.0}));
  EXPECT_DOUBLE_EQ((*epochs)[1].sample.t,
                   GpsSecondsFromCalendar({2025, 1, 1, 0, 0, 18.0}));
  EXPECT_EQ((*epochs)[0].sample.quality, 4);
  EXPECT_EQ((*epochs)[1].sample.quality, 5);
  // Height = 30.0 - 32.0.
  EXPECT_NEAR((*epochs)[1].sample.lla[2], -2.0, 1e-12);
  EXPECT_NEAR(RadToDeg((*epochs)[1].sample.lla[1]), -(73.0 + 33.4507 / 60.0), 1e-12);
}

TEST(IoNmeaTest, SatelliteCountsGstAndDateHint) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  std::string text;
  // GSV before any timed sentence of the epoch is attached to the previous one;
  // here the order is u-blox's: GGA, GSA x2, GSV x3, GST, VTG.
  text += Nmea("GPGGA,101010.00,4530.0000,N,07330.0000,W,1,07,1.1,20.0,M,-30.0,M,,");
  text += Nmea("GNGSA,A,3,01,03,07,11,,,,,,,,,1.9,1.1,1.5,1");
  text += Nmea("GNGSA,A,3,65,72,80,,,,,,,,,,1.9,1.1,1.5,2");
  text += Nmea("GPGSV,2,1,09,01,40,083,41,03,20,150,38,07,60,300,45,11,10,010,30");
  text += Nmea("GPGSV,2,2,09,13,05,200,,17,03,100,,19,02,050,,22,01,010,,28,01,200,");
  text += Nmea("GLGSV,1,1,04,65,30,100,40,72,40,200,42,80,50,300,44,81,05,010,");
  text += Nmea("GPGST,101010.00,1.2,2.0,1.0,45.0,1.5,1.1,3.2");
  text += Nmea("GPVTG,90.0,T,,M,1.0,N,1.852,K,A");
  text += Nmea("GPGGA,101011.00,,,,,0,02,,,M,,M,,");
  const std::string path = WriteText(dir, "c.nmea", text);
  // No RMC: the date comes from the hint (any GPS time on 2025-07-08).
  const double hint = GpsSecondsFromCalendar({2025, 7, 8, 3, 0, 0.0});
  NmeaReadStats stats;
  const auto epochs = ReadNmeaEpochs(path, hint, &stats);
  ASSERT_TRUE(epochs.ok()) << epochs.status().message();
  ASSERT_EQ(epochs->size(), 2u);
  const NmeaEpoch& e = (*epochs)[0];
  EXPECT_EQ(e.sats_used_gga, 7);
  EXPECT_EQ(e.sats_used_gsa, 7);  // 4 GPS + 3 GLONASS PRNs listed
  EXPECT_EQ(e.sample.num_satellites, 7);
  EXPECT_EQ(e.sats_in_view_gsv, 13);  // 9 GPS + 4 GLONASS
  EXPECT_EQ(e.fix_type_gsa, 3);
  EXPECT_DOUBLE_EQ(e.sample.pos_std[0], 1.1);  // east = longitude std
  EXPECT_DOUBLE_EQ(e.sample.pos_std[1], 1.5);  // north = latitude std
  EXPECT_DOUBLE_EQ(e.sample.pos_std[2], 3.2);
  EXPECT_NEAR(e.speed_mps, 0.514444444, 1e-8);  // km/h field preferred: 1.852 / 3.6
  EXPECT_DOUBLE_EQ(e.sample.t, GpsSecondsFromCalendar({2025, 7, 8, 10, 10, 28.0}));
  EXPECT_FALSE((*epochs)[1].has_fix);
  EXPECT_EQ(stats.epochs_without_fix, 1);
  // ReadNmea returns the fixes only.
  const auto fixes = ReadNmea(path, hint);
  ASSERT_TRUE(fixes.ok());
  EXPECT_EQ(fixes->samples.size(), 1u);
  // Without RMC and without a hint the date is unknown: an error.
  EXPECT_THAT(ReadNmea(path).status().message(),
              HasSubstr("no RMC sentence with a date"));
}

TEST(IoNmeaTest, MalformedFieldWithValidChecksumIsAnError) {
  const TempDir temp_dir("bridgenav_io");
  const std::string& dir = temp_dir.path();
  const std::string path = WriteText(
      dir, "d.nmea",
      Nmea("GPRMC,101010.00,A,4530.0000,N,07330.0000,W,0.1,,080725,,,A") +
          Nmea("GPGGA,101010.00,4575.0000,N,07330.0000,W,1,07,1.1,20.0,M,-30.0,M,,"));
  const auto r = ReadNmea(path);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(),
              HasSubstr(path + ":2: field 'GGA latitude': must be (d)ddmm.mmmm"));
  const std::string path2 = WriteText(
      dir, "e.nmea",
      Nmea("GPGGA,101010.00,4530.0000,N,07330.0000,X,1,07,1.1,20.0,M,-30.0,M,,"));
  EXPECT_THAT(
      ReadNmea(path2, 0).status().message(),
      HasSubstr(path2 + ":1: field 'GGA lon_hemisphere': hemisphere must be E or W"));
}

// Issue 10, defects 8 and 9: fields are named (GGA field 9 was the
// altitude), a wrong checksum is reported with its line, and a line that is
// not NMEA is counted and reported too (it vanished without a count).
TEST(IoNmeaTest, FieldNamesAndSkippedLinesWithTheirLine) {
  const TempDir temp_dir("bridgenav_io");
  const std::string rmc =
      Nmea("GPRMC,101010.00,A,4530.0000,N,07330.0000,W,0.1,,080725,,,A");
  const std::string path = WriteText(
      temp_dir.path(), "alt.nmea",
      rmc + Nmea("GPGGA,101010.00,4530.0000,N,07330.0000,W,1,07,1.1,2x0.0,M,-30.0,M,,"));
  EXPECT_THAT(ReadNmea(path).status().message(),
              HasSubstr(path + ":2: field 'GGA altitude': not a number: '2x0.0'"));
  const std::string gga =
      Nmea("GPGGA,101010.00,4530.0000,N,07330.0000,W,1,07,1.1,20.0,M,-30.0,M,,");
  std::string bad =
      Nmea("GPGGA,101011.00,4530.0000,N,07330.0000,W,1,07,1.1,20.0,M,-30.0,M,,");
  bad[10] = '9';  // corrupt the time: checksum no longer matches
  const std::string skips = WriteText(temp_dir.path(), "skips.nmea",
                                      rmc + gga + bad + "\xb5\x62 ubx binary\r\n");
  NmeaReadStats stats;
  InputLog log;
  const auto epochs = ReadNmeaEpochs(skips, -1.0, &stats, &log);
  ASSERT_TRUE(epochs.ok()) << epochs.status().message();
  EXPECT_EQ(stats.bad_checksum, 1);
  EXPECT_EQ(stats.non_nmea_lines, 1);
  ASSERT_EQ(log.shown().size(), 2u);
  EXPECT_THAT(
      log.shown()[0],
      HasSubstr(skips + ":3: field 'checksum': wrong or missing checksum: '$GPGGA,1019"));
  EXPECT_THAT(log.shown()[1],
              HasSubstr(skips + ":4: not an NMEA sentence (no '$'): '?b ubx"));
  InputLog strict(true);
  EXPECT_THAT(ReadNmeaEpochs(skips, -1.0, nullptr, &strict).status().message(),
              HasSubstr(skips + ":3: field 'checksum': wrong or missing checksum"));
}

}  // namespace
}  // namespace bridgenav::io
