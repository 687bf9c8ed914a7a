#include "ncsfm/classify/classify_rays.h"

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ncsfm/testing/sanitizers.h"
#include "ncsfm/testing/synthetic_scene.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

using ::testing::HasSubstr;

constexpr int kTrials = 1000;
constexpr double kMinSuccessRate = 0.99;
constexpr double kReducedFormTol = 1e-10;
constexpr double kInvarianceTol = 1e-9;

std::string ClassTestName(CameraClass c) {
  std::string name = CameraClassName(c);
  for (char& ch : name) {
    if (ch == '-') ch = '_';
  }
  return name;
}

// The rays seen after moving the scene by `motion` and scaling it by `scale` about the origin:
// x -> scale * (R x) + t.
std::vector<Ray> MoveAndScale(const std::vector<Ray>& rays, const Rigid3d& motion, double scale) {
  std::vector<Ray> out;
  out.reserve(rays.size());
  for (const Ray& r : rays) {
    out.emplace_back(scale * (motion.rotation * r.origin) + motion.translation, motion.rotation * r.direction);
  }
  return out;
}

// A line through a random point (N(0, I)) with a uniform direction. One draw per statement: the order of
// draws inside one expression is unspecified (GCC and clang differ).
PluckerLine LineThroughRandomPoint(Random* rng) {
  const Eigen::Vector3d direction = rng->UnitVector3();
  return PluckerLine::FromPointAndDirection(rng->NormalVector3(), direction);
}

// A random rigid motion and a scale in [1e-3, 1e3], with |t| independently in [1e-3, 1e3].
void RandomMotionAndScale(Random* rng, Rigid3d* motion, double* scale) {
  *scale = std::pow(10.0, rng->Uniform(-3.0, 3.0));
  motion->rotation = rng->UniformRotation();
  const double length = std::pow(10.0, rng->Uniform(-3.0, 3.0));
  motion->translation = rng->UnitVector3() * length;
}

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

SyntheticScene Scene(CameraClass c, double noise_rad, uint64_t seed, int num_rays = 100) {
  SyntheticSceneOptions options;
  options.camera_class = c;
  options.num_correspondences = num_rays;
  options.noise_rad = noise_rad;
  options.random_local_frames = true;
  options.seed = seed;
  return MakeSyntheticScene(options);
}

struct RateCase {
  CameraClass camera_class;
  double noise_rad;
};

class ClassifyRaysRateTest : public ::testing::TestWithParam<RateCase> {};

// Rays of every class, moved and scaled at random, are classified correctly in >= 99% of the trials.
TEST_P(ClassifyRaysRateTest, ClassifiesMovedAndScaledScenes) {
  NCSFM_SKIP_STATISTICAL_TEST_UNDER_SANITIZERS();
  const RateCase& param = GetParam();
  const ClassifyOptions options;
  Random rng(17);
  int correct = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const SyntheticScene scene = Scene(param.camera_class, param.noise_rad, 1000 + trial);
    Rigid3d motion;
    double scale;
    RandomMotionAndScale(&rng, &motion, &scale);
    RayClassification result;
    const Status status = ClassifyRays(MoveAndScale(scene.rays1, motion, scale), options, &result);
    if (status.ok() && result.camera_class == param.camera_class) ++correct;
  }
  const double rate = static_cast<double>(correct) / kTrials;
  std::cout << CameraClassName(param.camera_class) << " noise " << param.noise_rad << ": " << correct << " / "
            << kTrials << " correct\n";
  EXPECT_GE(rate, kMinSuccessRate);
}

