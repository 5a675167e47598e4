// End-to-end tests of `bridgenav report`, `identify --report` and
// `convert --to_geojson` on a small simulated run (the freeway drive, fs and
// ekf-rw at 10 Hz with fs's --debug_out), and the real-browser test:
// headless Chromium renders the page to PNG without console errors and the
// PNG is not blank (skipped when chromium is not installed).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "tests/apps/cli_runner.h"
#include "tests/report/svg_test_util.h"

namespace bridgenav {
namespace {

namespace fs = std::filesystem;
using report::CountOf;
using report::SvgAttr;
using report::SvgElements;
using testing::CliResult;
using ::testing::HasSubstr;
using testing::RunCli;

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// One simulated freeway run shared by the tests (simulate + two runs: ~10 s).
class ReportCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir("bridgenav_report_cli");
    const std::string d = dir_->path();
    CliResult r = RunCli("simulate --scenario freeway --seed 1 --out " + d + "/fw --minloglevel=1");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::string inputs = " --imu " + d + "/fw/imu.csv --gnss " + d +
                               "/fw/gnss.csv --noise_model " + d +
                               "/fw/noise_model_true.yaml --lever_arm_m 0,0.5,1.2 --init static "
                               "--output_rate_hz 10 --minloglevel=1";
    r = RunCli("run" + inputs + " --solution fs --out " + d + "/nav_fs.csv --debug_out " + d +
               "/dbg");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    r = RunCli("run" + inputs + " --solution ekf-rw --out " + d + "/nav_ekf.csv");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string P(const std::string& name) { return dir_->File(name); }
  static std::string ReportArgs() {
    return "report --solution " + P("nav_fs.csv") + " --solution " + P("nav_ekf.csv") +
           " --names fs,ekf-rw --debug_dirs " + P("dbg") + " --reference " +
           P("fw/reference.csv") + " --gnss " + P("fw/gnss.csv") +
           " --lever_arm_m 0,0,0 --noise_model " + P("fw/noise_model_true.yaml");
  }
  static testing::TempDir* dir_;
};
testing::TempDir* ReportCliTest::dir_ = nullptr;

TEST_F(ReportCliTest, ReportOfASimulatedRunHasEveryPartAndNoNonFiniteCoordinate) {
  const CliResult r = RunCli(ReportArgs() + " --out " + P("report.html"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("bridgenav report: wrote " + P("report.html")));
  const std::string html = ReadAll(P("report.html"));
  // Self-contained: no scripts, no external resources.
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("src="), std::string::npos);
  EXPECT_EQ(html.find("href="), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  for (const char* h : {"<h2>Map</h2>", "<h3>Each outage</h3>", "<h2>Horizontal error</h2>",
                        "<h2>Per-outage errors</h2>", "<h2>Heading, velocity and height errors</h2>",
                        "<h2>Consistency: position NEES</h2>", "<h2>Filter internals: fs</h2>",
                        "<h2>Noise model: noise_model_true.yaml</h2>"}) {
    EXPECT_THAT(html, HasSubstr(h));
  }
  const std::vector<std::string> svgs = SvgElements(html);
  // Map + 5 outage panels + 2 horizontal errors + 3 bars + 3 quantities +
  // NEES + NIS, FIS, 2 biases + 6 Allan + 6 ACF.
  EXPECT_EQ(svgs.size(), 1u + 5 + 2 + 3 + 3 + 1 + 4 + 6 + 6);
  // The freeway: 704 s, 14.4 km; the time axes start at 0 and reach the end.
  EXPECT_EQ(SvgAttr(svgs[6], "data-x-min"), 0.0);
  EXPECT_GE(SvgAttr(svgs[6], "data-x-max"), 700.0);
  EXPECT_LE(SvgAttr(svgs[6], "data-x-max"), 800.0);
  // The map spans kilometres.
  EXPECT_GT(SvgAttr(svgs[0], "data-x-max") - SvgAttr(svgs[0], "data-x-min"), 1000.0);
  // Five outages shaded in each time plot.
  EXPECT_EQ(CountOf(svgs[6], "class=\"bn-span\""), 5u);
  report::ExpectNoNonFiniteCoordinates(html);
  // Same input, same bytes.
  ASSERT_EQ(RunCli(ReportArgs() + " --out " + P("again.html")).exit_code, 0);
  EXPECT_EQ(ReadAll(P("again.html")), html);
}

TEST_F(ReportCliTest, BadInputIsAnErrorAndWritesNothing) {
  CliResult r = RunCli("report --solution " + P("nav_fs.csv") + " --out " + P("x.html"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("--solution needs --reference"));
  r = RunCli("report --solution " + P("missing.csv") + " --reference " + P("fw/reference.csv") +
             " --out " + P("x.html"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr(P("missing.csv")));
  r = RunCli(ReportArgs() + " --names a --out " + P("x.html"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("field 'names': 1 names for 2 --solution files"));
  std::ofstream(P("bad.csv")) << "t_gps_s,lat_deg,lon_deg,h_m\n1,48,11,500\n2,48,x,500\n";
  r = RunCli("report --solution " + P("bad.csv") + " --reference " + P("fw/reference.csv") +
             " --out " + P("x.html"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr(P("bad.csv") + ":3: field 'lon_deg'"));
  EXPECT_FALSE(fs::exists(P("x.html")));
}

// ---- PNG decoding (zlib) for the browser test -----------------------------

uint32_t Be32(const std::string& s, size_t p) {
  return (static_cast<uint32_t>(static_cast<unsigned char>(s[p])) << 24) |
         (static_cast<uint32_t>(static_cast<unsigned char>(s[p + 1])) << 16) |
         (static_cast<uint32_t>(static_cast<unsigned char>(s[p + 2])) << 8) |
         static_cast<uint32_t>(static_cast<unsigned char>(s[p + 3]));
}

struct Image {
  int width = 0, height = 0;
  std::vector<double> gray;  // 0..255
};

// 8-bit RGB / RGBA PNG (what Chromium writes), filters 0-4 (PNG spec 9.2).
bool DecodePng(const std::string& png, Image* img, std::string* error) {
  if (png.size() < 8 || png.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) {
    *error = "not a PNG";
    return false;
  }
  std::string idat;
  int depth = 0, color = 0;
  for (size_t p = 8; p + 8 <= png.size();) {
    const uint32_t len = Be32(png, p);
    const std::string type = png.substr(p + 4, 4);
    if (type == "IHDR") {
      img->width = static_cast<int>(Be32(png, p + 8));
      img->height = static_cast<int>(Be32(png, p + 12));
      depth = static_cast<unsigned char>(png[p + 16]);
      color = static_cast<unsigned char>(png[p + 17]);
    } else if (type == "IDAT") {
      idat += png.substr(p + 8, len);
    }
    p += 12 + len;
  }
  if (depth != 8 || (color != 2 && color != 6)) {
    *error = "unsupported PNG depth/colour " + std::to_string(depth) + "/" + std::to_string(color);
    return false;
  }
  const int bpp = color == 6 ? 4 : 3;
  const size_t stride = static_cast<size_t>(img->width) * bpp;
  std::vector<unsigned char> raw((stride + 1) * img->height);
  uLongf raw_len = raw.size();
  if (uncompress(raw.data(), &raw_len, reinterpret_cast<const Bytef*>(idat.data()),
                 idat.size()) != Z_OK ||
      raw_len != raw.size()) {
    *error = "bad zlib stream";
    return false;
  }
  std::vector<unsigned char> prev(stride, 0), cur(stride);
  for (int y = 0; y < img->height; ++y) {
    const unsigned char f = raw[y * (stride + 1)];
    const unsigned char* in = &raw[y * (stride + 1) + 1];
    for (size_t i = 0; i < stride; ++i) {
      const int a = i >= static_cast<size_t>(bpp) ? cur[i - bpp] : 0;
      const int b = prev[i];
      const int c = i >= static_cast<size_t>(bpp) ? prev[i - bpp] : 0;
      int pred = 0;
      if (f == 1) pred = a;
      if (f == 2) pred = b;
      if (f == 3) pred = (a + b) / 2;
      if (f == 4) {
        const int pp = a + b - c, pa = std::abs(pp - a), pb = std::abs(pp - b),
                  pc = std::abs(pp - c);
        pred = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      cur[i] = static_cast<unsigned char>(in[i] + pred);
    }
    for (int x = 0; x < img->width; ++x) {
      const unsigned char* px = &cur[static_cast<size_t>(x) * bpp];
      img->gray.push_back(0.299 * px[0] + 0.587 * px[1] + 0.114 * px[2]);
    }
    prev = cur;
  }
  return true;
}

TEST_F(ReportCliTest, HeadlessChromiumRendersTheReportWithoutConsoleErrors) {
  if (std::system("command -v chromium >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "chromium not installed (scripts/setup.sh installs it)";
  }
  ASSERT_EQ(RunCli(ReportArgs() + " --out " + P("browser.html")).exit_code, 0);
  const std::string png = P("shot.png");
  const std::string cmd = "timeout 120 chromium --headless --disable-gpu --no-sandbox "
                          "--hide-scrollbars --user-data-dir=" + P("chromium-profile") +
                          " --enable-logging=stderr --v=0 --window-size=1280,2400 "
                          "--screenshot=" + png + " file://" + P("browser.html") + " 2>&1";
  std::string out;
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), pipe)) > 0) out.append(buf, n);
  pclose(pipe);
  // Messages of the page's console (errors in the page) carry "CONSOLE(".
  EXPECT_EQ(out.find(":CONSOLE("), std::string::npos) << out;
  ASSERT_TRUE(fs::exists(png)) << out;
  Image img;
  std::string error;
  ASSERT_TRUE(DecodePng(ReadAll(png), &img, &error)) << error;
  EXPECT_EQ(img.width, 1280);
  EXPECT_EQ(img.height, 2400);
  double mean = 0;
  for (double g : img.gray) mean += g;
  mean /= static_cast<double>(img.gray.size());
  double var = 0;
  int64_t dark = 0;
  for (double g : img.gray) {
    var += (g - mean) * (g - mean);
    dark += g < 128;
  }
  var /= static_cast<double>(img.gray.size());
  // A blank (all white) page has variance 0; the report's lines, text and
  // bars give far more. Measured on this page: see docs/report.md.
  EXPECT_GT(var, 100.0) << "mean " << mean;
  EXPECT_GT(dark, 10000) << "dark pixels (text, lines)";
}

TEST_F(ReportCliTest, IdentifyWritesItsReport) {
  CliResult r = RunCli("simulate --scenario static --duration_s 900 --seed 2 --out " +
                       P("static") + " --minloglevel=1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = RunCli("identify --imu " + P("static/imu.csv") + " --methods acf,burg,ml,allan --lod 6 " +
             "--out " + P("nm.yaml") + " --report " + P("identify.html") + " --minloglevel=1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("wrote " + P("identify.html")));
  const std::string html = ReadAll(P("identify.html"));
  const std::vector<std::string> svgs = SvgElements(html);
  EXPECT_EQ(svgs.size(), 12u);  // Allan and autocovariance per axis
  EXPECT_THAT(html, HasSubstr("<h3>Table 2</h3>"));
  EXPECT_THAT(html, HasSubstr("Allan fit"));
  EXPECT_THAT(html, HasSubstr("ML white + 1GMP"));
  EXPECT_THAT(html, HasSubstr("<h3>Noise model written</h3>"));
  report::ExpectNoNonFiniteCoordinates(html);
  // A report into a missing directory fails before the work, writes nothing.
  r = RunCli("identify --imu " + P("static/imu.csv") + " --methods acf --report " +
             P("no/such/dir/i.html"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.output, HasSubstr("field 'report'"));
}

TEST_F(ReportCliTest, ConvertWritesGeoJsonBesideKml) {
  const CliResult r = RunCli("convert --reference " + P("fw/reference.csv") + " --gnss " +
                             P("fw/gnss.csv") + " --out " + P("conv") + " --to_kml --to_geojson");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"reference.kml", "gnss.kml", "reference.geojson", "gnss.geojson"}) {
    EXPECT_TRUE(fs::exists(P("conv/") + f)) << f;
  }
  const std::string g = ReadAll(P("conv/reference.geojson"));
  EXPECT_EQ(g.rfind("{\"type\": \"FeatureCollection\"", 0), 0u);
  EXPECT_THAT(g, HasSubstr("\"geometry\": {\"type\": \"LineString\""));
  // As many coordinates as reference epochs (data lines of reference.csv).
  std::ifstream ref(P("fw/reference.csv"));
  int epochs = -1;  // header
  for (std::string line; std::getline(ref, line);) epochs += !line.empty() && line[0] != '#';
  EXPECT_EQ(static_cast<int>(CountOf(g, "\n  [")), epochs);
  EXPECT_THAT(g, HasSubstr("\"epochs\": " + std::to_string(epochs)));
  // The first coordinate is the first reference epoch, longitude first.
  std::ifstream ref2(P("fw/reference.csv"));
  std::string line;
  while (std::getline(ref2, line) && (line[0] == '#' || line[0] == 't')) {
  }
  std::stringstream ss(line);
  std::string t, lat, lon;
  std::getline(ss, t, ',');
  std::getline(ss, lat, ',');
  std::getline(ss, lon, ',');
  const size_t p = g.find("\n  [") + 4;
  EXPECT_NEAR(std::strtod(g.c_str() + p, nullptr), std::stod(lon), 1e-9);
}

}  // namespace
}  // namespace bridgenav
