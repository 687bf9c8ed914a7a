#include "ncsfm/solvers/essential_noncentral_17pt.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <glog/logging.h>

#include "ncsfm/geometry/generalized_essential.h"
#include "ncsfm/geometry/skew.h"
#include "ncsfm/solvers/null_space.h"
#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {

bool LinearEssentialOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (min_correspondences_for_normal_equations < 1) return fail("min_correspondences_for_normal_equations must be >= 1");
  if (!(svd_nullity_tolerance > 0.0 && svd_nullity_tolerance < 1.0)) return fail("svd_nullity_tolerance must be in (0, 1)");
  if (!(normal_equations_nullity_tolerance > 0.0 && normal_equations_nullity_tolerance < 1.0)) {
    return fail("normal_equations_nullity_tolerance must be in (0, 1)");
  }
  if (!(ray_space_tolerance > 0.0 && ray_space_tolerance < 1.0)) return fail("ray_space_tolerance must be in (0, 1)");
  return true;
}

namespace internal {
namespace {

// Line map of the conditioning X -> s (X - m): (a, b) -> (a, s (b + m x a)) = A (a; b),
// A = [[I, 0], [s [m]x, s I]].
Matrix6d ConditioningMatrix(const Eigen::Vector3d& shift, double scale) {
  Matrix6d a = Matrix6d::Zero();
  a.topLeftCorner<3, 3>().setIdentity();
  a.bottomLeftCorner<3, 3>() = scale * Skew(shift);
  a.bottomRightCorner<3, 3>() = scale * Eigen::Matrix3d::Identity();
  return a;
}

// The lines of one view, one per row: columns (a1, a2, a3, b1, b2, b3). Column-major, so that every
// step below is a vectorised operation on whole columns.
using LineMatrix = Eigen::Matrix<double, Eigen::Dynamic, 6>;

// Scales each line to |a| = 1; false on non-finite coordinates or a zero direction.
bool NormalizeLines(const std::vector<PluckerLine>& rays, LineMatrix* lines, std::string* why) {
  const int n = static_cast<int>(rays.size());
  lines->resize(n, 6);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = rays[i].direction();
    const Eigen::Vector3d& b = rays[i].moment();
    double* row = lines->data() + i;  // column-major: entry (i, j) at i + j n
    row[0] = a.x(), row[n] = a.y(), row[2 * n] = a.z(), row[3 * n] = b.x(), row[4 * n] = b.y(), row[5 * n] = b.z();
  }
  const Eigen::ArrayXd inv_norms =
      (lines->col(0).array().square() + lines->col(1).array().square() + lines->col(2).array().square())
          .sqrt()
          .inverse();
  if (!lines->allFinite() || !inv_norms.allFinite()) {
    for (int i = 0; i < n; ++i) {
      if (!lines->row(i).allFinite()) {
        *why = "ray " + std::to_string(i) + " has non-finite coordinates";
        return false;
      }
      if (!std::isfinite(inv_norms(i))) {
        *why = "ray " + std::to_string(i) + " has a zero direction (a line at infinity is not a ray)";
        return false;
      }
    }
  }
  lines->array().colwise() *= inv_norms;
  return true;
}

// The point m closest to all lines in the least-squares sense, sum_i |(I - a_i a_i^T)(m - p0_i)|^2 -> min
// (|a| = 1, p0 = b x a the line's point closest to the origin): (sum I - a a^T) m = sum p0. It moves with
// the frame (translation-equivariant); a tiny ridge keeps it defined for parallel rays. Along z only (the
// axial-finite canonical form), the weighted mean height at which lines meeting the z axis meet it:
// b = a x (0,0,z) gives z = (a2 b1 - a1 b2) / (a1^2 + a2^2), weights a1^2 + a2^2.
Eigen::Vector3d ConditioningShift(const LineMatrix& l, bool along_z_only) {
  const double n = static_cast<double>(l.rows());
  if (l.rows() == 0) return Eigen::Vector3d::Zero();
  if (along_z_only) {
    const double num = l.col(1).dot(l.col(3)) - l.col(0).dot(l.col(4));
    const double den = l.col(0).squaredNorm() + l.col(1).squaredNorm();
    return Eigen::Vector3d(0.0, 0.0, den > 1e-12 * n ? num / den : 0.0);
  }
  const Eigen::Vector3d sum_p0(l.col(4).dot(l.col(2)) - l.col(5).dot(l.col(1)),
                               l.col(5).dot(l.col(0)) - l.col(3).dot(l.col(2)),
                               l.col(3).dot(l.col(1)) - l.col(4).dot(l.col(0)));
  Eigen::Matrix3d s = n * Eigen::Matrix3d::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j <= i; ++j) s(i, j) -= l.col(i).dot(l.col(j));
  }
  s = s.selfadjointView<Eigen::Lower>();
  s.diagonal().array() += 1e-9 * n;
  const Eigen::Vector3d m = s.ldlt().solve(sum_p0);
  return m.allFinite() ? m : Eigen::Vector3d(sum_p0 / n);
}

