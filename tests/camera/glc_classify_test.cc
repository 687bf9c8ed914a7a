#include "ncsfm/camera/glc_classify.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "camera_test_util.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

constexpr int kTrialsPerType = 200;
constexpr double kClassTol = 1e-9;

Eigen::Vector4d Stuv(const Eigen::Vector3d& point, const Eigen::Vector3d& direction) {
  Eigen::Vector4d r;
  EXPECT_TRUE(GlcRayCoordinates(Ray(point, direction), &r));
  return r;
}

// Random draws: one per statement, since the order of evaluation inside one expression is unspecified (GCC
// and clang differ). Where a vector's coordinates are drawn last to first, that is the order these scenes were
// first drawn in.

// (x, y) uniform in [lo, hi]^2, y drawn first.
Eigen::Vector2d UniformXy(double lo, double hi, Random* rng) {
  const double y = rng->Uniform(lo, hi);
  return Eigen::Vector2d(rng->Uniform(lo, hi), y);
}

// A direction with |z| bounded away from 0 (rays must cross z = 0 and z = 1).
Eigen::Vector3d SteepDirection(Random* rng) {
  const Eigen::Vector2d xy = UniformXy(-1, 1, rng);
  return Eigen::Vector3d(xy.x(), xy.y(), 1.0);
}

Eigen::Vector3d HorizontalUnit(double angle) { return Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0); }

// Random 2x2 matrix with determinant bounded away from 0 (condition number <= 4).
Eigen::Matrix2d RandomBasis(Random* rng) {
  const double a = rng->Uniform(0, 2 * M_PI);
  Eigen::Matrix2d rot;
  rot << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  const double right_scale = rng->Uniform(0.5, 2.0);
  const double left_magnitude = rng->Uniform(0.5, 2.0);
  const double left_scale = left_magnitude * (rng->Uniform() < 0.5 ? -1 : 1);
  return rot * Eigen::Vector2d(1.0, left_scale).asDiagonal() * rot.transpose() *
         Eigen::Matrix2d(Eigen::Vector2d(1.0, right_scale).asDiagonal());
}

// (s, t) = M (u, v) + c over a random uv triangle (MATH.md §7 for the three new types).
GlcGenerators FromAffineMap(const Eigen::Matrix2d& jordan, Random* rng) {
  const Eigen::Matrix2d p = RandomBasis(rng);
  const Eigen::Matrix2d m = p * jordan * p.inverse();
  const Eigen::Vector2d c = UniformXy(-1, 1, rng);
  GlcGenerators g;
  Eigen::Vector2d uv[3];
  do {
    for (auto& x : uv) x = UniformXy(-2, 2, rng);
  } while (std::abs((uv[1] - uv[0]).x() * (uv[2] - uv[0]).y() - (uv[1] - uv[0]).y() * (uv[2] - uv[0]).x()) < 0.5);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d st = m * uv[i] + c;
    g[i] << st, uv[i];
  }
  return g;
}

double SignedAwayFromOne(Random* rng) {
  // An eigenvalue mu with |mu - 1| >= 0.3 (mu = 1 is the A = 0 family).
  const double mu = rng->Uniform(0.3, 2.0);
  return rng->Uniform() < 0.5 ? 1.0 - mu : 1.0 + mu;
}

