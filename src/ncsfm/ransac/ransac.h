#ifndef NCSFM_RANSAC_RANSAC_H_
#define NCSFM_RANSAC_RANSAC_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "ncsfm/ransac/sampler.h"

namespace ncsfm {

// LO-MSAC: RANSAC scored by truncated squared residuals (MSAC), with local optimisation of every new
// best model (non-minimal re-estimation on its inliers, iterated) and of hypotheses that come close to it
// (RansacOptions::local_optimization_margin), adaptive termination from the inlier ratio and the
// confidence, and a deterministic seed.
//
// The Estimator holds its data and provides (COLMAP's contract, bound to the data):
//   using Model = ...;
//   int kMinNumSamples;                                              (static constexpr or member)
//   size_t NumData() const;
//   int EstimateMinimal(const std::vector<int>& sample, std::vector<Model>* models) const;
//   int EstimateNonMinimal(const std::vector<int>& sample, const Model& current,
//                          std::vector<Model>* models) const;   // current: the model `sample` are the
//                                                                // inliers of (a start for iterative fits)
//   double Residual(const Model& model, int i) const;                           // datum i's residual
//   bool IsSampleDegenerate(const std::vector<int>& sample) const;              // cheap pre-check
// Residuals are in the units of RansacOptions::max_error (for relative pose: radians).
struct RansacOptions {
  double max_error = 0.0;          // inlier threshold on the residual; > 0
  double confidence = 0.999;       // probability of drawing at least one all-inlier sample
  int min_iterations = 10;
  int max_iterations = 100000;
  // Assumed lower bound of the inlier ratio for the termination formula (guards against drawing
  // forever when the best model so far has few inliers).
  double min_inlier_ratio = 0.05;
  bool local_optimization = true;
  int local_optimization_iterations = 4;  // re-estimate on inliers until stable, at most this often
  // Also locally optimise a hypothesis that does not beat the best model but comes within this margin of it:
  // MSAC cost <= best + margin * (best's inlier count) * max_error^2 (a fresh hypothesis in another basin is
  // rougher than the polished best, so it can lose to it before its own optimisation). 0: only new bests.
  double local_optimization_margin = 0.2;
  uint64_t random_seed = 0;

  bool IsValid(std::string* error) const {
    if (!(max_error > 0.0) || !std::isfinite(max_error)) return Fail(error, "max_error must be > 0 and finite");
    if (!(confidence > 0.0 && confidence < 1.0)) return Fail(error, "confidence must be in (0, 1)");
    if (min_iterations < 0) return Fail(error, "min_iterations must be >= 0");
    if (max_iterations < std::max(1, min_iterations)) return Fail(error, "max_iterations must be >= max(1, min_iterations)");
    if (!(min_inlier_ratio > 0.0 && min_inlier_ratio <= 1.0)) return Fail(error, "min_inlier_ratio must be in (0, 1]");
    if (local_optimization_iterations < 0) return Fail(error, "local_optimization_iterations must be >= 0");
    if (!(local_optimization_margin >= 0.0) || !std::isfinite(local_optimization_margin)) {
      return Fail(error, "local_optimization_margin must be >= 0 and finite");
    }
    return true;
  }

 private:
  static bool Fail(std::string* error, const char* message) {
    if (error) *error = message;
    return false;
  }
};

template <typename Model>
struct RansacReport {
  bool success = false;
  int num_trials = 0;               // samples drawn
  int num_local_optimizations = 0;
  double score = std::numeric_limits<double>::infinity();  // MSAC cost of the model (lower is better)
  int num_inliers = 0;
  std::vector<char> inlier_mask;    // 1 = inlier, one per datum
  Model model{};
  std::string message;              // why it failed, if it did
};

// Number of iterations needed to draw one all-inlier sample of size s with probability `confidence`
// when the inlier ratio is w.
inline int RansacRequiredIterations(double inlier_ratio, int sample_size, double confidence, int max_iterations) {
  const double p_good = std::pow(std::clamp(inlier_ratio, 0.0, 1.0), sample_size);
  if (p_good >= 1.0) return 1;
  if (p_good <= 0.0) return max_iterations;
  const double n = std::log(1.0 - confidence) / std::log1p(-p_good);
  if (!std::isfinite(n) || n >= static_cast<double>(max_iterations)) return max_iterations;
  return std::max(1, static_cast<int>(std::ceil(n)));
}

template <typename Estimator>
class LoMsac {
 public:
  using Model = typename Estimator::Model;

  LoMsac(const RansacOptions& options, const Estimator& estimator) : options_(options), estimator_(estimator) {}

