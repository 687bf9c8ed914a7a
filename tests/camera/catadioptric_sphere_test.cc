#include "ncsfm/camera/catadioptric_sphere.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "camera_test_util.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

constexpr double kClosedFormPixelTol = 1e-9;
constexpr double kIterativePixelTol = 1e-6;
constexpr double kClassTol = 1e-9;

// A pinhole looking at a ball 3 units away whose centre is OFF the optical axis (the class is axial anyway).
CatadioptricSphereParams Params(bool distorted) {
  CatadioptricSphereParams p;
  p.camera.width = 640, p.camera.height = 480;
  p.camera.fx = p.camera.fy = 700, p.camera.cx = 319.5, p.camera.cy = 239.5;
  if (distorted) p.camera.k1 = -0.05, p.camera.k2 = 0.01;
  p.sphere_centre = Eigen::Vector3d(0.15, -0.1, 3.0);
  p.sphere_radius = 1.0;
  return p;
}

TEST(SphereReflectionPoint, SatisfiesTheLawOfReflection) {
  Random rng(3);
  const Eigen::Vector3d s(0.4, -0.2, 2.0);
  const double rho = 0.7;
  const Eigen::Vector3d c(0.1, 0.3, -0.5);
  int solved = 0, blind = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double x_scale = rng.Uniform(1.05 * rho, 20.0);  // one draw per statement
    const Eigen::Vector3d x = s + rng.UnitVector3() * x_scale;
    Eigen::Vector3d m;
    const ProjectionStatus status = SphereReflectionPoint(c, s, rho, x, &m);
    if (status == ProjectionStatus::kOutsideImage) {
      ++blind;
      continue;
    }
    ASSERT_EQ(status, ProjectionStatus::kOk) << trial;
    ++solved;
    const Eigen::Vector3d n = (m - s).normalized();
    EXPECT_NEAR((m - s).norm(), rho, 1e-14);
    const Eigen::Vector3d to_c = (c - m).normalized(), to_x = (x - m).normalized();
    EXPECT_GT(to_c.dot(n), 0.0);
    EXPECT_GT(to_x.dot(n), 0.0);
    // Equal angles, coplanar with the normal: the mirror image of to_x about n is to_c.
    EXPECT_LT((2.0 * to_x.dot(n) * n - to_x - to_c).norm(), 1e-10);
  }
  EXPECT_GT(solved, 1500);
  EXPECT_GT(blind, 0);  // points hidden behind the ball
}

TEST(SphereReflectionPoint, PointOnTheAxisAndStatuses) {
  const Eigen::Vector3d s(0, 0, 3), c(0, 0, 0);
  Eigen::Vector3d m;
  ASSERT_EQ(SphereReflectionPoint(c, s, 1.0, Eigen::Vector3d(0, 0, 1.5), &m), ProjectionStatus::kOk);
  EXPECT_LT((m - Eigen::Vector3d(0, 0, 2)).norm(), 1e-14);
  EXPECT_EQ(SphereReflectionPoint(c, s, 1.0, Eigen::Vector3d(0, 0.5, 3), &m), ProjectionStatus::kBehind);
  EXPECT_EQ(SphereReflectionPoint(c, s, 1.0, Eigen::Vector3d(0, 0, 10), &m), ProjectionStatus::kOutsideImage);
  EXPECT_EQ(SphereReflectionPoint(c, s, 1.0, Eigen::Vector3d(NAN, 0, 10), &m), ProjectionStatus::kNotSupported);
  EXPECT_EQ(SphereReflectionPoint(Eigen::Vector3d(0, 0, 2.5), s, 1.0, Eigen::Vector3d(0, 5, 0), &m),
            ProjectionStatus::kNotSupported);  // camera inside the mirror
}

