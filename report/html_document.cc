// Self-contained HTML page builder (html_document.h).
#include "report/html_document.h"

#include <sstream>
#include <string_view>

#include "core/io/text_util.h"

namespace bridgenav::report {
namespace {

// Drops Markdown emphasis and code marks from a table cell or line.
std::string PlainMarkdown(std::string_view s) {
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '`') continue;
    if (s[i] == '*' && i + 1 < s.size() && s[i + 1] == '*') {
      ++i;
      continue;
    }
    out += s[i];
  }
  return out;
}

std::vector<std::string> PipeCells(std::string_view line) {
  line = io::Trim(line);
  if (!line.empty() && line.front() == '|') line.remove_prefix(1);
  if (!line.empty() && line.back() == '|') line.remove_suffix(1);
  std::vector<std::string_view> fields;
  io::SplitDelimited(line, '|', &fields);
  std::vector<std::string> cells;
  for (std::string_view f : fields) cells.push_back(PlainMarkdown(f));
  return cells;
}

bool IsSeparatorRow(std::string_view line) {
  return line.find_first_not_of("|-: \t") == std::string_view::npos &&
         line.find('-') != std::string_view::npos;
}

}  // namespace

HtmlDocument::HtmlDocument(std::string title) : title_(std::move(title)) {}

std::string HtmlDocument::NextId() { return "fig" + std::to_string(next_id_++); }

void HtmlDocument::Heading(int level, const std::string& text) {
  const std::string h = "h" + std::to_string(level < 2 ? 2 : level > 4 ? 4 : level);
  body_ += "<" + h + ">" + XmlEscape(text) + "</" + h + ">\n";
}

void HtmlDocument::Paragraph(const std::string& text) {
  body_ += "<p>" + XmlEscape(text) + "</p>\n";
}

std::string HtmlDocument::FigureHtml(const Plot& plot, const std::string& caption) {
  return "<figure>" + plot.Svg(NextId()) +
         (caption.empty() ? "" : "<figcaption>" + XmlEscape(caption) + "</figcaption>") +
         "</figure>\n";
}

std::string HtmlDocument::FigureHtml(const BarChart& chart, const std::string& caption) {
  return "<figure>" + chart.Svg(NextId()) +
         (caption.empty() ? "" : "<figcaption>" + XmlEscape(caption) + "</figcaption>") +
         "</figure>\n";
}

void HtmlDocument::Figure(const Plot& plot, const std::string& caption) {
  body_ += FigureHtml(plot, caption);
}

void HtmlDocument::Figure(const BarChart& chart, const std::string& caption) {
  body_ += FigureHtml(chart, caption);
}

void HtmlDocument::Row(const std::vector<std::string>& parts) {
  body_ += "<div class=\"row\">";
  for (const std::string& p : parts) body_ += "<div>" + p + "</div>";
  body_ += "</div>\n";
}

std::string HtmlDocument::TableHtml(const std::vector<std::vector<std::string>>& rows) {
  std::string s = "<table>";
  for (size_t r = 0; r < rows.size(); ++r) {
    s += "<tr>";
    for (const std::string& c : rows[r]) {
      s += (r == 0 ? "<th>" : "<td>") + XmlEscape(c) + (r == 0 ? "</th>" : "</td>");
    }
    s += "</tr>";
  }
  return s + "</table>\n";
}

void HtmlDocument::Table(const std::vector<std::vector<std::string>>& rows) {
  body_ += TableHtml(rows);
}

std::string HtmlDocument::MarkdownHtml(const std::string& markdown) {
  std::string out;
  std::istringstream in(markdown);
  std::string line;
  std::vector<std::vector<std::string>> table;
  auto flush = [&] {
    if (!table.empty()) out += TableHtml(table);
    table.clear();
  };
  while (std::getline(in, line)) {
    const std::string_view t = io::Trim(line);
    if (!t.empty() && t.front() == '|') {
      if (!IsSeparatorRow(t)) table.push_back(PipeCells(t));
      continue;
    }
    flush();
    if (t.empty()) continue;
    size_t level = 0;
    while (level < t.size() && t[level] == '#') ++level;
    if (level > 0 && level < t.size() && t[level] == ' ') {
      const int h = static_cast<int>(level) + 1 > 4 ? 4 : static_cast<int>(level) + 1;
      out += "<h" + std::to_string(h) + ">" + XmlEscape(PlainMarkdown(t.substr(level + 1))) +
             "</h" + std::to_string(h) + ">\n";
    } else {
      out += "<p>" + XmlEscape(PlainMarkdown(t)) + "</p>\n";
    }
  }
  flush();
  return out;
}

void HtmlDocument::Markdown(const std::string& markdown) { body_ += MarkdownHtml(markdown); }

std::string HtmlDocument::Html() const {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
         "<title>" +
         XmlEscape(title_) +
         "</title>\n<style>\n"
         "body{font-family:sans-serif;margin:1.5em auto;max-width:1600px;padding:0 1em;"
         "color:#222;background:#fff}\n"
         "h1{font-size:1.5em}h2{font-size:1.25em;border-bottom:1px solid #ccc;"
         "margin-top:1.6em}h3{font-size:1.05em}\n"
         "figure{display:inline-block;margin:0.4em 0.8em 0.4em 0;vertical-align:top}\n"
         "figcaption{font-size:0.85em;color:#555;max-width:760px}\n"
         ".row{display:flex;flex-wrap:wrap;align-items:flex-start;gap:1em}\n"
         "table{border-collapse:collapse;font-size:0.85em;margin:0.5em 0}\n"
         "th,td{border:1px solid #ccc;padding:2px 6px;text-align:right}\n"
         "th{background:#f2f2f2}td:first-child,th:first-child{text-align:left}\n"
         "p{max-width:60em}\n"
         "</style>\n</head>\n<body>\n<h1>" +
         XmlEscape(title_) + "</h1>\n" + body_ + "</body>\n</html>\n";
}

}  // namespace bridgenav::report
