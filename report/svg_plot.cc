// SVG plots of the reports: layout, ticks, thinning (svg_plot.h).
#include "report/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <unordered_set>

#include <glog/logging.h>

namespace bridgenav::report {
namespace {

constexpr double kPixelClamp = 1e4;  // |pixel coordinate| bound
constexpr int kMarginLeft = 72;
constexpr int kMarginRight = 18;
constexpr int kTitleHeight = 24;
constexpr int kLegendRow = 16;
constexpr double kCharWidthPx = 6.3;  // 11 px sans-serif, an average

std::string Num(double v) {
  if (!std::isfinite(v)) v = 0.0;  // never reached by data (callers filter)
  v = std::clamp(v, -kPixelClamp, kPixelClamp);
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f", v);
  if (std::string(buf) == "-0.0") return "0.0";
  return buf;
}

std::string Attr(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.9g", v);
  return buf;
}

// Heckbert's nice number: 1, 2, 5 or 10 times a power of ten near x.
double NiceNumber(double x, bool round) {
  const double e = std::floor(std::log10(x));
  const double f = x / std::pow(10.0, e);
  double nf;
  if (round) {
    nf = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
  } else {
    nf = f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10;
  }
  return nf * std::pow(10.0, e);
}

// Legend items in rows of at most `width` px; returns the SVG and sets *rows.
std::string LegendSvg(const std::vector<LegendItem>& items, double x0, double y0,
                      double width, int* rows) {
  std::string s;
  double x = x0;
  int row = 0;
  for (const LegendItem& it : items) {
    const double w = 22 + kCharWidthPx * static_cast<double>(it.label.size()) + 14;
    if (x > x0 && x + w > x0 + width) {
      x = x0;
      ++row;
    }
    const double y = y0 + row * kLegendRow;
    if (it.kind == 'l') {
      s += "<line x1=\"" + Num(x) + "\" y1=\"" + Num(y) + "\" x2=\"" + Num(x + 18) +
           "\" y2=\"" + Num(y) + "\" stroke=\"" + it.color + "\" stroke-width=\"" +
           Num(std::max(it.width, 1.5)) + "\"" +
           (it.dash.empty() ? "" : " stroke-dasharray=\"" + it.dash + "\"") + "/>";
    } else if (it.kind == 'd') {
      s += "<circle cx=\"" + Num(x + 9) + "\" cy=\"" + Num(y) + "\" r=\"3\" fill=\"" +
           it.color + "\"/>";
    } else {
      s += "<rect x=\"" + Num(x) + "\" y=\"" + Num(y - 5) + "\" width=\"18\" height=\"10\" "
           "fill=\"" + it.color + "\" fill-opacity=\"" + Num(std::max(it.opacity, 0.3)) +
           "\"/>";
    }
    s += "<text x=\"" + Num(x + 22) + "\" y=\"" + Num(y + 4) + "\">" + XmlEscape(it.label) +
         "</text>";
    x += w;
  }
  *rows = items.empty() ? 0 : row + 1;
  return s;
}

int LegendRows(const std::vector<LegendItem>& items, double width) {
  int rows = 0;
  LegendSvg(items, 0, 0, width, &rows);
  return rows;
}

// The opening <svg> element of a figure with its `class`, `data` attributes
// (" data-...=\"...\"" text), white background, title and legend.
std::string SvgOpen(const char* cls, const std::string& id, int width, int height,
                    const std::string& data, const std::string& title,
                    const std::vector<LegendItem>& legend, double left, double legend_w) {
  int rows = 0;
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"" + std::string(cls) + "\" id=\"" +
         id + "\" width=\"" + std::to_string(width) + "\" height=\"" + std::to_string(height) +
         "\" viewBox=\"0 0 " + std::to_string(width) + " " + std::to_string(height) + "\"" +
         data + " font-family=\"sans-serif\" font-size=\"11\"><title>" + XmlEscape(title) +
         "</title><rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/><text x=\"" +
         Num(left) + "\" y=\"16\" font-size=\"13\" font-weight=\"bold\">" + XmlEscape(title) +
         "</text><g class=\"bn-legend\">" +
         LegendSvg(legend, left, kTitleHeight + 4, legend_w, &rows) + "</g>";
}

// Indices of a monotone-x pixel series to draw: per pixel column the first,
// lowest, highest and last point (M4 aggregation, Jugel et al. 2014).
std::vector<size_t> ThinMonotone(const std::vector<double>& px, const std::vector<double>& py,
                                 size_t begin, size_t end) {
  std::vector<size_t> keep;
  size_t i = begin;
  while (i < end) {
    const double col = std::floor(px[i]);
    size_t first = i, last = i, lo = i, hi = i;
    while (i < end && std::floor(px[i]) == col) {
      if (py[i] < py[lo]) lo = i;
      if (py[i] > py[hi]) hi = i;
      last = i;
      ++i;
    }
    size_t pick[4] = {first, lo, hi, last};
    std::sort(pick, pick + 4);
    for (size_t k = 0; k < 4; ++k) {
      if (keep.empty() || keep.back() != pick[k]) keep.push_back(pick[k]);
    }
  }
  return keep;
}

// Indices of a general pixel path: points closer than 0.5 px to the last
// kept one are dropped (the last point is always kept).
std::vector<size_t> ThinPath(const std::vector<double>& px, const std::vector<double>& py,
                             size_t begin, size_t end) {
  std::vector<size_t> keep;
  for (size_t i = begin; i < end; ++i) {
    if (!keep.empty() && i + 1 < end) {
      const size_t k = keep.back();
      if (std::hypot(px[i] - px[k], py[i] - py[k]) < 0.5) continue;
    }
    keep.push_back(i);
  }
  return keep;
}

}  // namespace

const char* SeriesColor(int i) {
  static const char* const kColors[] = {kBlue,    kVermillion, kBluishGreen, kReddishPurple,
                                        kOrange,  kSkyBlue,    kYellow,      kBlack};
  const int n = static_cast<int>(sizeof(kColors) / sizeof(kColors[0]));
  return kColors[((i % n) + n) % n];
}

std::vector<double> NiceTicks(double lo, double hi, int target) {
  CHECK(std::isfinite(lo) && std::isfinite(hi)) << "NiceTicks of a non-finite range";
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo <= 1e-12 * std::max(std::abs(lo), std::abs(hi))) {
    const double m = lo == 0.0 ? 1.0 : std::pow(10.0, std::floor(std::log10(std::abs(lo))));
    lo -= m;
    hi += m;
  }
  // Heckbert rounds the range first; rounding (hi - lo) / target directly
  // wastes less of the axis (0..120 s: step 20 up to 120, not 50 up to 150).
  const double step = NiceNumber((hi - lo) / std::max(1, target), true);
  const double first = std::floor(lo / step) * step;
  const double last = std::ceil(hi / step) * step;
  std::vector<double> ticks;
  for (int k = 0;; ++k) {
    double t = first + k * step;
    if (std::abs(t) < 1e-9 * step) t = 0.0;
    ticks.push_back(t);
    if (t >= last - 1e-9 * step || k > 1000) break;
  }
  return ticks;
}

