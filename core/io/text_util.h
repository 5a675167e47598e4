// Text helpers of the readers, writers and apps: line reading (transparent
// for gzip-compressed files), field splitting, number parsing that reports
// "file:line: field 'x': what", and the number formatters.
#ifndef BRIDGENAV_CORE_IO_TEXT_UTIL_H_
#define BRIDGENAV_CORE_IO_TEXT_UTIL_H_

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/io/input_log.h"
#include "core/status.h"
#include "core/time.h"
#include "core/types.h"

namespace bridgenav::io {

// Reads a text file line by line. Files compressed with gzip are
// decompressed on the fly (zlib gzopen reads plain files unchanged), so
// "x.csv" and "x.csv.gz" are read the same way. Line endings "\n" and
// "\r\n" are accepted; the terminator is not returned. Lines are returned
// whole, NUL bytes included (binary noise must not end a line early), and a
// line longer than kMaxLineBytes is a read error (not a text file).
class LineReader {
 public:
  static constexpr size_t kMaxLineBytes = 1 << 20;

  LineReader() = default;
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  Status Open(const std::string& path);
  // Next line into `line`; false at end of file or on a read error (then
  // status() is not OK).
  bool Next(std::string* line);
  // 1-based number of the line last returned by Next().
  int line_number() const { return line_number_; }
  // False if the line last returned ended at end of file without a newline
  // (a possibly truncated last line).
  bool last_line_terminated() const { return terminated_; }
  const Status& status() const { return status_; }
  const std::string& path() const { return path_; }

 private:
  void* gz_ = nullptr;  // gzFile
  std::vector<char> buffer_;  // decompressed bytes not yet returned: [pos_, end_)
  size_t pos_ = 0, end_ = 0;
  std::string path_;
  int line_number_ = 0;
  bool terminated_ = true;
  Status status_;
};

std::string_view Trim(std::string_view s);
// True if `s` ends with `suffix` (case-sensitive).
bool EndsWith(std::string_view s, std::string_view suffix);
// True for an empty/whitespace line or one whose first non-blank character
// is `comment`.
bool IsBlankOrComment(std::string_view line, char comment = '#');
// Splits on `delim`; fields are trimmed; "a,,b" gives an empty middle field.
void SplitDelimited(std::string_view line, char delim,
                    std::vector<std::string_view>* fields);
// Splits on runs of blanks (space, tab) and, if `also_commas`, commas.
void SplitWhitespace(std::string_view line, std::vector<std::string_view>* fields,
                     bool also_commas = false);

// Parses a finite double (a leading '+' is accepted). Errors name the file,
// line and field: "f.csv:12: field 'lat_deg': not a number: 'abc'".
Status ParseDouble(std::string_view text, const std::string& file, int line,
                   std::string_view field, double* out);
Status ParseInt(std::string_view text, const std::string& file, int line,
                std::string_view field, int64_t* out);
// Convenience: ParseDouble followed by a check value > 0.
Status ParsePositive(std::string_view text, const std::string& file, int line,
                     std::string_view field, double* out);

// The InputLog cause of a data line that ends the file without a newline:
// the file was cut (formats without a checksum cannot tell a complete line
// from a truncated one, docs/formats.md "Skipped input").
inline constexpr const char* kTruncatedLastLine =
    "last line without a newline (truncated file?)";
// Reports an unterminated last data line of `file` to `log` (an error under
// strict). `text` is the line, shown in the message.
Status SkipTruncatedLastLine(InputLog* log, const std::string& file, int line,
                             std::string_view text);
// Printable excerpt of a line for messages: at most 60 characters, bytes
// outside printable ASCII shown as '?', quoted.
std::string Excerpt(std::string_view text);

// Data rows of a text file whose fields are separated by blanks (and
// optionally commas); blank lines and lines starting with one of
// `comment_chars` are skipped, and so is a last data line without a newline
// (reported to the log, kTruncatedLastLine). Field accessors report
// file:line:field.
class TextRows {
 public:
  explicit TextRows(std::string comment_chars = "#", bool also_commas = false,
                    InputLog* log = nullptr)
      : comment_chars_(std::move(comment_chars)), also_commas_(also_commas), log_(log) {}
  Status Open(const std::string& path) { return reader_.Open(path); }
  // Next data row; false at end of file (then *status is the read status,
  // or the strict log's error for a truncated last line).
  bool Next(Status* status);
  // True once a truncated last line was skipped.
  bool skipped_truncated_line() const { return skipped_truncated_; }
  // Error unless the row has one of the `allowed` field counts.
  Status ExpectColumns(std::initializer_list<int> allowed, const std::string& what) const;
  Status Double(int i, std::string_view name, double* out) const {
    return ParseDouble(fields_[i], path(), line(), name, out);
  }
  Status Positive(int i, std::string_view name, double* out) const {
    return ParsePositive(fields_[i], path(), line(), name, out);
  }
  std::string_view field(int i) const { return fields_[i]; }
  size_t size() const { return fields_.size(); }
  const std::string& text() const { return line_; }
  const std::string& path() const { return reader_.path(); }
  int line() const { return reader_.line_number(); }
  bool last_line_terminated() const { return reader_.last_line_terminated(); }

 private:
  std::string comment_chars_;
  bool also_commas_;
  InputLog* log_;
  bool skipped_truncated_ = false;
  LineReader reader_;
  std::string line_;
  std::vector<std::string_view> fields_;
};

// Parses "YYYY/MM/DD" (or "YYYY-MM-DD") and "hh:mm:ss[.fff]" into a calendar
// time, checking every field's range.
Status ParseDateTime(std::string_view date, std::string_view time,
                     const std::string& file, int line, std::string_view field,
                     CalendarTime* out);

// Error unless t > t_prev (skipped when `first`): time must increase strictly.
Status CheckTimeIncreasing(const std::string& file, int line, std::string_view field,
                           bool first, double t_prev, double t);
// Error unless latitude is in [-90, 90] and longitude in [-180, 360] degrees.
Status CheckLatLonDeg(const std::string& file, int line, double lat_deg, double lon_deg);

// Error unless the ellipsoidal height is within [-1e4, 1e5] m (a land
// vehicle; catches heights in mm or feet-scaled nonsense).
Status CheckHeight(const std::string& file, int line, std::string_view field, double h_m);

// Checks before writing, so that a writer never produces a file its reader
// refuses: strictly increasing finite times, finite values, dt > 0.
// Errors name the file and the sample index.
Status CheckImuForWriting(const std::string& path, const std::vector<ImuSample>& samples);
Status CheckGnssForWriting(const std::string& path,
                           const std::vector<GnssSample>& samples);
Status CheckTrajectoryForWriting(const std::string& path, const Trajectory& trajectory);
// What is wrong with one trajectory point for writing ("" when nothing).
std::string TrajectoryPointProblem(const TrajectoryPoint& p);

// The number formatters of every text output (data files, YAML, messages);
// each output keeps its own format.
// Shortest decimal text that reads back to the same double; "" for NaN,
// "0" for -0 (the data files and error messages).
std::string FormatDouble(double v);
// Fixed-point text with `decimals` digits after the point; "" for NaN, -0
// as 0 (seconds of week, KML coordinates).
std::string FormatFixed(double v, int decimals);
// printf "%.<digits>g": at most `digits` significant digits, trailing zeros
// dropped; NaN, infinities and -0 print as printf prints them (the
// simulator's YAML and CSV files, 15 digits).
std::string FormatSignificant(double v, int digits);

}  // namespace bridgenav::io

#endif  // BRIDGENAV_CORE_IO_TEXT_UTIL_H_
