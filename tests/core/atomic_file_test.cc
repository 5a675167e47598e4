#include "core/io/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/test_util/temp_dir.h"

namespace bridgenav::io {
namespace {

namespace fs = std::filesystem;

int CountEntries(const std::string& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++n;
  }
  return n;
}

TEST(AtomicFileTest, WriterLeavesNothingWithoutCommit) {
  const ::bridgenav::testing::TempDir temp_dir("bridgenav_atomic");
  const std::string dir = temp_dir.File("writer");  // not created yet
  ASSERT_TRUE(MakeDirectories(dir).ok());
  {
    AtomicFileWriter w;
    ASSERT_TRUE(w.Open(dir + "/a.txt").ok());
    w.stream() << "partial";
  }  // destroyed without Commit()
  EXPECT_EQ(CountEntries(dir), 0);
  ASSERT_TRUE(WriteFileAtomically(dir + "/b.txt", "whole\n").ok());
  std::ifstream in(dir + "/b.txt");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "whole");
  EXPECT_EQ(CountEntries(dir), 1);
}

TEST(AtomicFileTest, StagedDirectoryCommitsAllOrNothing) {
  const ::bridgenav::testing::TempDir temp_dir("bridgenav_atomic");
  const std::string dir = temp_dir.File("staged");  // not created yet
  {
    StagedDirectory staged;
    ASSERT_TRUE(staged.Open(dir).ok());
    ASSERT_TRUE(WriteFileAtomically(staged.Path("one.csv"), "1\n").ok());
    ASSERT_TRUE(WriteFileAtomically(staged.Path("two.csv"), "2\n").ok());
    // Not committed yet: only the hidden staging directory exists.
    EXPECT_FALSE(fs::exists(dir + "/one.csv"));
  }  // an error path: destroyed without CommitAll()
  // The directory Open() created goes too (issue 10, defect 8: an empty
  // output directory was left behind).
  EXPECT_FALSE(fs::exists(dir));
  {  // A directory that existed before is kept, empty.
    fs::create_directories(dir);
    StagedDirectory staged;
    ASSERT_TRUE(staged.Open(dir).ok());
    ASSERT_TRUE(WriteFileAtomically(staged.Path("one.csv"), "1\n").ok());
    // Messages name the target directory, not the staging one.
    const Status st = staged.InTarget(Status::Error(staged.Path("one.csv") + ": full"));
    EXPECT_EQ(st.message(), dir + "/one.csv: full");
  }
  EXPECT_TRUE(fs::is_directory(dir));
  EXPECT_EQ(CountEntries(dir), 0);

  StagedDirectory staged;
  ASSERT_TRUE(staged.Open(dir).ok());
  ASSERT_TRUE(WriteFileAtomically(staged.Path("one.csv"), "1\n").ok());
  ASSERT_TRUE(WriteFileAtomically(staged.Path("two.csv"), "2\n").ok());
  ASSERT_TRUE(staged.CommitAll().ok());
  EXPECT_TRUE(fs::exists(dir + "/one.csv"));
  EXPECT_TRUE(fs::exists(dir + "/two.csv"));
  EXPECT_EQ(CountEntries(dir), 2);  // staging directory removed
}

}  // namespace
}  // namespace bridgenav::io