std::vector<RateCase> AllRateCases() {
  std::vector<RateCase> cases;
  for (double noise : {0.0, 1e-3}) {
    for (CameraClass c : kAllCameraClasses) cases.push_back({c, noise});
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(AllClasses, ClassifyRaysRateTest, ::testing::ValuesIn(AllRateCases()),
                         [](const ::testing::TestParamInfo<RateCase>& info) {
                           return ClassTestName(info.param.camera_class) +
                                  (info.param.noise_rad > 0 ? "_noisy" : "_noiseless");
                         });

// Null-space dimension of each class's rays (MATH.md §7).
int ExpectedNullSpaceDimension(CameraClass c) {
  switch (c) {
    case CameraClass::kCentralFinite:
    case CameraClass::kCentralInfinite: return 3;
    case CameraClass::kXSlitFiniteFinite:
    case CameraClass::kXSlitFiniteInfinite: return 2;
    case CameraClass::kAxialFinite:
    case CameraClass::kAxialInfinite: return 1;
    case CameraClass::kNonCentral: return 0;
  }
  return -1;
}

class ClassifyRaysClassTest : public ::testing::TestWithParam<CameraClass> {};

// Noiseless rays: the fitted geometry's canonical frame puts every ray in the class's reduced form, with
// the generator's W and Y, and the singular values show the null space clearly.
TEST_P(ClassifyRaysClassTest, CanonicalFramePutsRaysInReducedForm) {
  const CameraClass c = GetParam();
  const int k = ExpectedNullSpaceDimension(c);
  for (int trial = 0; trial < 200; ++trial) {
    const SyntheticScene scene = Scene(c, 0.0, 5000 + trial);
    RayClassification result;
    ASSERT_TRUE(ClassifyRays(scene.Lines1(), ClassifyOptions(), &result).ok());
    ASSERT_EQ(result.camera_class, c) << result.description;
    EXPECT_EQ(result.frame.camera_class, c);
    EXPECT_EQ(result.null_space_dimension, k);
    if (k > 0) {
      EXPECT_LT(result.singular_values(k - 1), 1e-12);
    }
    EXPECT_GT(result.singular_values(k), 0.03);
    EXPECT_LT(result.fit_residual, 1e-12);
    EXPECT_NEAR(result.frame.canonical_from_local.rotation.determinant(), 1.0, 1e-12);
    if (c == CameraClass::kXSlitFiniteFinite) {
      EXPECT_NEAR(result.frame.y, scene.camera.Y(), kReducedFormTol);
      EXPECT_NEAR(result.frame.w, scene.camera.W(), kReducedFormTol * (1.0 + std::abs(scene.camera.W())));
    }
    if (c == CameraClass::kXSlitFiniteInfinite) {
      // Only |W| is intrinsic; canonical_frame.h's convention gives W <= 0.
      EXPECT_NEAR(result.frame.w, -std::abs(scene.camera.W()), kReducedFormTol * (1.0 + std::abs(scene.camera.W())));
    }
    double worst = 0.0;
    for (const Ray& ray : scene.rays1) {
      const PluckerLine canonical = ray.ToPlucker().Transformed(result.frame.canonical_from_local).Normalized();
      worst = std::max(worst, ReducedFormResidual(result.frame, canonical));
    }
    EXPECT_LT(worst, kReducedFormTol) << "trial " << trial;
  }
}

// Moving and scaling the rays leaves the classification, its singular values and residuals unchanged,
// and moves the fitted geometry with them.
TEST_P(ClassifyRaysClassTest, InvariantToMotionAndScale) {
  const CameraClass c = GetParam();
  Random rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const SyntheticScene scene = Scene(c, 1e-3, 7000 + trial);
    Rigid3d motion;
    double scale;
    RandomMotionAndScale(&rng, &motion, &scale);
    RayClassification a, b;
    ASSERT_TRUE(ClassifyRays(scene.rays1, ClassifyOptions(), &a).ok());
    ASSERT_TRUE(ClassifyRays(MoveAndScale(scene.rays1, motion, scale), ClassifyOptions(), &b).ok());
    ASSERT_EQ(a.camera_class, b.camera_class);
    EXPECT_EQ(a.null_space_dimension, b.null_space_dimension);
    EXPECT_LT((a.singular_values - b.singular_values).norm(), kInvarianceTol);
    EXPECT_NEAR(a.fit_residual, b.fit_residual, kInvarianceTol);
    // Rays through one point have no length of their own; their length scale is not used (header).
    if (c != CameraClass::kCentralFinite) {
      EXPECT_NEAR(b.length_scale, scale * a.length_scale, kInvarianceTol * b.length_scale);
    }
    const double size = scale * (1.0 + a.data_centre.norm()) + motion.translation.norm();
    Eigen::Vector3d centre_error = b.data_centre - (scale * (motion.rotation * a.data_centre) + motion.translation);
    if (c == CameraClass::kCentralInfinite) {
      centre_error -= centre_error.dot(b.frame.direction) * b.frame.direction;  // free along parallel rays
    }
    EXPECT_LT(centre_error.norm(), kInvarianceTol * size);
    EXPECT_NEAR(b.frame.y, scale * a.frame.y, kInvarianceTol * scale * (1.0 + a.frame.y));
    if (c == CameraClass::kXSlitFiniteInfinite) {
      EXPECT_NEAR(b.frame.w, a.frame.w, kInvarianceTol * (1.0 + std::abs(a.frame.w)));  // an angle
    } else {
      EXPECT_NEAR(b.frame.w, scale * a.frame.w, kInvarianceTol * scale * (1.0 + std::abs(a.frame.w)));
    }
    if (c == CameraClass::kCentralFinite) {
      EXPECT_LT((b.frame.centre - (scale * (motion.rotation * a.frame.centre) + motion.translation)).norm(),
                kInvarianceTol * size);
    }
  }
}

// The Ray overload sees only the lines: moving each origin along its ray changes nothing.
TEST_P(ClassifyRaysClassTest, RayOverloadMatchesPluckerLines) {
  const SyntheticScene scene = Scene(GetParam(), 1e-3, 42);
  std::vector<Ray> shifted = scene.rays1;
  for (size_t i = 0; i < shifted.size(); ++i) shifted[i].origin += (0.5 + 0.01 * i) * shifted[i].direction;
  RayClassification from_rays, from_lines;
  ASSERT_TRUE(ClassifyRays(shifted, ClassifyOptions(), &from_rays).ok());
  ASSERT_TRUE(ClassifyRays(scene.Lines1(), ClassifyOptions(), &from_lines).ok());
  EXPECT_EQ(from_rays.camera_class, GetParam());
  EXPECT_EQ(from_lines.camera_class, GetParam());
  EXPECT_LT((from_rays.singular_values - from_lines.singular_values).norm(), 1e-12);
}

// Regression (fuzz/classify_rays): (s a, s b) is the same line for every s > 0, so the result must not depend
// on s. Lines scaled by 1e160 (|a| overflows) were "all one line" (degenerate), lines scaled by 1e-160
// (|a| underflows) violated "the Plücker constraint", and by 1e-200 they had "a zero direction".
TEST_P(ClassifyRaysClassTest, LinesOfAnyScaleGiveTheSameResult) {
  const SyntheticScene scene = Scene(GetParam(), 1e-3, 43);
  RayClassification reference;
  ASSERT_TRUE(ClassifyRays(scene.Lines1(), ClassifyOptions(), &reference).ok());
  ASSERT_EQ(reference.camera_class, GetParam()) << reference.description;
  for (const double s : {1e-300, 1e-200, 1e-160, 1e-8, 3.0, 1e8, 1e160, 1e250, 1e300, std::ldexp(1.0, -1000),
                         std::ldexp(1.0, 1000)}) {
    std::vector<PluckerLine> scaled;
    for (const PluckerLine& line : scene.Lines1()) scaled.emplace_back(s * line.direction(), s * line.moment());
    RayClassification result;
    const Status status = ClassifyRays(scaled, ClassifyOptions(), &result);
    ASSERT_TRUE(status.ok()) << "scale " << s << ": " << status.ToString();
    EXPECT_EQ(result.camera_class, reference.camera_class) << "scale " << s << ": " << result.description;
    EXPECT_LT((result.singular_values - reference.singular_values).norm(), kInvarianceTol) << "scale " << s;
    EXPECT_NEAR(result.fit_residual, reference.fit_residual, kInvarianceTol) << "scale " << s;
  }
}

INSTANTIATE_TEST_SUITE_P(AllClasses, ClassifyRaysClassTest, ::testing::ValuesIn(kAllCameraClasses),
                         [](const ::testing::TestParamInfo<CameraClass>& info) { return ClassTestName(info.param); });

// A 4-camera rig with centres on a line except for a zig-zag offset of +-eps (so that no line fits
// better): axial well below the tolerance, non-central well above it.
TEST(ClassifyRays, NearlyCollinearRigFollowsTheTolerance) {
  const ClassifyOptions options;
  Random rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d r = rng.UniformRotation();
    const Eigen::Vector3d along = r.col(0), across = r.col(1), origin = rng.NormalVector3(1.0);
    const double positions[4] = {-0.6, -0.2, 0.2, 0.6}, signs[4] = {1.0, -1.0, -1.0, 1.0};
    for (double factor : {1.0 / 30.0, 30.0}) {
      const double eps = factor * options.tolerance;
      SyntheticCamera camera;
      camera.camera_class = CameraClass::kNonCentral;
      for (int j = 0; j < 4; ++j) camera.rig_centres.push_back(origin + positions[j] * along + signs[j] * eps * across);
      SyntheticSceneOptions scene_options;
      scene_options.num_correspondences = 100;
      scene_options.seed = 300 + trial;
      const SyntheticScene scene = MakeSyntheticScene(scene_options, camera);
      RayClassification result;
      ASSERT_TRUE(ClassifyRays(scene.rays1, options, &result).ok());
      const double axial_residual = result.class_residuals[static_cast<int>(CameraClass::kAxialFinite)];
      if (factor < 1.0) {
        EXPECT_EQ(result.camera_class, CameraClass::kAxialFinite) << "eps " << eps << ": " << result.description;
        EXPECT_LT(axial_residual, options.tolerance / 5.0);
        // The fitted axis is the rig's line.
        EXPECT_LT(result.frame.axis.direction().normalized().cross(along).norm(), 0.1);
      } else {
        EXPECT_EQ(result.camera_class, CameraClass::kNonCentral) << "eps " << eps << ": " << result.description;
        if (!std::isnan(axial_residual)) {
          EXPECT_GT(axial_residual, 5.0 * options.tolerance);
        }
      }
    }
  }
}

