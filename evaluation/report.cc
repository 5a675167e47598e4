#include "evaluation/report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/io/text_util.h"

namespace bridgenav::evaluation {
namespace {

// The Markdown tables' metric columns, in order.
constexpr Metric kTableMetrics[] = {kRmseH, kMaxH,        kEndH,
                                    kRmseV, kRmseHeading, kRecovery};

std::string Fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

// Decimals of a metric in the Markdown tables: mm for metres, 0.1 s.
int Decimals(Metric m) { return m == kRecovery ? 1 : 3; }
double Reported(Metric m, double si) { return si * MetricReportScale(m); }

std::string MetricHeader() {
  std::string h = "| # | start_s | duration_s |";
  std::string rule = "|---|---:|---:|";
  for (const Metric m : kTableMetrics) {
    h += std::string(" ") + MetricName(m) + " |";
    rule += "---:|";
  }
  return h + "\n" + rule + "\n";
}

std::string WindowColumns(const std::string& index, const TimeWindow& w, double t0) {
  return "| " + index + " | " + Fixed(w.start - t0, 1) + " | " + Fixed(w.duration(), 1) +
         " |";
}

std::string IntervalCell(const Interval& iv, Metric m, IntervalKind kind) {
  const double lo = kind == IntervalKind::kTMean ? iv.t_lo : iv.p_lo;
  const double hi = kind == IntervalKind::kTMean ? iv.t_hi : iv.p_hi;
  const int d = Decimals(m);
  return Fixed(Reported(m, iv.mean), d) + " [" + Fixed(Reported(m, lo), d) + ", " +
         Fixed(Reported(m, hi), d) + "]";
}

const char* IntervalTitle(IntervalKind kind) {
  return kind == IntervalKind::kTMean ? "95% t-interval of the mean"
                                      : "2.5% / 97.5% percentiles of the runs";
}

std::string JsonWindow(const std::string& index, const WindowMetrics& w, double t0,
                       const std::string& indent) {
  std::ostringstream o;
  o << "{\n";
  o << indent << "  \"window\": " << JsonString(index) << ",\n";
  o << indent << "  \"label\": " << JsonString(w.window.label) << ",\n";
  o << indent << "  \"start_s\": " << JsonNumber(w.window.start - t0) << ",\n";
  o << indent << "  \"end_s\": " << JsonNumber(w.window.end - t0) << ",\n";
  o << indent << "  \"duration_s\": " << JsonNumber(w.window.duration()) << ",\n";
  o << indent << "  \"epochs\": " << w.epochs << ",\n";
  o << indent << "  \"nees_epochs\": " << w.nees_epochs;
  for (int m = 0; m < kNumMetrics; ++m) {
    const auto metric = static_cast<Metric>(m);
    o << ",\n"
      << indent << "  \"" << MetricName(metric)
      << "\": " << JsonNumber(Reported(metric, w.values[m]));
  }
  o << "\n" << indent << "}";
  return o.str();
}

void CsvRow(std::ostringstream& o, const std::string& index, const WindowMetrics& w,
            double t0) {
  std::string label = w.window.label;  // the CSV has no quoting: keep it one field
  for (char& c : label) {
    if (c == ',' || c == '\n' || c == '\r' || c == '"') c = ' ';
  }
  o << index << "," << label << "," << io::FormatDouble(w.window.start - t0) << ","
    << io::FormatDouble(w.window.end - t0) << "," << io::FormatDouble(w.window.duration())
    << "," << w.epochs << "," << w.nees_epochs;
  for (int m = 0; m < kNumMetrics; ++m) {
    o << "," << io::FormatDouble(Reported(static_cast<Metric>(m), w.values[m]));
  }
  o << "\n";
}

}  // namespace

std::string JsonString(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string JsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", value);
  return buf;
}

std::string MarkdownTable(const EvaluationReport& report) {
  const double t0 = report.reference_start_t;
  std::string out = MetricHeader();
  auto row = [&](const std::string& index, const WindowMetrics& w) {
    out += WindowColumns(index, w.window, t0);
    for (const Metric m : kTableMetrics)
      out += " " + Fixed(Reported(m, w[m]), Decimals(m)) + " |";
    out += "\n";
  };
  for (size_t k = 0; k < report.outages.size(); ++k)
    row(std::to_string(k + 1), report.outages[k]);
  row("outside", report.outside);
  out += "\nAll " + std::to_string(report.all.epochs) +
         " epochs: position NEES (3-dof, ideal 3) " + Fixed(report.all[kNeesPos], 3) +
         ", inside the 95% horizontal bound " +
         (std::isfinite(report.all[kShareIn95])
              ? Fixed(100.0 * report.all[kShareIn95], 1) + "%"
              : std::string("-")) +
         " (" + std::to_string(report.all.nees_epochs) + " epochs with pos_std).\n";
  return out;
}

std::string CsvTable(const EvaluationReport& report) {
  std::ostringstream o;
  o << "window,label,start_s,end_s,duration_s,epochs,nees_epochs";
  for (int m = 0; m < kNumMetrics; ++m) o << "," << MetricName(static_cast<Metric>(m));
  o << "\n";
  const double t0 = report.reference_start_t;
  for (size_t k = 0; k < report.outages.size(); ++k) {
    CsvRow(o, std::to_string(k + 1), report.outages[k], t0);
  }
  CsvRow(o, "outside", report.outside, t0);
  CsvRow(o, "all", report.all, t0);
  return o.str();
}

std::string ErrorSeriesCsv(const Alignment& alignment, const std::vector<TimeWindow>& outages) {
  std::ostringstream o;
  o << "# bridgenav evaluate --out_errors: solution minus reference per evaluated epoch "
       "(ENU m, m/s; roll, pitch, heading deg) and the solution's 1-sigma; outage = 1-based "
       "window index, 0 outside (docs/evaluation.md)\n";
  o << "t_gps_s,t_s,outage,err_e_m,err_n_m,err_u_m,err_h_m,err_ve_mps,err_vn_mps,err_vu_mps,"
       "err_roll_deg,err_pitch_deg,err_heading_deg,std_e_m,std_n_m,std_u_m,std_ve_mps,"
       "std_vn_mps,std_vu_mps,std_roll_deg,std_pitch_deg,std_heading_deg\n";
  const auto field = [&o](double v) { o << ',' << io::FormatDouble(v); };
  const auto fields = [&field](const Eigen::Vector3d& v, double scale) {
    for (int k = 0; k < 3; ++k) field(v[k] * scale);
  };
  constexpr double kDeg = 180.0 / M_PI;
  for (const AlignedEpoch& e : alignment.epochs) {
    int outage = 0;
    for (size_t k = 0; k < outages.size() && outage == 0; ++k) {
      if (outages[k].Contains(e.t)) outage = static_cast<int>(k) + 1;
    }
    o << io::FormatDouble(e.t);
    field(e.t - alignment.reference_start_t);
    o << ',' << outage;
    fields(e.pos_error, 1.0);
    field(e.horizontal_error());
    fields(e.vel_error, 1.0);
    fields(e.att_error, kDeg);
    fields(e.pos_std, 1.0);
    fields(e.vel_std, 1.0);
    fields(e.att_std, kDeg);
    o << '\n';
  }
  return o.str();
}

std::string Json(const EvaluationReport& report) {
  const double t0 = report.reference_start_t;
  std::ostringstream o;
  o << "{\n  \"reference_start_gps_s\": " << JsonNumber(t0) << ",\n";
  o << "  \"alignment\": {\"solution_epochs\": " << report.solution_epochs
    << ", \"outside_reference\": " << report.outside_reference
    << ", \"thinned\": " << report.thinned
    << ", \"skipped_reference_gap\": " << report.skipped_reference_gap << "},\n";
  o << "  \"outages\": [";
  for (size_t k = 0; k < report.outages.size(); ++k) {
    o << (k ? ",\n    " : "\n    ")
      << JsonWindow(std::to_string(k + 1), report.outages[k], t0, "    ");
  }
  o << (report.outages.empty() ? "],\n" : "\n  ],\n");
  o << "  \"outside\": " << JsonWindow("outside", report.outside, t0, "  ") << ",\n";
  o << "  \"all\": " << JsonWindow("all", report.all, t0, "  ") << "\n}\n";
  return o.str();
}

StatusOr<std::string> ComparisonMarkdown(const std::vector<NamedReport>& reports) {
  if (reports.empty()) return Status::Error("comparison: no reports");
  const EvaluationReport& first = reports.front().report;
  std::string header = "| # | start_s | duration_s |", rule = "|---|---:|---:|";
  for (const NamedReport& r : reports) {
    if (r.report.outages.size() != first.outages.size()) {
      return Status::Error("comparison: '" + r.name + "' has " +
                           std::to_string(r.report.outages.size()) + " outages, '" +
                           reports.front().name + "' " +
                           std::to_string(first.outages.size()));
    }
    header += " " + r.name + " |";
    rule += "---:|";
  }
  std::string out =
      "Horizontal error rmse_h_m / max_h_m per outage\n\n" + header + "\n" + rule + "\n";
  for (size_t k = 0; k <= first.outages.size(); ++k) {
    const bool is_outside = k == first.outages.size();
    const WindowMetrics& w = is_outside ? first.outside : first.outages[k];
    out += WindowColumns(is_outside ? "outside" : std::to_string(k + 1), w.window,
                         first.reference_start_t);
    for (const NamedReport& r : reports) {
      const WindowMetrics& m = is_outside ? r.report.outside : r.report.outages[k];
      out += " " + Fixed(m[kRmseH], 2) + " / " + Fixed(m[kMaxH], 2) + " |";
    }
    out += "\n";
  }
  return out;
}

std::string MonteCarloMarkdown(const MonteCarloSummary& summary, IntervalKind kind) {
  std::string out = "Mean over " + std::to_string(summary.runs) + " runs [" +
                    IntervalTitle(kind) + "]\n\n" + MetricHeader();
  auto row = [&](const std::string& index, const WindowSummary& w) {
    out += WindowColumns(index, w.window, summary.reference_start_t);
    for (const Metric m : kTableMetrics)
      out += " " + IntervalCell(w.metrics[m], m, kind) + " |";
    out += "\n";
  };
  for (size_t k = 0; k < summary.outages.size(); ++k) {
    row(std::to_string(k + 1), summary.outages[k]);
  }
  row("outside", summary.outside);
  return out;
}

StatusOr<std::string> MonteCarloComparisonMarkdown(
    const std::vector<NamedSummary>& summaries, IntervalKind kind) {
  if (summaries.empty()) return Status::Error("comparison: no summaries");
  const MonteCarloSummary& first = summaries.front().summary;
  std::string header = "| # | start_s | duration_s |", rule = "|---|---:|---:|";
  for (const NamedSummary& s : summaries) {
    if (s.summary.outages.size() != first.outages.size()) {
      return Status::Error("comparison: '" + s.name + "' has " +
                           std::to_string(s.summary.outages.size()) + " outages, '" +
                           summaries.front().name + "' " +
                           std::to_string(first.outages.size()));
    }
    header += " " + s.name + " (" + std::to_string(s.summary.runs) + " runs) |";
    rule += "---:|";
  }
  std::string out =
      std::string("Horizontal error rmse_h_m / max_h_m per outage, mean [") +
      IntervalTitle(kind) + "]\n\n" + header + "\n" + rule + "\n";
  for (size_t k = 0; k <= first.outages.size(); ++k) {
    const bool is_outside = k == first.outages.size();
    const WindowSummary& w = is_outside ? first.outside : first.outages[k];
    out += WindowColumns(is_outside ? "outside" : std::to_string(k + 1), w.window,
                         first.reference_start_t);
    for (const NamedSummary& s : summaries) {
      const WindowSummary& m = is_outside ? s.summary.outside : s.summary.outages[k];
      out += " " + IntervalCell(m.metrics[kRmseH], kRmseH, kind) + " / " +
             IntervalCell(m.metrics[kMaxH], kMaxH, kind) + " |";
    }
    out += "\n";
  }
  return out;
}

}  // namespace bridgenav::evaluation
