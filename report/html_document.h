// One self-contained HTML page (docs/report.md): inline CSS, inline SVG
// figures (report/svg_plot.h), tables; no scripts, fonts, images or links
// to anything outside the file, so it opens offline and can be mailed.
// Figures get document-unique element ids ("fig1", "fig2", ...).
#ifndef BRIDGENAV_REPORT_HTML_DOCUMENT_H_
#define BRIDGENAV_REPORT_HTML_DOCUMENT_H_

#include <string>
#include <vector>

#include "report/svg_plot.h"

namespace bridgenav::report {

class HtmlDocument {
 public:
  explicit HtmlDocument(std::string title);

  void Heading(int level, const std::string& text);  // level 2 or 3; escaped
  void Paragraph(const std::string& text);           // escaped
  // A figure with an optional caption (escaped).
  void Figure(const Plot& plot, const std::string& caption = "");
  void Figure(const BarChart& chart, const std::string& caption = "");
  // The figure's HTML without adding it (for Row()).
  std::string FigureHtml(const Plot& plot, const std::string& caption = "");
  std::string FigureHtml(const BarChart& chart, const std::string& caption = "");
  // Side by side (wrapping on narrow screens).
  void Row(const std::vector<std::string>& parts);
  // A table; cells are escaped. The first row is the header.
  static std::string TableHtml(const std::vector<std::vector<std::string>>& rows);
  void Table(const std::vector<std::vector<std::string>>& rows);
  // The project's Markdown output (evaluation/report.h, Table 2, compare.md):
  // pipe tables become tables, '#' lines headings, other lines paragraphs;
  // `code` and **bold** spans are kept as text without the marks.
  static std::string MarkdownHtml(const std::string& markdown);
  void Markdown(const std::string& markdown);

  std::string Html() const;

 private:
  std::string NextId();
  std::string title_;
  std::string body_;
  int next_id_ = 1;
};

}  // namespace bridgenav::report

#endif  // BRIDGENAV_REPORT_HTML_DOCUMENT_H_
