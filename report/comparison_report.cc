// Figure-11 page of `bridgenav compare --report` (comparison_report.h).
#include "report/comparison_report.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

namespace bridgenav::report {

std::string SolutionFamily(const std::string& name) {
  std::string key;
  for (char c : name) {
    if (!std::isdigit(static_cast<unsigned char>(c))) key += c;
  }
  return key;
}

void AppendComparisonSections(const evaluation::ComparisonSummary& summary,
                              const std::string& title, evaluation::IntervalKind kind,
                              HtmlDocument* doc) {
  const bool t_interval = kind == evaluation::IntervalKind::kTMean;
  doc->Heading(2, "Per-outage error per solution (" + title + ")");
  doc->Paragraph(std::string("Bars: mean over ") + std::to_string(summary.seeds) +
                 " seed(s); whiskers: " +
                 (t_interval ? "95% t-interval of the mean" : "2.5% / 97.5% of the seeds") +
                 " (none with one seed). Bars of one family share a colour.");
  std::vector<std::string> names;
  std::vector<std::string> colors;
  std::map<std::string, int> family;
  for (const evaluation::SolutionSummary& s : summary.solutions) {
    names.push_back(s.name);
    const std::string f = SolutionFamily(s.name);
    if (!family.count(f)) {
      const int next = static_cast<int>(family.size());
      family[f] = next;
    }
    colors.push_back(SeriesColor(family[f]));
  }
  std::vector<std::string> panels_titles;
  for (size_t o = 0; o < summary.outages.size(); ++o) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "Outage #%zu (%.0f s)", o + 1, summary.outages[o].duration());
    panels_titles.push_back(buf);
  }
  panels_titles.push_back("Mean over the outages");
  panels_titles.push_back("Outside the outages");
  const char* metric_names[2] = {"horizontal RMSE [m]", "maximum horizontal error [m]"};
  for (int m = 0; m < 2; ++m) {  // kComparisonMetrics[0], [1]: RMSE, max
    doc->Heading(3, std::string(m == 0 ? "Horizontal RMSE" : "Maximum horizontal error"));
    std::vector<std::string> panels;
    for (size_t row = 0; row < panels_titles.size(); ++row) {
      if (m == 1 && row == summary.outside_row()) continue;  // as the tables
      BarChart chart(panels_titles[row], names, 520, 300);
      chart.y().label = metric_names[m];
      std::vector<double> v, lo, hi;
      for (const evaluation::SolutionSummary& s : summary.solutions) {
        if (row < s.rows.size()) {
          const evaluation::Interval& in = s.rows[row][static_cast<size_t>(m)].value;
          v.push_back(in.mean);
          lo.push_back(t_interval ? in.t_lo : in.p_lo);
          hi.push_back(t_interval ? in.t_hi : in.p_hi);
        } else {
          v.push_back(kNaN), lo.push_back(kNaN), hi.push_back(kNaN);
        }
      }
      chart.AddSeries("", kBlue, v, lo, hi);
      chart.SetBarColors(colors);
      panels.push_back(doc->FigureHtml(chart));
    }
    doc->Row(panels);
  }
  doc->Heading(2, "Tables");
  doc->Markdown(evaluation::ComparisonMarkdown(summary, title, kind));
}

}  // namespace bridgenav::report
