#include "data_gen/world_camera.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/util/dense_decompositions.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

constexpr double kTol = 1e-12;
constexpr int kTrials = 500;

PinholeElement Element(const Eigen::Vector3d& centre, const Eigen::Vector3d& axis, double fov_rad) {
  PinholeElement e;
  e.centre = centre;
  e.frame_from_pinhole = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  e.max_view_angle_rad = fov_rad;
  return e;
}

TEST(PinholeSetCamera, RaysStartAtTheCentreThatSeesThePoint) {
  const std::vector<PinholeElement> elements = {Element(Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d::UnitX(), 0.5),
                                                Element(Eigen::Vector3d(-0.5, 0, 0), -Eigen::Vector3d::UnitX(), 0.5)};
  const PinholeSetCamera camera(CameraClass::kAxialFinite, elements);
  Random rng(1);
  int seen[2] = {0, 0};
  for (int trial = 0; trial < kTrials; ++trial) {
    const double point_scale = rng.Uniform(4.0, 9.0);  // one draw per statement
    const Eigen::Vector3d point = rng.UnitVector3() * point_scale;
    Ray ray;
    const bool sees0 = AngleBetweenVectors(point - elements[0].centre, Eigen::Vector3d::UnitX()) <= 0.5;
    const bool sees1 = AngleBetweenVectors(point - elements[1].centre, -Eigen::Vector3d::UnitX()) <= 0.5;
    ASSERT_EQ(camera.RayThrough(point, nullptr, &rng, &ray), sees0 || sees1);
    if (!(sees0 || sees1)) continue;
    const int k = sees0 ? 0 : 1;
    ++seen[k];
    EXPECT_EQ(ray.origin, elements[k].centre);
    EXPECT_LT((ray.direction - (point - ray.origin).normalized()).norm(), kTol);
    // Reuse keeps the pinhole, and refuses a point it does not see.
    Ray again;
    EXPECT_TRUE(camera.RayThrough(ray.origin + 1.1 * (point - ray.origin), &ray, &rng, &again));
    EXPECT_EQ(again.origin, ray.origin);
    EXPECT_FALSE(camera.RayThrough(-point, &ray, &rng, &again));
  }
  EXPECT_GT(seen[0], 10);
  EXPECT_GT(seen[1], 10);
  Ray ray;
  EXPECT_FALSE(camera.RayThrough(Eigen::Vector3d(0.6, 0, 0), nullptr, &rng, &ray));  // too close to a centre
  EXPECT_FALSE(camera.RayThrough(Eigen::Vector3d(NAN, 0, 0), nullptr, &rng, &ray));
  EXPECT_FALSE(camera.HasPixelModel());
  // The two optical axes cancel: no preferred direction.
  EXPECT_FALSE(camera.PreferredViewDirection().has_value());
}

TEST(PinholeSetCamera, PixelModelMatchesTheRays) {
  constexpr double kFocal = 800.0;
  const PinholeSetCamera camera(CameraClass::kCentralFinite, {Element(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1.0)},
                                kFocal);
  ASSERT_TRUE(camera.HasPixelModel());
  Random rng(2);
  for (int trial = 0; trial < kTrials; ++trial) {
    const Eigen::Vector3d point = rng.UnitVector3() * 5.0;
    Ray ray;
    if (!camera.RayThrough(point, nullptr, &rng, &ray)) continue;
    Eigen::Vector2d pixel;
    ASSERT_TRUE(camera.Project(ray, &pixel));
    EXPECT_LT((Eigen::Vector3d(pixel.x() / kFocal, pixel.y() / kFocal, 1.0).normalized() - ray.direction).norm(), kTol);
  }
  Eigen::Vector2d pixel;
  EXPECT_FALSE(camera.Project(Ray(Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitZ()), &pixel));
  ASSERT_TRUE(camera.PreferredViewDirection().has_value());
  EXPECT_EQ(*camera.PreferredViewDirection(), Eigen::Vector3d::UnitZ());
  const std::vector<CameraParameter> p = camera.Parameters();
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[3].name, "focal_px");
  EXPECT_EQ(p[3].value(0, 0), kFocal);
  EXPECT_EQ(p[2].shape, CameraParameter::Shape::kList);
  EXPECT_NEAR(p[2].value(0, 0), 180.0 / M_PI, kTol);
}

TEST(OrthographicCamera, RaysAreParallelFromTheImagePlane) {
  const OrthographicCamera camera(-20.0);
  Random rng(3);
  for (int trial = 0; trial < kTrials; ++trial) {
    const double point_scale = rng.Uniform(4.0, 9.0);  // one draw per statement
    const Eigen::Vector3d point = rng.UnitVector3() * point_scale;
    Ray ray;
    ASSERT_TRUE(camera.RayThrough(point, nullptr, &rng, &ray));
    EXPECT_EQ(ray.direction, Eigen::Vector3d::UnitZ());
    EXPECT_EQ(ray.origin, Eigen::Vector3d(point.x(), point.y(), -20.0));
  }
  Ray ray;
  EXPECT_FALSE(camera.RayThrough(Eigen::Vector3d(0, 0, -19.9), nullptr, &rng, &ray));
  EXPECT_FALSE(camera.RayThrough(Eigen::Vector3d(0, 0, -30.0), nullptr, &rng, &ray));
}

TEST(SyntheticCameraAdapter, OriginsStayWithinTheLimit) {
  SyntheticCamera xslit;
  xslit.camera_class = CameraClass::kXSlitFiniteFinite;
  xslit.xslit_y = 1.0;
  xslit.second_slit_direction = Eigen::Vector3d(1.0, 0.0, 0.2).normalized();
  constexpr double kLimit = 5.0;
  const SyntheticCameraAdapter limited(xslit, xslit.W(), kLimit);
  const SyntheticCameraAdapter unlimited(xslit, xslit.W(), 1e9);
  EXPECT_EQ(limited.xslit_w(), xslit.W());
  EXPECT_EQ(limited.xslit_y(), 1.0);
  Random rng(4);
  int refused = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const double point_scale = rng.Uniform(4.0, 9.0);  // one draw per statement
    const Eigen::Vector3d point = rng.UnitVector3() * point_scale;
    Ray a, b;
    const bool ok_a = limited.RayThrough(point, nullptr, &rng, &a);
    const bool ok_b = unlimited.RayThrough(point, nullptr, &rng, &b);
    if (ok_a) {
      ASSERT_TRUE(ok_b);
      EXPECT_LE(a.origin.norm(), kLimit);
      EXPECT_EQ(a.origin, b.origin);
    } else if (ok_b) {
      EXPECT_GT(b.origin.norm(), kLimit);
      ++refused;
    }
  }
  EXPECT_GT(refused, 0);
  const std::vector<CameraParameter> p = limited.Parameters();
  ASSERT_FALSE(p.empty());
  EXPECT_EQ(p.back().name, "max_origin_distance");
}

}  // namespace
}  // namespace ncsfm
