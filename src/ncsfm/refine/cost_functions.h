#ifndef NCSFM_REFINE_COST_FUNCTIONS_H_
#define NCSFM_REFINE_COST_FUNCTIONS_H_

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/cost_function.h>
#include <ceres/sized_cost_function.h>

#include "ncsfm/geometry/plucker_line.h"

namespace ncsfm {

// Cost functors of the two-view refinement (Ceres examples/simple_bundle_adjuster.cc style: templated
// operator() plus a static Create that wraps the functor in an AutoDiffCostFunction), and the analytic
// cost functions the gold-standard refinement uses (GoldStandardView1/2AngularError, checked against the
// AutoDiff functor).
//
// Pose parameter block, shared by every functor and manifold of this module (COLMAP's Rigid3 layout):
//   pose[0..3] = the unit quaternion of R in Eigen's coefficient order (x, y, z, w),
//   pose[4..6] = t,
// for cam2_from_cam1: X2 = R X1 + t (shared/RAYFILE.md). Rays are in the local frames of their views.
inline constexpr int kPoseBlockSize = 7;

namespace internal {

// An observed ray prepared for the residuals: the unit direction d and a right-handed orthonormal basis
// (u, v) of the plane ⟂ d (u = d.unitOrthogonal(), v = d x u), fixed once per ray.
struct ObservedRay {
  Eigen::Vector3d origin;
  Eigen::Vector3d direction;
  Eigen::Vector3d u;
  Eigen::Vector3d v;
  explicit ObservedRay(const Ray& ray);
};

// Squared tangent/normal ratio below which AngleVector switches to its series (see there).
inline constexpr double kAngleVectorSeriesThreshold = 1e-8;

// The angle vector (logarithm map of the unit sphere at d) from the observed direction d to the direction
// of the nonzero vector p:
//   r = theta * (u.p, v.p) / |(u.p, v.p)|,   theta = atan2(|(u.p, v.p)|, d.p) = angle(d, p) in [0, pi].
// So |r| is exactly the angle between the rays (radians), and near d, r equals the components of the unit
// vector p/|p| on the fixed basis (u, v) to first order. It is smooth except at p antipodal to d.
// For small angles (|p_tangent|^2 < kAngleVectorSeriesThreshold (d.p)^2, d.p > 0) theta/|p_tangent| is
// evaluated by its series 1/(d.p) (1 - x^2/3), x = |p_tangent| / (d.p) (error below x^4/5 < 1e-16), so
// the value and the derivatives are exact at r = 0, where the square root would not be differentiable.
// Returns false if p = 0 or p points exactly away from d (r undefined).
template <typename T>
bool AngleVector(const ObservedRay& ray, const T* p, T* r) {
  using std::atan2;
  using std::sqrt;
  const T pu = ray.u(0) * p[0] + ray.u(1) * p[1] + ray.u(2) * p[2];
  const T pv = ray.v(0) * p[0] + ray.v(1) * p[1] + ray.v(2) * p[2];
  const T pd = ray.direction(0) * p[0] + ray.direction(1) * p[1] + ray.direction(2) * p[2];
  const T s2 = pu * pu + pv * pv;
  T scale;
  if (pd > T(0.0) && s2 < kAngleVectorSeriesThreshold * pd * pd) {
    scale = (T(1.0) - s2 / (T(3.0) * pd * pd)) / pd;
  } else {
    if (!(s2 > T(0.0))) return false;  // p = 0, antipodal, or NaN
    const T s = sqrt(s2);
    scale = atan2(s, pd) / s;
  }
  r[0] = scale * pu;
  r[1] = scale * pv;
  return true;
}

// Rotates x by the unit quaternion stored as (x, y, z, w) in q: R x = x + 2 w (v x x) + 2 v x (v x x).
template <typename T>
void RotateByPoseQuaternion(const T* q, const T* x, T* out) {
  const T uv0 = T(2.0) * (q[1] * x[2] - q[2] * x[1]);
  const T uv1 = T(2.0) * (q[2] * x[0] - q[0] * x[2]);
  const T uv2 = T(2.0) * (q[0] * x[1] - q[1] * x[0]);
  out[0] = x[0] + q[3] * uv0 + (q[1] * uv2 - q[2] * uv1);
  out[1] = x[1] + q[3] * uv1 + (q[2] * uv0 - q[0] * uv2);
  out[2] = x[2] + q[3] * uv2 + (q[0] * uv1 - q[1] * uv0);
}

}  // namespace internal

// Gold-standard error of one correspondence, with its scene point as a free parameter.
// Parameters: pose (kPoseBlockSize, layout above) and the scene point in the view-1 frame in homogeneous
// coordinates h = (x, w) (4, on ceres::SphereManifold<4>), X = L x / w with a fixed length L = point_scale
// (e.g. the median scene depth, so that x and w are of similar size for typical points). Points at infinity
// (w = 0) are regular: rays whose best intersection is at or beyond infinity (small parallax, outliers) do not
// drive a Euclidean point off to ever larger distances, and the problem stays well conditioned.
// Residuals (4, radians): [AngleVector(ray1, p1); AngleVector(ray2, p2)] with the directions from each ray's
// ORIGIN to the point, p1 = x - (w / L) o1 and p2 = R x + (w / L)(t - o2) (positive multiples of X - o1 and
// R X + t - o2 when w > 0), i.e. the angle vectors of internal::AngleVector: the norm of each pair is exactly
// the angle, the pair is the tangent-plane error to first order.
// Under isotropic direction noise of sigma rad per tangent axis the residuals are whitened by 1/sigma,
// so least squares on them is maximum likelihood (to first order in sigma).
class GoldStandardAngularError {
 public:
  GoldStandardAngularError(const Ray& ray1, const Ray& ray2, double point_scale)
      : ray1_(ray1), ray2_(ray2), inv_scale_(1.0 / point_scale) {}

