#include "bench/runner/plots.h"

#include <memory>
#include <set>

#include <gtest/gtest.h>

namespace ncsfm {
namespace bench {
namespace {

class NamedMethod : public Method {
 public:
  explicit NamedMethod(std::string name) : name_(std::move(name)) {}
  std::string name() const override { return name_; }
  bool Solve(const Problem&, MethodOutput*) const override { return false; }

 private:
  std::string name_;
};

TEST(Plots, FourPlotsPerFamilyOnTheSweepSlices) {
  SweepConfig config;
  config.families = {Family::kRig, Family::kPinhole};
  config.methods = {std::make_shared<NamedMethod>("b"), std::make_shared<NamedMethod>("a")};
  config.num_correspondences = {30, 100, 300};
  config.noise_px = {0.0, 0.5, 1.0};
  config.outlier_ratios = {0.0, 0.25};
  config.base_n = 100;
  config.base_noise_px = 0.5;
  config.base_outlier_ratio = 0.0;
  SweepResult result;
  result.cells = MakeCells(config);
  for (const Cell& cell : result.cells) {
    for (const auto& m : config.methods) {
      CellResult r;
      r.cell = cell;
      r.method = m->name();
      r.median_rotation_deg = 0.1 * (1.0 + cell.noise_px);
      r.median_translation = 0.01;
      r.success_rate = 1.0 - cell.outlier_ratio;
      r.median_cpu_time_us = 10.0 * cell.num_correspondences;
      result.results.push_back(r);
    }
  }
  const std::vector<NamedPlot> plots = MakeStandardPlots(config, result);
  ASSERT_EQ(plots.size(), 8u);
  std::set<std::string> names;
  for (const NamedPlot& p : plots) names.insert(p.file_name);
  EXPECT_EQ(names.count("rot_err_vs_noise_rig.svg"), 1u);
  EXPECT_EQ(names.count("trans_err_vs_noise_pinhole.svg"), 1u);
  EXPECT_EQ(names.count("success_vs_outliers_rig.svg"), 1u);
  EXPECT_EQ(names.count("time_vs_n_pinhole.svg"), 1u);
  for (const NamedPlot& p : plots) {
    SCOPED_TRACE(p.file_name);
    ASSERT_EQ(p.spec.series.size(), 2u);
    EXPECT_EQ(p.spec.series[0].name, "b");  // method order of the config
    for (const PlotSeries& s : p.spec.series) {
      for (size_t i = 1; i < s.x.size(); ++i) EXPECT_LT(s.x[i - 1], s.x[i]);
    }
  }
  const NamedPlot* rot = nullptr;
  const NamedPlot* time = nullptr;
  for (const NamedPlot& p : plots) {
    if (p.file_name == "rot_err_vs_noise_rig.svg") rot = &p;
    if (p.file_name == "time_vs_n_rig.svg") time = &p;
  }
  ASSERT_TRUE(rot && time);
  EXPECT_EQ(rot->spec.series[0].x, (std::vector<double>{0.0, 0.5, 1.0}));
  EXPECT_DOUBLE_EQ(rot->spec.series[0].y[2], 0.2);
  EXPECT_TRUE(rot->spec.log_y);
  EXPECT_EQ(time->spec.series[1].x, (std::vector<double>{30, 100, 300}));
  EXPECT_DOUBLE_EQ(time->spec.series[1].y[0], 300.0);
  EXPECT_TRUE(time->spec.log_x && time->spec.log_y);
}

}  // namespace
}  // namespace bench
}  // namespace ncsfm