std::vector<double> LogTicks(double lo, double hi) {
  CHECK(lo > 0 && hi >= lo && std::isfinite(hi)) << "LogTicks needs 0 < lo <= hi";
  const int e0 = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
  int e1 = static_cast<int>(std::ceil(std::log10(hi) - 1e-9));
  if (e1 <= e0) e1 = e0 + 1;
  std::vector<double> ticks;
  for (int e = e0; e <= e1; ++e) ticks.push_back(std::pow(10.0, e));
  return ticks;
}

std::string FormatTick(double value, double step) {
  char buf[40];
  const double a = std::abs(value);
  if (a != 0.0 && (a < 1e-3 || a >= 1e6)) {
    std::snprintf(buf, sizeof(buf), "%.3g", value);
    return buf;
  }
  int decimals = 0;
  if (step > 0.0 && std::isfinite(step)) {
    decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
    // 2.5-style steps need one more digit.
    const double scaled = step * std::pow(10.0, decimals);
    if (std::abs(scaled - std::round(scaled)) > 1e-6) ++decimals;
  }
  std::snprintf(buf, sizeof(buf), "%.*f", std::min(decimals, 8), value);
  std::string s = buf;
  if (s == "-0" || s.rfind("-0.", 0) == 0) {
    bool all_zero = s.find_first_not_of("-0.") == std::string::npos;
    if (all_zero) s = s.substr(1);
  }
  return s;
}

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\t' || c == '\n') out += c;
    }
  }
  return out;
}

// ---- Plot ---------------------------------------------------------------------

Plot::Plot(std::string title, int width_px, int height_px)
    : title_(std::move(title)), width_px_(width_px), height_px_(height_px) {}

void Plot::AddLine(std::vector<double> xs, std::vector<double> ys, const LineStyle& style,
                   const std::string& label) {
  CHECK_EQ(xs.size(), ys.size());
  Element e{Kind::kLine, std::move(xs), std::move(ys), {}, {}, style, 0.0, label};
  elements_.push_back(std::move(e));
}