  template <typename T>
  bool operator()(const T* pose, const T* point, T* residuals) const {
    const T w = point[3] * inv_scale_;
    const T p1[3] = {point[0] - w * ray1_.origin(0), point[1] - w * ray1_.origin(1), point[2] - w * ray1_.origin(2)};
    if (!internal::AngleVector(ray1_, p1, residuals)) return false;
    T x2[3];
    internal::RotateByPoseQuaternion(pose, point, x2);
    const T p2[3] = {x2[0] + w * (pose[4] - ray2_.origin(0)), x2[1] + w * (pose[5] - ray2_.origin(1)),
                     x2[2] + w * (pose[6] - ray2_.origin(2))};
    return internal::AngleVector(ray2_, p2, residuals + 2);
  }

  // AutoDiffCostFunction<GoldStandardAngularError, 4, kPoseBlockSize, 4>. The caller owns the result.
  // point_scale > 0. (The refinement uses the analytic halves below; this is their reference.)
  static ceres::CostFunction* Create(const Ray& ray1, const Ray& ray2, double point_scale);

 private:
  internal::ObservedRay ray1_;
  internal::ObservedRay ray2_;
  double inv_scale_;
};

// The two halves of GoldStandardAngularError as separate cost functions with hand-written Jacobians: residuals
// 0-1 (view 1; the point block only) and residuals 2-3 (view 2; pose and point), each the same values as the
// functor's. The Jacobians are with respect to the ambient parameters, as Ceres expects (the 7 pose numbers, the
// 4 homogeneous point coordinates), and are the derivatives of exactly the formulas the functor evaluates
// (RotateByPoseQuaternion, both branches of AngleVector), so they agree with automatic differentiation to
// rounding (tests/refine/cost_functions_test.cc).
// Why halves: a block of 2 residuals on a point of tangent size 3 and a 6-DOF pose is one of the shapes Ceres'
// Schur eliminator has compiled specializations for (<2, 3, 6>); a 4-residual block is not (it ran the
// dynamic-size eliminator, which took about half of the instructions of a gold-standard solve). A robust loss
// then applies to each view's squared angle separately.
class GoldStandardView1AngularError : public ceres::SizedCostFunction<2, 4> {
 public:
  GoldStandardView1AngularError(const Ray& ray1, double point_scale) : ray1_(ray1), inv_scale_(1.0 / point_scale) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  internal::ObservedRay ray1_;
  double inv_scale_;
};

class GoldStandardView2AngularError : public ceres::SizedCostFunction<2, kPoseBlockSize, 4> {
 public:
  GoldStandardView2AngularError(const Ray& ray2, double point_scale) : ray2_(ray2), inv_scale_(1.0 / point_scale) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  internal::ObservedRay ray2_;
  double inv_scale_;
};

// Gold-standard error of one correspondence whose scene point lies on a scene plane (refine_planar_relative_pose.h).
// The plane is parametrised about a fixed reference plane with unit normal n0 through c0, and orthonormal
// (u0, v0, n0): its points are X(a, b) = c0 + a u0 + b v0 + (alpha a + beta b + gamma) n0, so the plane block is
// (alpha, beta, gamma) (3, Euclidean; 0 is the reference plane) and the point block the point's coordinates
// (a, b) on it (2). Residuals (4, radians): [AngleVector(ray1, X - o1); AngleVector(ray2, R X + t - o2)], the
// angle vectors of GoldStandardAngularError with the point confined to the plane.
class PlanarGoldStandardAngularError {
 public:
  PlanarGoldStandardAngularError(const Ray& ray1, const Ray& ray2, const Eigen::Vector3d& c0,
                                 const Eigen::Vector3d& u0, const Eigen::Vector3d& v0, const Eigen::Vector3d& n0)
      : ray1_(ray1), ray2_(ray2), c0_(c0), u0_(u0), v0_(v0), n0_(n0) {}

