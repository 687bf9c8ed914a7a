#include "bench/runner/crb.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "bench/runner/scoring.h"
#include "ncsfm/geometry/skew.h"
#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace bench {

bool ComputePoseCrb(const Trial& trial, PoseCrb* crb) {
  const CameraClass camera_class = trial.problem.camera_class;
  if (camera_class == CameraClass::kCentralInfinite || !(trial.noise_rad > 0.0)) return false;
  const TranslationErrorKind kind = TranslationErrorKindFor(camera_class);
  // Translation parameters: all of dt, or (central-finite) dt in the plane ⟂ t. The direction of t is
  // observable in a frame centred on the camera's centre, where the lost scale moves t along itself: the
  // central-finite bound is computed in the canonical frame (as scoring.h measures that error), the others in
  // the local frames.
  const bool direction_only = kind == TranslationErrorKind::kDirectionDeg;
  const Rigid3d frame = direction_only ? trial.canonical_from_local : Rigid3d::Identity();
  const Rigid3d pose = frame * trial.cam2_from_cam1 * frame.Inverse();
  const Eigen::Matrix3d& r = pose.rotation;
  const Eigen::Vector3d& t = pose.translation;
  const double t_norm = t.norm();
  if (!(t_norm > 0.0)) return false;

  const int p = direction_only ? 5 : 6;
  Eigen::MatrixXd basis_t(3, direction_only ? 2 : 3);
  if (direction_only) {
    const Eigen::Vector3d a = t.unitOrthogonal();
    basis_t << a, t.normalized().cross(a);
  } else {
    basis_t.setIdentity();
  }

  Eigen::MatrixXd information = Eigen::MatrixXd::Zero(p, p);
  const size_t n = trial.points1.size();
  for (size_t i = 0; i < n; ++i) {
    if (trial.is_outlier[i]) continue;
    const Eigen::Vector3d x = frame * trial.points1[i];
    const Eigen::Vector3d rx = r * x;
    const Eigen::Vector3d y = rx + t;
    const Eigen::Vector3d d1 = x - frame * trial.problem.rays1[i].origin;
    const Eigen::Vector3d d2 = y - frame * trial.problem.rays2[i].origin;
    const double r1 = d1.norm(), r2 = d2.norm();
    if (!(r1 > 0.0 && r2 > 0.0)) continue;
    const Eigen::Vector3d u1 = d1 / r1, u2 = d2 / r2;
    const Eigen::Matrix3d p1 = (Eigen::Matrix3d::Identity() - u1 * u1.transpose()) / (r1 * r1);
    const Eigen::Matrix3d p2 = (Eigen::Matrix3d::Identity() - u2 * u2.transpose()) / (r2 * r2);
    // d y / d(pose) and d y / d x; view 1 depends on x only.
    Eigen::MatrixXd j_pose(3, p);
    j_pose << -Skew(rx), basis_t;
    const Eigen::MatrixXd a = j_pose.transpose() * p2 * j_pose;
    const Eigen::MatrixXd b = j_pose.transpose() * p2 * r;
    const Eigen::Matrix3d c = p1 + r.transpose() * p2 * r;
    // A point seen along (nearly) parallel rays is not triangulated and carries no pose information.
    const Eigen::LDLT<Eigen::Matrix3d> c_ldlt(c);
    if (c_ldlt.info() != Eigen::Success || !(c_ldlt.vectorD().minCoeff() > 1e-12 * c.trace())) continue;
    information += a - b * c_ldlt.solve(b.transpose());
  }

  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(information);
  const Eigen::VectorXd ev = eig.eigenvalues();
  constexpr double kMinEigenvalueRatio = 1e-12;
  if (!(ev(p - 1) > 0.0) || ev(0) <= kMinEigenvalueRatio * ev(p - 1)) return false;
  const Eigen::MatrixXd covariance =
      trial.noise_rad * trial.noise_rad * eig.eigenvectors() * ev.cwiseInverse().asDiagonal() *
      eig.eigenvectors().transpose();
  crb->rotation_rad = std::sqrt(covariance.topLeftCorner<3, 3>().trace());
  const double t_bound = std::sqrt(covariance.bottomRightCorner(p - 3, p - 3).trace()) / t_norm;
  crb->translation = direction_only ? t_bound * 180.0 / M_PI : t_bound;
  return std::isfinite(crb->rotation_rad) && std::isfinite(crb->translation);
}

}  // namespace bench
}  // namespace ncsfm