void Plot::AddDots(std::vector<double> xs, std::vector<double> ys, const std::string& color,
                   double radius_px, const std::string& label, double opacity) {
  CHECK_EQ(xs.size(), ys.size());
  LineStyle s;
  s.color = color;
  s.opacity = opacity;
  Element e{Kind::kDots, std::move(xs), std::move(ys), {}, {}, s, radius_px, label};
  elements_.push_back(std::move(e));
}

void Plot::AddBand(std::vector<double> xs, std::vector<double> lo, std::vector<double> hi,
                   const std::string& color, double opacity, const std::string& label) {
  CHECK_EQ(xs.size(), lo.size());
  CHECK_EQ(xs.size(), hi.size());
  LineStyle s;
  s.color = color;
  s.opacity = opacity;
  Element e{Kind::kBand, std::move(xs), std::move(hi), std::move(lo), {}, s, 0.0, label};
  elements_.push_back(std::move(e));
}

void Plot::AddXSpans(std::vector<std::pair<double, double>> spans, const std::string& color,
                     double opacity, const std::string& label) {
  LineStyle s;
  s.color = color;
  s.opacity = opacity;
  Element e{Kind::kSpans, {}, {}, {}, std::move(spans), s, 0.0, label};
  elements_.push_back(std::move(e));
}

void Plot::AddHLine(double y, const LineStyle& style, const std::string& label) {
  Element e{Kind::kHLine, {}, {y}, {}, {}, style, 0.0, label};
  elements_.push_back(std::move(e));
}

void Plot::AddText(double x, double y, const std::string& text, const std::string& color) {
  LineStyle s;
  s.color = color;
  Element e{Kind::kText, {x}, {y}, {}, {}, s, 0.0, text};
  elements_.push_back(std::move(e));
}

bool Plot::HasData() const {
  for (const Element& e : elements_) {
    if (e.kind == Kind::kLine || e.kind == Kind::kDots || e.kind == Kind::kBand) {
      for (size_t i = 0; i < e.xs.size(); ++i) {
        if (std::isfinite(e.xs[i]) && std::isfinite(e.ys[i])) return true;
      }
    }
  }
  return false;
}