  RansacReport<Model> Estimate() const {
    RansacReport<Model> report;
    std::string error;
    if (!options_.IsValid(&error)) {
      report.message = "invalid RANSAC options: " + error;
      return report;
    }
    const int n = static_cast<int>(estimator_.NumData());
    const int s = estimator_.kMinNumSamples;
    if (n < s) {
      report.message = "too few data: " + std::to_string(n) + " < minimal sample " + std::to_string(s);
      return report;
    }
    UniformSampler sampler(n, options_.random_seed);
    std::vector<int> sample;
    std::vector<Model> models;
    double best_score = std::numeric_limits<double>::infinity();
    int best_inliers = 0;
    Model best_model{};
    int required = options_.max_iterations;
    const double threshold_sq = options_.max_error * options_.max_error;

    // MSAC cost, abandoned (returning +inf) as soon as it exceeds `bound`: most hypotheses are bad and
    // are rejected after a few data.
    auto score_model = [&](const Model& model, double bound, int* inliers) {
      double cost = 0.0;
      int count = 0;
      for (int i = 0; i < n; ++i) {
        const double r = estimator_.Residual(model, i);
        const double r2 = std::isfinite(r) ? r * r : threshold_sq;
        if (r2 < threshold_sq) {
          cost += r2;
          ++count;
        } else {
          cost += threshold_sq;
        }
        if (cost > bound) return std::numeric_limits<double>::infinity();
      }
      *inliers = count;
      return cost;
    };
    auto inlier_indices = [&](const Model& model) {
      std::vector<int> idx;
      for (int i = 0; i < n; ++i) {
        const double r = estimator_.Residual(model, i);
        if (std::isfinite(r) && r * r < threshold_sq) idx.push_back(i);
      }
      return idx;
    };
    // Local optimisation from `current` (the best model, or a challenger: see local_optimization_margin) with
    // MSAC cost `current_cost`: re-estimation on its inliers, kept while it lowers the cost, at most
    // local_optimization_iterations times; any model better than the best becomes the best.
    auto local_optimize_from = [&](Model current, double current_cost) {
      for (int it = 0; it < options_.local_optimization_iterations; ++it) {
        const std::vector<int> inliers = inlier_indices(current);
        if (static_cast<int>(inliers.size()) <= s) return;
        std::vector<Model> refined;
        if (estimator_.EstimateNonMinimal(inliers, current, &refined) <= 0) return;
        ++report.num_local_optimizations;
        bool improved = false;
        for (const Model& m : refined) {
          int count = 0;
          const double cost = score_model(m, current_cost, &count);
          if (!(cost < current_cost)) continue;
          current = m;
          current_cost = cost;
          improved = true;
          if (cost < best_score) {
            best_score = cost;
            best_inliers = count;
            best_model = m;
          }
        }
        if (!improved) return;
      }
    };
    auto local_optimize = [&]() { local_optimize_from(best_model, best_score); };

    std::vector<std::pair<Model, double>> challengers;

    int trial = 0;
    for (; trial < options_.max_iterations; ++trial) {
      if (trial >= options_.min_iterations && trial >= required) break;
      sampler.Sample(s, &sample);
      if (estimator_.IsSampleDegenerate(sample)) continue;
      models.clear();
      if (estimator_.EstimateMinimal(sample, &models) <= 0) continue;
      bool improved = false;
      challengers.clear();
      const double margin = options_.local_optimization_margin * best_inliers * threshold_sq;
      for (const Model& m : models) {
        int inliers = 0;
        const double cost = score_model(m, best_score + margin, &inliers);
        if (cost < best_score) {
          best_score = cost;
          best_inliers = inliers;
          best_model = m;
          improved = true;
        } else if (options_.local_optimization && margin > 0.0 && std::isfinite(cost)) {
          challengers.emplace_back(m, cost);
        }
      }
      if (!improved && !challengers.empty()) {
        const double before = best_score;
        for (const auto& [m, cost] : challengers) local_optimize_from(m, cost);
        improved = best_score < before;
      } else if (improved) {
        if (options_.local_optimization) local_optimize();
      }
      if (improved) {
        const double ratio = std::max(options_.min_inlier_ratio, static_cast<double>(best_inliers) / n);
        required = RansacRequiredIterations(ratio, s, options_.confidence, options_.max_iterations);
      }
    }
    report.num_trials = trial;
    if (!std::isfinite(best_score) || best_inliers < s) {
      report.message = "no model with at least " + std::to_string(s) + " inliers in " + std::to_string(trial) +
                       " samples";
      return report;
    }
    // Final polish on all inliers (kept only if it does not score worse).
    if (options_.local_optimization) local_optimize();
    report.success = true;
    report.model = best_model;
    report.score = best_score;
    const std::vector<int> inliers = inlier_indices(best_model);
    report.num_inliers = static_cast<int>(inliers.size());
    report.inlier_mask.assign(n, 0);
    for (int i : inliers) report.inlier_mask[i] = 1;
    return report;
  }

 private:
  RansacOptions options_;
  const Estimator& estimator_;
};

}  // namespace ncsfm

#endif  // NCSFM_RANSAC_RANSAC_H_
