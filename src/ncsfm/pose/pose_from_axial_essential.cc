#include "ncsfm/pose/pose_from_axial_essential.h"

#include <algorithm>
#include <cmath>

#include <Eigen/SVD>

#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/geometry/skew.h"
#include "ncsfm/pose/pose_from_noncentral_essential.h"
#include "ncsfm/solvers/essential_axial_16pt.h"
#include "ncsfm/solvers/essential_axial_infinite_11pt.h"

namespace ncsfm {

bool AxialPoseOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* what) {
    if (error) *error = what;
    return false;
  };
  if (max_completion_iterations < 1) return fail("max_completion_iterations must be >= 1");
  if (!(completion_tolerance > 0.0)) return fail("completion_tolerance must be > 0");
  if (!(special_pose_singular_value >= 0.0)) return fail("special_pose_singular_value must be >= 0");
  if (!(special_pose_tolerance > 0.0)) return fail("special_pose_tolerance must be > 0");
  return true;
}

namespace {

using Mask3 = Eigen::Matrix<bool, 3, 3>;

// The rotation closest to the known entries of m (mask): alternate R = projSO3(M) with putting the
// known entries back into M (MATH.md §4). Each step cannot increase the distance of R to the known
// entries; on exact data the start is already a rotation.
Eigen::Matrix3d CompleteRotation(const Eigen::Matrix3d& m, const Mask3& known, const AxialPoseOptions& options) {
  Eigen::Matrix3d r = ProjectToSO3(m);
  for (int it = 0; it < options.max_completion_iterations; ++it) {
    Eigen::Matrix3d next = r;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        if (known(i, j)) next(i, j) = m(i, j);
      }
    }
    next = ProjectToSO3(next);
    const double change = (next - r).norm();
    r = next;
    if (change < options.completion_tolerance) break;
  }
  return r;
}

// Least-squares scale of the known R entries: argmin_lambda sum (k_ij - lambda r_ij)^2.
double FitScale(const Eigen::Matrix3d& k, const Mask3& known, const Eigen::Matrix3d& r) {
  double num = 0.0, den = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (!known(i, j)) continue;
      num += k(i, j) * r(i, j);
      den += r(i, j) * r(i, j);
    }
  }
  return den > 0.0 ? num / den : 0.0;
}

void SortByResidual(std::vector<RelativePoseCandidate>* candidates) {
  std::stable_sort(candidates->begin(), candidates->end(),
                   [](const RelativePoseCandidate& a, const RelativePoseCandidate& b) {
                     return a.algebraic_residual < b.algebraic_residual;
                   });
}

bool ValidInput(const ReducedEssential& essential, CameraClass expected, const AxialPoseOptions& options) {
  const Eigen::MatrixXd& e = essential.matrix;
  return options.IsValid(nullptr) && essential.camera_class == expected && e.rows() == 5 && e.cols() == 5 &&
         e.allFinite();
}

}  // namespace

int PoseFromAxialEssential(const ReducedEssential& essential, std::vector<RelativePoseCandidate>* candidates) {
  return PoseFromAxialEssential(essential, AxialPoseOptions(), candidates);
}

int PoseFromAxialEssential(const ReducedEssential& essential, const AxialPoseOptions& options,
                           std::vector<RelativePoseCandidate>* candidates) {
  candidates->clear();
  if (!ValidInput(essential, CameraClass::kAxialFinite, options)) return 0;
  const Eigen::MatrixXd& e = essential.matrix;
  // Known entries of lambda R: columns 1:2 (C) and rows 1:2 (Rw); their 2x2 overlap is one set of
  // unknowns, averaged in case the matrix was not built by the solver.
  const Eigen::MatrixXd c = e.block(0, 3, 3, 2);
  const Eigen::MatrixXd rw = e.block(3, 0, 2, 3);
  const double abs_lambda = std::sqrt((c.squaredNorm() + rw.squaredNorm()) / 4.0);
  if (!(abs_lambda > 0.0)) return 0;
  Eigen::Matrix3d k = Eigen::Matrix3d::Zero();
  Mask3 known = Mask3::Constant(true);
  known(2, 2) = false;
  k.leftCols<2>() = c;
  k.topRows<2>() = rw;
  k.topLeftCorner<2, 2>() = 0.5 * (c.topRows<2>() + rw.leftCols<2>());
  const Eigen::VectorXd theta_hat = EssentialAxialUnknownsFromMatrix(e);
  const bool null_space_2d = essential.next_singular_value <= options.special_pose_singular_value;
  const double tol = options.special_pose_tolerance;

  for (const double sign : {1.0, -1.0}) {
    Eigen::Matrix3d m = k / (sign * abs_lambda);
    m(2, 2) = m.col(0).cross(m.col(1))(2);
    const Eigen::Matrix3d r = CompleteRotation(m, known, options);
    const double lambda = FitScale(k, known, r);
    if (!(std::abs(lambda) > 0.0)) continue;
    Eigen::Vector3d t = Unskew(-(e.topLeftCorner<3, 3>() / lambda) * r.transpose());
    RelativePoseCandidate cand;
    cand.cam2_from_cam1 = Rigid3d(r, t);
    cand.algebraic_residual = internal::AlgebraicResidual(theta_hat, EssentialAxialUnknowns(cand.cam2_from_cam1));
    const bool axis_fixed = std::abs(r(0, 2)) <= tol && std::abs(r(1, 2)) <= tol && std::abs(r(2, 0)) <= tol &&
                            std::abs(r(2, 1)) <= tol;
    // Flag only a candidate that fits: the wrong sign can also land on a rotation about the axis.
    if (null_space_2d && axis_fixed && t.head<2>().norm() <= tol * std::max(1.0, t.norm()) &&
        cand.algebraic_residual <= tol) {
      cand.unobservable = kTranslationAlongAxis;
      cand.cam2_from_cam1.translation.z() = 0.0;
      cand.algebraic_residual =
          internal::AlgebraicResidual(theta_hat, EssentialAxialUnknowns(cand.cam2_from_cam1));
    }
    if (!std::isfinite(cand.algebraic_residual) || !cand.cam2_from_cam1.translation.allFinite()) continue;
    candidates->push_back(cand);
  }
  SortByResidual(candidates);
  return static_cast<int>(candidates->size());
}