// With a length scale (here the scene depth) the tolerance is an angle seen from the scene: an axial
// camera whose axis segment subtends much less than the tolerance is central, a longer one is axial.
TEST(ClassifyRays, LengthScaleMakesSmallAxialCamerasCentral) {
  for (double half_length : {1e-4, 0.5}) {
    SyntheticCamera camera;
    camera.camera_class = CameraClass::kAxialFinite;
    camera.axis_half_length = half_length;
    SyntheticSceneOptions scene_options;
    scene_options.num_correspondences = 100;
    scene_options.random_local_frames = true;
    scene_options.seed = 9;
    const SyntheticScene scene = MakeSyntheticScene(scene_options, camera);
    ClassifyOptions options;
    RayClassification result;
    ASSERT_TRUE(ClassifyRays(scene.rays1, options, &result).ok());
    EXPECT_EQ(result.camera_class, CameraClass::kAxialFinite);  // scale-invariant: any segment is axial
    options.length_scale = 6.5;                                 // mean scene depth
    ASSERT_TRUE(ClassifyRays(scene.rays1, options, &result).ok());
    EXPECT_EQ(result.camera_class, half_length < 1e-2 ? CameraClass::kCentralFinite : CameraClass::kAxialFinite)
        << "half length " << half_length << ": " << result.description;
    EXPECT_EQ(result.length_scale, 6.5);
  }
}

