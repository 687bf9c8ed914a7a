#include "ncsfm/camera/pushbroom.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "camera_test_util.h"

namespace ncsfm {
namespace {

constexpr double kClosedFormPixelTol = 1e-9;
constexpr double kClassTol = 1e-9;

PushbroomParams Params(double tilt) {
  PushbroomParams p;
  p.width = 500, p.height = 1000;
  p.fx = 600, p.cx = 249.5, p.fy = 200, p.cy = 10.0;
  p.tilt = tilt;
  return p;
}

class PushbroomTest : public ::testing::TestWithParam<double> {};

TEST_P(PushbroomTest, RoundTripAndReducedForm) {
  std::string error;
  const auto cam = PushbroomModel::Create(Params(GetParam()), &error);
  ASSERT_TRUE(cam) << error;
  const auto stats = testing_util::RoundTrip(*cam, 15, 0.0, {0.5, 4.0, 60.0});
  EXPECT_EQ(stats.num_rays, 225);
  EXPECT_EQ(stats.num_projected, 675);
  EXPECT_LT(stats.max_pixel_error, kClosedFormPixelTol);
  EXPECT_LT(stats.max_class_residual, kClassTol);
  const CanonicalFrame f = cam->canonical_frame();
  EXPECT_EQ(f.camera_class, CameraClass::kXSlitFiniteInfinite);
  // |W| = tan of the angle between the plane normal and the slit (MATH.md §6).
  EXPECT_NEAR(std::abs(f.w), std::abs(std::tan(GetParam())), 1e-12);
}

TEST_P(PushbroomTest, RowsAreScanPlanesThroughTheSlit) {
  std::string error;
  const auto cam = PushbroomModel::Create(Params(GetParam()), &error);
  const Eigen::Vector3d n = cam->plane_normal();
  Ray a, b;
  ASSERT_TRUE(cam->PixelToRay(Eigen::Vector2d(3, 400), &a));
  ASSERT_TRUE(cam->PixelToRay(Eigen::Vector2d(480, 400), &b));
  EXPECT_LT(std::abs(a.direction.dot(n)), 1e-15);
  EXPECT_LT(std::abs(b.direction.dot(n)), 1e-15);
  EXPECT_EQ(a.origin, b.origin);
  EXPECT_NEAR(a.origin.y(), (400 - 10.0) / 200, 1e-15);
  EXPECT_EQ(a.origin.x(), 0.0);
  EXPECT_EQ(a.origin.z(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Tilts, PushbroomTest, ::testing::Values(0.0, 0.4, -1.1));

TEST(Pushbroom, StatusesAndValidation) {
  std::string error;
  const auto cam = PushbroomModel::Create(Params(0.3), &error);
  Eigen::Vector2d pixel;
  EXPECT_EQ(cam->Project(Eigen::Vector3d(0, 0, -1), &pixel), ProjectionStatus::kBehind);
  EXPECT_EQ(cam->Project(Eigen::Vector3d(0, 100, 1), &pixel), ProjectionStatus::kOutsideImage);
  PushbroomParams p = Params(M_PI / 2);
  EXPECT_FALSE(PushbroomModel::Create(p, &error));
  EXPECT_NE(error.find("tilt"), std::string::npos);
  p = Params(0.1);
  p.fy = -3;
  EXPECT_FALSE(PushbroomModel::Create(p, &error));
  EXPECT_NE(error.find("fy"), std::string::npos);
  auto c = PushbroomModel::Create(Params(0.1), &error);
  ASSERT_TRUE(c->SetParams({1, 2, 3, 4, 0.5}, &error));
  EXPECT_EQ(c->Clone()->Params(), std::vector<double>({1, 2, 3, 4, 0.5}));
  EXPECT_FALSE(c->SetParams({1, 2, 3, 4, 2.0}, &error));
}

}  // namespace
}  // namespace ncsfm
