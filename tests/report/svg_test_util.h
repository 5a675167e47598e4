// Helpers of the report tests: attributes of an SVG element, counts, and
// the check that no coordinate in a page is NaN or infinite.
#ifndef BRIDGENAV_TESTS_REPORT_SVG_TEST_UTIL_H_
#define BRIDGENAV_TESTS_REPORT_SVG_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <regex>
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
// of numbers only: no "nan", no "inf".
inline void ExpectNoNonFiniteCoordinates(const std::string& svg) {
  static const std::regex attr(
      "\\s(points|d|x|y|x1|x2|y1|y2|cx|cy|r|width|height|stroke-width|transform|"
      "data-[a-z-]+)=\"([^\"]*)\"");
  size_t checked = 0;
  for (std::sregex_iterator it(svg.begin(), svg.end(), attr), end; it != end; ++it) {
    std::string v = (*it)[2].str();
    for (char& c : v) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    ++checked;
    EXPECT_EQ(v.find("nan"), std::string::npos) << (*it)[0].str();
    EXPECT_EQ(v.find("inf"), std::string::npos) << (*it)[0].str();
  }
  EXPECT_GT(checked, 0u);
}

}  // namespace bridgenav::report

#endif  // BRIDGENAV_TESTS_REPORT_SVG_TEST_UTIL_H_
