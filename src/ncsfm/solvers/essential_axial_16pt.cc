#include "ncsfm/solvers/essential_axial_16pt.h"

#include <Eigen/SVD>

#include "ncsfm/geometry/generalized_essential.h"
#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace {

// Relative tolerance for recognising the coincident-axes family in a unit-norm null basis: the basis
// is accurate to ~1e-12 on exact data (either path), while a generic 2-D null space has E blocks and
// off-axis R entries of order 1.
constexpr double kSpecialPoseTolerance = 1e-6;

// theta indices of R13, R23, R31, R32 (zero for a rotation about z, possibly flipping it).
constexpr int kOffAxisR[4] = {11, 14, 15, 16};

bool CoincidentAxes(const Eigen::MatrixXd& basis, Eigen::VectorXd* theta) {
  // The family {theta(R, s e3)} = span{theta(R, 0), (-[e3]x R, 0)}: look for the member with E = 0.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(basis.topRows(9), Eigen::ComputeFullV);
  if (svd.singularValues()(1) > kSpecialPoseTolerance) return false;
  const Eigen::VectorXd member = basis * svd.matrixV().col(1);
  for (int k : kOffAxisR) {
    if (std::abs(member(k)) > kSpecialPoseTolerance * member.norm()) return false;
  }
  *theta = member;
  return true;
}

internal::LinearEssentialSpec MakeAxialSpec() {
  internal::LinearEssentialSpec spec;
  spec.camera_class = CameraClass::kAxialFinite;
  spec.num_unknowns = 17;
  spec.reduced_size = 5;
  for (int j = 0; j < 5; ++j) spec.reduced_indices[j] = j;
  int k = 0;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) spec.unknowns[k++] = {0, r, c};
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      if (r == 2 && c == 2) continue;  // R33 multiplies only b3 = 0
      spec.unknowns[k++] = {1, r, c};
    }
  }
  spec.shift_along_z_only = true;
  spec.special_pose = &CoincidentAxes;
  spec.special_pose_kind = LinearEssentialDiagnostics::SpecialPose::kCoincidentAxes;
  return spec;
}

const internal::LinearEssentialSpec& AxialSpec() {
  static const internal::LinearEssentialSpec spec = MakeAxialSpec();
  return spec;
}

}  // namespace

int EssentialAxial16pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                       std::vector<ReducedEssential>* solutions) {
  return EssentialAxial16pt(rays1, rays2, LinearEssentialOptions(), solutions, nullptr);
}

int EssentialAxial16pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                       const LinearEssentialOptions& options, std::vector<ReducedEssential>* solutions,
                       LinearEssentialDiagnostics* diagnostics) {
  return internal::SolveLinearEssential(AxialSpec(), rays1, rays2, options, solutions, diagnostics);
}

Eigen::VectorXd EssentialAxialUnknowns(const Rigid3d& cam2_from_cam1) {
  return internal::ExtractUnknowns(AxialSpec(), GeneralizedEssentialFromPose(cam2_from_cam1));
}

Eigen::MatrixXd EssentialAxialMatrixFromUnknowns(const Eigen::VectorXd& theta) {
  return internal::ReducedMatrix(AxialSpec(), internal::EmbedUnknowns(AxialSpec(), theta));
}

Eigen::VectorXd EssentialAxialUnknownsFromMatrix(const Eigen::MatrixXd& reduced) {
  return internal::ExtractUnknowns(AxialSpec(), internal::EmbedReducedMatrix(AxialSpec(), reduced));
}

}  // namespace ncsfm
