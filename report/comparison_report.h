// The `bridgenav compare --report` page (docs/report.md): the paper's
// Figure 11 layout over seeds, one panel per outage (and the mean over the
// outages, and the epochs outside them) with a bar per solution, its mean
// horizontal RMSE (then maximum) over the seeds and the 95% interval as a
// whisker; bars of one family (the name without its LOD / AR-order digits)
// share a colour. Below, the comparison tables (ComparisonMarkdown).
#ifndef BRIDGENAV_REPORT_COMPARISON_REPORT_H_
#define BRIDGENAV_REPORT_COMPARISON_REPORT_H_

#include <string>

#include "evaluation/comparison.h"
#include "evaluation/report.h"
#include "report/html_document.h"

namespace bridgenav::report {

void AppendComparisonSections(const evaluation::ComparisonSummary& summary,
                              const std::string& title, evaluation::IntervalKind kind,
                              HtmlDocument* doc);

// "FS(BURG-ARP6)" -> "FS(BURG-ARP)": the colour key of a solution.
std::string SolutionFamily(const std::string& name);

}  // namespace bridgenav::report

#endif  // BRIDGENAV_REPORT_COMPARISON_REPORT_H_
