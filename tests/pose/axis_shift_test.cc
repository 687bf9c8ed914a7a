#include "ncsfm/pose/axis_shift.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "ncsfm/pose/angular_error.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

// An axial camera with its axis on the z axis of both frames (canonical axial frames), moved by a rotation
// about the axis (optionally flipping it) and a shift along it: the coincident-axes pose of MATH.md §5.
struct Scene {
  Rigid3d truth;
  std::vector<Ray> rays1, rays2;
};

Scene CoincidentAxes(int n, bool flip, uint64_t seed) {
  Random rng(seed);
  Scene s;
  const double angle = rng.Uniform(0.3, 2.5);
  const double shift = rng.Uniform(0.3, 1.0);
  Eigen::Matrix3d r = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  if (flip) r = r * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  s.truth = Rigid3d(r, Eigen::Vector3d(0.0, 0.0, shift));
  while (static_cast<int>(s.rays1.size()) < n) {
    const Eigen::Vector3d direction = rng.UnitVector3();
    const double depth = rng.Uniform(3.0, 8.0);
    const Eigen::Vector3d point = direction * depth;
    const double z1 = rng.Uniform(-0.5, 0.5);
    const double z2 = rng.Uniform(-0.5, 0.5);
    const Eigen::Vector3d o1(0.0, 0.0, z1), o2(0.0, 0.0, z2);
    const Eigen::Vector3d point2 = s.truth * point;
    s.rays1.push_back(Ray{o1, (point - o1).normalized()});
    s.rays2.push_back(Ray{o2, (point2 - o2).normalized()});
  }
  return s;
}

double MaxAngularError(const Rigid3d& pose, const Scene& s) {
  double worst = 0.0;
  for (size_t i = 0; i < s.rays1.size(); ++i) worst = std::max(worst, AngularError(pose, s.rays1[i], s.rays2[i]));
  return worst;
}

// With the shift set to 0 (what the solvers return), some points fall behind a ray; the chosen shift puts all of
// them in front again, its interval contains the truth, and every angular error is then at round-off.
TEST(AxisShift, RecoversAShiftThatPutsEveryPointInFront) {
  for (int seed = 0; seed < 20; ++seed) {
    for (bool flip : {false, true}) {
      const Scene s = CoincidentAxes(60, flip, 100 + seed);
      Rigid3d zero = s.truth;
      zero.translation.z() = 0.0;
      AxisShiftChoice c;
      ASSERT_TRUE(ChooseShiftAlongAxis(zero, Eigen::Vector3d::UnitZ(), s.rays1, s.rays2, nullptr, &c));
      EXPECT_EQ(c.num_tested, 60);
      EXPECT_EQ(c.num_in_front, 60);
      const double truth_offset = s.truth.translation.z();
      EXPECT_LT(c.lower, truth_offset);
      EXPECT_GT(c.upper, truth_offset);
      EXPECT_GT(c.shift, c.lower);
      EXPECT_LT(c.shift, c.upper);
      Rigid3d chosen = zero;
      chosen.translation.z() += c.shift;
      EXPECT_LT(MaxAngularError(chosen, s), 1e-9) << "seed " << seed << " flip " << flip;
    }
  }
}

// The scene was made so that a shift of 0 puts points behind (otherwise the previous test proves little).
TEST(AxisShift, ZeroShiftIsWrongOnTheTestScenes) {
  int behind = 0;
  for (int seed = 0; seed < 20; ++seed) {
    const Scene s = CoincidentAxes(60, false, 100 + seed);
    Rigid3d zero = s.truth;
    zero.translation.z() = 0.0;
    behind += MaxAngularError(zero, s) == M_PI;
  }
  EXPECT_GE(behind, 10);
}

// A pose already inside the best interval is kept (shift 0); the axis can be any vector along the axis.
TEST(AxisShift, KeepsAPoseInsideTheBestIntervalAndScalesWithTheAxis) {
  const Scene s = CoincidentAxes(40, false, 7);
  AxisShiftChoice c;
  ASSERT_TRUE(ChooseShiftAlongAxis(s.truth, Eigen::Vector3d::UnitZ(), s.rays1, s.rays2, nullptr, &c));
  EXPECT_EQ(c.shift, 0.0);
  EXPECT_EQ(c.num_in_front, 40);
  EXPECT_LT(c.lower, 0.0);
  EXPECT_GT(c.upper, 0.0);
  Rigid3d zero = s.truth;
  zero.translation.z() = 0.0;
  AxisShiftChoice unit, doubled, flipped;
  ASSERT_TRUE(ChooseShiftAlongAxis(zero, Eigen::Vector3d::UnitZ(), s.rays1, s.rays2, nullptr, &unit));
  ASSERT_TRUE(ChooseShiftAlongAxis(zero, 2.0 * Eigen::Vector3d::UnitZ(), s.rays1, s.rays2, nullptr, &doubled));
  ASSERT_TRUE(ChooseShiftAlongAxis(zero, -Eigen::Vector3d::UnitZ(), s.rays1, s.rays2, nullptr, &flipped));
  EXPECT_NEAR(doubled.shift, 0.5 * unit.shift, 1e-12);
  EXPECT_NEAR(flipped.shift, -unit.shift, 1e-12);
  // The interval mirrors (an unbounded end stays unbounded).
  if (std::isinf(unit.upper)) {
    EXPECT_EQ(flipped.lower, -unit.upper);
  } else {
    EXPECT_NEAR(flipped.lower, -unit.upper, 1e-12);
  }
}