// b <- s (b + m x a).
void ShiftAndScale(const Eigen::Vector3d& m, double s, LineMatrix* l) {
  l->col(3) += m.y() * l->col(2) - m.z() * l->col(1);
  l->col(4) += m.z() * l->col(0) - m.x() * l->col(2);
  l->col(5) += m.x() * l->col(1) - m.y() * l->col(0);
  l->rightCols<3>() *= s;
}

// Normalised singular values (ascending) of the N x K matrix of the reduced lines, from its K x K Gram
// matrix (floor ~sqrt(eps), well below ray_space_tolerance). Fast path for the common full-rank case:
// a Cholesky factor, the smallest eigenvalue by inverse iteration and the largest by power iteration;
// only when the smallest normalised value comes out below 100 x `tolerance` are all K computed (so that
// the rank is counted exactly). On the fast path the result holds just that smallest value.
template <int K>
Eigen::VectorXd RaySpaceSingularValuesFixed(const LinearEssentialSpec& spec, const LineMatrix& l, double tolerance) {
  using MatrixK = Eigen::Matrix<double, K, K>;
  using VectorK = Eigen::Matrix<double, K, 1>;
  MatrixK gram;
  for (int i = 0; i < K; ++i) {
    for (int j = 0; j <= i; ++j) {
      gram(i, j) = l.col(spec.reduced_indices[i]).dot(l.col(spec.reduced_indices[j]));
      gram(j, i) = gram(i, j);
    }
  }
  const Eigen::LLT<MatrixK> llt(gram);
  if (llt.info() == Eigen::Success) {
    VectorK small = VectorK::Constant(1.0), large = gram.diagonal();
    for (int it = 0; it < 8; ++it) {
      small = llt.solve(small).normalized();
      large = (gram * large).normalized();
    }
    const double lambda_min = small.dot(gram * small), lambda_max = large.dot(gram * large);
    if (lambda_max > 0.0 && lambda_min >= 0.0) {
      const double sigma_min = std::sqrt(lambda_min / lambda_max);
      if (sigma_min >= 100.0 * tolerance) return Eigen::VectorXd::Constant(1, sigma_min);
    }
  }
  // Dynamic size on purpose: this slow path runs rarely, and a fixed-size eigensolver per K cost GCC ~36 s
  // of compile time (template instantiation) for no measurable run time.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Eigen::MatrixXd(gram), Eigen::EigenvaluesOnly);
  const VectorK ev = eig.eigenvalues().cwiseMax(0.0);
  const double largest = ev(K - 1) > 0.0 ? ev(K - 1) : 1.0;
  return (ev / largest).cwiseSqrt();
}

Eigen::VectorXd RaySpaceSingularValues(const LinearEssentialSpec& spec, const LineMatrix& l, double tolerance) {
  CHECK(spec.reduced_size == 5 || spec.reduced_size == 6);
  return spec.reduced_size == 6 ? RaySpaceSingularValuesFixed<6>(spec, l, tolerance)
                                : RaySpaceSingularValuesFixed<5>(spec, l, tolerance);
}

// Design rows first..first+count-1 (coefficient of each unknown in L2^T E_n L1), column by column.
void FillDesign(const LinearEssentialSpec& spec, const LineMatrix& l1, const LineMatrix& l2, int first, int count,
                Eigen::MatrixXd* design) {
  design->resize(count, spec.num_unknowns);
  for (int k = 0; k < spec.num_unknowns; ++k) {
    const LinearEssentialSpec::Unknown& u = spec.unknowns[k];
    if (u.kind == 0) {
      design->col(k) = l2.col(u.r).segment(first, count).cwiseProduct(l1.col(u.c).segment(first, count));
    } else {
      design->col(k) = l2.col(u.r).segment(first, count).cwiseProduct(l1.col(u.c + 3).segment(first, count)) +
                       l2.col(u.r + 3).segment(first, count).cwiseProduct(l1.col(u.c).segment(first, count));
    }
  }
}

