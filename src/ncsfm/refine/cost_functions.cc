#include "ncsfm/refine/cost_functions.h"

#include <cmath>

#include <ceres/autodiff_cost_function.h>

#include "ncsfm/geometry/skew.h"

namespace ncsfm {
namespace internal {

ObservedRay::ObservedRay(const Ray& ray)
    : origin(ray.origin), direction(ray.direction.normalized()) {
  u = direction.unitOrthogonal();
  v = direction.cross(u);
}

}  // namespace internal

namespace {

using Matrix23 = Eigen::Matrix<double, 2, 3>;

// AngleVector (cost_functions.h) of p and its Jacobian dr/dp, both branches differentiated as written.
// With P = (pu, pv) = (u.p, v.p), pd = d.p and r = scale * P:
//   dr/dP = scale I + P g^T, g = d scale / dP;  dr/dpd = P (d scale / dpd);  dr/dp = [dr/dP, dr/dpd] [u^T; v^T; d^T].
// Series (x^2 = |P|^2 / pd^2 small): scale = (1 - |P|^2 / (3 pd^2)) / pd,
//   g = -2 P / (3 pd^3),  d scale / dpd = -1 / pd^2 + |P|^2 / pd^4.
// Otherwise: scale = atan2(s, pd) / s, s = |P|, n2 = s^2 + pd^2,
//   g = (pd / n2 - scale) / s^2 P,  d scale / dpd = -1 / n2.
bool AngleVectorWithJacobian(const internal::ObservedRay& ray, const Eigen::Vector3d& p, double* r, Matrix23* jac) {
  const double pu = ray.u.dot(p);
  const double pv = ray.v.dot(p);
  const double pd = ray.direction.dot(p);
  const double s2 = pu * pu + pv * pv;
  double scale, g_factor, dscale_dpd;
  if (pd > 0.0 && s2 < internal::kAngleVectorSeriesThreshold * pd * pd) {
    const double inv_pd = 1.0 / pd;
    const double inv_pd2 = inv_pd * inv_pd;
    scale = (1.0 - s2 * inv_pd2 / 3.0) * inv_pd;
    g_factor = -2.0 / 3.0 * inv_pd2 * inv_pd;
    dscale_dpd = -inv_pd2 + s2 * inv_pd2 * inv_pd2;
  } else {
    if (!(s2 > 0.0)) return false;  // p = 0, antipodal, or NaN
    const double s = std::sqrt(s2);
    const double n2 = s2 + pd * pd;
    scale = std::atan2(s, pd) / s;
    g_factor = (pd / n2 - scale) / s2;
    dscale_dpd = -1.0 / n2;
  }
  r[0] = scale * pu;
  r[1] = scale * pv;
  if (jac != nullptr) {
    // Rows of the local 2 x 3 Jacobian in (pu, pv, pd), then through [u^T; v^T; d^T].
    const double a00 = scale + g_factor * pu * pu, a01 = g_factor * pu * pv, a02 = dscale_dpd * pu;
    const double a10 = a01, a11 = scale + g_factor * pv * pv, a12 = dscale_dpd * pv;
    jac->row(0) = a00 * ray.u.transpose() + a01 * ray.v.transpose() + a02 * ray.direction.transpose();
    jac->row(1) = a10 * ray.u.transpose() + a11 * ray.v.transpose() + a12 * ray.direction.transpose();
  }
  return true;
}

// R(q) x as RotateByPoseQuaternion (R x = x + qw uv + qv x uv, uv = 2 qv x x) and its derivatives:
//   d(R x)/d qv = 2 (qv.x) I + 2 qv x^T - 4 x qv^T - 2 qw [x]x,  d(R x)/d qw = uv,
//   d(R x)/dx = (1 - 2 |qv|^2) I + 2 qv qv^T + 2 qw [qv]x (the rotation matrix of q when |q| = 1).
struct RotatedPoint {
  Eigen::Vector3d rx, uv;
  Eigen::Matrix3d d_qv, d_x;
};
RotatedPoint Rotate(const double* pose, const Eigen::Vector3d& x, bool want_pose, bool want_point) {
  const Eigen::Map<const Eigen::Vector3d> qv(pose);
  const double qw = pose[3];
  RotatedPoint out;
  out.uv = 2.0 * qv.cross(x);
  out.rx = x + qw * out.uv + qv.cross(out.uv);
  if (want_pose) {
    out.d_qv = (2.0 * qv.dot(x)) * Eigen::Matrix3d::Identity() + 2.0 * qv * x.transpose() - 4.0 * x * qv.transpose() -
               (2.0 * qw) * Skew(x);
  }
  if (want_point) {
    out.d_x = (1.0 - 2.0 * qv.squaredNorm()) * Eigen::Matrix3d::Identity() + 2.0 * qv * qv.transpose() +
              (2.0 * qw) * Skew(qv);
  }
  return out;
}

// The point X(a, b) of the plane parameters p = (alpha, beta, gamma) (PlanarGoldStandardAngularError) and its
// Jacobians: dX/dp = [a n0, b n0, n0], dX/d(a, b) = [u0 + alpha n0, v0 + beta n0].
Eigen::Vector3d PlanePoint(const PlaneReference& r, const double* p, const double* ab, Eigen::Matrix3d* d_plane,
                           Eigen::Matrix<double, 3, 2>* d_ab) {
  if (d_plane != nullptr) *d_plane << ab[0] * r.n0, ab[1] * r.n0, r.n0;
  if (d_ab != nullptr) *d_ab << r.u0 + p[0] * r.n0, r.v0 + p[1] * r.n0;
  return r.c0 + ab[0] * r.u0 + ab[1] * r.v0 + (p[0] * ab[0] + p[1] * ab[1] + p[2]) * r.n0;
}

}  // namespace

bool PlanarGoldStandardView1AngularError::Evaluate(double const* const* parameters, double* residuals,
                                                   double** jacobians) const {
  const bool want_plane = jacobians != nullptr && jacobians[0] != nullptr;
  const bool want_ab = jacobians != nullptr && jacobians[1] != nullptr;
  Eigen::Matrix3d d_plane;
  Eigen::Matrix<double, 3, 2> d_ab;
  const Eigen::Vector3d x = PlanePoint(plane_, parameters[0], parameters[1], want_plane ? &d_plane : nullptr,
                                       want_ab ? &d_ab : nullptr);
  Matrix23 j1;
  if (!AngleVectorWithJacobian(ray1_, x - ray1_.origin, residuals, (want_plane || want_ab) ? &j1 : nullptr)) {
    return false;
  }
  if (want_plane) Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>>{jacobians[0]} = j1 * d_plane;
  if (want_ab) Eigen::Map<Eigen::Matrix<double, 2, 2, Eigen::RowMajor>>{jacobians[1]} = j1 * d_ab;
  return true;
}

bool PlanarGoldStandardView2AngularError::Evaluate(double const* const* parameters, double* residuals,
                                                   double** jacobians) const {
  // p2 = R(q) X + t - o2.
  const double* pose = parameters[0];
  const bool want_pose = jacobians != nullptr && jacobians[0] != nullptr;
  const bool want_plane = jacobians != nullptr && jacobians[1] != nullptr;
  const bool want_ab = jacobians != nullptr && jacobians[2] != nullptr;
  Eigen::Matrix3d d_plane;
  Eigen::Matrix<double, 3, 2> d_ab;
  const Eigen::Vector3d x = PlanePoint(plane_, parameters[1], parameters[2], want_plane ? &d_plane : nullptr,
                                       want_ab ? &d_ab : nullptr);
  const RotatedPoint rot = Rotate(pose, x, want_pose, want_plane || want_ab);
  const Eigen::Map<const Eigen::Vector3d> t(pose + 4);
  Matrix23 j2;
  const bool any = want_pose || want_plane || want_ab;
  if (!AngleVectorWithJacobian(ray2_, rot.rx + t - ray2_.origin, residuals, any ? &j2 : nullptr)) return false;
  if (want_pose) {
    Eigen::Map<Eigen::Matrix<double, 2, kPoseBlockSize, Eigen::RowMajor>> jp(jacobians[0]);
    jp.leftCols<3>() = j2 * rot.d_qv;
    jp.col(3) = j2 * rot.uv;
    jp.rightCols<3>() = j2;
  }
  if (want_plane || want_ab) {
    const Matrix23 j2x = j2 * rot.d_x;
    if (want_plane) Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>>{jacobians[1]} = j2x * d_plane;
    if (want_ab) Eigen::Map<Eigen::Matrix<double, 2, 2, Eigen::RowMajor>>{jacobians[2]} = j2x * d_ab;
  }
  return true;
}

bool GoldStandardView1AngularError::Evaluate(double const* const* parameters, double* residuals,
                                             double** jacobians) const {
  // p1 = x - w o1, w = h3 / L.
  const double* h = parameters[0];
  const Eigen::Map<const Eigen::Vector3d> x(h);
  const double w = h[3] * inv_scale_;
  const bool want_point = jacobians != nullptr && jacobians[0] != nullptr;
  Matrix23 j1;
  if (!AngleVectorWithJacobian(ray1_, x - w * ray1_.origin, residuals, want_point ? &j1 : nullptr)) return false;
  if (want_point) {
    Eigen::Map<Eigen::Matrix<double, 2, 4, Eigen::RowMajor>> jh(jacobians[0]);
    jh.leftCols<3>() = j1;
    jh.col(3) = -inv_scale_ * (j1 * ray1_.origin);
  }
  return true;
}

bool GoldStandardView2AngularError::Evaluate(double const* const* parameters, double* residuals,
                                             double** jacobians) const {
  // p2 = R(q) x + w (t - o2), R(q) x = x + 2 qw (qv x x) + 2 qv x (qv x x) as RotateByPoseQuaternion.
  const double* pose = parameters[0];
  const double* h = parameters[1];
  const bool want_pose = jacobians != nullptr && jacobians[0] != nullptr;
  const bool want_point = jacobians != nullptr && jacobians[1] != nullptr;
  const Eigen::Map<const Eigen::Vector3d> x(h);
  const double w = h[3] * inv_scale_;
  const Eigen::Map<const Eigen::Vector3d> t(pose + 4);
  const RotatedPoint rot = Rotate(pose, x, want_pose, want_point);
  const Eigen::Vector3d t_minus_o2 = t - ray2_.origin;
  Matrix23 j2;
  if (!AngleVectorWithJacobian(ray2_, rot.rx + w * t_minus_o2, residuals, (want_pose || want_point) ? &j2 : nullptr)) {
    return false;
  }
  if (want_pose) {
    // d p2 / dt = w I.
    Eigen::Map<Eigen::Matrix<double, 2, kPoseBlockSize, Eigen::RowMajor>> jp(jacobians[0]);
    jp.leftCols<3>() = j2 * rot.d_qv;
    jp.col(3) = j2 * rot.uv;
    jp.rightCols<3>() = w * j2;
  }
  if (want_point) {
    // d p2 / dw = t - o2.
    const Eigen::Matrix3d& d_x = rot.d_x;
    Eigen::Map<Eigen::Matrix<double, 2, 4, Eigen::RowMajor>> jh(jacobians[1]);
    jh.leftCols<3>() = j2 * d_x;
    jh.col(3) = inv_scale_ * (j2 * t_minus_o2);
  }
  return true;
}

ceres::CostFunction* GoldStandardAngularError::Create(const Ray& ray1, const Ray& ray2, double point_scale) {
  return new ceres::AutoDiffCostFunction<GoldStandardAngularError, 4, kPoseBlockSize, 4>(
      new GoldStandardAngularError(ray1, ray2, point_scale));
}

ceres::CostFunction* PlanarGoldStandardAngularError::Create(const Ray& ray1, const Ray& ray2, const Eigen::Vector3d& c0,
                                                            const Eigen::Vector3d& u0, const Eigen::Vector3d& v0,
                                                            const Eigen::Vector3d& n0) {
  return new ceres::AutoDiffCostFunction<PlanarGoldStandardAngularError, 4, kPoseBlockSize, 3, 2>(
      new PlanarGoldStandardAngularError(ray1, ray2, c0, u0, v0, n0));
}

SampsonAngularError::SampsonAngularError(const Ray& ray1, const Ray& ray2) {
  a1_ = ray1.direction.normalized();
  b1_ = a1_.cross(ray1.origin);
  o1_ = ray1.origin;
  a2_ = ray2.direction.normalized();
  b2_ = a2_.cross(ray2.origin);
  o2_ = ray2.origin;
}

ceres::CostFunction* SampsonAngularError::Create(const Ray& ray1, const Ray& ray2) {
  return new ceres::AutoDiffCostFunction<SampsonAngularError, 1, kPoseBlockSize>(
      new SampsonAngularError(ray1, ray2));
}

}  // namespace ncsfm
