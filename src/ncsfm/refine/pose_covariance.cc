#include "ncsfm/refine/pose_covariance.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <unsupported/Eigen/SpecialFunctions>

#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace {

constexpr double kPointPseudoInverseRcond = 1e-12;
// A correspondence is testable if every eigenvalue of its leverage matrix H_i is below 1 minus this margin.
constexpr double kUntestableLeverageMargin = 1e-9;
// The fast path of PointResidualComplement takes B^T B's eigenvalues above this times the largest as rank 3 (well
// above the SVD path's threshold, so that the two agree wherever the fast path is taken).
constexpr double kFastPathRankRcond = 1e-8;

// Checks that `jacobian` has the layout of SchurComplementPoseInformation; *num_blocks receives the number of
// residual blocks.
bool CheckJacobianLayout(const ceres::CRSMatrix& jacobian, int pose_size, int residuals_per_block, int num_points,
                         int point_size, int* num_blocks) {
  if (pose_size <= 0 || residuals_per_block <= 0 || num_points < 0 || point_size <= 0) return false;
  if (jacobian.num_cols != pose_size + point_size * num_points) return false;
  if (jacobian.num_rows % residuals_per_block != 0) return false;
  *num_blocks = jacobian.num_rows / residuals_per_block;
  if (num_points > 0 && *num_blocks != num_points) return false;
  return static_cast<int>(jacobian.rows.size()) == jacobian.num_rows + 1;
}

// The pose columns *a and point columns *b (zero without points) of residual block `block`. Returns false if
// the block touches another block's point.
bool ExtractBlock(const ceres::CRSMatrix& jacobian, int pose_size, int residuals_per_block, int num_points,
                  int point_size, int block, Eigen::MatrixXd* a, Eigen::MatrixXd* b) {
  a->setZero(residuals_per_block, pose_size);
  b->setZero(residuals_per_block, point_size);
  const int point_col = pose_size + point_size * block;
  for (int r = 0; r < residuals_per_block; ++r) {
    const int row = block * residuals_per_block + r;
    for (int k = jacobian.rows[row]; k < jacobian.rows[row + 1]; ++k) {
      const int col = jacobian.cols[k];
      if (col < pose_size) {
        (*a)(r, col) = jacobian.values[k];
      } else if (num_points > 0 && col >= point_col && col < point_col + point_size) {
        (*b)(r, col - point_col) = jacobian.values[k];
      } else {
        return false;
      }
    }
  }
  return true;
}

// N, an orthonormal basis (rows x dof) of the complement of range(B) for a block's point columns B: the
// residual directions the point cannot absorb, dof = rows - rank(B), rank counting the singular values of B (its
// columns scaled to unit length) above sqrt(kPointPseudoInverseRcond) times the largest. Computed from B itself, never from B^T B: a point that
// collapsed onto a ray origin (where that view's angle costs nothing) has |B| ~ 1e8, and B^T B's eigenvalues then
// lose the small one to rounding. The common gold-standard block (4 x 3, clearly of rank 3: B^T B's eigenvalues
// within kFastPathRankRcond) takes the last column of B's Householder Q; the others an SVD.
Eigen::MatrixXd PointResidualComplement(const Eigen::MatrixXd& b_in) {
  // Columns scaled to unit length first (range(B) is the same), so that the rank does not depend on how the
  // point's tangent directions are scaled against each other.
  Eigen::MatrixXd b = b_in;
  for (int c = 0; c < b.cols(); ++c) {
    const double norm = b.col(c).norm();
    if (norm > 0.0) b.col(c) /= norm;
  }
  if (b.rows() == 4 && b.cols() == 3) {
    const Eigen::Matrix<double, 4, 3> b4 = b;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(b4.transpose() * b4, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d ev = eig.eigenvalues();
    if (ev(2) > 0.0 && ev(0) > kFastPathRankRcond * ev(2)) {
      const Eigen::HouseholderQR<Eigen::Matrix<double, 4, 3>> qr(b4);
      return Eigen::MatrixXd(qr.householderQ() * Eigen::Vector4d::UnitW());
    }
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(b, Eigen::ComputeFullU);
  const Eigen::VectorXd& sv = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < sv.size(); ++i) {
    if (sv(0) > 0.0 && sv(i) > std::sqrt(kPointPseudoInverseRcond) * sv(0)) ++rank;
  }
  return svd.matrixU().rightCols(b.rows() - rank);
}

}  // namespace