// Normal equations are accumulated from blocks of this many design rows, column by column (~4x faster
// than NormalEquations::AddRow's rank-1 updates, measured; memory stays O(u^2 + kChunk u)).
constexpr int kChunk = 256;

// The linear map theta_cond -> theta in the caller's frames: E_n = A2^T E_cond A1 (then |theta| = 1).
Eigen::VectorXd UndoConditioning(const LinearEssentialSpec& spec, const Matrix6d& a1, const Matrix6d& a2,
                                 const Eigen::VectorXd& theta_cond) {
  return ExtractUnknowns(spec, a2.transpose() * EmbedUnknowns(spec, theta_cond) * a1);
}

void FixSign(Eigen::VectorXd* theta) {
  Eigen::Index i = 0;
  theta->cwiseAbs().maxCoeff(&i);
  if ((*theta)(i) < 0.0) *theta = -*theta;
}

// ---- Fast null space. The full decompositions of null_space.h (Jacobi SVD of N x u, or the symmetric
// eigen-decomposition of A^T A) cost 100 us and 18 us for u = 18, far more than building the system.
// All a solution needs is the null vector and the two smallest singular values (nullity <= 1 or not):
//   * an upper-triangular F with F^T F = A^T A: Householder QR of A (the SVD's accuracy: the null vector
//     is then good to ~eps sigma_max / sigma_2), or the Cholesky factor of the normal matrix;
//   * sigma_1 and its vector by inverse iteration x <- (F^T F)^-1 x (two triangular solves per step;
//     it converges like (sigma_1 / sigma_2)^2 per step, in 2-10 steps here);
//   * sigma_2 by 2-vector block inverse iteration (Rayleigh-Ritz) on A^T A + sigma_max^2 x1 x1^T (x1
//     deflated to the top of the spectrum);
//   * sigma_max by power iteration (normalisation; measured within 1% of it).
// sigma_2 comes from the squared system on both paths, so it is resolved only down to ~1e-8: if it is
// below the normal-equations nullity tolerance (a degenerate or special-pose system, or merely an
// ill-conditioned one) or an iteration does not converge, the caller falls back to the full
// decomposition, which decides the nullity with the path's own tolerance and reports every value.
constexpr int kMaxInverseIterations = 60;
// sigma_2 needs only its value (a diagnostic, and the >= 1e-6 test): stop when the Ritz value changes by
// less than 1e-4 relative, or after 12 steps.
constexpr int kSigma2Iterations = 12;
constexpr double kSigma2Tolerance = 1e-4;
constexpr double kInverseIterationTolerance = 1e-14;
constexpr int kPowerIterations = 10;

using MatrixU = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 18, 18>;
using VectorU = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 18, 1>;

// y <- (F^T F)^-1 y for upper-triangular F: forward substitution with F^T, back substitution with F
// (plain loops: for u <= 18 they beat Eigen's blocked dynamic-size kernels).
void SolveNormalWithFactor(const MatrixU& f, VectorU* y) {
  const int u = static_cast<int>(f.rows());
  double* v = y->data();
  for (int i = 0; i < u; ++i) {  // F^T z = y, F^T lower triangular: row i of F^T is column i of F
    double sum = v[i];
    const double* col = f.data() + static_cast<ptrdiff_t>(i) * u;
    for (int k = 0; k < i; ++k) sum -= col[k] * v[k];
    v[i] = sum / col[i];
  }
  for (int i = u - 1; i >= 0; --i) {  // F x = z, column by column (contiguous in column-major storage)
    const double* col = f.data() + static_cast<ptrdiff_t>(i) * u;
    v[i] /= col[i];
    const double vi = v[i];
    for (int k = 0; k < i; ++k) v[k] -= col[k] * vi;
  }
}

// x <- normalised (F^T F)^-1 x until it moves by less than tolerance (at most max_iterations steps). Returns whether it
// converged; x is left at the last iterate either way. false also if it blows up.
bool InverseIterate(const MatrixU& f, int max_iterations, double tolerance, VectorU* x) {
  for (int it = 0; it < max_iterations; ++it) {
    VectorU y = *x;
    SolveNormalWithFactor(f, &y);
    const double norm = y.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) return false;
    y /= norm;
    if (y.dot(*x) < 0.0) y = -y;
    const double change = (y - *x).norm();
    *x = y;
    if (change < tolerance) return true;
  }
  return false;
}

