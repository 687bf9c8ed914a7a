#include "ncsfm/geometry/rigid3.h"

#include <cmath>

#include <gtest/gtest.h>

#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

constexpr double kTol = 1e-12;

// One draw per statement: the order inside one expression is unspecified (GCC and clang differ).
Rigid3d RandomPose(Random* rng) {
  const Eigen::Vector3d translation = rng->NormalVector3();
  return Rigid3d(rng->UniformRotation(), translation);
}

TEST(Rigid3d, ComposeAndInvert) {
  Random rng(1);
  for (int trial = 0; trial < 100; ++trial) {
    const Rigid3d b_from_a = RandomPose(&rng), c_from_b = RandomPose(&rng);
    const Eigen::Vector3d x = rng.NormalVector3(3.0);
    EXPECT_LT(((c_from_b * b_from_a) * x - c_from_b * (b_from_a * x)).norm(), kTol);
    EXPECT_LT((b_from_a.Inverse() * (b_from_a * x) - x).norm(), kTol);
    const Rigid3d id = b_from_a * b_from_a.Inverse();
    EXPECT_LT((id.rotation - Eigen::Matrix3d::Identity()).norm(), kTol);
    EXPECT_LT(id.translation.norm(), kTol);
  }
}

TEST(Rigid3d, OpenGVConventionIsTheInverse) {
  Random rng(2);
  const Rigid3d cam2_from_cam1 = RandomPose(&rng);
  const Rigid3d gv = cam2_from_cam1.ToOpenGV();  // X1 = R12 X2 + t12
  const Eigen::Vector3d x1 = rng.NormalVector3();
  const Eigen::Vector3d x2 = cam2_from_cam1 * x1;
  EXPECT_LT((gv.rotation * x2 + gv.translation - x1).norm(), kTol);
  const Rigid3d back = Rigid3d::FromOpenGV(gv.rotation, gv.translation);
  EXPECT_LT((back.rotation - cam2_from_cam1.rotation).norm(), kTol);
  EXPECT_LT((back.translation - cam2_from_cam1.translation).norm(), kTol);
}

TEST(RotationAngleBetween, AccurateOverWholeRange) {
  Random rng(3);
  for (double angle : {0.0, 1e-9, 1e-4, 0.5, 2.0, M_PI - 1e-7, M_PI}) {
    const Eigen::Matrix3d r0 = rng.UniformRotation();
    const Eigen::Matrix3d r1 = r0 * rng.RotationWithAngle(angle);
    EXPECT_NEAR(RotationAngleBetween(r0, r1), angle, 1e-10) << angle;
  }
}

TEST(ProjectToSO3, ReturnsNearestRotation) {
  Random rng(4);
  const Eigen::Matrix3d r = rng.UniformRotation();
  EXPECT_LT((ProjectToSO3(2.5 * r) - r).norm(), kTol);
  Eigen::Matrix3d noisy = r;
  noisy(0, 1) += 1e-3;
  const Eigen::Matrix3d p = ProjectToSO3(noisy);
  EXPECT_NEAR(p.determinant(), 1.0, kTol);
  EXPECT_LT((p * p.transpose() - Eigen::Matrix3d::Identity()).norm(), kTol);
  // A reflection is mapped to a proper rotation.
  EXPECT_NEAR(ProjectToSO3(-r).determinant(), 1.0, kTol);
}

}  // namespace
}  // namespace ncsfm