Plot::Ranges Plot::ComputeRanges() const {
  double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
  auto take = [](double v, bool log, double* lo, double* hi) {
    if (!std::isfinite(v) || (log && !(v > 0.0))) return;
    *lo = std::min(*lo, v);
    *hi = std::max(*hi, v);
  };
  for (const Element& e : elements_) {
    if (e.kind == Kind::kSpans) continue;
    if (e.kind == Kind::kHLine) {
      take(e.ys[0], y_.log, &ylo, &yhi);
      continue;
    }
    for (size_t i = 0; i < e.xs.size(); ++i) {
      const bool xok = std::isfinite(e.xs[i]) && (!x_.log || e.xs[i] > 0);
      if (!xok) continue;
      const bool yok = std::isfinite(e.ys[i]) && (!y_.log || e.ys[i] > 0);
      const bool lok = e.kind == Kind::kBand && std::isfinite(e.lo[i]) &&
                       (!y_.log || e.lo[i] > 0);
      if (!yok && !lok) continue;
      take(e.xs[i], x_.log, &xlo, &xhi);
      if (yok) take(e.ys[i], y_.log, &ylo, &yhi);
      if (lok) take(e.lo[i], y_.log, &ylo, &yhi);
    }
  }
  if (!(xlo <= xhi)) xlo = x_.log ? 1 : 0, xhi = x_.log ? 10 : 1;
  if (!(ylo <= yhi)) ylo = y_.log ? 1 : 0, yhi = y_.log ? 10 : 1;
  if (x_.include_zero && !x_.log) xlo = std::min(xlo, 0.0), xhi = std::max(xhi, 0.0);
  if (y_.include_zero && !y_.log) ylo = std::min(ylo, 0.0), yhi = std::max(yhi, 0.0);
  if (std::isfinite(x_.min)) xlo = x_.min;
  if (std::isfinite(x_.max)) xhi = x_.max;
  if (std::isfinite(y_.min)) ylo = y_.min;
  if (std::isfinite(y_.max)) yhi = y_.max;

  Ranges r;
  const double pw = width_px_ - kMarginLeft - kMarginRight;
  auto finish = [](const AxisSpec& a, double lo, double hi, bool fixed_lo, bool fixed_hi,
                   double* r0, double* r1, std::vector<double>* ticks) {
    if (a.log) {
      const std::vector<double> t = LogTicks(lo, hi);
      *r0 = fixed_lo ? lo : t.front();
      *r1 = fixed_hi ? hi : t.back();
      for (double v : t) {
        if (v >= *r0 * (1 - 1e-9) && v <= *r1 * (1 + 1e-9)) ticks->push_back(v);
      }
      return;
    }
    const std::vector<double> t = NiceTicks(lo, hi);
    *r0 = fixed_lo ? lo : t.front();
    *r1 = fixed_hi ? hi : t.back();
    if (!(*r1 > *r0)) *r1 = *r0 + 1.0;
    const double step = t.size() > 1 ? t[1] - t[0] : 1.0;
    for (double v : t) {
      if (v >= *r0 - 1e-9 * step && v <= *r1 + 1e-9 * step) ticks->push_back(v);
    }
  };
  if (equal_aspect_ && !x_.log && !y_.log) {
    // Equal metres per pixel: widen the smaller range about its centre,
    // then put ticks inside without widening again.
    if (xhi - xlo < 1e-9) xlo -= 1, xhi += 1;
    if (yhi - ylo < 1e-9) ylo -= 1, yhi += 1;
    const double plot_h = PlotHeightPx();
    const double pad = 0.04;
    double sx = (xhi - xlo) * (1 + 2 * pad) / pw, sy = (yhi - ylo) * (1 + 2 * pad) / plot_h;
    const double s = std::max(sx, sy);
    const double cx = 0.5 * (xlo + xhi), cy = 0.5 * (ylo + yhi);
    r.x0 = cx - 0.5 * s * pw;
    r.x1 = cx + 0.5 * s * pw;
    r.y0 = cy - 0.5 * s * plot_h;
    r.y1 = cy + 0.5 * s * plot_h;
    for (double v : NiceTicks(r.x0, r.x1, 7)) {
      if (v >= r.x0 && v <= r.x1) r.xticks.push_back(v);
    }
    for (double v : NiceTicks(r.y0, r.y1, 5)) {
      if (v >= r.y0 && v <= r.y1) r.yticks.push_back(v);
    }
    return r;
  }
  finish(x_, xlo, xhi, std::isfinite(x_.min), std::isfinite(x_.max), &r.x0, &r.x1, &r.xticks);
  finish(y_, ylo, yhi, std::isfinite(y_.min), std::isfinite(y_.max), &r.y0, &r.y1, &r.yticks);
  return r;
}

std::pair<double, double> Plot::XRange() const {
  const Ranges r = ComputeRanges();
  return {r.x0, r.x1};
}

std::pair<double, double> Plot::YRange() const {
  const Ranges r = ComputeRanges();
  return {r.y0, r.y1};
}

std::vector<LegendItem> Plot::Legend() const {
  std::vector<LegendItem> legend;
  for (const Element& e : elements_) {
    if (e.label.empty() || e.kind == Kind::kText) continue;
    const char kind = e.kind == Kind::kDots                                ? 'd'
                      : (e.kind == Kind::kBand || e.kind == Kind::kSpans) ? 'r'
                                                                           : 'l';
    legend.push_back({e.label, e.style.color, e.style.dash, kind, e.style.opacity,
                      e.style.width_px});
  }
  return legend;
}

int Plot::LegendRowCount() const {
  return LegendRows(Legend(), width_px_ - kMarginLeft - kMarginRight);
}

double Plot::PlotHeightPx() const {
  // Total height height_px_ + legend rows; the plot area is that minus the
  // title, the legend, 6 px of gap and 40 px for the x axis.
  return height_px_ - kTitleHeight - 6 - 40;
}

