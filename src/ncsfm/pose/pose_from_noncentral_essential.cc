#include "ncsfm/pose/pose_from_noncentral_essential.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <Eigen/LU>

#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/geometry/skew.h"
#include "ncsfm/solvers/essential_axial_16pt.h"
#include "ncsfm/solvers/essential_axial_infinite_11pt.h"
#include "ncsfm/solvers/essential_noncentral_17pt.h"

namespace ncsfm {

namespace internal {
double AlgebraicResidual(const Eigen::VectorXd& theta_hat, const Eigen::VectorXd& theta) {
  const double tt = theta.squaredNorm();
  const double hn = theta_hat.norm();
  if (!(tt > 0.0) || !(hn > 0.0)) return 1.0;
  const double mu = theta_hat.dot(theta) / tt;
  return (theta_hat - mu * theta).norm() / hn;
}
}  // namespace internal

int PoseFromNoncentralEssential(const ReducedEssential& essential, std::vector<RelativePoseCandidate>* candidates) {
  candidates->clear();
  const Eigen::MatrixXd& e = essential.matrix;
  if (e.rows() != 6 || e.cols() != 6 || !e.allFinite()) return 0;
  const Eigen::Matrix3d s = 0.5 * (e.topRightCorner<3, 3>() + e.bottomLeftCorner<3, 3>());
  const double det = s.determinant();
  if (!(std::abs(det) > 0.0)) return 0;
  // projSO3 ignores a positive factor, so only the sign of lambda matters for R; lambda itself is then
  // the least-squares fit to the R block, trace(R^T S) / 3 (= the mean singular value of S when
  // projSO3 needs no reflection, as MATH.md's recipe has it).
  const double sign = det > 0.0 ? 1.0 : -1.0;
  const Eigen::Matrix3d r = ProjectToSO3(sign * s);
  const double lambda = (r.transpose() * s).trace() / 3.0;
  if (!(std::abs(lambda) > 0.0)) return 0;
  const Eigen::Matrix3d e11 = e.topLeftCorner<3, 3>() / lambda;
  const Eigen::Vector3d t = Unskew(-e11 * r.transpose());

  RelativePoseCandidate c;
  c.cam2_from_cam1 = Rigid3d(r, t);
  c.algebraic_residual = internal::AlgebraicResidual(EssentialNoncentralUnknownsFromMatrix(e),
                                                     EssentialNoncentralUnknowns(c.cam2_from_cam1));
  if (!std::isfinite(c.algebraic_residual) || !t.allFinite()) return 0;
  candidates->push_back(c);
  return 1;
}

namespace {

Eigen::VectorXd UnknownsOf(CameraClass c, const Rigid3d& pose) {
  switch (c) {
    case CameraClass::kAxialFinite: return EssentialAxialUnknowns(pose);
    case CameraClass::kAxialInfinite: return EssentialAxialInfiniteUnknowns(pose);
    default: return EssentialNoncentralUnknowns(pose);
  }
}

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (!(angle > 0.0)) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

constexpr int kMaxRefineIterations = 20;
constexpr double kRefineStepTolerance = 1e-12;
constexpr double kJacobianStep = 1e-6;  // central differences: error ~1e-12 relative

}  // namespace

int RefineCandidatesOnAlgebraicError(const ReducedEssential& essential, const Eigen::MatrixXd& normal_matrix,
                                     std::vector<RelativePoseCandidate>* candidates) {
  const CameraClass c = essential.camera_class;
  if (c != CameraClass::kNonCentral && c != CameraClass::kAxialFinite && c != CameraClass::kAxialInfinite) return 0;
  const int u = NumEssentialUnknowns(c);
  if (normal_matrix.rows() != u || normal_matrix.cols() != u || !normal_matrix.allFinite()) return 0;
  // M = F^T F; the tiny shift keeps the factorisation defined for exact data (M singular).
  Eigen::MatrixXd shifted = 0.5 * (normal_matrix + normal_matrix.transpose());
  shifted.diagonal().array() += 1e-15 * std::max(shifted.trace(), 0.0);
  const Eigen::LLT<Eigen::MatrixXd> llt(shifted);
  if (llt.info() != Eigen::Success) return 0;
  const Eigen::MatrixXd f = llt.matrixU();
  auto residual = [&](const Rigid3d& pose) -> Eigen::VectorXd {
    const Eigen::VectorXd theta = UnknownsOf(c, pose);
    return f * theta / theta.norm();
  };
  auto moved = [](const Rigid3d& pose, const Eigen::Matrix<double, 6, 1>& d) {
    return Rigid3d(ExpSO3(d.head<3>()) * pose.rotation, pose.translation + d.tail<3>());
  };
  const Eigen::VectorXd theta_hat = essential.unknowns.size() == u ? essential.unknowns : Eigen::VectorXd();
  int refined = 0;
  for (RelativePoseCandidate& cand : *candidates) {
    if (cand.unobservable != kObservableAll) continue;
    Rigid3d x = cand.cam2_from_cam1;
    Eigen::VectorXd r = residual(x);
    double cost = r.squaredNorm();
    const double t_step = kJacobianStep * std::max(1.0, x.translation.norm());
    for (int it = 0; it < kMaxRefineIterations; ++it) {
      Eigen::Matrix<double, Eigen::Dynamic, 6> jac(u, 6);
      for (int k = 0; k < 6; ++k) {
        Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
        d(k) = k < 3 ? kJacobianStep : t_step;
        jac.col(k) = (residual(moved(x, d)) - residual(moved(x, -d))) / (2.0 * d(k));
      }
      const Eigen::Matrix<double, 6, 1> step = (jac.transpose() * jac).ldlt().solve(-jac.transpose() * r);
      if (!step.allFinite()) break;
      // Accept only decreasing steps (halving a few times), so the result is never worse than the start.
      double scale = 1.0;
      bool accepted = false;
      for (int h = 0; h < 8 && !accepted; ++h, scale *= 0.5) {
        const Rigid3d trial = moved(x, scale * step);
        const Eigen::VectorXd rt = residual(trial);
        if (rt.squaredNorm() <= cost) {
          x = trial;
          r = rt;
          cost = rt.squaredNorm();
          accepted = true;
        }
      }
      if (!accepted || (scale * step).norm() < kRefineStepTolerance * (1.0 + x.translation.norm())) break;
    }
    cand.cam2_from_cam1 = x;
    if (theta_hat.size() == u) cand.algebraic_residual = internal::AlgebraicResidual(theta_hat, UnknownsOf(c, x));
    ++refined;
  }
  std::stable_sort(candidates->begin(), candidates->end(),
                   [](const RelativePoseCandidate& a, const RelativePoseCandidate& b) {
                     return a.algebraic_residual < b.algebraic_residual;
                   });
  return refined;
}

}  // namespace ncsfm
