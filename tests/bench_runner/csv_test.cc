#include "bench/runner/csv.h"

#include <cmath>
#include <limits>
#include <memory>

#include <gtest/gtest.h>

#include "bench/runner/results_csv.h"

namespace ncsfm {
namespace bench {
namespace {

TEST(Csv, FieldsAreQuotedOnlyWhenNeeded) {
  EXPECT_EQ(CsvField("opengv_17pt"), "opengv_17pt");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(CsvRecord({"x", "", "y,z"}), "x,,\"y,z\"\n");
}

TEST(Csv, NumbersNaNAndInfinity) {
  EXPECT_EQ(FormatNumber(0.5), "0.5");
  EXPECT_EQ(FormatNumber(1234567.0), "1.23457e+06");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatNumber(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::quiet_NaN()), "");
}

TEST(Csv, ParseRoundTripsQuotedFields) {
  const std::vector<std::vector<std::string>> rows = {
      {"a", "b,c", "say \"hi\""}, {"", "two\nlines", "x"}, {"1e-3", "inf", ""}};
  std::string text;
  for (const auto& r : rows) text += CsvRecord(r);
  std::vector<std::vector<std::string>> parsed;
  std::string error;
  ASSERT_TRUE(ParseCsv(text, &parsed, &error)) << error;
  EXPECT_EQ(parsed, rows);
  // CRLF line ends and a missing final newline.
  ASSERT_TRUE(ParseCsv("a,b\r\nc,d", &parsed, &error)) << error;
  EXPECT_EQ(parsed, (std::vector<std::vector<std::string>>{{"a", "b"}, {"c", "d"}}));
}

TEST(Csv, ParseRejectsMalformedQuotes) {
  std::vector<std::vector<std::string>> parsed;
  std::string error;
  EXPECT_FALSE(ParseCsv("a,\"unterminated\n", &parsed, &error));
  EXPECT_NE(error.find("unterminated"), std::string::npos);
  EXPECT_FALSE(ParseCsv("a,\"x\"y\n", &parsed, &error));
  EXPECT_NE(error.find("line 1"), std::string::npos);
}

CellResult MakeResult(Family family, const std::string& method, double success) {
  CellResult r;
  r.cell = Cell{family, 100, 0.5, 0.25};
  r.method = method;
  r.camera_class = FamilyCameraClass(family);
  r.translation_kind = TranslationErrorKindFor(r.camera_class);
  r.num_trials = 8;
  r.success_rate = success;
  r.median_rotation_deg = 0.125;
  r.p90_rotation_deg = std::numeric_limits<double>::infinity();
  r.median_translation = 0.01;
  r.p90_translation = 0.02;
  r.median_time_us = 250.0;
  r.median_cpu_time_us = 240.0;
  r.median_rotation_crb_ratio = std::numeric_limits<double>::quiet_NaN();
  r.median_translation_crb_ratio = 1.5;
  return r;
}

TEST(ResultsCsv, HeaderStartsWithTheRequiredColumnsAndRowsParseBack) {
  const std::vector<std::string> required = {"family",         "N",      "noise_px",     "outlier_ratio",
                                             "method",         "success_rate", "median_rot_err_deg",
                                             "median_trans_err", "median_time_us"};
  const std::vector<CellResult> results = {MakeResult(Family::kRig, "opengv_17pt", 1.0),
                                           MakeResult(Family::kPinhole, "method, with comma", 0.375)};
  std::vector<std::vector<std::string>> rows;
  std::string error;
  ASSERT_TRUE(ParseCsv(FormatResultsCsv(results), &rows, &error)) << error;
  ASSERT_EQ(rows.size(), 3u);
  const std::vector<std::string>& header = rows[0];
  ASSERT_GE(header.size(), required.size());
  for (size_t i = 0; i < required.size(); ++i) EXPECT_EQ(header[i], required[i]);
  EXPECT_EQ(header, ResultsCsvHeader());
  for (size_t r = 1; r < rows.size(); ++r) ASSERT_EQ(rows[r].size(), header.size());

  auto column = [&](const std::string& name) {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    return header.size();
  };
  EXPECT_EQ(rows[1][column("family")], "rig");
  EXPECT_EQ(rows[2][column("family")], "pinhole");
  EXPECT_EQ(rows[2][column("method")], "method, with comma");
  EXPECT_EQ(std::stoi(rows[1][column("N")]), 100);
  EXPECT_DOUBLE_EQ(std::stod(rows[1][column("noise_px")]), 0.5);
  EXPECT_DOUBLE_EQ(std::stod(rows[1][column("outlier_ratio")]), 0.25);
  EXPECT_DOUBLE_EQ(std::stod(rows[2][column("success_rate")]), 0.375);
  EXPECT_DOUBLE_EQ(std::stod(rows[1][column("median_rot_err_deg")]), 0.125);
  EXPECT_DOUBLE_EQ(std::stod(rows[1][column("median_time_us")]), 250.0);
  EXPECT_EQ(rows[1][column("p90_rot_err_deg")], "inf");
  EXPECT_EQ(rows[1][column("rot_err_crb_ratio")], "");
  EXPECT_EQ(rows[1][column("trans_err_unit")], "rel");
  EXPECT_EQ(rows[2][column("trans_err_unit")], "deg");
  EXPECT_EQ(rows[2][column("camera_class")], "central-finite");
}

}  // namespace
}  // namespace bench
}  // namespace ncsfm
