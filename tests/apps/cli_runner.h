// Test helpers for the end-to-end CLI tests: run the `bridgenav` binary
// (macro BRIDGENAV_BINARY) and collect exit code and output, and a fixture
// with a fresh temporary directory per test.
#ifndef BRIDGENAV_TESTS_APPS_CLI_RUNNER_H_
#define BRIDGENAV_TESTS_APPS_CLI_RUNNER_H_

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <sys/wait.h>

#include <gtest/gtest.h>

#include "tests/test_util/temp_dir.h"

namespace bridgenav::testing {

struct CliResult {
  int exit_code = -1;
  std::string output;  // stdout + stderr
};

inline CliResult RunCli(const std::string& args) {
  const std::string cmd = std::string(BRIDGENAV_BINARY) + " " + args + " 2>&1";
  CliResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), pipe)) > 0) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// A fresh directory under the system temp dir per test (a TempDir named
// after the test), removed after the test.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // Parameterised tests have '/' in their names: not in a directory name.
    std::string name =
        "bridgenav_" + std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : name) c = c == '/' ? '_' : c;
    temp_dir_ = std::make_unique<TempDir>(name);
    dir_ = temp_dir_->path();
  }
  void TearDown() override { temp_dir_.reset(); }
  std::string Path(const std::string& name) const { return temp_dir_->File(name); }
  std::filesystem::path dir_;

 private:
  std::unique_ptr<TempDir> temp_dir_;
};

}  // namespace bridgenav::testing

#endif  // BRIDGENAV_TESTS_APPS_CLI_RUNNER_H_
