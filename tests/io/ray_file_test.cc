#include "ncsfm/io/ray_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io_test_util.h"
#include "ncsfm/classify/camera_class.h"
#include "ncsfm/testing/synthetic_scene.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Pair;
using ::testing::StartsWith;
using testing_io::SameBits;

constexpr char kRow[] = "0 0 0 0 0 1 1 0 0 0 0 1\n";

void ExpectSameRay(const Ray& a, const Ray& b) {
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(SameBits(a.origin[k], b.origin[k])) << a.origin[k] << " vs " << b.origin[k];
    EXPECT_TRUE(SameBits(a.direction[k], b.direction[k])) << a.direction[k] << " vs " << b.direction[k];
  }
}

void ExpectSameRays(const RayCorrespondences& a, const RayCorrespondences& b) {
  ASSERT_EQ(a.rays1.size(), b.rays1.size());
  ASSERT_EQ(a.rays2.size(), b.rays2.size());
  for (std::size_t i = 0; i < a.rays1.size(); ++i) {
    ExpectSameRay(a.rays1[i], b.rays1[i]);
    ExpectSameRay(a.rays2[i], b.rays2[i]);
  }
}

class RayFileTest : public testing_io::ScratchDirTest {};

// ---- Reading: lexical rules.

TEST(ParseRayText, ReadsOneRowWithItsLineNumber) {
  RayCorrespondences data;
  std::string error;
  ASSERT_TRUE(ParseRayText("1 2 3 4 5 6 7 8 9 10 11 12\n", "t.rays", &data, &error)) << error;
  ASSERT_EQ(data.size(), 1u);
  EXPECT_EQ(data.rays1[0].origin, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(data.rays1[0].direction, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(data.rays2[0].origin, Eigen::Vector3d(7, 8, 9));
  EXPECT_EQ(data.rays2[0].direction, Eigen::Vector3d(10, 11, 12));
  EXPECT_THAT(data.line_numbers, ElementsAre(1));
  EXPECT_TRUE(data.metadata.empty());
}

TEST(ParseRayText, AcceptsSpacesTabsCommasInAnyMix) {
  const std::string text =
      "1,2,3,4,5,6,7,8,9,10,11,12\n"
      "1\t2\t3\t4\t5\t6\t7\t8\t9\t10\t11\t12\n"
      "  1 ,2 ,\t3  4\t\t5, 6,7 , 8 9,10\t,11 12  \t\n"
      "+1 2.0 3e0 .4e1 5. 6 7 8 9 10 11 1.2E+1\n";
  RayCorrespondences data;
  std::string error;
  ASSERT_TRUE(ParseRayText(text, "t.rays", &data, &error)) << error;
  ASSERT_EQ(data.size(), 4u);
  for (std::size_t i = 0; i < data.size(); ++i) {
    EXPECT_EQ(data.rays1[i].origin, Eigen::Vector3d(1, 2, 3)) << "row " << i;
    EXPECT_EQ(data.rays1[i].direction, Eigen::Vector3d(4, 5, 6)) << "row " << i;
    EXPECT_EQ(data.rays2[i].origin, Eigen::Vector3d(7, 8, 9)) << "row " << i;
    EXPECT_EQ(data.rays2[i].direction, Eigen::Vector3d(10, 11, 12)) << "row " << i;
  }
}

TEST(ParseRayText, SkipsBlankAndCommentLinesAndAcceptsCrLf) {
  const std::string text = std::string("# comment\r\n\r\n") + "0 0 0 0 0 1 1 0 0 0 0 1\r\n" + "   \t\r\n" +
                           "  # indented comment\r\n" + "0 0 0 0 0 2 1 0 0 0 0 2";  // no final newline
  RayCorrespondences data;
  std::string error;
  ASSERT_TRUE(ParseRayText(text, "t.rays", &data, &error)) << error;
  ASSERT_EQ(data.size(), 2u);
  EXPECT_THAT(data.line_numbers, ElementsAre(3, 6));
  EXPECT_EQ(data.rays1[1].direction, Eigen::Vector3d(0, 0, 2));
  EXPECT_EQ(data.rays2[1].direction, Eigen::Vector3d(0, 0, 2));
}

TEST(ParseRayText, SkipsUtf8ByteOrderMark) {
  RayCorrespondences data;
  std::string error;
  ASSERT_TRUE(ParseRayText(std::string("\xEF\xBB\xBF# units: m\n") + kRow, "t.rays", &data, &error)) << error;
  EXPECT_EQ(data.units(), "m");
  EXPECT_EQ(data.size(), 1u);
}

TEST(ParseRayText, KeepsMetadataInOrderAndTreatsLaterHashLinesAsComments) {
  const std::string text = std::string(
                               "# units: m\n"
                               "#camera:axial\n"
                               "# source :  rig 7, take 2 \t\n"
                               "# weird-key.v2: x: y\n"
                               "# empty:\n"
                               "# written by numpy\n"
                               "#: no key\n"
                               "# two words: not metadata\n") +
                           kRow + "# units: cm\n# after: data\n" + kRow;
  RayCorrespondences data;
  std::string error;
  ASSERT_TRUE(ParseRayText(text, "t.rays", &data, &error)) << error;
  EXPECT_THAT(data.metadata, ElementsAre(Pair("units", "m"), Pair("camera", "axial"),
                                         Pair("source", "rig 7, take 2"), Pair("weird-key.v2", "x: y"),
                                         Pair("empty", "")));
  EXPECT_EQ(data.units(), "m");
  EXPECT_EQ(data.camera_hint(), "axial");
  EXPECT_EQ(data.source(), "rig 7, take 2");
  EXPECT_EQ(FindMetadata(data.metadata, "weird-key.v2"), "x: y");
  EXPECT_EQ(FindMetadata(data.metadata, "after"), std::nullopt);
  EXPECT_EQ(data.size(), 2u);
}

TEST(ParseRayText, KnownKeysAreOptional) {
  RayCorrespondences data;
  std::string error;
  ASSERT_TRUE(ParseRayText(kRow, "t.rays", &data, &error)) << error;
  EXPECT_EQ(data.units(), std::nullopt);
  EXPECT_EQ(data.camera_hint(), std::nullopt);
  EXPECT_EQ(data.source(), std::nullopt);
}

TEST(ParseRayText, AcceptsEveryCameraFamilyAsHint) {
  for (const char* family : {"central", "axial", "x-slit", "non-central"}) {
    RayCorrespondences data;
    std::string error;
    ASSERT_TRUE(ParseRayText(std::string("# camera: ") + family + "\n" + kRow, "t.rays", &data, &error))
        << error;
    EXPECT_EQ(data.camera_hint(), family);
  }
}

TEST(ParseRayText, UnderflowReadsAsSignedZeroAndSubnormalsAreKept) {
  RayCorrespondences data;
  std::string error;
  ASSERT_TRUE(ParseRayText("1e-999 -1e-999 4.9e-324 0 0 1 -0 2.2250738585072014e-308 0 0 0 1\n", "t.rays",
                           &data, &error))
      << error;
  EXPECT_TRUE(SameBits(data.rays1[0].origin.x(), 0.0));
  EXPECT_TRUE(SameBits(data.rays1[0].origin.y(), -0.0));
  EXPECT_TRUE(SameBits(data.rays1[0].origin.z(), std::numeric_limits<double>::denorm_min()));
  EXPECT_TRUE(SameBits(data.rays2[0].origin.x(), -0.0));
  EXPECT_TRUE(SameBits(data.rays2[0].origin.y(), std::numeric_limits<double>::min()));
}

TEST(ParseRayText, DirectionsAreNotNormalised) {
  RayCorrespondences data;
  std::string error;
  ASSERT_TRUE(ParseRayText("0 0 0 3 0 4 0 0 0 -1e-100 0 0\n", "t.rays", &data, &error)) << error;
  EXPECT_EQ(data.rays1[0].direction, Eigen::Vector3d(3, 0, 4));
  EXPECT_EQ(data.rays2[0].direction, Eigen::Vector3d(-1e-100, 0, 0));
}

// ---- Reading: every error case, with the exact message.

struct ErrorCase {
  const char* label;
  std::string text;
  std::string error;
};

std::ostream& operator<<(std::ostream& os, const ErrorCase& c) { return os << c.label; }

class RayTextErrorTest : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(RayTextErrorTest, ReportsFileLineAndReasonAndReadsNothing) {
  const ErrorCase& c = GetParam();
  RayCorrespondences data;
  // Pre-filled: a failed read must leave it empty, not keep old or half-read rows.
  ASSERT_TRUE(ParseRayText(std::string("# units: m\n") + kRow + kRow, "old.rays", &data, nullptr));
  std::string error;
  EXPECT_FALSE(ParseRayText(c.text, "t.rays", &data, &error));
  EXPECT_EQ(error, c.error);
  EXPECT_TRUE(data.rays1.empty());
  EXPECT_TRUE(data.rays2.empty());
  EXPECT_TRUE(data.line_numbers.empty());
  EXPECT_TRUE(data.metadata.empty());
}

const std::string kEmptyField = ": empty (two commas in a row, or a comma at the start or end of the line)";

INSTANTIATE_TEST_SUITE_P(
    AllErrors, RayTextErrorTest,
    ::testing::Values(
        ErrorCase{"ElevenNumbers", "0 0 0 0 0 1 1 0 0 0 0\n", "t.rays:1: expected 12 numbers, found 11"},
        ErrorCase{"ThirteenNumbers", "0 0 0 0 0 1 1 0 0 0 0 1 5\n", "t.rays:1: expected 12 numbers, found 13"},
        ErrorCase{"OneNumber", std::string(kRow) + "7\n", "t.rays:2: expected 12 numbers, found 1"},
        ErrorCase{"InlineCommentIsNotAllowed", "0 0 0 0 0 1 1 0 0 0 0 1 # note\n",
                  "t.rays:1: expected 12 numbers, found 14"},
        ErrorCase{"NaN", std::string("# units: m\n") + kRow + "0 0 0 0 nan 1 1 0 0 0 0 1\n",
                  "t.rays:3: field 5 (d1y): not a finite number 'nan'"},
        ErrorCase{"NaNUpperCase", "NaN 0 0 0 0 1 1 0 0 0 0 1\n",
                  "t.rays:1: field 1 (o1x): not a finite number 'NaN'"},
        ErrorCase{"NegativeNaN", "0 0 0 0 0 1 1 0 0 0 0 -nan\n",
                  "t.rays:1: field 12 (d2z): not a finite number '-nan'"},
        ErrorCase{"Inf", "0 0 0 0 0 1 inf 0 0 0 0 1\n", "t.rays:1: field 7 (o2x): not a finite number 'inf'"},
        ErrorCase{"MinusInfinity", "0 0 0 0 0 1 1 -Infinity 0 0 0 1\n",
                  "t.rays:1: field 8 (o2y): not a finite number '-Infinity'"},
        ErrorCase{"PlusInf", "0 0 +inf 0 0 1 1 0 0 0 0 1\n",
                  "t.rays:1: field 3 (o1z): not a finite number '+inf'"},
        ErrorCase{"Overflow", "0 0 0 0 0 1 1 0 0 0 0 1e999\n",
                  "t.rays:1: field 12 (d2z): not a finite number '1e999' (too large for a double)"},
        ErrorCase{"NegativeOverflow", "0 0 0 -1e999 0 1 1 0 0 0 0 1\n",
                  "t.rays:1: field 4 (d1x): not a finite number '-1e999' (too large for a double)"},
        ErrorCase{"JustAboveDblMax", "0 0 0 0 0 1 1.7976931348623159e308 0 0 0 0 1\n",
                  "t.rays:1: field 7 (o2x): not a finite number '1.7976931348623159e308' (too large for a "
                  "double)"},
        ErrorCase{"TrailingGarbage", "1.0x 0 0 0 0 1 1 0 0 0 0 1\n", "t.rays:1: field 1 (o1x): not a number '1.0x'"},
        ErrorCase{"Hex", "0 0x10 0 0 0 1 1 0 0 0 0 1\n", "t.rays:1: field 2 (o1y): not a number '0x10'"},
        ErrorCase{"FortranExponent", "0 0 0 0 0 1d0 1 0 0 0 0 1\n",
                  "t.rays:1: field 6 (d1z): not a number '1d0'"},
        ErrorCase{"DanglingExponent", "0 0 0 0 0 1e 1 0 0 0 0 1\n", "t.rays:1: field 6 (d1z): not a number '1e'"},
        ErrorCase{"DoubleSign", "0 0 0 0 0 1 1 --1 0 0 0 1\n", "t.rays:1: field 8 (o2y): not a number '--1'"},
        ErrorCase{"PlusMinus", "0 0 0 0 0 1 1 0 +-1 0 0 1\n", "t.rays:1: field 9 (o2z): not a number '+-1'"},
        ErrorCase{"LoneDot", "0 0 0 0 0 1 1 0 0 . 0 1\n", "t.rays:1: field 10 (d2x): not a number '.'"},
        ErrorCase{"LoneMinus", "0 0 0 0 0 1 1 0 0 0 - 1\n", "t.rays:1: field 11 (d2y): not a number '-'"},
        ErrorCase{"Word", "o1x o1y o1z d1x d1y d1z o2x o2y o2z d2x d2y d2z\n",
                  "t.rays:1: field 1 (o1x): not a number 'o1x'"},
        ErrorCase{"NonAsciiIsEscaped", "0 0 0 0 0 1 1 0 0 0 0 1\xC2\xB5\n",
                  "t.rays:1: field 12 (d2z): not a number '1\\xC2\\xB5'"},
        ErrorCase{"LongTokenIsCut", "0 0 0 0 0 1 1 0 0 0 0 " + std::string(50, '7') + "x\n",
                  "t.rays:1: field 12 (d2z): not a number '" + std::string(40, '7') + "...'"},
        ErrorCase{"TwoCommas", "0,0,,0,0,1,1,0,0,0,0,1\n", "t.rays:1: field 3 (o1z)" + kEmptyField},
        ErrorCase{"TwoCommasWithBlanks", "0,0 , \t, 0 0 1 1 0 0 0 0 1\n", "t.rays:1: field 3 (o1z)" + kEmptyField},
        ErrorCase{"LeadingComma", " ,0 0 0 0 0 1 1 0 0 0 0 1\n", "t.rays:1: field 1 (o1x)" + kEmptyField},
        ErrorCase{"TrailingComma", "0,0,0,0,0,1,1,0,0,0,0,1,\n", "t.rays:1: field 13" + kEmptyField},
        ErrorCase{"ZeroDirectionView1", "1 2 3 0 0 0 1 0 0 0 0 1\n", "t.rays:1: view 1 direction is zero"},
        ErrorCase{"ZeroDirectionView2", std::string(kRow) + "\n# c\n1 2 3 0 0 1 1 0 0 -0 0 0.0e5\n",
                  "t.rays:4: view 2 direction is zero"},
        ErrorCase{"UnderflowToZeroDirection", "0 0 0 1e-999 0 0 1 0 0 0 0 1\n",
                  "t.rays:1: view 1 direction is zero"},
        ErrorCase{"DirectionTooShort", "0 0 0 0 0 1 0 0 0 1e-200 0 0\n",
                  "t.rays:1: view 2 direction (1e-200, 0, 0) is too short to normalise (its squared length "
                  "underflows a double)"},
        ErrorCase{"DirectionTooLong", "0 0 0 1e200 -1e200 0 0 0 0 0 0 1\n",
                  "t.rays:1: view 1 direction (1e+200, -1e+200, 0) is too long to normalise (its squared "
                  "length overflows a double)"},
        ErrorCase{"UnknownCameraHint", std::string("# units: m\n# camera: pinhole\n") + kRow,
                  "t.rays:2: metadata 'camera': unknown camera family 'pinhole' (expected central, axial, "
                  "x-slit or non-central)"},
        ErrorCase{"CameraHintIsCaseSensitive", std::string("# camera: Central\n") + kRow,
                  "t.rays:1: metadata 'camera': unknown camera family 'Central' (expected central, axial, "
                  "x-slit or non-central)"},
        ErrorCase{"KnownKeyTwice", std::string("# units: m\n# other: 1\n#units: m\n") + kRow,
                  "t.rays:3: metadata key 'units' given twice (first on line 1)"},
        // Regression (fuzz/ray_file): a '\r' left in a metadata value (a line ending in "\r\r\n") was kept,
        // and the writer then refused the value ("contains a line break"): read but not writable.
        ErrorCase{"CarriageReturnInMetadataValue", std::string("# units: m\r\r\n") + kRow,
                  "t.rays:1: metadata 'units': the value contains a carriage return 'm\\x0D' (lines end in \\n "
                  "or \\r\\n)"},
        ErrorCase{"CarriageReturnInsideUnknownValue", std::string("# note: a\rb\n") + kRow,
                  "t.rays:1: metadata 'note': the value contains a carriage return 'a\\x0Db' (lines end in \\n "
                  "or \\r\\n)"},
        ErrorCase{"StopsAtFirstError", std::string(kRow) + "0 0 0\n" + "nan\n",
                  "t.rays:2: expected 12 numbers, found 3"},
        ErrorCase{"CountAfterFieldErrors", "0 0 0 0 0 1 1 0 0 0 0 1 nan x\n", "t.rays:1: expected 12 numbers, found 14"},
        ErrorCase{"LoneCarriageReturnIsNotALineEnd", "0 0 0 0 0 1 1 0 0 0 0 1\r0 0 0 0 0 1 1 0 0 0 0 1\n",
                  "t.rays:1: field 12 (d2z): not a number '1\\x0D0'"},
        ErrorCase{"EmptyText", "", "t.rays: no correspondences (the file is empty)"},
        ErrorCase{"OnlyNewline", "\n", "t.rays: no correspondences (1 line, none of them a data line)"},
        ErrorCase{"CommentsOnly", "# units: m\n\n# just a comment\r\n",
                  "t.rays: no correspondences (3 lines, none of them a data line)"},
        ErrorCase{"LineTooLong", std::string(std::size_t{1} << 21, ' ') + kRow,
                  "t.rays:1: line longer than 1048576 characters"}),
    [](const ::testing::TestParamInfo<ErrorCase>& info) { return std::string(info.param.label); });

TEST(ParseRayText, MutatedInputEitherParsesOrFailsCleanly) {
  // Random byte edits of a valid file: never a crash, never a half-read result, always a located
  // message; whatever is accepted satisfies the reader's own rules.
  const std::string base =
      "# units: m\n# camera: axial\n0.5 -1 2e-3 0 0 1 1,0,0 0 0.25 -1\r\n\n# c\n1 2 3 4 5 6 7 8 9 10 11 12\n";
  const char alphabet[] = "0123456789 .,-+eEnaif#:\t\r\nx";
  Random rng(99);
  int accepted = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text = base;
    const int edits = 1 + static_cast<int>(rng.UniformInt(4));
    for (int e = 0; e < edits; ++e) {
      const std::size_t pos = rng.UniformInt(text.size());
      const char c = alphabet[rng.UniformInt(sizeof(alphabet) - 1)];
      switch (rng.UniformInt(3)) {
        case 0: text[pos] = c; break;
        case 1: text.insert(pos, 1, c); break;
        default: text.erase(pos, 1); break;
      }
    }
    RayCorrespondences data;
    std::string error;
    if (ParseRayText(text, "t.rays", &data, &error)) {
      ++accepted;
      ASSERT_FALSE(data.empty()) << text;
      ASSERT_EQ(data.line_numbers.size(), data.size());
      for (std::size_t i = 0; i < data.size(); ++i) {
        std::string reason;
        ASSERT_TRUE(ValidateRayPair(data.rays1[i], data.rays2[i], &reason)) << reason;
      }
    } else {
      ASSERT_THAT(error, StartsWith("t.rays")) << text;
      ASSERT_TRUE(data.empty() && data.metadata.empty()) << text;
    }
  }
  // Both outcomes occur, so the loop exercises both branches.
  EXPECT_GT(accepted, 100);
  EXPECT_LT(accepted, 2900);
}

// ---- Reading files.

TEST_F(RayFileTest, ReadsAFileLikeTheText) {
  const std::string text = std::string("# units: mm\r\n# camera: x-slit\r\n") + kRow + "# c\n1 2 3 4 5 6 7 8 9 10 11 12";
  WriteRaw(Path("a.rays"), text);
  RayCorrespondences from_file, from_text;
  std::string error;
  ASSERT_TRUE(ReadRayFile(Path("a.rays"), &from_file, &error)) << error;
  ASSERT_TRUE(ParseRayText(text, "a.rays", &from_text, &error)) << error;
  ExpectSameRays(from_file, from_text);
  EXPECT_EQ(from_file.metadata, from_text.metadata);
  EXPECT_EQ(from_file.line_numbers, from_text.line_numbers);
  EXPECT_THAT(from_file.line_numbers, ElementsAre(3, 5));
  EXPECT_EQ(from_file.camera_hint(), "x-slit");
}

TEST_F(RayFileTest, ErrorMessagesNameThePathAndLine) {
  WriteRaw(Path("bad.rays"), std::string(kRow) + kRow + "0 0 0 0 0 1 1 0 0 0 0 inf\n" + kRow);
  RayCorrespondences data;
  std::string error;
  EXPECT_FALSE(ReadRayFile(Path("bad.rays"), &data, &error));
  EXPECT_EQ(error, Path("bad.rays") + ":3: field 12 (d2z): not a finite number 'inf'");
  EXPECT_TRUE(data.empty());
}

TEST_F(RayFileTest, MissingFile) {
  RayCorrespondences data;
  std::string error;
  EXPECT_FALSE(ReadRayFile(Path("missing.rays"), &data, &error));
  EXPECT_EQ(error, Path("missing.rays") + ": cannot open: No such file or directory");
  EXPECT_TRUE(data.empty());
}

TEST_F(RayFileTest, DirectoryIsUnreadable) {
  RayCorrespondences data;
  std::string error;
  EXPECT_FALSE(ReadRayFile(dir_, &data, &error));
  EXPECT_EQ(error, dir_ + ": read error: Is a directory");
}

TEST_F(RayFileTest, EmptyAndCommentOnlyFiles) {
  WriteRaw(Path("empty.rays"), "");
  WriteRaw(Path("comments.rays"), "# units: m\n# nothing else\n");
  RayCorrespondences data;
  std::string error;
  EXPECT_FALSE(ReadRayFile(Path("empty.rays"), &data, &error));
  EXPECT_EQ(error, Path("empty.rays") + ": no correspondences (the file is empty)");
  EXPECT_FALSE(ReadRayFile(Path("comments.rays"), &data, &error));
  EXPECT_EQ(error, Path("comments.rays") + ": no correspondences (2 lines, none of them a data line)");
  EXPECT_TRUE(data.metadata.empty());
}

TEST_F(RayFileTest, TooLongLineInAFile) {
  // Exercises the chunked reader's limit (the line spans several read chunks).
  WriteRaw(Path("long.rays"), std::string(kRow) + "# " + std::string(std::size_t{3} << 20, 'x') + "\n" + kRow);
  RayCorrespondences data;
  std::string error;
  EXPECT_FALSE(ReadRayFile(Path("long.rays"), &data, &error));
  EXPECT_EQ(error, Path("long.rays") + ":2: line longer than 1048576 characters");
}

// ---- Streaming.

TEST_F(RayFileTest, StreamDeliversTheSameRowsAsRead) {
  SyntheticSceneOptions options;
  options.num_correspondences = 300;
  options.seed = 11;
  const SyntheticScene scene = MakeSyntheticScene(options);
  RayCorrespondences written;
  written.rays1 = scene.rays1;
  written.rays2 = scene.rays2;
  written.metadata = {{"units", "m"}, {"camera", "non-central"}};
  std::string error;
  ASSERT_TRUE(WriteRayFile(Path("s.rays"), written, &error)) << error;

  RayCorrespondences read;
  ASSERT_TRUE(ReadRayFile(Path("s.rays"), &read, &error)) << error;
  RayCorrespondences streamed;
  FileMetadata metadata;
  bool metadata_complete_at_first_row = false;
  ASSERT_TRUE(StreamRayFile(
      Path("s.rays"),
      [&](const Ray& r1, const Ray& r2, int line, std::string*) {
        if (streamed.empty()) metadata_complete_at_first_row = metadata.size() == 2;
        streamed.rays1.push_back(r1);
        streamed.rays2.push_back(r2);
        streamed.line_numbers.push_back(line);
        return true;
      },
      &metadata, &error))
      << error;
  EXPECT_TRUE(metadata_complete_at_first_row);
  EXPECT_EQ(metadata, written.metadata);
  ExpectSameRays(streamed, read);
  EXPECT_EQ(streamed.line_numbers, read.line_numbers);
  EXPECT_EQ(read.line_numbers.front(), 4);  // 2 metadata lines and the column comment come first
}

TEST_F(RayFileTest, StreamStopsWhenTheCallbackSaysSo) {
  WriteRaw(Path("s.rays"), std::string(kRow) + kRow + kRow);
  int calls = 0;
  std::string error;
  EXPECT_FALSE(StreamRayFile(
      Path("s.rays"),
      [&](const Ray&, const Ray&, int line, std::string* reason) {
        ++calls;
        if (line == 2) *reason = "enough";
        return line < 2;
      },
      nullptr, &error));
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(error, Path("s.rays") + ":2: enough");

  calls = 0;
  EXPECT_FALSE(StreamRayFile(
      Path("s.rays"), [&](const Ray&, const Ray&, int, std::string*) { return ++calls < 3; }, nullptr, &error));
  EXPECT_EQ(error, Path("s.rays") + ":3: row rejected");
}

TEST_F(RayFileTest, StreamReportsErrorsAfterDeliveringEarlierRows) {
  WriteRaw(Path("s.rays"), std::string(kRow) + kRow + "0 0 0 0 0 0 1 0 0 0 0 1\n" + kRow);
  int calls = 0;
  std::string error;
  EXPECT_FALSE(StreamRayFile(
      Path("s.rays"), [&](const Ray&, const Ray&, int, std::string*) { return ++calls > 0; }, nullptr, &error));
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(error, Path("s.rays") + ":3: view 1 direction is zero");
}

// ---- Writing.

TEST_F(RayFileTest, WritesTheDocumentedText) {
  RayCorrespondences data;
  data.metadata = {{"units", "m"}, {"camera", "central"}, {"note", ""}};
  data.rays1 = {Ray(Eigen::Vector3d(0, -0.0, 1e-300), Eigen::Vector3d(0.1, -0.2, 1))};
  data.rays2 = {Ray(Eigen::Vector3d(123456789012.0, 0.5, -7), Eigen::Vector3d(1.0 / 3.0, 0, -1))};
  std::string error;
  ASSERT_TRUE(WriteRayFile(Path("w.rays"), data, &error)) << error;
  EXPECT_EQ(ReadAll(Path("w.rays")),
            "# units: m\n"
            "# camera: central\n"
            "# note:\n"
            "# o1x o1y o1z d1x d1y d1z o2x o2y o2z d2x d2y d2z\n"
            "0 -0 1e-300 0.1 -0.2 1 123456789012 0.5 -7 0.3333333333333333 0 -1\n");
}

TEST_F(RayFileTest, RoundTripIsBitExact) {
  // Awkward doubles in the origins, moderate ones in the directions (these must be normalisable).
  const double special[] = {0.0,
                            -0.0,
                            0.1,
                            1.0 / 3.0,
                            -2.0 / 3.0,
                            M_PI,
                            std::numeric_limits<double>::denorm_min(),
                            -std::numeric_limits<double>::denorm_min(),
                            std::numeric_limits<double>::min(),
                            std::numeric_limits<double>::max(),
                            -std::numeric_limits<double>::max(),
                            std::numeric_limits<double>::epsilon(),
                            1e-300,
                            9007199254740993.0,
                            -123456.789e-10};
  RayCorrespondences data;
  const int n = static_cast<int>(std::size(special));
  for (int i = 0; i < n; ++i) {
    const double a = special[i], b = special[(i + 5) % n], c = special[(i + 9) % n];
    data.rays1.emplace_back(Eigen::Vector3d(a, b, c), Eigen::Vector3d(1.0 / (i + 1), -0.0, M_PI * i + 1e-17));
    data.rays2.emplace_back(Eigen::Vector3d(c, a, b), Eigen::Vector3d(-1e-150, 1e150, 0.1 * i));
  }
  // And every camera class of the synthetic scenes (random local frames: full-precision values).
  for (const CameraClass c : kAllCameraClasses) {
    SyntheticSceneOptions options;
    options.camera_class = c;
    options.num_correspondences = 40;
    options.noise_rad = 1e-3;
    options.random_local_frames = true;
    options.seed = 5;
    const SyntheticScene scene = MakeSyntheticScene(options);
    data.rays1.insert(data.rays1.end(), scene.rays1.begin(), scene.rays1.end());
    data.rays2.insert(data.rays2.end(), scene.rays2.begin(), scene.rays2.end());
  }
  data.metadata = {{"units", "m"}, {"source", "ray_file_test"}, {"x.y-z_1", "a: b, c"}};

  std::string error;
  ASSERT_TRUE(WriteRayFile(Path("rt.rays"), data, &error)) << error;
  RayCorrespondences read;
  ASSERT_TRUE(ReadRayFile(Path("rt.rays"), &read, &error)) << error;
  ExpectSameRays(read, data);
  EXPECT_EQ(read.metadata, data.metadata);
  ASSERT_EQ(read.line_numbers.size(), data.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read.line_numbers[i], static_cast<int>(i) + 5);  // 3 metadata lines + column comment
  }
  // Writing what was read gives the same bytes.
  ASSERT_TRUE(WriteRayFile(Path("rt2.rays"), read, &error)) << error;
  EXPECT_EQ(ReadAll(Path("rt2.rays")), ReadAll(Path("rt.rays")));
}

