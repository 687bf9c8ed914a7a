#include "bench/runner/robust_matrix_run.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <mutex>
#include <thread>

namespace ncsfm {
namespace bench {
namespace {

struct TrialOutcome {
  bool made = false;
  RobustTrialResult result;
  std::string error;
};

}  // namespace

bool RunRobustMatrix(const RobustMatrixConfig& config, std::vector<RobustMatrixCell>* cells, std::string* error) {
  cells->clear();
  for (RobustFamily f : config.families) {
    for (int n : config.num_correspondences) {
      for (double r : config.outlier_ratios) {
        RobustMatrixCell c;
        c.family = f;
        c.num_correspondences = n;
        c.outlier_ratio = r;
        cells->push_back(c);
      }
    }
  }
  const int num_jobs = static_cast<int>(cells->size()) * config.trials;
  std::vector<TrialOutcome> outcomes(num_jobs);
  std::atomic<int> next{0};
  RefinedRelativePoseOptions options;
  options.robust.ransac.max_iterations = config.ransac_max_iterations;
  options.refine.compute_covariance = false;
  auto worker = [&]() {
    for (int job = next++; job < num_jobs; job = next++) {
      const RobustMatrixCell& cell = (*cells)[job / config.trials];
      const int index = job % config.trials;
      const uint64_t seed = RobustTrialSeed(cell.family, cell.num_correspondences, cell.outlier_ratio, index);
      RobustCase robust_case;
      TrialOutcome& out = outcomes[job];
      if (!MakeRobustCase(cell.family, cell.num_correspondences, cell.outlier_ratio, seed, &robust_case, &out.error)) {
        continue;
      }
      out.made = true;
      out.result = RunRobustTrial(robust_case, options, seed);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, config.threads); ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();

  for (size_t k = 0; k < cells->size(); ++k) {
    RobustMatrixCell& c = (*cells)[k];
    std::vector<double> times;
    double recall_sum = 0.0;
    for (int i = 0; i < config.trials; ++i) {
      const TrialOutcome& o = outcomes[k * config.trials + i];
      if (!o.made) continue;
      ++c.trials;
      c.successes += o.result.success;
      c.pose_failures += !o.result.pose_ok;
      c.recall_failures += o.result.pose_ok && !o.result.success;
      recall_sum += o.result.recall;
      times.push_back(o.result.time_ms);
    }
    if (c.trials == 0) {
      *error = std::string(RobustFamilyName(c.family)) +
               ": no scene could be built: " + outcomes[k * config.trials].error;
      return false;
    }
    c.mean_recall = recall_sum / c.trials;
    std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
    c.median_time_ms = times[times.size() / 2];
  }
  return true;
}

std::string FormatRobustMatrix(const std::vector<RobustMatrixCell>& cells) {
  std::string md =
      "| family | N | outliers | success | pose failures | recall failures | mean recall | median time (ms) | "
      ">= 99% |\n|---|---|---|---|---|---|---|---|---|\n";
  char line[256];
  for (const RobustMatrixCell& c : cells) {
    const double rate = c.trials > 0 ? static_cast<double>(c.successes) / c.trials : 0.0;
    std::snprintf(line, sizeof(line), "| %s | %d | %.0f%% | %d/%d | %d | %d | %.3f | %.1f | %s |\n",
                  RobustFamilyName(c.family), c.num_correspondences, 100.0 * c.outlier_ratio, c.successes, c.trials,
                  c.pose_failures, c.recall_failures, c.mean_recall, c.median_time_ms, rate >= 0.99 ? "yes" : "no");
    md += line;
  }
  return md;
}

}  // namespace bench
}  // namespace ncsfm
