#include "ncsfm/geometry/triangulation.h"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace {

bool ValidRay(const Ray& r) {
  return r.origin.allFinite() && r.direction.allFinite() && r.direction.squaredNorm() > 0.0;
}

}  // namespace

bool TriangulateMidpoint(const Ray& ray1, const Ray& ray2, TwoRayTriangulation* out, double parallel_tol) {
  // Non-finite and zero directions, and non-finite origins, are rejected by the tests below (a NaN or an
  // infinity reaches det or the depths; a zero direction makes det = 0) rather than checked up front: that
  // check was 4% of a RANSAC run, which scores every hypothesis through here.
  const Eigen::Vector3d& d1 = ray1.direction;
  const Eigen::Vector3d& d2 = ray2.direction;
  const Eigen::Vector3d w = ray2.origin - ray1.origin;
  // Minimise |o1 + s d1 - o2 - u d2|^2: [d1.d1, -d1.d2; d1.d2, -d2.d2] [s; u] = [d1.w; d2.w].
  const double a = d1.dot(d1), b = d1.dot(d2), c = d2.dot(d2);
  const double det = a * c - b * b;  // = |d1 x d2|^2
  if (!(det > parallel_tol * parallel_tol * a * c)) return false;
  const double e = d1.dot(w), f = d2.dot(w);
  const double s = (c * e - b * f) / det;
  const double u = (b * e - a * f) / det;
  if (!std::isfinite(s) || !std::isfinite(u)) return false;
  const Eigen::Vector3d p1 = ray1.origin + s * d1;
  const Eigen::Vector3d p2 = ray2.origin + u * d2;
  out->point = 0.5 * (p1 + p2);
  out->depth1 = s;
  out->depth2 = u;
  out->gap = (p1 - p2).norm();
  return true;
}

bool TriangulateRays(const std::vector<Ray>& rays, MultiRayTriangulation* out, double cond_tol) {
  if (rays.size() < 2) return false;
  Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (const Ray& r : rays) {
    if (!ValidRay(r)) return false;
    const Eigen::Vector3d d = r.direction.normalized();
    const Eigen::Matrix3d p = Eigen::Matrix3d::Identity() - d * d.transpose();
    a += p;
    rhs += p * r.origin;
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a);
  if (eig.eigenvalues()(0) <= cond_tol * eig.eigenvalues()(2)) return false;
  MultiRayTriangulation result;
  result.point = eig.eigenvectors() * (eig.eigenvectors().transpose() * rhs).cwiseQuotient(eig.eigenvalues());
  double sum_sq = 0.0;
  for (const Ray& r : rays) {
    const double depth = r.direction.dot(result.point - r.origin) / r.direction.squaredNorm();
    result.depths.push_back(depth);
    if (depth <= 0.0) ++result.num_behind;
    sum_sq += (r.origin + depth * r.direction - result.point).squaredNorm();
  }
  result.rms_distance = std::sqrt(sum_sq / static_cast<double>(rays.size()));
  *out = std::move(result);
  return true;
}

}  // namespace ncsfm
