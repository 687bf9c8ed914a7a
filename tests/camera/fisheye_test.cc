#include "ncsfm/camera/fisheye.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "camera_test_util.h"

namespace ncsfm {
namespace {

constexpr double kClosedFormPixelTol = 1e-9;
constexpr double kIterativePixelTol = 1e-6;
constexpr double kClassTol = 1e-9;

// A 200-degree lens (theta up to ~100 degrees at the image corners' inscribed circle).
FisheyeParams Lens() {
  FisheyeParams p;
  p.width = 800, p.height = 800;
  p.fx = 230, p.fy = 231, p.cx = 399.5, p.cy = 401.0;
  p.k1 = 0.02, p.k2 = -0.004, p.k3 = 0.0005, p.k4 = -0.00003;
  return p;
}

TEST(Fisheye, RoundTripIncludingBeyondNinetyDegrees) {
  std::string error;
  const auto cam = FisheyeModel::Create(Lens(), &error);
  ASSERT_TRUE(cam) << error;
  const auto stats = testing_util::RoundTrip(*cam, 20, 0.0, {0.5, 3.0, 40.0});
  EXPECT_EQ(stats.num_rays, 400);
  EXPECT_EQ(stats.num_projected, 1200);
  EXPECT_LT(stats.max_pixel_error, kIterativePixelTol);
  EXPECT_LT(stats.max_class_residual, kClassTol);
  // Corner pixels look behind the image plane (theta > 90 degrees).
  Ray ray;
  ASSERT_TRUE(cam->PixelToRay(Eigen::Vector2d(0, 0), &ray));
  EXPECT_LT(ray.direction.z(), 0.0);
  Eigen::Vector2d back;
  ASSERT_EQ(cam->Project(2.0 * ray.direction, &back), ProjectionStatus::kOk);
  EXPECT_LT(back.norm(), kIterativePixelTol);
}

TEST(Fisheye, EquidistantSpecialCase) {
  FisheyeParams p = Lens();
  p.k1 = p.k2 = p.k3 = p.k4 = 0.0;
  std::string error;
  const auto cam = FisheyeModel::Create(p, &error);
  ASSERT_TRUE(cam);
  EXPECT_DOUBLE_EQ(cam->max_theta(), M_PI);
  // r = f theta.
  const double theta = 1.2, phi = 0.7;
  const Eigen::Vector3d x(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
  Eigen::Vector2d pixel;
  ASSERT_EQ(cam->Project(5.0 * x, &pixel), ProjectionStatus::kOk);
  EXPECT_NEAR(pixel.x(), p.cx + p.fx * theta * std::cos(phi), 1e-12);
  EXPECT_NEAR(pixel.y(), p.cy + p.fy * theta * std::sin(phi), 1e-12);
  Ray ray;
  ASSERT_TRUE(cam->PixelToRay(pixel, &ray));
  EXPECT_LT((ray.direction - x).norm(), 1e-14);
  const auto stats = testing_util::RoundTrip(*cam, 15, 0.0, {1.0, 30.0});
  EXPECT_LT(stats.max_pixel_error, kClosedFormPixelTol);
}

TEST(Fisheye, FieldOfViewEndsWhereThePolynomialFolds) {
  FisheyeParams p = Lens();
  p.k1 = -0.1, p.k2 = p.k3 = p.k4 = 0.0;  // theta_d' = 1 - 0.3 theta^2 vanishes at theta = sqrt(1/0.3)
  std::string error;
  const auto cam = FisheyeModel::Create(p, &error);
  EXPECT_NEAR(cam->max_theta(), std::sqrt(1.0 / 0.3), 1e-12);
  Eigen::Vector2d pixel;
  const double beyond = cam->max_theta() + 0.01;
  EXPECT_EQ(cam->Project(Eigen::Vector3d(std::sin(beyond), 0, std::cos(beyond)), &pixel),
            ProjectionStatus::kOutsideImage);
  double theta;
  EXPECT_FALSE(cam->UndistortAngle(cam->DistortAngle(cam->max_theta()) * 1.001, &theta));
  ASSERT_TRUE(cam->UndistortAngle(0.5, &theta));
  EXPECT_NEAR(cam->DistortAngle(theta), 0.5, 1e-14);
}

TEST(Fisheye, ProjectionStatusesAndValidation) {
  std::string error;
  const auto cam = FisheyeModel::Create(Lens(), &error);
  Eigen::Vector2d pixel;
  EXPECT_EQ(cam->Project(Eigen::Vector3d::Zero(), &pixel), ProjectionStatus::kNotSupported);
  EXPECT_EQ(cam->Project(Eigen::Vector3d(0, 0, 1), &pixel), ProjectionStatus::kOk);
  EXPECT_LT((pixel - Eigen::Vector2d(399.5, 401.0)).norm(), 1e-12);
  FisheyeParams p = Lens();
  p.fy = 0;
  EXPECT_FALSE(FisheyeModel::Create(p, &error));
  EXPECT_NE(error.find("fy"), std::string::npos);
  p = Lens();
  p.k4 = INFINITY;
  EXPECT_FALSE(FisheyeModel::Create(p, &error));
  EXPECT_NE(error.find("k4"), std::string::npos);
}

TEST(Fisheye, ParamsAndClone) {
  std::string error;
  auto cam = FisheyeModel::Create(Lens(), &error);
  EXPECT_EQ(cam->ParamNames().size(), cam->Params().size());
  std::vector<double> v = cam->Params();
  v[4] = -0.1;
  v[5] = v[6] = v[7] = 0.0;
  ASSERT_TRUE(cam->SetParams(v, &error));
  EXPECT_NEAR(cam->max_theta(), std::sqrt(1.0 / 0.3), 1e-12);
  EXPECT_EQ(cam->Clone()->Params(), v);
  EXPECT_EQ(cam->camera_class(), CameraClass::kCentralFinite);
}

}  // namespace
}  // namespace ncsfm
