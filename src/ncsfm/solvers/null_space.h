#ifndef NCSFM_SOLVERS_NULL_SPACE_H_
#define NCSFM_SOLVERS_NULL_SPACE_H_

#include <Eigen/Core>

namespace ncsfm {

// The least-squares null vector of a homogeneous linear system A theta = 0 (|theta| = 1), with the
// spectrum needed to judge it. Singular values are those of A, ascending, divided by the largest one,
// so they do not depend on how the data are scaled.
struct HomogeneousSolution {
  Eigen::VectorXd null_vector;      // unit norm; sign arbitrary
  Eigen::VectorXd singular_values;  // ascending, normalised by the largest (size = number of unknowns)
  // Number of normalised singular values below the tolerance given to the solver.
  int nullity = 0;
  // singular_values(1) / singular_values(0): how well the null vector stands out (inf if exact).
  double gap() const;
};

// Accumulates the normal matrix A^T A row by row: memory O(u^2), cost O(N u^2) for N rows, so the
// solve after it is a constant (issue 3). Squaring A costs accuracy: eigenvalues below ~1e-16 relative
// are noise, i.e. singular values below ~1e-8. SolveHomogeneousFromDesign keeps full accuracy for small N.
class NormalEquations {
 public:
  explicit NormalEquations(int num_unknowns) : ata_(Eigen::MatrixXd::Zero(num_unknowns, num_unknowns)) {}
  template <typename Derived>
  void AddRow(const Eigen::MatrixBase<Derived>& row) {
    ata_.selfadjointView<Eigen::Upper>().rankUpdate(row.derived().transpose().template cast<double>());
    ++num_rows_;
  }
  int num_rows() const { return num_rows_; }
  int num_unknowns() const { return static_cast<int>(ata_.rows()); }
  // Full symmetric A^T A.
  Eigen::MatrixXd Matrix() const;

 private:
  Eigen::MatrixXd ata_;  // upper triangle is authoritative
  int num_rows_ = 0;
};

// Null vector from the normal matrix (eigen-decomposition). nullity_tolerance is relative to the
// largest singular value of A.
HomogeneousSolution SolveHomogeneous(const NormalEquations& normal, double nullity_tolerance = 1e-9);
// Null vector from the design matrix itself (SVD): more accurate, memory O(N u). Use for small N.
HomogeneousSolution SolveHomogeneousFromDesign(const Eigen::MatrixXd& design, double nullity_tolerance = 1e-9);

// The rows of a homogeneous system A theta = 0, kept as the dense design matrix (exact SVD) when there
// are at most max_rows_for_svd of them, and folded into the normal matrix otherwise (memory O(u^2)).
// Solve() picks the matching solver and nullity tolerance.
class HomogeneousRows {
 public:
  HomogeneousRows(int num_rows, int num_unknowns, int max_rows_for_svd)
      : use_svd_(num_rows <= max_rows_for_svd), normal_(num_unknowns) {
    if (use_svd_) design_.resize(num_rows, num_unknowns);
  }
  template <typename Derived>
  void SetRow(int i, const Eigen::MatrixBase<Derived>& row) {
    if (use_svd_) {
      design_.row(i) = row.derived().transpose();
    } else {
      normal_.AddRow(row.derived().transpose());
    }
  }
  bool uses_svd() const { return use_svd_; }
  HomogeneousSolution Solve(double svd_nullity_tolerance, double normal_equations_nullity_tolerance) const;

 private:
  bool use_svd_;
  Eigen::MatrixXd design_;
  NormalEquations normal_;
};

}  // namespace ncsfm

#endif  // NCSFM_SOLVERS_NULL_SPACE_H_
