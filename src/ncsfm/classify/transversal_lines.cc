#include "ncsfm/classify/transversal_lines.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

namespace ncsfm {
namespace internal {
namespace {

// Scales v to norm `target`, or picks a direction if v = 0 (every direction is then equally near).
Eigen::Vector3d WithNorm(const Eigen::Vector3d& v, double target, const Eigen::Vector3d& fallback) {
  const double n = v.norm();
  if (n > 0.0) return v * (target / n);
  return fallback.unitOrthogonal() * target;
}

}  // namespace

Vector6d ProjectToKleinQuadric(const Vector6d& x) {
  const Eigen::Vector3d a = x.head<3>(), b = x.tail<3>();
  const Eigen::Vector3d u = (a + b) * M_SQRT1_2, v = (a - b) * M_SQRT1_2;
  const double nu = u.norm(), nv = v.norm();
  if (nu == 0.0 && nv == 0.0) return Vector6d::Zero();
  const double m = 0.5 * (nu + nv);
  const Eigen::Vector3d u2 = WithNorm(u, m, v), v2 = WithNorm(v, m, u);
  Vector6d y;
  y << (u2 + v2) * M_SQRT1_2, (u2 - v2) * M_SQRT1_2;
  return y.normalized();
}

Vector6d RefineTransversal(const Matrix6d& design, const Vector6d& x0, int max_iterations) {
  Vector6d x = ProjectToKleinQuadric(x0);
  if (x.squaredNorm() == 0.0) return x;
  double cost = (design * x).squaredNorm();
  for (int it = 0; it < max_iterations && cost > 0.0; ++it) {
    // Tangent directions: orthogonal to x (scale) and to K x (the quadric's normal at x). On the quadric
    // x . K x = 2 a.b = 0, so the two are orthogonal and both unit.
    Eigen::Matrix<double, 6, 2> normals;
    normals.col(0) = x;
    normals.col(1) << x.tail<3>(), x.head<3>();
    const Eigen::HouseholderQR<Eigen::Matrix<double, 6, 2>> qr(normals);
    const Eigen::Matrix<double, 6, 4> tangent = (qr.householderQ() * Matrix6d::Identity()).rightCols<4>();
    const Eigen::Matrix<double, 6, 4> jacobian = design * tangent;
    const Eigen::Vector4d step = jacobian.colPivHouseholderQr().solve(-design * x);
    const Vector6d next = ProjectToKleinQuadric(x + tangent * step);
    const double next_cost = (design * next).squaredNorm();
    if (!(next_cost < cost)) break;
    x = next;
    cost = next_cost;
    if (step.norm() < 1e-15) break;
  }
  return x;
}

PencilLines AnalysePencil(const Vector6d& x1, const Vector6d& x2, double tolerance) {
  Eigen::Matrix2d q;
  q(0, 0) = KleinForm(x1);
  q(1, 1) = KleinForm(x2);
  q(0, 1) = q(1, 0) = KleinProduct(x1, x2);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(q);
  PencilLines out;
  out.eigenvalues = eig.eigenvalues();
  const double lo = out.eigenvalues(0), hi = out.eigenvalues(1);
  const Eigen::Vector2d e_lo = eig.eigenvectors().col(0), e_hi = eig.eigenvectors().col(1);
  auto member = [&](const Eigen::Vector2d& s) -> Vector6d { return (s(0) * x1 + s(1) * x2).normalized(); };
  if (std::abs(lo) <= tolerance && std::abs(hi) <= tolerance) {
    out.type = PencilType::kAllLines;
    out.line1 = member(e_lo);
    out.line2 = member(e_hi);
  } else if (lo < -tolerance && hi > tolerance) {
    // q(alpha e_hi + beta e_lo) = hi alpha^2 + lo beta^2 = 0.
    out.type = PencilType::kTwoLines;
    const double alpha = std::sqrt(-lo), beta = std::sqrt(hi);
    out.line1 = member(alpha * e_hi + beta * e_lo);
    out.line2 = member(alpha * e_hi - beta * e_lo);
  } else if (std::abs(lo) <= tolerance || std::abs(hi) <= tolerance) {
    out.type = PencilType::kDoubleLine;
    out.line1 = member(std::abs(lo) <= std::abs(hi) ? e_lo : e_hi);
  } else {
    out.type = PencilType::kComplexPair;
  }
  return out;
}

}  // namespace internal
}  // namespace ncsfm
