#include "ncsfm/ransac/ransac.h"

#include <cmath>

#include <Eigen/Core>
#include <Eigen/SVD>
#include <gtest/gtest.h>

#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace {

// Fits a 2D line n . x = c (|n| = 1) to points with gross outliers.
struct LineEstimator {
  using Model = Eigen::Vector3d;  // (n, c)
  static constexpr int kMinNumSamples = 2;
  std::vector<Eigen::Vector2d> points;
  mutable int num_minimal_calls = 0;

  size_t NumData() const { return points.size(); }
  bool IsSampleDegenerate(const std::vector<int>& s) const { return (points[s[0]] - points[s[1]]).norm() < 1e-12; }
  int EstimateMinimal(const std::vector<int>& s, std::vector<Model>* models) const {
    ++num_minimal_calls;
    return EstimateNonMinimal(s, Model::Zero(), models);
  }
  int EstimateNonMinimal(const std::vector<int>& s, const Model& /*current*/, std::vector<Model>* models) const {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (int i : s) mean += points[i];
    mean /= s.size();
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (int i : s) cov += (points[i] - mean) * (points[i] - mean).transpose();
    const Eigen::JacobiSVD<Eigen::Matrix2d> svd(cov, Eigen::ComputeFullU);
    const Eigen::Vector2d n = svd.matrixU().col(1);
    models->assign(1, Model(n.x(), n.y(), n.dot(mean)));
    return 1;
  }
  double Residual(const Model& m, int i) const { return std::abs(m.head<2>().dot(points[i]) - m.z()); }
};

LineEstimator MakeData(double outlier_ratio, int n, uint64_t seed, std::vector<char>* is_outlier) {
  Random rng(seed);
  LineEstimator e;
  const Eigen::Vector2d dir = Eigen::Vector2d(1.0, 0.3).normalized();
  const Eigen::Vector2d base(0.5, -1.0);
  is_outlier->clear();
  for (int i = 0; i < n; ++i) {
    const bool out = rng.Uniform() < outlier_ratio;
    is_outlier->push_back(out);
    if (out) {
      const double y = rng.Uniform(-10, 10), x = rng.Uniform(-10, 10);  // one draw each
      e.points.emplace_back(x, y);
    } else {
      const Eigen::Vector2d normal(-dir.y(), dir.x());
      const double off = rng.Normal(0, 0.01), along = rng.Uniform(-10, 10);  // one draw each
      e.points.push_back(base + along * dir + off * normal);
    }
  }
  return e;
}

TEST(LoMsac, FindsTheLineAndItsInliers) {
  for (double ratio : {0.0, 0.3, 0.5, 0.7}) {
    std::vector<char> is_outlier;
    const LineEstimator e = MakeData(ratio, 500, 11, &is_outlier);
    RansacOptions options;
    options.max_error = 0.04;
    const RansacReport<Eigen::Vector3d> report = LoMsac<LineEstimator>(options, e).Estimate();
    ASSERT_TRUE(report.success) << report.message;
    int recalled = 0, inliers = 0, false_inliers = 0;
    for (size_t i = 0; i < is_outlier.size(); ++i) {
      if (!is_outlier[i]) {
        ++inliers;
        recalled += report.inlier_mask[i];
      } else {
        false_inliers += report.inlier_mask[i];
      }
    }
    EXPECT_GE(recalled, 0.95 * inliers) << ratio;
    EXPECT_LE(false_inliers, 0.02 * is_outlier.size()) << ratio;
    const Eigen::Vector2d n = report.model.head<2>();
    EXPECT_LT(std::abs(n.dot(Eigen::Vector2d(1.0, 0.3).normalized())), 1e-3) << ratio;
    // Adaptive termination: far fewer trials than the cap, more with more outliers.
    EXPECT_LT(report.num_trials, 200) << ratio;
  }
}

TEST(LoMsac, DeterministicForASeedAndDifferentAcrossSeeds) {
  std::vector<char> is_outlier;
  const LineEstimator e = MakeData(0.5, 200, 12, &is_outlier);
  RansacOptions options;
  options.max_error = 0.04;
  options.local_optimization = false;
  options.min_iterations = 30;
  const auto a = LoMsac<LineEstimator>(options, e).Estimate();
  const auto b = LoMsac<LineEstimator>(options, e).Estimate();
  EXPECT_EQ(a.model, b.model);
  EXPECT_EQ(a.num_trials, b.num_trials);
  options.random_seed = 99;
  const auto c = LoMsac<LineEstimator>(options, e).Estimate();
  EXPECT_TRUE(c.success);
  EXPECT_NE(a.model, c.model);  // another sample sequence finds another (equally good) minimal model
}

TEST(LoMsac, LocalOptimizationImprovesTheScore) {
  std::vector<char> is_outlier;
  const LineEstimator e = MakeData(0.4, 300, 13, &is_outlier);
  RansacOptions options;
  options.max_error = 0.04;
  options.local_optimization = false;
  const auto plain = LoMsac<LineEstimator>(options, e).Estimate();
  options.local_optimization = true;
  const auto lo = LoMsac<LineEstimator>(options, e).Estimate();
  ASSERT_TRUE(plain.success && lo.success);
  EXPECT_GT(lo.num_local_optimizations, 0);
  EXPECT_LE(lo.score, plain.score);
}

TEST(LoMsac, FailsCleanly) {
  LineEstimator e;
  e.points = {Eigen::Vector2d(0, 0)};
  RansacOptions options;
  options.max_error = 0.1;
  auto r = LoMsac<LineEstimator>(options, e).Estimate();
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("too few data"), std::string::npos);
  options.max_error = -1.0;
  e.points.assign(10, Eigen::Vector2d(1, 1));
  r = LoMsac<LineEstimator>(options, e).Estimate();
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("max_error"), std::string::npos);
  for (double margin : {-0.1, std::nan("")}) {
    RansacOptions bad;
    bad.max_error = 0.1;
    bad.local_optimization_margin = margin;
    r = LoMsac<LineEstimator>(bad, e).Estimate();
    EXPECT_FALSE(r.success);
    EXPECT_NE(r.message.find("local_optimization_margin"), std::string::npos) << r.message;
  }
  // All samples degenerate: no model, no crash, bounded by max_iterations.
  options.max_error = 0.1;
  options.max_iterations = 50;
  r = LoMsac<LineEstimator>(options, e).Estimate();
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.num_trials, 50);
}

TEST(RansacRequiredIterations, MatchesTheFormula) {
  EXPECT_EQ(RansacRequiredIterations(1.0, 5, 0.99, 1000), 1);
  EXPECT_EQ(RansacRequiredIterations(0.0, 5, 0.99, 1000), 1000);
  // w = 0.5, s = 2: log(0.01) / log(0.75) = 16.008 -> 17.
  EXPECT_EQ(RansacRequiredIterations(0.5, 2, 0.99, 1000), 17);
  // 17-point samples at 50% outliers: log(0.01) / log(1 - 0.5^17) = 603606.56 -> 603607 draws.
  EXPECT_EQ(RansacRequiredIterations(0.5, 17, 0.99, 100000000), 603607);
}

}  // namespace
}  // namespace ncsfm
