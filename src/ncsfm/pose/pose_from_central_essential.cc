#include "ncsfm/pose/pose_from_central_essential.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "ncsfm/geometry/skew.h"
#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace {

// Below this, sin(beta) (or the rotation part of E_ci relative to its norm) counts as zero.
constexpr double kMinSinBeta = 1e-12;

void SetStatus(Status* status, StatusCode code, const std::string& message) {
  if (status != nullptr) *status = Status(code, message);
}

// ||theta_hat - lambda theta|| / ||theta_hat|| for the best lambda (theta_hat != 0).
double AlgebraicResidual(const Eigen::VectorXd& theta_hat, const Eigen::VectorXd& theta) {
  const double hat_norm = theta_hat.norm();
  const double theta_sq = theta.squaredNorm();
  if (!(theta_sq > 0.0)) return 1.0;
  const double lambda = theta_hat.dot(theta) / theta_sq;
  return (theta_hat - lambda * theta).norm() / hat_norm;
}

// Checks class, size, finiteness and a nonzero norm of the matrix.
bool CheckEssential(const ReducedEssential& essential, CameraClass expected, Status* status) {
  if (essential.camera_class != expected) {
    SetStatus(status, StatusCode::kInvalidArgument,
              std::string("expected a ") + CameraClassName(expected) + " essential matrix, got " +
                  CameraClassName(essential.camera_class));
    return false;
  }
  if (essential.matrix.rows() != 3 || essential.matrix.cols() != 3) {
    SetStatus(status, StatusCode::kInvalidArgument,
              "the essential matrix is " + std::to_string(essential.matrix.rows()) + "x" +
                  std::to_string(essential.matrix.cols()) + ", expected 3x3");
    return false;
  }
  if (!essential.matrix.allFinite() || !(essential.matrix.norm() > 0.0)) {
    SetStatus(status, StatusCode::kInvalidArgument, "the essential matrix is zero or not finite");
    return false;
  }
  return true;
}

void SortByResidual(std::vector<RelativePoseCandidate>* candidates) {
  std::stable_sort(candidates->begin(), candidates->end(),
                   [](const RelativePoseCandidate& x, const RelativePoseCandidate& y) {
                     return x.algebraic_residual < y.algebraic_residual;
                   });
}

// Row-major entries of -[t]x R.
Eigen::VectorXd CentralFiniteUnknowns(const Rigid3d& pose) {
  const Eigen::Matrix3d e = -Skew(pose.translation) * pose.rotation;
  Eigen::VectorXd theta(9);
  for (int r = 0; r < 3; ++r) theta.segment<3>(3 * r) = e.row(r).transpose();
  return theta;
}

// (E11, E12, E13, E21, E31) of E_ci = E_n rows/cols 3:5.
Eigen::VectorXd CentralInfiniteUnknowns(const Rigid3d& pose) {
  const Eigen::Matrix3d& r = pose.rotation;
  const Eigen::Vector3d& t = pose.translation;
  Eigen::VectorXd theta(5);
  theta << t.y() * r(0, 2) - t.x() * r(1, 2), r(2, 0), r(2, 1), r(0, 2), r(1, 2);
  return theta;
}

}  // namespace

int PoseFromCentralFiniteEssential(const ReducedEssential& essential, std::vector<RelativePoseCandidate>* candidates,
                                   Status* status) {
  candidates->clear();
  SetStatus(status, StatusCode::kOk, "");
  if (!CheckEssential(essential, CameraClass::kCentralFinite, status)) return 0;
  const Eigen::Matrix3d e = essential.matrix / essential.matrix.norm();
  Eigen::VectorXd theta_hat(9);
  for (int r = 0; r < 3; ++r) theta_hat.segment<3>(3 * r) = e.row(r).transpose();

  // The sign of E is free, so U and V may each be negated to make them rotations.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(e, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU(), v = svd.matrixV();
  if (u.determinant() < 0.0) u = -u;
  if (v.determinant() < 0.0) v = -v;
  Eigen::Matrix3d w;
  w << 0.0, -1.0, 0.0,
       1.0, 0.0, 0.0,
       0.0, 0.0, 1.0;
  const Eigen::Matrix3d rotations[2] = {u * w * v.transpose(), u * w.transpose() * v.transpose()};
  const Eigen::Vector3d u3 = u.col(2);
  for (const Eigen::Matrix3d& r : rotations) {
    for (double sign : {1.0, -1.0}) {
      RelativePoseCandidate c;
      c.cam2_from_cam1 = Rigid3d(r, sign * u3);
      c.algebraic_residual = AlgebraicResidual(theta_hat, CentralFiniteUnknowns(c.cam2_from_cam1));
      c.unobservable = kTranslationScale;
      candidates->push_back(c);
    }
  }
  SortByResidual(candidates);
  return static_cast<int>(candidates->size());
}

