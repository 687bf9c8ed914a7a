#include "ncsfm/solvers/null_space.h"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {

double HomogeneousSolution::gap() const {
  if (singular_values.size() < 2) return std::numeric_limits<double>::infinity();
  if (singular_values(0) <= 0.0) return std::numeric_limits<double>::infinity();
  return singular_values(1) / singular_values(0);
}

Eigen::MatrixXd NormalEquations::Matrix() const {
  Eigen::MatrixXd full = ata_.selfadjointView<Eigen::Upper>();
  return full;
}

namespace {

int CountNullity(const Eigen::VectorXd& normalised_ascending, double tol) {
  int nullity = 0;
  while (nullity < normalised_ascending.size() && normalised_ascending(nullity) < tol) ++nullity;
  return nullity;
}

}  // namespace

HomogeneousSolution SolveHomogeneous(const NormalEquations& normal, double nullity_tolerance) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(normal.Matrix());
  HomogeneousSolution s;
  const Eigen::VectorXd ev = eig.eigenvalues().cwiseMax(0.0);  // ascending
  const double largest = std::sqrt(ev(ev.size() - 1));
  s.singular_values = ev.cwiseSqrt() / (largest > 0 ? largest : 1.0);
  s.null_vector = eig.eigenvectors().col(0).normalized();
  s.nullity = CountNullity(s.singular_values, nullity_tolerance);
  return s;
}

HomogeneousSolution SolveHomogeneousFromDesign(const Eigen::MatrixXd& design, double nullity_tolerance) {
  const int u = static_cast<int>(design.cols());
  HomogeneousSolution s;
  s.singular_values = Eigen::VectorXd::Zero(u);
  if (design.rows() < u) {
    // Pad to square so that the full V is available; the padded singular values are exact zeros.
    Eigen::MatrixXd padded = Eigen::MatrixXd::Zero(u, u);
    padded.topRows(design.rows()) = design;
    return SolveHomogeneousFromDesign(padded, nullity_tolerance);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(design, Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = svd.singularValues();  // descending
  const double largest = sv(0) > 0 ? sv(0) : 1.0;
  for (int i = 0; i < u; ++i) s.singular_values(i) = sv(u - 1 - i) / largest;
  s.null_vector = svd.matrixV().col(u - 1).normalized();
  s.nullity = CountNullity(s.singular_values, nullity_tolerance);
  return s;
}

HomogeneousSolution HomogeneousRows::Solve(double svd_nullity_tolerance,
                                           double normal_equations_nullity_tolerance) const {
  return use_svd_ ? SolveHomogeneousFromDesign(design_, svd_nullity_tolerance)
                  : SolveHomogeneous(normal_, normal_equations_nullity_tolerance);
}

}  // namespace ncsfm
