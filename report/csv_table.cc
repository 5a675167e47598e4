// Strict CSV side-output reader of the reports (csv_table.h).
#include "report/csv_table.h"

#include <cmath>
#include <limits>
#include <string_view>

#include "core/io/text_util.h"

namespace bridgenav::report {

StatusOr<CsvTable> CsvTable::Read(const std::string& path) {
  io::LineReader reader;
  BRIDGENAV_RETURN_IF_ERROR(reader.Open(path));
  CsvTable t;
  t.path_ = path;
  std::string line;
  std::vector<std::string_view> fields;
  while (reader.Next(&line)) {
    if (io::IsBlankOrComment(line)) continue;
    io::SplitDelimited(line, ',', &fields);
    std::vector<std::string> row(fields.begin(), fields.end());
    if (t.header_.empty()) {
      for (const std::string& name : row) {
        if (name.empty()) {
          return DataError(path, reader.line_number(), "header", "empty column name");
        }
      }
      t.header_ = std::move(row);
      continue;
    }
    if (row.size() != t.header_.size()) {
      return DataError(path, reader.line_number(), "row",
                       "expected " + std::to_string(t.header_.size()) + " fields, got " +
                           std::to_string(row.size()));
    }
    t.cells_.push_back(std::move(row));
    t.lines_.push_back(reader.line_number());
  }
  BRIDGENAV_RETURN_IF_ERROR(reader.status());
  if (t.header_.empty()) return DataError(path, 0, "header", "no header row");
  return t;
}

int CsvTable::Index(const std::string& column) const {
  for (size_t i = 0; i < header_.size(); ++i) {
    if (header_[i] == column) return static_cast<int>(i);
  }
  return -1;
}

bool CsvTable::Has(const std::string& column) const { return Index(column) >= 0; }

const std::string& CsvTable::Text(size_t row, const std::string& column) const {
  return cells_.at(row).at(static_cast<size_t>(Index(column)));
}

Status CsvTable::Require(const std::vector<std::string>& columns) const {
  for (const std::string& c : columns) {
    if (!Has(c)) return DataError(path_, 1, c, "missing column");
  }
  return Status::Ok();
}

StatusOr<std::vector<double>> CsvTable::Numbers(const std::string& column) const {
  BRIDGENAV_RETURN_IF_ERROR(Require({column}));
  const size_t k = static_cast<size_t>(Index(column));
  std::vector<double> out;
  out.reserve(cells_.size());
  for (size_t r = 0; r < cells_.size(); ++r) {
    const std::string& s = cells_[r][k];
    if (s.empty() || s == "nan" || s == "-nan" || s == "NaN") {
      out.push_back(std::numeric_limits<double>::quiet_NaN());
    } else if (s == "inf" || s == "+inf" || s == "-inf") {
      out.push_back(s[0] == '-' ? -INFINITY : INFINITY);
    } else {
      double v = 0.0;
      BRIDGENAV_RETURN_IF_ERROR(io::ParseDouble(s, path_, lines_[r], column, &v));
      out.push_back(v);
    }
  }
  return out;
}

}  // namespace bridgenav::report
