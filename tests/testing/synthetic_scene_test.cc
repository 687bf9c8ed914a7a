#include "ncsfm/testing/synthetic_scene.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "ncsfm/geometry/generalized_essential.h"

namespace ncsfm {
namespace {

// Residual of the reduced-form constraints of MATH.md §2 for a (unit-direction) line in the
// canonical frame of its class.
double ReducedFormResidual(const SyntheticCamera& cam, const PluckerLine& l) {
  const Eigen::Vector3d& a = l.direction();
  const Eigen::Vector3d& b = l.moment();
  switch (cam.camera_class) {
    case CameraClass::kCentralFinite: return b.norm();
    case CameraClass::kCentralInfinite: return a.head<2>().norm();
    case CameraClass::kAxialFinite: return std::abs(b.z());
    case CameraClass::kAxialInfinite: return std::abs(a.x());
    case CameraClass::kXSlitFiniteFinite:
      return std::abs(b.z()) + std::abs(b.x() - (cam.W() * a.x() - cam.Y() * a.z()));
    case CameraClass::kXSlitFiniteInfinite: return std::abs(b.z()) + std::abs(a.z() - cam.W() * a.y());
    case CameraClass::kNonCentral: return 0.0;
  }
  return 1.0;
}

class SyntheticSceneTest : public ::testing::TestWithParam<CameraClass> {};

TEST_P(SyntheticSceneTest, RaysAreInClassAndSatisfyTheEpipolarConstraint) {
  for (int seed = 0; seed < 20; ++seed) {
    for (bool moved : {false, true}) {
      SyntheticSceneOptions options;
      options.camera_class = GetParam();
      options.num_correspondences = 50;
      options.random_local_frames = moved;
      options.seed = seed;
      const SyntheticScene scene = MakeSyntheticScene(options);
      ASSERT_EQ(scene.rays1.size(), 50u);
      const Matrix6d e_n = GeneralizedEssentialFromPose(scene.cam2_from_cam1);
      const Rigid3d& c = scene.canonical_from_local;
      for (size_t i = 0; i < scene.rays1.size(); ++i) {
        const PluckerLine l1 = scene.rays1[i].ToPlucker().Normalized();
        const PluckerLine l2 = scene.rays2[i].ToPlucker().Normalized();
        EXPECT_LT(std::abs(GeneralizedEpipolarResidual(e_n, l1, l2)), 1e-12);
        EXPECT_LT(ReducedFormResidual(scene.camera, l1.Transformed(c).Normalized()), 1e-12);
        EXPECT_LT(ReducedFormResidual(scene.camera, l2.Transformed(c).Normalized()), 1e-12);
        // The scene point lies ahead on ray 1 (+d) and, mapped, on ray 2.
        const Eigen::Vector3d x1 = scene.points1[i];
        EXPECT_GT((x1 - scene.rays1[i].origin).dot(scene.rays1[i].direction), 0.0);
        const Eigen::Vector3d x2 = scene.cam2_from_cam1 * x1;
        EXPECT_GT((x2 - scene.rays2[i].origin).dot(scene.rays2[i].direction), 0.0);
        EXPECT_LT(l2.DistanceToPoint(x2), 1e-11);
      }
    }
  }
}

TEST_P(SyntheticSceneTest, NoiseAndOutliersKeepTheClass) {
  SyntheticSceneOptions options;
  options.camera_class = GetParam();
  options.num_correspondences = 200;
  options.noise_rad = 1e-3;
  options.outlier_ratio = 0.3;
  options.seed = 7;
  const SyntheticScene scene = MakeSyntheticScene(options);
  int outliers = 0;
  double sum_sq = 0.0;
  int inliers = 0;
  for (size_t i = 0; i < scene.rays1.size(); ++i) {
    EXPECT_LT(ReducedFormResidual(scene.camera, scene.rays1[i].ToPlucker().Normalized()), 1e-12);
    EXPECT_LT(ReducedFormResidual(scene.camera, scene.rays2[i].ToPlucker().Normalized()), 1e-12);
    outliers += scene.is_outlier[i];
    if (!scene.is_outlier[i]) {
      const Eigen::Vector3d x1 = scene.points1[i];
      const Ray& r = scene.rays1[i];
      sum_sq += std::pow(r.ToPlucker().DistanceToPoint(x1) / (x1 - r.origin).norm(), 2);
      ++inliers;
    }
  }
  EXPECT_EQ(outliers, 60);
  // About sqrt(2) * 1e-3 rad RMS angular offset (two axes) where the ray keeps its origin; x-slit rays
  // are rebuilt through the displaced point with a new origin on the slit, which magnifies the angle.
  const bool xslit = GetParam() == CameraClass::kXSlitFiniteFinite || GetParam() == CameraClass::kXSlitFiniteInfinite;
  const double rms = std::sqrt(sum_sq / inliers);
  EXPECT_GT(rms, 0.5e-3);
  EXPECT_LT(rms, xslit ? 1e-2 : 3e-3);
}

TEST(SyntheticScene, ReproducibleBitForBit) {
  SyntheticSceneOptions options;
  options.noise_rad = 1e-3;
  options.outlier_ratio = 0.2;
  options.seed = 42;
  const SyntheticScene a = MakeSyntheticScene(options), b = MakeSyntheticScene(options);
  ASSERT_EQ(a.rays1.size(), b.rays1.size());
  for (size_t i = 0; i < a.rays1.size(); ++i) {
    EXPECT_EQ(a.rays1[i].origin, b.rays1[i].origin);
    EXPECT_EQ(a.rays2[i].direction, b.rays2[i].direction);
  }
  options.seed = 43;
  EXPECT_NE(MakeSyntheticScene(options).rays1[0].direction, a.rays1[0].direction);
}

TEST(SyntheticScene, FieldOfViewKeepsPointsInsideBothCones) {
  SyntheticSceneOptions options;
  options.camera_class = CameraClass::kCentralFinite;
  options.max_view_angle_rad = 0.5;
  options.max_rotation_rad = 0.4;
  double widest = 0.0;
  for (uint64_t seed = 0; seed < 10; ++seed) {
    options.seed = seed;
    const SyntheticScene scene = MakeSyntheticScene(options);
    ASSERT_EQ(scene.rays1.size(), 100u);
    for (size_t i = 0; i < scene.rays1.size(); ++i) {
      const double angle1 = AngleBetweenVectors(scene.rays1[i].direction, Eigen::Vector3d::UnitZ());
      const double angle2 = AngleBetweenVectors(scene.rays2[i].direction, Eigen::Vector3d::UnitZ());
      EXPECT_LE(angle1, 0.5 + 1e-12);
      EXPECT_LE(angle2, 0.5 + 1e-12);
      widest = std::max(widest, angle1);
    }
  }
  EXPECT_GT(widest, 0.45);  // the cone is filled, not just its axis
  // The default (pi) leaves scenes unchanged: the whole sphere is used.
  SyntheticSceneOptions whole;
  whole.camera_class = CameraClass::kCentralFinite;
  whole.num_correspondences = 200;
  const SyntheticScene scene = MakeSyntheticScene(whole);
  int behind = 0;
  for (const Ray& r : scene.rays1) behind += r.direction.z() < 0.0;
  EXPECT_GT(behind, 50);
}

INSTANTIATE_TEST_SUITE_P(AllClasses, SyntheticSceneTest, ::testing::ValuesIn(kAllCameraClasses),
                         [](const auto& info) {
                           std::string name = CameraClassName(info.param);
                           for (char& ch : name) if (ch == '-') ch = '_';
                           return name;
                         });

}  // namespace
}  // namespace ncsfm
