#include "data_gen/spherical_mirror.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "ncsfm/classify/classify_rays.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/testing/sanitizers.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

constexpr int kTrials = 2000;
constexpr double kPointTol = 1e-9;        // m, mirror points recovered from forward rays
constexpr double kReflectionTol = 1e-12;  // law of reflection residuals (unit vectors)
constexpr double kAxisTol = 1e-12;        // ray-axis intersection product (unit directions)

// The law of reflection at m for light from `point` into `eye`: |w - reflected| with unit vectors
// and the residual of coplanarity with the normal.
double ReflectionResidual(const Eigen::Vector3d& eye, const SphereMirror& mirror, const Eigen::Vector3d& m,
                          const Eigen::Vector3d& point) {
  const Eigen::Vector3d n = (m - mirror.centre).normalized();
  const Eigen::Vector3d to_eye = (eye - m).normalized();
  const Eigen::Vector3d to_point = (point - m).normalized();
  const Eigen::Vector3d mirrored = 2.0 * to_eye.dot(n) * n - to_eye;
  return (mirrored - to_point).norm() + std::abs((m - mirror.centre).norm() - mirror.radius);
}

// A random mirror and an eye outside it.
void RandomGeometry(Random* rng, Eigen::Vector3d* eye, SphereMirror* mirror) {
  mirror->centre = rng->NormalVector3(0.5);
  mirror->radius = rng->Uniform(0.1, 0.5);
  const double eye_scale = rng->Uniform(1.5, 6.0);  // one draw per statement
  *eye = mirror->centre + rng->UnitVector3() * mirror->radius * eye_scale;
}

TEST(SphericalMirror, ForwardRaysAreRecoveredExactlyOnce) {
  Random rng(1);
  int checked = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    Eigen::Vector3d eye;
    SphereMirror mirror;
    RandomGeometry(&rng, &eye, &mirror);
    // An eye ray that hits the mirror: towards a random point of the visible cap.
    const Eigen::Vector3d towards = (mirror.centre - eye).normalized();
    const Eigen::Vector3d target = mirror.centre + mirror.radius * 0.999 *
                                                       (rng.UnitVector3() - 1.1 * towards).normalized();
    Ray reflected;
    if (!ReflectEyeRay(eye, target - eye, mirror, &reflected)) continue;
    const Eigen::Vector3d point = reflected.origin + rng.Uniform(0.5, 20.0) * reflected.direction;
    std::vector<Eigen::Vector3d> hits;
    ASSERT_EQ(ReflectionPoints(eye, mirror, point, &hits), 1) << "trial " << trial;
    EXPECT_LT((hits[0] - reflected.origin).norm(), kPointTol) << "trial " << trial;
    EXPECT_LT(ReflectionResidual(eye, mirror, hits[0], point), kReflectionTol) << "trial " << trial;
    ++checked;
  }
  EXPECT_GT(checked, kTrials / 2);
}

TEST(SphericalMirror, EveryVisiblePointHasOneReflectionObeyingTheLaw) {
  Random rng(2);
  int found = 0, shadowed = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    Eigen::Vector3d eye;
    SphereMirror mirror;
    RandomGeometry(&rng, &eye, &mirror);
    const double point_scale = rng.Uniform(1.05, 10.0);  // one draw per statement
    const Eigen::Vector3d point = mirror.centre + rng.UnitVector3() * point_scale * mirror.radius;
    std::vector<Eigen::Vector3d> hits;
    const int n = ReflectionPoints(eye, mirror, point, &hits);
    ASSERT_LE(n, 1) << "trial " << trial;
    if (n == 0) {
      ++shadowed;
      continue;
    }
    ++found;
    EXPECT_LT(ReflectionResidual(eye, mirror, hits[0], point), kReflectionTol) << "trial " << trial;
    // The eye sees the mirror point from outside, and the light leaves the mirror outwards.
    const Eigen::Vector3d n_out = (hits[0] - mirror.centre).normalized();
    EXPECT_GT(n_out.dot(eye - hits[0]), 0.0);
    EXPECT_GT(n_out.dot(point - hits[0]), 0.0);
  }
  // Points behind the mirror (as seen from the eye) are in its shadow; most are visible.
  EXPECT_GT(found, kTrials / 2);
  EXPECT_GT(shadowed, 0);
}

