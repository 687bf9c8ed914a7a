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
  const double e1 = AngleBetweenVectors(moved.direction, t.point - moved.origin);
  const double e2 = AngleBetweenVectors(ray2.direction, t.point - ray2.origin);
  return std::max(e1, e2);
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
