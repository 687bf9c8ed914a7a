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

}  // namespace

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
  const Eigen::Map<const Eigen::Vector3d> qv(pose);
  const double qw = pose[3];
  const Eigen::Map<const Eigen::Vector3d> t(pose + 4);
  const Eigen::Vector3d uv = 2.0 * qv.cross(x);
  const Eigen::Vector3d rx = x + qw * uv + qv.cross(uv);
  const Eigen::Vector3d t_minus_o2 = t - ray2_.origin;
  Matrix23 j2;
  if (!AngleVectorWithJacobian(ray2_, rx + w * t_minus_o2, residuals, (want_pose || want_point) ? &j2 : nullptr)) {
    return false;
  }
  if (want_pose) {
    // d(R x)/d qv = -2 qw [x]x + 2 ((qv.x) I + qv x^T - 2 x qv^T);  d(R x)/d qw = 2 qv x x;  d p2 / dt = w I.
    const Eigen::Matrix3d d_qv = (2.0 * qv.dot(x)) * Eigen::Matrix3d::Identity() + 2.0 * qv * x.transpose() -
                                 4.0 * x * qv.transpose() - (2.0 * qw) * Skew(x);
    Eigen::Map<Eigen::Matrix<double, 2, kPoseBlockSize, Eigen::RowMajor>> jp(jacobians[0]);
    jp.leftCols<3>() = j2 * d_qv;
    jp.col(3) = j2 * uv;
    jp.rightCols<3>() = w * j2;
  }
  if (want_point) {
    // d(R x)/dx = I + 2 qw [qv]x + 2 (qv qv^T - |qv|^2 I) (the rotation matrix of q when |q| = 1); d p2 / dw = t - o2.
    const Eigen::Matrix3d d_x = (1.0 - 2.0 * qv.squaredNorm()) * Eigen::Matrix3d::Identity() +
                                2.0 * qv * qv.transpose() + (2.0 * qw) * Skew(qv);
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
