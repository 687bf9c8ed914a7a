#ifndef NCSFM_REFINE_MANIFOLDS_H_
#define NCSFM_REFINE_MANIFOLDS_H_

#include <cmath>
#include <memory>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/manifold.h>

#include "ncsfm/classify/camera_class.h"

namespace ncsfm {

// Manifolds of the 7-parameter pose block of cost_functions.h ((qx, qy, qz, qw, t) of cam2_from_cam1,
// X2 = R X1 + t), one per camera class, so that only what two views of the class observe (MATH.md §5) moves:
//   axial, x-slit, non-central (scale observable):  EigenQuaternionManifold x EuclideanManifold<3>, tangent 6;
//   central-finite (scale lost):  EigenQuaternionManifold x SphereManifold<3>, tangent 5: |t| keeps its
//     initial value (the scale gauge when the camera centres are at the frame origins: RefineRelativePose
//     refines in such centred frames, where t is the baseline);
//   central-infinite (beta, t3, t_par lost):  OrthographicPoseParametrization below, tangent 3.
// Ceres' quaternion tangent is HALF the rotation vector and acts on the left: R(q ⊞ d) = Exp(2 [d]x) R(q).

// Central-infinite (orthographic) cameras. All rays of view i are parallel to a unit direction d_i (in
// view i's frame). In canonical frames (d1 -> e3, d2 -> e3) R = Rz(alpha) Ry(beta) Rz(gamma) and MATH.md §5
// says alpha, gamma and t_perp = t2 cos(alpha) - t1 sin(alpha) are observable, beta, t3 and
// t_par = t1 cos(alpha) + t2 sin(alpha) are not. Without canonical frames:
//   beta = angle(R d1, d2),  n_par(R) = unit((I - d2 d2^T) R d1),  n_perp(R) = d2 x n_par(R),
//   t3 = t.d2,  t_par = t.n_par,  t_perp = t.n_perp.
// The tangent (delta_alpha, delta_gamma, delta_t_perp) acts as
//   R' = Rot(d2, delta_alpha) R Rot(d1, delta_gamma),   t' = Rot(d2, delta_alpha) t + delta_t_perp n_perp(R'),
// which moves alpha, gamma and t_perp by exactly the deltas and leaves beta, t3 and t_par at their values at
// the start of the refinement: the unobservable components are FIXED, not estimated. Undefined at
// beta = 0 or pi (R d1 = ±d2), where the orthographic two-view problem itself degenerates (E = 0).
// Minus(y, x) inverts Plus for y on x's leaf (same beta, t3, t_par), which is what Ceres needs; it is defined
// and smooth for other y too (it then measures alpha and gamma by the projections above).
struct OrthographicPoseParametrization {
  Eigen::Vector3d d1 = Eigen::Vector3d::UnitZ();  // unit, view-1 frame
  Eigen::Vector3d d2 = Eigen::Vector3d::UnitZ();  // unit, view-2 frame

  template <typename T>
  bool Plus(const T* x, const T* delta, T* x_plus_delta) const {
    using Quat = Eigen::Quaternion<T>;
    using Vec3 = Eigen::Matrix<T, 3, 1>;
    const Eigen::Map<const Quat> q(x);
    const Eigen::Map<const Vec3> t(x + 4);
    const Quat q_alpha = AxisAngle(d2, delta[0]);
    const Quat q_new = q_alpha * q * AxisAngle(d1, delta[1]);
    const Vec3 n_perp = NormalPerp(q_new);
    Eigen::Map<Quat> q_out(x_plus_delta);
    Eigen::Map<Vec3> t_out(x_plus_delta + 4);
    q_out = q_new;
    t_out = q_alpha * t + delta[2] * n_perp;
    return true;
  }

  template <typename T>
  bool Minus(const T* y, const T* x, T* y_minus_x) const {
    using std::atan2;
    using Quat = Eigen::Quaternion<T>;
    using Vec3 = Eigen::Matrix<T, 3, 1>;
    const Quat qx = Eigen::Map<const Quat>(x).normalized();
    const Quat qy = Eigen::Map<const Quat>(y).normalized();
    const Vec3 d2t = d2.cast<T>();
    const Vec3 ax = Tangential(qx * d1.cast<T>());
    const Vec3 ay = Tangential(qy * d1.cast<T>());
    const T delta_alpha = atan2(d2t.dot(ax.cross(ay)), ax.dot(ay));
    const Quat q_alpha = AxisAngle(d2, delta_alpha);
    // qx^-1 q_alpha^-1 qy is the rotation about d1 by delta_gamma; read its angle off a vector ⟂ d1.
    const Quat m = qx.conjugate() * q_alpha.conjugate() * qy;
    const Eigen::Vector3d w = d1.unitOrthogonal();
    const Vec3 mw = m * w.cast<T>();
    const T delta_gamma = atan2(d1.cross(w).cast<T>().dot(mw), w.cast<T>().dot(mw));
    const Vec3 tx = Eigen::Map<const Vec3>(x + 4);
    const Vec3 ty = Eigen::Map<const Vec3>(y + 4);
    y_minus_x[0] = delta_alpha;
    y_minus_x[1] = delta_gamma;
    y_minus_x[2] = (ty - q_alpha * tx).dot(NormalPerp(qy));
    return true;
  }

 private:
  template <typename T>
  static Eigen::Quaternion<T> AxisAngle(const Eigen::Vector3d& axis, const T& angle) {
    using std::cos;
    using std::sin;
    const T s = sin(T(0.5) * angle);
    return Eigen::Quaternion<T>(cos(T(0.5) * angle), s * axis(0), s * axis(1), s * axis(2));
  }
  // (I - d2 d2^T) v.
  template <typename T>
  Eigen::Matrix<T, 3, 1> Tangential(const Eigen::Matrix<T, 3, 1>& v) const {
    const Eigen::Matrix<T, 3, 1> d2t = d2.cast<T>();
    return v - d2t * d2t.dot(v);
  }
  // n_perp(R) = d2 x unit((I - d2 d2^T) R d1).
  template <typename T>
  Eigen::Matrix<T, 3, 1> NormalPerp(const Eigen::Quaternion<T>& q) const {
    using std::sqrt;
    const Eigen::Matrix<T, 3, 1> a = Tangential<T>(q * d1.cast<T>());
    return d2.cast<T>().cross(a) / sqrt(a.squaredNorm());
  }
};

// Dimension of the pose tangent space of each class: 6, 5 (central-finite) or 3 (central-infinite).
int PoseTangentSize(CameraClass camera_class);

// The pose-block manifold of the class (see above). d1, d2 (unit common ray directions of views 1 and 2)
// are used by central-infinite only.
std::unique_ptr<ceres::Manifold> CreatePoseManifold(CameraClass camera_class,
                                                    const Eigen::Vector3d& d1 = Eigen::Vector3d::UnitZ(),
                                                    const Eigen::Vector3d& d2 = Eigen::Vector3d::UnitZ());

}  // namespace ncsfm

#endif  // NCSFM_REFINE_MANIFOLDS_H_