// Outliers (random ray pairs) do not move the interval away from the truth: every inlier is in front there.
TEST(AxisShift, OutliersDoNotHideTheTruth) {
  Scene s = CoincidentAxes(60, false, 11);
  Random rng(12);
  for (int i = 0; i < 40; ++i) {
    const double z1 = rng.Uniform(-0.5, 0.5);
    const Eigen::Vector3d d1 = rng.UnitVector3();
    const double z2 = rng.Uniform(-0.5, 0.5);
    const Eigen::Vector3d d2 = rng.UnitVector3();
    s.rays1.push_back(Ray{Eigen::Vector3d(0.0, 0.0, z1), d1});
    s.rays2.push_back(Ray{Eigen::Vector3d(0.0, 0.0, z2), d2});
  }
  Rigid3d zero = s.truth;
  zero.translation.z() = 0.0;
  AxisShiftChoice c;
  ASSERT_TRUE(ChooseShiftAlongAxis(zero, Eigen::Vector3d::UnitZ(), s.rays1, s.rays2, nullptr, &c));
  EXPECT_GE(c.num_in_front, 60);
  EXPECT_LT(c.lower, s.truth.translation.z());
  EXPECT_GT(c.upper, s.truth.translation.z());
  // A subset: only the inliers.
  std::vector<int> inliers(60);
  for (int i = 0; i < 60; ++i) inliers[i] = i;
  AxisShiftChoice sub;
  ASSERT_TRUE(ChooseShiftAlongAxis(zero, Eigen::Vector3d::UnitZ(), s.rays1, s.rays2, &inliers, &sub));
  EXPECT_EQ(sub.num_tested, 60);
  EXPECT_EQ(sub.num_in_front, 60);
}

// One correspondence: its interval is a half-line when the rays' depths move together; the shift is then inside.
TEST(AxisShift, UnboundedIntervalGivesAFiniteShiftInside) {
  // View 2 looks along +x from the axis; view 1 too, from the same height: the point stays in front of ray 2
  // whatever the shift (its depth does not depend on it), and in front of ray 1 on a half-line of shifts.
  const std::vector<Ray> rays1 = {Ray{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 1).normalized()}};
  const std::vector<Ray> rays2 = {Ray{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)}};
  AxisShiftChoice c;
  ASSERT_TRUE(ChooseShiftAlongAxis(Rigid3d(), Eigen::Vector3d::UnitZ(), rays1, rays2, nullptr, &c));
  EXPECT_EQ(c.num_in_front, 1);
  EXPECT_TRUE(std::isinf(c.lower) || std::isinf(c.upper));
  EXPECT_TRUE(std::isfinite(c.shift));
  EXPECT_GT(c.shift, c.lower);
  EXPECT_LT(c.shift, c.upper);
  Rigid3d chosen;
  chosen.translation.z() = c.shift;
  EXPECT_LT(AngularError(chosen, rays1[0], rays2[0]), 1e-12);
}

TEST(AxisShift, RejectsBadAxesAndRaysWithoutDepth) {
  const Scene s = CoincidentAxes(10, false, 3);
  AxisShiftChoice c;
  c.shift = 42.0;
  EXPECT_FALSE(ChooseShiftAlongAxis(s.truth, Eigen::Vector3d::Zero(), s.rays1, s.rays2, nullptr, &c));
  EXPECT_FALSE(ChooseShiftAlongAxis(s.truth, Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 1),
                                    s.rays1, s.rays2, nullptr, &c));
  // Parallel rays only.
  const std::vector<Ray> r1 = {Ray{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)}};
  const std::vector<Ray> r2 = {Ray{Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0)}};
  EXPECT_FALSE(ChooseShiftAlongAxis(Rigid3d(), Eigen::Vector3d::UnitZ(), r1, r2, nullptr, &c));
  EXPECT_FALSE(ChooseShiftAlongAxis(Rigid3d(), Eigen::Vector3d::UnitZ(), {}, {}, nullptr, &c));
  EXPECT_EQ(c.shift, 42.0);
}

TEST(AxisShift, AxesCoincideCanonical) {
  const Eigen::Matrix3d about_z = Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d flip = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_TRUE(AxesCoincideCanonical(Rigid3d(about_z, Eigen::Vector3d(0, 0, 5)), 1e-6, 1e-6));
  EXPECT_TRUE(AxesCoincideCanonical(Rigid3d(about_z * flip, Eigen::Vector3d(0, 0, -2)), 1e-6, 1e-6));
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_FALSE(AxesCoincideCanonical(Rigid3d(tilt, Eigen::Vector3d::Zero()), 0.01, 1e-6));
  EXPECT_TRUE(AxesCoincideCanonical(Rigid3d(tilt, Eigen::Vector3d::Zero()), 0.03, 1e-6));
  EXPECT_FALSE(AxesCoincideCanonical(Rigid3d(about_z, Eigen::Vector3d(0.1, 0, 0)), 1e-6, 0.05));
  EXPECT_TRUE(AxesCoincideCanonical(Rigid3d(about_z, Eigen::Vector3d(0.01, 0, 0)), 1e-6, 0.05));
}

}  // namespace
}  // namespace ncsfm