// Rays of a general linear camera (Yu & McMillan 2004) in two-plane form: the ray from (u, v, 0) towards
// (s, t, 1) with (s, t) = M (u, v) + c, its direction turned by N(0, noise_rad^2) per axis about (u, v, 0)
// (which takes it off the class), moved by a random rigid motion.
std::vector<Ray> GlcRays(const Eigen::Matrix2d& m, const Eigen::Vector2d& c, double noise_rad, Random* rng) {
  const Eigen::Vector3d translation = rng->NormalVector3(1.0);
  const Rigid3d motion(rng->UniformRotation(), translation);
  std::vector<Ray> rays;
  for (int i = 0; i < 100; ++i) {
    const double v_coord = rng->Uniform(-1.0, 1.0);
    const Eigen::Vector2d uv(rng->Uniform(-1.0, 1.0), v_coord);
    const Eigen::Vector2d st = m * uv + c;
    const Eigen::Vector3d origin(uv.x(), uv.y(), 0.0);
    const Eigen::Vector3d d = (Eigen::Vector3d(st.x(), st.y(), 1.0) - origin).normalized();
    const Eigen::Vector3d u = d.unitOrthogonal(), v = d.cross(u);
    const double gv = rng->Normal();
    const double gu = rng->Normal();
    const Eigen::Vector3d noisy = d + noise_rad * (gu * u + gv * v);
    rays.push_back(Ray(origin, noisy).Transformed(motion));
  }
  return rays;
}