// Largest eigenvalue of the symmetric positive semi-definite m (full storage; power iteration,
// Rayleigh quotient).
double LargestEigenvalue(const MatrixU& m) {
  // Start from the column with the largest diagonal entry: m e_j is rich in the top eigenvectors.
  Eigen::Index j = 0;
  m.diagonal().maxCoeff(&j);
  VectorU x = m.col(j);
  if (!(x.norm() > 0.0)) return 0.0;
  x.normalize();
  double lambda = 0.0;
  for (int it = 0; it < kPowerIterations; ++it) {
    const VectorU y = m * x;
    lambda = x.dot(y);
    const double norm = y.norm();
    if (!(norm > 0.0)) return 0.0;
    x = y / norm;
  }
  return lambda;
}

// Cholesky factor F (upper, F^T F = m + shift I) of a symmetric matrix; false if not positive definite.
bool UpperCholesky(const MatrixU& m, double shift, MatrixU* f) {
  MatrixU shifted = m;
  shifted.diagonal().array() += shift;
  const Eigen::LLT<MatrixU> llt(shifted);
  if (llt.info() != Eigen::Success) return false;
  *f = llt.matrixU();
  return true;
}

// Common tail: x1 from the factor f of A^T A, then sigma_2 by deflation. ata is A^T A (full storage). sigma1_from_factor: sigma_1 = |F x1| (QR path, accurate) instead of sqrt(x1^T A^T A x1).
// tolerance: nullity tolerance for sigma_1; sigma2_floor: sigma_2 (which comes from the squared system,
// floor ~1e-8) must be at least this for the fast result to stand.
bool FastNullSpace(const MatrixU& ata, const MatrixU& f, bool sigma1_from_factor, double tolerance,
                   double sigma2_floor, HomogeneousSolution* sol) {
  const int u = static_cast<int>(ata.rows());
  const double lambda_max = LargestEigenvalue(ata);
  if (!(lambda_max > 0.0) || !std::isfinite(lambda_max)) return false;
  // Start vectors: fixed and dense, so that no eigenvector is missed except on a set of measure zero.
  VectorU x1(u), x2(u);
  for (int k = 0; k < u; ++k) {
    x1(k) = 1.0 + 0.1 * k;
    x2(k) = (k % 2 == 0 ? 1.0 : -1.0) * (1.0 + 0.05 * k);
  }
  x1.normalize();
  if (!InverseIterate(f, kMaxInverseIterations, kInverseIterationTolerance, &x1)) return false;
  const double lambda1 = sigma1_from_factor ? (f.triangularView<Eigen::Upper>() * x1).squaredNorm()
                                            : std::max(0.0, x1.dot(ata * x1));
  MatrixU deflated = ata;
  deflated.noalias() += lambda_max * x1 * x1.transpose();
  MatrixU f2 = MatrixU::Zero(u, u);
  if (!UpperCholesky(deflated, 1e-13 * deflated.trace(), &f2)) return false;
  // sigma_2 by block inverse iteration on the deflated matrix with two vectors and a Rayleigh-Ritz step:
  // the smaller Ritz value converges like (lambda_2 / lambda_4)^2 per step even when lambda_2 and lambda_3
  // nearly coincide (a single vector would stall between them).
  VectorU x3(u);
  for (int k = 0; k < u; ++k) x3(k) = std::cos(0.7 * k + 0.3);
  double lambda2 = 0.0;
  for (int it = 0; it < kSigma2Iterations; ++it) {
    SolveNormalWithFactor(f2, &x2);
    SolveNormalWithFactor(f2, &x3);
    x2.normalize();
    x3 -= x3.dot(x2) * x2;
    const double n3 = x3.norm();
    if (!x2.allFinite() || !(n3 > 0.0) || !std::isfinite(n3)) return false;
    x3 /= n3;
    const VectorU m2 = deflated * x2, m3 = deflated * x3;
    const double a = x2.dot(m2), b = x2.dot(m3), c = x3.dot(m3);
    const double smaller = 0.5 * (a + c) - std::sqrt(0.25 * (a - c) * (a - c) + b * b);  // 2x2 Ritz value
    const bool converged = std::abs(smaller - lambda2) <= kSigma2Tolerance * std::abs(smaller);
    lambda2 = std::max(0.0, smaller);
    if (converged) break;
  }
  const double sigma_max = std::sqrt(lambda_max);
  sol->null_vector = x1;
  sol->singular_values.resize(2);
  sol->singular_values << std::sqrt(lambda1) / sigma_max, std::sqrt(lambda2) / sigma_max;
  if (sol->singular_values(0) > sol->singular_values(1)) std::swap(sol->singular_values(0), sol->singular_values(1));
  if (!(sol->singular_values(1) >= std::max(tolerance, sigma2_floor))) return false;  // maybe >= 2-D: full
  sol->nullity = sol->singular_values(0) < tolerance ? 1 : 0;
  return sol->null_vector.allFinite();
}

