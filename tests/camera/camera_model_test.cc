#include "ncsfm/camera/camera_model.h"

#include <string>

#include <gtest/gtest.h>

#include "ncsfm/camera/orthographic.h"

namespace ncsfm {
namespace {

TEST(CameraModel, ProjectionStatusNames) {
  EXPECT_STREQ(ProjectionStatusName(ProjectionStatus::kOk), "ok");
  EXPECT_STREQ(ProjectionStatusName(ProjectionStatus::kBehind), "behind");
  EXPECT_STREQ(ProjectionStatusName(ProjectionStatus::kOutsideImage), "outside-image");
  EXPECT_STREQ(ProjectionStatusName(ProjectionStatus::kNotConverged), "not-converged");
  EXPECT_STREQ(ProjectionStatusName(ProjectionStatus::kNotSupported), "not-supported");
}

TEST(CameraModel, ImageDomainFollowsOpenCvPixelCentres) {
  OrthographicParams p;
  p.width = 4;
  p.height = 3;
  p.fx = p.fy = 1.0;
  std::string error;
  const auto cam = OrthographicModel::Create(p, &error);
  ASSERT_TRUE(cam) << error;
  EXPECT_TRUE(cam->IsInImage(Eigen::Vector2d(-0.5, -0.5)));
  EXPECT_TRUE(cam->IsInImage(Eigen::Vector2d(3.5, 2.5)));
  EXPECT_FALSE(cam->IsInImage(Eigen::Vector2d(3.51, 1.0)));
  EXPECT_FALSE(cam->IsInImage(Eigen::Vector2d(1.0, -0.51)));
  EXPECT_FALSE(cam->IsInImage(Eigen::Vector2d(NAN, 1.0)));
}

}  // namespace
}  // namespace ncsfm