bool SchurComplementPoseInformation(const ceres::CRSMatrix& jacobian, int pose_size, int residuals_per_block,
                                    int num_points, Eigen::MatrixXd* information, int point_size) {
  int num_blocks = 0;
  if (!CheckJacobianLayout(jacobian, pose_size, residuals_per_block, num_points, point_size, &num_blocks)) {
    return false;
  }
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(pose_size, pose_size);
  Eigen::MatrixXd a, b;
  for (int block = 0; block < num_blocks; ++block) {
    if (!ExtractBlock(jacobian, pose_size, residuals_per_block, num_points, point_size, block, &a, &b)) {
      return false;  // a block touching another block's point: not the layout described
    }
    if (num_points == 0) {
      s.noalias() += a.transpose() * a;
      continue;
    }
    // A_i^T A_i - A_i^T B_i (B_i^T B_i)^+ B_i^T A_i = G^T G with G = N^T A_i: positive semi-definite by
    // construction, where subtracting the point's part could leave a negative eigenvalue.
    const Eigen::MatrixXd g = PointResidualComplement(b).transpose() * a;
    s.noalias() += g.transpose() * g;
  }
  *information = 0.5 * (s + s.transpose());
  return true;
}

bool ComputeCorrespondenceInfluences(const ceres::CRSMatrix& jacobian, const std::vector<double>& residuals,
                                     int pose_size, int residuals_per_block, int num_points,
                                     const Eigen::MatrixXd& information, const Eigen::MatrixXd& unobservable,
                                     double sigma_rad, double min_reciprocal_condition_number,
                                     std::vector<CorrespondenceInfluence>* influences) {
  int num_blocks = 0;
  if (!CheckJacobianLayout(jacobian, pose_size, residuals_per_block, num_points, 3, &num_blocks)) return false;
  if (static_cast<int>(residuals.size()) != jacobian.num_rows || !(sigma_rad > 0.0)) return false;
  if (information.rows() != pose_size || information.cols() != pose_size || !information.allFinite()) return false;
  if (unobservable.rows() != pose_size || unobservable.cols() >= pose_size || !unobservable.allFinite()) return false;
  // S^+ = V (V^T S V)^+ V^T, V an orthonormal basis of the complement of the unobservable motions.
  const int u = static_cast<int>(unobservable.cols());
  Eigen::MatrixXd q = Eigen::MatrixXd::Identity(pose_size, pose_size);
  if (u > 0) q = Eigen::JacobiSVD<Eigen::MatrixXd>(unobservable, Eigen::ComputeFullU).matrixU();
  const Eigen::MatrixXd v = q.rightCols(pose_size - u);
  const Eigen::MatrixXd reduced = v.transpose() * information * v;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Eigen::MatrixXd(0.5 * (reduced + reduced.transpose())));
  const int k = pose_size - u;
  const double max_eig = eig.eigenvalues()(k - 1);
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(k);
  for (int i = 0; i < k; ++i) {
    const double lambda = eig.eigenvalues()(i);
    if (max_eig > 0.0 && lambda > min_reciprocal_condition_number * max_eig) inv(i) = 1.0 / lambda;
  }
  const Eigen::MatrixXd w = v * eig.eigenvectors();
  const Eigen::MatrixXd s_pinv = w * inv.asDiagonal() * w.transpose();

  influences->assign(num_blocks, CorrespondenceInfluence());
  Eigen::MatrixXd a, b;
  for (int block = 0; block < num_blocks; ++block) {
    if (!ExtractBlock(jacobian, pose_size, residuals_per_block, num_points, 3, block, &a, &b)) return false;
    const Eigen::Map<const Eigen::VectorXd> r(residuals.data() + block * residuals_per_block, residuals_per_block);
    CorrespondenceInfluence& out = (*influences)[block];
    // N: orthonormal basis of the complement of range(B) (the identity without points).
    const Eigen::MatrixXd n = num_points > 0 ? PointResidualComplement(b)
                                             : Eigen::MatrixXd(Eigen::MatrixXd::Identity(residuals_per_block,
                                                                                         residuals_per_block));
    const int dof = static_cast<int>(n.cols());
    out.dof = dof;
    if (dof == 0) continue;
    if (dof == 1) {  // the common gold-standard block: a point fixed by its two rays, one residual left
      const Eigen::VectorXd g = a.transpose() * n.col(0);
      const double rho = n.col(0).dot(r);
      const double h = g.dot(s_pinv * g);
      out.leverage = std::clamp(h, 0.0, 1.0);
      if (!(h < 1.0 - kUntestableLeverageMargin)) continue;
      out.deletion_chi2 = rho * rho / ((1.0 - h) * sigma_rad * sigma_rad);
      out.testable = true;
      continue;
    }
    const Eigen::MatrixXd g = n.transpose() * a;  // dof x pose_size
    const Eigen::VectorXd rho = n.transpose() * r;
    const Eigen::MatrixXd h = g * s_pinv * g.transpose();
    out.leverage = std::clamp(h.trace(), 0.0, 1.0);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> h_eig(Eigen::MatrixXd(0.5 * (h + h.transpose())));
    if (!(h_eig.eigenvalues().maxCoeff() < 1.0 - kUntestableLeverageMargin)) continue;
    // (I - H)^-1 in H's eigenbasis.
    const Eigen::VectorXd z = h_eig.eigenvectors().transpose() * rho;
    double chi2 = 0.0;
    for (int i = 0; i < dof; ++i) chi2 += z(i) * z(i) / (1.0 - h_eig.eigenvalues()(i));
    out.deletion_chi2 = chi2 / (sigma_rad * sigma_rad);
    out.testable = true;
  }
  return true;
}

