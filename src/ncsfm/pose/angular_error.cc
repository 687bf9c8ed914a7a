#include "ncsfm/pose/angular_error.h"

#include <algorithm>
#include <cmath>

#include "ncsfm/geometry/triangulation.h"

namespace ncsfm {

double AngularError(const Rigid3d& cam2_from_cam1, const Ray& ray1, const Ray& ray2) {
  const Ray moved = ray1.Transformed(cam2_from_cam1);
  TwoRayTriangulation t;
  if (!TriangulateMidpoint(moved, ray2, &t, 1e-12)) {
    return AngleBetweenVectors(moved.direction, ray2.direction);
  }
  if (!t.in_front()) return M_PI;
  // The larger of the angles a_k = atan2(s_k, c_k) between each direction d_k and v_k = point - origin_k, with
  // one atan2 (the scoring of RANSAC hypotheses spends most of its time here): with K = |d1||v1||d2||v2|,
  // s1 c2 - c1 s2 = K sin(a1 - a2), and both angles lie in [0, pi/2) in front of the rays (d_k . v_k = depth_k
  // |d_k|^2 > 0, the midpoint's offset from each closest point being perpendicular to both directions), so its
  // sign orders them.
  const Eigen::Vector3d v1 = t.point - moved.origin, v2 = t.point - ray2.origin;
  const double s1 = moved.direction.cross(v1).norm(), c1 = moved.direction.dot(v1);
  const double s2 = ray2.direction.cross(v2).norm(), c2 = ray2.direction.dot(v2);
  return s1 * c2 - c1 * s2 >= 0.0 ? std::atan2(s1, c1) : std::atan2(s2, c2);
}

double UnsignedAngularGap(const Rigid3d& cam2_from_cam1, const Ray& ray1, const Ray& ray2) {
  const Ray moved = ray1.Transformed(cam2_from_cam1);
  TwoRayTriangulation t;
  if (!TriangulateMidpoint(moved, ray2, &t, 1e-12)) {
    return AngleBetweenVectors(moved.direction, ray2.direction);
  }
  const double depth = std::max(std::abs(t.depth1) * moved.direction.norm(), std::abs(t.depth2) * ray2.direction.norm());
  return depth > 0.0 ? std::atan2(t.gap, depth) : M_PI;
}

}  // namespace ncsfm