std::string Plot::Svg(const std::string& id) const {
  const std::vector<LegendItem> legend = Legend();
  const double legend_w = width_px_ - kMarginLeft - kMarginRight;
  const int legend_rows = LegendRowCount();
  const double pl = kMarginLeft, pr = width_px_ - kMarginRight;
  const double pt = kTitleHeight + legend_rows * kLegendRow + 6;
  const int height = height_px_ + legend_rows * kLegendRow;
  const double pb = height - 40;
  const Ranges r = ComputeRanges();
  auto tx = [&](double v) {
    const double f = x_.log ? (std::log10(v) - std::log10(r.x0)) /
                                  (std::log10(r.x1) - std::log10(r.x0))
                            : (v - r.x0) / (r.x1 - r.x0);
    return pl + f * (pr - pl);
  };
  auto ty = [&](double v) {
    const double f = y_.log ? (std::log10(v) - std::log10(r.y0)) /
                                  (std::log10(r.y1) - std::log10(r.y0))
                            : (v - r.y0) / (r.y1 - r.y0);
    return pb - f * (pb - pt);
  };
  auto okx = [&](double v) { return std::isfinite(v) && (!x_.log || v > 0); };
  auto oky = [&](double v) { return std::isfinite(v) && (!y_.log || v > 0); };

  std::string s;
  s += SvgOpen("bn-plot", id, width_px_, height,
               " data-x-min=\"" + Attr(r.x0) + "\" data-x-max=\"" + Attr(r.x1) +
                   "\" data-y-min=\"" + Attr(r.y0) + "\" data-y-max=\"" + Attr(r.y1) + "\"",
               title_, legend, pl, legend_w);
  s += "<defs><clipPath id=\"" + id + "-clip\"><rect x=\"" + Num(pl) + "\" y=\"" + Num(pt) +
       "\" width=\"" + Num(pr - pl) + "\" height=\"" + Num(pb - pt) +
       "\"/></clipPath></defs>";
  // Grid and ticks.
  s += "<g class=\"bn-axes\" stroke=\"#e4e4e4\">";
  const double xstep = r.xticks.size() > 1 ? r.xticks[1] - r.xticks[0] : 1.0;
  const double ystep = r.yticks.size() > 1 ? r.yticks[1] - r.yticks[0] : 1.0;
  for (double v : r.xticks) {
    s += "<line x1=\"" + Num(tx(v)) + "\" y1=\"" + Num(pt) + "\" x2=\"" + Num(tx(v)) +
         "\" y2=\"" + Num(pb) + "\"/>";
  }
  for (double v : r.yticks) {
    s += "<line x1=\"" + Num(pl) + "\" y1=\"" + Num(ty(v)) + "\" x2=\"" + Num(pr) +
         "\" y2=\"" + Num(ty(v)) + "\"/>";
  }
  s += "</g>";
  auto tick_label = [](double v, double step, bool log) {
    if (!log) return XmlEscape(FormatTick(v, step));
    const int e = static_cast<int>(std::lround(std::log10(v)));
    return std::string("10<tspan dy=\"-5\" font-size=\"8\">") + std::to_string(e) +
           "</tspan>";
  };
  s += "<g class=\"bn-ticks\" fill=\"#333333\">";
  for (double v : r.xticks) {
    s += "<text x=\"" + Num(tx(v)) + "\" y=\"" + Num(pb + 14) +
         "\" text-anchor=\"middle\">" + tick_label(v, xstep, x_.log) + "</text>";
  }
  for (double v : r.yticks) {
    s += "<text x=\"" + Num(pl - 5) + "\" y=\"" + Num(ty(v) + 4) +
         "\" text-anchor=\"end\">" + tick_label(v, ystep, y_.log) + "</text>";
  }
  s += "</g>";
  // Minor ticks of log axes (2..9 per decade).
  auto minor = [&](bool on_x) {
    const bool log = on_x ? x_.log : y_.log;
    const std::vector<double>& t = on_x ? r.xticks : r.yticks;
    if (!log || t.empty()) return;
    const double a = on_x ? r.x0 : r.y0, b = on_x ? r.x1 : r.y1;
    for (double d = t.front() / 10; d <= b; d *= 10) {
      for (int k = 2; k <= 9; ++k) {
        const double v = d * k;
        if (v < a || v > b) continue;
        if (on_x) {
          s += "<line x1=\"" + Num(tx(v)) + "\" y1=\"" + Num(pb) + "\" x2=\"" + Num(tx(v)) +
               "\" y2=\"" + Num(pb - 4) + "\" stroke=\"#666666\"/>";
        } else {
          s += "<line x1=\"" + Num(pl) + "\" y1=\"" + Num(ty(v)) + "\" x2=\"" + Num(pl + 4) +
               "\" y2=\"" + Num(ty(v)) + "\" stroke=\"#666666\"/>";
        }
      }
    }
  };
  minor(true);
  minor(false);
  // Data.
  s += "<g class=\"bn-data\" clip-path=\"url(#" + id + "-clip)\">";
  for (const Element& e : elements_) {
    switch (e.kind) {
      case Kind::kSpans: {
        for (const auto& [a, b] : e.spans) {
          if (!okx(a) || !okx(b)) continue;
          const double x0 = std::clamp(tx(std::min(a, b)), pl, pr);
          const double x1 = std::clamp(tx(std::max(a, b)), pl, pr);
          if (x1 <= x0) continue;
          s += "<rect class=\"bn-span\" x=\"" + Num(x0) + "\" y=\"" + Num(pt) + "\" width=\"" +
               Num(std::max(x1 - x0, 1.0)) + "\" height=\"" + Num(pb - pt) + "\" fill=\"" +
               e.style.color + "\" fill-opacity=\"" + Num(e.style.opacity) + "\"/>";
        }
        break;
      }
      case Kind::kHLine: {
        if (!oky(e.ys[0])) break;
        const double y = ty(e.ys[0]);
        s += "<line class=\"bn-hline\" x1=\"" + Num(pl) + "\" y1=\"" + Num(y) + "\" x2=\"" +
             Num(pr) + "\" y2=\"" + Num(y) + "\" stroke=\"" + e.style.color +
             "\" stroke-width=\"" + Num(e.style.width_px) + "\"" +
             (e.style.dash.empty() ? "" : " stroke-dasharray=\"" + e.style.dash + "\"") + "/>";
        break;
      }
      case Kind::kText: {
        if (!okx(e.xs[0]) || !oky(e.ys[0])) break;
        s += "<text x=\"" + Num(tx(e.xs[0]) + 4) + "\" y=\"" + Num(ty(e.ys[0]) - 4) +
             "\" fill=\"" + e.style.color + "\" font-weight=\"bold\">" + XmlEscape(e.label) +
             "</text>";
        break;
      }
      case Kind::kDots: {
        std::string d;
        std::unordered_set<int64_t> cells;
        size_t drawn = 0;
        for (size_t i = 0; i < e.xs.size(); ++i) {
          if (!okx(e.xs[i]) || !oky(e.ys[i])) continue;
          const double px = std::clamp(tx(e.xs[i]), -kPixelClamp, kPixelClamp);
          const double py = std::clamp(ty(e.ys[i]), -kPixelClamp, kPixelClamp);
          const int64_t key = (static_cast<int64_t>(std::floor(px * 2)) << 32) ^
                              static_cast<int64_t>(std::floor(py * 2) + 1e5);
          if (!cells.insert(key).second) continue;
          d += "M" + Num(px) + " " + Num(py) + "h0";
          ++drawn;
        }
        if (drawn == 0) break;
        s += "<path class=\"bn-dots\" data-n=\"" + std::to_string(drawn) + "\" d=\"" + d +
             "\" stroke=\"" + e.style.color + "\" stroke-width=\"" + Num(2 * e.radius_px) +
             "\" stroke-linecap=\"round\" stroke-opacity=\"" + Num(e.style.opacity) +
             "\" fill=\"none\"/>";
        break;
      }
      case Kind::kLine:
      case Kind::kBand: {
        const bool band = e.kind == Kind::kBand;
        const size_t n = e.xs.size();
        std::vector<double> px(n), py(n), pl_lo(n);
        std::vector<bool> ok(n);
        for (size_t i = 0; i < n; ++i) {
          ok[i] = okx(e.xs[i]) && oky(e.ys[i]) && (!band || oky(e.lo[i]));
          if (!ok[i]) continue;
          px[i] = std::clamp(tx(e.xs[i]), -kPixelClamp, kPixelClamp);
          py[i] = std::clamp(ty(e.ys[i]), -kPixelClamp, kPixelClamp);
          if (band) pl_lo[i] = std::clamp(ty(e.lo[i]), -kPixelClamp, kPixelClamp);
        }
        size_t i = 0;
        while (i < n) {
          while (i < n && !ok[i]) ++i;
          const size_t begin = i;
          bool monotone = true;
          while (i < n && ok[i]) {
            if (i > begin && px[i] < px[i - 1]) monotone = false;
            ++i;
          }
          const size_t end = i;
          if (end - begin < 2) continue;
          if (band) {
            // Per pixel column the outer envelope.
            std::vector<double> cx, chi, clo;
            for (size_t k = begin; k < end; ++k) {
              if (!cx.empty() && std::floor(px[k]) == std::floor(cx.back())) {
                chi.back() = std::min(chi.back(), py[k]);   // pixel y grows down
                clo.back() = std::max(clo.back(), pl_lo[k]);
              } else {
                cx.push_back(px[k]);
                chi.push_back(py[k]);
                clo.push_back(pl_lo[k]);
              }
            }
            std::string d = "M" + Num(cx[0]) + " " + Num(chi[0]);
            for (size_t k = 1; k < cx.size(); ++k) d += "L" + Num(cx[k]) + " " + Num(chi[k]);
            for (size_t k = cx.size(); k-- > 0;) d += "L" + Num(cx[k]) + " " + Num(clo[k]);
            s += "<path class=\"bn-band\" d=\"" + d + "Z\" fill=\"" + e.style.color +
                 "\" fill-opacity=\"" + Num(e.style.opacity) + "\" stroke=\"none\"/>";
            continue;
          }
          const std::vector<size_t> keep = monotone ? ThinMonotone(px, py, begin, end)
                                                    : ThinPath(px, py, begin, end);
          std::string pts;
          for (size_t k : keep) {
            if (!pts.empty()) pts += ' ';
            pts += Num(px[k]) + "," + Num(py[k]);
          }
          s += "<polyline class=\"bn-line\" points=\"" + pts + "\" fill=\"none\" stroke=\"" +
               e.style.color + "\" stroke-width=\"" + Num(e.style.width_px) +
               "\" stroke-linejoin=\"round\"" +
               (e.style.opacity < 1 ? " stroke-opacity=\"" + Num(e.style.opacity) + "\"" : "") +
               (e.style.dash.empty() ? "" : " stroke-dasharray=\"" + e.style.dash + "\"") +
               "/>";
        }
        break;
      }
    }
  }
  s += "</g>";
  s += "<rect x=\"" + Num(pl) + "\" y=\"" + Num(pt) + "\" width=\"" + Num(pr - pl) +
       "\" height=\"" + Num(pb - pt) + "\" fill=\"none\" stroke=\"#444444\"/>";
  s += "<text class=\"bn-xlabel\" x=\"" + Num(0.5 * (pl + pr)) + "\" y=\"" + Num(height - 8) +
       "\" text-anchor=\"middle\">" + XmlEscape(x_.label) + "</text>";
  s += "<text class=\"bn-ylabel\" transform=\"translate(14," + Num(0.5 * (pt + pb)) +
       ") rotate(-90)\" text-anchor=\"middle\">" + XmlEscape(y_.label) + "</text>";
  s += "</svg>";
  return s;
}