// One random GLC of each type, from its geometric definition (the five classic types) or from a Jordan form.
GlcGenerators RandomGlc(GlcType type, Random* rng) {
  GlcGenerators g;
  switch (type) {
    case GlcType::kPinhole: {
      const double z = rng->Uniform() < 0.5 ? rng->Uniform(-3.0, -0.5) : rng->Uniform(1.5, 4.0);
      const Eigen::Vector2d xy = UniformXy(-1, 1, rng);
      const Eigen::Vector3d centre(xy.x(), xy.y(), z);
      for (auto& r : g) r = Stuv(centre, SteepDirection(rng));
      return g;
    }
    case GlcType::kOrthographic: {
      const Eigen::Vector3d d = SteepDirection(rng);
      for (auto& r : g) {
        const Eigen::Vector2d xy = UniformXy(-2, 2, rng);
        r = Stuv(Eigen::Vector3d(xy.x(), xy.y(), 0.0), d);
      }
      return g;
    }
    case GlcType::kXSlit: {
      // Two slits parallel to z = 0 at distinct depths, with directions at least ~17 degrees apart.
      const double z1 = rng->Uniform(-2, 2), sign = rng->Uniform() < 0.5 ? -1 : 1, z2 = z1 + sign * rng->Uniform(0.5, 2.0);
      const double a1 = rng->Uniform(0, M_PI);
      const double a2 = a1 + rng->Uniform(0.3, M_PI - 0.3);
      const Eigen::Vector2d xy1 = UniformXy(-1, 1, rng), xy2 = UniformXy(-1, 1, rng);
      const Eigen::Vector3d p1(xy1.x(), xy1.y(), z1), p2(xy2.x(), xy2.y(), z2);
      for (auto& r : g) {
        const Eigen::Vector3d a = p1 + rng->Uniform(-1, 1) * HorizontalUnit(a1);
        const Eigen::Vector3d b = p2 + rng->Uniform(-1, 1) * HorizontalUnit(a2);
        r = Stuv(a, b - a);
      }
      return g;
    }
    case GlcType::kPushbroom: {
      // Rays through a slit parallel to z = 0, each parallel to the plane with normal n (n not ⟂ the slit).
      const Eigen::Vector3d dl = HorizontalUnit(rng->Uniform(0, M_PI));
      const double pz = rng->Uniform(-2, 2);
      const Eigen::Vector2d pxy = UniformXy(-1, 1, rng);
      const Eigen::Vector3d p(pxy.x(), pxy.y(), pz);
      Eigen::Vector3d n;
      do {
        n = rng->UnitVector3();
      } while (std::abs(n.dot(dl)) < 0.3 || std::abs(n.z()) > 0.9);
      const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
      for (auto& r : g) {
        Eigen::Vector3d d;
        do {
          const double phi = rng->Uniform(0, 2 * M_PI);
          d = std::cos(phi) * e1 + std::sin(phi) * e2;
        } while (std::abs(d.z()) < 0.3);
        r = Stuv(p + rng->Uniform(-1, 1) * dl, d);
      }
      return g;
    }
    case GlcType::kEpi: {
      // Three rays in one plane (not horizontal).
      Eigen::Vector3d m;
      do {
        m = rng->UnitVector3();
      } while (std::abs(m.z()) > 0.8);
      const Eigen::Vector3d e1 = m.unitOrthogonal(), e2 = m.cross(e1);
      const double qz = rng->Uniform(-1, 1);
      const Eigen::Vector2d qxy = UniformXy(-1, 1, rng);
      const Eigen::Vector3d q(qxy.x(), qxy.y(), qz);
      for (auto& r : g) {
        Eigen::Vector3d d;
        do {
          const double phi = rng->Uniform(0, 2 * M_PI);
          d = std::cos(phi) * e1 + std::sin(phi) * e2;
        } while (std::abs(d.z()) < 0.3);
        const Eigen::Vector2d ab = UniformXy(-1, 1, rng);
        r = Stuv(q + ab.x() * e1 + ab.y() * e2, d);
      }
      return g;
    }
    case GlcType::kPencil: {  // one eigenvalue != 1 with a Jordan block
      Eigen::Matrix2d j;
      j << SignedAwayFromOne(rng), rng->Uniform(0.5, 2.0), 0.0, 0.0;
      j(1, 1) = j(0, 0);
      return FromAffineMap(j, rng);
    }
    case GlcType::kTwistedOrthographic: {  // eigenvalue 1 with a Jordan block
      Eigen::Matrix2d j;
      const double magnitude = rng->Uniform(0.5, 2.0);
      j << 1.0, magnitude * (rng->Uniform() < 0.5 ? -1 : 1), 0.0, 1.0;
      return FromAffineMap(j, rng);
    }
    case GlcType::kBilinear: {  // complex eigenvalues a +- ib
      const double a = rng->Uniform(-2, 2), b = rng->Uniform(0.3, 2.0);
      Eigen::Matrix2d j;
      j << a, -b, b, a;
      return FromAffineMap(j, rng);
    }
  }
  return g;
}

class GlcClassifyTest : public ::testing::TestWithParam<GlcType> {};

