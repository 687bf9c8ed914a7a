#ifndef NCSFM_RANSAC_RELATIVE_POSE_ESTIMATOR_H_
#define NCSFM_RANSAC_RELATIVE_POSE_ESTIMATOR_H_

#include <vector>

#include "ncsfm/classify/canonical_frame.h"
#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/pose/linear_relative_pose.h"

namespace ncsfm {

// A LoMsac estimator (ransac/ransac.h) for two-view generalised relative pose of one camera class.
// Hypotheses come from the class's linear solver on samples of its minimal size (MATH.md §3: 17, 16,
// 11, 13, 10, 8, 4), which keeps every class on the most specific, best-conditioned model; local
// optimisation re-solves by least squares on the inliers. Residuals are angular errors (radians) from
// each ray's origin (pose/angular_error.h).
//
// Sample size decides the outlier ratios this can handle: a 17-ray sample is outlier-free with
// probability 0.7^17 = 2.3e-3 at 30% outliers (about 2,000 draws for 99% confidence) but 7.6e-6 at 50%
// (600,000 draws); the central and orthographic samples (8, 4) cope with 50% easily.
//
// All data in the CANONICAL frames of the class (frame1 / frame2); models are canonical
// cam2_from_cam1 poses (X2 = R X1 + t).
//
// Hypotheses with a baseline |t| above kMaxBaselineToCameraExtent times the camera's own extent (the RMS
// spread of the ray origins) are discarded where the scale is observable: they come from near-degenerate
// samples whose null vector has an R block near zero, and at such baselines angular errors measured from
// the rays' origins can no longer tell them from the truth (measured on x-slit data: |t| of 1e7 to 1e9
// collecting 60-70% of the correspondences).
class RelativePoseEstimator {
 public:
  using Model = Rigid3d;

  RelativePoseEstimator(CameraClass camera_class, const LinearRelativePoseOptions& options,
                        const CanonicalFrame& frame1, const CanonicalFrame& frame2, std::vector<Ray> rays1,
                        std::vector<Ray> rays2);

  const int kMinNumSamples;
  static constexpr double kMaxBaselineToCameraExtent = 1e4;

  size_t NumData() const { return rays1_.size(); }
  // The linear solvers detect degenerate samples themselves (nullity > 1).
  bool IsSampleDegenerate(const std::vector<int>& /*sample*/) const { return false; }
  int EstimateMinimal(const std::vector<int>& sample, std::vector<Model>* models) const;
  // Least squares on the sample; returns the candidates that put the most sample points in front.
  int EstimateNonMinimal(const std::vector<int>& sample, std::vector<Model>* models) const;
  // Angular error (radians) of correspondence i. Orthographic cameras (central-infinite) observe no
  // depth (beta, t3 and t_parallel are free, MATH.md §5), so there the residual is the distance between
  // the two rays divided by their larger |depth|: the angle the gap subtends, without cheirality.
  double Residual(const Model& model, int i) const;

 private:
  CameraClass camera_class_;
  LinearRelativePoseOptions options_;
  CanonicalFrame frame1_, frame2_;
  std::vector<Ray> rays1_, rays2_;
  std::vector<PluckerLine> lines1_, lines2_;
  double max_baseline_ = 0.0;  // 0: no bound (central classes, or rays from one point)
};

}  // namespace ncsfm

#endif  // NCSFM_RANSAC_RELATIVE_POSE_ESTIMATOR_H_
