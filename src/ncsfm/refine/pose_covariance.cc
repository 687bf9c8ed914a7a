#include "ncsfm/refine/pose_covariance.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace ncsfm {
namespace {

constexpr double kPointPseudoInverseRcond = 1e-12;

}  // namespace

bool SchurComplementPoseInformation(const ceres::CRSMatrix& jacobian, int pose_size, int residuals_per_block,
                                    int num_points, Eigen::MatrixXd* information) {
  if (pose_size <= 0 || residuals_per_block <= 0 || num_points < 0) return false;
  if (jacobian.num_cols != pose_size + 3 * num_points) return false;
  if (jacobian.num_rows % residuals_per_block != 0) return false;
  const int num_blocks = jacobian.num_rows / residuals_per_block;
  if (num_points > 0 && num_blocks != num_points) return false;
  if (static_cast<int>(jacobian.rows.size()) != jacobian.num_rows + 1) return false;

  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(pose_size, pose_size);
  Eigen::MatrixXd a(residuals_per_block, pose_size);
  Eigen::MatrixXd b(residuals_per_block, 3);
  for (int block = 0; block < num_blocks; ++block) {
    a.setZero();
    b.setZero();
    const int point_col = pose_size + 3 * block;
    for (int r = 0; r < residuals_per_block; ++r) {
      const int row = block * residuals_per_block + r;
      for (int k = jacobian.rows[row]; k < jacobian.rows[row + 1]; ++k) {
        const int col = jacobian.cols[k];
        if (col < pose_size) {
          a(r, col) = jacobian.values[k];
        } else if (num_points > 0 && col >= point_col && col < point_col + 3) {
          b(r, col - point_col) = jacobian.values[k];
        } else {
          return false;  // a block touching another block's point: not the layout described
        }
      }
    }
    s.noalias() += a.transpose() * a;
    if (num_points == 0) continue;
    const Eigen::Matrix3d btb = b.transpose() * b;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(btb);
    const double max_eig = eig.eigenvalues()(2);
    if (!(max_eig > 0.0)) continue;
    Eigen::Vector3d inv = Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) {
      if (eig.eigenvalues()(i) > kPointPseudoInverseRcond * max_eig) inv(i) = 1.0 / eig.eigenvalues()(i);
    }
    const Eigen::MatrixXd atb = a.transpose() * b;                    // pose_size x 3
    const Eigen::MatrixXd w = atb * eig.eigenvectors();               // pose_size x 3
    s.noalias() -= w * inv.asDiagonal() * w.transpose();
  }
  *information = 0.5 * (s + s.transpose());
  return true;
}

Eigen::MatrixXd UnobservablePoseDirections(CameraClass camera_class, const Rigid3d& cam2_from_cam1,
                                           const Eigen::Vector3d& c1, const Eigen::Vector3d& c2,
                                           const Eigen::Vector3d& d1, const Eigen::Vector3d& d2) {
  const Eigen::Matrix3d& r = cam2_from_cam1.rotation;
  if (camera_class == CameraClass::kCentralFinite) {
    Eigen::MatrixXd u = Eigen::MatrixXd::Zero(6, 1);
    u.block<3, 1>(3, 0) = (r * c1 + cam2_from_cam1.translation - c2).normalized();
    return u;
  }
  if (camera_class == CameraClass::kCentralInfinite) {
    const Eigen::Vector3d d = d2.normalized();
    const Eigen::Vector3d rd1 = r * d1.normalized();
    const Eigen::Vector3d n_par = (rd1 - d * d.dot(rd1)).normalized();
    Eigen::MatrixXd u = Eigen::MatrixXd::Zero(6, 3);
    u.block<3, 1>(0, 0) = d.cross(n_par);
    u.block<3, 1>(3, 1) = d;
    u.block<3, 1>(3, 2) = n_par;
    return u;
  }
  return Eigen::MatrixXd::Zero(6, 0);
}

bool PoseCovarianceFromInformation(const Eigen::Matrix<double, 6, 6>& information, const Eigen::MatrixXd& unobservable,
                                   double sigma_rad, double min_reciprocal_condition_number,
                                   PoseCovariance* covariance) {
  if (unobservable.rows() != 6 || unobservable.cols() > 6) return false;
  if (!information.allFinite() || !unobservable.allFinite() || !(sigma_rad > 0.0)) return false;
  // V: orthonormal complement of U (the trailing left singular vectors of U, or I if U is empty).
  Eigen::Matrix<double, 6, 6> q = Eigen::Matrix<double, 6, 6>::Identity();
  const int u = static_cast<int>(unobservable.cols());
  if (u > 0) q = Eigen::JacobiSVD<Eigen::MatrixXd>(unobservable, Eigen::ComputeFullU).matrixU();
  const Eigen::MatrixXd v = q.rightCols(6 - u);
  const Eigen::MatrixXd reduced = v.transpose() * information * v;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (reduced + reduced.transpose()));
  const int k = 6 - u;
  if (k == 0 || !(eig.eigenvalues()(k - 1) > 0.0)) return false;
  const double max_eig = eig.eigenvalues()(k - 1);

  // covariance = sigma^2 F F^T with F = V W Lambda^-1/2 over the kept eigenpairs (W, Lambda).
  Eigen::MatrixXd f(6, k);
  Eigen::MatrixXd dropped(6, k);
  int kept = 0, num_dropped = 0;
  for (int i = k - 1; i >= 0; --i) {
    const double lambda = eig.eigenvalues()(i);
    const Eigen::VectorXd direction = v * eig.eigenvectors().col(i);
    if (lambda >= min_reciprocal_condition_number * max_eig) {
      f.col(kept++) = direction / std::sqrt(lambda);
    } else {
      dropped.col(num_dropped++) = direction;
    }
  }
  PoseCovariance out;
  out.sigma_rad = sigma_rad;
  out.num_observable = kept;
  out.covariance = sigma_rad * sigma_rad * f.leftCols(kept) * f.leftCols(kept).transpose();
  out.covariance = (0.5 * (out.covariance + out.covariance.transpose())).eval();
  out.unobservable_directions.resize(6, u + num_dropped);
  out.unobservable_directions << q.leftCols(u), dropped.leftCols(num_dropped);
  *covariance = out;
  return true;
}

}  // namespace ncsfm
