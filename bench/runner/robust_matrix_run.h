#ifndef NCSFM_BENCH_RUNNER_ROBUST_MATRIX_RUN_H_
#define NCSFM_BENCH_RUNNER_ROBUST_MATRIX_RUN_H_

#include <string>
#include <vector>

#include "data_gen/robust_matrix.h"

namespace ncsfm {
namespace bench {

// The full robust test matrix of issue 5 (data_gen/robust_matrix.h; tests/twoview/robust_matrix_test.cc runs a
// subset of its trials): every family x N x outlier ratio, `trials` seeded trials per cell, ncsfm's robust
// pipeline with refinement (EstimateRelativePoseRefined, RANSAC capped at ransac_max_iterations samples).
struct RobustMatrixConfig {
  std::vector<RobustFamily> families = AllRobustFamilies();
  std::vector<int> num_correspondences = {100, 1000};
  std::vector<double> outlier_ratios = {0.3, 0.5};
  int trials = 100;
  int threads = 1;
  int ransac_max_iterations = 100000;
};

struct RobustMatrixCell {
  RobustFamily family = RobustFamily::kRig;
  int num_correspondences = 0;
  double outlier_ratio = 0.0;
  int trials = 0;               // trials run (scenes that could not be built are not counted)
  int successes = 0;
  int pose_failures = 0;        // pose outside the tolerances (or no pose)
  int recall_failures = 0;      // pose fine, recall below kRobustMinRecall
  double mean_recall = 0.0;
  double median_time_ms = 0.0;  // wall time of EstimateRelativePoseRefined
};

// Runs the matrix on config.threads threads (results are independent of the thread count: every trial has its
// own seed, RobustTrialSeed). *error if a scene cannot be built at all for a cell.
bool RunRobustMatrix(const RobustMatrixConfig& config, std::vector<RobustMatrixCell>* cells, std::string* error);

// A Markdown table of the cells (success rate, failures by kind, recall, median time); a cell passes at >= 99%.
std::string FormatRobustMatrix(const std::vector<RobustMatrixCell>& cells);

}  // namespace bench
}  // namespace ncsfm

#endif  // NCSFM_BENCH_RUNNER_ROBUST_MATRIX_RUN_H_