TEST(CatadioptricSphere, RoundTripAndAxialClass) {
  std::string error;
  const auto cam = CatadioptricSphereModel::Create(Params(false), &error);
  ASSERT_TRUE(cam) << error;
  const auto stats = testing_util::RoundTrip(*cam, 25, 0.0, {0.5, 4.0, 30.0});
  EXPECT_GT(stats.num_rays, 100);  // pixels that see the mirror
  EXPECT_EQ(stats.num_projected, 3 * stats.num_rays);
  EXPECT_LT(stats.max_pixel_error, kClosedFormPixelTol);
  EXPECT_LT(stats.max_class_residual, kClassTol);
  EXPECT_EQ(cam->camera_class(), CameraClass::kAxialFinite);
  // The axis is the line through the camera centre and the sphere centre, not the optical axis.
  const PluckerLine axis = cam->canonical_frame().axis;
  EXPECT_LT(axis.DistanceToPoint(Eigen::Vector3d::Zero()), 1e-15);
  EXPECT_LT(axis.DistanceToPoint(Params(false).sphere_centre), 1e-14);
}

TEST(CatadioptricSphere, DistortedPinholeRoundTrip) {
  std::string error;
  const auto cam = CatadioptricSphereModel::Create(Params(true), &error);
  ASSERT_TRUE(cam) << error;
  const auto stats = testing_util::RoundTrip(*cam, 25, 0.0, {0.5, 4.0, 30.0});
  EXPECT_GT(stats.num_rays, 100);
  EXPECT_EQ(stats.num_projected, 3 * stats.num_rays);
  EXPECT_LT(stats.max_pixel_error, kIterativePixelTol);
  EXPECT_LT(stats.max_class_residual, kClassTol);
}

TEST(CatadioptricSphere, RaysStartOnTheMirrorAndPixelsMayMissIt) {
  std::string error;
  const auto cam = CatadioptricSphereModel::Create(Params(false), &error);
  Ray ray;
  ASSERT_TRUE(cam->PixelToRay(Eigen::Vector2d(319.5 + 700 * 0.05, 239.5 - 700 * 0.03), &ray));
  EXPECT_NEAR((ray.origin - Params(false).sphere_centre).norm(), 1.0, 1e-14);
  EXPECT_GT((ray.origin - Params(false).sphere_centre).dot(ray.direction), 0.0);  // leaves the mirror outwards
  EXPECT_FALSE(cam->PixelToRay(Eigen::Vector2d(0, 0), &ray));  // the corner sees past the ball
}

TEST(CatadioptricSphere, ValidationParamsClone) {
  std::string error;
  CatadioptricSphereParams p = Params(false);
  p.sphere_radius = 5.0;  // the camera would be inside
  EXPECT_FALSE(CatadioptricSphereModel::Create(p, &error));
  EXPECT_NE(error.find("sphere_centre"), std::string::npos) << error;
  p = Params(false);
  p.camera.fx = -3;
  EXPECT_FALSE(CatadioptricSphereModel::Create(p, &error));
  EXPECT_NE(error.find("camera.fx"), std::string::npos) << error;
  // Finite coordinates whose squared length overflows (fuzz/camera_file found 1e308: |c| = inf passed the
  // outside-the-mirror check and the canonical frame came out NaN).
  p = Params(false);
  p.sphere_centre.y() = 1e308;
  EXPECT_FALSE(CatadioptricSphereModel::Create(p, &error));
  EXPECT_NE(error.find("sphere_centre: too large"), std::string::npos) << error;
  p.sphere_centre.y() = 1e150;  // large but representable: a valid (distant) mirror
  EXPECT_TRUE(CatadioptricSphereModel::Create(p, &error)) << error;
  auto cam = CatadioptricSphereModel::Create(Params(false), &error);
  std::vector<double> v = cam->Params();
  ASSERT_EQ(v.size(), 13u);
  ASSERT_EQ(cam->ParamNames().size(), 13u);
  v[12] = 0.5;
  ASSERT_TRUE(cam->SetParams(v, &error)) << error;
  EXPECT_EQ(cam->params().sphere_radius, 0.5);
  v[12] = 10.0;
  EXPECT_FALSE(cam->SetParams(v, &error));
  EXPECT_EQ(cam->params().sphere_radius, 0.5);
  EXPECT_EQ(cam->Clone()->Params(), cam->Params());
}

}  // namespace
}  // namespace ncsfm