double ChiSquareSurvival(double x, int dof) {
  if (!(x > 0.0)) return 1.0;
  // Q(x; k + 2) = Q(x; k) + (x/2)^(k/2) e^(-x/2) / Gamma(k/2 + 1), from Q(x; 1) = erfc(sqrt(x/2)) and
  // Q(x; 2) = e^(-x/2).
  const double half = 0.5 * x;
  int k = dof % 2 == 1 ? 1 : 2;
  double q = k == 1 ? std::erfc(std::sqrt(half)) : std::exp(-half);
  for (; k < dof; k += 2) {
    q += std::exp(0.5 * k * std::log(half) - half - std::lgamma(0.5 * k + 1.0));
  }
  return std::min(q, 1.0);
}

double FSurvival(double f, int d1, int d2) {
  if (!(f > 0.0)) return 1.0;
  const double a = 0.5 * d2, b = 0.5 * d1;
  return std::clamp(Eigen::numext::betainc(a, b, d2 / (d2 + d1 * f)), 0.0, 1.0);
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
  if (camera_class == CameraClass::kXSlitFiniteInfinite && XSlitInfinitePlanesCoincide(cam2_from_cam1, d1, d2)) {
    const Eigen::Vector3d n = d2.normalized();
    const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(6, 3);
    m.block<3, 1>(0, 0) = n;
    m.block<3, 1>(3, 1) = u;
    m.block<3, 1>(3, 2) = v;
    return m;
  }
  return Eigen::MatrixXd::Zero(6, 0);
}

double XSlitInfinitePlanesAngle(const Rigid3d& cam2_from_cam1, const Eigen::Vector3d& n1, const Eigen::Vector3d& n2) {
  const double angle = AngleBetweenVectors(cam2_from_cam1.rotation * n1, n2);
  return std::min(angle, M_PI - angle);
}

bool XSlitInfinitePlanesCoincide(const Rigid3d& cam2_from_cam1, const Eigen::Vector3d& n1, const Eigen::Vector3d& n2) {
  if (!(n1.squaredNorm() > 0.0) || !(n2.squaredNorm() > 0.0)) return false;
  return XSlitInfinitePlanesAngle(cam2_from_cam1, n1, n2) < kPushbroomCoincidentPlanesRad;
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
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Eigen::MatrixXd(0.5 * (reduced + reduced.transpose())));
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
