#ifndef NCSFM_GEOMETRY_PLUCKER_LINE_H_
#define NCSFM_GEOMETRY_PLUCKER_LINE_H_

#include <Eigen/Core>

#include "ncsfm/geometry/rigid3.h"

namespace ncsfm {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// An (oriented) 3D line in Plücker coordinates, in Sturm's convention (MATH.md §1):
//   L = (a; b),  a = direction,  b = a x p  for any point p on the line.
// NOTE: b is MINUS the usual moment p x a. Never mix the two conventions; OpenGV-style
// (d, p x d) rays flip the sign of the -[t]x R block of the essential matrix.
// Invariant: a . b = 0 (Plücker constraint). The direction a is nonzero for finite lines; a = 0
// with b != 0 is a line at infinity (e.g. Sturm's infinite axes (0, n)).
// Orientation is kept: the direction's sign is meaningful (the scene lies along +a of a ray),
// and Normalized() scales by a positive factor only.
class PluckerLine {
 public:
  PluckerLine() : a_(Eigen::Vector3d::Zero()), b_(Eigen::Vector3d::Zero()) {}
  PluckerLine(const Eigen::Vector3d& a, const Eigen::Vector3d& b) : a_(a), b_(b) {}
  explicit PluckerLine(const Vector6d& l) : a_(l.head<3>()), b_(l.tail<3>()) {}

  // The line through `point` along `direction` (a = direction, b = direction x point).
  static PluckerLine FromPointAndDirection(const Eigen::Vector3d& point, const Eigen::Vector3d& direction) {
    return PluckerLine(direction, direction.cross(point));
  }
  // The line through p and then q: a = q - p, b = a x p = -(p x q).
  static PluckerLine FromTwoPoints(const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
    return FromPointAndDirection(p, q - p);
  }
  // The line at infinity of the planes with normal n: (0, n).
  static PluckerLine AtInfinity(const Eigen::Vector3d& n) { return PluckerLine(Eigen::Vector3d::Zero(), n); }

  const Eigen::Vector3d& direction() const { return a_; }
  const Eigen::Vector3d& moment() const { return b_; }  // Sturm's b = a x p
  Vector6d coordinates() const {
    Vector6d l;
    l << a_, b_;
    return l;
  }

  bool IsAtInfinity(double tol = 0.0) const { return a_.norm() <= tol * b_.norm(); }
  // a . b, zero for a valid line.
  double PluckerResidual() const { return a_.dot(b_); }
  // Scaled so that |a| = 1 (|b| = 1 for a line at infinity). The orientation is kept.
  PluckerLine Normalized() const;
  // Point of the line closest to the origin: (b x a) / |a|^2. Requires a finite line.
  Eigen::Vector3d ClosestPointToOrigin() const { return b_.cross(a_) / a_.squaredNorm(); }
  // p0 + s a / |a|.
  Eigen::Vector3d PointAt(double s) const { return ClosestPointToOrigin() + s * a_.normalized(); }

  // The same line in frame b, given b_from_a: (a, b) -> (R a, R b - [t]x R a). Exact, no scale.
  PluckerLine Transformed(const Rigid3d& b_from_a) const;

  // Distance of a point from the line: |a x x - b| / |a|.
  double DistanceToPoint(const Eigen::Vector3d& x) const { return (a_.cross(x) - b_).norm() / a_.norm(); }
  // Orthogonal projection of a point onto the line.
  Eigen::Vector3d ProjectPoint(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d p0 = ClosestPointToOrigin();
    return p0 + a_ * (a_.dot(x - p0) / a_.squaredNorm());
  }

 private:
  Eigen::Vector3d a_;
  Eigen::Vector3d b_;
};

// Sturm's intersection product (eq. 2): L2^T K L1 = a2 . b1 + b2 . a1, with K = [[0, I], [I, 0]].
// Zero iff the lines meet (or are parallel). For skew lines it equals det[A1 B1 A2 B2].
inline double IntersectionProduct(const PluckerLine& l1, const PluckerLine& l2) {
  return l2.direction().dot(l1.moment()) + l2.moment().dot(l1.direction());
}

// K = [[0, I], [I, 0]].
inline Matrix6d PluckerK() {
  Matrix6d k = Matrix6d::Zero();
  k.topRightCorner<3, 3>().setIdentity();
  k.bottomLeftCorner<3, 3>().setIdentity();
  return k;
}

// T6(R, t) = [[R, 0], [-[t]x R, R]]: lines in frame a -> lines in frame b, for b_from_a.
Matrix6d LineTransformMatrix(const Rigid3d& b_from_a);

// Closest points of two finite lines: p1 on l1 and p2 on l2 with |p1 - p2| minimal.
// For parallel lines (|a1 x a2| <= parallel_tol |a1||a2|) p1 is l1's point closest to the origin.
// Returns false if either line is at infinity.
bool ClosestPointsBetweenLines(const PluckerLine& l1, const PluckerLine& l2, Eigen::Vector3d* p1,
                               Eigen::Vector3d* p2, double parallel_tol = 1e-12);
// Distance between two finite lines (0 if they meet, the usual formula for parallel lines).
double DistanceBetweenLines(const PluckerLine& l1, const PluckerLine& l2, double parallel_tol = 1e-12);

// A ray: half-line origin + s * direction, s > 0 (shared/RAYFILE.md). The origin is where the
// light reaches the camera; angular errors are measured from it. The direction need not be unit.
struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();

  Ray() = default;
  Ray(const Eigen::Vector3d& o, const Eigen::Vector3d& d) : origin(o), direction(d) {}
  PluckerLine ToPlucker() const { return PluckerLine::FromPointAndDirection(origin, direction); }
  // The ray in frame b, given b_from_a.
  Ray Transformed(const Rigid3d& b_from_a) const {
    return Ray(b_from_a * origin, b_from_a.rotation * direction);
  }
};

}  // namespace ncsfm

#endif  // NCSFM_GEOMETRY_PLUCKER_LINE_H_