// ---- BarChart -----------------------------------------------------------------

BarChart::BarChart(std::string title, std::vector<std::string> categories, int width_px,
                   int height_px)
    : title_(std::move(title)),
      categories_(std::move(categories)),
      width_px_(width_px),
      height_px_(height_px) {}

void BarChart::AddSeries(const std::string& name, const std::string& color,
                         std::vector<double> values, std::vector<double> lo,
                         std::vector<double> hi) {
  CHECK_EQ(values.size(), categories_.size());
  CHECK(lo.empty() || lo.size() == values.size());
  CHECK(hi.empty() || hi.size() == values.size());
  series_.push_back({name, color, std::move(values), std::move(lo), std::move(hi)});
}

std::pair<double, double> BarChart::YRange() const {
  double hi = 0.0;
  for (const Series& s : series_) {
    for (size_t i = 0; i < s.values.size(); ++i) {
      if (std::isfinite(s.values[i])) hi = std::max(hi, s.values[i]);
      if (!s.hi.empty() && std::isfinite(s.hi[i])) hi = std::max(hi, s.hi[i]);
    }
  }
  if (std::isfinite(y_.max)) hi = y_.max;
  if (!(hi > 0.0)) hi = 1.0;
  const std::vector<double> t = NiceTicks(0.0, hi);
  return {0.0, std::isfinite(y_.max) ? hi : t.back()};
}

