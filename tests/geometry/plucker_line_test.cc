#include "ncsfm/geometry/plucker_line.h"

#include <cmath>

#include <gtest/gtest.h>

#include "ncsfm/geometry/skew.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

constexpr double kTol = 1e-12;

// One draw per statement: the order inside one expression is unspecified (GCC and clang differ).
PluckerLine RandomLine(Random* rng) {
  const Eigen::Vector3d direction = rng->UnitVector3();
  return PluckerLine::FromPointAndDirection(rng->NormalVector3(2.0), direction);
}

Rigid3d RandomPose(Random* rng, double translation_stddev) {
  const Eigen::Vector3d translation = rng->NormalVector3(translation_stddev);
  return Rigid3d(rng->UniformRotation(), translation);
}

// MATH.md §1: b = a x p for every point p on the line, and the Plücker constraint holds.
TEST(PluckerLine, SturmConventionAndConstraint) {
  Random rng(10);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d p = rng.NormalVector3(3.0), q = rng.NormalVector3(3.0);
    const PluckerLine l = PluckerLine::FromTwoPoints(p, q);
    EXPECT_LT((l.direction() - (q - p)).norm(), kTol);
    EXPECT_LT((l.moment() - (q - p).cross(p)).norm(), kTol * 10);
    EXPECT_LT((l.moment() + p.cross(q)).norm(), kTol * 10);            // b = -(p x q)
    EXPECT_LT((l.moment() - l.direction().cross(q)).norm(), kTol * 10);  // any point of the line
    EXPECT_LT(std::abs(l.PluckerResidual()), kTol * 100);
    // Plücker matrix A B^T - B A^T with A = (p, 1), B = (q, 1): entries (L41, L42, L43, L32, L13, L21).
    Eigen::Vector4d a4, b4;
    a4 << p, 1.0;
    b4 << q, 1.0;
    const Eigen::Matrix4d pm = a4 * b4.transpose() - b4 * a4.transpose();
    Vector6d from_matrix;
    from_matrix << pm(3, 0), pm(3, 1), pm(3, 2), pm(2, 1), pm(0, 2), pm(1, 0);
    EXPECT_LT((from_matrix - l.coordinates()).norm(), kTol * 100);
  }
}

TEST(PluckerLine, ClosestPointToOrigin) {
  Random rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    const PluckerLine l = RandomLine(&rng);
    const Eigen::Vector3d p0 = l.ClosestPointToOrigin();
    EXPECT_LT(std::abs(p0.dot(l.direction())), kTol * 10);
    EXPECT_LT(l.DistanceToPoint(p0), kTol * 10);
    // Scaling the coordinates does not move the line.
    const PluckerLine scaled(3.7 * l.coordinates());
    EXPECT_LT((scaled.ClosestPointToOrigin() - p0).norm(), kTol * 10);
  }
}

// (a, b) -> (R a, R b - [t]x R a) equals T6 L and equals rebuilding the line from moved points.
TEST(PluckerLine, TransformMatchesMovedPoints) {
  Random rng(12);
  for (int trial = 0; trial < 200; ++trial) {
    const Rigid3d b_from_a = RandomPose(&rng, 2.0);
    const Eigen::Vector3d p = rng.NormalVector3(), q = rng.NormalVector3();
    const PluckerLine l = PluckerLine::FromTwoPoints(p, q);
    const PluckerLine moved = l.Transformed(b_from_a);
    const PluckerLine rebuilt = PluckerLine::FromTwoPoints(b_from_a * p, b_from_a * q);
    EXPECT_LT((moved.coordinates() - rebuilt.coordinates()).norm(), 1e-11);
    EXPECT_LT((LineTransformMatrix(b_from_a) * l.coordinates() - moved.coordinates()).norm(), 1e-11);
    // Composition and inversion of line transforms.
    const Rigid3d c_from_b = RandomPose(&rng, 1.0);
    EXPECT_LT((moved.Transformed(c_from_b).coordinates() - l.Transformed(c_from_b * b_from_a).coordinates()).norm(),
              1e-11);
    EXPECT_LT((moved.Transformed(b_from_a.Inverse()).coordinates() - l.coordinates()).norm(), 1e-11);
  }
}