TEST_F(RayFileTest, WriterRefusesBadDataAndLeavesTheOldFile) {
  RayCorrespondences good;
  good.rays1 = {Ray(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ())};
  good.rays2 = good.rays1;
  std::string error;
  ASSERT_TRUE(WriteRayFile(Path("x.rays"), good, &error)) << error;
  const std::string before = ReadAll(Path("x.rays"));

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* label;
    RayCorrespondences data;
    std::string reason;
  };
  std::vector<Case> cases;
  auto with = [&good](auto edit) {
    RayCorrespondences d = good;
    edit(&d);
    return d;
  };
  cases.push_back({"Empty", RayCorrespondences(), "no correspondences to write (a file without data lines "
                                                  "cannot be read back)"});
  cases.push_back({"SizeMismatch", with([](RayCorrespondences* d) { d->rays2.push_back(d->rays2[0]); }),
                   "rays1 has 1 rays but rays2 has 2"});
  cases.push_back({"NaNOrigin", with([&](RayCorrespondences* d) { d->rays1[0].origin.y() = nan; }),
                   "row 0: view 1 origin is not finite"});
  cases.push_back({"InfDirection", with([&](RayCorrespondences* d) { d->rays2[0].direction.x() = -inf; }),
                   "row 0: view 2 direction is not finite"});
  cases.push_back({"ZeroDirection",
                   with([](RayCorrespondences* d) {
                     d->rays1.push_back(d->rays1[0]);
                     d->rays2.push_back(Ray(Eigen::Vector3d::Ones(), Eigen::Vector3d::Zero()));
                   }),
                   "row 1: view 2 direction is zero"});
  cases.push_back({"TinyDirection",
                   with([](RayCorrespondences* d) { d->rays1[0].direction = Eigen::Vector3d(0, 1e-170, 0); }),
                   "row 0: view 1 direction (0, 1e-170, 0) is too short to normalise (its squared length "
                   "underflows a double)"});
  cases.push_back({"BadKey", with([](RayCorrespondences* d) { d->metadata = {{"two words", "x"}}; }),
                   "metadata key 'two words' is not valid (use one or more of A-Z a-z 0-9 _ . -)"});
  cases.push_back({"EmptyKey", with([](RayCorrespondences* d) { d->metadata = {{"", "x"}}; }),
                   "metadata key '' is not valid (use one or more of A-Z a-z 0-9 _ . -)"});
  cases.push_back({"NewlineInValue", with([](RayCorrespondences* d) { d->metadata = {{"source", "a\nb"}}; }),
                   "metadata 'source': the value contains a line break"});
  cases.push_back({"BlankAroundValue", with([](RayCorrespondences* d) { d->metadata = {{"source", " a"}}; }),
                   "metadata 'source': the value has leading or trailing blanks, which would not read back"});
  cases.push_back({"BadCamera", with([](RayCorrespondences* d) { d->metadata = {{"camera", "fisheye"}}; }),
                   "metadata 'camera': unknown camera family 'fisheye' (expected central, axial, x-slit or "
                   "non-central)"});
  cases.push_back({"KnownKeyTwice",
                   with([](RayCorrespondences* d) { d->metadata = {{"units", "m"}, {"units", "mm"}}; }),
                   "metadata key 'units' given twice"});
  for (const Case& c : cases) {
    EXPECT_FALSE(WriteRayFile(Path("x.rays"), c.data, &error)) << c.label;
    EXPECT_EQ(error, Path("x.rays") + ": cannot write: " + c.reason) << c.label;
    EXPECT_EQ(ReadAll(Path("x.rays")), before) << c.label;
  }
  EXPECT_THAT(ListDir(), ElementsAre("x.rays"));
}

