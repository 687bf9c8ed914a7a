#include "bench/runner/sweep.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <set>
#include <thread>
#include <tuple>

#include "bench/runner/crb.h"
#include "bench/runner/statistics.h"
#include "bench/runner/timed_call.h"

namespace ncsfm {
namespace bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Error / bound; +inf for a failed trial, NaN where no bound exists.
double CrbRatio(double error, double bound) {
  if (!(bound > 0.0)) return kNaN;
  return std::isinf(error) ? std::numeric_limits<double>::infinity() : error / bound;
}

}  // namespace

bool SweepConfig::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    *error = message;
    return false;
  };
  if (families.empty()) return fail("no family selected");
  if (methods.empty()) return fail("no method selected");
  if (num_correspondences.empty() || noise_px.empty() || outlier_ratios.empty()) {
    return fail("the N, noise and outlier lists must not be empty");
  }
  for (int n : num_correspondences) {
    if (n < 1) return fail("N must be positive");
  }
  if (base_n < 1) return fail("base N must be positive");
  for (double v : noise_px) {
    if (!(v >= 0.0 && std::isfinite(v))) return fail("noise must be finite and >= 0");
  }
  if (!(base_noise_px >= 0.0 && std::isfinite(base_noise_px))) return fail("base noise must be finite and >= 0");
  for (double v : outlier_ratios) {
    if (!(v >= 0.0 && v < 1.0)) return fail("outlier ratios must be in [0, 1)");
  }
  if (!(base_outlier_ratio >= 0.0 && base_outlier_ratio < 1.0)) return fail("base outlier ratio must be in [0, 1)");
  if (trials < 1) return fail("trials must be >= 1");
  if (threads < 1) return fail("threads must be >= 1");
  if (!(scene.focal_px > 0.0)) return fail("focal length must be > 0");
  if (!(scene.min_rotation_rad >= 0.0 && scene.min_rotation_rad <= scene.max_rotation_rad &&
        scene.max_rotation_rad <= M_PI)) {
    return fail("rotation range must satisfy 0 <= min <= max <= 180 deg");
  }
  if (!(scene.min_translation >= 0.0 && scene.min_translation <= scene.max_translation) ||
      !(scene.max_translation > 0.0)) {
    return fail("translation range must satisfy 0 <= min <= max, max > 0");
  }
  if (!(thresholds.max_rotation_deg > 0.0 && thresholds.max_translation_dir_deg > 0.0 &&
        thresholds.max_translation_rel > 0.0)) {
    return fail("success thresholds must be > 0");
  }
  if (!(inlier_threshold_px > 0.0) || !(inlier_threshold_sigmas >= 0.0)) {
    return fail("inlier threshold must be > 0 px and sigmas >= 0");
  }
  if (ransac_max_iterations < 1) return fail("RANSAC max iterations must be >= 1");
  if (!(ransac_confidence > 0.0 && ransac_confidence < 1.0)) return fail("RANSAC confidence must be in (0, 1)");
  return true;
}

std::vector<Cell> MakeCells(const SweepConfig& config) {
  std::vector<Cell> cells;
  for (Family family : config.families) {
    std::set<std::tuple<int, double, double>> points;
    if (config.product_grid) {
      for (int n : config.num_correspondences) {
        for (double noise : config.noise_px) {
          for (double outliers : config.outlier_ratios) points.emplace(n, noise, outliers);
        }
      }
    } else {
      for (int n : config.num_correspondences) points.emplace(n, config.base_noise_px, config.base_outlier_ratio);
      for (double noise : config.noise_px) points.emplace(config.base_n, noise, config.base_outlier_ratio);
      for (double outliers : config.outlier_ratios) points.emplace(config.base_n, config.base_noise_px, outliers);
    }
    for (const auto& [n, noise, outliers] : points) cells.push_back(Cell{family, n, noise, outliers});
  }
  return cells;
}

