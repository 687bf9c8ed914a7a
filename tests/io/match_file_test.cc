#include "ncsfm/io/match_file.h"

#include <limits>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io_test_util.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Pair;
using ::testing::StartsWith;
using testing_io::SameBits;

class MatchFileTest : public testing_io::ScratchDirTest {};

TEST(ParseMatchText, ReadsRowsMetadataAndLineNumbers) {
  const std::string text =
      "# units: px\r\n"
      "# pixel_origin: corner\r\n"
      "\r\n"
      "10.5, 20 ,\t-3 4e2\r\n"
      "# units: not metadata any more\n"
      "0 0 0 0\n";
  PixelMatches m;
  std::string error;
  ASSERT_TRUE(ParseMatchText(text, "m.txt", &m, &error)) << error;
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m.pixels1[0], Eigen::Vector2d(10.5, 20));
  EXPECT_EQ(m.pixels2[0], Eigen::Vector2d(-3, 400));
  EXPECT_EQ(m.pixels1[1], Eigen::Vector2d(0, 0));
  EXPECT_THAT(m.line_numbers, ElementsAre(4, 6));
  EXPECT_THAT(m.metadata, ElementsAre(Pair("units", "px"), Pair("pixel_origin", "corner")));
}

struct MatchErrorCase {
  const char* label;
  std::string text;
  std::string error;
};

std::ostream& operator<<(std::ostream& os, const MatchErrorCase& c) { return os << c.label; }

class MatchTextErrorTest : public ::testing::TestWithParam<MatchErrorCase> {};

TEST_P(MatchTextErrorTest, ReportsFileLineAndReasonAndReadsNothing) {
  const MatchErrorCase& c = GetParam();
  PixelMatches m;
  ASSERT_TRUE(ParseMatchText("# a: b\n1 2 3 4\n", "old", &m, nullptr));
  std::string error;
  EXPECT_FALSE(ParseMatchText(c.text, "m.txt", &m, &error));
  EXPECT_EQ(error, c.error);
  EXPECT_TRUE(m.pixels1.empty());
  EXPECT_TRUE(m.pixels2.empty());
  EXPECT_TRUE(m.line_numbers.empty());
  EXPECT_TRUE(m.metadata.empty());
}

INSTANTIATE_TEST_SUITE_P(
    AllErrors, MatchTextErrorTest,
    ::testing::Values(
        MatchErrorCase{"ThreeNumbers", "1 2 3\n", "m.txt:1: expected 4 numbers, found 3"},
        MatchErrorCase{"FiveNumbers", "1 2 3 4\n1 2 3 4 5\n", "m.txt:2: expected 4 numbers, found 5"},
        MatchErrorCase{"NaN", "1 nan 3 4\n", "m.txt:1: field 2 (y1): not a finite number 'nan'"},
        MatchErrorCase{"Inf", "1 2 inf 4\n", "m.txt:1: field 3 (x2): not a finite number 'inf'"},
        MatchErrorCase{"Overflow", "1 2 3 1e999\n",
                       "m.txt:1: field 4 (y2): not a finite number '1e999' (too large for a double)"},
        MatchErrorCase{"Garbage", "1px 2 3 4\n", "m.txt:1: field 1 (x1): not a number '1px'"},
        MatchErrorCase{"EmptyField", "1,,2,3,4\n",
                       "m.txt:1: field 2 (y1): empty (two commas in a row, or a comma at the start or end of "
                       "the line)"},
        MatchErrorCase{"Empty", "", "m.txt: no matches (the file is empty)"},
        MatchErrorCase{"CommentsOnly", "# units: px\n#\n",
                       "m.txt: no matches (2 lines, none of them a data line)"}),
    [](const ::testing::TestParamInfo<MatchErrorCase>& info) { return std::string(info.param.label); });

TEST(ParseMatchText, ZeroPixelsAreFineAndNoKeyIsSpecial) {
  // Unlike ray files, there is no zero-direction rule and `camera` is free text here.
  PixelMatches m;
  std::string error;
  ASSERT_TRUE(ParseMatchText("# camera: pinhole\n# camera: again\n0 0 0 0\n", "m.txt", &m, &error)) << error;
  EXPECT_EQ(m.metadata.size(), 2u);
}