TEST_P(GlcClassifyTest, RandomTriplesAreClassifiedAsTable1AndRaysSatisfyTheirSturmClass) {
  Random rng(1000 + static_cast<int>(GetParam()));
  GlcOptions options;
  int classified = 0;
  double worst_residual = 0.0;
  for (int trial = 0; trial < kTrialsPerType; ++trial) {
    const GlcGenerators g = RandomGlc(GetParam(), &rng);
    GlcClassification c;
    std::string error;
    ASSERT_TRUE(ClassifyGlc(g, options, &c, &error)) << error;
    EXPECT_EQ(c.type, GetParam()) << "trial " << trial << ": A=" << c.characteristic.a << " B=" << c.characteristic.b
                                  << " C=" << c.characteristic.c << " disc=" << c.characteristic.discriminant
                                  << " scale=" << c.characteristic.scale;
    if (c.type != GetParam()) continue;
    ++classified;
    const std::optional<CameraClass> sturm = SturmClassOfGlcType(c.type);
    CanonicalFrame frame;
    if (!sturm) {
      EXPECT_FALSE(GlcCanonicalFrame(g, c, &frame, &error));
      EXPECT_NE(error.find("EPI"), std::string::npos) << error;
      continue;
    }
    ASSERT_TRUE(GlcCanonicalFrame(g, c, &frame, &error)) << error;
    EXPECT_EQ(frame.camera_class, *sturm);
    for (int k = 0; k < 30; ++k) {
      const Eigen::Vector2d uv = UniformXy(-1, 2, &rng);
      const Ray ray = GlcRayAt(g, uv.x(), uv.y());
      worst_residual = std::max(worst_residual, testing_util::ReducedFormResidual(frame, ray));
    }
  }
  EXPECT_EQ(classified, kTrialsPerType);
  EXPECT_LT(worst_residual, kClassTol);
}

INSTANTIATE_TEST_SUITE_P(AllTypes, GlcClassifyTest, ::testing::ValuesIn(kAllGlcTypes),
                         [](const auto& info) {
                           std::string name = GlcTypeName(info.param);
                           for (char& ch : name) if (ch == '-') ch = '_';
                           return name;
                         });

TEST(GlcClassify, SturmClassTable) {
  EXPECT_EQ(SturmClassOfGlcType(GlcType::kPinhole), CameraClass::kCentralFinite);
  EXPECT_EQ(SturmClassOfGlcType(GlcType::kOrthographic), CameraClass::kCentralInfinite);
  EXPECT_EQ(SturmClassOfGlcType(GlcType::kXSlit), CameraClass::kXSlitFiniteFinite);
  EXPECT_EQ(SturmClassOfGlcType(GlcType::kPushbroom), CameraClass::kXSlitFiniteInfinite);
  EXPECT_EQ(SturmClassOfGlcType(GlcType::kPencil), CameraClass::kAxialFinite);
  EXPECT_EQ(SturmClassOfGlcType(GlcType::kTwistedOrthographic), CameraClass::kAxialInfinite);
  EXPECT_EQ(SturmClassOfGlcType(GlcType::kBilinear), CameraClass::kNonCentral);
  EXPECT_EQ(SturmClassOfGlcType(GlcType::kEpi), std::nullopt);
}

TEST(GlcClassify, CharacteristicEquationMatchesEquation10) {
  // (s1, t1) = (0, 0) and the uv triangle (0,0), (1,0), (0,1): A = s2 t3 - s3 t2 - s2 - t3 + 1, B = s2 + t3 - 2,
  // C = 1, discriminant = (s2 - t3)^2 + 4 s3 t2.
  Random rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const double s2 = rng.Normal(), t2 = rng.Normal(), s3 = rng.Normal(), t3 = rng.Normal();
    const GlcGenerators g = {Eigen::Vector4d(0, 0, 0, 0), Eigen::Vector4d(s2, t2, 1, 0), Eigen::Vector4d(s3, t3, 0, 1)};
    const GlcCharacteristic c = GlcCharacteristicEquation(g);
    EXPECT_NEAR(c.a, s2 * t3 - s3 * t2 - s2 - t3 + 1, 1e-13);
    EXPECT_NEAR(c.b, s2 + t3 - 2, 1e-13);
    EXPECT_NEAR(c.c, 1.0, 1e-15);
    EXPECT_NEAR(c.discriminant, (s2 - t3) * (s2 - t3) + 4 * s3 * t2, 1e-12);
    // Invariance under 4-D translation.
    GlcGenerators moved = g;
    Eigen::Vector4d shift;
    for (int i = 3; i >= 0; --i) shift(i) = 3.0 * rng.Normal();
    for (auto& r : moved) r += shift;
    const GlcCharacteristic m = GlcCharacteristicEquation(moved);
    EXPECT_NEAR(m.a, c.a, 1e-12);
    EXPECT_NEAR(m.b, c.b, 1e-12);
    EXPECT_NEAR(m.c, c.c, 1e-12);
  }
}

