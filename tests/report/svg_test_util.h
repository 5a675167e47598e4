// Helpers of the report tests: attributes of an SVG element, counts, and
// the check that no coordinate in a page is NaN or infinite.
#ifndef BRIDGENAV_TESTS_REPORT_SVG_TEST_UTIL_H_
#define BRIDGENAV_TESTS_REPORT_SVG_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <algorithm>
#include <string>
#include <vector>

namespace bridgenav::report {

// Value of attribute `name` of the first element that has it (NaN if none).
inline double SvgAttr(const std::string& svg, const std::string& name, size_t from = 0) {
  const std::string key = " " + name + "=\"";
  const size_t p = svg.find(key, from);
  if (p == std::string::npos) return std::nan("");
  return std::strtod(svg.c_str() + p + key.size(), nullptr);
}

inline size_t CountOf(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// The <svg ...>...</svg> elements of a page, in order.
inline std::vector<std::string> SvgElements(const std::string& html) {
  std::vector<std::string> out;
  for (size_t p = html.find("<svg "); p != std::string::npos; p = html.find("<svg ", p + 1)) {
    const size_t e = html.find("</svg>", p);
    out.push_back(html.substr(p, e == std::string::npos ? std::string::npos : e + 6 - p));
  }
  return out;
}

// Every geometric attribute value (points, d, x, y, widths, data-*) is made
// of numbers only: no "nan", no "inf". (A hand scanner: std::regex recurses
// per character and overflows the stack on a long points list.)
inline void ExpectNoNonFiniteCoordinates(const std::string& svg) {
  static const std::vector<std::string> kNames = {
      "points", "d",  "x",  "y", "x1",    "x2",     "y1",           "y2",
      "cx",     "cy", "r", "width", "height", "stroke-width", "transform"};
  size_t checked = 0;
  for (size_t eq = svg.find("=\""); eq != std::string::npos; eq = svg.find("=\"", eq + 2)) {
    size_t b = eq;
    while (b > 0 && (std::isalnum(static_cast<unsigned char>(svg[b - 1])) || svg[b - 1] == '-')) {
      --b;
    }
    const std::string name = svg.substr(b, eq - b);
    const bool geometric = name.rfind("data-", 0) == 0 ||
                           std::find(kNames.begin(), kNames.end(), name) != kNames.end();
    if (!geometric || b == 0 || svg[b - 1] != ' ') continue;
    const size_t end = svg.find('"', eq + 2);
    std::string v = svg.substr(eq + 2, end - eq - 2);
    for (char& c : v) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    ++checked;
    EXPECT_EQ(v.find("nan"), std::string::npos) << name << "=\"" << v.substr(0, 200);
    EXPECT_EQ(v.find("inf"), std::string::npos) << name << "=\"" << v.substr(0, 200);
  }
  EXPECT_GT(checked, 0u);
}

}  // namespace bridgenav::report

#endif  // BRIDGENAV_TESTS_REPORT_SVG_TEST_UTIL_H_
