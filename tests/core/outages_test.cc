#include "core/outages.h"

#include <gtest/gtest.h>

namespace bridgenav {
namespace {

GnssData OneHertz(double t0, double t1) {
  GnssData g;
  for (double t = t0; t <= t1 + 1e-9; t += 1.0) {
    GnssSample s;
    s.t = t;
    s.num_satellites = 8;
    g.samples.push_back(s);
  }
  return g;
}

TEST(OutagesTest, FindsOutagesAndIgnoresDropouts) {
  GnssData g = OneHertz(0, 300);
  // Outage [100, 130): epochs 100..129 missing; drop-out of 2 epochs at 200.
  g.samples.erase(g.samples.begin() + 200, g.samples.begin() + 202);
  g.samples.erase(g.samples.begin() + 100, g.samples.begin() + 130);
  const auto w = DetectOutages(g, 5.0);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_DOUBLE_EQ(w[0].start, 100.0);
  EXPECT_DOUBLE_EQ(w[0].end, 130.0);
  EXPECT_DOUBLE_EQ(w[0].duration(), 30.0);
  EXPECT_EQ(DetectOutages(g, 1.0).size(), 2u);
}

TEST(OutagesTest, FewSatellitesOrNoFixCountAsMissing) {
  GnssData g = OneHertz(0, 100);
  for (int i = 40; i < 50; ++i) g.samples[i].num_satellites = 3;
  for (int i = 50; i < 60; ++i) g.samples[i].quality = 0;
  g.samples[60].num_satellites = -1;  // unknown count: valid
  const auto w = DetectOutages(g, 5.0);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_DOUBLE_EQ(w[0].start, 40.0);
  EXPECT_DOUBLE_EQ(w[0].end, 60.0);
  EXPECT_TRUE(w[0].Contains(40.0));
  EXPECT_FALSE(w[0].Contains(60.0));
}

TEST(OutagesTest, TooFewFixes) {
  EXPECT_TRUE(DetectOutages(GnssData(), 1.0).empty());
  EXPECT_TRUE(DetectOutages(OneHertz(0, 0), 1.0).empty());
}

}  // namespace
}  // namespace bridgenav

namespace bridgenav {
namespace {

TEST(MergeOutagesTest, ScheduledWindowsAndTheDetectedOnesOutsideThem) {
  const std::vector<TimeWindow> scheduled = {{100.0, 130.0, "cut 2"}, {10.0, 40.0, "cut 1"}};
  // 12-40: the gap the first cut left (overlaps it); 60-75: the record's own;
  // 125-140: overlaps the second cut at its end; 200-210: the record's own.
  const std::vector<TimeWindow> detected = {
      {12.0, 40.0, ""}, {60.0, 75.0, ""}, {125.0, 140.0, ""}, {200.0, 210.0, ""}};
  const std::vector<TimeWindow> merged = MergeOutages(scheduled, detected);
  ASSERT_EQ(merged.size(), 4u);
  EXPECT_EQ(merged[0].label, "cut 1");
  EXPECT_EQ(merged[1].start, 60.0);
  EXPECT_EQ(merged[1].end, 75.0);
  EXPECT_EQ(merged[2].label, "cut 2");
  EXPECT_EQ(merged[2].end, 130.0);
  EXPECT_EQ(merged[3].start, 200.0);
  // A window touching a scheduled one at its end does not overlap it.
  EXPECT_EQ(MergeOutages({{10.0, 40.0, "a"}}, {{40.0, 50.0, ""}}).size(), 2u);
  EXPECT_TRUE(MergeOutages({}, {}).empty());
}

}  // namespace
}  // namespace bridgenav