// eq. 2: the product vanishes for meeting lines and equals det[A1 B1 A2 B2] for skew lines.
TEST(IntersectionProduct, ZeroForMeetingLinesAndDeterminantOtherwise) {
  Random rng(13);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d x = rng.NormalVector3(2.0);
    const PluckerLine l1 = PluckerLine::FromPointAndDirection(x, rng.UnitVector3());
    const PluckerLine l2 = PluckerLine::FromPointAndDirection(x, rng.UnitVector3());
    EXPECT_LT(std::abs(IntersectionProduct(l1, l2)), kTol * 10);
    EXPECT_LT(std::abs(l2.coordinates().dot(PluckerK() * l1.coordinates()) - IntersectionProduct(l1, l2)), kTol);
    const Eigen::Vector3d p1 = rng.NormalVector3(), q1 = rng.NormalVector3();
    const Eigen::Vector3d p2 = rng.NormalVector3(), q2 = rng.NormalVector3();
    Eigen::Matrix4d m;
    m.col(0) << p1, 1;
    m.col(1) << q1, 1;
    m.col(2) << p2, 1;
    m.col(3) << q2, 1;
    const double product =
        IntersectionProduct(PluckerLine::FromTwoPoints(p1, q1), PluckerLine::FromTwoPoints(p2, q2));
    EXPECT_NEAR(product, m.determinant(), 1e-10 * (1.0 + std::abs(product)));
    // Parallel lines meet at infinity: product zero.
    const Eigen::Vector3d d = rng.UnitVector3();
    EXPECT_LT(std::abs(IntersectionProduct(PluckerLine::FromPointAndDirection(p1, d),
                                           PluckerLine::FromPointAndDirection(p2, -2.0 * d))),
              kTol * 10);
  }
}

TEST(LineDistance, SkewParallelAndIdentical) {
  Random rng(14);
  for (int trial = 0; trial < 100; ++trial) {
    // Two lines with a known common perpendicular of length h.
    const Eigen::Matrix3d r = rng.UniformRotation();
    const double h = rng.Uniform(0.1, 3.0);
    const Eigen::Vector3d c = rng.NormalVector3();
    const Eigen::Vector3d foot1 = c, foot2 = c + h * r.col(2);
    const PluckerLine l1 = PluckerLine::FromPointAndDirection(foot1 + 0.7 * r.col(0), r.col(0));
    const Eigen::Vector3d d2 = std::cos(0.9) * r.col(0) + std::sin(0.9) * r.col(1);
    const PluckerLine l2 = PluckerLine::FromPointAndDirection(foot2 - 1.3 * d2, d2);
    Eigen::Vector3d p1, p2;
    ASSERT_TRUE(ClosestPointsBetweenLines(l1, l2, &p1, &p2));
    EXPECT_LT((p1 - foot1).norm(), 1e-10);
    EXPECT_LT((p2 - foot2).norm(), 1e-10);
    EXPECT_NEAR(DistanceBetweenLines(l1, l2), h, 1e-10);
    // Parallel: distance h as well.
    const PluckerLine l3 = PluckerLine::FromPointAndDirection(foot2 + 5.0 * r.col(0), -r.col(0));
    EXPECT_NEAR(DistanceBetweenLines(l1, l3), h, 1e-10);
    // Identical line, other parametrisation: distance 0.
    const PluckerLine l4 = PluckerLine::FromPointAndDirection(foot1 - 2.0 * r.col(0), 3.0 * r.col(0));
    EXPECT_NEAR(DistanceBetweenLines(l1, l4), 0.0, 1e-10);
    EXPECT_NEAR(l1.DistanceToPoint(foot2), h, 1e-10);
  }
  EXPECT_FALSE(std::isfinite(DistanceBetweenLines(PluckerLine::AtInfinity(Eigen::Vector3d::UnitX()),
                                                  PluckerLine::FromPointAndDirection(Eigen::Vector3d::Zero(),
                                                                                     Eigen::Vector3d::UnitX()))));
}

TEST(PluckerLine, NormalizedKeepsOrientation) {
  const PluckerLine l = PluckerLine::FromPointAndDirection(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0, -4));
  const PluckerLine n = l.Normalized();
  EXPECT_NEAR(n.direction().norm(), 1.0, kTol);
  EXPECT_GT(n.direction().dot(l.direction()), 0.0);
  const PluckerLine inf = PluckerLine::AtInfinity(Eigen::Vector3d(0, 3, 4)).Normalized();
  EXPECT_TRUE(inf.IsAtInfinity());
  EXPECT_NEAR(inf.moment().norm(), 1.0, kTol);
}

}  // namespace
}  // namespace ncsfm