TEST_F(MatchFileTest, RoundTripIsBitExact) {
  Random rng(21);
  PixelMatches m;
  for (int i = 0; i < 2000; ++i) {
    // One draw per statement (the order inside one expression is unspecified: GCC and clang differ).
    const double y1 = rng.Uniform(0, 3000), x1 = rng.Uniform(-10, 4000);
    m.pixels1.emplace_back(x1, y1);
    const double y2 = rng.Normal() * 1e-5, x2 = rng.Normal() * 1e5;
    m.pixels2.emplace_back(x2, y2);
  }
  m.pixels1.emplace_back(-0.0, std::numeric_limits<double>::denorm_min());
  m.pixels2.emplace_back(std::numeric_limits<double>::max(), -std::numeric_limits<double>::max());
  m.metadata = {{"units", "px"}, {"image1", "left 0001.png"}};
  std::string error;
  ASSERT_TRUE(WriteMatchFile(Path("m.txt"), m, &error)) << error;
  PixelMatches read;
  ASSERT_TRUE(ReadMatchFile(Path("m.txt"), &read, &error)) << error;
  ASSERT_EQ(read.size(), m.size());
  for (std::size_t i = 0; i < m.size(); ++i) {
    for (int k = 0; k < 2; ++k) {
      ASSERT_TRUE(SameBits(read.pixels1[i][k], m.pixels1[i][k])) << i;
      ASSERT_TRUE(SameBits(read.pixels2[i][k], m.pixels2[i][k])) << i;
    }
    EXPECT_EQ(read.line_numbers[i], static_cast<int>(i) + 4);
  }
  EXPECT_EQ(read.metadata, m.metadata);
  EXPECT_THAT(ReadAll(Path("m.txt")), StartsWith("# units: px\n# image1: left 0001.png\n# x1 y1 x2 y2\n"));
}

TEST_F(MatchFileTest, StreamMatchesRead) {
  WriteRaw(Path("m.txt"), "# k: v\n1 2 3 4\n5,6,7,8\n");
  std::vector<int> lines;
  FileMetadata metadata;
  std::string error;
  ASSERT_TRUE(StreamMatchFile(
      Path("m.txt"),
      [&](const Eigen::Vector2d& p1, const Eigen::Vector2d& p2, int line, std::string*) {
        EXPECT_EQ(metadata.size(), 1u);
        EXPECT_EQ(p2 - p1, Eigen::Vector2d(2, 2));
        lines.push_back(line);
        return true;
      },
      &metadata, &error))
      << error;
  EXPECT_THAT(lines, ElementsAre(2, 3));
  EXPECT_FALSE(StreamMatchFile(
      Path("m.txt"), [](const Eigen::Vector2d&, const Eigen::Vector2d&, int, std::string*) { return false; },
      nullptr, &error));
  EXPECT_EQ(error, Path("m.txt") + ":2: row rejected");
}

TEST_F(MatchFileTest, FileErrors) {
  PixelMatches m;
  std::string error;
  EXPECT_FALSE(ReadMatchFile(Path("none.txt"), &m, &error));
  EXPECT_EQ(error, Path("none.txt") + ": cannot open: No such file or directory");
  WriteRaw(Path("bad.txt"), "1 2 3 4\n1 2 3 -inf\n");
  EXPECT_FALSE(ReadMatchFile(Path("bad.txt"), &m, &error));
  EXPECT_EQ(error, Path("bad.txt") + ":2: field 4 (y2): not a finite number '-inf'");
  EXPECT_TRUE(m.empty());
}

TEST_F(MatchFileTest, WriterRefusesBadData) {
  PixelMatches m;
  std::string error;
  EXPECT_FALSE(WriteMatchFile(Path("m.txt"), m, &error));
  EXPECT_EQ(error, Path("m.txt") + ": cannot write: no matches to write (a file without data lines cannot be "
                                   "read back)");
  m.pixels1 = {Eigen::Vector2d(1, 2)};
  EXPECT_FALSE(WriteMatchFile(Path("m.txt"), m, &error));
  EXPECT_EQ(error, Path("m.txt") + ": cannot write: pixels1 has 1 points but pixels2 has 0");
  m.pixels2 = {Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 0)};
  EXPECT_FALSE(WriteMatchFile(Path("m.txt"), m, &error));
  EXPECT_EQ(error, Path("m.txt") + ": cannot write: row 0, field 3 (x2): not a finite number (nan)");
  m.pixels2 = {Eigen::Vector2d(0, 0)};
  m.metadata = {{"k", "line\nbreak"}};
  EXPECT_FALSE(WriteMatchFile(Path("m.txt"), m, &error));
  EXPECT_EQ(error, Path("m.txt") + ": cannot write: metadata 'k': the value contains a line break");
  EXPECT_TRUE(ListDir().empty());
}

TEST_F(MatchFileTest, AtomicWriteFailuresLeaveNothingBehind) {
  PixelMatches m;
  m.pixels1 = {Eigen::Vector2d(1, 2)};
  m.pixels2 = {Eigen::Vector2d(3, 4)};
  std::string error;
  EXPECT_FALSE(WriteMatchFile(Path("missing/m.txt"), m, &error));
  EXPECT_THAT(error, StartsWith(Path("missing/m.txt") + ": cannot create a temporary file"));
  EXPECT_THAT(error, HasSubstr("No such file or directory"));
  EXPECT_TRUE(ListDir().empty());

  ASSERT_TRUE(WriteMatchFile(Path("m.txt"), m, &error)) << error;
  m.pixels2[0] = Eigen::Vector2d(5, 6);
  ASSERT_TRUE(WriteMatchFile(Path("m.txt"), m, &error)) << error;
  PixelMatches read;
  ASSERT_TRUE(ReadMatchFile(Path("m.txt"), &read, &error)) << error;
  EXPECT_EQ(read.pixels2[0], Eigen::Vector2d(5, 6));
  EXPECT_THAT(ListDir(), ElementsAre("m.txt"));
}

}  // namespace
}  // namespace ncsfm
