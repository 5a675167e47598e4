#include "evaluation/comparison.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <sstream>

#include "core/io/text_util.h"

namespace bridgenav::evaluation {
namespace {

// The value of `metric` in row `row` of a run (outages, mean, outside).
double RowValue(const EvaluationReport& r, size_t row, Metric metric) {
  if (row < r.outages.size()) return r.outages[row][metric];
  if (row == r.outages.size()) return MeanOverOutages(r, metric);
  return r.outside[metric];
}

std::string RowName(const ComparisonSummary& s, size_t row) {
  if (row < s.outages.size()) return std::to_string(row + 1);
  return row == s.mean_row() ? "mean_outages" : "outside";
}

// Text without the CSV's separators (the CSV has no quoting).
std::string CsvField(std::string text) {
  for (char& c : text) {
    if (c == ',' || c == '\n' || c == '\r' || c == '"') c = ' ';
  }
  return text;
}

// Metres in a table cell: 2 decimals below 100 m, 1 below 1000 m, else 0.
std::string Metres(double v) {
  if (!std::isfinite(v)) return "-";
  const double a = std::abs(v);
  return io::FormatFixed(v, a < 100.0 ? 2 : (a < 1000.0 ? 1 : 0));
}

std::string Percent(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%+.0f%%", 100.0 * v);
  return buf;
}

std::string Cell(const Interval& iv, IntervalKind kind, std::string (*format)(double)) {
  if (iv.n == 0) return "-";
  const double lo = kind == IntervalKind::kTMean ? iv.t_lo : iv.p_lo;
  const double hi = kind == IntervalKind::kTMean ? iv.t_hi : iv.p_hi;
  std::string out = format(iv.mean);
  if (std::isfinite(lo) && std::isfinite(hi))
    out += " [" + format(lo) + ", " + format(hi) + "]";
  return out;
}

const char* IntervalName(IntervalKind kind) {
  return kind == IntervalKind::kTMean ? "95% t-interval of the mean"
                                      : "2.5% / 97.5% percentiles of the seeds";
}

}  // namespace

double MeanOverOutages(const EvaluationReport& report, Metric metric) {
  if (report.outages.empty()) return kNaN;
  double sum = 0.0;
  for (const WindowMetrics& w : report.outages) sum += w[metric];  // NaN propagates
  return sum / static_cast<double>(report.outages.size());
}

StatusOr<ComparisonSummary> SummarizeComparison(
    const std::vector<SolutionRuns>& solutions, const std::string& baseline,
    const std::vector<int>& seeds) {
  ComparisonSummary out;
  out.baseline = baseline;
  if (solutions.empty()) return out;
  out.seeds = static_cast<int>(solutions.front().runs.size());
  const SolutionRuns* base = nullptr;
  const EvaluationReport* first_ok = nullptr;
  for (const SolutionRuns& s : solutions) {
    if (static_cast<int>(s.runs.size()) != out.seeds) {
      return Status::Error("comparison: '" + s.name + "' has " +
                           std::to_string(s.runs.size()) + " runs, '" +
                           solutions.front().name + "' " + std::to_string(out.seeds));
    }
    if (s.name == baseline && !base) base = &s;
    for (const SolutionRun& r : s.runs) {
      if (!r.ok) continue;
      if (!first_ok) first_ok = &r.report;
      if (r.report.outages.size() != first_ok->outages.size()) {
        return Status::Error("comparison: '" + s.name + "' has a run with " +
                             std::to_string(r.report.outages.size()) +
                             " outages, another " +
                             std::to_string(first_ok->outages.size()));
      }
    }
  }
  out.baseline_found = base != nullptr;
  if (first_ok) {
    out.reference_start_t = first_ok->reference_start_t;
    for (const WindowMetrics& w : first_ok->outages) out.outages.push_back(w.window);
  }
  const size_t num_rows = out.outages.size() + 2;
  for (const SolutionRuns& s : solutions) {
    SolutionSummary sum;
    sum.name = s.name;
    sum.runs = out.seeds;
    std::vector<EvaluationReport> ok_reports;
    for (int i = 0; i < out.seeds; ++i) {
      const SolutionRun& r = s.runs[i];
      if (r.ok) {
        ok_reports.push_back(r.report);
      } else {
        if (sum.failed++ == 0) {
          sum.first_error =
              (static_cast<size_t>(i) < seeds.size() ? "seed " + std::to_string(seeds[i])
                                                     : "run " + std::to_string(i + 1)) +
              ": " + r.error;
        }
      }
    }
    if (!ok_reports.empty()) {
      BRIDGENAV_ASSIGN_OR_RETURN(sum.summary, Summarize(ok_reports));
    }
    sum.rows.resize(num_rows);
    for (size_t row = 0; row < num_rows; ++row) {
      for (size_t k = 0; k < kComparisonMetrics.size(); ++k) {
        const Metric m = kComparisonMetrics[k];
        ComparisonCell& cell = sum.rows[row][k];
        std::vector<double> values, improvements;
        double sum_a = 0.0, sum_b = 0.0;
        for (int i = 0; i < out.seeds; ++i) {
          if (!s.runs[i].ok) continue;
          const double a = RowValue(s.runs[i].report, row, m) * MetricReportScale(m);
          values.push_back(a);
          if (!base || !base->runs[i].ok) continue;
          const double b = RowValue(base->runs[i].report, row, m) * MetricReportScale(m);
          if (!std::isfinite(a) || !std::isfinite(b) || !(b > 0.0)) continue;
          improvements.push_back(1.0 - a / b);
          sum_a += a;
          sum_b += b;
        }
        cell.value = SummarizeValues(values);
        cell.improvement = SummarizeValues(improvements);
        if (!improvements.empty()) cell.improvement_of_means = 1.0 - sum_a / sum_b;
      }
    }
    out.solutions.push_back(std::move(sum));
  }
  return out;
}

std::string ComparisonMarkdown(const ComparisonSummary& s, const std::string& title,
                               IntervalKind kind) {
  const double t0 = s.reference_start_t;
  std::string header = "| solution |", rule = "|---|";
  for (size_t k = 0; k < s.outages.size(); ++k) {
    header += " #" + std::to_string(k + 1) + " (" +
              io::FormatFixed(s.outages[k].duration(), 0) + " s) |";
    rule += "---:|";
  }
  header += " mean of outages | outside |\n";
  rule += "---:|---:|\n";
  auto failed_all = [](const SolutionSummary& x) { return x.failed == x.runs; };
  auto failed_text = [](const SolutionSummary& x) {
    return "failed (" + std::to_string(x.failed) + "/" + std::to_string(x.runs) + ")";
  };
  auto table = [&](const std::string& heading, size_t metric_index, bool improvement) {
    std::string t = heading + "\n\n" + header + rule;
    for (const SolutionSummary& x : s.solutions) {
      std::string name = x.name;
      if (x.failed > 0 && !failed_all(x)) name += " (" + failed_text(x) + ")";
      t += "| " + name + " |";
      for (size_t row = 0; row < x.rows.size(); ++row) {
        const ComparisonCell& c = x.rows[row][metric_index];
        std::string cell;
        if (failed_all(x)) {
          cell = failed_text(x);
        } else if (improvement) {
          cell = x.name == s.baseline ? "baseline" : Cell(c.improvement, kind, Percent);
        } else {
          cell = Cell(c.value, kind, Metres);
        }
        t += " " + cell + " |";
      }
      t += "\n";
    }
    return t + "\n";
  };
  std::string out = "## " + title + "\n\n";
  out += std::to_string(s.seeds) + (s.seeds == 1 ? " seed" : " seeds") +
         "; cells: mean [" + IntervalName(kind) +
         "] over the seeds where the solution ran. Outages";
  for (size_t k = 0; k < s.outages.size(); ++k) {
    out += (k ? ", #" : " #") + std::to_string(k + 1) + " " +
           io::FormatFixed(s.outages[k].start - t0, 1) + "-" +
           io::FormatFixed(s.outages[k].end - t0, 1) + " s";
  }
  out += s.outages.empty() ? " none.\n\n" : " after the first reference epoch.\n\n";
  out += table("### Horizontal RMSE per outage [m]", 0, false);
  out += table("### Maximum horizontal error per outage [m]", 1, false);
  const SolutionSummary* base = nullptr;
  for (const SolutionSummary& x : s.solutions) {
    if (x.name == s.baseline) base = &x;
  }
  if (base && failed_all(*base)) {
    out +=
        "No improvement table: the baseline " + s.baseline + " failed on every seed.\n\n";
  } else if (base) {
    out += table("### Improvement of the horizontal RMSE over " + s.baseline +
                     " [%] (1 - RMSE / RMSE_" + s.baseline +
                     ", paired by seed; positive = lower error)",
                 0, true);
  } else if (!s.baseline.empty()) {
    out += "No improvement table: the baseline " + s.baseline +
           " is not among the solutions.\n\n";
  }
  // One line per distinct (count, first message), naming every solution
  // that shares it, in table order.
  std::vector<std::pair<std::string, std::string>> failures;  // (names, rest)
  for (const SolutionSummary& x : s.solutions) {
    if (x.failed == 0) continue;
    const std::string rest = ": failed on " + std::to_string(x.failed) + " of " +
                             std::to_string(x.runs) + " seeds; first: " + x.first_error;
    auto same = std::find_if(failures.begin(), failures.end(),
                             [&rest](const auto& f) { return f.second == rest; });
    if (same == failures.end()) {
      failures.emplace_back(x.name, rest);
    } else {
      same->first += ", " + x.name;
    }
  }
  if (!failures.empty()) {
    out += "Failed runs (not averaged):\n\n";
    for (const auto& [names, rest] : failures) out += "- " + names + rest + "\n";
    out += "\n";
  }
  return out;
}

std::string ComparisonCsv(const ComparisonSummary& s) {
  std::ostringstream o;
  o << "solution,window,start_s,duration_s,metric,runs,failed,n,mean,t_lo,t_hi,p_lo,p_hi,"
       "improvement_n,improvement_mean,improvement_t_lo,improvement_t_hi,improvement_p_"
       "lo,"
       "improvement_p_hi,improvement_of_means\n";
  auto f = [](double v) { return io::FormatDouble(v); };
  for (const SolutionSummary& x : s.solutions) {
    for (size_t row = 0; row < x.rows.size(); ++row) {
      const bool is_outage = row < s.outages.size();
      for (size_t k = 0; k < kComparisonMetrics.size(); ++k) {
        const ComparisonCell& c = x.rows[row][k];
        const Interval& v = c.value;
        const Interval& d = c.improvement;
        o << CsvField(x.name) << "," << RowName(s, row) << ","
          << (is_outage ? f(s.outages[row].start - s.reference_start_t) : "") << ","
          << (is_outage ? f(s.outages[row].duration()) : "") << ","
          << MetricName(kComparisonMetrics[k]) << "," << x.runs << "," << x.failed << ","
          << v.n << "," << f(v.mean) << "," << f(v.t_lo) << "," << f(v.t_hi) << ","
          << f(v.p_lo) << "," << f(v.p_hi) << "," << d.n << "," << f(d.mean) << ","
          << f(d.t_lo) << "," << f(d.t_hi) << "," << f(d.p_lo) << "," << f(d.p_hi) << ","
          << f(c.improvement_of_means) << "\n";
      }
    }
  }
  return o.str();
}

std::string RunsCsv(const std::vector<SolutionRuns>& solutions,
                    const std::vector<int>& seeds) {
  constexpr Metric kColumns[] = {kRmseH, kMaxH, kEndH, kRmseV, kRmseHeading, kRecovery};
  std::ostringstream o;
  o << "seed,solution,status,error,window";
  for (const Metric m : kColumns) o << "," << MetricName(m);
  o << "\n";
  for (const SolutionRuns& s : solutions) {
    for (size_t i = 0; i < s.runs.size(); ++i) {
      const std::string seed = i < seeds.size() ? std::to_string(seeds[i]) : "";
      const SolutionRun& r = s.runs[i];
      if (!r.ok) {
        o << seed << "," << CsvField(s.name) << ",failed," << CsvField(r.error) << ",";
        for (size_t c = 0; c < std::size(kColumns); ++c) o << ",";
        o << "\n";
        continue;
      }
      const size_t n = r.report.outages.size();
      for (size_t row = 0; row < n + 2; ++row) {
        o << seed << "," << CsvField(s.name) << ",ok,,"
          << (row < n ? std::to_string(row + 1)
                      : (row == n ? "mean_outages" : "outside"));
        for (const Metric m : kColumns) {
          o << "," << io::FormatDouble(RowValue(r.report, row, m) * MetricReportScale(m));
        }
        o << "\n";
      }
    }
  }
  return o.str();
}

std::string ComparisonJson(const ComparisonSummary& s, const std::string& extra) {
  auto interval = [](const Interval& v) {
    return "{\"n\": " + std::to_string(v.n) + ", \"mean\": " + JsonNumber(v.mean) +
           ", \"t_lo\": " + JsonNumber(v.t_lo) + ", \"t_hi\": " + JsonNumber(v.t_hi) +
           ", \"p_lo\": " + JsonNumber(v.p_lo) + ", \"p_hi\": " + JsonNumber(v.p_hi) +
           "}";
  };
  std::ostringstream o;
  o << "{\n";
  if (!extra.empty()) o << "  " << extra << ",\n";
  o << "  \"seeds\": " << s.seeds << ",\n  \"baseline\": " << JsonString(s.baseline)
    << ",\n  \"baseline_found\": " << (s.baseline_found ? "true" : "false")
    << ",\n  \"interval\": \"mean, t: 95% t-interval of the mean, p: 2.5/97.5% "
       "percentiles\""
    << ",\n  \"reference_start_gps_s\": " << JsonNumber(s.reference_start_t)
    << ",\n  \"outages\": [";
  for (size_t k = 0; k < s.outages.size(); ++k) {
    o << (k ? ", " : "")
      << "{\"start_s\": " << JsonNumber(s.outages[k].start - s.reference_start_t)
      << ", \"duration_s\": " << JsonNumber(s.outages[k].duration())
      << ", \"label\": " << JsonString(s.outages[k].label) << "}";
  }
  o << "],\n  \"solutions\": [";
  for (size_t j = 0; j < s.solutions.size(); ++j) {
    const SolutionSummary& x = s.solutions[j];
    o << (j ? ",\n" : "\n") << "    {\"name\": " << JsonString(x.name)
      << ", \"runs\": " << x.runs << ", \"failed\": " << x.failed
      << ", \"first_error\": " << JsonString(x.first_error) << ",\n     \"windows\": [";
    for (size_t row = 0; row < x.rows.size(); ++row) {
      o << (row ? ",\n       " : "\n       ")
        << "{\"window\": " << JsonString(RowName(s, row));
      for (size_t k = 0; k < kComparisonMetrics.size(); ++k) {
        const ComparisonCell& c = x.rows[row][k];
        o << ", " << JsonString(MetricName(kComparisonMetrics[k]))
          << ": {\"value\": " << interval(c.value)
          << ", \"improvement\": " << interval(c.improvement)
          << ", \"improvement_of_means\": " << JsonNumber(c.improvement_of_means) << "}";
      }
      o << "}";
    }
    o << "]}";
  }
  o << "\n  ]\n}\n";
  return o.str();
}

}  // namespace bridgenav::evaluation
