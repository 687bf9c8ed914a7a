#include "ncsfm/pose/pose_from_axial_essential.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "../solvers/essential_noncentral_17pt_test_util.h"
#include "ncsfm/solvers/essential_axial_16pt.h"
#include "ncsfm/solvers/essential_axial_infinite_11pt.h"

namespace ncsfm {
namespace {

constexpr double kExact = 1e-10;

Eigen::Matrix3d Axis(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

ReducedEssential AxialFromPose(const Rigid3d& pose, double lambda, double next_singular_value = 0.1) {
  ReducedEssential e;
  e.camera_class = CameraClass::kAxialFinite;
  e.unknowns = lambda * EssentialAxialUnknowns(pose);
  e.matrix = EssentialAxialMatrixFromUnknowns(e.unknowns);
  e.next_singular_value = next_singular_value;
  return e;
}

ReducedEssential AxialInfiniteFromPose(const Rigid3d& pose, double lambda, double next_singular_value = 0.1) {
  ReducedEssential e;
  e.camera_class = CameraClass::kAxialInfinite;
  e.unknowns = lambda * EssentialAxialInfiniteUnknowns(pose);
  e.matrix = EssentialAxialInfiniteMatrixFromUnknowns(e.unknowns);
  e.next_singular_value = next_singular_value;
  return e;
}

// Index of the candidate closest to the pose, or -1.
int Find(const std::vector<RelativePoseCandidate>& c, const Rigid3d& pose, double tol) {
  for (size_t i = 0; i < c.size(); ++i) {
    if (RotationAngleBetween(c[i].cam2_from_cam1.rotation, pose.rotation) < tol &&
        (c[i].cam2_from_cam1.translation - pose.translation).norm() < tol) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

TEST(PoseFromAxialEssential, ExactMatrixBothSignsRecoverThePose) {
  Random rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    // One draw per statement (the order inside one expression is unspecified: GCC and clang differ).
    const double baseline = rng.Uniform(0.1, 2.0);
    const Eigen::Vector3d translation = rng.UnitVector3() * baseline;
    const Rigid3d pose(rng.RotationWithAngle(rng.Uniform(0.0, M_PI)), translation);
    const double lambda = (trial % 2 == 0 ? 1.0 : -1.0) * rng.Uniform(1e-2, 1e2);
    std::vector<RelativePoseCandidate> c;
    ASSERT_EQ(PoseFromAxialEssential(AxialFromPose(pose, lambda), &c), 2);
    EXPECT_LE(c[0].algebraic_residual, c[1].algebraic_residual);
    const int i = Find(c, pose, kExact);
    ASSERT_GE(i, 0) << "trial " << trial;
    EXPECT_LT(c[i].algebraic_residual, kExact);
    EXPECT_EQ(c[i].unobservable, kObservableAll);
    // Away from R e3 = ±e3 the wrong sign does not fit: the true pose comes first.
    const double tilt = std::hypot(pose.rotation(0, 2), pose.rotation(1, 2));
    if (tilt > 0.1) {
      EXPECT_EQ(i, 0);
      EXPECT_GT(c[1].algebraic_residual, 1e-3);
    }
  }
}

TEST(PoseFromAxialEssential, RotationAboutTheAxisLeavesTheSignToTheEBlock) {
  // R e3 = e3: the sign-flipped R entries are those of Rz(pi) R, also a rotation. With t != 0 the E block
  // tells the signs apart; with t = 0 both candidates are exact (cheirality must choose).
  const Eigen::Matrix3d r = Axis(0.8, Eigen::Vector3d::UnitZ());
  std::vector<RelativePoseCandidate> c;
  const Rigid3d moving(r, Eigen::Vector3d(0.5, -0.2, 0.3));
  ASSERT_EQ(PoseFromAxialEssential(AxialFromPose(moving, 2.0), &c), 2);
  EXPECT_EQ(Find(c, moving, kExact), 0);
  EXPECT_GT(c[1].algebraic_residual, 1e-3);
  const Rigid3d rotating(r, Eigen::Vector3d::Zero());
  ASSERT_EQ(PoseFromAxialEssential(AxialFromPose(rotating, 2.0), &c), 2);
  EXPECT_LT(c[0].algebraic_residual, kExact);
  EXPECT_LT(c[1].algebraic_residual, kExact);
  EXPECT_GE(Find(c, rotating, kExact), 0);
  EXPECT_GE(Find(c, Rigid3d(Axis(M_PI, Eigen::Vector3d::UnitZ()) * r, Eigen::Vector3d::Zero()), kExact), 0);
}

TEST(PoseFromAxialEssential, CompletionConvergesOnPerturbedEntries) {
  Random rng(3);
  const Rigid3d pose(rng.RotationWithAngle(0.6), Eigen::Vector3d(0.2, 0.7, -0.4));
  ReducedEssential e = AxialFromPose(pose, 1.0);
  for (int k = 0; k < e.unknowns.size(); ++k) e.unknowns(k) += 1e-4 * rng.Normal();
  e.matrix = EssentialAxialMatrixFromUnknowns(e.unknowns);
  std::vector<RelativePoseCandidate> c;
  ASSERT_EQ(PoseFromAxialEssential(e, &c), 2);
  const Eigen::Matrix3d& r = c[0].cam2_from_cam1.rotation;
  EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
  EXPECT_LT(RotationAngleBetween(r, pose.rotation), 1e-3);
  EXPECT_LT(c[0].algebraic_residual, 1e-3);
}

TEST(PoseFromAxialEssential, CoincidentAxesAreFlaggedOnlyWithA2dNullSpace) {
  // The solver returns the member with E = 0 (t = 0) at coincident axes, with next_singular_value ~ 0.
  const Rigid3d pose(Axis(1.1, Eigen::Vector3d::UnitZ()), Eigen::Vector3d::Zero());
  std::vector<RelativePoseCandidate> c;
  ASSERT_EQ(PoseFromAxialEssential(AxialFromPose(pose, 1.0, /*next_singular_value=*/1e-15), &c), 2);
  const int i = Find(c, pose, kExact);
  ASSERT_GE(i, 0);
  EXPECT_EQ(c[i].unobservable, kTranslationAlongAxis);
  // A well-determined system at the same pose (pure rotation about the axis, measured): nothing flagged.
  ASSERT_EQ(PoseFromAxialEssential(AxialFromPose(pose, 1.0, 0.05), &c), 2);
  for (const RelativePoseCandidate& cand : c) EXPECT_EQ(cand.unobservable, kObservableAll);
  // A 2-D null space at a pose that is not special: nothing flagged either.
  const Rigid3d generic(Axis(0.4, Eigen::Vector3d(1, 2, 3).normalized()), Eigen::Vector3d(0.3, 0.1, 0.2));
  ASSERT_EQ(PoseFromAxialEssential(AxialFromPose(generic, 1.0, 1e-15), &c), 2);
  for (const RelativePoseCandidate& cand : c) EXPECT_EQ(cand.unobservable, kObservableAll);
}

TEST(PoseFromAxialEssential, RejectsInvalidInput) {
  std::vector<RelativePoseCandidate> c(2);
  ReducedEssential e = AxialFromPose(Rigid3d(), 1.0);
  e.camera_class = CameraClass::kAxialInfinite;
  EXPECT_EQ(PoseFromAxialEssential(e, &c), 0);
  EXPECT_TRUE(c.empty());
  e = AxialFromPose(Rigid3d(), 1.0);
  e.matrix(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(PoseFromAxialEssential(e, &c), 0);
  e = AxialFromPose(Rigid3d(), 1.0);
  e.matrix.setZero();
  EXPECT_EQ(PoseFromAxialEssential(e, &c), 0);
  AxialPoseOptions bad;
  bad.max_completion_iterations = 0;
  EXPECT_FALSE(bad.IsValid(nullptr));
  EXPECT_EQ(PoseFromAxialEssential(AxialFromPose(Rigid3d(), 1.0), bad, &c), 0);
}

TEST(PoseFromAxialInfiniteEssential, ExactMatrixBothSignsRecoverThePose) {
  Random rng(4);
  for (int trial = 0; trial < 200; ++trial) {
    // One draw per statement (the order inside one expression is unspecified: GCC and clang differ).
    const double baseline = rng.Uniform(0.1, 2.0);
    const Eigen::Vector3d translation = rng.UnitVector3() * baseline;
    const Rigid3d pose(rng.RotationWithAngle(rng.Uniform(0.0, M_PI)), translation);
    const double lambda = (trial % 2 == 0 ? 1.0 : -1.0) * rng.Uniform(1e-2, 1e2);
    std::vector<RelativePoseCandidate> c;
    ASSERT_EQ(PoseFromAxialInfiniteEssential(AxialInfiniteFromPose(pose, lambda), &c), 2);
    EXPECT_LE(c[0].algebraic_residual, c[1].algebraic_residual);
    // t needs R12 or R13 != 0 (MATH.md §4 ai); these random poses have them.
    const int i = Find(c, pose, 1e-8);
    ASSERT_GE(i, 0) << "trial " << trial;
    EXPECT_LT(c[i].algebraic_residual, kExact);
    const double tilt = std::hypot(pose.rotation(1, 0), pose.rotation(2, 0));
    if (tilt > 0.1) {
      EXPECT_EQ(i, 0);
    }
  }
}

TEST(PoseFromAxialInfiniteEssential, SameInfiniteAxisIsFlaggedAndZeroed) {
  const Rigid3d pose(Axis(0.0, Eigen::Vector3d::UnitX()), Eigen::Vector3d(0.7, 0.0, 0.0));
  std::vector<RelativePoseCandidate> c;
  ASSERT_EQ(PoseFromAxialInfiniteEssential(AxialInfiniteFromPose(pose, -3.0, 1e-15), &c), 2);
  ASSERT_EQ(c.size(), 2u);
  for (const RelativePoseCandidate& cand : c) {  // R = I and Rx(pi): both fit
    EXPECT_EQ(cand.unobservable, kRotationAboutInfiniteAxis | kTranslationTransverse);
    EXPECT_NEAR(cand.cam2_from_cam1.translation.x(), 0.7, kExact);
    EXPECT_EQ(cand.cam2_from_cam1.translation.y(), 0.0);
    EXPECT_EQ(cand.cam2_from_cam1.translation.z(), 0.0);
  }
  EXPECT_GE(Find(c, pose, kExact), 0);
  // Measured (not 2-D) at a generic pose: nothing flagged.
  const Rigid3d generic(Axis(0.5, Eigen::Vector3d(0, 1, 1).normalized()), Eigen::Vector3d(0.2, -0.4, 0.6));
  ASSERT_EQ(PoseFromAxialInfiniteEssential(AxialInfiniteFromPose(generic, 1.0, 1e-15), &c), 2);
  for (const RelativePoseCandidate& cand : c) EXPECT_EQ(cand.unobservable, kObservableAll);
}

TEST(RefineCandidatesOnAlgebraicError, AxialClassesBeatTheRecipeOnNoisyData) {
  for (CameraClass cls : {CameraClass::kAxialFinite, CameraClass::kAxialInfinite}) {
    std::vector<double> recipe, refined;
    for (int seed = 0; seed < 50; ++seed) {
      SyntheticSceneOptions o;
      o.camera_class = cls;
      o.num_correspondences = 100;
      o.noise_rad = 1.0 / 800.0;
      o.max_rotation_rad = 0.7;
      o.seed = 400 + seed;
      const test::Problem p = test::MakeProblem(o, true);
      recipe.push_back(test::Solve(cls, p).best.rotation_deg);
      refined.push_back(test::Solve(cls, p, LinearEssentialOptions(), /*refine=*/true).best.rotation_deg);
    }
    EXPECT_LT(test::Median(refined), test::Median(recipe)) << CameraClassName(cls);
  }
}

}  // namespace
}  // namespace ncsfm