// From the N x u design matrix (N >= u - 1): Householder QR, zero pivots clamped to eps |F|.
bool FastNullSpaceFromDesign(const Eigen::MatrixXd& design, double tolerance, double sigma2_floor,
                             HomogeneousSolution* sol) {
  const int u = static_cast<int>(design.cols());
  if (u > 18) return false;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr;
  if (design.rows() >= u) {
    qr.compute(design);
  } else {
    Eigen::MatrixXd padded = Eigen::MatrixXd::Zero(u, u);
    padded.topRows(design.rows()) = design;
    qr.compute(padded);
  }
  MatrixU f = MatrixU::Zero(u, u);
  f.triangularView<Eigen::Upper>() = qr.matrixQR().topRows(u);
  const double floor = std::numeric_limits<double>::epsilon() * f.diagonal().cwiseAbs().maxCoeff();
  if (!(floor > 0.0)) return false;
  for (int k = 0; k < u; ++k) {
    if (std::abs(f(k, k)) < floor) f(k, k) = f(k, k) < 0.0 ? -floor : floor;
  }
  MatrixU ata(u, u);
  ata.noalias() = f.transpose().lazyProduct(f);
  return FastNullSpace(ata, f, /*sigma1_from_factor=*/true, tolerance, sigma2_floor, sol);
}

// From the normal matrix: Cholesky of A^T A + 1e-13 trace I (positive definite also when A is singular).
bool FastNullSpaceFromNormal(const Eigen::MatrixXd& normal, double tolerance, HomogeneousSolution* sol) {
  if (normal.rows() > 18) return false;
  const MatrixU ata = normal.selfadjointView<Eigen::Lower>();
  MatrixU f = MatrixU::Zero(ata.rows(), ata.cols());
  if (!UpperCholesky(ata, 1e-13 * ata.trace(), &f)) return false;
  return FastNullSpace(ata, f, /*sigma1_from_factor=*/false, tolerance, tolerance, sol);
}

const char* ClassName(const LinearEssentialSpec& spec) { return CameraClassName(spec.camera_class); }

}  // namespace

Matrix6d EmbedUnknowns(const LinearEssentialSpec& spec, const Eigen::VectorXd& theta) {
  CHECK_EQ(theta.size(), spec.num_unknowns);
  Matrix6d e = Matrix6d::Zero();
  for (int k = 0; k < spec.num_unknowns; ++k) {
    const LinearEssentialSpec::Unknown& u = spec.unknowns[k];
    if (u.kind == 0) {
      e(u.r, u.c) = theta(k);
    } else {
      e(u.r, u.c + 3) = theta(k);
      e(u.r + 3, u.c) = theta(k);
    }
  }
  return e;
}

Eigen::VectorXd ExtractUnknowns(const LinearEssentialSpec& spec, const Matrix6d& e_n) {
  bool kept[6] = {false, false, false, false, false, false};
  for (int j = 0; j < spec.reduced_size; ++j) kept[spec.reduced_indices[j]] = true;
  Eigen::VectorXd theta(spec.num_unknowns);
  for (int k = 0; k < spec.num_unknowns; ++k) {
    const LinearEssentialSpec::Unknown& u = spec.unknowns[k];
    if (u.kind == 0) {
      theta(k) = e_n(u.r, u.c);
      continue;
    }
    // An R entry sits in the upper-right and the lower-left block; average the places inside the
    // reduced matrix (an unknown of the class has at least one).
    double sum = 0.0;
    int count = 0;
    if (kept[u.r] && kept[u.c + 3]) sum += e_n(u.r, u.c + 3), ++count;
    if (kept[u.r + 3] && kept[u.c]) sum += e_n(u.r + 3, u.c), ++count;
    theta(k) = count > 0 ? sum / count : 0.0;
  }
  return theta;
}

Matrix6d EmbedReducedMatrix(const LinearEssentialSpec& spec, const Eigen::MatrixXd& reduced) {
  const int k = spec.reduced_size;
  CHECK(reduced.rows() == k && reduced.cols() == k);
  Matrix6d e = Matrix6d::Zero();
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) e(spec.reduced_indices[i], spec.reduced_indices[j]) = reduced(i, j);
  }
  return e;
}

