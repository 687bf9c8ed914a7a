#include "data_gen/epi_camera.h"

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/SVD>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "data_gen/synthetic_world.h"
#include "data_gen_test_util.h"
#include "ncsfm/camera/camera_file.h"
#include "ncsfm/camera/glc.h"
#include "ncsfm/camera/glc_classify.h"
#include "ncsfm/classify/classify_rays.h"
#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace {

using ::testing::HasSubstr;
using testing_data_gen::EpipolarResidual;
using testing_data_gen::Options;

constexpr double kExactTol = 1e-9;  // round-off in scenes of ~10 m

double Max(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, x);
  return m;
}

TEST(EpiGlcCamera, IsAnEpiGlcThatTheLibraryRefusesAsDegenerate) {
  for (uint64_t seed = 0; seed < 8; ++seed) {
    Random rng(seed);
    const std::unique_ptr<EpiGlcCamera> camera = EpiGlcCamera::Draw(&rng);
    GlcClassification c;
    std::string error;
    ASSERT_TRUE(ClassifyGlc(camera->params().generators, GlcOptions(), &c, &error)) << error;
    EXPECT_EQ(c.type, GlcType::kEpi);
    EXPECT_FALSE(camera->camera_class().has_value());
    EXPECT_EQ(GlcModel::Create(camera->params(), GlcOptions(), &error), nullptr);
    EXPECT_THAT(error, HasSubstr("EPI"));
    // Its camera file is a glc file of those generators, which the reader refuses with the same reason.
    const std::optional<std::string> json = camera->CameraFileJson();
    ASSERT_TRUE(json.has_value());
    EXPECT_THAT(*json, HasSubstr("\"model\": \"glc\""));
    error.clear();
    EXPECT_EQ(CameraFromJson(*json, "", &error), nullptr);
    EXPECT_THAT(error, HasSubstr("EPI"));
    EXPECT_THAT(error, HasSubstr("no Sturm class"));
  }
}

TEST(EpiGlcCamera, RaysLieInThePlaneAndAPointIsSeenAlongALineOfPixels) {
  Random rng(3);
  const std::unique_ptr<EpiGlcCamera> camera = EpiGlcCamera::Draw(&rng);
  const Eigen::Vector4d plane = *camera->RayPlane();
  int seen = 0;
  for (int k = 0; k < 200; ++k) {
    // A point in the plane y = 0, in front (camera frame), 4-9 m away, within +-50 deg of +z.
    const double angle = rng.Uniform(-0.87, 0.87), range = rng.Uniform(4.0, 9.0);
    const Eigen::Vector3d point(range * std::sin(angle), 0.0, range * std::cos(angle));
    std::vector<Eigen::Vector2d> pixels;
    for (int draw = 0; draw < 3; ++draw) {
      Ray ray;
      if (!camera->RayThrough(point, nullptr, &rng, &ray)) continue;
      // In the plane, through the point, towards it.
      EXPECT_LT(std::abs(plane.head<3>().dot(ray.origin) - plane(3)), kExactTol);
      EXPECT_LT(std::abs(plane.head<3>().dot(ray.direction)), kExactTol);
      EXPECT_LT(ray.ToPlucker().Normalized().DistanceToPoint(point), kExactTol);
      EXPECT_GT(ray.direction.dot(point - ray.origin), 0.0);
      Eigen::Vector2d pixel;
      ASSERT_TRUE(camera->Project(ray, &pixel));
      // The pixel's ray (local frame, moved into the camera frame) is the ray.
      const Ray back = camera->LocalRayOfPixel(pixel).Transformed(camera->DefaultCanonicalFromLocal());
      EXPECT_LT((back.direction.normalized() - ray.direction.normalized()).norm(), kExactTol);
      EXPECT_LT(back.ToPlucker().Normalized().DistanceToPoint(ray.origin), kExactTol);
      pixels.push_back(pixel);
    }
    if (pixels.size() < 3) continue;
    ++seen;
    // Different draws give different pixels, all on one image line.
    const Eigen::Vector2d a = pixels[1] - pixels[0], b = pixels[2] - pixels[0];
    EXPECT_GT(a.norm(), 1e-6);
    EXPECT_LT(std::abs(a.x() * b.y() - a.y() * b.x()), 1e-6 * a.norm() * b.norm() + 1e-9);
  }
  EXPECT_GT(seen, 100);
  // Off the plane: no ray.
  Ray ray;
  EXPECT_FALSE(camera->RayThrough(Eigen::Vector3d(0.0, 1e-3, 6.0), nullptr, &rng, &ray));
  EXPECT_FALSE(camera->RayThrough(Eigen::Vector3d(0.0, 0.0, -6.0), nullptr, &rng, &ray));
}

// The rays of a plane span a 3-D subspace of Plücker space (3 linear constraints), one less than the 4-D
// linear congruence of the other GLC types (MATH.md §7 says "every GLC", which holds for those seven).
TEST(EpiGlcCamera, RaysSpanThreePluckerDimensions) {
  Random rng(5);
  const std::unique_ptr<EpiGlcCamera> camera = EpiGlcCamera::Draw(&rng);
  Eigen::Matrix<double, Eigen::Dynamic, 6> rows(60, 6);
  for (int i = 0; i < 60; ++i) {
    const double y = rng.Uniform(0.0, 479.0);  // one draw per statement (y first: GCC's order of the old form)
    const Eigen::Vector2d pixel(rng.Uniform(0.0, 639.0), y);
    const PluckerLine l = camera->LocalRayOfPixel(pixel).ToPlucker().Normalized();
    rows.row(i) << l.direction().transpose(), l.moment().transpose();
  }
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(rows).singularValues();
  EXPECT_GT(sv(2), 1e-2 * sv(0));
  EXPECT_LT(sv(3), 1e-12 * sv(0));
}

