#include "ncsfm/geometry/triangulation.h"

#include <cmath>

#include <gtest/gtest.h>

#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

TEST(TriangulateMidpoint, ExactOnMeetingRaysAndFlagsBehind) {
  Random rng(30);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d x = rng.NormalVector3(5.0);
    const Eigen::Vector3d o1 = rng.NormalVector3(), o2 = rng.NormalVector3();
    const Ray r1(o1, 2.0 * (x - o1)), r2(o2, 0.5 * (x - o2));
    TwoRayTriangulation t;
    ASSERT_TRUE(TriangulateMidpoint(r1, r2, &t));
    EXPECT_LT((t.point - x).norm(), 1e-9);
    EXPECT_NEAR(t.depth1, 0.5, 1e-9);
    EXPECT_NEAR(t.depth2, 2.0, 1e-9);
    EXPECT_LT(t.gap, 1e-9);
    EXPECT_TRUE(t.in_front());
    // The same lines with one direction reversed: the point is behind that ray.
    ASSERT_TRUE(TriangulateMidpoint(r1, Ray(o2, o2 - x), &t));
    EXPECT_FALSE(t.in_front());
    EXPECT_LT(t.depth2, 0.0);
  }
}

TEST(TriangulateMidpoint, SkewRaysGiveTheCommonPerpendicularMidpoint) {
  const Ray r1(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0));
  const Ray r2(Eigen::Vector3d(2, -1, 1), Eigen::Vector3d(0, 1, 0));
  TwoRayTriangulation t;
  ASSERT_TRUE(TriangulateMidpoint(r1, r2, &t));
  EXPECT_LT((t.point - Eigen::Vector3d(2, 0, 0.5)).norm(), 1e-14);
  EXPECT_NEAR(t.gap, 1.0, 1e-14);
}

TEST(TriangulateMidpoint, RejectsParallelAndInvalidRays) {
  TwoRayTriangulation t;
  EXPECT_FALSE(TriangulateMidpoint(Ray(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()),
                                   Ray(Eigen::Vector3d::UnitX(), -3.0 * Eigen::Vector3d::UnitZ()), &t));
  EXPECT_FALSE(TriangulateMidpoint(Ray(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()),
                                   Ray(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()), &t));
  EXPECT_FALSE(TriangulateMidpoint(Ray(Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d::UnitY()),
                                   Ray(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()), &t));
  // Every coordinate of either ray non-finite in turn (NaN, +inf, -inf): rejected, never a non-finite point.
  const Ray good1(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.1, 0.2, 1.0));
  const Ray good2(Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-0.2, 0.1, 1.0));
  ASSERT_TRUE(TriangulateMidpoint(good1, good2, &t));
  for (double bad : {NAN, INFINITY, -INFINITY}) {
    for (int which = 0; which < 12; ++which) {
      Ray r[2] = {good1, good2};
      Eigen::Vector3d& v = which % 6 < 3 ? r[which / 6].origin : r[which / 6].direction;
      v(which % 3) = bad;
      EXPECT_FALSE(TriangulateMidpoint(r[0], r[1], &t)) << "value " << bad << ", coordinate " << which;
    }
  }
}

TEST(TriangulateRays, ExactAndLeastSquares) {
  Random rng(31);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d x = rng.NormalVector3(5.0);
    std::vector<Ray> rays;
    for (int i = 0; i < 6; ++i) {
      const Eigen::Vector3d o = rng.NormalVector3(3.0);
      rays.emplace_back(o, x - o);
    }
    MultiRayTriangulation t;
    ASSERT_TRUE(TriangulateRays(rays, &t));
    EXPECT_LT((t.point - x).norm(), 1e-9);
    EXPECT_LT(t.rms_distance, 1e-9);
    EXPECT_EQ(t.num_behind, 0);
    for (double d : t.depths) EXPECT_NEAR(d, 1.0, 1e-9);
    rays[2].direction = -rays[2].direction;
    ASSERT_TRUE(TriangulateRays(rays, &t));
    EXPECT_EQ(t.num_behind, 1);
    // Noisy rays (1e-3 rad): the estimate stays near the point and the residual is reported.
    for (Ray& r : rays) r.direction = (r.direction.normalized() + rng.NormalVector3(1e-3)).normalized();
    ASSERT_TRUE(TriangulateRays(rays, &t));
    EXPECT_LT((t.point - x).norm(), 0.02 * (1.0 + x.squaredNorm()));
    EXPECT_GT(t.rms_distance, 0.0);
  }
  MultiRayTriangulation t;
  EXPECT_FALSE(TriangulateRays({Ray(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ())}, &t));
  EXPECT_FALSE(TriangulateRays({Ray(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()),
                                Ray(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()),
                                Ray(Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ())},
                               &t));
}

}  // namespace
}  // namespace ncsfm
