#include "ncsfm/camera/glc.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "camera_test_util.h"

namespace ncsfm {
namespace {

constexpr double kClosedFormPixelTol = 1e-9;
constexpr double kClassTol = 1e-9;

Eigen::Vector4d Stuv(const Eigen::Vector3d& point, const Eigen::Vector3d& direction) {
  Eigen::Vector4d r;
  EXPECT_TRUE(GlcRayCoordinates(Ray(point, direction), &r));
  return r;
}

GlcParams WithGenerators(const GlcGenerators& g) {
  GlcParams p;
  p.width = 200, p.height = 150;
  p.f = 100, p.cx = 20.5, p.cy = 30.0;
  p.generators = g;
  return p;
}

// One generator triple per non-degenerate type (built as in glc_classify_test.cc, fixed values).
GlcGenerators Generators(GlcType type) {
  const Eigen::Vector2d uv[3] = {Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(1.3, -0.1), Eigen::Vector2d(0.4, 1.1)};
  const auto from_map = [&](const Eigen::Matrix2d& m) {
    GlcGenerators g;
    for (int i = 0; i < 3; ++i) g[i] << m * uv[i] + Eigen::Vector2d(0.2, -0.3), uv[i];
    return g;
  };
  Eigen::Matrix2d m;
  switch (type) {
    case GlcType::kPinhole: {
      const Eigen::Vector3d c(0.2, 0.1, 2.0);
      return {Stuv(c, Eigen::Vector3d(0.1, 0.2, 1)), Stuv(c, Eigen::Vector3d(-0.3, 0.1, 1)), Stuv(c, Eigen::Vector3d(0.2, -0.4, 1))};
    }
    case GlcType::kOrthographic: m << 1, 0, 0, 1; return from_map(m);
    case GlcType::kXSlit: m << 0.4, 0.1, -0.2, 1.9; return from_map(m);
    case GlcType::kPushbroom: m << 1.0, 0.0, 0.0, 2.5; return from_map(m);
    case GlcType::kPencil: m << 2.5, 0.7, 0.0, 2.5; return from_map(m);
    case GlcType::kTwistedOrthographic: m << 1.0, 0.8, 0.0, 1.0; return from_map(m);
    case GlcType::kBilinear: m << 0.5, -1.2, 1.2, 0.5; return from_map(m);
    case GlcType::kEpi: break;
  }
  return {};
}

class GlcModelTest : public ::testing::TestWithParam<GlcType> {};

TEST_P(GlcModelTest, RoundTripAndSturmClass) {
  std::string error;
  const auto cam = GlcModel::Create(WithGenerators(Generators(GetParam())), GlcOptions(), &error);
  ASSERT_TRUE(cam) << error;
  EXPECT_EQ(cam->glc_type(), GetParam());
  EXPECT_EQ(cam->camera_class(), *SturmClassOfGlcType(GetParam()));
  const auto stats = testing_util::RoundTrip(*cam, 12, 0.0, {0.37, 3.3, 25.0});
  EXPECT_EQ(stats.num_rays, 144);
  // A few points may land on the lines every ray meets (kNotSupported) or leave the image; nearly all project.
  EXPECT_GT(stats.num_projected, 400);
  EXPECT_LT(stats.max_pixel_error, kClosedFormPixelTol);
  EXPECT_LT(stats.max_class_residual, kClassTol);
}

INSTANTIATE_TEST_SUITE_P(Types, GlcModelTest,
                         ::testing::Values(GlcType::kPinhole, GlcType::kOrthographic, GlcType::kXSlit,
                                           GlcType::kPushbroom, GlcType::kPencil, GlcType::kTwistedOrthographic,
                                           GlcType::kBilinear),
                         [](const auto& info) {
                           std::string name = GlcTypeName(info.param);
                           for (char& ch : name) if (ch == '-') ch = '_';
                           return name;
                         });

TEST(GlcModel, PixelsOfTheGenerators) {
  std::string error;
  const GlcGenerators g = Generators(GlcType::kXSlit);
  const auto cam = GlcModel::Create(WithGenerators(g), GlcOptions(), &error);
  ASSERT_TRUE(cam);
  const Eigen::Vector2d pixels[3] = {Eigen::Vector2d(120.5, 30.0), Eigen::Vector2d(20.5, 130.0), Eigen::Vector2d(20.5, 30.0)};
  for (int i = 0; i < 3; ++i) {
    Ray ray;
    ASSERT_TRUE(cam->PixelToRay(pixels[i], &ray));
    Eigen::Vector4d stuv;
    ASSERT_TRUE(GlcRayCoordinates(ray, &stuv));
    EXPECT_LT((stuv - g[i]).norm(), 1e-14);
  }
}

TEST(GlcModel, ProjectStatuses) {
  std::string error;
  const auto cam = GlcModel::Create(WithGenerators(Generators(GlcType::kXSlit)), GlcOptions(), &error);
  Eigen::Vector2d pixel;
  EXPECT_EQ(cam->Project(Eigen::Vector3d(0, 0, -1), &pixel), ProjectionStatus::kBehind);
  // A point on a slit: every ray of a pencil through it -> no unique pixel.
  const CanonicalFrame f = cam->canonical_frame();
  const PluckerLine slit = f.axis.PointAt(0).z() > 0 ? f.axis : f.second_axis;
  ASSERT_GT(slit.PointAt(0).z(), 0.0);
  EXPECT_EQ(cam->Project(slit.PointAt(0.3), &pixel), ProjectionStatus::kNotSupported);
  EXPECT_EQ(cam->Project(Eigen::Vector3d(1e3, 0, 1), &pixel), ProjectionStatus::kOutsideImage);
}

TEST(GlcModel, RefusesEpiAndBadParams) {
  std::string error;
  // Three rays in the plane y = 0.
  const GlcGenerators epi = {Stuv(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0, 1)),
                             Stuv(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-0.2, 0, 1)),
                             Stuv(Eigen::Vector3d(0.5, 0, 0.5), Eigen::Vector3d(0.4, 0, 1))};
  EXPECT_FALSE(GlcModel::Create(WithGenerators(epi), GlcOptions(), &error));
  EXPECT_NE(error.find("EPI"), std::string::npos) << error;
  GlcParams p = WithGenerators(Generators(GlcType::kPinhole));
  p.f = 0;
  EXPECT_FALSE(GlcModel::Create(p, GlcOptions(), &error));
  EXPECT_NE(error.find("f:"), std::string::npos) << error;
  p = WithGenerators(Generators(GlcType::kPinhole));
  p.generators[1](2) = NAN;
  EXPECT_FALSE(GlcModel::Create(p, GlcOptions(), &error));
  EXPECT_NE(error.find("generators[1]"), std::string::npos) << error;
}

TEST(GlcModel, SetParamsReclassifies) {
  std::string error;
  auto cam = GlcModel::Create(WithGenerators(Generators(GlcType::kPinhole)), GlcOptions(), &error);
  ASSERT_TRUE(cam);
  const std::vector<double> pinhole = cam->Params();
  ASSERT_EQ(pinhole.size(), 15u);
  EXPECT_EQ(cam->ParamNames()[3], "s1");
  auto other = GlcModel::Create(WithGenerators(Generators(GlcType::kBilinear)), GlcOptions(), &error);
  ASSERT_TRUE(cam->SetParams(other->Params(), &error)) << error;
  EXPECT_EQ(cam->glc_type(), GlcType::kBilinear);
  EXPECT_EQ(cam->camera_class(), CameraClass::kNonCentral);
  std::vector<double> bad = pinhole;
  bad[0] = -1;
  EXPECT_FALSE(cam->SetParams(bad, &error));
  EXPECT_EQ(cam->glc_type(), GlcType::kBilinear);  // unchanged
  const auto clone = cam->Clone();
  EXPECT_EQ(clone->Params(), cam->Params());
  EXPECT_EQ(clone->camera_class(), CameraClass::kNonCentral);
}

}  // namespace
}  // namespace ncsfm
