#ifndef NCSFM_TESTS_IO_IO_TEST_UTIL_H_
#define NCSFM_TESTS_IO_IO_TEST_UTIL_H_

// Helpers shared by the io tests: a fresh scratch directory per test (under ::testing::TempDir(),
// which CMake points into the build tree via TEST_TMPDIR) and raw file access.

#include <stdlib.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace ncsfm {
namespace testing_io {

class ScratchDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::filesystem::create_directories(::testing::TempDir());
    std::string pattern = ::testing::TempDir() + "ncsfm_io_XXXXXX";
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr) << pattern << ": " << std::strerror(errno);
    dir_ = pattern;
  }
  void TearDown() override {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }

  std::string Path(const std::string& name) const { return dir_ + "/" + name; }

  // Names of the entries of the scratch directory (hidden ones included), sorted.
  std::vector<std::string> ListDir() const {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
      names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  static std::string ReadAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  static void WriteRaw(const std::string& path, const std::string& contents) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << contents;
    ASSERT_TRUE(out.good()) << path;
  }

  std::string dir_;
};

// Same bits (distinguishes -0.0 from 0.0, compares subnormals exactly).
inline bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

}  // namespace testing_io
}  // namespace ncsfm

#endif  // NCSFM_TESTS_IO_IO_TEST_UTIL_H_
