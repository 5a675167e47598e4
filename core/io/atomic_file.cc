#include "core/io/atomic_file.h"

#include <cstdio>
#include <filesystem>
#include <system_error>

#include <unistd.h>

namespace bridgenav::io {

AtomicFileWriter::~AtomicFileWriter() { Abandon(); }

Status AtomicFileWriter::Open(const std::string& path) {
  Abandon();
  path_ = path;
  tmp_path_ = path + ".tmp." + std::to_string(::getpid());
  out_.open(tmp_path_, std::ios::out | std::ios::trunc);
  if (!out_) {
    return Status::Error(path + ": cannot open for writing");
  }
  out_.precision(17);
  open_ = true;
  return Status::Ok();
}

Status AtomicFileWriter::Commit() {
  if (!open_) return Status::Error(path_ + ": not open");
  out_.flush();
  const bool good = static_cast<bool>(out_);
  out_.close();
  if (!good) {
    Abandon();
    return Status::Error(path_ + ": write failed");
  }
  if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    Abandon();
    return Status::Error(path_ + ": cannot rename the temporary file into place");
  }
  open_ = false;
  return Status::Ok();
}

void AtomicFileWriter::Abandon() {
  if (!open_) return;
  out_.close();
  std::remove(tmp_path_.c_str());
  open_ = false;
}

Status WriteFileAtomically(const std::string& path, const std::string& content) {
  AtomicFileWriter w;
  BRIDGENAV_RETURN_IF_ERROR(w.Open(path));
  w.stream() << content;
  return w.Commit();
}

StagedDirectory::~StagedDirectory() {
  if (!open_) return;
  std::error_code ec;
  std::filesystem::remove_all(staging_, ec);
  // Innermost first; `remove` refuses a directory that is not empty.
  for (auto it = created_.rbegin(); it != created_.rend(); ++it) {
    std::filesystem::remove(*it, ec);
  }
}

Status StagedDirectory::InTarget(const Status& status) const {
  if (status.ok() || staging_.empty()) return status;
  std::string m = status.message();
  for (size_t pos = m.find(staging_); pos != std::string::npos;
       pos = m.find(staging_, pos)) {
    m.replace(pos, staging_.size(), dir_);
    pos += dir_.size();
  }
  return Status::Error(m);
}

Status StagedDirectory::Open(const std::string& dir) {
  created_.clear();
  for (std::filesystem::path p = std::filesystem::absolute(dir).lexically_normal();
       !p.empty() && !std::filesystem::exists(p); p = p.parent_path()) {
    created_.insert(created_.begin(), p.string());
    if (p == p.parent_path()) break;
  }
  BRIDGENAV_RETURN_IF_ERROR(MakeDirectories(dir));
  dir_ = dir;
  staging_ = dir + "/.staging." + std::to_string(::getpid());
  std::error_code ec;
  std::filesystem::remove_all(staging_, ec);
  std::filesystem::create_directory(staging_, ec);
  if (ec) return Status::Error(staging_ + ": cannot create directory: " + ec.message());
  open_ = true;
  return Status::Ok();
}

Status StagedDirectory::CommitAll() {
  if (!open_) return Status::Error(dir_ + ": staging directory not open");
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(staging_, ec)) {
    const std::filesystem::path target =
        std::filesystem::path(dir_) / entry.path().filename();
    std::filesystem::rename(entry.path(), target, ec);
    if (ec) return Status::Error(target.string() + ": cannot move into place: " + ec.message());
  }
  if (ec) return Status::Error(staging_ + ": cannot list: " + ec.message());
  std::filesystem::remove_all(staging_, ec);
  open_ = false;
  return Status::Ok();
}

Status MakeDirectories(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::Error(dir + ": cannot create directory: " + ec.message());
  return Status::Ok();
}

}  // namespace bridgenav::io
