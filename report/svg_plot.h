// A small SVG plotting module for the HTML reports (docs/report.md): x-y
// plots (lines, dots, bands, shaded time spans, horizontal lines; linear or
// log axes; equal aspect for maps) and grouped bar charts with interval
// whiskers, with "nice" ticks (Heckbert 1990, Graphics Gems I, "Nice
// numbers for graph labels"), legends and the Okabe & Ito (2008)
// colour-blind-safe palette. Output is plain inline SVG 1.1: no scripts, no
// fonts (the browser's sans-serif), no external references, so a report
// opens offline. Hand-written because Debian 12 has no maintained C++
// plotting library that emits self-contained SVG (docs/report.md).
//
// Determinism and safety: the same calls give the same bytes; non-finite
// values never reach the SVG (lines break at NaN, dots and bars with NaN are
// skipped), pixel coordinates are clamped to a finite box. Long series are
// thinned in pixel space (per pixel column the first, minimum, maximum and
// last point of a monotone-x line; one dot per pixel cell), which keeps
// what the eye sees and bounds the file size.
#ifndef BRIDGENAV_REPORT_SVG_PLOT_H_
#define BRIDGENAV_REPORT_SVG_PLOT_H_

#include <string>
#include <utility>
#include <vector>

#include "core/types.h"

namespace bridgenav::report {

// Okabe & Ito, "Color Universal Design" (2008): the eight colours.
inline constexpr const char* kBlack = "#000000";
inline constexpr const char* kOrange = "#E69F00";
inline constexpr const char* kSkyBlue = "#56B4E9";
inline constexpr const char* kBluishGreen = "#009E73";
inline constexpr const char* kYellow = "#F0E442";
inline constexpr const char* kBlue = "#0072B2";
inline constexpr const char* kVermillion = "#D55E00";
inline constexpr const char* kReddishPurple = "#CC79A7";
inline constexpr const char* kGrey = "#999999";
// Series colour i: blue, vermillion, bluish green, reddish purple, orange,
// sky blue, yellow, black, then again (black is kept for references).
const char* SeriesColor(int i);

// Ticks at 1, 2 or 5 x 10^k steps covering [lo, hi] with about `target`
// intervals (Heckbert's loose labelling: the first tick <= lo, the last >=
// hi; the step is the nice number nearest (hi - lo) / target). lo == hi is widened by one unit of its magnitude. Both finite.
std::vector<double> NiceTicks(double lo, double hi, int target = 5);
// Powers of ten covering [lo, hi] (0 < lo <= hi): 10^floor(log10 lo) ..
// 10^ceil(log10 hi).
std::vector<double> LogTicks(double lo, double hi);
// Tick label with as many decimals as the step needs ("0.25", "1500",
// "1e-05" for magnitudes outside [1e-3, 1e6)).
std::string FormatTick(double value, double step);
// "&", "<", ">", '"' escaped; control characters dropped.
std::string XmlEscape(const std::string& text);

struct AxisSpec {
  std::string label;
  bool log = false;
  // Fixed limits when finite; otherwise from the data, widened to the ticks.
  double min = kNaN, max = kNaN;
  bool include_zero = false;  // auto range reaches 0 (linear axes)
};

struct LineStyle {
  std::string color = kBlue;
  double width_px = 1.5;
  std::string dash;      // SVG stroke-dasharray, "" = solid
  double opacity = 1.0;
};

struct LegendItem {
  std::string label, color, dash;
  char kind;  // 'l' line, 'd' dot, 'r' filled box
  double opacity;
  double width;
};

class Plot {
 public:
  explicit Plot(std::string title, int width_px = 760, int height_px = 300);

  AxisSpec& x() { return x_; }
  AxisSpec& y() { return y_; }
  // Same metres per pixel on both axes (maps): the smaller range is widened.
  void set_equal_aspect(bool equal) { equal_aspect_ = equal; }

  // A polyline through (xs[i], ys[i]); broken at non-finite points.
  void AddLine(std::vector<double> xs, std::vector<double> ys, const LineStyle& style,
               const std::string& label);
  // Dots of radius r; non-finite points skipped.
  void AddDots(std::vector<double> xs, std::vector<double> ys, const std::string& color,
               double radius_px, const std::string& label, double opacity = 1.0);
  // A filled band between lo and hi over x (monotone x); broken at NaN.
  void AddBand(std::vector<double> xs, std::vector<double> lo, std::vector<double> hi,
               const std::string& color, double opacity, const std::string& label);
  // Vertical spans [start, end] over the full height (e.g. GNSS outages);
  // they do not widen the axes.
  void AddXSpans(std::vector<std::pair<double, double>> spans, const std::string& color,
                 double opacity, const std::string& label);
  // A horizontal line at y over the full width (a gate, a chi-square bound).
  void AddHLine(double y, const LineStyle& style, const std::string& label);
  // A text label at data coordinates (outage numbers on a map).
  void AddText(double x, double y, const std::string& text, const std::string& color);

  // True when some element has a finite point to draw.
  bool HasData() const;
  // The axis limits Svg() draws (auto range and tick rounding applied).
  std::pair<double, double> XRange() const;
  std::pair<double, double> YRange() const;
  // `<svg ...>` with class "bn-plot", the axis limits as data-x-min,
  // data-x-max, data-y-min, data-y-max (%.9g) and element ids prefixed by
  // `id` (unique in the document).
  std::string Svg(const std::string& id) const;

 private:
  enum class Kind { kLine, kDots, kBand, kSpans, kHLine, kText };
  struct Element {
    Kind kind;
    std::vector<double> xs, ys, lo;  // band: ys = hi
    std::vector<std::pair<double, double>> spans;
    LineStyle style;
    double radius_px = 2.0;
    std::string label;  // legend ("" = not in the legend); kText: the text
  };
  struct Ranges {
    double x0, x1, y0, y1;
    std::vector<double> xticks, yticks;
  };
  Ranges ComputeRanges() const;
  std::vector<LegendItem> Legend() const;
  int LegendRowCount() const;
  double PlotHeightPx() const;  // height of the plot area [px]

  std::string title_;
  int width_px_, height_px_;
  AxisSpec x_, y_;
  bool equal_aspect_ = false;
  std::vector<Element> elements_;
};

// Grouped bars: categories along x (e.g. outages), one bar per series in
// each (e.g. solutions), optional whiskers [lo, hi] (NaN: none). NaN values
// draw no bar. y from 0.
class BarChart {
 public:
  BarChart(std::string title, std::vector<std::string> categories, int width_px = 760,
           int height_px = 300);
  AxisSpec& y() { return y_; }
  // values, lo and hi per category (lo/hi empty: no whiskers).
  void AddSeries(const std::string& name, const std::string& color, std::vector<double> values,
                 std::vector<double> lo = {}, std::vector<double> hi = {});
  // Colour per category for charts with one series (overrides its colour).
  void SetBarColors(std::vector<std::string> colors) { bar_colors_ = std::move(colors); }
  std::pair<double, double> YRange() const;
  // `<svg ...>` with class "bn-bars" and data-y-min / data-y-max.
  std::string Svg(const std::string& id) const;

 private:
  struct Series {
    std::string name, color;
    std::vector<double> values, lo, hi;
  };
  std::string title_;
  std::vector<std::string> categories_;
  int width_px_, height_px_;
  AxisSpec y_;
  std::vector<Series> series_;
  std::vector<std::string> bar_colors_;
};

}  // namespace bridgenav::report

#endif  // BRIDGENAV_REPORT_SVG_PLOT_H_
