#include "ncsfm/camera/pinhole.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "camera_test_util.h"

namespace ncsfm {
namespace {

constexpr double kClosedFormPixelTol = 1e-9;
constexpr double kIterativePixelTol = 1e-6;
constexpr double kClassTol = 1e-9;

PinholeParams Distorted() {
  PinholeParams p;
  p.width = 640, p.height = 480;
  p.fx = 500, p.fy = 510, p.cx = 321.5, p.cy = 238.25;
  p.k1 = -0.28, p.k2 = 0.09, p.p1 = 1e-3, p.p2 = -5e-4, p.k3 = -0.01;
  return p;
}

TEST(Pinhole, UndistortedRoundTripIsExact) {
  PinholeParams p = Distorted();
  p.k1 = p.k2 = p.p1 = p.p2 = p.k3 = 0.0;
  std::string error;
  const auto cam = PinholeModel::Create(p, &error);
  ASSERT_TRUE(cam) << error;
  const auto stats = testing_util::RoundTrip(*cam, 15, 0.0, {0.5, 3.0, 40.0});
  EXPECT_EQ(stats.num_rays, 225);
  EXPECT_EQ(stats.num_projected, 675);
  EXPECT_LT(stats.max_pixel_error, kClosedFormPixelTol);
  EXPECT_LT(stats.max_class_residual, kClassTol);
}

TEST(Pinhole, DistortedRoundTripWithinIterativeTolerance) {
  std::string error;
  const auto cam = PinholeModel::Create(Distorted(), &error);
  ASSERT_TRUE(cam) << error;
  const auto stats = testing_util::RoundTrip(*cam, 20, 0.0, {0.5, 3.0, 40.0});
  EXPECT_EQ(stats.num_rays, 400);  // every pixel of the image is inside the monotone domain
  EXPECT_EQ(stats.num_projected, 1200);
  EXPECT_LT(stats.max_pixel_error, kIterativePixelTol);
  EXPECT_LT(stats.max_direction_norm_error, 1e-15);
  EXPECT_LT(stats.max_class_residual, kClassTol);
  EXPECT_EQ(cam->camera_class(), CameraClass::kCentralFinite);
  EXPECT_TRUE(cam->canonical_frame().centre.isZero());
}

TEST(Pinhole, DistortionIsOpenCvPlumbBob) {
  std::string error;
  const PinholeParams p = Distorted();
  const auto cam = PinholeModel::Create(p, &error);
  ASSERT_TRUE(cam);
  const double x = 0.3, y = -0.2, r2 = x * x + y * y;
  const double radial = 1 + p.k1 * r2 + p.k2 * r2 * r2 + p.k3 * r2 * r2 * r2;
  const Eigen::Vector2d expected(x * radial + 2 * p.p1 * x * y + p.p2 * (r2 + 2 * x * x),
                                 y * radial + p.p1 * (r2 + 2 * y * y) + 2 * p.p2 * x * y);
  Eigen::Matrix2d jacobian;
  EXPECT_LT((cam->Distort(Eigen::Vector2d(x, y), &jacobian) - expected).norm(), 1e-16);
  // Jacobian against central differences.
  const double h = 1e-6;
  for (int k = 0; k < 2; ++k) {
    Eigen::Vector2d dp(x, y), dm(x, y);
    dp(k) += h;
    dm(k) -= h;
    const Eigen::Vector2d numeric = (cam->Distort(dp) - cam->Distort(dm)) / (2 * h);
    EXPECT_LT((jacobian.col(k) - numeric).norm(), 1e-8);
  }
  Eigen::Vector2d pixel;
  ASSERT_EQ(cam->Project(Eigen::Vector3d(2 * x, 2 * y, 2.0), &pixel), ProjectionStatus::kOk);
  EXPECT_LT((pixel - Eigen::Vector2d(p.fx * expected.x() + p.cx, p.fy * expected.y() + p.cy)).norm(), 1e-12);
}

TEST(Pinhole, UndistortReportsConvergence) {
  std::string error;
  const auto cam = PinholeModel::Create(Distorted(), &error);
  ASSERT_TRUE(cam);
  Eigen::Vector2d u;
  int iterations = -1;
  ASSERT_TRUE(cam->Undistort(Eigen::Vector2d(0.5, 0.4), &u, &iterations));
  EXPECT_GT(iterations, 0);
  EXPECT_LE(iterations, PinholeModel::kMaxUndistortIterations);
  EXPECT_LT((cam->Distort(u) - Eigen::Vector2d(0.5, 0.4)).norm(), 1e-12);
  // k1 < 0 folds the radial polynomial back at r_max: distorted radii beyond its image have no inverse.
  const double r_max = cam->max_undistorted_radius();
  ASSERT_TRUE(std::isfinite(r_max));
  const double d_max = cam->Distort(Eigen::Vector2d(r_max, 0)).norm();
  EXPECT_FALSE(cam->Undistort(Eigen::Vector2d(1.05 * d_max, 0.0), &u, &iterations));
  EXPECT_FALSE(cam->Undistort(Eigen::Vector2d(NAN, 0.0), &u));
  Ray ray;
  EXPECT_FALSE(cam->PixelToRay(Eigen::Vector2d(321.5 + 500 * 1.05 * d_max, 238.25), &ray));
}

TEST(Pinhole, MonotoneRadiusIsWhereTheRadialDerivativeVanishes) {
  PinholeParams p = Distorted();
  p.p1 = p.p2 = 0.0;
  std::string error;
  const auto cam = PinholeModel::Create(p, &error);
  const double r = cam->max_undistorted_radius();
  const double q = r * r;
  EXPECT_NEAR(1 + 3 * p.k1 * q + 5 * p.k2 * q * q + 7 * p.k3 * q * q * q, 0.0, 1e-12);
  // Beyond it Project refuses instead of folding back into the image.
  Eigen::Vector2d pixel;
  EXPECT_EQ(cam->Project(Eigen::Vector3d(1.01 * r, 0, 1), &pixel), ProjectionStatus::kOutsideImage);
  // No fold: positive coefficients give an unbounded domain.
  p.k1 = 0.1, p.k2 = 0.01, p.k3 = 0.0;
  EXPECT_TRUE(std::isinf(PinholeModel::Create(p, &error)->max_undistorted_radius()));
}

TEST(Pinhole, ProjectionStatuses) {
  std::string error;
  const auto cam = PinholeModel::Create(Distorted(), &error);
  Eigen::Vector2d pixel(-7, -7);
  EXPECT_EQ(cam->Project(Eigen::Vector3d(0, 0, -1), &pixel), ProjectionStatus::kBehind);
  EXPECT_EQ(cam->Project(Eigen::Vector3d(0, 0, 0), &pixel), ProjectionStatus::kBehind);
  EXPECT_EQ(cam->Project(Eigen::Vector3d(NAN, 0, 1), &pixel), ProjectionStatus::kNotSupported);
  EXPECT_EQ(pixel, Eigen::Vector2d(-7, -7));
  EXPECT_EQ(cam->Project(Eigen::Vector3d(0.9, 0, 1), &pixel), ProjectionStatus::kOutsideImage);
  EXPECT_GT(pixel.x(), 640);
  Ray ray;
  EXPECT_FALSE(cam->PixelToRay(Eigen::Vector2d(NAN, 3), &ray));
}

TEST(Pinhole, ValidationNamesTheParameter) {
  std::string error;
  PinholeParams p = Distorted();
  p.fx = -1;
  EXPECT_FALSE(PinholeModel::Create(p, &error));
  EXPECT_NE(error.find("fx"), std::string::npos) << error;
  p = Distorted();
  p.k2 = NAN;
  EXPECT_FALSE(PinholeModel::Create(p, &error));
  EXPECT_NE(error.find("k2"), std::string::npos) << error;
  p = Distorted();
  p.height = 0;
  EXPECT_FALSE(PinholeModel::Create(p, &error));
  EXPECT_NE(error.find("height"), std::string::npos) << error;
}

TEST(Pinhole, ParamsSetParamsAndClone) {
  std::string error;
  auto cam = PinholeModel::Create(Distorted(), &error);
  const std::vector<double> params = cam->Params();
  ASSERT_EQ(params.size(), cam->ParamNames().size());
  EXPECT_EQ(cam->ParamNames()[4], "k1");
  EXPECT_EQ(params[4], -0.28);
  std::vector<double> changed = params;
  changed[0] = 600;
  changed[4] = 0.0;
  ASSERT_TRUE(cam->SetParams(changed, &error)) << error;
  EXPECT_EQ(cam->params().fx, 600);
  PinholeParams fresh = Distorted();
  fresh.fx = 600, fresh.k1 = 0.0;
  EXPECT_EQ(cam->max_undistorted_radius(), PinholeModel::Create(fresh, &error)->max_undistorted_radius());
  EXPECT_NE(cam->max_undistorted_radius(), PinholeModel::Create(Distorted(), &error)->max_undistorted_radius());
  changed[1] = 0.0;
  EXPECT_FALSE(cam->SetParams(changed, &error));
  EXPECT_NE(error.find("fy"), std::string::npos);
  EXPECT_EQ(cam->params().fy, 510);  // unchanged on failure
  EXPECT_FALSE(cam->SetParams({1.0}, &error));
  const std::unique_ptr<CameraModel> clone = cam->Clone();
  EXPECT_EQ(clone->Params(), cam->Params());
  EXPECT_EQ(clone->model_name(), "pinhole");
}

}  // namespace
}  // namespace ncsfm
