// Issue 5: "a camera facing a small spherical mirror is nearly central: the Cramér-Rao bound on |t| is about
// 0.15 for |t| = 1 at 1 px; the covariance must say so". Checked on the real catadioptric camera of
// ncsfm_datagen (data_gen family spherical_mirror: a pinhole facing a convex spherical mirror, rays leaving
// the mirror surface; axial-finite), not an emulation: the Cramér-Rao bound on |t| is a large fraction of |t|,
// refinement from a perturbed start attains the bound (RMS errors within 10%), the refined pose's covariance
// reports the large standard deviation of |t|, that standard deviation is the spread of |t| over repeated
// noise, and the whole 6-DOF covariance matches the spread of the errors (mean normalised squared error within
// 15% of 6).
// (pose_covariance_test.cc has the same checks on the simpler classes, and NearlyCentralCameraHasAWeakScale the
// emulated small camera against a 0.5 m rig.)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "data_gen/synthetic_world.h"
#include "ncsfm/refine/refine_relative_pose.h"
#include "ncsfm/testing/sanitizers.h"
#include "refine_test_utils.h"

namespace ncsfm {
namespace {

using testing_refine::AddDirectionNoise;
using testing_refine::kDegToRad;
using testing_refine::kOnePixelRad;
using testing_refine::PerturbPose;
using testing_refine::PoseError;

// The noise-free mirror world of `seed` (N = 100) in the canonical frame of its class, where t is the physical
// baseline between the two mirror positions.
struct MirrorScene {
  std::vector<Ray> rays1, rays2;
  Rigid3d truth;
  CameraClass camera_class = CameraClass::kAxialFinite;
};

MirrorScene MakeMirrorScene(uint64_t seed) {
  WorldOptions options;
  options.family = "spherical_mirror";
  options.num_correspondences = 100;
  options.seed = seed;
  SyntheticWorld world;
  const Status status = GenerateWorld(options, &world);
  EXPECT_TRUE(status.ok()) << status.message();
  MirrorScene scene;
  if (!status.ok()) return scene;
  const Rigid3d& frame = world.canonical_from_local;
  for (size_t i = 0; i < world.rays1.size(); ++i) {
    scene.rays1.push_back(world.rays1[i].Transformed(frame));
    scene.rays2.push_back(world.rays2[i].Transformed(frame));
  }
  scene.truth = frame * world.cam2_from_cam1 * frame.Inverse();
  scene.camera_class = world.camera_class.value_or(CameraClass::kAxialFinite);
  return scene;
}

// Refinement (default options) of `trials` noisy copies of the scene (1 px per axis), each from the truth moved
// by 0.5 deg and 2% of |t|; the statistics of the refined poses against the truth and of their covariances.
struct NoisyTrials {
  double reported_scale_std = 0.0;  // sqrt of the mean reported variance of t along t_hat
  double rms_scale_error = 0.0;     // of t . t_hat - |t|
  double mean_nse = 0.0;            // of e^T Sigma^-1 e, e = PoseError
  double rms_rotation = 0.0, rms_translation = 0.0;
  int min_num_observable = 6;
};

void RefineNoisyTrials(const MirrorScene& scene, int trials, uint64_t rng_seed, NoisyTrials* out) {
  const double t_norm = scene.truth.translation.norm();
  const Eigen::Vector3d t_hat = scene.truth.translation / t_norm;
  Random rng(rng_seed);
  double sum_scale_var = 0.0, sum_scale_sq = 0.0, sum_nse = 0.0, sum_rotation_sq = 0.0, sum_translation_sq = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    const std::vector<Ray> rays1 = AddDirectionNoise(scene.rays1, kOnePixelRad, &rng);
    const std::vector<Ray> rays2 = AddDirectionNoise(scene.rays2, kOnePixelRad, &rng);
    const Rigid3d start = PerturbPose(scene.truth, 0.5 * kDegToRad, 0.02, &rng);
    RefineResult result;
    const Status status = RefineRelativePose(RefineOptions(), rays1, rays2, scene.camera_class, start, &result);
    ASSERT_TRUE(status.ok()) << "trial " << trial << ": " << status.message();
    ASSERT_TRUE(result.has_covariance) << result.covariance_message;
    const Eigen::Matrix<double, 6, 6>& cov = result.covariance.covariance;
    out->min_num_observable = std::min(out->min_num_observable, result.covariance.num_observable);
    sum_scale_var += t_hat.dot(cov.bottomRightCorner<3, 3>() * t_hat);
    const double scale_error = result.cam2_from_cam1.translation.dot(t_hat) - t_norm;
    sum_scale_sq += scale_error * scale_error;
    const Eigen::Matrix<double, 6, 1> e = PoseError(result.cam2_from_cam1, scene.truth);
    sum_nse += e.dot(cov.ldlt().solve(e));
    sum_rotation_sq += e.head<3>().squaredNorm();
    sum_translation_sq += e.tail<3>().squaredNorm();
  }
  out->reported_scale_std = std::sqrt(sum_scale_var / trials);
  out->rms_scale_error = std::sqrt(sum_scale_sq / trials);
  out->mean_nse = sum_nse / trials;
  out->rms_rotation = std::sqrt(sum_rotation_sq / trials);
  out->rms_translation = std::sqrt(sum_translation_sq / trials);
}

// Seed 9's mirror world is the case: the bound on |t| is 0.13 |t| (|t| = 0.58 m), the reported
// standard deviation 0.14 |t| (measured over these 1000 trials; RMS errors 2% (rotation) and 5% (translation)
// above the bound, mean normalised squared error 6.48). Most seeds give 3-10%: the bound depends on
// the mirror's size, its distance and the depth of the scene.
TEST(RefineCovarianceMirror, ReportsTheWeakScaleOfANearlyCentralCatadioptricCamera) {
  NCSFM_SKIP_STATISTICAL_TEST_UNDER_SANITIZERS();
  constexpr uint64_t kSeed = 9;
  // 1000 trials: the mean of chi^2(6) over 200 trials still has a standard deviation of 0.25 (4% of 6), and the
  // scale's slightly heavy tail makes the mean converge more slowly.
  constexpr int kTrials = 1000;
  const MirrorScene scene = MakeMirrorScene(kSeed);
  ASSERT_FALSE(scene.rays1.empty());
  ASSERT_EQ(scene.camera_class, CameraClass::kAxialFinite);
  const double t_norm = scene.truth.translation.norm();
  const Eigen::Vector3d t_hat = scene.truth.translation / t_norm;
  // The Cramér-Rao bound: the covariance of the refinement of the noise-free rays from the truth with the noise
  // level given, i.e. sigma^2 times the inverse of the Fisher information at the truth (points at the truth,
  // eliminated by the Schur complement).
  RefineOptions crb_options;
  crb_options.noise_sigma_rad = kOnePixelRad;
  RefineResult crb_result;
  ASSERT_TRUE(RefineRelativePose(crb_options, scene.rays1, scene.rays2, scene.camera_class, scene.truth, &crb_result)
                  .ok());
  ASSERT_TRUE(crb_result.has_covariance);
  const Eigen::Matrix<double, 6, 6>& crb = crb_result.covariance.covariance;
  NoisyTrials r;
  RefineNoisyTrials(scene, kTrials, 5, &r);
  if (HasFatalFailure()) return;
  ASSERT_EQ(r.min_num_observable, 6);
  const double reported_std = r.reported_scale_std, rms_scale_error = r.rms_scale_error, mean_nse = r.mean_nse;
  const double rms_rotation = r.rms_rotation, rms_translation = r.rms_translation;
  const double crb_rotation = std::sqrt(crb.topLeftCorner<3, 3>().trace());
  const double crb_translation = std::sqrt(crb.bottomRightCorner<3, 3>().trace());
  const double crb_scale = std::sqrt(t_hat.dot(crb.bottomRightCorner<3, 3>() * t_hat));
  std::printf("[ mirror   ] Cramer-Rao bound: rotation %.4g rad, translation %.4g m, |t| %.4g m (%.1f %% of |t|); "
              "RMS errors: rotation %.4g rad, translation %.4g m\n",
              crb_rotation, crb_translation, crb_scale, 100.0 * crb_scale / t_norm, rms_rotation, rms_translation);
  std::printf("[ mirror   ] |t| = %.3f m: reported std(|t|) %.4f (%.1f %% of |t|), RMS |t| error %.4f over %d trials; "
              "mean normalised squared error %.3f for 6 DOF\n",
              t_norm, reported_std, 100.0 * reported_std / t_norm, rms_scale_error, kTrials, mean_nse);
  // The refinement attains the bound (issue 5: within 10%), and the bound on |t| is the "about 0.15".
  EXPECT_NEAR(rms_rotation / crb_rotation, 1.0, 0.1);
  EXPECT_NEAR(rms_translation / crb_translation, 1.0, 0.1);
  EXPECT_GT(crb_scale / t_norm, 0.1);
  // The covariance says the scale is weak ...
  EXPECT_GT(reported_std / t_norm, 0.1);
  // ... by as much as it is: the reported standard deviation is the spread of |t| ...
  EXPECT_NEAR(rms_scale_error / reported_std, 1.0, 0.15);
  // ... and the whole covariance is that of the errors.
  EXPECT_NEAR(mean_nse / 6.0, 1.0, 0.15);
}

// Another world of the same family (seed 1: mirror, placement, motion and scene drawn anew) observes the scale
// far better (2.9% of |t|, measured as above): the reported standard deviation follows the geometry, and matches
// the spread in both, rather than being a fixed fraction of |t|.
TEST(RefineCovarianceMirror, ScaleUncertaintyDependsOnTheGeometry) {
  NCSFM_SKIP_STATISTICAL_TEST_UNDER_SANITIZERS();
  constexpr int kTrials = 200;
  double relative_std[2];
  const uint64_t seeds[2] = {1, 9};
  for (int k = 0; k < 2; ++k) {
    const MirrorScene scene = MakeMirrorScene(seeds[k]);
    ASSERT_FALSE(scene.rays1.empty());
    NoisyTrials r;
    RefineNoisyTrials(scene, kTrials, 7, &r);
    if (HasFatalFailure()) return;
    const double t_norm = scene.truth.translation.norm();
    relative_std[k] = r.reported_scale_std / t_norm;
    std::printf("[ mirror   ] seed %llu: reported std(|t|) %.2f %% of |t|, RMS |t| error %.2f %%\n",
                static_cast<unsigned long long>(seeds[k]), 100.0 * relative_std[k], 100.0 * r.rms_scale_error / t_norm);
    EXPECT_NEAR(r.rms_scale_error / r.reported_scale_std, 1.0, 0.2);
  }
  EXPECT_GT(relative_std[1], 3.0 * relative_std[0]);
}

}  // namespace
}  // namespace ncsfm