  template <typename T>
  bool operator()(const T* pose, const T* plane, const T* ab, T* residuals) const {
    const T h = plane[0] * ab[0] + plane[1] * ab[1] + plane[2];
    T x[3];
    for (int k = 0; k < 3; ++k) x[k] = c0_(k) + ab[0] * u0_(k) + ab[1] * v0_(k) + h * n0_(k);
    const T p1[3] = {x[0] - ray1_.origin(0), x[1] - ray1_.origin(1), x[2] - ray1_.origin(2)};
    if (!internal::AngleVector(ray1_, p1, residuals)) return false;
    T x2[3];
    internal::RotateByPoseQuaternion(pose, x, x2);
    const T p2[3] = {x2[0] + pose[4] - ray2_.origin(0), x2[1] + pose[5] - ray2_.origin(1),
                     x2[2] + pose[6] - ray2_.origin(2)};
    return internal::AngleVector(ray2_, p2, residuals + 2);
  }

  // AutoDiffCostFunction<PlanarGoldStandardAngularError, 4, kPoseBlockSize, 3, 2>. The caller owns the result.
  // (The refinement uses the analytic halves below; this is their reference.)
  static ceres::CostFunction* Create(const Ray& ray1, const Ray& ray2, const Eigen::Vector3d& c0,
                                     const Eigen::Vector3d& u0, const Eigen::Vector3d& v0, const Eigen::Vector3d& n0);

