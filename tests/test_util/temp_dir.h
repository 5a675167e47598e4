// The one temporary-directory helper of the tests: a fresh, uniquely named
// directory under the system temp dir (mkdtemp, so tests running in
// parallel processes never share one), removed with its contents when the
// object goes out of scope.
#ifndef BRIDGENAV_TESTS_TEST_UTIL_TEMP_DIR_H_
#define BRIDGENAV_TESTS_TEST_UTIL_TEMP_DIR_H_

#include <stdlib.h>  // mkdtemp (POSIX)

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace bridgenav::testing {

class TempDir {
 public:
  // Creates <system temp dir>/<prefix>_XXXXXX; a failure aborts the test
  // program (there is nothing sensible a test could do without it).
  explicit TempDir(const std::string& prefix = "bridgenav") {
    std::string pattern =
        (std::filesystem::temp_directory_path() / (prefix + "_XXXXXX")).string();
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    if (::mkdtemp(buf.data()) == nullptr) {
      std::perror(("TempDir: mkdtemp " + pattern).c_str());
      std::abort();
    }
    path_ = buf.data();
  }
  ~TempDir() {
    std::error_code ignored;  // best effort: never throw from a destructor
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  // Path of an entry `name` inside the directory (not created).
  std::string File(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace bridgenav::testing

#endif  // BRIDGENAV_TESTS_TEST_UTIL_TEMP_DIR_H_