TEST_F(RayFileTest, UnknownDuplicateKeysAreWrittenAndReadBack) {
  RayCorrespondences data;
  data.rays1 = {Ray(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX())};
  data.rays2 = data.rays1;
  data.metadata = {{"tag", "a"}, {"tag", "b"}};
  std::string error;
  ASSERT_TRUE(WriteRayFile(Path("d.rays"), data, &error)) << error;
  RayCorrespondences read;
  ASSERT_TRUE(ReadRayFile(Path("d.rays"), &read, &error)) << error;
  EXPECT_THAT(read.metadata, ElementsAre(Pair("tag", "a"), Pair("tag", "b")));
  EXPECT_EQ(FindMetadata(read.metadata, "tag"), "a");
}

TEST_F(RayFileTest, WritingIntoAMissingDirectoryFailsCleanly) {
  RayCorrespondences data;
  data.rays1 = {Ray()};
  data.rays2 = {Ray()};
  std::string error;
  EXPECT_FALSE(WriteRayFile(Path("no/such/dir/x.rays"), data, &error));
  EXPECT_THAT(error, StartsWith(Path("no/such/dir/x.rays") + ": cannot create a temporary file in '" +
                                Path("no/such/dir") + "'"));
  EXPECT_THAT(error, HasSubstr("No such file or directory"));
  EXPECT_TRUE(ListDir().empty());
}