 private:
  internal::ObservedRay ray1_;
  internal::ObservedRay ray2_;
  Eigen::Vector3d c0_, u0_, v0_, n0_;
};

// The reference plane of PlanarGoldStandardAngularError: unit normal n0, a point c0 on it, (u0, v0, n0) orthonormal.
struct PlaneReference {
  Eigen::Vector3d c0, u0, v0, n0;
};

// The two halves of PlanarGoldStandardAngularError with hand-written Jacobians (the same values; ambient
// parameters): view 1 (residuals 0-1; the plane and point blocks) and view 2 (residuals 2-3; pose, plane, point),
// as GoldStandardView1/2AngularError are of GoldStandardAngularError: 2-residual blocks on a 2-coordinate point
// are a shape Ceres' Schur eliminator has compiled specializations for.
class PlanarGoldStandardView1AngularError : public ceres::SizedCostFunction<2, 3, 2> {
 public:
  PlanarGoldStandardView1AngularError(const Ray& ray1, const PlaneReference& plane) : ray1_(ray1), plane_(plane) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  internal::ObservedRay ray1_;
  PlaneReference plane_;
};

class PlanarGoldStandardView2AngularError : public ceres::SizedCostFunction<2, kPoseBlockSize, 3, 2> {
 public:
  PlanarGoldStandardView2AngularError(const Ray& ray2, const PlaneReference& plane) : ray2_(ray2), plane_(plane) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  internal::ObservedRay ray2_;
  PlaneReference plane_;
};

// Sampson-like (first-order geometric) error of the generalised epipolar constraint, pose only.
// With unit directions d_i, Plücker lines L_i = (d_i, d_i x o_i) (Sturm's b = a x p) and
//   eps = L2^T E_n L1,  E_n = [[-[t]x R, R], [R, 0]]   (geometry/generalized_essential.h),
// the residual (1, radians) is eps / sqrt(|g1|^2 + |g2|^2), where g_i is the gradient of eps with respect
// to a rotation of ray i's direction about its origin, taken in the plane ⟂ d_i:
//   g1 = (I - d1 d1^T) (w_a + o1 x w_b),  (w_a; w_b) = E_n^T L2,
//   g2 = (I - d2 d2^T) (v_a + o2 x v_b),  (v_a; v_b) = E_n L1,
// (a change delta of d_i changes b_i by delta x o_i). |residual| is the first-order approximation of the
// smallest total angle sqrt(theta1^2 + theta2^2) by which the two rays must be turned about their origins
// to meet, i.e. of the norm of the gold-standard residual with its point optimised.
// Returns false where the gradient vanishes (the constraint carries no information on this pair).
class SampsonAngularError {
 public:
  SampsonAngularError(const Ray& ray1, const Ray& ray2);

  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    using std::sqrt;
    using Vec3 = Eigen::Matrix<T, 3, 1>;
    const Eigen::Map<const Vec3> t(pose + 4);
    Vec3 ra1, rb1, ro1;
    {
      const Vec3 a1 = a1_.cast<T>(), b1 = b1_.cast<T>(), o1 = o1_.cast<T>();
      internal::RotateByPoseQuaternion(pose, a1.data(), ra1.data());
      internal::RotateByPoseQuaternion(pose, b1.data(), rb1.data());
      internal::RotateByPoseQuaternion(pose, o1.data(), ro1.data());
    }
    const Vec3 a2 = a2_.cast<T>(), b2 = b2_.cast<T>(), o2 = o2_.cast<T>();
    // E_n L1 = (-t x (R a1) + R b1; R a1).
    const Vec3 v_a = rb1 - t.cross(ra1);
    const Vec3& v_b = ra1;
    const T eps = a2.dot(v_a) + b2.dot(v_b);
    // g2 = (I - d2 d2^T)(v_a + o2 x v_b).
    Vec3 g2 = v_a + o2.cross(v_b);
    g2 -= a2 * a2.dot(g2);
    // R (w_a + o1 x w_b) = t x a2 + b2 + (R o1) x a2 (using R E^T = [t]x); project ⟂ R d1 = ra1.
    Vec3 rg1 = t.cross(a2) + b2 + ro1.cross(a2);
    rg1 -= ra1 * ra1.dot(rg1);
    const T denom2 = rg1.squaredNorm() + g2.squaredNorm();
    if (!(denom2 > T(0.0))) return false;
    residual[0] = eps / sqrt(denom2);
    return true;
  }

  // AutoDiffCostFunction<SampsonAngularError, 1, kPoseBlockSize>. The caller owns the result.
  static ceres::CostFunction* Create(const Ray& ray1, const Ray& ray2);

 private:
  Eigen::Vector3d a1_, b1_, o1_;
  Eigen::Vector3d a2_, b2_, o2_;
};

}  // namespace ncsfm

#endif  // NCSFM_REFINE_COST_FUNCTIONS_H_
