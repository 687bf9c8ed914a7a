#include "ncsfm/pose/pose_from_noncentral_essential.h"

#include <cmath>

#include <Eigen/LU>

#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/geometry/skew.h"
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

}  // namespace ncsfm
