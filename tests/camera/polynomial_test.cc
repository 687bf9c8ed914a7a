#include "ncsfm/camera/polynomial.h"

#include <cmath>

#include <gtest/gtest.h>

#include "ncsfm/util/random.h"

namespace ncsfm {
namespace internal {
namespace {

constexpr double kRootTol = 1e-12;

// Ascending coefficients of prod (x - r_i).
std::vector<double> FromRoots(const std::vector<double>& roots) {
  std::vector<double> c = {1.0};
  for (double r : roots) {
    std::vector<double> next(c.size() + 1, 0.0);
    for (size_t i = 0; i < c.size(); ++i) {
      next[i + 1] += c[i];
      next[i] -= r * c[i];
    }
    c = next;
  }
  return c;
}

TEST(Polynomial, EvaluatesAndDifferentiates) {
  const std::vector<double> c = {1.0, -2.0, 3.0};  // 1 - 2x + 3x^2
  EXPECT_DOUBLE_EQ(EvaluatePolynomial(c, 2.0), 9.0);
  EXPECT_DOUBLE_EQ(EvaluatePolynomialDerivative(c, 2.0), 10.0);
}

TEST(Polynomial, RandomQuarticsWithRealRoots) {
  Random rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> roots;
    for (int k = 0; k < 4; ++k) roots.push_back(rng.Uniform(-3.0, 3.0));
    std::sort(roots.begin(), roots.end());
    if (roots[1] - roots[0] < 1e-2 || roots[2] - roots[1] < 1e-2 || roots[3] - roots[2] < 1e-2) continue;
    std::vector<double> c = FromRoots(roots);
    for (double& v : c) v *= 5.0;  // non-monic
    const std::vector<double> found = RealPolynomialRoots(c);
    ASSERT_EQ(found.size(), 4u);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(found[k], roots[k], kRootTol * 10);
  }
}

TEST(Polynomial, BadlyScaledRootsArePolished) {
  // Roots 1e-3 and 1e4: the scaled companion matrix keeps both.
  const std::vector<double> found = RealPolynomialRoots(FromRoots({1e-3, 1e4}));
  ASSERT_EQ(found.size(), 2u);
  EXPECT_NEAR(found[0], 1e-3, 1e-3 * kRootTol);
  EXPECT_NEAR(found[1], 1e4, 1e4 * kRootTol);
}

TEST(Polynomial, ComplexRootsAreDropped) {
  // (x^2 + 1)(x - 2) has one real root.
  const std::vector<double> found = RealPolynomialRoots({-2.0, 1.0, -2.0, 1.0});
  ASSERT_EQ(found.size(), 1u);
  EXPECT_NEAR(found[0], 2.0, kRootTol);
}

TEST(Polynomial, ZeroRootsLeadingZerosAndConstants) {
  const std::vector<double> found = RealPolynomialRoots({0.0, 0.0, -1.0, 1.0, 0.0});  // x^3 - x^2, trailing 0
  ASSERT_EQ(found.size(), 3u);
  EXPECT_EQ(found[0], 0.0);
  EXPECT_EQ(found[1], 0.0);
  EXPECT_NEAR(found[2], 1.0, kRootTol);
  EXPECT_TRUE(RealPolynomialRoots({3.0}).empty());
  EXPECT_TRUE(RealPolynomialRoots({0.0, 0.0}).empty());
  EXPECT_TRUE(RealPolynomialRoots({1.0, NAN}).empty());
}

TEST(Polynomial, SmallestRootInInterval) {
  const std::vector<double> c = FromRoots({-1.0, 0.5, 2.0});
  EXPECT_NEAR(SmallestRootInInterval(c, 0.0, 10.0), 0.5, kRootTol);
  EXPECT_NEAR(SmallestRootInInterval(c, 0.6, 10.0), 2.0, kRootTol);
  EXPECT_TRUE(std::isinf(SmallestRootInInterval(c, 2.5, 10.0)));
}

}  // namespace
}  // namespace internal
}  // namespace ncsfm
