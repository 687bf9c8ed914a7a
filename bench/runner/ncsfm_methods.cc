#include "bench/runner/ncsfm_methods.h"

#include <algorithm>
#include <string>

#include "ncsfm/refine/refine_relative_pose.h"
#include "ncsfm/twoview/estimate_relative_pose.h"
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

class NcsfmRansac : public Method {
 public:
  explicit NcsfmRansac(bool refine) : refine_(refine) {}
  std::string name() const override { return refine_ ? "ncsfm_refined" : "ncsfm_ransac"; }
  bool Solve(const Problem& problem, MethodOutput* output) const override {
    RobustRelativePoseOptions options;
    options.two_view.camera_class = problem.camera_class;
    options.ransac.max_error = problem.options.inlier_threshold_rad;
    options.ransac.max_iterations = problem.options.ransac_max_iterations;
    options.ransac.min_iterations = std::min(options.ransac.min_iterations, options.ransac.max_iterations);
    options.ransac.confidence = problem.options.ransac_confidence;
    options.ransac.random_seed = problem.options.seed;
    RobustRelativePoseReport report;
    const Status s = EstimateRelativePoseRobust(options, problem.rays1, problem.rays2, &report);
    output->num_iterations = report.num_trials;
    if (!s.ok()) {
      output->message = s.ToString();
      return false;
    }
    Rigid3d pose = report.two_view.best()->cam2_from_cam1;
    output->num_inliers = report.num_inliers;
    if (refine_) {
      std::vector<Ray> in1, in2;
      for (size_t i = 0; i < report.inlier_mask.size(); ++i) {
        if (!report.inlier_mask[i]) continue;
        in1.push_back(problem.rays1[i]);
        in2.push_back(problem.rays2[i]);
      }
      RefineOptions refine;
      refine.loss = RobustLossType::kHuber;
      refine.loss_scale_rad = problem.options.inlier_threshold_rad / 3.0;
      refine.compute_covariance = false;
      RefineResult refined;
      if (RefineRelativePose(refine, in1, in2, problem.camera_class, pose, &refined).ok()) {
        pose = refined.cam2_from_cam1;
      }
    }
    output->cam2_from_cam1.assign(1, pose);
    return true;
  }

 private:
  bool refine_;
};

}  // namespace

void AppendNcsfmMethods(std::vector<std::shared_ptr<const Method>>* methods) {
  methods->push_back(std::make_shared<NcsfmLinear>());
  methods->push_back(std::make_shared<NcsfmRansac>(false));
  methods->push_back(std::make_shared<NcsfmRansac>(true));
}

}  // namespace bench
}  // namespace ncsfm