bool CentralInfiniteObservablesFromPose(const Rigid3d& cam2_from_cam1, CentralInfiniteObservables* observables) {
  const Eigen::Matrix3d& r = cam2_from_cam1.rotation;
  const Eigen::Vector3d& t = cam2_from_cam1.translation;
  // R13 = cos(alpha) sin(beta), R23 = sin(alpha) sin(beta), R31 = -sin(beta) cos(gamma), R32 = sin(beta) sin(gamma).
  if (!(Eigen::Vector2d(r(0, 2), r(1, 2)).norm() > kMinSinBeta)) return false;
  observables->alpha = std::atan2(r(1, 2), r(0, 2));
  observables->gamma = std::atan2(r(2, 1), -r(2, 0));
  observables->t_perp = t.y() * std::cos(observables->alpha) - t.x() * std::sin(observables->alpha);
  return true;
}

Rigid3d CentralInfiniteRepresentativePose(const CentralInfiniteObservables& observables, bool positive_beta) {
  const double beta = positive_beta ? M_PI / 2.0 : -M_PI / 2.0;
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(observables.alpha, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(beta, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(observables.gamma, Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  const Eigen::Vector3d t =
      observables.t_perp * Eigen::Vector3d(-std::sin(observables.alpha), std::cos(observables.alpha), 0.0);
  return Rigid3d(r, t);
}

int PoseFromCentralInfiniteEssential(const ReducedEssential& essential,
                                     std::vector<RelativePoseCandidate>* candidates, Status* status) {
  candidates->clear();
  SetStatus(status, StatusCode::kOk, "");
  if (!CheckEssential(essential, CameraClass::kCentralInfinite, status)) return 0;
  const Eigen::Matrix3d& m = essential.matrix;
  Eigen::VectorXd theta_hat(5);
  theta_hat << m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(2, 0);
  theta_hat /= theta_hat.norm();
  if (!theta_hat.allFinite()) {
    SetStatus(status, StatusCode::kInvalidArgument, "the free entries of E_ci are all zero");
    return 0;
  }
  // theta ∝ sin(beta) (t_perp, -cos(gamma), sin(gamma), cos(alpha), sin(alpha)).
  const double k_column = Eigen::Vector2d(theta_hat(3), theta_hat(4)).norm();
  const double k_row = Eigen::Vector2d(theta_hat(1), theta_hat(2)).norm();
  const double k = 0.5 * (k_column + k_row);
  if (!(k_column > kMinSinBeta && k_row > kMinSinBeta)) {
    SetStatus(status, StatusCode::kDegenerate,
              "E_ci has no rotation part (R13 = R23 = 0 or R31 = R32 = 0): beta = 0, alpha and gamma are not "
              "determined");
    return 0;
  }
  CentralInfiniteObservables observables;
  observables.alpha = std::atan2(theta_hat(4), theta_hat(3));
  observables.gamma = std::atan2(theta_hat(2), -theta_hat(1));
  observables.t_perp = theta_hat(0) / k;

  for (bool positive_beta : {true, false}) {
    RelativePoseCandidate c;
    c.cam2_from_cam1 = CentralInfiniteRepresentativePose(observables, positive_beta);
    c.algebraic_residual = AlgebraicResidual(theta_hat, CentralInfiniteUnknowns(c.cam2_from_cam1));
    c.unobservable = kRotationAboutInfiniteAxis | kTranslationTransverse;
    candidates->push_back(c);
  }
  SortByResidual(candidates);
  return static_cast<int>(candidates->size());
}

int PoseFromCentralEssential(const ReducedEssential& essential, std::vector<RelativePoseCandidate>* candidates,
                             Status* status) {
  switch (essential.camera_class) {
    case CameraClass::kCentralFinite:
      return PoseFromCentralFiniteEssential(essential, candidates, status);
    case CameraClass::kCentralInfinite:
      return PoseFromCentralInfiniteEssential(essential, candidates, status);
    default:
      break;
  }
  candidates->clear();
  SetStatus(status, StatusCode::kInvalidArgument,
            std::string("not a central camera class: ") + CameraClassName(essential.camera_class));
  return 0;
}

}  // namespace ncsfm