Eigen::MatrixXd ReducedMatrix(const LinearEssentialSpec& spec, const Matrix6d& e_n) {
  const int k = spec.reduced_size;
  Eigen::MatrixXd m(k, k);
  for (int i = 0; i < k; ++i) {
    for (int j = 0; j < k; ++j) m(i, j) = e_n(spec.reduced_indices[i], spec.reduced_indices[j]);
  }
  return m;
}

int SolveLinearEssential(const LinearEssentialSpec& spec, const std::vector<PluckerLine>& rays1,
                         const std::vector<PluckerLine>& rays2, const LinearEssentialOptions& options,
                         std::vector<ReducedEssential>* solutions, LinearEssentialDiagnostics* diagnostics) {
  solutions->clear();
  LinearEssentialDiagnostics local;
  LinearEssentialDiagnostics& d = diagnostics ? *diagnostics : local;
  d = LinearEssentialDiagnostics();
  d.camera_class = spec.camera_class;
  const int u = spec.num_unknowns;
  d.num_unknowns = u;
  d.num_correspondences = static_cast<int>(rays1.size());

  std::string why;
  if (!options.IsValid(&why)) {
    d.status = Status(StatusCode::kInvalidArgument, "invalid options: " + why);
    return 0;
  }
  if (rays1.size() != rays2.size()) {
    d.status = Status(StatusCode::kInvalidArgument, "rays1 and rays2 differ in size (" + std::to_string(rays1.size()) +
                                                        " vs " + std::to_string(rays2.size()) + ")");
    return 0;
  }
  const int n = static_cast<int>(rays1.size());
  if (n < u - 1) {
    d.status = Status(StatusCode::kUnderdetermined,
                      std::string(ClassName(spec)) + " linear solver needs at least " + std::to_string(u - 1) +
                          " correspondences, got " + std::to_string(n));
    return 0;
  }
  LineMatrix lines1, lines2;
  if (!NormalizeLines(rays1, &lines1, &why) || !NormalizeLines(rays2, &lines2, &why)) {
    d.status = Status(StatusCode::kInvalidArgument, why);
    return 0;
  }

  // Conditioning (frame moves the canonical form allows, then a common scale).
  double scale = 1.0;
  if (options.condition_data) {
    d.conditioning_shift1 = ConditioningShift(lines1, spec.shift_along_z_only);
    d.conditioning_shift2 = ConditioningShift(lines2, spec.shift_along_z_only);
    // Length scale of the input, to tell a genuinely small spread from cancellation.
    const double reference = std::sqrt((lines1.rightCols<3>().squaredNorm() + lines2.rightCols<3>().squaredNorm()) /
                                       (2.0 * n)) +
                             d.conditioning_shift1.norm() + d.conditioning_shift2.norm();
    ShiftAndScale(d.conditioning_shift1, 1.0, &lines1);
    ShiftAndScale(d.conditioning_shift2, 1.0, &lines2);
    const double sum_sq = lines1.rightCols<3>().squaredNorm() + lines2.rightCols<3>().squaredNorm();
    const double rms = std::sqrt(sum_sq / (2.0 * n));
    // Lines (nearly) through the new origins (central data): what is left of b is round-off, which must
    // not be blown up to unit size; scale by the input's own length then.
    if (rms > 1e-8 * reference && std::isfinite(1.0 / rms)) {
      scale = 1.0 / rms;
    } else if (reference > 0.0 && std::isfinite(1.0 / reference)) {
      scale = 1.0 / reference;
    }
    lines1.rightCols<3>() *= scale;
    lines2.rightCols<3>() *= scale;
  }
  d.conditioning_scale = scale;
  // Coordinates the reduced form drops are zero in the canonical frame; drop them exactly.
  {
    bool kept[6] = {false, false, false, false, false, false};
    for (int j = 0; j < spec.reduced_size; ++j) kept[spec.reduced_indices[j]] = true;
    for (int j = 0; j < 6; ++j) {
      if (kept[j]) continue;
      lines1.col(j).setZero();
      lines2.col(j).setZero();
    }
  }

  // Ray-space dimension of each view.
  const Eigen::VectorXd rs1 = RaySpaceSingularValues(spec, lines1, options.ray_space_tolerance);
  const Eigen::VectorXd rs2 = RaySpaceSingularValues(spec, lines2, options.ray_space_tolerance);
  d.ray_space_singular_value1 = rs1(0);
  d.ray_space_singular_value2 = rs2(0);
  // A single value means the fast path found full rank.
  d.ray_space_rank1 = rs1.size() == 1 ? spec.reduced_size
                                      : static_cast<int>((rs1.array() > options.ray_space_tolerance).count());
  d.ray_space_rank2 = rs2.size() == 1 ? spec.reduced_size
                                      : static_cast<int>((rs2.array() > options.ray_space_tolerance).count());

  // The homogeneous system: the fast solve (triangular factor + inverse iteration), and the reference
  // decompositions of null_space.h when the fast one cannot vouch for a 1-D null space.
  d.used_normal_equations = n >= options.min_correspondences_for_normal_equations;
  HomogeneousSolution sol;
  Eigen::MatrixXd design;
  std::optional<NormalEquations> normal;  // only built for the fallback / special-pose basis
  Eigen::MatrixXd normal_cond;            // A^T A, if options.compute_normal_matrix
  bool fast_ok = false;
  if (d.used_normal_equations) {
    // Lower triangle of A^T A, entry by entry as dot products of design columns (contiguous, vectorised;
    // for u <= 18 this beats the packing of a general rank-k update).
    Eigen::MatrixXd ata = Eigen::MatrixXd::Zero(u, u);
    for (int first = 0; first < n; first += kChunk) {
      FillDesign(spec, lines1, lines2, first, std::min(kChunk, n - first), &design);
      for (int i = 0; i < u; ++i) {
        for (int j = 0; j <= i; ++j) ata(i, j) += design.col(i).dot(design.col(j));
      }
    }
    if (options.compute_normal_matrix) normal_cond = ata.selfadjointView<Eigen::Lower>();
    if (!options.full_spectrum) {
      fast_ok = FastNullSpaceFromNormal(ata, options.normal_equations_nullity_tolerance, &sol);
    }
    if (!fast_ok) {
      normal.emplace(u);
      for (int first = 0; first < n; first += kChunk) {
        FillDesign(spec, lines1, lines2, first, std::min(kChunk, n - first), &design);
        for (int i = 0; i < design.rows(); ++i) normal->AddRow(design.row(i));
      }
      sol = SolveHomogeneous(*normal, options.normal_equations_nullity_tolerance);
    }
  } else {
    FillDesign(spec, lines1, lines2, 0, n, &design);
    if (options.compute_normal_matrix) normal_cond = design.transpose() * design;
    if (!options.full_spectrum) {
      fast_ok = FastNullSpaceFromDesign(design, options.svd_nullity_tolerance,
                                        options.normal_equations_nullity_tolerance, &sol);
    }
    if (!fast_ok) sol = SolveHomogeneousFromDesign(design, options.svd_nullity_tolerance);
  }
  d.nullity = sol.nullity;
  d.singular_values = sol.singular_values;
  if (!sol.null_vector.allFinite() || !sol.singular_values.allFinite()) {
    d.status = Status(StatusCode::kDegenerate, "the linear system is not finite");
    return 0;
  }

  const Matrix6d a1 = ConditioningMatrix(d.conditioning_shift1, scale);
  const Matrix6d a2 = ConditioningMatrix(d.conditioning_shift2, scale);
  Eigen::VectorXd theta;
  if (sol.nullity >= 2) {
    bool special = false;
    if (sol.nullity == 2 && spec.special_pose != nullptr) {
      // Basis of the 2-D null space (conditioned), mapped to the caller's frames and orthonormalised.
      Eigen::MatrixXd basis(u, 2);
      if (d.used_normal_equations) {
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(normal->Matrix());
        basis = eig.eigenvectors().leftCols(2);
      } else {
        Eigen::MatrixXd square = design;
        if (n < u) {
          square = Eigen::MatrixXd::Zero(u, u);
          square.topRows(n) = design;
        }
        const Eigen::JacobiSVD<Eigen::MatrixXd> svd(square, Eigen::ComputeThinV);
        basis = svd.matrixV().rightCols(2);
      }
      for (int j = 0; j < 2; ++j) basis.col(j) = UndoConditioning(spec, a1, a2, basis.col(j));
      const Eigen::HouseholderQR<Eigen::MatrixXd> qr(basis);
      const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(u, 2);
      special = spec.special_pose(q, &theta);
    }
    if (!special) {
      std::ostringstream msg;
      msg << ClassName(spec) << " linear system has a null space of dimension " << sol.nullity
          << " (1 expected): degenerate configuration";
      if (spec.camera_class == CameraClass::kNonCentral) {
        msg << " or data of a special class (MATH.md §3: axial 2/7, x-slit 5/8, central 10/14)";
      } else {
        msg << " or data of a more special class";
      }
      d.status = Status(StatusCode::kDegenerate, msg.str());
      return 0;
    }
    d.special_pose = spec.special_pose_kind;
  } else {
    const int k = spec.reduced_size;
    if (d.ray_space_rank1 < k || d.ray_space_rank2 < k) {
      std::ostringstream msg;
      msg << "the rays of view " << (d.ray_space_rank1 < k ? 1 : 2) << " span only "
          << std::min(d.ray_space_rank1, d.ray_space_rank2) << " of the " << k
          << " dimensions of the " << ClassName(spec)
          << " ray space: they belong to a more special class (use its solver)";
      d.status = Status(StatusCode::kDegenerate, msg.str());
      return 0;
    }
    theta = UndoConditioning(spec, a1, a2, sol.null_vector);
  }
  const double norm = theta.norm();
  if (!(norm > 0.0) || !theta.allFinite()) {
    d.status = Status(StatusCode::kDegenerate, "the null vector vanished when mapped back to the input frames");
    return 0;
  }
  theta /= norm;
  FixSign(&theta);
  if (options.compute_normal_matrix) {
    // theta_cond = V theta (E_cond = s A2^-T E_n A1^-1), so the algebraic cost theta_cond^T (A^T A) theta_cond
    // is theta^T V^T (A^T A) V theta.
    const Matrix6d a1_inv = a1.inverse(), a2_inv = a2.inverse();
    Eigen::MatrixXd v(u, u);
    for (int k = 0; k < u; ++k) {
      v.col(k) = ExtractUnknowns(spec, scale * a2_inv.transpose() * EmbedUnknowns(spec, Eigen::VectorXd::Unit(u, k)) *
                                           a1_inv);
    }
    d.normal_matrix = v.transpose() * normal_cond * v;
  }

  ReducedEssential out;
  out.camera_class = spec.camera_class;
  out.unknowns = theta;
  out.matrix = ReducedMatrix(spec, EmbedUnknowns(spec, theta));
  out.null_singular_value = sol.singular_values(0);
  out.next_singular_value = u > 1 ? sol.singular_values(1) : 0.0;
  out.num_correspondences = n;
  solutions->push_back(out);
  d.status = Status::Ok();
  return 1;
}

}  // namespace internal

