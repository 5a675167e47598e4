// Test helper: the whole content of a file ("" if it cannot be opened).
#ifndef BRIDGENAV_TESTS_TEST_UTIL_FILES_H_
#define BRIDGENAV_TESTS_TEST_UTIL_FILES_H_

#include <fstream>
#include <iterator>
#include <string>

namespace bridgenav::testing {

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace bridgenav::testing

#endif  // BRIDGENAV_TESTS_TEST_UTIL_FILES_H_