bool RunSweep(const SweepConfig& config, const ProgressCallback& progress, SweepResult* result, std::string* error) {
  if (!config.IsValid(error)) return false;
  const auto start = std::chrono::steady_clock::now();
  *result = SweepResult();
  result->cells = MakeCells(config);
  const int num_methods = static_cast<int>(config.methods.size());
  const int64_t num_tasks = static_cast<int64_t>(result->cells.size()) * config.trials;
  result->trials.resize(num_tasks * num_methods);

  std::atomic<int64_t> next_task{0};
  std::atomic<int64_t> tasks_done{0};
  std::mutex mutex;  // guards first_error and the progress wake-up
  std::condition_variable wake;
  std::string first_error;

  auto run_task = [&](int64_t task) {
    const int cell_index = static_cast<int>(task / config.trials);
    const int trial_index = static_cast<int>(task % config.trials);
    const Cell& cell = result->cells[cell_index];
    SceneParameters parameters = config.scene;
    parameters.num_correspondences = cell.num_correspondences;
    parameters.noise_px = cell.noise_px;
    parameters.outlier_ratio = cell.outlier_ratio;
    const uint64_t trial_seed = TrialSeed(config.seed, cell.family, cell.num_correspondences, cell.noise_px,
                                          cell.outlier_ratio, trial_index);
    Trial trial;
    std::string trial_error;
    if (!MakeTrial(cell.family, parameters, trial_seed, &trial, &trial_error)) {
      std::lock_guard<std::mutex> lock(mutex);
      if (first_error.empty()) first_error = trial_error;
      return;
    }
    PoseCrb crb;
    const bool has_crb = ComputePoseCrb(trial, &crb);

    Problem problem = trial.problem;
    const double threshold_px =
        std::max(config.inlier_threshold_px, config.inlier_threshold_sigmas * cell.noise_px);
    problem.options.inlier_threshold_rad = threshold_px / config.scene.focal_px;
    problem.options.ransac_max_iterations = config.ransac_max_iterations;
    problem.options.ransac_confidence = config.ransac_confidence;
    for (int m = 0; m < num_methods; ++m) {
      const std::shared_ptr<const Method>& method = config.methods[m];
      problem.options.seed = MethodSeed(trial_seed, method->name());
      MethodOutput output;
      const bool solved = RunWithTimeLimit(method, problem, config.time_limit_ms, &output);
      if (!solved) output.cam2_from_cam1.clear();
      const PoseError pose_error = ScoreCandidates(trial.problem.camera_class, trial.cam2_from_cam1,
                                                   trial.canonical_from_local, output.cam2_from_cam1,
                                                   config.thresholds);
      TrialRecord& record = result->trials[task * num_methods + m];
      record.cell = cell_index;
      record.trial = trial_index;
      record.method = m;
      record.trial_seed = trial_seed;
      record.rotation_deg = pose_error.rotation_deg;
      record.translation = pose_error.translation;
      record.success = pose_error.success;
      record.timed_out = output.timed_out;
      record.time_us = output.time_us;
      record.cpu_time_us = output.cpu_time_us;
      record.num_candidates = static_cast<int>(output.cam2_from_cam1.size());
      record.num_iterations = output.num_iterations;
      record.rotation_crb_ratio =
          has_crb ? CrbRatio(pose_error.rotation_deg * M_PI / 180.0, crb.rotation_rad) : kNaN;
      record.translation_crb_ratio = has_crb ? CrbRatio(pose_error.translation, crb.translation) : kNaN;
    }
  };

  std::vector<std::thread> workers;
  for (int w = 0; w < config.threads; ++w) {
    workers.emplace_back([&] {
      for (int64_t task = next_task++; task < num_tasks; task = next_task++) {
        run_task(task);
        ++tasks_done;
        wake.notify_all();
      }
    });
  }
  {
    std::unique_lock<std::mutex> lock(mutex);
    while (tasks_done.load() < num_tasks) {
      wake.wait_for(lock, std::chrono::milliseconds(200));
      if (progress) progress(tasks_done.load(), num_tasks);
    }
  }
  for (std::thread& w : workers) w.join();
  if (progress) progress(num_tasks, num_tasks);
  if (!first_error.empty()) {
    *error = first_error;
    return false;
  }
  result->results = AggregateTrials(config, result->cells, result->trials);
  result->wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return true;
}

std::vector<CellResult> AggregateTrials(const SweepConfig& config, const std::vector<Cell>& cells,
                                        const std::vector<TrialRecord>& trials) {
  const size_t num_methods = config.methods.size();
  // Records of each (cell, method), in input order.
  std::vector<std::vector<const TrialRecord*>> buckets(cells.size() * num_methods);
  for (const TrialRecord& r : trials) {
    if (r.cell < 0 || r.cell >= static_cast<int>(cells.size()) || r.method < 0 ||
        r.method >= static_cast<int>(num_methods)) {
      continue;
    }
    buckets[r.cell * num_methods + r.method].push_back(&r);
  }
  std::vector<CellResult> results;
  for (size_t c = 0; c < cells.size(); ++c) {
    const CameraClass camera_class = FamilyCameraClass(cells[c].family);
    for (size_t m = 0; m < num_methods; ++m) {
      std::vector<double> rot, trans, time, cpu_time, rot_crb, trans_crb;
      int successes = 0, timeouts = 0;
      double candidates = 0.0;
      for (const TrialRecord* r : buckets[c * num_methods + m]) {
        rot.push_back(r->rotation_deg);
        trans.push_back(r->translation);
        time.push_back(r->time_us);
        cpu_time.push_back(r->cpu_time_us);
        rot_crb.push_back(r->rotation_crb_ratio);
        trans_crb.push_back(r->translation_crb_ratio);
        successes += r->success ? 1 : 0;
        timeouts += r->timed_out ? 1 : 0;
        candidates += r->num_candidates;
      }
      CellResult cr;
      cr.cell = cells[c];
      cr.method = config.methods[m]->name();
      cr.camera_class = camera_class;
      cr.translation_kind = TranslationErrorKindFor(camera_class);
      cr.num_trials = static_cast<int>(rot.size());
      const double n = std::max(1, cr.num_trials);
      cr.success_rate = successes / n;
      cr.timeout_rate = timeouts / n;
      cr.mean_num_candidates = candidates / n;
      cr.median_rotation_deg = Median(rot);
      cr.p90_rotation_deg = Percentile(rot, 90.0);
      cr.median_translation = Median(trans);
      cr.p90_translation = Percentile(trans, 90.0);
      cr.median_time_us = Median(time);
      cr.median_cpu_time_us = Median(cpu_time);
      cr.median_rotation_crb_ratio = Median(rot_crb);
      cr.median_translation_crb_ratio = Median(trans_crb);
      results.push_back(cr);
    }
  }
  return results;
}

}  // namespace bench
}  // namespace ncsfm