// Brute force over the WHOLE great circle of the mirror in the plane of the axis and the point (both
// sides of the axis, unlike the solver, which searches only the point's side): the number of
// visible mirror points where the reflected ray points at the point.
int BruteForceReflectionCount(const Eigen::Vector3d& eye, const SphereMirror& mirror, const Eigen::Vector3d& point) {
  constexpr int kSamples = 20000;
  const Eigen::Vector3d e_a = (eye - mirror.centre).normalized();
  const Eigen::Vector3d normal = e_a.cross(point - mirror.centre).normalized();
  const Eigen::Vector3d e_b = normal.cross(e_a);
  int count = 0;
  double previous = 0.0;
  bool previous_valid = false;
  for (int i = 0; i <= kSamples; ++i) {
    const double theta = 2.0 * M_PI * i / kSamples;
    const Eigen::Vector3d n = std::cos(theta) * e_a + std::sin(theta) * e_b;
    const Eigen::Vector3d m = mirror.centre + mirror.radius * n;
    const Eigen::Vector3d u = (eye - m).normalized();
    const bool visible = n.dot(eye - m) > 0.0;
    const Eigen::Vector3d w = 2.0 * u.dot(n) * n - u;
    const double f = w.cross(point - m).dot(normal);
    const bool valid = visible && w.dot(point - m) > 0.0;
    if (valid && previous_valid && (f <= 0.0) != (previous <= 0.0)) ++count;
    previous = f;
    previous_valid = valid;
  }
  return count;
}

TEST(SphericalMirror, NoReflectionIsMissedOnEitherSideOfTheAxis) {
  constexpr int kBruteForceTrials = testing_sanitizers::SanitizerTrials(300);
  Random rng(6);
  int seen = 0;
  for (int trial = 0; trial < kBruteForceTrials; ++trial) {
    Eigen::Vector3d eye;
    SphereMirror mirror;
    RandomGeometry(&rng, &eye, &mirror);
    const double point_scale = rng.Uniform(1.05, 10.0);  // one draw per statement
    const Eigen::Vector3d point = mirror.centre + rng.UnitVector3() * point_scale * mirror.radius;
    std::vector<Eigen::Vector3d> hits;
    const int n = ReflectionPoints(eye, mirror, point, &hits);
    EXPECT_EQ(n, BruteForceReflectionCount(eye, mirror, point)) << "trial " << trial;
    seen += n;
  }
  EXPECT_GT(seen, kBruteForceTrials / 2);
}

TEST(SphericalMirror, DegenerateInputsGiveNoReflection) {
  const SphereMirror mirror{Eigen::Vector3d::Zero(), 0.5};
  const Eigen::Vector3d eye(0.0, 0.0, -2.0);
  std::vector<Eigen::Vector3d> hits = {Eigen::Vector3d::Ones()};
  EXPECT_EQ(ReflectionPoints(eye, mirror, Eigen::Vector3d(0.1, 0.1, 0.1), &hits), 0);  // inside
  EXPECT_TRUE(hits.empty());
  EXPECT_EQ(ReflectionPoints(Eigen::Vector3d(0, 0, 0.2), mirror, Eigen::Vector3d(3, 0, 0), &hits), 0);  // eye inside
  EXPECT_EQ(ReflectionPoints(eye, mirror, Eigen::Vector3d(0.0, 0.0, 5.0), &hits), 0);   // on the axis, behind
  EXPECT_EQ(ReflectionPoints(eye, mirror, Eigen::Vector3d(0.01, 0.0, 5.0), &hits), 0);  // in the shadow
  EXPECT_EQ(ReflectionPoints(eye, mirror, Eigen::Vector3d(NAN, 0.0, 5.0), &hits), 0);
  EXPECT_EQ(ReflectionPoints(eye, SphereMirror{Eigen::Vector3d::Zero(), 0.0}, Eigen::Vector3d(3, 0, 0), &hits), 0);
  EXPECT_EQ(ReflectionPoints(eye, mirror, Eigen::Vector3d(3.0, 0.0, 0.0), &hits), 1);   // sideways: seen
  Ray r;
  EXPECT_FALSE(ReflectEyeRay(eye, Eigen::Vector3d(0.0, 0.0, -1.0), mirror, &r));  // looking away
  EXPECT_FALSE(ReflectEyeRay(eye, Eigen::Vector3d(1.0, 0.0, 0.1), mirror, &r));   // missing it
  EXPECT_FALSE(ReflectEyeRay(eye, Eigen::Vector3d::Zero(), mirror, &r));
  ASSERT_TRUE(ReflectEyeRay(eye, Eigen::Vector3d(0.0, 0.0, 1.0), mirror, &r));    // back along the axis
  EXPECT_LT((r.origin - Eigen::Vector3d(0.0, 0.0, -0.5)).norm(), kPointTol);
  EXPECT_LT((r.direction - Eigen::Vector3d(0.0, 0.0, -1.0)).norm(), kReflectionTol);
}

SphericalMirrorCamera OneMirrorCamera() {
  return SphericalMirrorCamera(CameraClass::kAxialFinite, Eigen::Vector3d(0.0, 0.0, -0.8),
                               {SphereMirror{Eigen::Vector3d::Zero(), 0.25}}, 0.05, Eigen::Vector3d::UnitX());
}

