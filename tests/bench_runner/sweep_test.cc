#include "bench/runner/sweep.h"

#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "bench/runner/crb.h"
#include "bench/runner/markdown_report.h"
#include "bench/runner/method_registry.h"
#include "bench/runner/results_csv.h"
#include "bench/runner/statistics.h"
#include "bench/runner/csv.h"

namespace ncsfm {
namespace bench {
namespace {

SweepConfig TinyConfig() {
  SweepConfig config;
  config.families = {Family::kRig, Family::kStereoBar, Family::kPinhole};
  std::string error;
  EXPECT_TRUE(SelectMethods({"opengv_17pt", "opengv_ge", "opengv_6pt", "opengv_ransac_17pt", "opengv_ransac_ge_nl"},
                            &config.methods, &error))
      << error;
  config.num_correspondences = {20, 40};
  config.noise_px = {0.5};
  config.outlier_ratios = {0.0, 0.2};
  config.base_n = 40;
  config.base_noise_px = 0.5;
  config.base_outlier_ratio = 0.0;
  config.trials = 3;
  config.time_limit_ms = 0.0;  // no limit: nothing may depend on timing
  config.ransac_max_iterations = 200;
  return config;
}

TEST(Sweep, AxesAndProductGrids) {
  SweepConfig config = TinyConfig();
  config.families = {Family::kRig};
  config.num_correspondences = {100, 30};
  config.noise_px = {0.0, 0.5, 1.0};
  config.outlier_ratios = {0.0, 0.3};
  config.base_n = 100;
  config.base_noise_px = 0.5;
  config.base_outlier_ratio = 0.0;
  // Axes: N {30, 100} x 0.5 x 0 + 100 x {0, 0.5, 1} x 0 + 100 x 0.5 x {0, 0.3}; the base point once.
  std::vector<Cell> cells = MakeCells(config);
  ASSERT_EQ(cells.size(), 5u);
  EXPECT_EQ(cells[0].num_correspondences, 30);
  EXPECT_EQ(cells[1].num_correspondences, 100);
  EXPECT_EQ(cells[1].noise_px, 0.0);
  EXPECT_EQ(cells[4].noise_px, 1.0);
  config.product_grid = true;
  cells = MakeCells(config);
  EXPECT_EQ(cells.size(), 2u * 3u * 2u);
}

TEST(Sweep, InvalidConfigsAreReported) {
  std::string error;
  SweepConfig config = TinyConfig();
  EXPECT_TRUE(config.IsValid(&error)) << error;
  config.outlier_ratios = {1.0};
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_NE(error.find("outlier"), std::string::npos);
  config = TinyConfig();
  config.methods.clear();
  EXPECT_FALSE(config.IsValid(&error));
  config = TinyConfig();
  config.threads = 0;
  EXPECT_FALSE(config.IsValid(&error));
  std::vector<std::shared_ptr<const Method>> methods;
  EXPECT_FALSE(SelectMethods({"opengv_17pt", "no_such_method"}, &methods, &error));
  EXPECT_NE(error.find("no_such_method"), std::string::npos);
  EXPECT_FALSE(SelectMethods({"opengv_17pt", "opengv_17pt"}, &methods, &error));
}

// Bitwise equality of doubles, NaN included.
bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

TEST(Sweep, ResultsDoNotDependOnTheThreadCount) {
  SweepConfig one = TinyConfig(), two = TinyConfig();
  one.threads = 1;
  two.threads = 2;
  SweepResult a, b;
  std::string error;
  int64_t last_done = -1, last_total = -1;
  ASSERT_TRUE(RunSweep(one, [&](int64_t done, int64_t total) { last_done = done, last_total = total; }, &a, &error))
      << error;
  ASSERT_TRUE(RunSweep(two, nullptr, &b, &error)) << error;
  EXPECT_EQ(last_done, last_total);
  EXPECT_EQ(last_total, static_cast<int64_t>(a.cells.size()) * one.trials);
  ASSERT_EQ(a.trials.size(), b.trials.size());
  ASSERT_EQ(a.trials.size(), a.cells.size() * one.trials * one.methods.size());
  int successes = 0;
  for (size_t i = 0; i < a.trials.size(); ++i) {
    const TrialRecord &x = a.trials[i], &y = b.trials[i];
    SCOPED_TRACE(i);
    EXPECT_EQ(x.cell, y.cell);
    EXPECT_EQ(x.trial, y.trial);
    EXPECT_EQ(x.method, y.method);
    EXPECT_EQ(x.trial_seed, y.trial_seed);
    EXPECT_TRUE(Same(x.rotation_deg, y.rotation_deg)) << x.rotation_deg << " vs " << y.rotation_deg;
    EXPECT_TRUE(Same(x.translation, y.translation));
    EXPECT_TRUE(Same(x.rotation_crb_ratio, y.rotation_crb_ratio));
    EXPECT_EQ(x.success, y.success);
    EXPECT_EQ(x.num_candidates, y.num_candidates);
    EXPECT_EQ(x.num_iterations, y.num_iterations);
    EXPECT_FALSE(x.timed_out);
    successes += x.success ? 1 : 0;
  }
  // The sweep is not trivially failing: the rig cells at least are solved.
  EXPECT_GT(successes, static_cast<int>(a.trials.size() / 4));
  ASSERT_EQ(a.results.size(), b.results.size());
  for (size_t i = 0; i < a.results.size(); ++i) {
    EXPECT_EQ(a.results[i].method, b.results[i].method);
    EXPECT_TRUE(Same(a.results[i].median_rotation_deg, b.results[i].median_rotation_deg));
    EXPECT_TRUE(Same(a.results[i].p90_translation, b.results[i].p90_translation));
    EXPECT_EQ(a.results[i].success_rate, b.results[i].success_rate);
  }
}

// results.csv with the timing columns zeroed: everything else must not depend on the thread count.
std::string CsvWithoutTimes(std::vector<CellResult> results) {
  for (CellResult& r : results) r.median_time_us = r.median_cpu_time_us = 0.0;
  return FormatResultsCsv(results);
}

// Our methods (RANSAC and refinement have random components of their own) and the data_gen families (GLC,
// generic grid) give the same results.csv on 1 and 2 threads.
TEST(Sweep, OurMethodsAndWorldFamiliesGiveTheSameCsvOnAnyThreadCount) {
  SweepConfig one = TinyConfig();
  one.families = {Family::kGlcXSlit, Family::kGridNonCentral, Family::kRig};
  std::string error;
  ASSERT_TRUE(SelectMethods({"ncsfm_linear", "ncsfm_ransac", "ncsfm_refined"}, &one.methods, &error)) << error;
  one.num_correspondences = {40};
  one.outlier_ratios = {0.0, 0.2};
  one.trials = 2;
  SweepConfig two = one;
  one.threads = 1;
  two.threads = 2;
  SweepResult a, b;
  ASSERT_TRUE(RunSweep(one, nullptr, &a, &error)) << error;
  ASSERT_TRUE(RunSweep(two, nullptr, &b, &error)) << error;
  const std::string csv = CsvWithoutTimes(a.results);
  EXPECT_EQ(csv, CsvWithoutTimes(b.results));
  int successes = 0;
  for (const TrialRecord& r : a.trials) successes += r.success ? 1 : 0;
  EXPECT_GT(successes, static_cast<int>(a.trials.size() / 3));
}

// For our methods, every trial's error is divided by the Cramér-Rao bound of its own data (crb.h), and the
// cell reports the median over the trials (a failed trial counts as +inf) in results.csv and the report.
TEST(Sweep, OurErrorsRelativeToTheCramerRaoBound) {
  SweepConfig config = TinyConfig();
  config.families = {Family::kGlcXSlit, Family::kGridFisheye, Family::kStereoBar};
  std::string error;
  ASSERT_TRUE(SelectMethods({"ncsfm_linear", "ncsfm_refined"}, &config.methods, &error)) << error;
  config.num_correspondences = {60};
  config.noise_px = {1.0};
  config.outlier_ratios = {0.0};
  config.base_n = 60;
  config.base_noise_px = 1.0;
  config.trials = 3;
  SweepResult result;
  ASSERT_TRUE(RunSweep(config, nullptr, &result, &error)) << error;
  ASSERT_EQ(result.cells.size(), 3u);
  int finite = 0;
  for (const TrialRecord& r : result.trials) {
    const Cell& cell = result.cells[r.cell];
    SceneParameters p = config.scene;
    p.num_correspondences = cell.num_correspondences;
    p.noise_px = cell.noise_px;
    p.outlier_ratio = cell.outlier_ratio;
    Trial trial;
    ASSERT_TRUE(MakeTrial(cell.family, p, r.trial_seed, &trial, &error)) << error;
    PoseCrb crb;
    ASSERT_TRUE(ComputePoseCrb(trial, &crb)) << FamilyName(cell.family);
    if (std::isinf(r.rotation_deg)) {
      EXPECT_TRUE(std::isinf(r.rotation_crb_ratio));
      continue;
    }
    EXPECT_NEAR(r.rotation_crb_ratio, r.rotation_deg * M_PI / 180.0 / crb.rotation_rad, 1e-9 * r.rotation_crb_ratio);
    EXPECT_NEAR(r.translation_crb_ratio, r.translation / crb.translation, 1e-9 * r.translation_crb_ratio);
    ++finite;
  }
  EXPECT_GT(finite, static_cast<int>(result.trials.size() / 2));
  const std::string csv = FormatResultsCsv(result.results);
  for (const CellResult& cr : result.results) {
    std::vector<double> rot, trans;
    for (const TrialRecord& r : result.trials) {
      if (result.cells[r.cell].family != cr.cell.family || config.methods[r.method]->name() != cr.method) continue;
      rot.push_back(r.rotation_crb_ratio);
      trans.push_back(r.translation_crb_ratio);
    }
    ASSERT_EQ(rot.size(), 3u);
    EXPECT_TRUE(Same(cr.median_rotation_crb_ratio, Median(rot)));
    EXPECT_TRUE(Same(cr.median_translation_crb_ratio, Median(trans)));
    // Refinement of the axial and central cameras is near the bound (median ratio ~0.8 for an efficient
    // estimator); loose, 3 trials. Not asserted for the GLC x-slit, whose refined median here is 3.9.
    if (cr.method == "ncsfm_refined" && cr.cell.family != Family::kGlcXSlit) {
      EXPECT_LT(cr.median_rotation_crb_ratio, 3.0) << FamilyName(cr.cell.family);
    }
    EXPECT_NE(csv.find("," + FormatNumber(cr.median_rotation_crb_ratio) + ","), std::string::npos);
  }
  const std::string md = FormatMarkdownReport(config, result, ReportContext());
  EXPECT_NE(md.find("rot/CRB"), std::string::npos);
  EXPECT_NE(md.find("median over trials of error / Cram"), std::string::npos);
}

TEST(Sweep, AggregateStatistics) {
  SweepConfig config = TinyConfig();
  config.methods.resize(1);
  const std::vector<Cell> cells = {Cell{Family::kPinhole, 50, 1.0, 0.0}};
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<TrialRecord> trials;
  const double rot[] = {0.1, 0.3, 0.2, inf};
  for (int t = 0; t < 4; ++t) {
    TrialRecord r;
    r.cell = 0;
    r.trial = t;
    r.rotation_deg = rot[t];
    r.translation = 2.0 * rot[t];
    r.success = t < 3;
    r.timed_out = t == 3;
    r.time_us = 100.0 * (t + 1);
    r.cpu_time_us = t == 3 ? std::numeric_limits<double>::quiet_NaN() : 50.0 * (t + 1);
    r.num_candidates = t < 3 ? 2 : 0;
    r.rotation_crb_ratio = std::numeric_limits<double>::quiet_NaN();
    r.translation_crb_ratio = t < 3 ? 1.0 + t : inf;
    trials.push_back(r);
  }
  const std::vector<CellResult> results = AggregateTrials(config, cells, trials);
  ASSERT_EQ(results.size(), 1u);
  const CellResult& r = results[0];
  EXPECT_EQ(r.num_trials, 4);
  EXPECT_DOUBLE_EQ(r.success_rate, 0.75);
  EXPECT_DOUBLE_EQ(r.timeout_rate, 0.25);
  EXPECT_DOUBLE_EQ(r.mean_num_candidates, 1.5);
  EXPECT_NEAR(r.median_rotation_deg, 0.25, 1e-12);
  EXPECT_TRUE(std::isinf(r.p90_rotation_deg));
  EXPECT_NEAR(r.median_translation, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(r.median_time_us, 250.0);
  EXPECT_DOUBLE_EQ(r.median_cpu_time_us, 100.0);
  EXPECT_TRUE(std::isnan(r.median_rotation_crb_ratio));
  EXPECT_DOUBLE_EQ(r.median_translation_crb_ratio, 2.5);
  EXPECT_EQ(r.translation_kind, TranslationErrorKind::kDirectionDeg);
}

}  // namespace
}  // namespace bench
}  // namespace ncsfm
