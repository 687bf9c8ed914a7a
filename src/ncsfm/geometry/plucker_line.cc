#include "ncsfm/geometry/plucker_line.h"

#include <cmath>

#include "ncsfm/geometry/skew.h"

namespace ncsfm {

PluckerLine PluckerLine::Normalized() const {
  const double na = a_.norm();
  if (na > 0.0) return PluckerLine(a_ / na, b_ / na);
  const double nb = b_.norm();
  if (nb > 0.0) return PluckerLine(a_, b_ / nb);
  return *this;
}

PluckerLine PluckerLine::Transformed(const Rigid3d& b_from_a) const {
  const Eigen::Vector3d ra = b_from_a.rotation * a_;
  return PluckerLine(ra, b_from_a.rotation * b_ - b_from_a.translation.cross(ra));
}

Matrix6d LineTransformMatrix(const Rigid3d& b_from_a) {
  Matrix6d t6 = Matrix6d::Zero();
  t6.topLeftCorner<3, 3>() = b_from_a.rotation;
  t6.bottomRightCorner<3, 3>() = b_from_a.rotation;
  t6.bottomLeftCorner<3, 3>() = -Skew(b_from_a.translation) * b_from_a.rotation;
  return t6;
}

bool ClosestPointsBetweenLines(const PluckerLine& l1, const PluckerLine& l2, Eigen::Vector3d* p1,
                               Eigen::Vector3d* p2, double parallel_tol) {
  const Eigen::Vector3d& a1 = l1.direction();
  const Eigen::Vector3d& a2 = l2.direction();
  if (a1.squaredNorm() == 0.0 || a2.squaredNorm() == 0.0) return false;
  const Eigen::Vector3d q1 = l1.ClosestPointToOrigin();
  const Eigen::Vector3d q2 = l2.ClosestPointToOrigin();
  const Eigen::Vector3d n = a1.cross(a2);
  if (n.norm() <= parallel_tol * a1.norm() * a2.norm()) {
    *p1 = q1;
    *p2 = l2.ProjectPoint(q1);
    return true;
  }
  // Solve q1 + s a1 + (perp) = q2 + u a2 in the least-squares sense.
  const Eigen::Vector3d w = q2 - q1;
  const double nn = n.squaredNorm();
  const double s = w.cross(a2).dot(n) / nn;
  const double u = w.cross(a1).dot(n) / nn;
  *p1 = q1 + s * a1;
  *p2 = q2 + u * a2;
  return true;
}

double DistanceBetweenLines(const PluckerLine& l1, const PluckerLine& l2, double parallel_tol) {
  Eigen::Vector3d p1, p2;
  if (!ClosestPointsBetweenLines(l1, l2, &p1, &p2, parallel_tol)) return std::nan("");
  return (p1 - p2).norm();
}

}  // namespace ncsfm