TEST(SphericalMirrorCamera, RaysMeetTheAxisAndPassThroughThePoint) {
  const SphericalMirrorCamera camera = OneMirrorCamera();
  const PluckerLine axis = PluckerLine::FromPointAndDirection(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  Random rng(3);
  std::vector<Ray> rays;
  for (int trial = 0; trial < kTrials; ++trial) {
    const double point_scale = rng.Uniform(4.0, 9.0);  // one draw per statement
    const Eigen::Vector3d point = rng.UnitVector3() * point_scale;
    Ray ray;
    if (!camera.RayThrough(point, nullptr, &rng, &ray)) continue;
    EXPECT_NEAR(std::abs(ray.origin.norm() - 0.25), 0.0, kPointTol);
    EXPECT_LT(PluckerLine::FromPointAndDirection(ray.origin, ray.direction).DistanceToPoint(point), kPointTol);
    EXPECT_LT(std::abs(IntersectionProduct(ray.ToPlucker(), axis)), kAxisTol);
    EXPECT_LT(ReflectionResidual(camera.eye(), camera.mirrors()[0], ray.origin, point), kReflectionTol);
    rays.push_back(ray);
  }
  ASSERT_GT(rays.size(), 100u);
  RayClassification c;
  ASSERT_TRUE(ClassifyRays(rays, ClassifyOptions(), &c).ok());
  EXPECT_EQ(c.camera_class, CameraClass::kAxialFinite) << c.description;
  // The detected axis is the z axis (the line through the eye and the mirror's centre).
  constexpr double kFittedAxisTol = 1e-6;
  EXPECT_LT(c.frame.axis.direction().normalized().cross(Eigen::Vector3d::UnitZ()).norm(), kFittedAxisTol);
  EXPECT_LT(c.frame.axis.DistanceToPoint(Eigen::Vector3d::Zero()), kFittedAxisTol);
}

TEST(SphericalMirrorCamera, TheEyeHidesWhatIsBehindIt) {
  const SphericalMirrorCamera camera = OneMirrorCamera();
  Random rng(4);
  // Slightly off the axis behind the eye: reflected near the mirror's apex, right through the eye.
  const Eigen::Vector3d behind(0.02, 0.0, -6.0);
  std::vector<Eigen::Vector3d> hits;
  ASSERT_EQ(ReflectionPoints(camera.eye(), camera.mirrors()[0], behind, &hits), 1);
  Ray ray;
  EXPECT_FALSE(camera.RayThrough(behind, nullptr, &rng, &ray));
  EXPECT_TRUE(camera.RayThrough(Eigen::Vector3d(2.0, 0.0, -6.0), nullptr, &rng, &ray));
}

TEST(SphericalMirrorCamera, TwoMirrorsAreNonCentralAndReuseKeepsTheMirror) {
  const std::vector<SphereMirror> mirrors = {{Eigen::Vector3d(-0.4, 0.0, 1.0), 0.2},
                                             {Eigen::Vector3d(0.4, 0.0, 1.0), 0.2}};
  const SphericalMirrorCamera camera(CameraClass::kNonCentral, Eigen::Vector3d::Zero(), mirrors, 0.05,
                                     Eigen::Vector3d::UnitY());
  Random rng(5);
  std::vector<Ray> rays;
  int per_mirror[2] = {0, 0};
  for (int trial = 0; trial < kTrials; ++trial) {
    const double point_scale = rng.Uniform(4.0, 9.0);  // one draw per statement
    const Eigen::Vector3d point = rng.UnitVector3() * point_scale;
    Ray ray;
    if (!camera.RayThrough(point, nullptr, &rng, &ray)) continue;
    const int k = (ray.origin - mirrors[0].centre).norm() < (ray.origin - mirrors[1].centre).norm() ? 0 : 1;
    ++per_mirror[k];
    EXPECT_LT(ReflectionResidual(camera.eye(), mirrors[k], ray.origin, point), kReflectionTol);
    // Its axis, through the eye and the mirror's centre, meets the ray.
    const PluckerLine axis = PluckerLine::FromTwoPoints(camera.eye(), mirrors[k].centre).Normalized();
    EXPECT_LT(std::abs(IntersectionProduct(ray.ToPlucker(), axis)), kAxisTol);
    // A slightly displaced point seen again through the same mirror.
    Ray again;
    if (camera.RayThrough(point + Eigen::Vector3d(0.01, 0.0, 0.0), &ray, &rng, &again)) {
      EXPECT_LT(std::abs((again.origin - mirrors[k].centre).norm() - mirrors[k].radius), kPointTol);
    }
    rays.push_back(ray);
  }
  EXPECT_GT(per_mirror[0], 100);
  EXPECT_GT(per_mirror[1], 100);
  RayClassification c;
  ASSERT_TRUE(ClassifyRays(rays, ClassifyOptions(), &c).ok());
  EXPECT_EQ(c.camera_class, CameraClass::kNonCentral) << c.description;
}

TEST(SphericalMirrorCamera, ParametersDescribeTheGeometry) {
  const std::vector<CameraParameter> p = OneMirrorCamera().Parameters();
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].name, "eye");
  EXPECT_EQ(p[0].value(0, 2), -0.8);
  EXPECT_EQ(p[1].name, "mirror_centres");
  EXPECT_EQ(p[1].shape, CameraParameter::Shape::kRows);
  EXPECT_EQ(p[2].value(0, 0), 0.25);
}

}  // namespace
}  // namespace ncsfm