std::string BarChart::Svg(const std::string& id) const {
  std::vector<LegendItem> legend;
  for (const Series& sr : series_) {
    if (!sr.name.empty()) legend.push_back({sr.name, sr.color, "", 'r', 1.0, 1.0});
  }
  const double legend_w = width_px_ - kMarginLeft - kMarginRight;
  const int legend_rows = LegendRows(legend, legend_w);
  const size_t n = std::max<size_t>(1, categories_.size());
  const double pl = kMarginLeft, pr = width_px_ - kMarginRight;
  const double group = (pr - pl) / static_cast<double>(n);
  size_t longest = 0;
  for (const std::string& c : categories_) longest = std::max(longest, c.size());
  const bool rotate = static_cast<double>(longest) * kCharWidthPx > group - 4;
  const double bottom = 40 + (rotate ? std::min(130.0, longest * kCharWidthPx * 0.6) : 0.0);
  const int height = static_cast<int>(height_px_ + legend_rows * kLegendRow + bottom - 40);
  const double pt = kTitleHeight + legend_rows * kLegendRow + 6;
  const double pb = height - bottom;
  // Plain doubles, not a structured binding: C++17 lambdas cannot capture those
  // (clang rejects it; scripts/build.sh builds with clang-14).
  const std::pair<double, double> y_range = YRange();
  const double y0 = y_range.first, y1 = y_range.second;
  auto ty = [&](double v) { return pb - (v - y0) / (y1 - y0) * (pb - pt); };
  const std::vector<double> ticks = NiceTicks(y0, y1);
  const double ystep = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;

  std::string s;
  s += SvgOpen("bn-bars", id, width_px_, height,
               " data-y-min=\"" + Attr(y0) + "\" data-y-max=\"" + Attr(y1) + "\"", title_,
               legend, pl, legend_w);
  s += "<g class=\"bn-axes\" stroke=\"#e4e4e4\">";
  for (double v : ticks) {
    if (v > y1 + 1e-9 * ystep) continue;
    s += "<line x1=\"" + Num(pl) + "\" y1=\"" + Num(ty(v)) + "\" x2=\"" + Num(pr) +
         "\" y2=\"" + Num(ty(v)) + "\"/>";
  }
  s += "</g><g class=\"bn-ticks\" fill=\"#333333\">";
  for (double v : ticks) {
    if (v > y1 + 1e-9 * ystep) continue;
    s += "<text x=\"" + Num(pl - 5) + "\" y=\"" + Num(ty(v) + 4) + "\" text-anchor=\"end\">" +
         XmlEscape(FormatTick(v, ystep)) + "</text>";
  }
  for (size_t c = 0; c < categories_.size(); ++c) {
    const double cx = pl + (c + 0.5) * group;
    if (rotate) {
      s += "<text x=\"" + Num(cx) + "\" y=\"" + Num(pb + 12) +
           "\" text-anchor=\"end\" transform=\"rotate(-35 " + Num(cx) + " " + Num(pb + 12) +
           ")\">" + XmlEscape(categories_[c]) + "</text>";
    } else {
      s += "<text x=\"" + Num(cx) + "\" y=\"" + Num(pb + 14) + "\" text-anchor=\"middle\">" +
           XmlEscape(categories_[c]) + "</text>";
    }
  }
  s += "</g><g class=\"bn-data\">";
  const double m = static_cast<double>(std::max<size_t>(1, series_.size()));
  const double bar = group * 0.8 / m;
  for (size_t k = 0; k < series_.size(); ++k) {
    const Series& sr = series_[k];
    for (size_t c = 0; c < sr.values.size(); ++c) {
      const double x = pl + c * group + group * 0.1 + k * bar;
      const double v = sr.values[c];
      if (std::isfinite(v)) {
        const double top = ty(std::clamp(v, y0, y1));
        s += "<rect class=\"bn-bar\" x=\"" + Num(x) + "\" y=\"" + Num(top) + "\" width=\"" +
             Num(std::max(bar - 1, 1.0)) + "\" height=\"" + Num(pb - top) + "\" fill=\"" +
             (series_.size() == 1 && c < bar_colors_.size() ? bar_colors_[c] : sr.color) + "\"><title>" + XmlEscape(sr.name + " " + categories_[c]) + ": " +
             XmlEscape(FormatTick(v, std::abs(v) / 1000 + 1e-12)) + "</title></rect>";
      }
      if (!sr.lo.empty() && std::isfinite(sr.lo[c]) && std::isfinite(sr.hi[c])) {
        const double xm = x + 0.5 * std::max(bar - 1, 1.0);
        const double a = ty(std::clamp(sr.lo[c], y0, y1)), b = ty(std::clamp(sr.hi[c], y0, y1));
        const double w = std::min(4.0, 0.3 * bar);
        s += "<path class=\"bn-whisker\" d=\"M" + Num(xm) + " " + Num(a) + "V" + Num(b) + "M" +
             Num(xm - w) + " " + Num(a) + "H" + Num(xm + w) + "M" + Num(xm - w) + " " + Num(b) +
             "H" + Num(xm + w) + "\" stroke=\"#222222\" stroke-width=\"1\" fill=\"none\"/>";
      }
    }
  }
  s += "</g>";
  s += "<rect x=\"" + Num(pl) + "\" y=\"" + Num(pt) + "\" width=\"" + Num(pr - pl) +
       "\" height=\"" + Num(pb - pt) + "\" fill=\"none\" stroke=\"#444444\"/>";
  s += "<text class=\"bn-ylabel\" transform=\"translate(14," + Num(0.5 * (pt + pb)) +
       ") rotate(-90)\" text-anchor=\"middle\">" + XmlEscape(y_.label) + "</text>";
  s += "</svg>";
  return s;
}

}  // namespace bridgenav::report