// Under the in-plane motion both views keep the plane and the scene fills it; under a generic motion the
// points are on the line where the two views' planes meet, or the world cannot be generated (the line is out
// of view), with a message that says so.
TEST(EpiGlcCamera, ScenePointsAreWhereBothViewsSeeThem) {
  for (uint64_t seed = 0; seed < 4; ++seed) {
    WorldOptions o = Options("glc_epi", seed);
    ASSERT_EQ(o.motion, WorldMotion::kInPlane);
    SyntheticWorld w;
    ASSERT_TRUE(GenerateWorld(o, &w).ok());
    const Eigen::Vector3d n = w.canonical_cam2_from_cam1.rotation * Eigen::Vector3d::UnitY();
    EXPECT_NEAR(n.y(), 1.0, 1e-12);  // rotation about the plane's normal
    EXPECT_NEAR(w.canonical_cam2_from_cam1.translation.y(), 0.0, 1e-12);
  }
  int generated = 0;
  for (uint64_t seed = 0; seed < 12; ++seed) {
    WorldOptions o = Options("glc_epi", seed);
    o.motion = WorldMotion::kGeneric;
    o.num_correspondences = 30;
    SyntheticWorld w;
    const Status s = GenerateWorld(o, &w);
    if (!s.ok()) {
      EXPECT_EQ(s.code(), StatusCode::kNoSolution) << s.ToString();
      EXPECT_THAT(s.message(), ::testing::AnyOf(HasSubstr("meet in a line"), HasSubstr("in view of both views")));
      continue;
    }
    ++generated;
    // Camera frame: view 1's plane y = 0 and view 2's plane, moved into view 1.
    const Rigid3d c = w.canonical_from_local;
    const Eigen::Vector3d n2 = w.canonical_cam2_from_cam1.rotation.transpose() * Eigen::Vector3d::UnitY();
    const double d2 = -w.canonical_cam2_from_cam1.translation.y();
    std::vector<Eigen::Vector3d> points;
    for (const Eigen::Vector3d& x : w.points1) {
      const Eigen::Vector3d p = c * x;
      EXPECT_LT(std::abs(p.y()), kExactTol);
      EXPECT_LT(std::abs(n2.dot(p) - d2), kExactTol);
      points.push_back(p);
    }
    // Collinear.
    const Eigen::Vector3d dir = (points[1] - points[0]).normalized();
    for (const Eigen::Vector3d& p : points) {
      const Eigen::Vector3d v = p - points[0];
      EXPECT_LT((v - v.dot(dir) * dir).norm(), 1e-8);
    }
  }
  EXPECT_GE(generated, 3);
}

// Two views do not determine the pose: any pose that maps view 2's plane onto view 1's (here the identity,
// since both views are the same camera) satisfies every correspondence exactly, whatever the true motion.
TEST(EpiGlcCamera, APoseKeepingThePlaneFitsEveryCorrespondence) {
  for (const WorldMotion motion : {WorldMotion::kInPlane, WorldMotion::kGeneric}) {
    int checked = 0;
    for (uint64_t seed = 0; seed < 6 && checked < 2; ++seed) {
      WorldOptions o = Options("glc_epi", seed);
      o.motion = motion;
      o.num_correspondences = 40;
      o.random_local_frames = true;
      SyntheticWorld w;
      if (!GenerateWorld(o, &w).ok()) continue;
      ++checked;
      std::vector<double> truth, identity, other;
      // Another plane-keeping pose: a rotation about the plane's normal plus a shift in it (camera frame).
      const Rigid3d keep(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()).toRotationMatrix(),
                         Eigen::Vector3d(1.3, 0.0, -0.4));
      const Rigid3d other_local = w.canonical_from_local.Inverse() * keep * w.canonical_from_local;
      for (std::size_t i = 0; i < w.rays1.size(); ++i) {
        truth.push_back(EpipolarResidual(w.cam2_from_cam1, w.rays1[i], w.rays2[i]));
        identity.push_back(EpipolarResidual(Rigid3d::Identity(), w.rays1[i], w.rays2[i]));
        other.push_back(EpipolarResidual(other_local, w.rays1[i], w.rays2[i]));
      }
      EXPECT_LT(Max(truth), kExactTol);
      EXPECT_LT(Max(identity), kExactTol) << WorldMotionName(motion) << " seed " << seed;
      EXPECT_LT(Max(other), kExactTol) << WorldMotionName(motion) << " seed " << seed;
      EXPECT_GT(RotationAngleBetween(w.cam2_from_cam1.rotation, Eigen::Matrix3d::Identity()), 1e-3);
    }
    EXPECT_EQ(checked, 2) << WorldMotionName(motion);
  }
}

}  // namespace
}  // namespace ncsfm
