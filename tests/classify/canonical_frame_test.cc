#include "ncsfm/classify/canonical_frame.h"

#include <cmath>

#include <gtest/gtest.h>

#include "ncsfm/testing/synthetic_scene.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

constexpr double kTol = 1e-10;

// Reduced-form residual (MATH.md §2) of a unit-direction line in the canonical frame.
double ReducedFormResidual(const CanonicalFrame& f, const PluckerLine& l) {
  const Eigen::Vector3d& a = l.direction();
  const Eigen::Vector3d& b = l.moment();
  switch (f.camera_class) {
    case CameraClass::kCentralFinite: return b.norm();
    case CameraClass::kCentralInfinite: return a.head<2>().norm();
    case CameraClass::kAxialFinite: return std::abs(b.z());
    case CameraClass::kAxialInfinite: return std::abs(a.x());
    case CameraClass::kXSlitFiniteFinite: return std::abs(b.z()) + std::abs(b.x() - (f.w * a.x() - f.y * a.z()));
    case CameraClass::kXSlitFiniteInfinite: return std::abs(b.z()) + std::abs(a.z() - f.w * a.y());
    case CameraClass::kNonCentral: return 0.0;
  }
  return 1.0;
}

// The frame built from the camera's defining geometry, given in a randomly moved local frame.
bool FrameFromGeometry(const SyntheticCamera& cam, const Rigid3d& local_from_canonical, CanonicalFrame* f) {
  const Eigen::Vector3d e1 = Eigen::Vector3d::UnitX(), e3 = Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d& r = local_from_canonical.rotation;
  const PluckerLine z_axis = PluckerLine::FromPointAndDirection(Eigen::Vector3d::Zero(), e3).Transformed(local_from_canonical);
  switch (cam.camera_class) {
    case CameraClass::kCentralFinite: return CanonicalFrameCentralFinite(local_from_canonical.translation, f);
    case CameraClass::kCentralInfinite: return CanonicalFrameCentralInfinite(r * e3, f);
    case CameraClass::kAxialFinite: return CanonicalFrameAxialFinite(z_axis, f);
    case CameraClass::kAxialInfinite: return CanonicalFrameAxialInfinite(-2.0 * (r * e1), f);
    case CameraClass::kXSlitFiniteFinite: {
      const PluckerLine b = PluckerLine::FromPointAndDirection(Eigen::Vector3d(0, cam.xslit_y, 0),
                                                               cam.second_slit_direction)
                                .Transformed(local_from_canonical);
      // Flipping either slit's direction must not change W (the handedness is intrinsic).
      return CanonicalFrameXSlit(PluckerLine(-z_axis.coordinates()), b, f);
    }
    case CameraClass::kXSlitFiniteInfinite: {
      const Eigen::Vector3d n(0.0, std::cos(cam.pushbroom_theta), std::sin(cam.pushbroom_theta));
      return CanonicalFrameXSlitInfinite(z_axis, r * n, f);
    }
    case CameraClass::kNonCentral: *f = CanonicalFrameNonCentral(); return true;
  }
  return false;
}

class CanonicalFrameTest : public ::testing::TestWithParam<CameraClass> {};

