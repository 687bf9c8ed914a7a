#include "ncsfm/geometry/rigid3.h"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {

double RotationAngleBetween(const Eigen::Matrix3d& r_a, const Eigen::Matrix3d& r_b) {
  // atan2 of |sin| and cos is accurate over the whole range, unlike acos of the trace.
  const Eigen::Matrix3d d = r_a.transpose() * r_b;
  const double c = 0.5 * (d.trace() - 1.0);
  const Eigen::Vector3d s(d(2, 1) - d(1, 2), d(0, 2) - d(2, 0), d(1, 0) - d(0, 1));
  return std::atan2(0.5 * s.norm(), c);
}

double AngleBetweenVectors(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

Eigen::Matrix3d ProjectToSO3(const Eigen::Matrix3d& m) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

}  // namespace ncsfm
