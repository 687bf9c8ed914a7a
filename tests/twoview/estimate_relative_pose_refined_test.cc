#include "ncsfm/twoview/estimate_relative_pose_refined.h"

#include <cmath>
#include <cstdio>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "data_gen/robust_matrix.h"
#include "data_gen/synthetic_world.h"
#include "ncsfm/testing/synthetic_scene.h"

namespace ncsfm {
namespace {

constexpr double kOnePixelRad = 1.0 / 800.0;
// chi^2(3) at 99.9%: a translation error this many "sigmas" (squared, in the reported covariance) is wrong.
constexpr double kChi2Dof3Q999 = 16.27;

// The case of issue 5: ncsfm_datagen --family=spherical_mirror --num_correspondences=150 --noise_px=1
// --focal_px=800 --random_local_frames --outlier_ratio=0.2 --seed=7.
SyntheticWorld SphericalMirrorSeed7() {
  WorldOptions options;
  options.family = "spherical_mirror";
  options.num_correspondences = 150;
  options.noise_rad = kOnePixelRad;
  options.outlier_ratio = 0.2;
  options.random_local_frames = true;
  options.seed = 7;
  SyntheticWorld world;
  EXPECT_TRUE(GenerateWorld(options, &world).ok());
  return world;
}

// The seed of the relief scene of RefineOnScenePlane.MisfitTestKeepsTheUnconstrainedModelOfAReliefScene.
constexpr uint64_t kReliefSceneSeed = 1;

// Trial `trial` of a robust-matrix cell (data_gen/robust_matrix.h) and its seed.
RobustCase MatrixTrial(RobustFamily family, int n, double outlier_ratio, int trial, uint64_t* seed) {
  *seed = RobustTrialSeed(family, n, outlier_ratio, trial);
  RobustCase c;
  std::string error;
  EXPECT_TRUE(MakeRobustCase(family, n, outlier_ratio, *seed, &c, &error)) << error;
  return c;
}

// EstimateRelativePoseRefined with default options (but the planar step's mode) and the trial's seed; false if
// it failed.
bool RefineMatrixTrial(const RobustCase& c, uint64_t seed, RefinedRelativePoseReport* report,
                       PlanarSceneMode planar_scene = PlanarSceneMode::kDetect) {
  RefinedRelativePoseOptions options;
  options.robust.ransac.random_seed = seed;
  options.planar_scene = planar_scene;
  return EstimateRelativePoseRefined(options, c.rays1, c.rays2, report).ok();
}

// The rotation error (deg) of a report's pose, and the outliers among its inliers, against the trial's truth.
double RotationErrorDeg(const RefinedRelativePoseReport& r, const RobustCase& c) {
  return RotationAngleBetween(r.refinement.cam2_from_cam1.rotation, c.cam2_from_cam1.rotation) * 180.0 / M_PI;
}
int FalseInliers(const RefinedRelativePoseReport& r, const RobustCase& c) {
  int n = 0;
  for (size_t i = 0; i < c.is_outlier.size(); ++i) n += r.refinement.inlier_mask[i] && c.is_outlier[i];
  return n;
}

// dt^T Sigma_t^-1 dt of the refined translation against the truth.
double TranslationChi2(const RefineResult& refined, const Rigid3d& truth) {
  const Eigen::Vector3d dt = refined.cam2_from_cam1.translation - truth.translation;
  return dt.dot(refined.covariance.covariance.bottomRightCorner<3, 3>().ldlt().solve(dt));
}

// Regression (issue 5): among the 120 true inliers of this nearly central camera, RANSAC keeps one mismatch
// (row 126) that fits the pose within 0.01 deg because it triangulates at 1.2 m (the scene is at 4-9 m), where
// it carries ~90% of the information on the scale of t. Refined with it, t was 0.164 off in x with a reported
// sigma of 0.022 (7 sigma); the covariance itself was right for the data given (and it matches the spread on
// clean data). The deletion test sets the mismatch aside.
TEST(RefineRelativePoseDeletionTest, SetsAsideTheMismatchThatFixesTheScale) {
  const SyntheticWorld world = SphericalMirrorSeed7();
  constexpr int kMismatch = 126;
  ASSERT_TRUE(world.is_outlier[kMismatch]);
  std::vector<Ray> rays1, rays2;
  int mismatch_index = -1;
  for (size_t i = 0; i < world.rays1.size(); ++i) {
    if (world.is_outlier[i] && static_cast<int>(i) != kMismatch) continue;
    if (static_cast<int>(i) == kMismatch) mismatch_index = static_cast<int>(rays1.size());
    rays1.push_back(world.rays1[i]);
    rays2.push_back(world.rays2[i]);
  }
  RefineOptions without_test;
  without_test.deletion_test_alpha = 0.0;
  RefineResult trusting;
  ASSERT_TRUE(RefineRelativePose(without_test, rays1, rays2, world.camera_class.value(), world.cam2_from_cam1, &trusting).ok());
  ASSERT_TRUE(trusting.has_covariance);
  EXPECT_TRUE(trusting.rejected.empty());
  EXPECT_GT(TranslationChi2(trusting, world.cam2_from_cam1), 4.0 * kChi2Dof3Q999);
  // It fits: well inside the inlier threshold (0.25 deg), so no residual test sees it.
  EXPECT_LT(trusting.angular_errors_rad[mismatch_index], 0.1 * M_PI / 180.0);

  RefineResult tested;
  ASSERT_TRUE(
      RefineRelativePose(RefineOptions(), rays1, rays2, world.camera_class.value(), world.cam2_from_cam1, &tested).ok());
  ASSERT_TRUE(tested.has_covariance);
  EXPECT_EQ(tested.rejected, std::vector<int>{mismatch_index});
  EXPECT_LT(TranslationChi2(tested, world.cam2_from_cam1), kChi2Dof3Q999);
  // Under the pose of the others (at the midpoint of its rays) it is not even an inlier.
  EXPECT_GT(tested.angular_errors_rad[mismatch_index], 0.25 * M_PI / 180.0);
  std::printf("[ deletion ] mismatch error %.4f deg fitted, %.4f deg set aside\n",
              trusting.angular_errors_rad[mismatch_index] * 180.0 / M_PI,
              tested.angular_errors_rad[mismatch_index] * 180.0 / M_PI);
  // The weak scale is reported as such: sigma(|t|) is several % of |t|.
  const Eigen::Vector3d t_hat = world.cam2_from_cam1.translation.normalized();
  const double scale_sigma = std::sqrt(t_hat.dot(tested.covariance.covariance.bottomRightCorner<3, 3>() * t_hat));
  EXPECT_GT(scale_sigma, 0.03 * world.cam2_from_cam1.translation.norm());
}

// The whole pipeline on the same data: the pose is within 3 sigma of its covariance, the mismatch is out.
TEST(EstimateRelativePoseRefined, SphericalMirrorSeed7IsConsistentWithItsCovariance) {
  const SyntheticWorld world = SphericalMirrorSeed7();
  RefinedRelativePoseReport report;
  ASSERT_TRUE(EstimateRelativePoseRefined(RefinedRelativePoseOptions(), world.rays1, world.rays2, &report).ok());
  const InlierRefinementReport& r = report.refinement;
  ASSERT_TRUE(r.refined) << r.refine_status.message();
  // RANSAC over the linear 16-point samples kept the mismatch; whatever RANSAC keeps, the final inliers do not
  // (the deletion test itself is checked above).
  EXPECT_FALSE(r.inlier_mask[126]);
  EXPECT_LT(RotationAngleBetween(r.cam2_from_cam1.rotation, world.cam2_from_cam1.rotation), 0.1 * M_PI / 180.0);
  EXPECT_LT(TranslationChi2(r.refinement, world.cam2_from_cam1), kChi2Dof3Q999);
  int false_inliers = 0, recalled = 0;
  for (size_t i = 0; i < world.is_outlier.size(); ++i) {
    false_inliers += world.is_outlier[i] && r.inlier_mask[i];
    recalled += !world.is_outlier[i] && r.inlier_mask[i];
  }
  EXPECT_EQ(false_inliers, 0);
  EXPECT_GE(recalled, 0.95 * world.InlierIndices().size());
}

// A robust estimate whose scale is off misses inliers that the refined pose recovers: the inlier rounds bring
// them back (spherical mirror, seed 61: RANSAC's pose misses some of the 120 inliers, and one refinement on the
// rest leaves |t| outside 3 sigma).
TEST(EstimateRelativePoseRefined, InlierRoundsRecoverWhatTheLinearScaleMissed) {
  WorldOptions options;
  options.family = "spherical_mirror";
  options.num_correspondences = 150;
  options.noise_rad = kOnePixelRad;
  options.outlier_ratio = 0.2;
  options.random_local_frames = true;
  options.seed = 61;
  SyntheticWorld world;
  ASSERT_TRUE(GenerateWorld(options, &world).ok());
  RefinedRelativePoseOptions one_round, rounds;
  one_round.max_refinement_rounds = 1;
  RefinedRelativePoseReport single, repeated;
  ASSERT_TRUE(EstimateRelativePoseRefined(one_round, world.rays1, world.rays2, &single).ok());
  ASSERT_TRUE(EstimateRelativePoseRefined(rounds, world.rays1, world.rays2, &repeated).ok());
  ASSERT_TRUE(single.refinement.refined && repeated.refinement.refined);
  auto recalled_in = [&world](const std::vector<char>& mask) {
    int n = 0;
    for (size_t i = 0; i < mask.size(); ++i) n += mask[i] && !world.is_outlier[i];
    return n;
  };
  EXPECT_LT(recalled_in(single.robust.inlier_mask), static_cast<int>(world.InlierIndices().size()));
  EXPECT_GT(repeated.refinement.num_refinement_rounds, 1);
  EXPECT_EQ(recalled_in(repeated.refinement.inlier_mask), static_cast<int>(world.InlierIndices().size()));
  EXPECT_GT(TranslationChi2(single.refinement.refinement, world.cam2_from_cam1), kChi2Dof3Q999);
  EXPECT_LT(TranslationChi2(repeated.refinement.refinement, world.cam2_from_cam1), kChi2Dof3Q999);
}

// A plane seen by a 2-camera rig at 50% outliers (robust matrix, planar_stereo N = 100, trial 151): the first
// RANSAC run settles on a neighbouring consensus with two outliers in it, and its refinement stays there
// (rotation 1.27 deg off, MSAC score 1.041e-3); the second run finds the truth's consensus (0.14 deg, 0.980e-3).
// (Trial 28 was this case until RANSAC's local optimisation of near-best challengers, ransac.h, found the
// truth's consensus in the first run.) Without the planar step (RefinedRelativePoseOptions::planar_scene),
// which also takes the first run to the truth.
TEST(EstimateRelativePoseRefined, SecondRansacRunEscapesAWrongConsensus) {
  uint64_t seed = 0;
  const RobustCase c = MatrixTrial(RobustFamily::kPlanarStereo, 100, 0.5, 151, &seed);
  ASSERT_FALSE(c.rays1.empty());
  RefinedRelativePoseOptions one, two;
  one.planar_scene = two.planar_scene = PlanarSceneMode::kOff;
  two.num_ransac_runs = 2;
  one.robust.ransac.random_seed = two.robust.ransac.random_seed = seed;
  RefinedRelativePoseReport first, best;
  ASSERT_TRUE(EstimateRelativePoseRefined(one, c.rays1, c.rays2, &first).ok());
  ASSERT_TRUE(EstimateRelativePoseRefined(two, c.rays1, c.rays2, &best).ok());
  EXPECT_EQ(first.ransac_run, 0);
  EXPECT_GT(RotationErrorDeg(first, c), 1.0);
  EXPECT_GE(FalseInliers(first, c), 2);
  EXPECT_EQ(best.ransac_run, 1);
  EXPECT_LT(best.msac_score, first.msac_score);
  EXPECT_LT(RotationErrorDeg(best, c), 0.5);
  EXPECT_LE(FalseInliers(best, c), 1);
}

// The same family, trial 28: with local optimisation of new bests only, RANSAC settles on a neighbouring
// consensus (rotation 1.2 deg off) and the truth's basin, whose fresh hypotheses score worse than that polished
// model, is never optimised; with the default margin (RansacOptions::local_optimization_margin) those
// challengers are, and the first run finds the truth. Without the planar step, which also finds it.
TEST(EstimateRelativePoseRefined, LocalOptimisationOfChallengersFindsTheTruthsConsensus) {
  uint64_t seed = 0;
  const RobustCase c = MatrixTrial(RobustFamily::kPlanarStereo, 100, 0.5, 28, &seed);
  ASSERT_FALSE(c.rays1.empty());
  RefinedRelativePoseOptions with, without;
  with.planar_scene = without.planar_scene = PlanarSceneMode::kOff;
  with.robust.ransac.random_seed = without.robust.ransac.random_seed = seed;
  without.robust.ransac.local_optimization_margin = 0.0;
  ASSERT_GT(with.robust.ransac.local_optimization_margin, 0.0);
  RefinedRelativePoseReport a, b;
  ASSERT_TRUE(EstimateRelativePoseRefined(with, c.rays1, c.rays2, &a).ok());
  ASSERT_TRUE(EstimateRelativePoseRefined(without, c.rays1, c.rays2, &b).ok());
  EXPECT_GT(RotationErrorDeg(b, c), 1.0);
  EXPECT_LT(RotationErrorDeg(a, c), 0.5);
  EXPECT_LT(a.msac_score, b.msac_score);
}

// Robust matrix, pushbroom N = 100, 30% outliers, trial 39: the gold-standard cost has no minimum near the truth
// (the truth is 0.5-1.4 deg from coincident direction planes, and with |t| free the cost falls towards the valley
// R n1 = n2, |t| -> inf: robust_matrix_test.cc). Refinement from the robust estimate (0.12 deg, |t| 1% off) ended
// there with |t| 131 times the truth; the pipeline now keeps the robust estimate and says why.
TEST(EstimateRelativePoseRefined, PushbroomRefinementIntoTheCoincidentPlanesValleyKeepsTheRobustEstimate) {
  uint64_t seed = 0;
  const RobustCase c = MatrixTrial(RobustFamily::kPushbroom, 100, 0.3, 39, &seed);
  ASSERT_FALSE(c.rays1.empty());
  RefinedRelativePoseReport report;
  ASSERT_TRUE(RefineMatrixTrial(c, seed, &report));
  EXPECT_EQ(report.robust.two_view.camera_class, CameraClass::kXSlitFiniteInfinite);
  EXPECT_FALSE(report.refinement.refined);
  EXPECT_EQ(report.refinement.refine_status.code(), StatusCode::kDegenerate);
  EXPECT_NE(report.refinement.refine_status.message().find("coincident-planes valley"), std::string::npos)
      << report.refinement.refine_status.message();
  const Rigid3d& pose = report.refinement.cam2_from_cam1;
  EXPECT_EQ(pose.rotation, report.robust.two_view.best()->cam2_from_cam1.rotation);
  EXPECT_LT(RotationAngleBetween(pose.rotation, c.cam2_from_cam1.rotation), 0.5 * M_PI / 180.0);
  EXPECT_NEAR(pose.translation.norm(), c.cam2_from_cam1.translation.norm(), 0.1 * c.cam2_from_cam1.translation.norm());
  EXPECT_EQ(report.refinement.num_inliers, report.robust.num_inliers);
  EXPECT_TRUE(RunRobustTrial(c, RefinedRelativePoseOptions(), seed).success);
}

// The same trial, refined directly (RefineRelativePoseOnInliers): the solver stops once the planes of the two
// views' ray directions coincide (refine_relative_pose.cc, CoincidentPlanesStop) instead of iterating on along the
// valley, and says so; the pose is reported with the rotation about n2 and the translation across it undetermined.
TEST(EstimateRelativePoseRefined, PushbroomRefinementStopsAtCoincidentPlanes) {
  uint64_t seed = 0;
  const RobustCase c = MatrixTrial(RobustFamily::kPushbroom, 100, 0.3, 39, &seed);
  ASSERT_FALSE(c.rays1.empty());
  RobustRelativePoseOptions robust_options;
  robust_options.ransac.random_seed = seed;
  RobustRelativePoseReport robust;
  ASSERT_TRUE(EstimateRelativePoseRobust(robust_options, c.rays1, c.rays2, &robust).ok());
  InlierRefinementOptions options;
  options.max_error = robust_options.ransac.max_error;
  InlierRefinementReport report;
  ASSERT_TRUE(RefineRelativePoseOnInliers(options, c.rays1, c.rays2, robust.two_view.camera_class,
                                          robust.two_view.best()->cam2_from_cam1, robust.inlier_mask, &report)
                  .ok());
  ASSERT_TRUE(report.refined) << report.refine_status.message();
  EXPECT_NE(report.refinement.message.find("stopped at R n1 = +-n2"), std::string::npos) << report.refinement.message;
  EXPECT_NE(report.refinement.unobservable & kRotationAboutInfiniteAxis, 0u);
  EXPECT_NE(report.refinement.unobservable & kTranslationTransverse, 0u);
  std::printf("[ refined  ] stopped at coincidence after %d iterations, |t| %.3g (truth %.3g)\n",
              report.refinement.num_iterations, report.cam2_from_cam1.translation.norm(),
              c.cam2_from_cam1.translation.norm());
}

// Robust matrix, pushbroom N = 100, 50% outliers, trial 68: refinement from the robust estimate (0.37 deg from
// coincident planes, |t| 22% long) went along the valley (0.017 deg, |t| 18x the truth, direction 83 deg off)
// without reaching the 1e-4 rad of coincidence; the slide itself (planes 21x closer, |t| 15x longer) keeps the
// robust estimate. The trial still fails (direction 28 deg off): the truth's neighbourhood has no minimum.
TEST(EstimateRelativePoseRefined, PushbroomSlideAlongTheValleyKeepsTheRobustEstimate) {
  uint64_t seed = 0;
  const RobustCase c = MatrixTrial(RobustFamily::kPushbroom, 100, 0.5, 68, &seed);
  ASSERT_FALSE(c.rays1.empty());
  RefinedRelativePoseReport report;
  ASSERT_TRUE(RefineMatrixTrial(c, seed, &report));
  EXPECT_FALSE(report.refinement.refined);
  EXPECT_EQ(report.refinement.refine_status.code(), StatusCode::kDegenerate);
  EXPECT_EQ(report.refinement.cam2_from_cam1.translation, report.robust.two_view.best()->cam2_from_cam1.translation);
  EXPECT_LT(report.refinement.cam2_from_cam1.translation.norm(), 2.0 * c.cam2_from_cam1.translation.norm());
}

// Robust matrix, pushbroom N = 100, 50% outliers, trial 116 (truth 1.3 deg from coincident direction planes):
// the robust pipeline's final linear fit on RANSAC's inliers lay in the coincident-planes valley (R n1 = n2 to
// round-off, |t| 1e8 times the truth, explaining 22% of shuffled pairs) and explained more correspondences than
// RANSAC's model, so it was kept. Now RANSAC's model is (not in the valley, |t| within 2x of the truth).
TEST(EstimateRelativePoseRobust, PushbroomInlierFitInTheCoincidentPlanesValleyIsNotKept) {
  uint64_t seed = 0;
  const RobustCase c = MatrixTrial(RobustFamily::kPushbroom, 100, 0.5, 116, &seed);
  ASSERT_FALSE(c.rays1.empty());
  RobustRelativePoseOptions options;
  options.ransac.max_iterations = 100000;
  options.ransac.random_seed = seed;
  RobustRelativePoseReport report;
  ASSERT_TRUE(EstimateRelativePoseRobust(options, c.rays1, c.rays2, &report).ok());
  const Rigid3d& pose = report.two_view.best()->cam2_from_cam1;
  EXPECT_LT(pose.translation.norm(), 2.0 * c.cam2_from_cam1.translation.norm());
  EXPECT_GT(pose.translation.norm(), 0.5 * c.cam2_from_cam1.translation.norm());
  EXPECT_LT(RotationAngleBetween(pose.rotation, c.cam2_from_cam1.rotation) * 180.0 / M_PI, 2.0);
}

// Robust matrix, planar_stereo N = 100, 50% outliers, trial 48: without the planar step the refined pose is a
// neighbouring one (0.9 deg, direction 7 deg off) whose rays meet off the plane and that took up 3 outliers; the
// plane through its triangulated inliers explains all but 3 of them, and the refinement with the points confined
// to that plane goes to the truth and drops the outliers.
TEST(EstimateRelativePoseRefined, PlanarSceneRefinementLeavesAPoseWhoseRaysMeetOffThePlane) {
  uint64_t seed = 0;
  const RobustCase c = MatrixTrial(RobustFamily::kPlanarStereo, 100, 0.5, 48, &seed);
  ASSERT_FALSE(c.rays1.empty());
  RefinedRelativePoseReport unconstrained, planar;
  ASSERT_TRUE(RefineMatrixTrial(c, seed, &unconstrained, PlanarSceneMode::kOff));
  ASSERT_TRUE(RefineMatrixTrial(c, seed, &planar));
  EXPECT_FALSE(unconstrained.planar);
  EXPECT_GT(RotationErrorDeg(unconstrained, c), 0.7);
  EXPECT_GE(FalseInliers(unconstrained, c), 2);
  ASSERT_TRUE(planar.planar);
  EXPECT_LT(RotationErrorDeg(planar, c), 0.3);
  EXPECT_EQ(FalseInliers(planar, c), 0);
  EXPECT_TRUE(planar.refinement.refined);
  EXPECT_TRUE(planar.refinement.refine_status.ok());
  // The plane is the scene's: the true points in view 1's frame lie on it within 1% of its distance (7.5 m; the
  // estimated scale |t| is 0.7% off, and the plane's distance scales with it).
  for (size_t i = 0; i < c.points1.size(); ++i) {
    EXPECT_NEAR(planar.scene_plane.normal.dot(c.points1[i]), planar.scene_plane.distance,
                1e-2 * std::abs(planar.scene_plane.distance))
        << i;
  }
  // The report is the planar model's: residuals, inliers and the covariance of the planar refinement.
  int inliers = 0;
  for (size_t i = 0; i < c.rays1.size(); ++i) {
    const double e = PlanarAngularError(planar.refinement.cam2_from_cam1, planar.scene_plane, c.rays1[i], c.rays2[i]);
    EXPECT_DOUBLE_EQ(planar.refinement.angular_errors_rad[i], e);
    EXPECT_EQ(planar.refinement.inlier_mask[i], e < RobustRelativePoseOptions::kDefaultMaxAngularErrorRad) << i;
    inliers += planar.refinement.inlier_mask[i];
  }
  EXPECT_EQ(planar.refinement.num_inliers, inliers);
  EXPECT_EQ(static_cast<int>(planar.refinement.refinement.points1.size()), inliers);
  ASSERT_TRUE(planar.refinement.refinement.has_covariance);
  EXPECT_EQ(planar.refinement.refinement.covariance.num_observable, 6);
  // A planar trial the unconstrained pipeline gets right stays right.
  const RobustCase ok = MatrixTrial(RobustFamily::kPlanarStereo, 100, 0.5, 0, &seed);
  ASSERT_TRUE(RefineMatrixTrial(ok, seed, &planar));
  EXPECT_TRUE(planar.planar);
  EXPECT_LT(RotationErrorDeg(planar, ok), 0.3);
}

// A scene in depth (rig, robust matrix trial 0): no plane explains half the inliers, the planar step does not
// apply, and the result is the one without it.
TEST(EstimateRelativePoseRefined, NonPlanarSceneSkipsThePlanarStep) {
  uint64_t seed = 0;
  const RobustCase c = MatrixTrial(RobustFamily::kRig, 100, 0.5, 0, &seed);
  ASSERT_FALSE(c.rays1.empty());
  RefinedRelativePoseReport with, without;
  ASSERT_TRUE(RefineMatrixTrial(c, seed, &with));
  ASSERT_TRUE(RefineMatrixTrial(c, seed, &without, PlanarSceneMode::kOff));
  EXPECT_FALSE(with.planar);
  EXPECT_TRUE(with.refinement.cam2_from_cam1.rotation.isApprox(without.refinement.cam2_from_cam1.rotation, 0.0));
  EXPECT_EQ(with.refinement.inlier_mask, without.refinement.inlier_mask);
  ScenePlaneFit fit;
  ASSERT_TRUE(FitScenePlane(with.refinement.cam2_from_cam1, c.rays1, c.rays2, with.refinement.inlier_mask,
                            RobustRelativePoseOptions::kDefaultMaxAngularErrorRad, seed, &fit));
  EXPECT_LT(fit.num_supporting, 0.5 * with.refinement.num_inliers);
}

// RefineRelativePoseOnInliers with default options from the truth, every correspondence an initial inlier.
bool RefineFromTruth(const std::vector<Ray>& rays1, const std::vector<Ray>& rays2, CameraClass c,
                     const Rigid3d& truth, InlierRefinementReport* report) {
  return RefineRelativePoseOnInliers(InlierRefinementOptions(), rays1, rays2, c, truth,
                                     std::vector<char>(rays1.size(), 1), report)
      .ok();
}

// A non-central scene with num_planar correspondences on a plane and num_depth in depth, 1 px (one camera and
// pose: two scenes of the same seed, which draw the pose before the points); the planar ones first.
struct PlaneAndDepth {
  SyntheticScene planar;
  std::vector<Ray> rays1, rays2;
};
PlaneAndDepth PlaneAndDepthScene(int num_planar, int num_depth, uint64_t seed) {
  SyntheticSceneOptions o;
  o.camera_class = CameraClass::kNonCentral;
  o.noise_rad = 1.0 / 800.0;
  o.random_local_frames = true;
  o.seed = seed;
  o.num_correspondences = num_planar;
  o.planar_scene = true;
  PlaneAndDepth out;
  out.planar = MakeSyntheticScene(o);
  o.num_correspondences = num_depth;
  o.planar_scene = false;
  const SyntheticScene depth = MakeSyntheticScene(o);
  EXPECT_TRUE(out.planar.cam2_from_cam1.rotation.isApprox(depth.cam2_from_cam1.rotation, 0.0));
  out.rays1 = out.planar.rays1;
  out.rays2 = out.planar.rays2;
  out.rays1.insert(out.rays1.end(), depth.rays1.begin(), depth.rays1.end());
  out.rays2.insert(out.rays2.end(), depth.rays2.begin(), depth.rays2.end());
  return out;
}

// RefineOnScenePlane on its own: a scene 70% on a plane and 30% in depth (one camera and pose: two scenes of the
// same seed, which draw the pose before the points) has a plane that explains most inliers, but the planar model
// would lose the points in depth: the report is left as it is. On the planar part alone it is replaced.
TEST(RefineOnScenePlane, KeepsTheUnconstrainedModelOfAScenePartlyOnThePlane) {
  const PlaneAndDepth scene = PlaneAndDepthScene(35, 15, 21);
  const SyntheticScene& planar = scene.planar;
  const std::vector<Ray>& rays1 = scene.rays1;
  const std::vector<Ray>& rays2 = scene.rays2;
  const CameraClass c = CameraClass::kNonCentral;
  InlierRefinementReport report;
  ASSERT_TRUE(RefineFromTruth(rays1, rays2, c, planar.cam2_from_cam1, &report));
  ASSERT_GE(report.num_inliers, 48);
  const ScenePlaneRefinementOptions options;
  ScenePlaneFit fit;
  ASSERT_TRUE(FitScenePlane(report.cam2_from_cam1, rays1, rays2, report.inlier_mask, options.max_error, 0, &fit));
  EXPECT_GE(fit.num_supporting, options.min_plane_support * report.num_inliers);
  EXPECT_LT(fit.num_supporting, options.min_planar_support * report.num_inliers);
  const InlierRefinementReport before = report;
  ScenePlane plane;
  plane.distance = -1.0;
  EXPECT_FALSE(RefineOnScenePlane(options, rays1, rays2, c, &report, &plane));
  EXPECT_EQ(report.inlier_mask, before.inlier_mask);
  EXPECT_TRUE(report.cam2_from_cam1.rotation.isApprox(before.cam2_from_cam1.rotation, 0.0));
  EXPECT_EQ(plane.distance, -1.0);

  // The planar part alone: replaced, every correspondence a planar inlier.
  InlierRefinementReport on_plane;
  ASSERT_TRUE(RefineFromTruth(planar.rays1, planar.rays2, c, planar.cam2_from_cam1, &on_plane));
  InlierRefinementReport unchanged = on_plane;
  EXPECT_TRUE(RefineOnScenePlane(options, planar.rays1, planar.rays2, c, &on_plane, &plane));
  EXPECT_EQ(on_plane.num_inliers, 35);
  EXPECT_TRUE(on_plane.refinement.has_covariance);
  for (const Eigen::Vector3d& x : planar.points1) EXPECT_NEAR(plane.normal.dot(x), plane.distance, 0.05);
  // Central classes, invalid options and sizes: false, nothing changed.
  EXPECT_FALSE(RefineOnScenePlane(options, planar.rays1, planar.rays2, CameraClass::kCentralFinite, &unchanged,
                                  &plane));
  ScenePlaneRefinementOptions bad = options;
  bad.min_plane_support = 0.0;
  EXPECT_FALSE(bad.IsValid(nullptr));
  EXPECT_FALSE(RefineOnScenePlane(bad, planar.rays1, planar.rays2, c, &unchanged, nullptr));
  const std::vector<Ray> shorter(planar.rays2.begin(), planar.rays2.end() - 1);
  EXPECT_FALSE(RefineOnScenePlane(options, planar.rays1, shorter, c, &unchanged, nullptr));
  EXPECT_FALSE(unchanged.refinement.points1.empty());
  EXPECT_EQ(unchanged.inlier_mask, std::vector<char>(35, 1));
}

// A plane and a few points in depth: 47 correspondences on the plane and 3 in depth (6%). The plane explains 94%
// of the inliers and fits them, but the planar pose also explains the 3 points off the plane, which the planar
// model would drop: the off-plane test keeps the unconstrained model. Allowing more off-plane inliers, the planar
// model replaces it and the 3 are outliers.
TEST(RefineOnScenePlane, KeepsTheUnconstrainedModelWhenPointsInDepthFitThePlanarPose) {
  const PlaneAndDepth scene = PlaneAndDepthScene(47, 3, 23);
  const SyntheticScene& planar = scene.planar;
  const std::vector<Ray>& rays1 = scene.rays1;
  const std::vector<Ray>& rays2 = scene.rays2;
  const CameraClass c = CameraClass::kNonCentral;
  InlierRefinementReport report;
  ASSERT_TRUE(RefineFromTruth(rays1, rays2, c, planar.cam2_from_cam1, &report));
  ASSERT_EQ(report.num_inliers, 50);
  ScenePlaneRefinementOptions options;
  InlierRefinementReport kept = report;
  EXPECT_FALSE(RefineOnScenePlane(options, rays1, rays2, c, &kept, nullptr));
  EXPECT_EQ(kept.num_inliers, 50);
  options.max_off_plane_inliers = 3;
  EXPECT_TRUE(RefineOnScenePlane(options, rays1, rays2, c, &kept, nullptr));
  EXPECT_EQ(kept.num_inliers, 47);
  for (int i = 47; i < 50; ++i) EXPECT_FALSE(kept.inlier_mask[i]) << i;
  options.max_off_plane_inliers = -1;
  EXPECT_FALSE(options.IsValid(nullptr));
  options = ScenePlaneRefinementOptions();
  options.max_off_plane_inlier_fraction = 1.5;
  EXPECT_FALSE(options.IsValid(nullptr));
}

// A scene near a plane: a 2-camera rig, 100 points off the plane by uniform(-0.25, 0.25) m at 4-9 m, 1 px. Most pass
// as plane inliers (the offset is seen under a small parallax), so the plane is found and keeps the inliers, but
// confining the points to it misfits them: the misfit test (ScenePlaneRefinementOptions::min_fit_p_value) keeps
// the unconstrained model (as does the off-plane test: the points in depth beyond the threshold fit the planar
// pose); without the two the planar model replaces it, less accurately. (So on seeds 1-6 but
// 4, where the rotation without the test happens to come out closer.)
TEST(RefineOnScenePlane, MisfitTestKeepsTheUnconstrainedModelOfAReliefScene) {
  SyntheticSceneOptions o;
  o.camera_class = CameraClass::kAxialFinite;
  o.num_correspondences = 100;
  o.planar_scene = true;
  o.random_local_frames = true;
  o.seed = kReliefSceneSeed;
  SyntheticCamera camera;
  {
    Random r(kReliefSceneSeed);
    camera = SyntheticCamera::Random(CameraClass::kAxialFinite, &r);
  }
  const double h = camera.axis_half_length;
  camera.camera_class = CameraClass::kNonCentral;  // two central cameras
  camera.rig_centres = {Eigen::Vector3d(0, 0, -h), Eigen::Vector3d(0, 0, h)};
  const SyntheticScene scene = MakeSyntheticScene(o, camera);
  const Eigen::Vector3d normal =
      (scene.points1[1] - scene.points1[0]).cross(scene.points1[2] - scene.points1[0]).normalized();
  Random rng(kReliefSceneSeed + 1);
  std::vector<Ray> rays1, rays2;
  auto noisy = [&rng](const Eigen::Vector3d& origin, const Eigen::Vector3d& x) {
    const Eigen::Vector3d d = (x - origin).normalized();
    const Eigen::Vector3d u = d.unitOrthogonal(), v = d.cross(u);
    const double g1 = rng.Normal();
    const double g2 = rng.Normal();
    return Ray(origin, (d + (g1 * u + g2 * v) / 800.0).normalized());
  };
  for (size_t i = 0; i < scene.points1.size(); ++i) {
    const Eigen::Vector3d x = scene.points1[i] + rng.Uniform(-0.25, 0.25) * normal;
    rays1.push_back(noisy(scene.rays1[i].origin, x));
    rays2.push_back(noisy(scene.rays2[i].origin, scene.cam2_from_cam1 * x));
  }
  InlierRefinementReport report;
  ASSERT_TRUE(RefineFromTruth(rays1, rays2, CameraClass::kAxialFinite, scene.cam2_from_cam1, &report));
  InlierRefinementReport with_test = report, without_test = report;
  ScenePlaneRefinementOptions options;
  EXPECT_FALSE(RefineOnScenePlane(options, rays1, rays2, CameraClass::kAxialFinite, &with_test, nullptr));
  EXPECT_EQ(with_test.inlier_mask, report.inlier_mask);
  options.min_fit_p_value = 0.0;
  options.max_off_plane_inliers = 1000;  // the points in depth fit the planar pose too: the off-plane test rejects
  EXPECT_FALSE(RefineOnScenePlane(ScenePlaneRefinementOptions(), rays1, rays2, CameraClass::kAxialFinite,
                                  &without_test, nullptr));
  EXPECT_TRUE(RefineOnScenePlane(options, rays1, rays2, CameraClass::kAxialFinite, &without_test, nullptr));
  EXPECT_GT(RotationAngleBetween(without_test.cam2_from_cam1.rotation, scene.cam2_from_cam1.rotation),
            RotationAngleBetween(report.cam2_from_cam1.rotation, scene.cam2_from_cam1.rotation));
  options.min_fit_p_value = 1.0;
  EXPECT_FALSE(options.IsValid(nullptr));
}

TEST(EstimateRelativePoseRefined, InvalidInputReturnsAStatus) {
  SyntheticSceneOptions scene_options;
  scene_options.num_correspondences = 40;
  const SyntheticScene scene = MakeSyntheticScene(scene_options);
  RefinedRelativePoseOptions bad;
  bad.max_refinement_rounds = 0;
  RefinedRelativePoseReport report;
  EXPECT_EQ(EstimateRelativePoseRefined(bad, scene.rays1, scene.rays2, &report).code(), StatusCode::kInvalidArgument);
  RefinedRelativePoseOptions no_run;
  no_run.num_ransac_runs = 0;
  EXPECT_EQ(EstimateRelativePoseRefined(no_run, scene.rays1, scene.rays2, &report).code(),
            StatusCode::kInvalidArgument);
  for (double support : {0.0, -0.5, 1.5, std::nan("")}) {
    RefinedRelativePoseOptions bad_support;
    bad_support.min_plane_support = support;
    EXPECT_EQ(EstimateRelativePoseRefined(bad_support, scene.rays1, scene.rays2, &report).code(),
              StatusCode::kInvalidArgument);
    bad_support = RefinedRelativePoseOptions();
    bad_support.min_planar_support = support;
    EXPECT_EQ(EstimateRelativePoseRefined(bad_support, scene.rays1, scene.rays2, &report).code(),
              StatusCode::kInvalidArgument);
  }
  RefinedRelativePoseOptions bad_mode;
  bad_mode.planar_scene = static_cast<PlanarSceneMode>(7);
  EXPECT_EQ(EstimateRelativePoseRefined(bad_mode, scene.rays1, scene.rays2, &report).code(),
            StatusCode::kInvalidArgument);
  InlierRefinementReport refined;
  EXPECT_EQ(RefineRelativePoseOnInliers(InlierRefinementOptions(), scene.rays1, scene.rays2, CameraClass::kNonCentral,
                                        scene.cam2_from_cam1, std::vector<char>(3, 1), &refined)
                .code(),
            StatusCode::kInvalidArgument);
  // Too few inliers to refine: OK, the initial pose is kept and refine_status says why.
  std::vector<char> mask(scene.rays1.size(), 0);
  mask[0] = mask[1] = 1;
  ASSERT_TRUE(RefineRelativePoseOnInliers(InlierRefinementOptions(), scene.rays1, scene.rays2, CameraClass::kNonCentral,
                                          scene.cam2_from_cam1, mask, &refined)
                  .ok());
  EXPECT_FALSE(refined.refined);
  EXPECT_EQ(refined.refine_status.code(), StatusCode::kUnderdetermined);
  EXPECT_EQ(refined.num_inliers, 2);
}

}  // namespace
}  // namespace ncsfm
