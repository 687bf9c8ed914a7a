#include "ncsfm/util/atomic_file.h"

#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace ncsfm {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::filesystem::create_directories(::testing::TempDir());
    std::string pattern = ::testing::TempDir() + "ncsfm_atomic_XXXXXX";
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr) << std::strerror(errno);
    dir_ = pattern;
  }
  void TearDown() override {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }
  std::vector<std::string> ListDir() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
  }
  static std::string ReadAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  std::string dir_;
};

TEST_F(AtomicFileTest, WritesAndReplaces) {
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(Path("f"), "first", &error)) << error;
  EXPECT_EQ(ReadAll(Path("f")), "first");
  const std::string binary("a\0b\r\n", 5);
  ASSERT_TRUE(WriteFileAtomically(Path("f"), binary, &error)) << error;
  EXPECT_EQ(ReadAll(Path("f")), binary);
  ASSERT_TRUE(WriteFileAtomically(Path("f"), "", &error)) << error;
  EXPECT_EQ(ReadAll(Path("f")), "");
  EXPECT_THAT(ListDir(), ElementsAre("f"));
}

TEST_F(AtomicFileTest, UsesTheUmaskNotPrivatePermissions) {
  const mode_t old_mask = ::umask(022);
  std::string error;
  const bool ok = WriteFileAtomically(Path("f"), "x", &error);
  ::umask(old_mask);
  ASSERT_TRUE(ok) << error;
  struct stat st;
  ASSERT_EQ(::stat(Path("f").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
}

TEST_F(AtomicFileTest, MissingDirectory) {
  std::string error;
  EXPECT_FALSE(WriteFileAtomically(Path("a/b/f"), "x", &error));
  EXPECT_EQ(error, Path("a/b/f") + ": cannot create a temporary file in '" + Path("a/b") +
                       "': No such file or directory");
  EXPECT_TRUE(ListDir().empty());
}

TEST_F(AtomicFileTest, TargetIsADirectory) {
  ASSERT_EQ(::mkdir(Path("d").c_str(), 0755), 0);
  ASSERT_TRUE(WriteFileAtomically(Path("d/inside"), "keep", nullptr));
  std::string error;
  EXPECT_FALSE(WriteFileAtomically(Path("d"), "x", &error));
  EXPECT_THAT(error, StartsWith(Path("d") + ": cannot rename temporary file '" + Path(".d.tmp-")));
  EXPECT_THAT(ListDir(), ElementsAre("d"));  // the temporary file is gone
  EXPECT_EQ(ReadAll(Path("d/inside")), "keep");
  EXPECT_FALSE(WriteFileAtomically(Path("d/"), "x", &error));
  EXPECT_THAT(error, HasSubstr("Is a directory"));
}

TEST_F(AtomicFileTest, ConcurrentWritersNeverLeaveAMixedFile) {
  const std::string a(1 << 16, 'a'), b(1 << 16, 'b');
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < 20; ++i) WriteFileAtomically(Path("f"), t % 2 ? a : b, nullptr);
    });
  }
  for (std::thread& t : threads) t.join();
  const std::string final_text = ReadAll(Path("f"));
  EXPECT_TRUE(final_text == a || final_text == b);
  EXPECT_THAT(ListDir(), ElementsAre("f"));
}

TEST_F(AtomicFileTest, BareFileNameUsesTheCurrentDirectory) {
  const std::filesystem::path old_cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir_);
  std::string error;
  const bool ok = WriteFileAtomically("plain.txt", "p", &error);
  std::filesystem::current_path(old_cwd);
  ASSERT_TRUE(ok) << error;
  EXPECT_EQ(ReadAll(Path("plain.txt")), "p");
}

}  // namespace
}  // namespace ncsfm

namespace ncsfm {
namespace {

TEST(ReadFileToString, ReadsWhatWasWrittenAndNamesMissingFiles) {
  const std::string path = ::testing::TempDir() + "/ncsfm_read_file_to_string.bin";
  const std::string bytes("a\0b\r\nc", 6);
  std::string error;
  ASSERT_TRUE(WriteFileAtomically(path, bytes, &error)) << error;
  std::string read = "unchanged";
  ASSERT_TRUE(ReadFileToString(path, &read, &error)) << error;
  EXPECT_EQ(read, bytes);
  read = "unchanged";
  EXPECT_FALSE(ReadFileToString(path + ".missing", &read, &error));
  EXPECT_NE(error.find(path + ".missing: cannot open"), std::string::npos) << error;
  EXPECT_EQ(read, "unchanged");
}

}  // namespace
}  // namespace ncsfm