namespace {

internal::LinearEssentialSpec MakeNoncentralSpec() {
  internal::LinearEssentialSpec spec;
  spec.camera_class = CameraClass::kNonCentral;
  spec.num_unknowns = 18;
  spec.reduced_size = 6;
  for (int j = 0; j < 6; ++j) spec.reduced_indices[j] = j;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      spec.unknowns[3 * r + c] = {0, r, c};
      spec.unknowns[9 + 3 * r + c] = {1, r, c};
    }
  }
  return spec;
}

const internal::LinearEssentialSpec& NoncentralSpec() {
  static const internal::LinearEssentialSpec spec = MakeNoncentralSpec();
  return spec;
}

}  // namespace

int EssentialNoncentral17pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                            std::vector<ReducedEssential>* solutions) {
  return EssentialNoncentral17pt(rays1, rays2, LinearEssentialOptions(), solutions, nullptr);
}

int EssentialNoncentral17pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                            const LinearEssentialOptions& options, std::vector<ReducedEssential>* solutions,
                            LinearEssentialDiagnostics* diagnostics) {
  return internal::SolveLinearEssential(NoncentralSpec(), rays1, rays2, options, solutions, diagnostics);
}

Eigen::VectorXd EssentialNoncentralUnknowns(const Rigid3d& cam2_from_cam1) {
  return internal::ExtractUnknowns(NoncentralSpec(), GeneralizedEssentialFromPose(cam2_from_cam1));
}

Matrix6d EssentialNoncentralMatrixFromUnknowns(const Eigen::VectorXd& theta) {
  return internal::EmbedUnknowns(NoncentralSpec(), theta);
}

Eigen::VectorXd EssentialNoncentralUnknownsFromMatrix(const Eigen::MatrixXd& e_n) {
  CHECK(e_n.rows() == 6 && e_n.cols() == 6);
  return internal::ExtractUnknowns(NoncentralSpec(), e_n);
}

}  // namespace ncsfm
