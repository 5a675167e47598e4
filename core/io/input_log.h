// Damaged input that a reader skips instead of failing on (docs/formats.md,
// "Skipped input"): a line with a wrong checksum or CRC, a record cut
// mid-line, line noise between records, a final line without its newline
// (a truncated file), IMU rows dropped by the sequence policy. Readers count
// every skip here by file and cause and keep the first few messages with
// their line; under `strict` (the apps' --strict_input) the first skip is an
// error instead. The library never prints: the apps print the messages as
// warnings (apps/common_flags.h).
#ifndef BRIDGENAV_CORE_IO_INPUT_LOG_H_
#define BRIDGENAV_CORE_IO_INPUT_LOG_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/status.h"

namespace bridgenav::io {

class InputLog {
 public:
  // Messages kept (and passed to the listener) per file and cause.
  static constexpr int kShownPerCause = 3;

  explicit InputLog(bool strict = false) : strict_(strict) {}
  bool strict() const { return strict_; }

  // Records that line `line` of `file` was skipped for `cause` (a short
  // phrase that is also the tally key, e.g. "wrong or missing checksum");
  // `detail` says what was seen. Under strict, returns the error
  // "file:line: field 'field': cause: detail (skipped input is an error under
  // --strict_input)"; else counts it and returns OK.
  Status Skip(const std::string& file, int line, const std::string& field,
              const std::string& cause, const std::string& detail = "");

  struct Tally {
    std::string file;
    std::string cause;
    int64_t count = 0;
  };
  // Per file and cause, in the order first seen.
  const std::vector<Tally>& tallies() const { return tallies_; }
  int64_t Count(const std::string& file, const std::string& cause) const;
  int64_t Total(const std::string& file) const;
  int64_t Total() const;
  // The first kShownPerCause messages of each file and cause, in order.
  const std::vector<std::string>& shown() const { return shown_; }
  // "10 wrong CRC, 2 not a NovAtel ASCII log line" for `file` ("" when none).
  std::string Causes(const std::string& file) const;
  // One line per file with skips: "f.asc: skipped 12 line(s): 10 wrong CRC,
  // 2 not a NovAtel log line".
  std::vector<std::string> Summary() const;
  // Called with each shown message when it is recorded (the apps print it).
  void set_listener(std::function<void(const std::string&)> listener) {
    listener_ = std::move(listener);
  }

 private:
  bool strict_;
  std::vector<Tally> tallies_;
  std::vector<std::string> shown_;
  std::function<void(const std::string&)> listener_;
};

// `log` when not null, else `fallback`: readers called without a log count
// into a local one.
inline InputLog& LogOr(InputLog* log, InputLog* fallback) {
  return log != nullptr ? *log : *fallback;
}

}  // namespace bridgenav::io

#endif  // BRIDGENAV_CORE_IO_INPUT_LOG_H_