TEST_F(RayFileTest, FailedRenameLeavesNoTemporaryFile) {
  // The target is a non-empty directory: the temporary file is written, the rename fails.
  ASSERT_EQ(::mkdir(Path("target").c_str(), 0755), 0);
  WriteRaw(Path("target/keep"), "x");
  RayCorrespondences data;
  data.rays1 = {Ray()};
  data.rays2 = {Ray()};
  std::string error;
  EXPECT_FALSE(WriteRayFile(Path("target"), data, &error));
  EXPECT_THAT(error, StartsWith(Path("target") + ": cannot rename temporary file '"));
  EXPECT_THAT(ListDir(), ElementsAre("target"));
  EXPECT_EQ(ReadAll(Path("target/keep")), "x");
}

TEST_F(RayFileTest, OverwritingReplacesTheFileAtomically) {
  RayCorrespondences a, b;
  a.rays1 = {Ray(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d::UnitX())};
  a.rays2 = a.rays1;
  b.rays1 = {Ray(Eigen::Vector3d(2, 2, 2), Eigen::Vector3d::UnitY()), Ray()};
  b.rays2 = b.rays1;
  std::string error;
  ASSERT_TRUE(WriteRayFile(Path("x.rays"), a, &error)) << error;
  const std::string old_text = ReadAll(Path("x.rays"));

  // A reader that opened the old file keeps seeing all of it: the new file replaced it by rename,
  // it was not truncated and rewritten in place.
  const int old_fd = ::open(Path("x.rays").c_str(), O_RDONLY);
  ASSERT_GE(old_fd, 0);
  ASSERT_TRUE(WriteRayFile(Path("x.rays"), b, &error)) << error;
  std::string seen(old_text.size() + 16, '\0');
  const ssize_t n = ::pread(old_fd, seen.data(), seen.size(), 0);
  ::close(old_fd);
  ASSERT_GE(n, 0);
  seen.resize(static_cast<std::size_t>(n));
  EXPECT_EQ(seen, old_text);

  RayCorrespondences read;
  ASSERT_TRUE(ReadRayFile(Path("x.rays"), &read, &error)) << error;
  ExpectSameRays(read, b);
  EXPECT_THAT(ListDir(), ElementsAre("x.rays"));
}

TEST(ValidateRayPair, AcceptsValidAndNamesTheProblem) {
  std::string reason;
  const Ray good(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0, -1));
  EXPECT_TRUE(ValidateRayPair(good, good, &reason));
  EXPECT_FALSE(ValidateRayPair(good, Ray(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), &reason));
  EXPECT_EQ(reason, "view 2 direction is zero");
  EXPECT_FALSE(ValidateRayPair(Ray(Eigen::Vector3d(0, std::nan(""), 0), Eigen::Vector3d::UnitX()), good, &reason));
  EXPECT_EQ(reason, "view 1 origin is not finite");
}

TEST(IsValidCameraHint, OnlyTheFourFamilies) {
  for (const CameraClass c : kAllCameraClasses) EXPECT_TRUE(IsValidCameraHint(CameraFamilyName(c)));
  EXPECT_FALSE(IsValidCameraHint("axial-finite"));
  EXPECT_FALSE(IsValidCameraHint(""));
  EXPECT_FALSE(IsValidCameraHint("noncentral"));
}

}  // namespace
}  // namespace ncsfm
