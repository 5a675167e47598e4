// Helpers shared by the io_*_test.cc files: writing and reading small sample
// files (in a tests/test_util/temp_dir.h TempDir).
#ifndef BRIDGENAV_TESTS_CORE_IO_TEST_UTIL_H_
#define BRIDGENAV_TESTS_CORE_IO_TEST_UTIL_H_

#include <filesystem>
#include <fstream>
#include <string>

namespace bridgenav::io::testing {

inline std::string WriteText(const std::string& dir, const std::string& name,
                             const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in),
                     std::istreambuf_iterator<char>());
}

// Number of entries in a directory (to check that no temporary file is left).
inline int CountFiles(const std::string& dir) {
  int n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

}  // namespace bridgenav::io::testing

#endif  // BRIDGENAV_TESTS_CORE_IO_TEST_UTIL_H_