TEST_P(CanonicalFrameTest, PutsRaysInReducedForm) {
  for (int seed = 0; seed < 50; ++seed) {
    SyntheticSceneOptions options;
    options.camera_class = GetParam();
    options.num_correspondences = 30;
    options.random_local_frames = true;
    options.seed = 100 + seed;
    const SyntheticScene scene = MakeSyntheticScene(options);
    CanonicalFrame f;
    ASSERT_TRUE(FrameFromGeometry(scene.camera, scene.canonical_from_local.Inverse(), &f));
    EXPECT_EQ(f.camera_class, GetParam());
    EXPECT_NEAR(f.canonical_from_local.rotation.determinant(), 1.0, kTol);
    if (GetParam() == CameraClass::kXSlitFiniteFinite) {
      EXPECT_NEAR(f.y, scene.camera.Y(), kTol);
      EXPECT_NEAR(f.w, scene.camera.W(), kTol * (1 + std::abs(scene.camera.W())));
    }
    if (GetParam() == CameraClass::kXSlitFiniteInfinite) {
      // Only |W| is intrinsic; the convention gives W <= 0.
      EXPECT_NEAR(f.w, -std::abs(scene.camera.W()), kTol * (1 + std::abs(scene.camera.W())));
    }
    for (size_t i = 0; i < scene.rays1.size(); ++i) {
      for (const Ray& ray : {scene.rays1[i], scene.rays2[i]}) {
        EXPECT_LT(ReducedFormResidual(f, ray.ToPlucker().Transformed(f.canonical_from_local).Normalized()), kTol);
      }
    }
    // Pose round trip between local and canonical frames.
    const Rigid3d can = CanonicalPoseFromLocal(scene.cam2_from_cam1, f, f);
    const Rigid3d back = LocalPoseFromCanonical(can, f, f);
    EXPECT_LT((back.rotation - scene.cam2_from_cam1.rotation).norm(), kTol);
    EXPECT_LT((back.translation - scene.cam2_from_cam1.translation).norm(), kTol);
  }
}

INSTANTIATE_TEST_SUITE_P(AllClasses, CanonicalFrameTest, ::testing::ValuesIn(kAllCameraClasses),
                         [](const auto& info) {
                           std::string name = CameraClassName(info.param);
                           for (char& ch : name) if (ch == '-') ch = '_';
                           return name;
                         });

TEST(CanonicalFrame, PerpendicularPushbroomHasWZero) {
  CanonicalFrame f;
  const PluckerLine a = PluckerLine::FromPointAndDirection(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 1, 1));
  ASSERT_TRUE(CanonicalFrameXSlitInfinite(a, Eigen::Vector3d(0, -2, -2), &f));
  EXPECT_NEAR(f.w, 0.0, 1e-15);
}

// Regression (fuzz/classify_rays): with the infinite slit's normal n within ~1e-8 rad of the finite slit,
// n - (n.z) z cancels and kept a component along z of relative size 1e-16 / |perp|, so the rotation was off
// orthonormal by ~1e-8 and W came out with the wrong sign.
TEST(CanonicalFrame, PushbroomWithNearlyParallelSlitsStaysOrthonormal) {
  constexpr double kOrthonormalTol = 1e-13;
  constexpr double kWTol = 1e-14;
  for (int seed = 0; seed < 200; ++seed) {
    Random rng(seed);
    const Eigen::Vector3d z = rng.UnitVector3();
    const Eigen::Vector3d w = z.cross(rng.UnitVector3()).normalized();
    const double theta = std::pow(10.0, rng.Uniform(-11.0, -6.0));
    const Eigen::Vector3d n = std::cos(theta) * z + std::sin(theta) * w;
    const PluckerLine a = PluckerLine::FromPointAndDirection(rng.UniformVector3(-3.0, 3.0), z);
    for (const double sign : {1.0, -1.0}) {
      CanonicalFrame f;
      ASSERT_TRUE(CanonicalFrameXSlitInfinite(a, sign * n, &f)) << "seed " << seed;
      const Eigen::Matrix3d& r = f.canonical_from_local.rotation;
      EXPECT_LE((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), kOrthonormalTol)
          << "seed " << seed << ", angle " << theta;
      EXPECT_LE(f.w, 0.0) << "seed " << seed;
      EXPECT_NEAR(std::abs(f.w), std::tan(theta), kWTol) << "seed " << seed;
    }
  }
}

