#include "ncsfm/twoview/estimate_relative_pose_robust.h"

#include <utility>

#include "ncsfm/pose/linear_relative_pose.h"
#include "ncsfm/ransac/relative_pose_estimator.h"
#include "ncsfm/twoview/two_view_internal.h"

namespace ncsfm {

RobustRelativePoseOptions::RobustRelativePoseOptions() { ransac.max_error = kDefaultMaxAngularErrorRad; }

bool RobustRelativePoseOptions::IsValid(std::string* error) const {
  std::string e;
  if (!two_view.IsValid(&e)) {
    if (error) *error = e;
    return false;
  }
  if (!ransac.IsValid(&e)) {
    if (error) *error = "ransac: " + e;
    return false;
  }
  return true;
}

Status EstimateRelativePoseRobust(const RobustRelativePoseOptions& options, const std::vector<Ray>& rays1,
                                  const std::vector<Ray>& rays2, RobustRelativePoseReport* report) {
  *report = RobustRelativePoseReport();
  RelativePoseReport& tv = report->two_view;
  auto fail = [&tv](Status s) {
    tv.status = s;
    tv.candidates.clear();
    return s;
  };
  std::string error;
  if (!options.IsValid(&error)) return fail(Status(StatusCode::kInvalidArgument, "invalid options: " + error));
  std::vector<PluckerLine> lines1, lines2;
  Status s = internal::PrepareTwoView(options.two_view, rays1, rays2, &tv, &lines1, &lines2);
  if (!s.ok()) return fail(s);

  const CanonicalFrame& f1 = tv.classification1.frame;
  const CanonicalFrame& f2 = tv.classification2.frame;
  LinearRelativePoseOptions linear;
  linear.xslit_parameters_known = options.two_view.xslit_parameters_known;
  // If the linear system of ALL correspondences is degenerate, so is every sample's (a subset's null
  // space contains the whole set's), and RANSAC could only spend max_iterations to fail without saying
  // why: report the degeneracy at once (the matrix alone: poses from all data, outliers included, would
  // be discarded, and the x-slit-finite-infinite extraction's multi-start scan costs ~4% of its RANSAC).
  {
    ReducedEssential all_essential;
    const Status all = LinearEssentialInCanonicalFrames(tv.camera_class, linear, lines1, lines2, f1, f2,
                                                        &all_essential);
    if (all.code() == StatusCode::kDegenerate) {
      return fail(Status(StatusCode::kDegenerate, "all " + std::to_string(lines1.size()) + " correspondences: " +
                                                      all.message()));
    }
  }
  std::vector<Ray> can1, can2;
  can1.reserve(rays1.size());
  can2.reserve(rays2.size());
  for (const Ray& r : rays1) can1.push_back(r.Transformed(f1.canonical_from_local));
  for (const Ray& r : rays2) can2.push_back(r.Transformed(f2.canonical_from_local));
  RelativePoseEstimator estimator(tv.camera_class, linear, f1, f2, can1, can2);
  estimator.set_degeneracy_threshold(options.ransac.max_error);
  const RansacReport<Rigid3d> ransac = LoMsac<RelativePoseEstimator>(options.ransac, estimator).Estimate();
  report->num_trials = ransac.num_trials;
  report->num_local_optimizations = ransac.num_local_optimizations;
  if (!ransac.success) {
    return fail(Status(StatusCode::kNoSolution, std::string("robust estimation failed for class ") +
                                                    CameraClassName(tv.camera_class) + ": " + ransac.message));
  }

  // Final linear least squares on the inliers; fall back to RANSAC's model if it fails.
  std::vector<Ray> in1, in2;
  std::vector<PluckerLine> inl1, inl2;
  for (size_t i = 0; i < rays1.size(); ++i) {
    if (!ransac.inlier_mask[i]) continue;
    in1.push_back(rays1[i]);
    in2.push_back(rays2[i]);
    inl1.push_back(lines1[i]);
    inl2.push_back(lines2[i]);
  }
  std::vector<RelativePoseCandidate> candidates;
  s = LinearRelativePoseInCanonicalFrames(tv.camera_class, linear, inl1, inl2, f1, f2, &tv.essential, &candidates);
  if (!s.ok() || candidates.empty()) {
    candidates.assign(1, RelativePoseCandidate());
    candidates[0].cam2_from_cam1 = ransac.model;
  }
  // The inlier fit is kept only if it explains at least as many correspondences as RANSAC's model.
  s = internal::FinishTwoView(options.two_view, in1, in2, inl1, inl2, std::move(candidates), &tv);
  if (!s.ok()) return fail(s);
  const Rigid3d ransac_local = LocalPoseFromCanonical(ransac.model, f1, f2);
  // Same residual as RANSAC's, evaluated in the canonical frames.
  auto count_inliers = [&](const Rigid3d& local_pose, std::vector<double>* errors) {
    const Rigid3d pose = CanonicalPoseFromLocal(local_pose, f1, f2);
    errors->resize(rays1.size());
    int count = 0;
    for (size_t i = 0; i < rays1.size(); ++i) {
      (*errors)[i] = estimator.Residual(pose, static_cast<int>(i));
      count += (*errors)[i] < options.ransac.max_error;
    }
    return count;
  };
  std::vector<double> errors_fit, errors_ransac;
  const int n_fit = count_inliers(tv.candidates.front().cam2_from_cam1, &errors_fit);
  const int n_ransac = count_inliers(ransac_local, &errors_ransac);
  // A pushbroom fit in the coincident-planes valley (RelativePoseEstimator::IsModelDegenerate, which RANSAC's
  // hypotheses passed) explains pairs that cannot correspond, so its count is no argument for it: robust matrix,
  // pushbroom N = 100 50%, trial 116 (truth 1.3 deg from coincidence): the inlier fit lay on it with |t| 1e8
  // times the truth and explained 22% of shuffled pairs.
  const bool fit_degenerate =
      estimator.IsModelDegenerate(CanonicalPoseFromLocal(tv.candidates.front().cam2_from_cam1, f1, f2)) &&
      !estimator.IsModelDegenerate(ransac.model);
  if (n_ransac > n_fit || fit_degenerate) {
    RelativePoseCandidate c;
    c.cam2_from_cam1 = ransac_local;
    c.unobservable = tv.candidates.front().unobservable;
    tv.candidates.insert(tv.candidates.begin(), c);
    errors_fit.swap(errors_ransac);
  }
  report->angular_errors_rad = std::move(errors_fit);
  tv.residuals.clear();  // the per-correspondence errors are angular_errors_rad, over all correspondences
  report->inlier_mask.assign(rays1.size(), 0);
  report->num_inliers = 0;
  for (size_t i = 0; i < rays1.size(); ++i) {
    if (report->angular_errors_rad[i] < options.ransac.max_error) {
      report->inlier_mask[i] = 1;
      ++report->num_inliers;
    }
  }
  tv.status = Status::Ok();
  return tv.status;
}

}  // namespace ncsfm
