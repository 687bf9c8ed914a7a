#ifndef NCSFM_GEOMETRY_SKEW_H_
#define NCSFM_GEOMETRY_SKEW_H_

#include <Eigen/Core>

namespace ncsfm {

// [v]x: the matrix with [v]x w = v x w.
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(),
       v.z(), 0.0, -v.x(),
       -v.y(), v.x(), 0.0;
  return m;
}

// Inverse of Skew on the skew-symmetric part: Unskew(M) = v with [v]x = (M - M^T) / 2.
inline Eigen::Vector3d Unskew(const Eigen::Matrix3d& m) {
  return 0.5 * Eigen::Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

}  // namespace ncsfm

#endif  // NCSFM_GEOMETRY_SKEW_H_
