#include "bench/runner/statistics.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace ncsfm {
namespace bench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTol = 1e-12;

TEST(Statistics, MedianOfOddAndEvenCounts) {
  EXPECT_NEAR(Median({3.0, 1.0, 2.0}), 2.0, kTol);
  EXPECT_NEAR(Median({4.0, 1.0, 3.0, 2.0}), 2.5, kTol);
  EXPECT_NEAR(Median({7.0}), 7.0, kTol);
}

TEST(Statistics, PercentileInterpolatesLinearlyLikeNumpy) {
  // numpy.percentile(range(1, 11), 90) == 9.1, (.., 25) == 3.25, (.., 0) == 1, (.., 100) == 10.
  const std::vector<double> v = {10, 9, 8, 7, 6, 5, 4, 3, 2, 1};
  EXPECT_NEAR(Percentile(v, 90.0), 9.1, kTol);
  EXPECT_NEAR(Percentile(v, 25.0), 3.25, kTol);
  EXPECT_NEAR(Percentile(v, 0.0), 1.0, kTol);
  EXPECT_NEAR(Percentile(v, 100.0), 10.0, kTol);
  // numpy.percentile([0.5, 0.1, 2.0], 90) == 1.7.
  EXPECT_NEAR(Percentile({0.5, 0.1, 2.0}, 90.0), 1.7, kTol);
}

TEST(Statistics, FailuresAsInfinityAndNaNIgnored) {
  // Two failures out of five: the median is finite, the 90th percentile touches a failure.
  const std::vector<double> v = {1.0, kInf, 2.0, kInf, 3.0};
  EXPECT_NEAR(Median(v), 3.0, kTol);
  EXPECT_TRUE(std::isinf(Percentile(v, 90.0)));
  // Three failures out of five: the median is a failure.
  EXPECT_TRUE(std::isinf(Median({1.0, kInf, kInf, kInf, 2.0})));
  // NaN ("not computed") is dropped.
  EXPECT_NEAR(Median({kNaN, 1.0, 5.0, kNaN}), 3.0, kTol);
  EXPECT_NEAR(Mean({kNaN, 1.0, 5.0}), 3.0, kTol);
}

TEST(Statistics, EmptyOrInvalidGivesNaN) {
  EXPECT_TRUE(std::isnan(Median({})));
  EXPECT_TRUE(std::isnan(Median({kNaN, kNaN})));
  EXPECT_TRUE(std::isnan(Percentile({1.0, 2.0}, 101.0)));
  EXPECT_TRUE(std::isnan(Mean({})));
}

}  // namespace
}  // namespace bench
}  // namespace ncsfm