// The GLC types map to Sturm's classes as in MATH.md §7's table, also with 1e-3 rad of off-class noise;
// the parabolic congruences (pencil, twisted orthographic) and the bilinear camera come from a 2-D null
// space.
TEST(ClassifyRays, GeneralLinearCameras) {
  Random rng(23);
  Eigen::Matrix2d p;
  p << 1.0, 0.4, -0.3, 1.2;  // a change of basis, so that M is not diagonal
  const Eigen::Matrix2d pi = p.inverse();
  auto similar = [&](double a, double b, double c, double d) {
    Eigen::Matrix2d j;
    j << a, b, c, d;
    return Eigen::Matrix2d(p * j * pi);
  };
  struct Case {
    const char* name;
    Eigen::Matrix2d m;
    CameraClass expected;
    int null_space_dimension;
  };
  const Case cases[] = {
      {"pinhole", similar(0.4, 0, 0, 0.4), CameraClass::kCentralFinite, 3},
      {"orthographic", similar(1, 0, 0, 1), CameraClass::kCentralInfinite, 3},
      {"xslit", similar(0.3, 0, 0, -0.5), CameraClass::kXSlitFiniteFinite, 2},
      {"pushbroom", similar(1, 0, 0, 0.3), CameraClass::kXSlitFiniteInfinite, 2},
      {"pencil", similar(0.4, 1, 0, 0.4), CameraClass::kAxialFinite, 2},
      {"twisted orthographic", similar(1, 0.7, 0, 1), CameraClass::kAxialInfinite, 2},
      {"bilinear", similar(0.3, -0.6, 0.6, 0.3), CameraClass::kNonCentral, 2},
  };
  for (double noise : {0.0, 1e-3}) {
    for (const Case& c : cases) {
      // Off-class noise moves rays through one point off it; without a length scale that is non-central.
      ClassifyOptions options;
      if (c.expected == CameraClass::kCentralFinite && noise > 0) options.length_scale = 1.0;
      for (int trial = 0; trial < 20; ++trial) {
        const double offset_y = rng.Uniform(-0.5, 0.5);
        const Eigen::Vector2d offset(rng.Uniform(-0.5, 0.5), offset_y);
        RayClassification result;
        ASSERT_TRUE(ClassifyRays(GlcRays(c.m, offset, noise, &rng), options, &result).ok()) << c.name;
        EXPECT_EQ(result.camera_class, c.expected) << c.name << " noise " << noise << ": " << result.description;
        EXPECT_EQ(result.null_space_dimension, c.null_space_dimension) << c.name << " noise " << noise;
      }
    }
  }
  // Without a length scale, noisy rays near one point are a (tiny) rig: scale invariance leaves nothing
  // to call the miss small against.
  for (int trial = 0; trial < 20; ++trial) {
    RayClassification result;
    ASSERT_TRUE(ClassifyRays(GlcRays(cases[0].m, Eigen::Vector2d::Zero(), 1e-3, &rng), ClassifyOptions(), &result).ok());
    EXPECT_EQ(result.camera_class, CameraClass::kNonCentral) << result.description;
  }
  // EPI: all rays in the plane y = 0.
  std::vector<PluckerLine> epi;
  for (int i = 0; i < 50; ++i) {
    const double u = rng.Uniform(-1, 1), s = rng.Uniform(-1, 1);
    epi.push_back(PluckerLine::FromTwoPoints(Eigen::Vector3d(u, 0, 0), Eigen::Vector3d(s, 0, 1)));
  }
  RayClassification result;
  const Status status = ClassifyRays(epi, ClassifyOptions(), &result);
  EXPECT_EQ(status.code(), StatusCode::kDegenerate);
  EXPECT_THAT(status.message(), HasSubstr("EPI-like"));
}

