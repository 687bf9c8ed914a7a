#ifndef NCSFM_BENCH_RUNNER_SWEEP_H_
#define NCSFM_BENCH_RUNNER_SWEEP_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bench/runner/families.h"
#include "bench/runner/method.h"
#include "bench/runner/scoring.h"

namespace ncsfm {
namespace bench {

// One benchmark cell: a family at one (N, noise, outlier ratio). Every method runs on the same trials of a cell.
struct Cell {
  Family family = Family::kRig;
  int num_correspondences = 100;
  double noise_px = 0.0;
  double outlier_ratio = 0.0;
};

struct SweepConfig {
  std::vector<Family> families;
  std::vector<std::shared_ptr<const Method>> methods;
  // Values of the three sweep axes. With product_grid = false (the default) the cells are three 1-D sweeps
  // through the base point: N over num_correspondences at (base_noise_px, base_outlier_ratio), the noise over
  // noise_px at (base_n, base_outlier_ratio), and the outlier ratio over outlier_ratios at (base_n,
  // base_noise_px), without repeats. With product_grid = true, every combination of the three lists.
  std::vector<int> num_correspondences;
  std::vector<double> noise_px;
  std::vector<double> outlier_ratios;
  int base_n = 100;
  double base_noise_px = 0.5;
  double base_outlier_ratio = 0.0;
  bool product_grid = false;

  int trials = 10;
  int threads = 1;
  double time_limit_ms = 500.0;      // CPU time per method call; <= 0: none (see timed_call.h)
  uint64_t seed = 0;                 // mixed into every trial seed

  SceneParameters scene;             // num_correspondences, noise_px and outlier_ratio are set per cell
  SuccessThresholds thresholds;
  // Inlier threshold of the robust methods: max(inlier_threshold_px, inlier_threshold_sigmas * noise_px) pixels.
  double inlier_threshold_px = 1.0;
  double inlier_threshold_sigmas = 3.0;
  int ransac_max_iterations = 1000;
  double ransac_confidence = 0.99;

  bool IsValid(std::string* error) const;
};

// The cells of a sweep, in a fixed order: by family (config order), then N, noise and outlier ratio ascending.
std::vector<Cell> MakeCells(const SweepConfig& config);

// The outcome of one method on one trial.
struct TrialRecord {
  int cell = 0;
  int trial = 0;
  int method = 0;            // index into SweepConfig::methods
  uint64_t trial_seed = 0;
  double rotation_deg = 0.0;
  double translation = 0.0;  // in TranslationErrorKindFor(class)'s unit
  bool success = false;
  bool timed_out = false;
  double time_us = 0.0;
  double cpu_time_us = 0.0;  // NaN for an abandoned call
  int num_candidates = 0;
  int num_iterations = 0;
  double rotation_crb_ratio = 0.0;     // error / Cramér-Rao bound (crb.h); NaN where not computed
  double translation_crb_ratio = 0.0;
};

// Statistics of one method on one cell. Failed trials (no pose) count with +inf errors, so medians and
// percentiles are of all trials.
struct CellResult {
  Cell cell;
  std::string method;
  CameraClass camera_class = CameraClass::kNonCentral;
  TranslationErrorKind translation_kind = TranslationErrorKind::kRelative;
  int num_trials = 0;
  double success_rate = 0.0;
  double median_rotation_deg = 0.0, p90_rotation_deg = 0.0;
  double median_translation = 0.0, p90_translation = 0.0;
  double median_time_us = 0.0;      // wall clock
  double median_cpu_time_us = 0.0;  // thread CPU time (abandoned calls excluded)
  double median_rotation_crb_ratio = 0.0;     // NaN if no bound was computed for this cell
  double median_translation_crb_ratio = 0.0;
  double timeout_rate = 0.0;
  double mean_num_candidates = 0.0;
};

struct SweepResult {
  std::vector<Cell> cells;
  std::vector<TrialRecord> trials;   // ordered by (cell, trial, method)
  std::vector<CellResult> results;   // ordered by (cell, method)
  double wall_time_s = 0.0;
};

// Called on the thread that called RunSweep, about every 200 ms and once at the end: trials done, total.
using ProgressCallback = std::function<void(int64_t done, int64_t total)>;

// Runs the sweep on config.threads worker threads. Every trial is generated from its own seed (TrialSeed) and
// every method's seed from the trial seed (MethodSeed), and results are stored by index, so everything but
// the timings is independent of the thread count and of scheduling, as long as no call ends within the jitter of
// the (CPU-time) limit or is abandoned by the wall-clock watchdog.
bool RunSweep(const SweepConfig& config, const ProgressCallback& progress, SweepResult* result, std::string* error);

// Aggregates trial records into per-(cell, method) statistics.
std::vector<CellResult> AggregateTrials(const SweepConfig& config, const std::vector<Cell>& cells,
                                        const std::vector<TrialRecord>& trials);

}  // namespace bench
}  // namespace ncsfm

#endif  // NCSFM_BENCH_RUNNER_SWEEP_H_
