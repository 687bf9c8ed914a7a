#include "ncsfm/solvers/essential_axial_infinite_11pt.h"

#include <Eigen/SVD>

#include "ncsfm/geometry/generalized_essential.h"
#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace {

// Relative tolerance for recognising the same-infinite-axis family in a unit-norm null basis (exact
// data: ~1e-12 on either path; a generic 2-D null space has these entries of order 1).
constexpr double kSpecialPoseTolerance = 1e-6;

// theta indices: R12, R13, R21, R31 vanish for R e1 = ±e1; R23, R32 carry the angle about e1.
constexpr int kOffAxisR[4] = {4, 5, 6, 9};
constexpr int kR23 = 8, kR32 = 10;

bool SameInfiniteAxis(const Eigen::MatrixXd& basis, Eigen::VectorXd* theta) {
  for (int k : kOffAxisR) {
    if (basis.row(k).norm() > kSpecialPoseTolerance) return false;
  }
  // In the family R(2:3, 2:3) = [[c, -s], [s, c]] (R e1 = e1) or [[-c, s], [s, c]] (R e1 = -e1):
  // (R23, R32) is proportional to s in every member, so one member has s = 0.
  Eigen::Matrix2d angle_rows;
  angle_rows << basis.row(kR23), basis.row(kR32);
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(angle_rows, Eigen::ComputeFullV);
  if (svd.singularValues()(1) > kSpecialPoseTolerance) return false;
  *theta = basis * svd.matrixV().col(1);
  return true;
}

internal::LinearEssentialSpec MakeAxialInfiniteSpec() {
  internal::LinearEssentialSpec spec;
  spec.camera_class = CameraClass::kAxialInfinite;
  spec.num_unknowns = 12;
  spec.reduced_size = 5;
  for (int j = 0; j < 5; ++j) spec.reduced_indices[j] = j + 1;
  int k = 0;
  for (int r = 1; r < 3; ++r) {
    for (int c = 1; c < 3; ++c) spec.unknowns[k++] = {0, r, c};
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      if (r == 0 && c == 0) continue;  // R11 multiplies only a1 = 0
      spec.unknowns[k++] = {1, r, c};
    }
  }
  spec.shift_along_z_only = false;
  spec.special_pose = &SameInfiniteAxis;
  spec.special_pose_kind = LinearEssentialDiagnostics::SpecialPose::kSameInfiniteAxis;
  return spec;
}

const internal::LinearEssentialSpec& AxialInfiniteSpec() {
  static const internal::LinearEssentialSpec spec = MakeAxialInfiniteSpec();
  return spec;
}

}  // namespace

int EssentialAxialInfinite11pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                               std::vector<ReducedEssential>* solutions) {
  return EssentialAxialInfinite11pt(rays1, rays2, LinearEssentialOptions(), solutions, nullptr);
}

int EssentialAxialInfinite11pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                               const LinearEssentialOptions& options, std::vector<ReducedEssential>* solutions,
                               LinearEssentialDiagnostics* diagnostics) {
  return internal::SolveLinearEssential(AxialInfiniteSpec(), rays1, rays2, options, solutions, diagnostics);
}

Eigen::VectorXd EssentialAxialInfiniteUnknowns(const Rigid3d& cam2_from_cam1) {
  return internal::ExtractUnknowns(AxialInfiniteSpec(), GeneralizedEssentialFromPose(cam2_from_cam1));
}

Eigen::MatrixXd EssentialAxialInfiniteMatrixFromUnknowns(const Eigen::VectorXd& theta) {
  return internal::ReducedMatrix(AxialInfiniteSpec(), internal::EmbedUnknowns(AxialInfiniteSpec(), theta));
}

Eigen::VectorXd EssentialAxialInfiniteUnknownsFromMatrix(const Eigen::MatrixXd& reduced) {
  return internal::ExtractUnknowns(AxialInfiniteSpec(), internal::EmbedReducedMatrix(AxialInfiniteSpec(), reduced));
}

}  // namespace ncsfm
