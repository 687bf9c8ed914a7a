#ifndef NCSFM_UTIL_DENSE_DECOMPOSITIONS_H_
#define NCSFM_UTIL_DENSE_DECOMPOSITIONS_H_

// Eigen's dense decompositions, compiled once for the whole project.
//
// Include this header (it includes <Eigen/SVD>, <Eigen/Eigenvalues> and <Eigen/QR>) in any source
// file that decomposes one of the matrix types below. Each `extern template` tells the compiler that the
// decomposition's code is already instantiated in libncsfm_util (dense_decompositions_*.cc), so the file
// no longer instantiates and optimises it itself. The code that runs is the same; only where it is
// compiled changes. Why: one JacobiSVD<MatrixXd> costs GCC 12 about 8.5 s of CPU at -O2 and 37 s under
// -O1 -fsanitize=address,undefined in every file that uses it (1.5 / 1.9 s with this header; measured on a
// file doing nothing else), and 29 of our files (library, data_gen, bench, tests) use these types: the
// decompositions were most of the library's build time in CI.
//
// A type or an input expression not listed here still works: it is then instantiated where it is used.
// SelfAdjointEigenSolver takes its input as a template argument: pass a matrix of the solver's own type (e.g. Eigen::MatrixXd(0.5 * (a + a.transpose()))), not an expression, to use the
// shared code.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

// The types below are those that two or more of our source files (library, data_gen, bench, tests)
// decompose; a type used in one file only gains nothing from being compiled elsewhere (an explicit
// instantiation compiles every member, so it costs more than the one use), so it is not listed.
// X(type): one decomposition class (X is variadic: the commas of a template argument list pass through);
// the lists are shared with the .cc files that instantiate them.
#define NCSFM_DENSE_SVD_TYPES(X)                                                                    \
  X(Eigen::JacobiSVD<Eigen::MatrixXd>)                                                              \
  X(Eigen::JacobiSVD<Eigen::Matrix2d>)                                                              \
  X(Eigen::JacobiSVD<Eigen::Matrix3d>)                                                              \
  X(Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>>)                                                  \
  /* Eigen::Quaterniond::FromTwoVectors, for (nearly) opposite vectors: */                         \
  X(Eigen::JacobiSVD<Eigen::Matrix<double, 2, 3>, Eigen::FullPivHouseholderQRPreconditioner>)

#define NCSFM_DENSE_QR_TYPES(X)                                                                     \
  X(Eigen::HouseholderQR<Eigen::MatrixXd>)                                                          \
  X(Eigen::HouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, 6>>)

// Solvers whose compute() is a member template: the class and compute<its own matrix type>.
#define NCSFM_DENSE_EIGEN_TYPES(X)                                                                  \
  X(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>, Eigen::MatrixXd)                                \
  X(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>, Eigen::Matrix3d)

#define NCSFM_EXTERN_DECOMPOSITION(...) extern template class __VA_ARGS__;
#define NCSFM_EXTERN_EIGEN_SOLVER(type, input) \
  extern template class type;                  \
  extern template type& type::compute<input>(const Eigen::EigenBase<input>&, int);

NCSFM_DENSE_SVD_TYPES(NCSFM_EXTERN_DECOMPOSITION)
NCSFM_DENSE_QR_TYPES(NCSFM_EXTERN_DECOMPOSITION)
NCSFM_DENSE_EIGEN_TYPES(NCSFM_EXTERN_EIGEN_SOLVER)

#undef NCSFM_EXTERN_DECOMPOSITION
#undef NCSFM_EXTERN_EIGEN_SOLVER

#endif  // NCSFM_UTIL_DENSE_DECOMPOSITIONS_H_
