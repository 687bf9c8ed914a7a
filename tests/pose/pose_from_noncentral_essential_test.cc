#include "ncsfm/pose/pose_from_noncentral_essential.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "../solvers/essential_noncentral_17pt_test_util.h"
#include "ncsfm/geometry/generalized_essential.h"
#include "ncsfm/solvers/essential_noncentral_17pt.h"

namespace ncsfm {
namespace {

constexpr double kExact = 1e-12;

ReducedEssential FromPose(const Rigid3d& pose, double lambda) {
  ReducedEssential e;
  e.camera_class = CameraClass::kNonCentral;
  e.unknowns = lambda * EssentialNoncentralUnknowns(pose);
  e.matrix = EssentialNoncentralMatrixFromUnknowns(e.unknowns);
  return e;
}

TEST(PoseFromNoncentralEssential, ExactMatrixAnyScaleAndSign) {
  Random rng(1);
  for (int trial = 0; trial < 100; ++trial) {
    // One draw per statement (the order inside one expression is unspecified: GCC and clang differ).
    const double baseline = rng.Uniform(0.0, 2.0);
    const Eigen::Vector3d translation = rng.UnitVector3() * baseline;
    const Rigid3d pose(rng.RotationWithAngle(rng.Uniform(0.0, M_PI)), translation);
    const double lambda = (trial % 2 == 0 ? 1.0 : -1.0) * rng.Uniform(1e-3, 1e3);
    std::vector<RelativePoseCandidate> c;
    ASSERT_EQ(PoseFromNoncentralEssential(FromPose(pose, lambda), &c), 1);
    EXPECT_LT(RotationAngleBetween(c[0].cam2_from_cam1.rotation, pose.rotation), kExact);
    EXPECT_LT((c[0].cam2_from_cam1.translation - pose.translation).norm(), kExact);
    EXPECT_LT(c[0].algebraic_residual, kExact);
    EXPECT_EQ(c[0].unobservable, kObservableAll);
    EXPECT_EQ(c[0].num_tested, 0);
  }
}

TEST(PoseFromNoncentralEssential, ResidualMeasuresTheDistanceFromAValidMatrix) {
  Random rng(2);
  const Rigid3d pose(rng.RotationWithAngle(0.5), Eigen::Vector3d(0.3, -0.8, 0.2));
  for (const double eps : {1e-6, 1e-4, 1e-2}) {
    ReducedEssential e = FromPose(pose, 1.0);
    Eigen::VectorXd noise(18);
    for (int k = 0; k < 18; ++k) noise(k) = rng.Normal();
    e.unknowns = (e.unknowns.normalized() + eps * noise.normalized()).normalized();
    e.matrix = EssentialNoncentralMatrixFromUnknowns(e.unknowns);
    std::vector<RelativePoseCandidate> c;
    ASSERT_EQ(PoseFromNoncentralEssential(e, &c), 1);
    EXPECT_GT(c[0].algebraic_residual, 0.05 * eps);
    EXPECT_LT(c[0].algebraic_residual, 2.0 * eps);
    EXPECT_LT(RotationAngleBetween(c[0].cam2_from_cam1.rotation, pose.rotation), 20.0 * eps);
  }
}

TEST(PoseFromNoncentralEssential, RejectsInvalidMatrices) {
  std::vector<RelativePoseCandidate> c(3);
  ReducedEssential e = FromPose(Rigid3d(), 1.0);
  e.matrix.resize(5, 5);
  e.matrix.setIdentity();
  EXPECT_EQ(PoseFromNoncentralEssential(e, &c), 0);
  EXPECT_TRUE(c.empty());
  e = FromPose(Rigid3d(), 1.0);
  e.matrix(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(PoseFromNoncentralEssential(e, &c), 0);
  e = FromPose(Rigid3d(), 1.0);
  e.matrix.topRightCorner<3, 3>().setZero();
  e.matrix.bottomLeftCorner<3, 3>().setZero();
  EXPECT_EQ(PoseFromNoncentralEssential(e, &c), 0);  // singular R block
}

TEST(RefineCandidatesOnAlgebraicError, NeverWorsensTheCostAndImprovesNoisyPoses) {
  std::vector<double> before, after;
  for (int seed = 0; seed < 50; ++seed) {
    SyntheticSceneOptions o;
    o.camera_class = CameraClass::kNonCentral;
    o.num_correspondences = 100;
    o.noise_rad = 1e-3;
    o.max_rotation_rad = 0.7;
    o.seed = 90 + seed;
    const test::Problem p = test::MakeProblem(o, true);
    LinearEssentialOptions options;
    options.compute_normal_matrix = true;
    std::vector<ReducedEssential> sols;
    LinearEssentialDiagnostics d;
    ASSERT_EQ(EssentialNoncentral17pt(p.lines1, p.lines2, options, &sols, &d), 1);
    std::vector<RelativePoseCandidate> c;
    ASSERT_EQ(PoseFromNoncentralEssential(sols[0], &c), 1);
    const std::vector<RelativePoseCandidate> start = c;
    ASSERT_EQ(RefineCandidatesOnAlgebraicError(sols[0], d.normal_matrix, &c), 1);
    auto cost = [&](const Rigid3d& pose) {
      const Eigen::VectorXd t = EssentialNoncentralUnknowns(pose).normalized();
      return t.dot(d.normal_matrix * t);
    };
    EXPECT_LE(cost(c[0].cam2_from_cam1), cost(start[0].cam2_from_cam1));
    before.push_back(test::Error(start[0].cam2_from_cam1, p.truth).rotation_deg);
    after.push_back(test::Error(c[0].cam2_from_cam1, p.truth).rotation_deg);
  }
  EXPECT_LT(test::Median(after), test::Median(before));
  // A matrix of the wrong size is refused.
  std::vector<RelativePoseCandidate> c(1);
  EXPECT_EQ(RefineCandidatesOnAlgebraicError(FromPose(Rigid3d(), 1.0), Eigen::MatrixXd::Identity(5, 5), &c), 0);
}

}  // namespace
}  // namespace ncsfm
