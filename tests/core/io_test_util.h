// Helpers shared by the io_*_test.cc files: writing and reading small sample
// files (in a tests/test_util/temp_dir.h TempDir).
#ifndef BRIDGENAV_TESTS_CORE_IO_TEST_UTIL_H_
#define BRIDGENAV_TESTS_CORE_IO_TEST_UTIL_H_

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/test_util/files.h"

namespace bridgenav::io::testing {

inline std::string WriteText(const std::string& dir, const std::string& name,
                             const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

using ::bridgenav::testing::ReadText;

// Number of entries in a directory (to check that no temporary file is left).
inline int CountFiles(const std::string& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

}  // namespace bridgenav::io::testing

#endif  // BRIDGENAV_TESTS_CORE_IO_TEST_UTIL_H_
