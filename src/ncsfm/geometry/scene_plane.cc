#include "ncsfm/geometry/scene_plane.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "ncsfm/geometry/triangulation.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

double Angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

// The same plane with distance >= 0 (n and d negated if needed).
ScenePlane WithNonNegativeDistance(ScenePlane plane) {
  if (plane.distance < 0.0) {
    plane.normal = -plane.normal;
    plane.distance = -plane.distance;
  }
  return plane;
}

// The least-squares plane of the points (normal: the eigenvector of the smallest eigenvalue of their scatter).
ScenePlane LeastSquaresPlane(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) scatter += (p - centroid) * (p - centroid).transpose();
  ScenePlane plane;
  plane.normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0).normalized();
  plane.distance = plane.normal.dot(centroid);
  return WithNonNegativeDistance(plane);
}

}  // namespace

bool ScenePlane::IsValid() const {
  return normal.allFinite() && std::isfinite(distance) && std::abs(normal.norm() - 1.0) <= 1e-9;
}

ScenePlane PlaneInView2(const ScenePlane& plane_in_view1, const Rigid3d& cam2_from_cam1) {
  ScenePlane p;
  p.normal = cam2_from_cam1.rotation * plane_in_view1.normal;
  p.distance = plane_in_view1.distance + p.normal.dot(cam2_from_cam1.translation);
  return p;
}

bool IntersectRayWithPlane(const Ray& ray, const ScenePlane& plane, Eigen::Vector3d* point) {
  const double along = plane.normal.dot(ray.direction);
  if (!(std::abs(along) > 1e-12 * ray.direction.norm())) return false;  // parallel, zero or NaN
  const double s = (plane.distance - plane.normal.dot(ray.origin)) / along;
  if (!(s > 0.0) || !std::isfinite(s)) return false;
  const Eigen::Vector3d x = ray.origin + s * ray.direction;
  if (!x.allFinite()) return false;
  *point = x;
  return true;
}

int PlanarPoint(const Rigid3d& cam2_from_cam1, const ScenePlane& plane, const Ray& ray1, const Ray& ray2,
                Eigen::Vector3d* point) {
  Eigen::Vector3d x1, y2;
  const bool hit1 = IntersectRayWithPlane(ray1, plane, &x1);
  const bool hit2 = IntersectRayWithPlane(ray2, PlaneInView2(plane, cam2_from_cam1), &y2);
  if (hit2) y2 = cam2_from_cam1.rotation.transpose() * (y2 - cam2_from_cam1.translation);  // into frame 1
  if (hit1 && hit2) {
    *point = 0.5 * (x1 + y2);
  } else if (hit1 || hit2) {
    *point = hit1 ? x1 : y2;
  }
  return hit1 + hit2;
}

double PlanarAngularError(const Rigid3d& cam2_from_cam1, const ScenePlane& plane, const Ray& ray1, const Ray& ray2) {
  Eigen::Vector3d m;
  if (PlanarPoint(cam2_from_cam1, plane, ray1, ray2, &m) < 2) return M_PI;
  const Eigen::Matrix3d& r = cam2_from_cam1.rotation;
  const Eigen::Vector3d& t = cam2_from_cam1.translation;
  return std::max(Angle(ray1.direction, m - ray1.origin), Angle(ray2.direction, r * m + t - ray2.origin));
}

bool FitScenePlane(const Rigid3d& cam2_from_cam1, const std::vector<Ray>& rays1, const std::vector<Ray>& rays2,
                   const std::vector<char>& mask, double max_error, uint64_t seed, ScenePlaneFit* fit,
                   int num_samples) {
  const size_t n = rays1.size();
  if (rays2.size() != n || mask.size() != n || !(max_error > 0.0)) return false;
  const Rigid3d cam1_from_cam2 = cam2_from_cam1.Inverse();
  std::vector<Eigen::Vector3d> points;
  std::vector<double> ranges;  // from the ray-1 origin
  for (size_t i = 0; i < n; ++i) {
    if (!mask[i]) continue;
    TwoRayTriangulation tri;
    if (!TriangulateMidpoint(rays1[i], rays2[i].Transformed(cam1_from_cam2), &tri) || !tri.in_front() ||
        !tri.point.allFinite()) {
      continue;
    }
    points.push_back(tri.point);
    ranges.push_back((tri.point - rays1[i].origin).norm());
  }
  const size_t m = points.size();
  if (m < 3) return false;
  // A point is near a plane if its distance from it, seen from its ray-1 origin, is below max_error: a dot
  // product per point and sample, where PlanarAngularError costs two intersections and two angles.
  auto near = [&](const ScenePlane& p, size_t k) {
    return std::abs(p.normal.dot(points[k]) - p.distance) < max_error * ranges[k];
  };
  Random rng(seed);
  ScenePlane best;
  int best_count = -1;
  for (int s = 0; s < num_samples; ++s) {
    const size_t a = rng.UniformInt(m);
    const size_t b = rng.UniformInt(m);
    const size_t c = rng.UniformInt(m);
    const Eigen::Vector3d normal = (points[b] - points[a]).cross(points[c] - points[a]);
    if (!(normal.norm() > 1e-12 * (points[b] - points[a]).squaredNorm())) continue;  // repeated or collinear
    ScenePlane p;
    p.normal = normal.normalized();
    p.distance = p.normal.dot(points[a]);
    int count = 0;
    for (size_t k = 0; k < m; ++k) count += near(p, k);
    if (count > best_count) {
      best_count = count;
      best = p;
    }
  }
  if (best_count < 3) return false;
  std::vector<Eigen::Vector3d> support;
  for (size_t k = 0; k < m; ++k) {
    if (near(best, k)) support.push_back(points[k]);
  }
  ScenePlaneFit out;
  out.plane = LeastSquaresPlane(support);
  out.inlier_mask.assign(n, 0);
  for (size_t i = 0; i < n; ++i) {
    out.inlier_mask[i] = PlanarAngularError(cam2_from_cam1, out.plane, rays1[i], rays2[i]) < max_error;
    out.num_inliers += out.inlier_mask[i];
    out.num_supporting += out.inlier_mask[i] && mask[i];
  }
  *fit = std::move(out);
  return true;
}

}  // namespace ncsfm
