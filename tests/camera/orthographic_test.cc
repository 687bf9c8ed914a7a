#include "ncsfm/camera/orthographic.h"

#include <string>

#include <gtest/gtest.h>

#include "camera_test_util.h"

namespace ncsfm {
namespace {

constexpr double kClosedFormPixelTol = 1e-9;
constexpr double kClassTol = 1e-9;

OrthographicParams Params() {
  OrthographicParams p;
  p.width = 300, p.height = 200;
  p.fx = 100, p.fy = 120, p.cx = 150.5, p.cy = 99.5;
  return p;
}

TEST(Orthographic, RoundTripAndClass) {
  std::string error;
  const auto cam = OrthographicModel::Create(Params(), &error);
  ASSERT_TRUE(cam) << error;
  const auto stats = testing_util::RoundTrip(*cam, 12, 0.0, {0.1, 5.0, 100.0});
  EXPECT_EQ(stats.num_projected, 432);
  EXPECT_LT(stats.max_pixel_error, kClosedFormPixelTol);
  EXPECT_LT(stats.max_class_residual, kClassTol);
  EXPECT_EQ(cam->camera_class(), CameraClass::kCentralInfinite);
  EXPECT_LT((cam->canonical_frame().direction - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  Ray ray;
  ASSERT_TRUE(cam->PixelToRay(Eigen::Vector2d(250.5, 159.5), &ray));
  EXPECT_LT((ray.origin - Eigen::Vector3d(1.0, 0.5, 0.0)).norm(), 1e-15);
  EXPECT_EQ(ray.direction, Eigen::Vector3d::UnitZ());
}

TEST(Orthographic, StatusesValidationParams) {
  std::string error;
  auto cam = OrthographicModel::Create(Params(), &error);
  Eigen::Vector2d pixel;
  EXPECT_EQ(cam->Project(Eigen::Vector3d(0, 0, -1), &pixel), ProjectionStatus::kBehind);
  EXPECT_EQ(cam->Project(Eigen::Vector3d(10, 0, 1), &pixel), ProjectionStatus::kOutsideImage);
  OrthographicParams p = Params();
  p.fx = NAN;
  EXPECT_FALSE(OrthographicModel::Create(p, &error));
  EXPECT_NE(error.find("fx"), std::string::npos);
  EXPECT_TRUE(cam->SetParams({50, 60, 1, 2}, &error));
  EXPECT_EQ(cam->Clone()->Params(), std::vector<double>({50, 60, 1, 2}));
  EXPECT_FALSE(cam->SetParams({50, -60, 1, 2}, &error));
}

}  // namespace
}  // namespace ncsfm
