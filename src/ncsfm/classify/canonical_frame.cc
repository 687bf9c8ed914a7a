#include "ncsfm/classify/canonical_frame.h"

#include <cmath>

namespace ncsfm {
namespace {

bool AllFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

constexpr double kTiny = 1e-12;

// Rotation whose rows are x, y, z.
Eigen::Matrix3d RowsToRotation(const Eigen::Vector3d& x, const Eigen::Vector3d& y, const Eigen::Vector3d& z) {
  Eigen::Matrix3d r;
  r.row(0) = x.transpose();
  r.row(1) = y.transpose();
  r.row(2) = z.transpose();
  return r;
}

bool FiniteLine(const PluckerLine& l) {
  return AllFinite(l.direction()) && AllFinite(l.moment()) && l.direction().norm() > kTiny * (1.0 + l.moment().norm());
}

}  // namespace

bool CanonicalFrameCentralFinite(const Eigen::Vector3d& centre, CanonicalFrame* frame) {
  if (!AllFinite(centre)) return false;
  CanonicalFrame f;
  f.camera_class = CameraClass::kCentralFinite;
  f.canonical_from_local = Rigid3d(Eigen::Matrix3d::Identity(), -centre);
  f.centre = centre;
  *frame = f;
  return true;
}

bool CanonicalFrameCentralInfinite(const Eigen::Vector3d& direction, CanonicalFrame* frame) {
  if (!AllFinite(direction) || direction.norm() <= kTiny) return false;
  const Eigen::Vector3d z = direction.normalized();
  const Eigen::Vector3d x = z.unitOrthogonal();
  CanonicalFrame f;
  f.camera_class = CameraClass::kCentralInfinite;
  f.canonical_from_local = Rigid3d(RowsToRotation(x, z.cross(x), z), Eigen::Vector3d::Zero());
  f.direction = z;
  *frame = f;
  return true;
}

bool CanonicalFrameAxialFinite(const PluckerLine& axis, CanonicalFrame* frame) {
  if (!FiniteLine(axis)) return false;
  const Eigen::Vector3d z = axis.direction().normalized();
  const Eigen::Vector3d x = z.unitOrthogonal();
  const Eigen::Matrix3d r = RowsToRotation(x, z.cross(x), z);
  CanonicalFrame f;
  f.camera_class = CameraClass::kAxialFinite;
  f.canonical_from_local = Rigid3d(r, -r * axis.ClosestPointToOrigin());
  f.axis = axis.Normalized();
  *frame = f;
  return true;
}

bool CanonicalFrameAxialInfinite(const Eigen::Vector3d& n, CanonicalFrame* frame) {
  if (!AllFinite(n) || n.norm() <= kTiny) return false;
  const Eigen::Vector3d x = n.normalized();
  const Eigen::Vector3d y = x.unitOrthogonal();
  CanonicalFrame f;
  f.camera_class = CameraClass::kAxialInfinite;
  f.canonical_from_local = Rigid3d(RowsToRotation(x, y, x.cross(y)), Eigen::Vector3d::Zero());
  f.axis = PluckerLine::AtInfinity(x);
  *frame = f;
  return true;
}

bool CanonicalFrameXSlit(const PluckerLine& slit_a, const PluckerLine& slit_b, CanonicalFrame* frame) {
  if (!FiniteLine(slit_a) || !FiniteLine(slit_b)) return false;
  const PluckerLine a = slit_a.Normalized(), b = slit_b.Normalized();
  if (a.direction().cross(b.direction()).norm() < 1e-9) return false;  // parallel slits meet at infinity
  Eigen::Vector3d pa, pb;
  if (!ClosestPointsBetweenLines(a, b, &pa, &pb)) return false;
  const Eigen::Vector3d z = a.direction();
  // pB - pA is ⟂ A in exact arithmetic; round-off in the feet leaves a component along z that is large
  // relative to a short perpendicular (nearly meeting slits), so remove it to keep R orthonormal.
  Eigen::Vector3d perpendicular = pb - pa;
  perpendicular -= perpendicular.dot(z) * z;
  const double y_len = perpendicular.norm();
  // The slits meet if their distance is round-off of the feet, so the test is relative to the feet's
  // size only (no absolute length: slits 1e-9 apart in slits 1e-9 from the origin are a valid x-slit).
  if (!(y_len > 1e-9 * (pa.norm() + pb.norm()))) return false;
  const Eigen::Vector3d y = perpendicular / y_len;
  const Eigen::Vector3d x = y.cross(z);
  const Eigen::Matrix3d r = RowsToRotation(x, y, z);
  const Eigen::Vector3d db = r * b.direction();  // (X, ~0, Z)
  if (std::abs(db.x()) < 1e-12) return false;
  CanonicalFrame f;
  f.camera_class = CameraClass::kXSlitFiniteFinite;
  f.canonical_from_local = Rigid3d(r, -r * pa);
  f.y = y_len;
  f.w = y_len * db.z() / db.x();
  f.axis = a;
  f.second_axis = b;
  *frame = f;
  return true;
}

bool CanonicalFrameXSlitInfinite(const PluckerLine& slit_a, const Eigen::Vector3d& n, CanonicalFrame* frame) {
  if (!FiniteLine(slit_a) || !AllFinite(n) || n.norm() <= kTiny) return false;
  const PluckerLine a = slit_a.Normalized();
  const Eigen::Vector3d z = a.direction();
  Eigen::Vector3d nn = n.normalized();
  if (std::abs(nn.dot(z)) < 1e-9) return false;  // n ⟂ A: the slits meet
  if (nn.dot(z) < 0) nn = -nn;                   // fix the sign convention: n_c3 > 0
  // Near n ∥ A the subtraction cancels: perp keeps a component along z of relative size 1e-16 / |perp|,
  // so project once more to keep y ⟂ z (and R orthonormal) to round-off.
  Eigen::Vector3d perp = nn - nn.dot(z) * z;
  perp -= perp.dot(z) * z;
  const bool parallel = perp.norm() <= 1e-12;
  const Eigen::Vector3d y = parallel ? z.unitOrthogonal() : Eigen::Vector3d(perp.normalized());
  const Eigen::Vector3d x = y.cross(z);
  const Eigen::Matrix3d r = RowsToRotation(x, y, z);
  const Eigen::Vector3d nc = r * nn;
  CanonicalFrame f;
  f.camera_class = CameraClass::kXSlitFiniteInfinite;
  f.canonical_from_local = Rigid3d(r, -r * a.ClosestPointToOrigin());
  // n_c2 = |perp| >= 0 by construction; in the parallel case y is arbitrary and W is 0.
  f.w = parallel ? 0.0 : -std::abs(nc.y()) / nc.z();
  f.axis = a;
  f.second_axis = PluckerLine::AtInfinity(nn);
  *frame = f;
  return true;
}

CanonicalFrame CanonicalFrameNonCentral() {
  CanonicalFrame f;
  f.camera_class = CameraClass::kNonCentral;
  return f;
}

}  // namespace ncsfm
