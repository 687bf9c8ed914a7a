#ifndef NCSFM_GEOMETRY_RIGID3_H_
#define NCSFM_GEOMETRY_RIGID3_H_

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ncsfm {

// A rigid transform named by its frames: `b_from_a` maps a point from frame a into frame b,
//   X_b = b_from_a * X_a = R X_a + t.
// The relative pose of two views is `cam2_from_cam1` (shared/RAYFILE.md: X2 = R X1 + t).
// OpenGV's (R12, t12) is the inverse, X1 = R12 X2 + t12; convert with FromOpenGV / ToOpenGV.
// Invariant: rotation is in SO(3) (orthonormal, det +1) up to round-off.
struct Rigid3d {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Rigid3d() = default;
  Rigid3d(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) : rotation(r), translation(t) {}

  static Rigid3d Identity() { return Rigid3d(); }

  // X_b = R X_a + t.
  Eigen::Vector3d operator*(const Eigen::Vector3d& x) const { return rotation * x + translation; }
  // c_from_a = c_from_b * b_from_a.
  Rigid3d operator*(const Rigid3d& b_from_a) const {
    return Rigid3d(rotation * b_from_a.rotation, rotation * b_from_a.translation + translation);
  }
  // a_from_b.
  Rigid3d Inverse() const {
    const Eigen::Matrix3d rt = rotation.transpose();
    return Rigid3d(rt, -rt * translation);
  }
  // 3x4 [R | t].
  Eigen::Matrix<double, 3, 4> ToMatrix() const {
    Eigen::Matrix<double, 3, 4> m;
    m << rotation, translation;
    return m;
  }

  // From OpenGV's relative pose (R12, t12), which maps view 2 into view 1: X1 = R12 X2 + t12.
  static Rigid3d FromOpenGV(const Eigen::Matrix3d& r12, const Eigen::Vector3d& t12) {
    return Rigid3d(r12, t12).Inverse();
  }
  // To OpenGV's convention (the inverse of cam2_from_cam1).
  Rigid3d ToOpenGV() const { return Inverse(); }
};

// Angle of the rotation R_a^T R_b, in radians, in [0, pi]. Robust near 0 and pi.
double RotationAngleBetween(const Eigen::Matrix3d& r_a, const Eigen::Matrix3d& r_b);
// Angle (radians) between two nonzero vectors, in [0, pi].
double AngleBetweenVectors(const Eigen::Vector3d& u, const Eigen::Vector3d& v);
// Nearest rotation in the Frobenius norm: U diag(1, 1, det(U V^T)) V^T (MATH.md §4 projSO3).
Eigen::Matrix3d ProjectToSO3(const Eigen::Matrix3d& m);

}  // namespace ncsfm

#endif  // NCSFM_GEOMETRY_RIGID3_H_
