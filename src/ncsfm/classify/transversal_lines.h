#ifndef NCSFM_CLASSIFY_TRANSVERSAL_LINES_H_
#define NCSFM_CLASSIFY_TRANSVERSAL_LINES_H_

#include <Eigen/Core>

#include "ncsfm/geometry/plucker_line.h"

// Helpers of ClassifyRays (classify_rays.h): lines meeting a set of rays (their transversals), handled as
// 6-vectors X = (X_a; X_b) in Sturm's convention (MATH.md §1). A ray L meets X iff L^T K X = a.X_b + b.X_a = 0,
// so the transversals of N rays are the 6-vectors that lie in the null space of the N x 6 matrix of
// K-products AND on the Klein quadric X^T K X = 2 X_a.X_b = 0 (MATH.md §7).
namespace ncsfm {
namespace internal {

// X^T K X = 2 X_a . X_b (zero iff X is a line).
inline double KleinForm(const Vector6d& x) { return 2.0 * x.head<3>().dot(x.tail<3>()); }
// X^T K Y = X_a . Y_b + X_b . Y_a (zero iff the lines X and Y meet, MATH.md §1 eq. 2).
inline double KleinProduct(const Vector6d& x, const Vector6d& y) {
  return x.head<3>().dot(y.tail<3>()) + x.tail<3>().dot(y.head<3>());
}

// The point of the Klein quadric nearest to x (Euclidean metric in R^6), scaled to unit norm.
// With u = (a + b)/sqrt2 and v = (a - b)/sqrt2 (an orthogonal change of coordinates) the quadric is
// |u| = |v|, and the nearest point rescales u and v to their mean norm. Returns 0 for x = 0.
Vector6d ProjectToKleinQuadric(const Vector6d& x);

// Refines x0 to a local minimum of |design * X|^2 / |X|^2 over the lines X (the Klein quadric), by
// Gauss-Newton steps in the quadric's tangent space, each followed by ProjectToKleinQuadric. `design` is
// the R factor of a QR decomposition of the rays' K-product rows: it has their Gram matrix, so
// |design * X|^2 = sum_i (row_i . X)^2. A step that does not lower the cost ends the
// iteration. Returns the refined line with unit norm (the sign of x0 is kept).
Vector6d RefineTransversal(const Matrix6d& design, const Vector6d& x0, int max_iterations = 20);

// The lines of the pencil spanned by two orthonormal 6-vectors x1, x2 (the 2-D null space of the
// K-product system of a linear congruence of rays): the zeros of the binary quadratic form
// q(s) = X(s)^T K X(s), X(s) = s1 x1 + s2 x2, |s| = 1. Eigenvalues of the 2 x 2 Gram matrix
// Q = [x_i^T K x_j] decide, with `tolerance` on their magnitude (|eigenvalue| <= 1 for unit vectors):
enum class PencilType {
  kTwoLines,     // eigenvalues of opposite signs: two real, skew lines (hyperbolic congruence: x-slit)
  kDoubleLine,   // one eigenvalue ~0: one double line (parabolic congruence: Yu-McMillan's pencil or
                 // twisted orthographic GLC, axial)
  kComplexPair,  // eigenvalues of one sign: no real line (elliptic congruence: the bilinear GLC)
  kAllLines,     // both ~0: every member is a line, i.e. a planar pencil (two intersecting lines)
};
struct PencilLines {
  PencilType type = PencilType::kComplexPair;
  Vector6d line1 = Vector6d::Zero();  // kTwoLines: both lines; kDoubleLine: line1 only (unit norm)
  Vector6d line2 = Vector6d::Zero();
  Eigen::Vector2d eigenvalues = Eigen::Vector2d::Zero();  // of Q, ascending
};
PencilLines AnalysePencil(const Vector6d& x1, const Vector6d& x2, double tolerance);

}  // namespace internal
}  // namespace ncsfm

#endif  // NCSFM_CLASSIFY_TRANSVERSAL_LINES_H_