TEST(GlcClassify, RootsAreTheDepthsOfTheLinesAllRaysMeet) {
  Random rng(12);
  const GlcGenerators g = RandomGlc(GlcType::kXSlit, &rng);
  GlcClassification c;
  std::string error;
  ASSERT_TRUE(ClassifyGlc(g, GlcOptions(), &c, &error));
  ASSERT_EQ(c.type, GlcType::kXSlit);
  ASSERT_EQ(c.line_depths.size(), 2u);
  CanonicalFrame frame;
  ASSERT_TRUE(GlcCanonicalFrame(g, c, &frame, &error));
  // The slits lie on z = lambda_k and every ray meets both.
  EXPECT_NEAR(frame.axis.PointAt(0.0).z(), c.line_depths[0], 1e-12);
  EXPECT_NEAR(frame.axis.direction().z(), 0.0, 1e-12);
  EXPECT_NEAR(frame.second_axis.PointAt(0.0).z(), c.line_depths[1], 1e-12);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector2d uv = UniformXy(-3, 3, &rng);
    const PluckerLine l = GlcRayAt(g, uv.x(), uv.y()).ToPlucker();
    EXPECT_LT(std::abs(IntersectionProduct(l, frame.axis)), 1e-12);
    EXPECT_LT(std::abs(IntersectionProduct(l, frame.second_axis)), 1e-12);
  }
}

TEST(GlcClassify, PinholeCentreIsRecovered) {
  const Eigen::Vector3d centre(0.3, -0.7, 2.5);
  const GlcGenerators g = {Stuv(centre, Eigen::Vector3d(0.1, 0.2, 1)), Stuv(centre, Eigen::Vector3d(-0.4, 0.3, 1)),
                           Stuv(centre, Eigen::Vector3d(0.2, -0.5, -1))};
  GlcClassification c;
  std::string error;
  ASSERT_TRUE(ClassifyGlc(g, GlcOptions(), &c, &error));
  ASSERT_EQ(c.type, GlcType::kPinhole);
  CanonicalFrame frame;
  ASSERT_TRUE(GlcCanonicalFrame(g, c, &frame, &error));
  EXPECT_LT((frame.centre - centre).norm(), 1e-12);
}

TEST(GlcClassify, EdgeParallelIsDefinedForEqualCoordinates) {
  // Orthographic with t1 = t2 and v1 = v2: the ratio form of eq. 9 would divide by zero.
  const Eigen::Vector2d c(0.5, -0.25);
  const Eigen::Vector2d uv[3] = {Eigen::Vector2d(0, 1), Eigen::Vector2d(2, 1), Eigen::Vector2d(1, 3)};
  GlcGenerators g;
  for (int i = 0; i < 3; ++i) g[i] << uv[i] + c, uv[i];
  EXPECT_TRUE(GlcEdgeParallel(g, 1e-9));
  GlcClassification result;
  std::string error;
  ASSERT_TRUE(ClassifyGlc(g, GlcOptions(), &result, &error));
  EXPECT_EQ(result.type, GlcType::kOrthographic);
  g[2](0) += 0.1;  // break one edge
  EXPECT_FALSE(GlcEdgeParallel(g, 1e-9));
}

TEST(GlcClassify, RejectsDependentOrNonFiniteGenerators) {
  GlcClassification c;
  std::string error;
  const Eigen::Vector4d a(0, 0, 0, 0), b(1, 2, 3, 4);
  EXPECT_FALSE(ClassifyGlc({a, b, 2.0 * b}, GlcOptions(), &c, &error));
  EXPECT_NE(error.find("affinely dependent"), std::string::npos) << error;
  EXPECT_FALSE(ClassifyGlc({a, b, Eigen::Vector4d(NAN, 0, 0, 0)}, GlcOptions(), &c, &error));
  EXPECT_NE(error.find("generators[2]"), std::string::npos) << error;
  GlcOptions bad;
  bad.relative_tolerance = -1;
  EXPECT_FALSE(ClassifyGlc({a, b, Eigen::Vector4d(0, 1, 0, 0)}, bad, &c, &error));
}

TEST(GlcClassify, RayCoordinatesRoundTrip) {
  const Ray ray(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.1, -0.2, 0.5));
  Eigen::Vector4d stuv;
  ASSERT_TRUE(GlcRayCoordinates(ray, &stuv));
  const Ray back = GlcRayAt({stuv, stuv + Eigen::Vector4d(1, 0, 0, 0), stuv + Eigen::Vector4d(0, 1, 0, 0)}, 1.0, 0.0);
  EXPECT_LT(back.ToPlucker().DistanceToPoint(ray.origin), 1e-14);
  EXPECT_LT(back.direction.cross(ray.direction.normalized()).norm(), 1e-15);
  EXPECT_FALSE(GlcRayCoordinates(Ray(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX()), &stuv));
}

}  // namespace
}  // namespace ncsfm
