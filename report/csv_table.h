// A small strict reader of the project's own CSV side outputs that the
// reports plot (`run --debug_out` gnss_epochs.csv and smoother_windows.csv,
// `identify`'s Allan curves): '#' comment lines, one header row, every data
// row with the header's field count. Columns are looked up by name, so
// files with more columns (a newer writer) still read; a missing column the
// report needs or a bad number is an error naming file, line and field.
#ifndef BRIDGENAV_REPORT_CSV_TABLE_H_
#define BRIDGENAV_REPORT_CSV_TABLE_H_

#include <string>
#include <vector>

#include "core/status.h"

namespace bridgenav::report {

class CsvTable {
 public:
  static StatusOr<CsvTable> Read(const std::string& path);

  const std::string& path() const { return path_; }
  size_t rows() const { return cells_.size(); }
  bool Has(const std::string& column) const;
  // Text of one cell (column must exist: Has()).
  const std::string& Text(size_t row, const std::string& column) const;
  // A numeric column: "" and "nan" read as NaN, "inf"/"-inf" as infinities;
  // anything else must be a number (error: file:line: field 'column').
  StatusOr<std::vector<double>> Numbers(const std::string& column) const;
  // Error naming the file and the first of `columns` that is missing.
  Status Require(const std::vector<std::string>& columns) const;

 private:
  std::string path_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> cells_;
  std::vector<int> lines_;  // source line of each row
  int Index(const std::string& column) const;
};

}  // namespace bridgenav::report

#endif  // BRIDGENAV_REPORT_CSV_TABLE_H_
