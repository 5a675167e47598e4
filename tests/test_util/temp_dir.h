// A fresh temporary directory for a test, removed with the object. Header
// only; the one temp-dir helper meant for every test folder.
//
//   const bridgenav::testing::ScopedTempDir tmp;
//   const std::string path = tmp.Path("model.yaml");
//
// The directory is "bridgenav_<suite>_<test>_<pid>_<n>" under
// std::filesystem::temp_directory_path() (suite and test of the running
// GoogleTest test, n counting the directories of the process), so parallel
// ctest runs, several checkouts on one machine and several directories in
// one test never share a path.
#ifndef BRIDGENAV_TESTS_TEST_UTIL_TEMP_DIR_H_
#define BRIDGENAV_TESTS_TEST_UTIL_TEMP_DIR_H_

#include <atomic>
#include <filesystem>
#include <string>
#include <system_error>

#include <unistd.h>

#include <gtest/gtest.h>

namespace bridgenav::testing {

class ScopedTempDir {
 public:
  ScopedTempDir() {
    static std::atomic<int> count{0};
    std::string name = "bridgenav";
    if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info()) {
      name += std::string("_") + info->test_suite_name() + "_" + info->name();
    }
    name += "_" + std::to_string(::getpid()) + "_" + std::to_string(count++);
    // Parameterised test names contain '/'.
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    dir_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~ScopedTempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  ScopedTempDir(const ScopedTempDir&) = delete;
  ScopedTempDir& operator=(const ScopedTempDir&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  // Path of `name` inside the directory.
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

 private:
  std::filesystem::path dir_;
};

}  // namespace bridgenav::testing

#endif  // BRIDGENAV_TESTS_TEST_UTIL_TEMP_DIR_H_