// Regression (fuzz/classify_rays): two finite slits a short distance apart. pB - pA then carries round-off
// along slit A that is large relative to its length, and y = (pB - pA) / |pB - pA| was off orthogonal to
// z by ~1e-8.
TEST(CanonicalFrame, XSlitWithNearlyMeetingSlitsStaysOrthonormal) {
  constexpr double kOrthonormalTol = 1e-13;
  constexpr double kDistanceTol = 1e-12;
  for (int seed = 0; seed < 200; ++seed) {
    Random rng(seed);
    const Eigen::Vector3d da = rng.UnitVector3();
    const Eigen::Vector3d across = da.cross(rng.UnitVector3()).normalized();
    const Eigen::Vector3d db = (rng.UnitVector3().cross(across)).normalized();  // ⟂ the common perpendicular
    const double distance = std::pow(10.0, rng.Uniform(-7.5, -3.0));  // above the 1e-9 * scale "meet" cut
    const Eigen::Vector3d pa = rng.UniformVector3(-2.0, 2.0);
    const PluckerLine a = PluckerLine::FromPointAndDirection(pa + rng.Uniform(-3.0, 3.0) * da, da);
    const PluckerLine b = PluckerLine::FromPointAndDirection(pa + distance * across + rng.Uniform(-3.0, 3.0) * db, db);
    CanonicalFrame f;
    ASSERT_TRUE(CanonicalFrameXSlit(a, b, &f)) << "seed " << seed;
    const Eigen::Matrix3d& r = f.canonical_from_local.rotation;
    EXPECT_LE((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), kOrthonormalTol)
        << "seed " << seed << ", distance " << distance;
    EXPECT_NEAR(f.y, distance, kDistanceTol) << "seed " << seed;
  }
}

// Regression (tests/twoview/degenerate_catalogue_test.cc, scale 1e-9): the "slits meet" cut had an absolute
// length in it (1e-9 * (1 + |pA| + |pB|)), so an x-slit whose slits were 1e-9 apart was rejected and the
// classifier fell back to axial or non-central. The frame of a scaled x-slit is the scaled frame.
TEST(CanonicalFrame, XSlitFrameDoesNotDependOnTheUnitOfLength) {
  constexpr double kRelativeTol = 1e-12;
  const PluckerLine a =
      PluckerLine::FromPointAndDirection(Eigen::Vector3d(0.3, -0.2, 0.1), Eigen::Vector3d(0, 0.2, 1));
  const PluckerLine b =
      PluckerLine::FromPointAndDirection(Eigen::Vector3d(0.1, 0.9, 0.4), Eigen::Vector3d(1, 0.1, 0.5));
  CanonicalFrame unit;
  ASSERT_TRUE(CanonicalFrameXSlit(a, b, &unit));
  for (double scale : {1e-12, 1e-9, 1e-6, 1e6, 1e9}) {
    const PluckerLine sa(a.direction(), scale * a.moment()), sb(b.direction(), scale * b.moment());
    CanonicalFrame f;
    ASSERT_TRUE(CanonicalFrameXSlit(sa, sb, &f)) << "scale " << scale;
    EXPECT_NEAR(f.y / scale, unit.y, kRelativeTol * unit.y) << "scale " << scale;
    EXPECT_NEAR(f.w / scale, unit.w, kRelativeTol * std::abs(unit.w)) << "scale " << scale;
    EXPECT_LT((f.canonical_from_local.rotation - unit.canonical_from_local.rotation).norm(), kRelativeTol);
  }
}

TEST(CanonicalFrame, RejectsGeometryOfNoClass) {
  CanonicalFrame f;
  const PluckerLine a = PluckerLine::FromPointAndDirection(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0, 0, 1));
  const PluckerLine meets = PluckerLine::FromPointAndDirection(Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(1, 0, 0));
  const PluckerLine parallel = PluckerLine::FromPointAndDirection(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 1));
  EXPECT_FALSE(CanonicalFrameXSlit(a, meets, &f));
  EXPECT_FALSE(CanonicalFrameXSlit(a, parallel, &f));
  EXPECT_FALSE(CanonicalFrameXSlitInfinite(a, Eigen::Vector3d(1, 0, 0), &f));  // n ⟂ A: slits meet
  EXPECT_FALSE(CanonicalFrameAxialFinite(PluckerLine::AtInfinity(Eigen::Vector3d::UnitX()), &f));
  EXPECT_FALSE(CanonicalFrameCentralInfinite(Eigen::Vector3d::Zero(), &f));
  EXPECT_FALSE(CanonicalFrameCentralFinite(Eigen::Vector3d(NAN, 0, 0), &f));
}

}  // namespace
}  // namespace ncsfm