// ---- Degenerate and invalid input.

std::vector<PluckerLine> RandomRaysThrough(const Eigen::Vector3d& point, int n, Random* rng) {
  std::vector<PluckerLine> rays;
  for (int i = 0; i < n; ++i) rays.push_back(PluckerLine::FromPointAndDirection(point, rng->UnitVector3()));
  return rays;
}

// n random lines of the plane through `point` spanned by u, v (through the point if `through`).
std::vector<PluckerLine> RandomRaysInPlane(const Eigen::Vector3d& point, const Eigen::Vector3d& u,
                                           const Eigen::Vector3d& v, bool through, int n, Random* rng) {
  std::vector<PluckerLine> rays;
  for (int i = 0; i < n; ++i) {
    const double phi = rng->Uniform(0.0, 2.0 * M_PI);
    Eigen::Vector3d q = point;
    if (!through) {
      const double b = rng->Normal();
      const double a = rng->Normal();
      q = point + a * u + b * v;
    }
    rays.push_back(PluckerLine::FromPointAndDirection(q, std::cos(phi) * u + std::sin(phi) * v));
  }
  return rays;
}

TEST(ClassifyRays, TooFewRaysAreUnderdetermined) {
  const std::vector<PluckerLine> lines = Scene(CameraClass::kNonCentral, 0.0, 1, 7).Lines1();
  RayClassification result;
  const Status status = ClassifyRays(lines, ClassifyOptions(), &result);
  EXPECT_EQ(status.code(), StatusCode::kUnderdetermined);
  EXPECT_THAT(status.message(), HasSubstr("too few rays: 7 given, at least 8"));
  EXPECT_EQ(result.num_rays, 7);
  EXPECT_EQ(result.description, status.message());
}

TEST(ClassifyRays, IdenticalRaysAreDegenerate) {
  const PluckerLine line = PluckerLine::FromPointAndDirection(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.3, -1, 2));
  std::vector<PluckerLine> lines;
  for (int i = 0; i < 20; ++i) lines.emplace_back((1.0 + i) * line.coordinates());  // same line, other scales
  RayClassification result;
  const Status status = ClassifyRays(lines, ClassifyOptions(), &result);
  EXPECT_EQ(status.code(), StatusCode::kDegenerate);
  EXPECT_THAT(status.message(), HasSubstr("are one line"));
  EXPECT_EQ(result.null_space_dimension, 5);
}

