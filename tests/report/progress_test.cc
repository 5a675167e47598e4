// Tests of report/progress.h with a fake clock: log lines at most every
// interval and none for a short run, the bar on a terminal, the ETA.
#include "report/progress.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace bridgenav::report {
namespace {

using ::testing::HasSubstr;

// Captures what the progress writes (a memory stream).
class Captured {
 public:
  Captured() { f_ = open_memstream(&buf_, &size_); }
  ~Captured() {
    if (f_) std::fclose(f_);
    std::free(buf_);
  }
  FILE* file() { return f_; }
  std::string text() {
    std::fflush(f_);
    return std::string(buf_, size_);
  }

 private:
  char* buf_ = nullptr;
  size_t size_ = 0;
  FILE* f_ = nullptr;
};

TEST(ProgressTest, FormatsDurations) {
  EXPECT_EQ(Progress::FormatDuration(7.2), "0:07");
  EXPECT_EQ(Progress::FormatDuration(65), "1:05");
  EXPECT_EQ(Progress::FormatDuration(3909), "1:05:09");
  EXPECT_EQ(Progress::FormatDuration(NAN), "-:--");
}

TEST(ProgressTest, EtaIsLinearInTheWorkDone) {
  // 21 of 50 units in 12 s: 29 more at 12/21 s each = 16.6 s -> "0:17".
  EXPECT_EQ(Progress::Line("x", 21, 50, 12, "seed 3", false, 10),
            "x:  42% (21/50), 0:12 elapsed, ETA 0:17 seed 3");
  EXPECT_EQ(Progress::Line("x", 21, 50, 12, "", true, 10),
            "x [####......]  42% 0:12 elapsed, ETA 0:17");
  EXPECT_THAT(Progress::Line("x", 0, 50, 3, "", false, 10), HasSubstr("ETA -:--"));
}

TEST(ProgressTest, LogLinesAtMostEveryIntervalAndNoneForAShortRun) {
  double now = 100.0;
  Progress::Options o;
  o.terminal = false;
  o.log_interval_s = 10.0;
  {
    Captured c;
    Progress p("short", 10, c.file(), o, [&now] { return now; });
    for (int i = 1; i <= 10; ++i) {
      now += 0.5;
      p.Update(i);
    }
    p.Finish();
    EXPECT_EQ(c.text(), "");  // 5 s: nothing at all
  }
  Captured c;
  now = 0.0;
  {
    Progress p("long", 100, c.file(), o, [&now] { return now; });
    for (int i = 1; i <= 100; ++i) {
      now += 1.0;  // 100 s
      p.Update(i, "step " + std::to_string(i));
    }
  }  // Finish by the destructor
  const std::string text = c.text();
  // Lines at 10, 20, .., 100 s (Update), then the final one.
  int lines = 0;
  for (char ch : text) lines += ch == '\n';
  EXPECT_EQ(lines, 11) << text;
  EXPECT_THAT(text, HasSubstr("long:  10% (10/100), 0:10 elapsed, ETA 1:30 step 10\n"));
  EXPECT_EQ(text.find('\r'), std::string::npos);
}

TEST(ProgressTest, TerminalRedrawsOneLineInPlace) {
  double now = 0.0;
  Progress::Options o;
  o.terminal = true;
  o.bar_width = 4;
  Captured c;
  {
    Progress p("t", 4, c.file(), o, [&now] { return now; });
    for (int i = 1; i <= 4; ++i) {
      now += 1.0;
      p.Step();
    }
    p.Message("seed 1 done");
    p.Finish();
  }
  const std::string text = c.text();
  EXPECT_THAT(text, HasSubstr("\rt [#...]  25% 0:01 elapsed, ETA 0:03"));
  EXPECT_THAT(text, HasSubstr("\rt [####] 100% 0:04 elapsed, ETA 0:00"));
  EXPECT_THAT(text, HasSubstr("seed 1 done\n"));
  EXPECT_EQ(text.back(), '\n');
}

}  // namespace
}  // namespace bridgenav::report
