// Issue 10, the malformed-input corpus: one small file per failure class and
// format (tests/data/malformed/, written by make_corpus.py there), each run
// through a subcommand with the exit code and message listed in cases.tsv:
//   file <TAB> exit code <TAB> expected message <TAB> arguments
// ({F} = the file, {D} = the corpus directory, {OUT} = the output path). A
// failed run must leave no output at {OUT} (file or directory); a run that
// skips damaged input with a warning (exit 0) writes it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/apps/cli_runner.h"

namespace {

namespace fs = std::filesystem;

using bridgenav::testing::CliResult;
using bridgenav::testing::RunCli;

const std::string kDir = std::string(BRIDGENAV_SOURCE_DIR) + "/tests/data/malformed";

struct Case {
  int line = 0;
  std::string file, message, args;
  int exit_code = 0;
};

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (size_t pos = s.find(from); pos != std::string::npos;
       pos = s.find(from, pos + to.size())) {
    s.replace(pos, from.size(), to);
  }
  return s;
}

std::vector<Case> LoadCases() {
  std::vector<Case> cases;
  std::ifstream in(kDir + "/cases.tsv");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cols;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, '\t');) cols.push_back(c);
    if (cols.size() != 4) {
      ADD_FAILURE() << "cases.tsv:" << n << ": expected 4 tab-separated columns";
      continue;
    }
    Case c;
    c.line = n;
    c.file = cols[0];
    c.exit_code = std::stoi(cols[1]);
    c.message = cols[2];
    c.args = cols[3];
    cases.push_back(c);
  }
  return cases;
}

class MalformedCorpusCliTest : public bridgenav::testing::TempDirTest {};

TEST_F(MalformedCorpusCliTest, EveryFileGivesItsMessageExitCodeAndNoPartialOutput) {
  const std::vector<Case> cases = LoadCases();
  ASSERT_GE(cases.size(), 60u);
  std::vector<std::string> files_listed;
  for (const Case& c : cases) {
    SCOPED_TRACE("cases.tsv:" + std::to_string(c.line) + " " + c.file);
    const std::string file = kDir + "/" + c.file;
    ASSERT_TRUE(fs::exists(file)) << file;
    files_listed.push_back(c.file);
    const std::string out = Path("out_" + std::to_string(c.line));
    const std::string args =
        Replace(Replace(Replace(c.args, "{F}", file), "{D}", kDir), "{OUT}", out);
    const CliResult r = RunCli(args);
    EXPECT_EQ(r.exit_code, c.exit_code) << args << "\n" << r.output;
    const std::string expected = Replace(Replace(c.message, "{F}", file), "{D}", kDir);
    EXPECT_NE(r.output.find(expected), std::string::npos)
        << "expected: " << expected << "\noutput: " << r.output;
    if (c.exit_code != 0) {
      EXPECT_FALSE(fs::exists(out)) << "partial output left: " << out;
    } else {
      EXPECT_TRUE(fs::exists(out)) << "no output written: " << out;
    }
  }
  // Every corpus file is used by some case (valid_* are companions).
  for (const auto& e : fs::directory_iterator(kDir)) {
    const std::string name = e.path().filename().string();
    if (name == "cases.tsv" || name == "make_corpus.py" || name.rfind("valid_", 0) == 0)
      continue;
    bool used = false;
    for (const std::string& f : files_listed) used = used || f == name;
    EXPECT_TRUE(used) << name << " is in the corpus but not in cases.tsv";
  }
}

}  // namespace
