#ifndef NCSFM_SOLVERS_UNKNOWN_LAYOUT_H_
#define NCSFM_SOLVERS_UNKNOWN_LAYOUT_H_

#include <Eigen/Core>

namespace ncsfm {
namespace internal {

// A reduced essential matrix whose K x K entries are U distinct unknowns: index[i][j] is the unknown of
// entry (i, j), or -1 for a structural zero (MATH.md §3: zero entries dropped, equal entries merged).

// Entries sharing an unknown are averaged.
template <int K, int U>
Eigen::Matrix<double, U, 1> UnknownsFromMatrix(const Eigen::Matrix<double, K, K>& e, const int (&index)[K][K]) {
  Eigen::Matrix<double, U, 1> theta = Eigen::Matrix<double, U, 1>::Zero();
  Eigen::Matrix<double, U, 1> count = Eigen::Matrix<double, U, 1>::Zero();
  for (int i = 0; i < K; ++i) {
    for (int j = 0; j < K; ++j) {
      const int k = index[i][j];
      if (k < 0) continue;
      theta(k) += e(i, j);
      count(k) += 1.0;
    }
  }
  return theta.cwiseQuotient(count);
}

template <int K, int U>
Eigen::Matrix<double, K, K> MatrixFromUnknowns(const Eigen::Matrix<double, U, 1>& theta, const int (&index)[K][K]) {
  Eigen::Matrix<double, K, K> e = Eigen::Matrix<double, K, K>::Zero();
  for (int i = 0; i < K; ++i) {
    for (int j = 0; j < K; ++j) {
      if (index[i][j] >= 0) e(i, j) = theta(index[i][j]);
    }
  }
  return e;
}

}  // namespace internal
}  // namespace ncsfm

#endif  // NCSFM_SOLVERS_UNKNOWN_LAYOUT_H_
