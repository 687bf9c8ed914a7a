#include "ncsfm/camera/pixel_matches.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "ncsfm/camera/fisheye.h"
#include "ncsfm/camera/pinhole.h"

namespace ncsfm {
namespace {

std::unique_ptr<CameraModel> Pinhole() {
  PinholeParams p;
  p.width = 640, p.height = 480, p.fx = p.fy = 500, p.cx = 319.5, p.cy = 239.5;
  std::string error;
  return PinholeModel::Create(p, &error);
}

std::unique_ptr<CameraModel> FoldingFisheye() {
  FisheyeParams p;
  p.width = 640, p.height = 480, p.fx = p.fy = 100, p.cx = 319.5, p.cy = 239.5;
  p.k1 = -0.1;  // folds at theta = 1.83 rad (theta_d = 1.22): the image corners have no ray
  std::string error;
  return FisheyeModel::Create(p, &error);
}

TEST(PixelMatches, RaysInEachCamerasFrame) {
  const auto cam1 = Pinhole();
  const auto cam2 = FoldingFisheye();
  const std::vector<Eigen::Vector2d> p1 = {Eigen::Vector2d(319.5, 239.5), Eigen::Vector2d(819.5 - 500, 739.5 - 500)};
  const std::vector<Eigen::Vector2d> p2 = {Eigen::Vector2d(319.5, 239.5), Eigen::Vector2d(400, 200)};
  std::vector<Ray> r1, r2;
  std::string error;
  ASSERT_TRUE(RaysFromPixelMatches(*cam1, *cam2, p1, p2, &r1, &r2, &error)) << error;
  ASSERT_EQ(r1.size(), 2u);
  ASSERT_EQ(r2.size(), 2u);
  EXPECT_EQ(r1[0].direction, Eigen::Vector3d::UnitZ());
  for (size_t i = 0; i < 2; ++i) {
    Ray expected;
    ASSERT_TRUE(cam2->PixelToRay(p2[i], &expected));
    EXPECT_EQ(r2[i].direction, expected.direction);
  }
}

TEST(PixelMatches, ErrorsNameTheMatch) {
  const auto cam1 = Pinhole();
  const auto cam2 = FoldingFisheye();
  std::vector<Ray> r1(3), r2(3);
  std::string error;
  const Eigen::Vector2d ok(300, 250);  // has a ray in both cameras
  EXPECT_FALSE(RaysFromPixelMatches(*cam1, *cam2, {ok, ok}, {ok}, &r1, &r2, &error));
  EXPECT_NE(error.find("2 pixels in camera 1 but 1 in camera 2"), std::string::npos) << error;
  EXPECT_TRUE(r1.empty() && r2.empty());
  EXPECT_FALSE(RaysFromPixelMatches(*cam1, *cam2, {ok, ok, Eigen::Vector2d(700.5, 10)}, {ok, ok, ok}, &r1, &r2, &error));
  EXPECT_NE(error.find("match 2: pixel (700.5, 10) of camera 1 (pinhole) is outside its 640x480 image"),
            std::string::npos) << error;
  EXPECT_TRUE(r1.empty());
  EXPECT_FALSE(RaysFromPixelMatches(*cam1, *cam2, {ok, ok}, {ok, Eigen::Vector2d(NAN, 4)}, &r1, &r2, &error));
  EXPECT_NE(error.find("match 1: pixel of camera 2 is not finite"), std::string::npos) << error;
  EXPECT_FALSE(RaysFromPixelMatches(*cam1, *cam2, {ok}, {Eigen::Vector2d(0, 0)}, &r1, &r2, &error));
  EXPECT_NE(error.find("match 0: camera 2 (fisheye) has no ray for pixel (0, 0)"), std::string::npos) << error;
  EXPECT_TRUE(RaysFromPixelMatches(*cam1, *cam2, {}, {}, &r1, &r2, &error));
  EXPECT_TRUE(r1.empty());
}

TEST(PixelMatch, OneMatchAsTheVectorVersionWithoutTheIndex) {
  const auto cam1 = Pinhole();
  const auto cam2 = FoldingFisheye();
  const Eigen::Vector2d ok(300, 250);
  Ray a1, a2;
  std::string reason;
  ASSERT_TRUE(RaysFromPixelMatch(*cam1, *cam2, ok, Eigen::Vector2d(400, 200), &a1, &a2, &reason)) << reason;
  std::vector<Ray> r1, r2;
  ASSERT_TRUE(RaysFromPixelMatches(*cam1, *cam2, {ok}, {Eigen::Vector2d(400, 200)}, &r1, &r2, &reason));
  EXPECT_EQ(a1.direction, r1[0].direction);
  EXPECT_EQ(a2.direction, r2[0].direction);
  EXPECT_EQ(a2.origin, r2[0].origin);
  EXPECT_FALSE(RaysFromPixelMatch(*cam1, *cam2, Eigen::Vector2d(-1, 0), ok, &a1, &a2, &reason));
  EXPECT_EQ(reason, "pixel (-1, 0) of camera 1 (pinhole) is outside its 640x480 image");
  EXPECT_FALSE(RaysFromPixelMatch(*cam1, *cam2, ok, Eigen::Vector2d(0, 0), &a1, &a2, &reason));
  EXPECT_EQ(reason, "camera 2 (fisheye) has no ray for pixel (0, 0) (outside its domain or not converged)");
}

}  // namespace
}  // namespace ncsfm
