// Output files that appear whole or not at all: data are written to a
// temporary file beside the target and renamed over it on Commit(). If the
// writer is destroyed without Commit() (error, exception), the temporary file
// is removed, so a failed run never leaves a partial output behind.
#ifndef BRIDGENAV_CORE_IO_ATOMIC_FILE_H_
#define BRIDGENAV_CORE_IO_ATOMIC_FILE_H_

#include <fstream>
#include <string>
#include <vector>

#include "core/status.h"

namespace bridgenav::io {

class AtomicFileWriter {
 public:
  AtomicFileWriter() = default;
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  Status Open(const std::string& path);
  std::ostream& stream() { return out_; }
  // Flushes, checks the stream and renames the temporary file to the target.
  Status Commit();
  // Removes the temporary file (also done by the destructor).
  void Abandon();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::string tmp_path_;
  std::ofstream out_;
  bool open_ = false;
};

// Writes `content` to `path` atomically.
Status WriteFileAtomically(const std::string& path, const std::string& content);

// A set of output files that appear together or not at all: they are written
// into a hidden staging directory inside `dir` and moved into `dir` by
// CommitAll(). If the object is destroyed before (an error in the middle of a
// multi-file output), the staging directory and everything in it is removed,
// so no partial set of outputs is left behind.
class StagedDirectory {
 public:
  StagedDirectory() = default;
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  // Creates `dir` (and parents) and the staging directory inside it. The
  // directories it created are removed again (when empty) if the object is
  // destroyed before CommitAll(): a failed run leaves no empty directory.
  Status Open(const std::string& dir);
  // `status` with the staging directory in its message replaced by the
  // target directory: users see where the file would have gone, not a
  // temporary path.
  Status InTarget(const Status& status) const;
  // Where to write file `name` before CommitAll().
  std::string Path(const std::string& name) const { return staging_ + "/" + name; }
  const std::string& staging_dir() const { return staging_; }
  // Moves every staged file into the target directory (replacing files of
  // the same name) and removes the staging directory.
  Status CommitAll();

 private:
  std::string dir_;
  std::string staging_;
  std::vector<std::string> created_;  // directories Open() created, outermost first
  bool open_ = false;
};

// Creates a directory and its parents (like mkdir -p).
Status MakeDirectories(const std::string& dir);

}  // namespace bridgenav::io

#endif  // BRIDGENAV_CORE_IO_ATOMIC_FILE_H_
