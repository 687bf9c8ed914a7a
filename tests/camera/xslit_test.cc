#include "ncsfm/camera/xslit.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "camera_test_util.h"

namespace ncsfm {
namespace {

constexpr double kClosedFormPixelTol = 1e-9;
constexpr double kClassTol = 1e-9;

XSlitParams Params() {
  XSlitParams p;
  p.width = 400, p.height = 300;
  p.fx = 800, p.fy = 820, p.cx = 210.0, p.cy = 140.0;
  p.slit_a_depth = 0.3, p.slit_a_angle = 0.2;
  p.slit_b_depth = 0.7, p.slit_b_angle = 1.5;
  return p;
}

TEST(XSlit, RaysMeetBothSlits) {
  std::string error;
  const auto cam = XSlitModel::Create(Params(), &error);
  ASSERT_TRUE(cam) << error;
  for (const Eigen::Vector2d& pixel : {Eigen::Vector2d(0, 0), Eigen::Vector2d(399, 10), Eigen::Vector2d(123.4, 299)}) {
    Ray ray;
    ASSERT_TRUE(cam->PixelToRay(pixel, &ray));
    EXPECT_NEAR(ray.origin.z(), 0.0, 0.0);
    EXPECT_GT(ray.direction.z(), 0.0);
    EXPECT_LT(std::abs(IntersectionProduct(ray.ToPlucker(), cam->slit_a().Normalized())), 1e-14);
    EXPECT_LT(std::abs(IntersectionProduct(ray.ToPlucker(), cam->slit_b().Normalized())), 1e-14);
    // The sensor point is the pixel's.
    EXPECT_NEAR(ray.origin.x(), (pixel.x() - 210.0) / 800, 1e-15);
  }
}

TEST(XSlit, RoundTripAndReducedForm) {
  std::string error;
  const auto cam = XSlitModel::Create(Params(), &error);
  const auto stats = testing_util::RoundTrip(*cam, 15, 0.0, {1.5, 4.0, 50.0});
  EXPECT_EQ(stats.num_rays, 225);
  EXPECT_EQ(stats.num_projected, 675);
  EXPECT_LT(stats.max_pixel_error, kClosedFormPixelTol);
  EXPECT_LT(stats.max_class_residual, kClassTol);
  const CanonicalFrame f = cam->canonical_frame();
  EXPECT_EQ(f.camera_class, CameraClass::kXSlitFiniteFinite);
  EXPECT_NEAR(f.y, 0.4, 1e-15);  // the slits' distance
  // W = Y Z / X with (X, 0, Z) slit B's direction in the canonical frame: the slit angle difference 1.3 rad.
  EXPECT_NEAR(std::abs(f.w), 0.4 * std::abs(std::cos(1.3) / std::sin(1.3)), 1e-14);
}

TEST(XSlit, ProjectionStatuses) {
  std::string error;
  const auto cam = XSlitModel::Create(Params(), &error);
  Eigen::Vector2d pixel;
  EXPECT_EQ(cam->Project(Eigen::Vector3d(0, 0, 0.5), &pixel), ProjectionStatus::kBehind);  // between the slits
  EXPECT_EQ(cam->Project(Eigen::Vector3d(0.1, 0, -2), &pixel), ProjectionStatus::kBehind);
  EXPECT_EQ(cam->Project(Eigen::Vector3d(30, -20, 1), &pixel), ProjectionStatus::kOutsideImage);
  EXPECT_EQ(cam->Project(Eigen::Vector3d(NAN, 0, 2), &pixel), ProjectionStatus::kNotSupported);
}

TEST(XSlit, ValidationAndParams) {
  std::string error;
  XSlitParams p = Params();
  p.slit_b_depth = p.slit_a_depth;
  EXPECT_FALSE(XSlitModel::Create(p, &error));
  EXPECT_NE(error.find("slit_b_depth"), std::string::npos) << error;
  p = Params();
  p.slit_b_angle = p.slit_a_angle + M_PI;
  EXPECT_FALSE(XSlitModel::Create(p, &error));
  EXPECT_NE(error.find("parallel"), std::string::npos) << error;
  p = Params();
  p.slit_a_depth = -1;
  EXPECT_FALSE(XSlitModel::Create(p, &error));
  EXPECT_NE(error.find("slit_a_depth"), std::string::npos) << error;
  auto cam = XSlitModel::Create(Params(), &error);
  std::vector<double> v = cam->Params();
  ASSERT_EQ(v.size(), cam->ParamNames().size());
  v[6] = 0.9;
  ASSERT_TRUE(cam->SetParams(v, &error));
  EXPECT_NEAR(cam->canonical_frame().y, 0.6, 1e-15);
  EXPECT_EQ(cam->Clone()->Params(), v);
}

}  // namespace
}  // namespace ncsfm
