#include "ncsfm/geometry/scene_plane.h"

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "ncsfm/pose/angular_error.h"
#include "ncsfm/testing/synthetic_scene.h"

namespace ncsfm {
namespace {

// A planar scene of MakeSyntheticScene (seeded), with the given class, noise and outliers.
SyntheticScene PlanarScene(CameraClass camera_class, double noise_rad, double outlier_ratio, uint64_t seed,
                           bool planar = true) {
  SyntheticSceneOptions options;
  options.camera_class = camera_class;
  options.num_correspondences = 60;
  options.noise_rad = noise_rad;
  options.outlier_ratio = outlier_ratio;
  options.planar_scene = planar;
  options.random_local_frames = true;
  options.seed = seed;
  return MakeSyntheticScene(options);
}

// The least-squares plane through the true inlier points (exact for a noiseless planar scene).
ScenePlane TruePlane(const SyntheticScene& scene) {
  std::vector<Eigen::Vector3d> points;
  for (size_t i = 0; i < scene.points1.size(); ++i) {
    if (!scene.is_outlier[i]) points.push_back(scene.points1[i]);
  }
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) scatter += (p - centroid) * (p - centroid).transpose();
  ScenePlane plane;
  plane.normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0);
  plane.distance = plane.normal.dot(centroid);
  return plane;
}

TEST(ScenePlane, PlaneInView2HoldsTheMovedPoints) {
  const SyntheticScene scene = PlanarScene(CameraClass::kNonCentral, 0.0, 0.0, 3);
  const ScenePlane plane = TruePlane(scene);
  ASSERT_TRUE(plane.IsValid());
  const ScenePlane plane2 = PlaneInView2(plane, scene.cam2_from_cam1);
  EXPECT_TRUE(plane2.IsValid());
  for (const Eigen::Vector3d& x : scene.points1) {
    EXPECT_NEAR(plane.normal.dot(x), plane.distance, 1e-9);
    EXPECT_NEAR(plane2.normal.dot(scene.cam2_from_cam1 * x), plane2.distance, 1e-9);
  }
  ScenePlane bad = plane;
  bad.normal *= 2.0;
  EXPECT_FALSE(bad.IsValid());
  bad = plane;
  bad.distance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(bad.IsValid());
}

TEST(ScenePlane, IntersectRayWithPlane) {
  ScenePlane plane;  // z = 2
  plane.normal = Eigen::Vector3d::UnitZ();
  plane.distance = 2.0;
  Eigen::Vector3d x;
  ASSERT_TRUE(IntersectRayWithPlane(Ray(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 2)), plane, &x));
  EXPECT_TRUE(x.isApprox(Eigen::Vector3d(1, 1, 2), 1e-15));
  EXPECT_FALSE(IntersectRayWithPlane(Ray(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0)), plane, &x));  // parallel
  EXPECT_FALSE(IntersectRayWithPlane(Ray(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -1)), plane, &x));  // behind
  EXPECT_FALSE(IntersectRayWithPlane(Ray(Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(0, 0, 1)), plane, &x));  // at
  EXPECT_FALSE(IntersectRayWithPlane(Ray(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), plane, &x));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(IntersectRayWithPlane(Ray(Eigen::Vector3d(nan, 0, 0), Eigen::Vector3d(0, 0, 1)), plane, &x));
}

// Noiseless planar correspondences have no planar error; a pair of rays that meet OFF the plane has none under
// AngularError (the epipolar model) but a large planar one; a ray turned about its origin by a small angle a
// has a planar error of about a / 2 or more (the other ray sees the shift of its hit on the plane).
TEST(ScenePlane, PlanarAngularError) {
  for (CameraClass c : {CameraClass::kNonCentral, CameraClass::kAxialFinite, CameraClass::kXSlitFiniteFinite}) {
    const SyntheticScene scene = PlanarScene(c, 0.0, 0.0, 5);
    const ScenePlane plane = TruePlane(scene);
    const Rigid3d& pose = scene.cam2_from_cam1;
    for (size_t i = 0; i < scene.rays1.size(); ++i) {
      EXPECT_LT(PlanarAngularError(pose, plane, scene.rays1[i], scene.rays2[i]), 1e-9) << i;
    }
    // Off the plane: the point moved 10% of its depth along ray 1 (rays through it from both views).
    const Ray& r1 = scene.rays1[0];
    const Eigen::Vector3d off = scene.points1[0] + 0.1 * (scene.points1[0] - r1.origin);
    const Eigen::Vector3d o2 = scene.rays2[0].origin;
    const Ray r2(o2, pose * off - o2);
    EXPECT_LT(AngularError(pose, r1, r2), 1e-9);
    EXPECT_GT(PlanarAngularError(pose, plane, r1, r2), 1e-3);
    // Ray 2 turned by a about its origin.
    const double a = 1e-3;
    const Eigen::Vector3d d2 = scene.rays2[1].direction.normalized();
    const Ray turned(scene.rays2[1].origin, Eigen::AngleAxisd(a, d2.unitOrthogonal()) * d2);
    const double e = PlanarAngularError(pose, plane, scene.rays1[1], turned);
    EXPECT_GT(e, 0.4 * a);
    EXPECT_LT(e, 3.0 * a);
    // A ray parallel to the plane: pi.
    const Ray parallel(scene.rays1[2].origin, plane.normal.unitOrthogonal());
    EXPECT_EQ(PlanarAngularError(pose, plane, parallel, scene.rays2[2]), M_PI);
  }
}

