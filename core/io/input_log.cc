#include "core/io/input_log.h"

#include <algorithm>

namespace bridgenav::io {

Status InputLog::Skip(const std::string& file, int line, const std::string& field,
                      const std::string& cause, const std::string& detail) {
  const std::string what = detail.empty() ? cause : cause + ": " + detail;
  if (strict_) {
    return DataError(file, line, field,
                     what + " (skipped input is an error under --strict_input)");
  }
  auto it = std::find_if(tallies_.begin(), tallies_.end(), [&](const Tally& t) {
    return t.file == file && t.cause == cause;
  });
  if (it == tallies_.end()) it = tallies_.insert(tallies_.end(), Tally{file, cause, 0});
  if (++it->count <= kShownPerCause) {
    shown_.push_back(FormatDataError(file, line, field, what));
    if (listener_) listener_(shown_.back());
  }
  return Status::Ok();
}

int64_t InputLog::Count(const std::string& file, const std::string& cause) const {
  for (const Tally& t : tallies_) {
    if (t.file == file && t.cause == cause) return t.count;
  }
  return 0;
}

int64_t InputLog::Total(const std::string& file) const {
  int64_t n = 0;
  for (const Tally& t : tallies_) n += t.file == file ? t.count : 0;
  return n;
}

int64_t InputLog::Total() const {
  int64_t n = 0;
  for (const Tally& t : tallies_) n += t.count;
  return n;
}

std::vector<std::string> InputLog::Summary() const {
  std::vector<std::string> files;
  for (const Tally& t : tallies_) {
    if (std::find(files.begin(), files.end(), t.file) == files.end())
      files.push_back(t.file);
  }
  std::vector<std::string> out;
  for (const std::string& f : files) {
    out.push_back(f + ": skipped " + std::to_string(Total(f)) + " line(s): " + Causes(f));
  }
  return out;
}

std::string InputLog::Causes(const std::string& file) const {
  std::string causes;
  for (const Tally& t : tallies_) {
    if (t.file != file) continue;
    causes += (causes.empty() ? "" : ", ") + std::to_string(t.count) + " " + t.cause;
  }
  return causes;
}

}  // namespace bridgenav::io
