#include "ncsfm/solvers/null_space.h"

#include <cmath>

#include <Eigen/QR>
#include <gtest/gtest.h>

#include "ncsfm/util/dense_decompositions.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

// A random N x u matrix with prescribed singular values (descending), via random orthonormal factors.
Eigen::MatrixXd WithSingularValues(int rows, const Eigen::VectorXd& sv, Random* rng, Eigen::MatrixXd* v_out) {
  const int u = static_cast<int>(sv.size());
  Eigen::MatrixXd g1(rows, u), g2(u, u);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < u; ++j) g1(i, j) = rng->Normal();
  }
  for (int i = 0; i < u; ++i) {
    for (int j = 0; j < u; ++j) g2(i, j) = rng->Normal();
  }
  const Eigen::MatrixXd uq = Eigen::HouseholderQR<Eigen::MatrixXd>(g1).householderQ() * Eigen::MatrixXd::Identity(rows, u);
  const Eigen::MatrixXd vq = Eigen::HouseholderQR<Eigen::MatrixXd>(g2).householderQ();
  *v_out = vq;
  return uq * sv.asDiagonal() * vq.transpose();
}

NormalEquations Accumulate(const Eigen::MatrixXd& a) {
  NormalEquations normal(static_cast<int>(a.cols()));
  for (int i = 0; i < a.rows(); ++i) normal.AddRow(a.row(i));
  return normal;
}

double VectorDistance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return std::min((a - b).norm(), (a + b).norm());
}

TEST(NullSpace, NormalEquationAndSvdPathsAgree) {
  Random rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const int u = 18, rows = 40 + trial;
    Eigen::VectorXd sv = Eigen::VectorXd::LinSpaced(u, 1.0, 0.05);
    sv(u - 1) = trial % 2 == 0 ? 0.0 : 1e-4;  // exact or least-squares null vector
    Eigen::MatrixXd v;
    const Eigen::MatrixXd a = WithSingularValues(rows, sv, &rng, &v);
    const NormalEquations normal = Accumulate(a);
    EXPECT_EQ(normal.num_rows(), rows);
    EXPECT_EQ(normal.num_unknowns(), u);
    EXPECT_LT((normal.Matrix() - a.transpose() * a).norm(), 1e-13);
    // The normal equations resolve singular values only down to ~sqrt(eps): tolerance 1e-6 there.
    const HomogeneousSolution from_normal = SolveHomogeneous(normal, 1e-6);
    const HomogeneousSolution from_svd = SolveHomogeneousFromDesign(a);
    EXPECT_LT(VectorDistance(from_normal.null_vector, v.col(u - 1)), 1e-11);
    EXPECT_LT(VectorDistance(from_svd.null_vector, v.col(u - 1)), 1e-13);
    EXPECT_NEAR(from_normal.null_vector.norm(), 1.0, 1e-14);
    ASSERT_EQ(from_svd.singular_values.size(), u);
    ASSERT_EQ(from_normal.singular_values.size(), u);
    for (int k = 0; k < u; ++k) {
      EXPECT_NEAR(from_svd.singular_values(k), sv(u - 1 - k), 1e-13);  // ascending, largest = 1
      EXPECT_NEAR(from_normal.singular_values(k), sv(u - 1 - k), 1e-7);  // floor ~sqrt(eps)
    }
    EXPECT_EQ(from_svd.nullity, trial % 2 == 0 ? 1 : 0);
    EXPECT_EQ(from_normal.nullity, trial % 2 == 0 ? 1 : 0);
  }
}

TEST(NullSpace, NullityCountsConstructedRankDeficiency) {
  Random rng(2);
  for (int nullity = 0; nullity <= 5; ++nullity) {
    const int u = 12;
    Eigen::VectorXd sv = Eigen::VectorXd::LinSpaced(u, 2.0, 0.1);
    for (int k = 0; k < nullity; ++k) sv(u - 1 - k) = 0.0;
    Eigen::MatrixXd v;
    const Eigen::MatrixXd a = WithSingularValues(30, sv, &rng, &v);
    EXPECT_EQ(SolveHomogeneousFromDesign(a).nullity, nullity);
    // The normal equations need the looser tolerance (floor sqrt(eps) ~ 1.5e-8).
    EXPECT_EQ(SolveHomogeneous(Accumulate(a), 1e-6).nullity, nullity);
    const HomogeneousSolution s = SolveHomogeneousFromDesign(a);
    if (nullity >= 1) {
      // The null vector lies in the null space.
      EXPECT_LT((a * s.null_vector).norm(), 1e-12);
    }
    if (nullity >= 2) {
      EXPECT_LT(s.singular_values(1), 1e-12);
      EXPECT_GT(s.gap(), 0.0);
    } else if (nullity == 1) {
      EXPECT_GT(s.gap(), 1e10);  // 0.1 / round-off
    }
  }
}

TEST(NullSpace, FewerRowsThanUnknownsArePadded) {
  Random rng(3);
  const int u = 10;
  Eigen::MatrixXd a(7, u);
  for (int i = 0; i < a.rows(); ++i) {
    for (int j = 0; j < u; ++j) a(i, j) = rng.Normal();
  }
  const HomogeneousSolution s = SolveHomogeneousFromDesign(a);
  EXPECT_EQ(s.nullity, 3);
  EXPECT_EQ(s.singular_values.size(), u);
  EXPECT_LT((a * s.null_vector).norm(), 1e-12);
  EXPECT_LT(s.singular_values(2), 1e-14);
  EXPECT_GT(s.singular_values(3), 1e-3);
  EXPECT_LT(s.gap(), 10.0);  // the 3-D null space: no gap between its first two values
}

TEST(NullSpace, ToleranceIsRelativeToTheLargestSingularValue) {
  Random rng(4);
  Eigen::VectorXd sv(6);
  sv << 1.0, 0.5, 0.2, 0.1, 1e-7, 0.0;
  Eigen::MatrixXd v;
  const Eigen::MatrixXd a = WithSingularValues(20, sv, &rng, &v);
  for (const double scale : {1e-6, 1.0, 1e6}) {
    EXPECT_EQ(SolveHomogeneousFromDesign(scale * a, 1e-9).nullity, 1);
    EXPECT_EQ(SolveHomogeneousFromDesign(scale * a, 1e-6).nullity, 2);
    EXPECT_EQ(SolveHomogeneous(Accumulate(scale * a), 1e-6).nullity, 2);
  }
}

}  // namespace
}  // namespace ncsfm