// The point a correspondence sees: both hits (their midpoint, the true point for noiseless rays), one hit (that
// ray's), none.
TEST(ScenePlane, PlanarPoint) {
  const SyntheticScene scene = PlanarScene(CameraClass::kNonCentral, 0.0, 0.0, 15);
  const ScenePlane plane = TruePlane(scene);
  const Rigid3d& pose = scene.cam2_from_cam1;
  Eigen::Vector3d x;
  for (size_t i = 0; i < scene.rays1.size(); ++i) {
    ASSERT_EQ(PlanarPoint(pose, plane, scene.rays1[i], scene.rays2[i], &x), 2) << i;
    EXPECT_LT((x - scene.points1[i]).norm(), 1e-9) << i;
  }
  const Ray away1(scene.rays1[0].origin, -scene.rays1[0].direction);
  const Ray away2(scene.rays2[0].origin, -scene.rays2[0].direction);
  ASSERT_EQ(PlanarPoint(pose, plane, away1, scene.rays2[0], &x), 1);
  EXPECT_LT((x - scene.points1[0]).norm(), 1e-9);
  ASSERT_EQ(PlanarPoint(pose, plane, scene.rays1[0], away2, &x), 1);
  EXPECT_LT((x - scene.points1[0]).norm(), 1e-9);
  x.setConstant(3.0);
  EXPECT_EQ(PlanarPoint(pose, plane, away1, away2, &x), 0);
  EXPECT_EQ(x, Eigen::Vector3d::Constant(3.0));
}

TEST(ScenePlane, FitFindsThePlaneAndItsInliers) {
  const SyntheticScene scene = PlanarScene(CameraClass::kNonCentral, 0.0, 0.3, 7);
  const ScenePlane truth = TruePlane(scene);
  std::vector<char> mask(scene.rays1.size());
  for (size_t i = 0; i < mask.size(); ++i) mask[i] = !scene.is_outlier[i];
  ScenePlaneFit fit;
  ASSERT_TRUE(FitScenePlane(scene.cam2_from_cam1, scene.rays1, scene.rays2, mask, 1e-3, 11, &fit));
  const double sign = fit.plane.normal.dot(truth.normal) > 0.0 ? 1.0 : -1.0;
  EXPECT_LT((sign * fit.plane.normal - truth.normal).norm(), 1e-9);
  EXPECT_NEAR(sign * fit.plane.distance, truth.distance, 1e-9);
  int inliers = 0;
  for (size_t i = 0; i < mask.size(); ++i) {
    EXPECT_EQ(fit.inlier_mask[i], mask[i]) << i;
    inliers += mask[i];
  }
  EXPECT_EQ(fit.num_inliers, inliers);
  EXPECT_EQ(fit.num_supporting, inliers);
  // All correspondences as the mask (the outliers triangulate anywhere): the same plane.
  ScenePlaneFit all;
  ASSERT_TRUE(FitScenePlane(scene.cam2_from_cam1, scene.rays1, scene.rays2, std::vector<char>(mask.size(), 1), 1e-3,
                            11, &all));
  EXPECT_EQ(all.inlier_mask, fit.inlier_mask);
  EXPECT_EQ(all.num_supporting, inliers);
  // Seeded: the same inputs give the same plane.
  ScenePlaneFit again;
  ASSERT_TRUE(FitScenePlane(scene.cam2_from_cam1, scene.rays1, scene.rays2, mask, 1e-3, 11, &again));
  EXPECT_EQ(again.plane.normal, fit.plane.normal);
  EXPECT_EQ(again.plane.distance, fit.plane.distance);
}

TEST(ScenePlane, FitOnASceneInDepthHasLittleSupport) {
  const SyntheticScene scene = PlanarScene(CameraClass::kNonCentral, 1.0 / 800.0, 0.0, 9, /*planar=*/false);
  ScenePlaneFit fit;
  ASSERT_TRUE(FitScenePlane(scene.cam2_from_cam1, scene.rays1, scene.rays2, std::vector<char>(scene.rays1.size(), 1),
                            0.25 * M_PI / 180.0, 11, &fit));
  EXPECT_LT(fit.num_supporting, 0.3 * scene.rays1.size());
}

TEST(ScenePlane, FitRejectsBadInput) {
  const SyntheticScene scene = PlanarScene(CameraClass::kNonCentral, 0.0, 0.0, 13);
  const std::vector<char> all(scene.rays1.size(), 1);
  ScenePlaneFit fit;
  fit.num_inliers = -7;  // untouched on failure
  std::vector<Ray> short2(scene.rays2.begin(), scene.rays2.end() - 1);
  EXPECT_FALSE(FitScenePlane(scene.cam2_from_cam1, scene.rays1, short2, all, 1e-3, 1, &fit));
  EXPECT_FALSE(FitScenePlane(scene.cam2_from_cam1, scene.rays1, scene.rays2, std::vector<char>(3, 1), 1e-3, 1, &fit));
  EXPECT_FALSE(FitScenePlane(scene.cam2_from_cam1, scene.rays1, scene.rays2, all, 0.0, 1, &fit));
  EXPECT_FALSE(FitScenePlane(scene.cam2_from_cam1, scene.rays1, scene.rays2, all,
                             std::numeric_limits<double>::quiet_NaN(), 1, &fit));
  std::vector<char> two(scene.rays1.size(), 0);
  two[0] = two[1] = 1;
  EXPECT_FALSE(FitScenePlane(scene.cam2_from_cam1, scene.rays1, scene.rays2, two, 1e-3, 1, &fit));
  EXPECT_EQ(fit.num_inliers, -7);
}

}  // namespace
}  // namespace ncsfm