int PoseFromAxialInfiniteEssential(const ReducedEssential& essential,
                                   std::vector<RelativePoseCandidate>* candidates) {
  return PoseFromAxialInfiniteEssential(essential, AxialPoseOptions(), candidates);
}

int PoseFromAxialInfiniteEssential(const ReducedEssential& essential, const AxialPoseOptions& options,
                                   std::vector<RelativePoseCandidate>* candidates) {
  candidates->clear();
  if (!ValidInput(essential, CameraClass::kAxialInfinite, options)) return 0;
  const Eigen::MatrixXd& e = essential.matrix;
  // Reduced order (a2, a3, b1, b2, b3): E_hat(1:2, 3:5) ~ lambda R(2:3, :), E_hat(3:5, 1:2) ~ lambda R(:, 2:3).
  const Eigen::MatrixXd top = e.block(0, 2, 2, 3);
  const Eigen::MatrixXd left = e.block(2, 0, 3, 2);
  const double abs_lambda = std::sqrt((top.squaredNorm() + left.squaredNorm()) / 4.0);
  if (!(abs_lambda > 0.0)) return 0;
  Eigen::Matrix3d k = Eigen::Matrix3d::Zero();
  Mask3 known = Mask3::Constant(true);
  known(0, 0) = false;
  k.bottomRows<2>() = top;
  k.rightCols<2>() = left;
  k.bottomRightCorner<2, 2>() = 0.5 * (top.rightCols<2>() + left.bottomRows<2>());
  const Eigen::VectorXd theta_hat = EssentialAxialInfiniteUnknownsFromMatrix(e);
  const bool null_space_2d = essential.next_singular_value <= options.special_pose_singular_value;
  const double tol = options.special_pose_tolerance;
  const Eigen::Vector4d e_block(e(0, 0), e(0, 1), e(1, 0), e(1, 1));  // E22, E23, E32, E33

  for (const double sign : {1.0, -1.0}) {
    Eigen::Matrix3d m = k / (sign * abs_lambda);
    m(0, 0) = m.row(1).cross(m.row(2))(0);
    const Eigen::Matrix3d r = CompleteRotation(m, known, options);
    const double lambda = FitScale(k, known, r);
    if (!(std::abs(lambda) > 0.0)) continue;
    // E(2:3, 2:3) of -[t]x R, linear in t (MATH.md §4 ai); rank 3 unless R12 = R13 = 0.
    Eigen::Matrix<double, 4, 3> a;
    a << r(2, 1), 0.0, -r(0, 1),
         r(2, 2), 0.0, -r(0, 2),
         -r(1, 1), r(0, 1), 0.0,
         -r(1, 2), r(0, 2), 0.0;
    Eigen::JacobiSVD<Eigen::Matrix<double, 4, 3>> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
    svd.setThreshold(tol);  // minimum-norm solution when the system loses rank
    const Eigen::Vector3d t = svd.solve(e_block / lambda);
    RelativePoseCandidate cand;
    cand.cam2_from_cam1 = Rigid3d(r, t);
    cand.algebraic_residual =
        internal::AlgebraicResidual(theta_hat, EssentialAxialInfiniteUnknowns(cand.cam2_from_cam1));
    const bool axis_fixed = std::abs(r(0, 1)) <= tol && std::abs(r(0, 2)) <= tol && std::abs(r(1, 0)) <= tol &&
                            std::abs(r(2, 0)) <= tol;
    // Flag only a candidate that fits: the wrong sign can also land on R e1 = ±e1.
    if (null_space_2d && axis_fixed && cand.algebraic_residual <= tol) {
      cand.unobservable = kRotationAboutInfiniteAxis | kTranslationTransverse;
      cand.cam2_from_cam1.translation.y() = 0.0;
      cand.cam2_from_cam1.translation.z() = 0.0;
      cand.algebraic_residual =
          internal::AlgebraicResidual(theta_hat, EssentialAxialInfiniteUnknowns(cand.cam2_from_cam1));
    }
    if (!std::isfinite(cand.algebraic_residual) || !cand.cam2_from_cam1.translation.allFinite()) continue;
    candidates->push_back(cand);
  }
  SortByResidual(candidates);
  return static_cast<int>(candidates->size());
}

}  // namespace ncsfm
