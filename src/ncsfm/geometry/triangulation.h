#ifndef NCSFM_GEOMETRY_TRIANGULATION_H_
#define NCSFM_GEOMETRY_TRIANGULATION_H_

#include <vector>

#include <Eigen/Core>

#include "ncsfm/geometry/plucker_line.h"

namespace ncsfm {

// Triangulation of generalised rays: every ray has its own origin, all rays in ONE common frame
// (move a view's rays with Ray::Transformed(b_from_a) first). Depths are signed distances along each
// ray's direction from its origin, in units of |direction|: the point is in front of ray i iff
// depth_i > 0 (shared/RAYFILE.md: the scene lies along +d).

struct TwoRayTriangulation {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // midpoint of the common perpendicular
  double depth1 = 0.0;                              // point1 = origin1 + depth1 * direction1
  double depth2 = 0.0;
  double gap = 0.0;                                 // distance between the two rays' closest points
  bool in_front() const { return depth1 > 0.0 && depth2 > 0.0; }
};

// Midpoint method. Returns false if the rays are parallel within parallel_tol (sine of their angle),
// or any input is non-finite or has a zero direction; *out is then untouched.
bool TriangulateMidpoint(const Ray& ray1, const Ray& ray2, TwoRayTriangulation* out, double parallel_tol = 1e-12);

struct MultiRayTriangulation {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  std::vector<double> depths;      // per ray, as above
  double rms_distance = 0.0;       // RMS distance of the point from the rays (lines)
  int num_behind = 0;              // rays with depth <= 0
};

// Linear least squares over N >= 2 rays: the point minimising the sum of squared distances to the
// lines, sum_i (I - d_i d_i^T)(X - o_i) = 0 with unit d_i. Returns false if the normal matrix is
// (nearly) singular, i.e. all rays are parallel (relative condition below cond_tol), or on bad input.
bool TriangulateRays(const std::vector<Ray>& rays, MultiRayTriangulation* out, double cond_tol = 1e-12);

}  // namespace ncsfm

#endif  // NCSFM_GEOMETRY_TRIANGULATION_H_