// Regression (fuzz/classify_rays): rays that are only two skew lines (any multiplicities) have a 4-D null
// space; the pencil of two arbitrary null vectors then gave an arbitrary class (axial, x-slit, or
// "two intersecting lines") instead of kDegenerate.
TEST(ClassifyRays, TwoSkewLinesAreDegenerate) {
  Random rng(11);
  int classified = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const PluckerLine l1 = LineThroughRandomPoint(&rng);
    PluckerLine l2 = LineThroughRandomPoint(&rng);
    while (std::abs(IntersectionProduct(l1, l2)) <= 1e-3) l2 = LineThroughRandomPoint(&rng);  // skew lines only
    const int copies1 = 1 + static_cast<int>(rng.UniformInt(12));
    std::vector<PluckerLine> lines;
    for (int i = 0; i < 13; ++i) {
      const double scale = std::pow(10.0, rng.Uniform(-3.0, 3.0));  // the same line at another scale
      lines.emplace_back(scale * (i < copies1 ? l1 : l2).coordinates());
    }
    RayClassification result;
    const Status status = ClassifyRays(lines, ClassifyOptions(), &result);
    if (status.ok()) ++classified;
    EXPECT_EQ(status.code(), StatusCode::kDegenerate) << "trial " << trial << ": " << result.description;
  }
  EXPECT_EQ(classified, 0);
}

// Regression (fuzz/classify_rays): a line through the origin to within a subnormal moment (b ~ 1e-317) was
// rejected as violating the Plücker constraint ("|a.b| / (|a||b|) = inf"): the relative test has no bits
// to work with there.
TEST(ClassifyRays, SubnormalMomentIsALineThroughTheOrigin) {
  std::vector<PluckerLine> lines = Scene(CameraClass::kCentralFinite, 0.0, 5, 20).Lines1();
  RayClassification reference;
  ASSERT_TRUE(ClassifyRays(lines, ClassifyOptions(), &reference).ok());
  // The fuzzer's line: the moment is (a x p) for a point p ~ 1e-319 from the origin, rounded to subnormals.
  lines.emplace_back(Eigen::Vector3d(-192, -128, -320), Eigen::Vector3d(-3.413527e-317, 5.120291e-317, 0));
  RayClassification result;
  const Status status = ClassifyRays(lines, ClassifyOptions(), &result);
  EXPECT_NE(status.code(), StatusCode::kInvalidArgument) << status.ToString();
  EXPECT_EQ(result.num_rays, 21);
}

TEST(ClassifyRays, CoplanarRaysAreDegenerate) {
  Random rng(4);
  const Eigen::Matrix3d r = rng.UniformRotation();
  const Eigen::Vector3d point = rng.NormalVector3(3.0);
  struct Case {
    std::vector<PluckerLine> lines;
    const char* message;
    int null_space_dimension;
  };
  std::vector<PluckerLine> parallel;
  for (int i = 0; i < 30; ++i) {
    parallel.push_back(PluckerLine::FromPointAndDirection(point + rng.Normal() * r.col(0), r.col(1)));
  }
  const Case cases[] = {
      {RandomRaysInPlane(point, r.col(0), r.col(1), false, 30, &rng), "EPI-like", 3},
      {RandomRaysInPlane(point, r.col(0), r.col(1), true, 30, &rng), "planar pencil", 4},
      {parallel, "are parallel", 4},
  };
  for (const Case& c : cases) {
    RayClassification result;
    const Status status = ClassifyRays(c.lines, ClassifyOptions(), &result);
    EXPECT_EQ(status.code(), StatusCode::kDegenerate);
    EXPECT_THAT(status.message(), HasSubstr("lie in one plane"));
    EXPECT_THAT(status.message(), HasSubstr(c.message));
    EXPECT_EQ(result.null_space_dimension, c.null_space_dimension);
  }
}

