#include "bench/runner/ncsfm_methods.h"

#include <algorithm>
#include <string>

#include "ncsfm/twoview/estimate_relative_pose.h"
#include "ncsfm/twoview/estimate_relative_pose_refined.h"
#include "ncsfm/twoview/estimate_relative_pose_robust.h"

namespace ncsfm {
namespace bench {
namespace {

class NcsfmLinear : public Method {
 public:
  std::string name() const override { return "ncsfm_linear"; }
  bool Solve(const Problem& problem, MethodOutput* output) const override {
    RelativePoseOptions options;
    options.camera_class = problem.camera_class;
    RelativePoseReport report;
    const Status s = EstimateRelativePose(options, problem.rays1, problem.rays2, &report);
    if (!s.ok()) {
      output->message = s.ToString();
      return false;
    }
    output->cam2_from_cam1.assign(1, report.best()->cam2_from_cam1);
    return true;
  }
};

RobustRelativePoseOptions RobustOptions(const Problem& problem) {
  RobustRelativePoseOptions options;
  options.two_view.camera_class = problem.camera_class;
  options.ransac.max_error = problem.options.inlier_threshold_rad;
  options.ransac.max_iterations = problem.options.ransac_max_iterations;
  options.ransac.min_iterations = std::min(options.ransac.min_iterations, options.ransac.max_iterations);
  options.ransac.confidence = problem.options.ransac_confidence;
  options.ransac.random_seed = problem.options.seed;
  return options;
}

// LO-MSAC + linear least squares on the inliers (EstimateRelativePoseRobust).
class NcsfmRansac : public Method {
 public:
  std::string name() const override { return "ncsfm_ransac"; }
  bool Solve(const Problem& problem, MethodOutput* output) const override {
    RobustRelativePoseReport report;
    const Status s = EstimateRelativePoseRobust(RobustOptions(problem), problem.rays1, problem.rays2, &report);
    output->num_iterations = report.num_trials;
    if (!s.ok()) {
      output->message = s.ToString();
      return false;
    }
    output->num_inliers = report.num_inliers;
    output->cam2_from_cam1.assign(1, report.two_view.best()->cam2_from_cam1);
    return true;
  }
};

// ncsfm's robust pipeline with refinement (EstimateRelativePoseRefined): the above, then the gold-standard
// refinement on the inliers with the deletion test and inlier rounds. No covariance (OpenGV computes none).
class NcsfmRefined : public Method {
 public:
  std::string name() const override { return "ncsfm_refined"; }
  bool Solve(const Problem& problem, MethodOutput* output) const override {
    RefinedRelativePoseOptions options;
    options.robust = RobustOptions(problem);
    options.refine.compute_covariance = false;
    RefinedRelativePoseReport report;
    const Status s = EstimateRelativePoseRefined(options, problem.rays1, problem.rays2, &report);
    output->num_iterations = report.robust.num_trials;
    if (!s.ok()) {
      output->message = s.ToString();
      return false;
    }
    output->num_inliers = report.refinement.num_inliers;
    output->cam2_from_cam1.assign(1, report.refinement.cam2_from_cam1);
    return true;
  }
};

}  // namespace

void AppendNcsfmMethods(std::vector<std::shared_ptr<const Method>>* methods) {
  methods->push_back(std::make_shared<NcsfmLinear>());
  methods->push_back(std::make_shared<NcsfmRansac>());
  methods->push_back(std::make_shared<NcsfmRefined>());
}

}  // namespace bench
}  // namespace ncsfm
