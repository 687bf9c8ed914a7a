#include "ncsfm/io/text_table.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io_test_util.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace internal {
namespace {

using ::testing::ElementsAre;
using testing_io::SameBits;

constexpr const char* kNames[] = {"a", "b", "c"};

TableSchema ThreeColumns() {
  TableSchema s;
  s.num_fields = 3;
  s.field_names = kNames;
  s.no_rows_reason = "no rows";
  return s;
}

TEST(ParseFiniteNumber, AcceptsDecimalLiterals) {
  const std::pair<const char*, double> cases[] = {
      {"0", 0.0},       {"-0", -0.0},     {"+0", 0.0},        {"1", 1.0},           {"-2.5", -2.5},
      {".5", 0.5},      {"-.5", -0.5},    {"5.", 5.0},        {"1e3", 1000.0},      {"1E-3", 1e-3},
      {"+1e+3", 1e3},   {"0001.5", 1.5},  {"1e-999", 0.0},    {"-1e-999", -0.0},    {"0.0001e-320", 0.0},
      {"1e-310", 1e-310}, {"100000e-329", 0.0}, {"0.000001e314", 1e308}, {"1.7976931348623157e308", std::numeric_limits<double>::max()},
      {"4.9406564584124654e-324", std::numeric_limits<double>::denorm_min()},
      {"0.1000000000000000055511151231257827", 0.1}};
  for (const auto& [text, expected] : cases) {
    double v = 12345.0;
    EXPECT_EQ(ParseFiniteNumber(text, &v), NumberParse::kOk) << text;
    EXPECT_TRUE(SameBits(v, expected)) << text << " read as " << v;
  }
}

TEST(ParseFiniteNumber, RejectsEverythingElseAndLeavesTheValue) {
  const std::pair<const char*, NumberParse> cases[] = {
      {"", NumberParse::kNotANumber},          {"+", NumberParse::kNotANumber},
      {"-", NumberParse::kNotANumber},         {"++1", NumberParse::kNotANumber},
      {"+-1", NumberParse::kNotANumber},       {"1-", NumberParse::kNotANumber},
      {"1.0x", NumberParse::kNotANumber},      {"1e", NumberParse::kNotANumber},
      {"1e+", NumberParse::kNotANumber},       {"0x1p3", NumberParse::kNotANumber},
      {"1,5", NumberParse::kNotANumber},       {"1 ", NumberParse::kNotANumber},
      {" 1", NumberParse::kNotANumber},        {"1..2", NumberParse::kNotANumber},
      {"e5", NumberParse::kNotANumber},        {"infx", NumberParse::kNotANumber},
      {"nan", NumberParse::kNotFinite},        {"-NaN", NumberParse::kNotFinite},
      {"nan(0x1)", NumberParse::kNotFinite},   {"inf", NumberParse::kNotFinite},
      {"+Infinity", NumberParse::kNotFinite},  {"1e999", NumberParse::kOutOfRange},
      {"-1e309", NumberParse::kOutOfRange},    {"123456789e301", NumberParse::kOutOfRange},
      {"0.000001e315", NumberParse::kOutOfRange}};
  for (const auto& [text, expected] : cases) {
    double v = 12345.0;
    EXPECT_EQ(ParseFiniteNumber(text, &v), expected) << "'" << text << "'";
    if (expected != NumberParse::kOk) {
      EXPECT_EQ(v, 12345.0) << text;
    }
  }
}

TEST(AppendNumber, ShortestTextReadsBackBitForBit) {
  Random rng(7);
  std::string text;
  for (int i = 0; i < 20000; ++i) {
    // Random bit patterns cover every exponent; skip NaN/inf, which are never written.
    const std::uint64_t bits = rng.engine()();
    double x;
    std::memcpy(&x, &bits, sizeof(x));
    if (!std::isfinite(x)) continue;
    text.clear();
    AppendNumber(x, &text);
    double back = 0.0;
    ASSERT_EQ(ParseFiniteNumber(text, &back), NumberParse::kOk) << text;
    ASSERT_TRUE(SameBits(back, x)) << text;
  }
  text.clear();
  AppendNumber(0.1, &text);
  EXPECT_EQ(text, "0.1");
}

TEST(QuoteForMessage, EscapesAndCuts) {
  EXPECT_EQ(QuoteForMessage("abc"), "'abc'");
  EXPECT_EQ(QuoteForMessage(std::string("a\0b\t", 4)), "'a\\x00b\\x09'");
  EXPECT_EQ(QuoteForMessage(std::string(41, 'z')), "'" + std::string(40, 'z') + "...'");
}

TEST(ParseTableText, CallsTheHandlerPerRowAndReportsItsReason) {
  std::vector<int> lines;
  const TableRowHandler handler = [&lines](const double* v, int line, std::string* reason) {
    if (v[0] < 0) {
      *reason = "a is negative";
      return false;
    }
    lines.push_back(line);
    return true;
  };
  FileMetadata metadata;
  std::string error;
  EXPECT_TRUE(ParseTableText("1 2 3\n\n4,5,6\n", "t", ThreeColumns(), handler, &metadata, &error)) << error;
  EXPECT_THAT(lines, ElementsAre(1, 3));
  EXPECT_FALSE(ParseTableText("1 2 3\n-1 2 3\n", "t", ThreeColumns(), handler, &metadata, &error));
  EXPECT_EQ(error, "t:2: a is negative");
  EXPECT_FALSE(ParseTableText("# k: v\n", "t", ThreeColumns(), handler, &metadata, &error));
  EXPECT_EQ(error, "t: no rows (1 line, none of them a data line)");
}

TEST(ParseTableText, ChecksKnownMetadataKeys) {
  TableSchema schema = ThreeColumns();
  schema.known_metadata_keys = {"k"};
  schema.check_metadata_value = [](const std::string&, const std::string& value, std::string* reason) {
    if (value == "ok") return true;
    *reason = "must be ok";
    return false;
  };
  const TableRowHandler accept = [](const double*, int, std::string*) { return true; };
  FileMetadata metadata;
  std::string error;
  EXPECT_TRUE(ParseTableText("# k: ok\n# other: x\n# other: y\n1 2 3\n", "t", schema, accept, &metadata, &error))
      << error;
  EXPECT_EQ(metadata.size(), 3u);
  EXPECT_FALSE(ParseTableText("# k: nope\n1 2 3\n", "t", schema, accept, &metadata, &error));
  EXPECT_EQ(error, "t:1: metadata 'k': must be ok");
  // After the first data line the same text is a comment and is not checked.
  EXPECT_TRUE(ParseTableText("1 2 3\n# k: nope\n", "t", schema, accept, &metadata, &error)) << error;
  EXPECT_TRUE(metadata.empty());
}

class ChunkedFileTest : public testing_io::ScratchDirTest {};

TEST_F(ChunkedFileTest, FileAndTextParsesAgreeAcrossReadChunks) {
  // About 4 MiB with lines of varying length, so that lines straddle the 1 MiB read chunks at many
  // different offsets; CRLF on every third line and no final newline.
  Random rng(3);
  std::string text;
  std::vector<std::vector<double>> expected;
  while (text.size() < (std::size_t{4} << 20)) {
    std::vector<double> row(3);
    std::string line;
    for (int k = 0; k < 3; ++k) {
      const double mantissa = rng.Normal();  // one draw per statement
      row[k] = mantissa * std::pow(10.0, static_cast<int>(rng.UniformInt(41)) - 20);
      if (k > 0) line += rng.UniformInt(2) ? ", " : "\t";
      AppendNumber(row[k], &line);
    }
    if (rng.UniformInt(10) == 0) text += "# comment " + std::string(rng.UniformInt(301), 'c') + "\n";
    text += line;
    text += expected.size() % 3 == 0 ? "\r\n" : "\n";
    expected.push_back(row);
  }
  text.pop_back();
  if (text.back() == '\r') text.pop_back();
  WriteRaw(Path("big.txt"), text);

  std::vector<std::vector<double>> from_file, from_text;
  std::vector<int> lines_file, lines_text;
  auto collect = [](std::vector<std::vector<double>>* rows, std::vector<int>* lines) {
    return TableRowHandler([rows, lines](const double* v, int line, std::string*) {
      rows->emplace_back(v, v + 3);
      lines->push_back(line);
      return true;
    });
  };
  FileMetadata metadata;
  std::string error;
  ASSERT_TRUE(ParseTableFile(Path("big.txt"), ThreeColumns(), collect(&from_file, &lines_file), &metadata, &error))
      << error;
  ASSERT_TRUE(ParseTableText(text, "big.txt", ThreeColumns(), collect(&from_text, &lines_text), &metadata, &error))
      << error;
  ASSERT_EQ(from_file.size(), expected.size());
  EXPECT_EQ(lines_file, lines_text);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_TRUE(SameBits(from_file[i][k], expected[i][k])) << "row " << i;
      ASSERT_TRUE(SameBits(from_text[i][k], expected[i][k])) << "row " << i;
    }
  }
}