// Rays through one point P mixed with rays in one plane through P: they all meet every line of the
// pencil (P, plane), a 2-D null space inside the Klein quadric.
TEST(ClassifyRays, RaysMeetingTwoIntersectingLinesAreDegenerate) {
  Random rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix3d r = rng.UniformRotation();
    const Eigen::Vector3d point = rng.NormalVector3(2.0);
    std::vector<PluckerLine> lines = RandomRaysThrough(point, 20, &rng);
    const std::vector<PluckerLine> in_plane = RandomRaysInPlane(point, r.col(0), r.col(1), false, 20, &rng);
    lines.insert(lines.end(), in_plane.begin(), in_plane.end());
    RayClassification result;
    const Status status = ClassifyRays(lines, ClassifyOptions(), &result);
    EXPECT_EQ(status.code(), StatusCode::kDegenerate);
    EXPECT_THAT(status.message(), HasSubstr("two intersecting lines"));
    EXPECT_EQ(result.null_space_dimension, 2);
  }
}

TEST(ClassifyRays, InvalidRaysNameTheirIndex) {
  const std::vector<PluckerLine> good = Scene(CameraClass::kAxialFinite, 0.0, 2, 20).Lines1();
  struct Case {
    int index;
    PluckerLine line;
    const char* message;
  };
  const Eigen::Vector3d a(0.0, 0.0, 1.0), b(1.0, 0.0, 0.0);
  const Case cases[] = {
      {3, PluckerLine(Eigen::Vector3d(NAN, 0, 1), b), "ray 3 has a non-finite coordinate"},
      {4, PluckerLine(a, Eigen::Vector3d(INFINITY, 0, 0)), "ray 4 has a non-finite coordinate"},
      {7, PluckerLine(Eigen::Vector3d::Zero(), b), "ray 7 has a zero direction"},
      {8, PluckerLine(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), "ray 8 has a zero direction"},
      {2, PluckerLine(a, Eigen::Vector3d(0.0, 0.0, 1.0)), "ray 2 violates the Plücker constraint"},
  };
  for (const Case& c : cases) {
    std::vector<PluckerLine> lines = good;
    lines[c.index] = c.line;
    RayClassification result;
    const Status status = ClassifyRays(lines, ClassifyOptions(), &result);
    EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
    EXPECT_THAT(status.message(), HasSubstr(c.message));
  }
  // The Ray overload: a NaN origin and a zero direction.
  std::vector<Ray> rays = Scene(CameraClass::kAxialFinite, 0.0, 2, 20).rays1;
  rays[5].origin.x() = NAN;
  RayClassification result;
  EXPECT_THAT(ClassifyRays(rays, ClassifyOptions(), &result).message(), HasSubstr("ray 5 has a non-finite"));
  rays[5].origin.x() = 0.0;
  rays[6].direction.setZero();
  EXPECT_THAT(ClassifyRays(rays, ClassifyOptions(), &result).message(), HasSubstr("ray 6 has a zero direction"));
}

TEST(ClassifyRays, InvalidOptions) {
  const std::vector<PluckerLine> lines = Scene(CameraClass::kAxialFinite, 0.0, 2, 20).Lines1();
  std::string error;
  EXPECT_TRUE(ClassifyOptions().IsValid(&error));
  ClassifyOptions zero_tolerance, small_min, negative_length;
  zero_tolerance.tolerance = 0.0;
  small_min.min_num_rays = 5;
  negative_length.length_scale = -1.0;
  for (const ClassifyOptions& options : {zero_tolerance, small_min, negative_length}) {
    EXPECT_FALSE(options.IsValid(&error));
    RayClassification result;
    const Status status = ClassifyRays(lines, options, &result);
    EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
    EXPECT_THAT(status.message(), HasSubstr(error));
  }
}

}  // namespace
}  // namespace ncsfm
