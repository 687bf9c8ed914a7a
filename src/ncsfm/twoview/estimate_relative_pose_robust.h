#ifndef NCSFM_TWOVIEW_ESTIMATE_RELATIVE_POSE_ROBUST_H_
#define NCSFM_TWOVIEW_ESTIMATE_RELATIVE_POSE_ROBUST_H_

#include <string>
#include <vector>

#include "ncsfm/ransac/ransac.h"
#include "ncsfm/twoview/estimate_relative_pose.h"

namespace ncsfm {

// Robust two-view generalised relative pose: EstimateRelativePose's class detection and canonical
// frames, then LO-MSAC (ransac/relative_pose_estimator.h) with angular residuals measured from each
// ray's origin, then a least-squares linear estimate on the inliers. Classification runs on each view's
// rays alone, so mismatched correspondences do not affect it (every ray of a view is a true ray of that
// camera).
//
// Pose convention: cam2_from_cam1, X2 = R X1 + t, in the caller's local frames.
//
// Degenerate data: the class's linear solver first runs on ALL correspondences; if it reports
// kDegenerate (e.g. central rays forced to non-central, coplanar rays, pure rotation of a central camera),
// that status is returned without sampling, since every sample's system is then degenerate too.
//
// Hypotheses come from small samples: the five-point solver (central-finite), the linear 4-point
// solver (central-infinite) and the numerical six-point solver (every non-central class), so 50%
// outliers are practical on every class (measured in tests/twoview and ransac/relative_pose_estimator.h);
// local optimisation and the final fit use the class's linear least squares. max_iterations bounds
// the time; the report says how many samples were drawn.
struct RobustRelativePoseOptions {
  RelativePoseOptions two_view;
  RansacOptions ransac;
  RobustRelativePoseOptions();  // sets ransac.max_error to kDefaultMaxAngularErrorRad
  // 0.25 deg: 3.5 px at f = 800 px, i.e. about 3 sigma at 1 px noise per axis.
  static constexpr double kDefaultMaxAngularErrorRad = 0.25 * 3.14159265358979323846 / 180.0;

  bool IsValid(std::string* error) const;
};

struct RobustRelativePoseReport {
  // Class, frames, the essential matrix of the final fit on the inliers, candidates (best first).
  // two_view.residuals is left empty: angular_errors_rad below covers every correspondence.
  RelativePoseReport two_view;
  std::vector<char> inlier_mask;   // 1 = inlier, per correspondence
  int num_inliers = 0;
  int num_trials = 0;
  int num_local_optimizations = 0;
  // Per correspondence, under the best candidate: the RANSAC residual (angular error from each ray's
  // origin, radians; for orthographic cameras the unsigned angular gap, see RelativePoseEstimator).
  std::vector<double> angular_errors_rad;

  const Status& status() const { return two_view.status; }
};

Status EstimateRelativePoseRobust(const RobustRelativePoseOptions& options, const std::vector<Ray>& rays1,
                                  const std::vector<Ray>& rays2, RobustRelativePoseReport* report);

}  // namespace ncsfm

#endif  // NCSFM_TWOVIEW_ESTIMATE_RELATIVE_POSE_ROBUST_H_