TEST(FormatTableText, WritesMetadataHeaderAndRows) {
  const TableRowSource rows = [](std::size_t i, double* v, std::string*) {
    v[0] = static_cast<double>(i);
    v[1] = -0.5;
    v[2] = 1e21;
    return true;
  };
  std::string text, reason;
  ASSERT_TRUE(FormatTableText(ThreeColumns(), {{"k", "v w"}, {"e", ""}}, 2, rows, &text, &reason)) << reason;
  EXPECT_EQ(text, "# k: v w\n# e:\n# a b c\n0 -0.5 1e+21\n1 -0.5 1e+21\n");
}

TEST(FormatTableText, RefusesNonFiniteNumbersAndRejectedRows) {
  std::string text = "untouched", reason;
  const TableRowSource nan_row = [](std::size_t i, double* v, std::string*) {
    v[0] = v[1] = v[2] = 1.0;
    if (i == 1) v[2] = std::numeric_limits<double>::quiet_NaN();
    return true;
  };
  EXPECT_FALSE(FormatTableText(ThreeColumns(), {}, 3, nan_row, &text, &reason));
  EXPECT_EQ(reason, "row 1, field 3 (c): not a finite number (nan)");
  EXPECT_EQ(text, "untouched");
  const TableRowSource refuse = [](std::size_t, double*, std::string* why) {
    *why = "nope";
    return false;
  };
  EXPECT_FALSE(FormatTableText(ThreeColumns(), {}, 1, refuse, &text, &reason));
  EXPECT_EQ(reason, "row 0: nope");
}

}  // namespace
}  // namespace internal
}  // namespace ncsfm
