#include "evaluation/report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace bridgenav::evaluation {
namespace {

using ::testing::HasSubstr;

// A strict recursive-descent JSON reader for the tests: checks the syntax
// and flattens scalars into path -> value ("outages[0].rmse_h_m" -> "5.5";
// strings unescaped, null as "null"). false on any syntax error.
class FlatJson {
 public:
  bool Parse(const std::string& text) {
    s_ = text;
    pos_ = 0;
    if (!Value("")) return false;
    Blank();
    return pos_ == s_.size();
  }
  std::map<std::string, std::string> values;

 private:
  void Blank() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool Eat(char c) {
    Blank();
    if (pos_ < s_.size() && s_[pos_] == c) return ++pos_, true;
    return false;
  }
  bool String(std::string* out) {
    if (!Eat('"')) return false;
    while (pos_ < s_.size() && s_[pos_] != '"') {
      char c = s_[pos_++];
      if (static_cast<unsigned char>(c) < 0x20) return false;  // must be escaped
      if (c == '\\') {
        if (pos_ >= s_.size()) return false;
        const char e = s_[pos_++];
        const std::string simple = "\"\\/bfnrt", decoded = "\"\\/\b\f\n\r\t";
        if (const auto k = simple.find(e); k != std::string::npos) {
          c = decoded[k];
        } else if (e == 'u' && pos_ + 4 <= s_.size()) {
          c = static_cast<char>(std::strtol(s_.substr(pos_, 4).c_str(), nullptr, 16));
          pos_ += 4;
        } else {
          return false;
        }
      }
      *out += c;
    }
    return Eat('"');
  }
  bool Value(const std::string& path) {
    Blank();
    if (pos_ >= s_.size()) return false;
    const char c = s_[pos_];
    if (c == '{') {
      ++pos_;
      if (Eat('}')) return true;
      do {
        std::string key;
        if (!String(&key) || !Eat(':') || !Value(path.empty() ? key : path + "." + key)) {
          return false;
        }
      } while (Eat(','));
      return Eat('}');
    }
    if (c == '[') {
      ++pos_;
      if (Eat(']')) return true;
      int i = 0;
      do {
        if (!Value(path + "[" + std::to_string(i++) + "]")) return false;
      } while (Eat(','));
      return Eat(']');
    }
    if (c == '"') {
      std::string text;
      if (!String(&text)) return false;
      values[path] = text;
      return true;
    }
    if (s_.compare(pos_, 4, "null") == 0) {
      pos_ += 4;
      values[path] = "null";
      return true;
    }
    const char* begin = s_.c_str() + pos_;
    char* end = nullptr;
    std::strtod(begin, &end);
    if (end == begin) return false;
    values[path] = std::string(begin, static_cast<size_t>(end - begin));
    pos_ += static_cast<size_t>(end - begin);
    return true;
  }
  std::string s_;
  size_t pos_ = 0;
};

EvaluationReport SmallReport() {
  EvaluationReport r;
  r.reference_start_t = 1.4e9;
  r.solution_epochs = 1000;
  WindowMetrics w;
  w.window = {1.4e9 + 100.0, 1.4e9 + 130.0, "tunnel \"A\\B\"\n"};
  w.epochs = 300;
  w.values[kRmseH] = 10.0 / std::sqrt(3.0);
  w.values[kMaxH] = 10.0;
  w.values[kEndH] = 9.5;
  w.values[kRmseV] = 2.0;
  w.values[kRmseHeading] = 0.5 * M_PI / 180.0;
  w.values[kRecovery] = 6.1;
  r.outages.push_back(w);
  r.outside.window = {1.4e9, 1.4e9 + 200.0, "outside outages"};
  r.outside.epochs = 700;
  r.outside.values[kRmseH] = 0.25;
  r.outside.values[kMaxH] = 1.0;
  r.all = r.outside;
  r.all.epochs = 1000;
  return r;
}

TEST(JsonTest, StringsAreEscaped) {
  EXPECT_EQ(JsonString("a\"b\\c\n\t\x01z"), "\"a\\\"b\\\\c\\n\\t\\u0001z\"");
  EXPECT_EQ(JsonString("Zürich"), "\"Zürich\"");  // UTF-8 passes through
  EXPECT_EQ(JsonNumber(kNaN), "null");
  EXPECT_EQ(JsonNumber(INFINITY), "null");
  EXPECT_EQ(JsonNumber(0.1), "0.10000000000000001");  // 17 significant digits
}

TEST(JsonTest, ReportParsesBackWithExactNumbersAndLabels) {
  const EvaluationReport r = SmallReport();
  const std::string json = Json(r);
  FlatJson parsed;
  ASSERT_TRUE(parsed.Parse(json)) << json;
  const auto& v = parsed.values;
  ASSERT_EQ(v.count("outages[0].rmse_h_m"), 1u) << json;
  // 17 significant digits read back to the same double, bit for bit.
  EXPECT_EQ(std::strtod(v.at("outages[0].rmse_h_m").c_str(), nullptr),
            r.outages[0][kRmseH]);
  EXPECT_EQ(std::strtod(v.at("outages[0].rmse_heading_deg").c_str(), nullptr),
            r.outages[0][kRmseHeading] * 180.0 / M_PI);
  EXPECT_EQ(std::strtod(v.at("reference_start_gps_s").c_str(), nullptr), 1.4e9);
  EXPECT_EQ(v.at("outages[0].label"), "tunnel \"A\\B\"\n");
  EXPECT_EQ(v.at("outages[0].start_s"), "100");
  EXPECT_EQ(v.at("outages[0].epochs"), "300");
  EXPECT_EQ(v.at("outages[0].nees_pos"), "null");
  EXPECT_EQ(v.at("outside.end_h_m"), "null");
  EXPECT_EQ(v.at("all.epochs"), "1000");
  EXPECT_EQ(v.at("alignment.solution_epochs"), "1000");
  EXPECT_FALSE(
      FlatJson().Parse(json.substr(0, json.size() - 3)));  // the checker can fail
}

TEST(MarkdownTest, OneRowPerOutageThenOutside) {
  const std::string md = MarkdownTable(SmallReport());
  EXPECT_THAT(md, HasSubstr("| # | start_s | duration_s | rmse_h_m | max_h_m | end_h_m | "
                            "rmse_v_m | rmse_heading_deg | recovery_s |"));
  EXPECT_THAT(
      md,
      HasSubstr("| 1 | 100.0 | 30.0 | 5.774 | 10.000 | 9.500 | 2.000 | 0.500 | 6.1 |"));
  EXPECT_THAT(md, HasSubstr("| outside | 0.0 | 200.0 | 0.250 | 1.000 | - | - | - | - |"));
}

TEST(CsvTest, HeaderAndRowsWithEmptyNaN) {
  const std::string csv = CsvTable(SmallReport());
  EXPECT_THAT(
      csv, HasSubstr("window,label,start_s,end_s,duration_s,epochs,nees_epochs,rmse_h_m,"
                     "max_h_m,end_h_m,rmse_v_m,max_v_m,rmse_heading_deg,recovery_s,"
                     "nees_pos,share_in_95\n"));
  EXPECT_THAT(
      csv, HasSubstr("\n1,tunnel  A\\B  ,100,130,30,300,0,"));  // quotes, newline: blanks
  EXPECT_THAT(csv,
              HasSubstr("\noutside,outside outages,0,200,200,700,0,0.25,1,,,,,,,\n"));
  EXPECT_THAT(csv, HasSubstr("\nall,"));
}

// The error time series: one row per aligned epoch with the outage index
// (half-open windows), errors and 1-sigma in the header's order, degrees for
// the angles, unknown values empty, every row as wide as the header.
TEST(ErrorSeriesCsvTest, OneRowPerEpochWithTheOutageIndexAndEmptyUnknowns) {
  Alignment a;
  a.reference_start_t = 1000.0;
  AlignedEpoch e;
  e.t = 1000.5;
  e.pos_error = Eigen::Vector3d(3.0, 4.0, -1.0);
  e.vel_error = Eigen::Vector3d(0.25, -0.5, 0.125);
  e.att_error = Eigen::Vector3d(M_PI / 180.0, -M_PI / 90.0, M_PI / 36.0);
  e.pos_std = Eigen::Vector3d(1.0, 2.0, 4.0);
  e.vel_std = Eigen::Vector3d(0.5, 0.5, 0.25);
  e.att_std = Eigen::Vector3d(M_PI / 180.0, M_PI / 180.0, M_PI / 18.0);
  a.epochs.push_back(e);
  AlignedEpoch bare;  // position only, no std
  bare.t = 1010.0;
  bare.pos_error = Eigen::Vector3d(0.0, 0.0, 2.0);
  a.epochs.push_back(bare);
  bare.t = 1020.0;
  a.epochs.push_back(bare);
  const std::vector<TimeWindow> outages = {{1000.0, 1001.0, "a"}, {1005.0, 1010.0, "b"},
                                           {1015.0, 1025.0, "c"}};
  const std::string csv = ErrorSeriesCsv(a, outages);
  std::vector<std::string> lines;
  std::string line;
  for (std::istringstream in(csv); std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 5u);
  EXPECT_EQ(lines[0].rfind("# bridgenav evaluate --out_errors", 0), 0u);
  EXPECT_EQ(lines[1],
            "t_gps_s,t_s,outage,err_e_m,err_n_m,err_u_m,err_h_m,err_ve_mps,err_vn_mps,"
            "err_vu_mps,err_roll_deg,err_pitch_deg,err_heading_deg,std_e_m,std_n_m,std_u_m,"
            "std_ve_mps,std_vn_mps,std_vu_mps,std_roll_deg,std_pitch_deg,std_heading_deg");
  EXPECT_EQ(lines[2], "1000.5,0.5,1,3,4,-1,5,0.25,-0.5,0.125,1,-2,5,1,2,4,0.5,0.5,0.25,1,1,10");
  // 1010 is the end of window b (half-open): outside; 1020 is in window c.
  EXPECT_EQ(lines[3], "1010,10,0,0,0,2,0,,,,,,,,,,,,,,,");
  EXPECT_EQ(lines[4], "1020,20,3,0,0,2,0,,,,,,,,,,,,,,,");
  for (size_t i = 2; i < lines.size(); ++i) {
    EXPECT_EQ(std::count(lines[i].begin(), lines[i].end(), ','),
              std::count(lines[1].begin(), lines[1].end(), ','))
        << i;
  }
}

TEST(ComparisonTest, Figure11StyleCellsAndMismatchedOutagesRejected) {
  EvaluationReport b = SmallReport();
  b.outages[0].values[kRmseH] = 3.0;
  b.outages[0].values[kMaxH] = 4.5;
  const StatusOr<std::string> md =
      ComparisonMarkdown({{"soekf", SmallReport()}, {"fs", b}});
  ASSERT_TRUE(md.ok()) << md.status().message();
  EXPECT_THAT(*md, HasSubstr("| # | start_s | duration_s | soekf | fs |"));
  EXPECT_THAT(*md, HasSubstr("| 1 | 100.0 | 30.0 | 5.77 / 10.00 | 3.00 / 4.50 |"));
  EXPECT_THAT(*md, HasSubstr("| outside | 0.0 | 200.0 | 0.25 / 1.00 | 0.25 / 1.00 |"));
  b.outages.clear();
  EXPECT_FALSE(ComparisonMarkdown({{"soekf", SmallReport()}, {"fs", b}}).ok());
}

TEST(MonteCarloTableTest, CellsShowMeanAndTheChosenInterval) {
  EvaluationReport a = SmallReport(), b = SmallReport(), c = SmallReport();
  a.outages[0].values[kRmseH] = 1.0;
  b.outages[0].values[kRmseH] = 2.0;
  c.outages[0].values[kRmseH] = 3.0;
  const StatusOr<MonteCarloSummary> s = Summarize({a, b, c});
  ASSERT_TRUE(s.ok());
  // t(0.975, 2) s / sqrt(3) with s = 1: 2.484; percentiles 1.05 and 2.95.
  EXPECT_THAT(MonteCarloMarkdown(*s),
              HasSubstr("| 1 | 100.0 | 30.0 | 2.000 [-0.484, 4.484] |"));
  EXPECT_THAT(MonteCarloMarkdown(*s, IntervalKind::kPercentile),
              HasSubstr("| 1 | 100.0 | 30.0 | 2.000 [1.050, 2.950] |"));
  const StatusOr<std::string> cmp = MonteCarloComparisonMarkdown({{"fs", *s}});
  ASSERT_TRUE(cmp.ok());
  EXPECT_THAT(*cmp, HasSubstr("| fs (3 runs) |"));
  EXPECT_THAT(*cmp, HasSubstr("| 2.000 [-0.484, 4.484] / 10.000 [10.000, 10.000] |"));
}

}  // namespace
}  // namespace bridgenav::evaluation
