#include "ncsfm/twoview/estimate_relative_pose_robust.h"

#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "ncsfm/ransac/relative_pose_estimator.h"
#include "ncsfm/testing/synthetic_scene.h"

namespace ncsfm {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

struct Outcome {
  bool success = false;
  double recall = 0.0;
};

Outcome RunTrial(CameraClass cls, double outlier_ratio, int n, uint64_t seed) {
  SyntheticSceneOptions options;
  options.camera_class = cls;
  options.num_correspondences = n;
  options.noise_rad = 1.0 / 800.0;  // 1 px at f = 800
  options.outlier_ratio = outlier_ratio;
  options.max_rotation_rad = 120.0 / kRadToDeg;
  options.random_local_frames = true;
  options.seed = seed;
  const SyntheticScene scene = MakeSyntheticScene(options);
  RobustRelativePoseOptions robust;
  robust.ransac.random_seed = seed;
  RobustRelativePoseReport report;
  Outcome out;
  const Status s = EstimateRelativePoseRobust(robust, scene.rays1, scene.rays2, &report);
  if (!s.ok()) return out;
  const Rigid3d& est = report.two_view.best()->cam2_from_cam1;
  const Rigid3d& truth = scene.cam2_from_cam1;
  const double rot = RotationAngleBetween(est.rotation, truth.rotation) * kRadToDeg;
  const CanonicalFrame& f1 = report.two_view.classification1.frame;
  const CanonicalFrame& f2 = report.two_view.classification2.frame;
  bool trans_ok = true;
  if (cls == CameraClass::kCentralFinite) {
    trans_ok = AngleBetweenVectors(CanonicalPoseFromLocal(est, f1, f2).translation,
                                   CanonicalPoseFromLocal(truth, f1, f2).translation) * kRadToDeg < 5.0;
  } else if (cls != CameraClass::kCentralInfinite) {
    trans_ok = (est.translation - truth.translation).norm() < 0.1 * truth.translation.norm();
  }
  // Recall over the true inliers that are inliers by the threshold under the TRUE pose (the x-slit noise
  // model rebuilds rays through displaced points, so some true matches exceed any fixed threshold).
  std::vector<Ray> can1, can2;
  for (size_t i = 0; i < scene.rays1.size(); ++i) {
    can1.push_back(scene.rays1[i].Transformed(f1.canonical_from_local));
    can2.push_back(scene.rays2[i].Transformed(f2.canonical_from_local));
  }
  const RelativePoseEstimator scorer(report.two_view.camera_class, LinearRelativePoseOptions(), f1, f2, can1, can2);
  const Rigid3d truth_canonical = CanonicalPoseFromLocal(truth, f1, f2);
  int inliers = 0, recalled = 0;
  for (size_t i = 0; i < scene.is_outlier.size(); ++i) {
    if (scene.is_outlier[i] || scorer.Residual(truth_canonical, static_cast<int>(i)) >= robust.ransac.max_error) continue;
    ++inliers;
    recalled += report.inlier_mask[i];
  }
  out.recall = static_cast<double>(recalled) / inliers;
  // Orthographic cameras observe only alpha, gamma and t_perp: judge them by recall alone here
  // (their observables are checked noise-free in estimate_relative_pose_test).
  out.success = (cls == CameraClass::kCentralInfinite || rot < 1.0) && trans_ok;
  return out;
}

class RobustTest : public ::testing::TestWithParam<CameraClass> {};

// 30% outliers: every class, 10 seeded trials (the 100-trial sweeps belong in the benchmark).
TEST_P(RobustTest, ThirtyPercentOutliers) {
  int successes = 0;
  double min_recall = 1.0;
  const int kTrials = 10;
  for (int t = 0; t < kTrials; ++t) {
    const Outcome o = RunTrial(GetParam(), 0.3, 100, 500 + t);
    successes += o.success;
    if (o.success) min_recall = std::min(min_recall, o.recall);
  }
  EXPECT_GE(successes, kTrials - 1) << CameraClassName(GetParam());
  // Inliers are decided by the LINEAR estimate here (measured worst recall 0.925, x-slit); the 95%
  // is for the refined pose (the calibration tool refines on the inliers before deciding them).
  EXPECT_GE(min_recall, 0.90);
}

INSTANTIATE_TEST_SUITE_P(AllClasses, RobustTest, ::testing::ValuesIn(kAllCameraClasses),
                         [](const auto& info) {
                           std::string name = CameraClassName(info.param);
                           for (char& ch : name) if (ch == '-') ch = '_';
                           return name;
                         });

// 50% outliers on every class (issue 5: N = 100, 1 px): the five- and six-point hypotheses make it
// practical everywhere. A handful of seeded trials (the 100-trial matrix is the benchmark's); measured
// with these seeds: all 5 succeed on every class, at 1-45 ms CPU per problem (see relative_pose_estimator.h).
TEST_P(RobustTest, FiftyPercentOutliers) {
  constexpr int kTrials = 5;
  int successes = 0;
  double min_recall = 1.0;
  for (int t = 0; t < kTrials; ++t) {
    const Outcome o = RunTrial(GetParam(), 0.5, 100, 900 + t);
    successes += o.success;
    if (o.success) min_recall = std::min(min_recall, o.recall);
  }
  std::cout << "[robust 50%] " << CameraClassName(GetParam()) << ": " << successes << "/" << kTrials
            << " succeeded, min recall " << min_recall << "\n";
  EXPECT_GE(successes, kTrials - 1) << CameraClassName(GetParam());
  EXPECT_GE(min_recall, 0.90) << CameraClassName(GetParam());
}

TEST(Robust, AllOutliersFailWithAReason) {
  SyntheticSceneOptions options;
  options.camera_class = CameraClass::kCentralFinite;
  options.num_correspondences = 60;
  options.outlier_ratio = 1.0;
  const SyntheticScene scene = MakeSyntheticScene(options);
  RobustRelativePoseOptions robust;
  robust.ransac.max_iterations = 2000;
  RobustRelativePoseReport report;
  const Status s = EstimateRelativePoseRobust(robust, scene.rays1, scene.rays2, &report);
  // Random matches can still be "explained" by some pose for a few rays; what must not happen is a
  // pose claiming most of them.
  if (s.ok()) {
    EXPECT_LT(report.num_inliers, 30);
  } else {
    EXPECT_EQ(s.code(), StatusCode::kNoSolution);
  }
}

}  // namespace
}  // namespace ncsfm
