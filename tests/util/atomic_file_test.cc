#include "ncsfm/util/atomic_file.h"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

namespace ncsfm {
namespace {

// Unique per process: several test runs may share the temporary directory.
std::string Unique(const std::string& name) { return name + "_" + std::to_string(::getpid()); }

// Files in `dir` whose name starts with `prefix`.
int CountFilesWithPrefix(const std::string& dir, const std::string& prefix) {
  int count = 0;
  DIR* d = opendir(dir.c_str());
  if (!d) return -1;
  while (dirent* e = readdir(d)) {
    if (std::string(e->d_name).rfind(prefix, 0) == 0) ++count;
  }
  closedir(d);
  return count;
}

TEST(AtomicFile, WritesReplacesAndLeavesNoTemporaries) {
  const std::string dir = ::testing::TempDir() + "/" + Unique("atomic_file_test_dir");
  mkdir(dir.c_str(), 0755);
  const std::string path = dir + "/out.txt";
  std::string error, contents;
  ASSERT_TRUE(WriteFileAtomically(path, "first", &error)) << error;
  ASSERT_TRUE(ReadFileToString(path, &contents, &error));
  EXPECT_EQ(contents, "first");
  const std::string binary("a\0b\n\xff", 5);
  ASSERT_TRUE(WriteFileAtomically(path, binary, &error)) << error;
  ASSERT_TRUE(ReadFileToString(path, &contents, &error));
  EXPECT_EQ(contents, binary);
  EXPECT_EQ(CountFilesWithPrefix(dir, "out.txt"), 1);  // no leftover out.txt.tmp.*
  std::remove(path.c_str());
}

TEST(AtomicFile, FailureNamesThePathAndKeepsTheOldFile) {
  std::string error;
  EXPECT_FALSE(WriteFileAtomically("/nonexistent_dir_for_ncsfm/x.json", "data", &error));
  EXPECT_NE(error.find("/nonexistent_dir_for_ncsfm/x.json"), std::string::npos) << error;
  // Renaming onto a directory fails: the directory is untouched and the temporary file is removed.
  const std::string dir = ::testing::TempDir() + "/" + Unique("atomic_file_test_target");
  mkdir(dir.c_str(), 0755);
  EXPECT_FALSE(WriteFileAtomically(dir, "data", &error));
  EXPECT_NE(error.find("rename"), std::string::npos) << error;
  struct stat st;
  ASSERT_EQ(stat(dir.c_str(), &st), 0);
  EXPECT_TRUE(S_ISDIR(st.st_mode));
  EXPECT_EQ(CountFilesWithPrefix(::testing::TempDir(), Unique("atomic_file_test_target") + ".tmp"), 0);
  std::string contents;
  EXPECT_FALSE(ReadFileToString("/nonexistent_dir_for_ncsfm/x.json", &contents, &error));
  EXPECT_NE(error.find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace ncsfm
