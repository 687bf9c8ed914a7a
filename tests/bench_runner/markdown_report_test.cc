#include "bench/runner/markdown_report.h"

#include <memory>
#include <sstream>

#include <gtest/gtest.h>

namespace ncsfm {
namespace bench {
namespace {

// A method that is never run: only its name is used by the report.
class NamedMethod : public Method {
 public:
  explicit NamedMethod(std::string name) : name_(std::move(name)) {}
  std::string name() const override { return name_; }
  bool Solve(const Problem&, MethodOutput*) const override { return false; }

 private:
  std::string name_;
};

int CountCells(const std::string& row) {
  int bars = 0;
  for (char c : row) bars += c == '|' ? 1 : 0;
  return bars - 1;
}

TEST(MarkdownReport, OneWellFormedTablePerFamily) {
  SweepConfig config;
  config.families = {Family::kRig, Family::kPinhole};
  config.methods = {std::make_shared<NamedMethod>("m1"), std::make_shared<NamedMethod>("m2")};
  SweepResult result;
  for (Family f : config.families) {
    for (int n : {30, 100}) {
      for (const auto& m : config.methods) {
        CellResult r;
        r.cell = Cell{f, n, 0.5, 0.0};
        r.method = m->name();
        r.camera_class = FamilyCameraClass(f);
        r.translation_kind = TranslationErrorKindFor(r.camera_class);
        r.success_rate = 0.5;
        r.median_rotation_crb_ratio = std::numeric_limits<double>::quiet_NaN();
        result.results.push_back(r);
      }
    }
  }
  ReportContext context;
  context.header_lines = {"Command: `ncsfm_bench`"};
  context.plot_files = {"rot_err_vs_noise_rig.svg", "time_vs_n_pinhole.svg"};
  const std::string md = FormatMarkdownReport(config, result, context);

  std::istringstream lines(md);
  std::string line;
  int sections = 0, header_cells = -1, rows = 0;
  std::vector<int> rows_per_section;
  while (std::getline(lines, line)) {
    if (line.rfind("## ", 0) == 0) {
      ++sections;
      rows_per_section.push_back(0);
      header_cells = -1;
      continue;
    }
    if (line.empty() || line[0] != '|') continue;
    if (header_cells < 0) {
      header_cells = CountCells(line);
      continue;
    }
    ASSERT_EQ(CountCells(line), header_cells) << line;
    if (line.find("---") != std::string::npos) continue;
    ++rows_per_section.back();
    ++rows;
  }
  EXPECT_EQ(sections, 2);
  EXPECT_EQ(header_cells, 14);
  EXPECT_EQ(rows_per_section, (std::vector<int>{4, 4}));
  EXPECT_NE(md.find("## rig (non-central)"), std::string::npos);
  EXPECT_NE(md.find("## pinhole (central-finite)"), std::string::npos);
  EXPECT_NE(md.find("[rot_err_vs_noise_rig.svg](rot_err_vs_noise_rig.svg)"), std::string::npos);
  EXPECT_NE(md.find("[time_vs_n_pinhole.svg](time_vs_n_pinhole.svg)"), std::string::npos);
  EXPECT_NE(md.find("trans med (deg)"), std::string::npos);  // pinhole: direction error in degrees
  EXPECT_NE(md.find("| 50% |"), std::string::npos);
  EXPECT_NE(md.find("Command: `ncsfm_bench`"), std::string::npos);
}

}  // namespace
}  // namespace bench
}  // namespace ncsfm
