// The robust test matrix of issue 5 (data_gen/robust_matrix.h): ncsfm's robust pipeline with refinement
// (EstimateRelativePoseRefined) on every family at 1 px, rotations up to 120 deg, 30% and 50% outliers,
// N = 100 and 1000. A cell passes if at least 99% of its trials succeed (rotation < 1 deg, translation
// direction < 5 deg, |t| within 10% where observable, each widened to 3 sigma of the Cramér-Rao bound;
// inlier recall >= 95%).
//
// CTest runs a subset of the trials of each cell (kTrials* below) to stay within the suite's time budget; the
// full 100 trials per cell run in the benchmark runner: ncsfm_bench --preset=robust_matrix (README.md).
// Hypotheses come from the 6-point (non-central classes) and 5-point (central) solvers (branch sixpt).
// CMakeLists.txt registers one CTest per family (--gtest_filter), so ctest -j2 spreads them.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "data_gen/robust_matrix.h"
#include "ncsfm/testing/sanitizers.h"

namespace ncsfm {
namespace {

struct Cell {
  RobustFamily family;
  int num_correspondences;
  double outlier_ratio;
  int trials;
};

// Trials per cell in CTest (ncsfm_bench --preset=robust_matrix runs 100 of each, 89 s on 2 cores): the first of the
// cell's 100. A cell of 100 trials passes with at most 1 failure, and so must its subset.
// Under ASan + UBSan (15-25x slower, measured: rig 146 s, spherical_mirror > 300 s with the Release counts) the
// matrix is there to run the robust pipeline on every family under the sanitizers, so fewer of the same trials.
constexpr int kTrialsN100 = testing_sanitizers::kUnderSanitizers ? 10 : 100;
constexpr int kTrialsN1000 = testing_sanitizers::kUnderSanitizers ? 2 : 20;
constexpr int kMaxFailures = 1;
// RANSAC's sample cap (the default).
constexpr int kMaxIterations = 100000;

class RobustMatrix : public ::testing::TestWithParam<Cell> {};

TEST_P(RobustMatrix, SucceedsInAtLeast99PercentOfTrials) {
  const Cell cell = GetParam();
  RefinedRelativePoseOptions options;
  options.robust.ransac.max_iterations = kMaxIterations;
  int successes = 0, made = 0;
  double worst_recall = 1.0, total_ms = 0.0;
  for (int i = 0; i < cell.trials; ++i) {
    const uint64_t seed = RobustTrialSeed(cell.family, cell.num_correspondences, cell.outlier_ratio, i);
    RobustCase robust_case;
    std::string error;
    ASSERT_TRUE(MakeRobustCase(cell.family, cell.num_correspondences, cell.outlier_ratio, seed, &robust_case, &error))
        << error;
    ++made;
    const RobustTrialResult r = RunRobustTrial(robust_case, options, seed);
    successes += r.success;
    worst_recall = std::min(worst_recall, r.recall);
    total_ms += r.time_ms;
    if (!r.success) {
      std::printf("[ failure  ] %s trial %d (seed %llu): %s; tolerances: rotation %.3g deg, direction %.3g deg, "
                  "scale %.3g\n",
                  RobustFamilyName(cell.family), i, static_cast<unsigned long long>(seed), r.message.c_str(),
                  r.tolerances.rotation_deg, r.tolerances.direction_deg, r.tolerances.scale_fraction);
    }
  }
  std::printf("[ matrix   ] %s N=%d outliers=%.0f%%: %d/%d successes, worst recall %.3f, mean %.0f ms\n",
              RobustFamilyName(cell.family), cell.num_correspondences, 100.0 * cell.outlier_ratio, successes, made,
              worst_recall, total_ms / made);
  EXPECT_LE(made - successes, kMaxFailures);
}

// History of the cells that were below 99% over the full 100 trials (ncsfm_bench --preset=robust_matrix):
//   pushbroom N=100: the failing trials are poses near R n1 = n2 (the planes the rays of each view are parallel
//     to brought into coincidence; 0.12-1.34 deg at the truth, against 2-86 deg in the trials that pass). There
//     every in-class correspondence, outliers included, is explained exactly in the limit |t| -> inf, t ⟂ n2,
//     R n1 = n2, so the gold-standard cost has no minimum there: refinement, and sometimes RANSAC, slides into
//     that valley. Randomised spread starts for the minimal samples (ransac/relative_pose_estimator.cc), keeping
//     the robust estimate when refinement ends in the valley (twoview/estimate_relative_pose_refined.h) and local
//     optimisation of near-best challengers (RansacOptions::local_optimization_margin) took 30% from 96 to 99 and
//     50% from 98 to 99; over 300 trials (a /tmp driver over RunRobustTrial) 297 and 295 pass.
//   planar_stereo at 50% outliers (N=100: 96-97, N=1000: 97-98): another pose 0.7-1.5 deg off, with 1-5 outliers
//     in its consensus, whose rays meet off the plane, scored better by MSAC than the truth (11 of 17 failures
//     in 400 trials at N=100) or was all RANSAC found (6). Since the pipeline refines a planar scene with its
//     points confined to the plane (RefinedRelativePoseOptions::planar_scene, 2026-12-24): 100 / 100 in every
//     planar cell, and 400 / 400 (N=100 50%), 399 / 400 (N=100 30%: trial 146) over 400 trials.
std::vector<Cell> Cells() {
  std::vector<Cell> cells;
  for (double outlier_ratio : {0.3, 0.5}) {
    for (RobustFamily f : AllRobustFamilies()) {
      cells.push_back(Cell{f, 100, outlier_ratio, kTrialsN100});
      cells.push_back(Cell{f, 1000, outlier_ratio, kTrialsN1000});
    }
  }
  return cells;
}

std::string CellName(const ::testing::TestParamInfo<Cell>& info) {
  return std::string(RobustFamilyName(info.param.family)) + "_N" + std::to_string(info.param.num_correspondences) +
         "_out" + std::to_string(static_cast<int>(std::lround(100.0 * info.param.outlier_ratio)));
}

INSTANTIATE_TEST_SUITE_P(Matrix, RobustMatrix, ::testing::ValuesIn(Cells()), CellName);

}  // namespace
}  // namespace ncsfm
