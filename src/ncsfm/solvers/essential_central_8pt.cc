#include "ncsfm/solvers/essential_central_8pt.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/solvers/null_space.h"
#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace {

constexpr int kMinimalSample = 8;
constexpr int kNumUnknowns = 9;
// Normalised singular values of the conditioned design matrix below this count towards the nullity.
// Noise-free data put the true null singular value at ~1e-15; genuine solutions keep the next one above
// ~1e-6 unless the configuration is (numerically) degenerate.
constexpr double kNullityTolerance = 1e-10;
// Smallest eigenvalue of the second-moment matrix kept in the whitening, relative to the largest: a
// coplanar bundle is left unwhitened in the missing direction instead of blowing up.
constexpr double kMinWhiteningEigenvalueRatio = 1e-8;
// A degenerate system is reported as "no translation" if one rotation maps every direction of view 1
// onto its match in view 2 to within this angle (radians).
constexpr double kPureRotationTolerance = 1e-7;

void SetStatus(Status* status, StatusCode code, const std::string& message) {
  if (status != nullptr) *status = Status(code, message);
}

// T = C^{-1/2}, C = mean(d d^T) over the unit directions d.
Eigen::Matrix3d WhiteningTransform(const std::vector<Eigen::Vector3d>& directions) {
  Eigen::Matrix3d second_moment = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& d : directions) second_moment += d * d.transpose();
  second_moment /= static_cast<double>(directions.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(second_moment);
  const double largest = eig.eigenvalues()(2);
  Eigen::Vector3d inv_sqrt;
  for (int k = 0; k < 3; ++k) {
    inv_sqrt(k) = 1.0 / std::sqrt(std::max(eig.eigenvalues()(k), kMinWhiteningEigenvalueRatio * largest));
  }
  return eig.eigenvectors() * inv_sqrt.asDiagonal() * eig.eigenvectors().transpose();
}

// Largest angle (radians) between d2 and R d1 over all pairs, for the rotation R that best maps the
// view-1 directions onto the view-2 directions (Kabsch / orthogonal Procrustes).
double RotationOnlyFitError(const std::vector<Eigen::Vector3d>& d1, const std::vector<Eigen::Vector3d>& d2) {
  Eigen::Matrix3d correlation = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < d1.size(); ++i) correlation += d2[i] * d1[i].transpose();
  const Eigen::Matrix3d r = ProjectToSO3(correlation);
  double worst = 0.0;
  for (size_t i = 0; i < d1.size(); ++i) worst = std::max(worst, AngleBetweenVectors(r * d1[i], d2[i]));
  return worst;
}

// Unit directions of the lines, or false (with a message) on a non-finite coordinate or a zero direction.
bool UnitDirections(const std::vector<PluckerLine>& lines, const char* view, std::vector<Eigen::Vector3d>* out,
                    std::string* error) {
  out->clear();
  out->reserve(lines.size());
  for (size_t i = 0; i < lines.size(); ++i) {
    if (!lines[i].coordinates().allFinite()) {
      *error = std::string("ray ") + std::to_string(i) + " of " + view + " has a non-finite coordinate";
      return false;
    }
    const double norm = lines[i].direction().norm();
    if (!(norm > 0.0)) {
      *error = std::string("ray ") + std::to_string(i) + " of " + view + " has a zero direction";
      return false;
    }
    out->push_back(lines[i].direction() / norm);
  }
  return true;
}

}  // namespace

int EssentialCentral8pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                        std::vector<ReducedEssential>* solutions, Status* status) {
  solutions->clear();
  SetStatus(status, StatusCode::kOk, "");
  if (rays1.size() != rays2.size()) {
    SetStatus(status, StatusCode::kInvalidArgument,
              "rays1 and rays2 differ in size (" + std::to_string(rays1.size()) + " vs " +
                  std::to_string(rays2.size()) + ")");
    return 0;
  }
  const int n = static_cast<int>(rays1.size());
  if (n < kMinimalSample) {
    SetStatus(status, StatusCode::kUnderdetermined,
              std::to_string(n) + " correspondences; the central-finite 8-point solver needs at least 8");
    return 0;
  }
  std::vector<Eigen::Vector3d> d1, d2;
  std::string error;
  if (!UnitDirections(rays1, "view 1", &d1, &error) || !UnitDirections(rays2, "view 2", &d2, &error)) {
    SetStatus(status, StatusCode::kInvalidArgument, error);
    return 0;
  }

  // Conditioned design matrix: row . vec_rowmajor(E') = a2'^T E' a1'.
  const Eigen::Matrix3d t1 = WhiteningTransform(d1), t2 = WhiteningTransform(d2);
  Eigen::MatrixXd design(n, kNumUnknowns);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d a1 = t1 * d1[i], a2 = t2 * d2[i];
    for (int r = 0; r < 3; ++r) design.block<1, 3>(i, 3 * r) = a2(r) * a1.transpose();
  }
  const HomogeneousSolution solution = SolveHomogeneousFromDesign(design, kNullityTolerance);
  if (!solution.null_vector.allFinite()) {
    SetStatus(status, StatusCode::kNoSolution, "the SVD of the design matrix did not produce a finite null vector");
    return 0;
  }
  if (solution.nullity > 1) {
    const double rotation_error = RotationOnlyFitError(d1, d2);
    if (rotation_error < kPureRotationTolerance) {
      SetStatus(status, StatusCode::kDegenerate,
                "no translation: one rotation maps all rays of view 1 onto view 2 (largest error " +
                    std::to_string(rotation_error) + " rad), so E = 0 and the null space has dimension " +
                    std::to_string(solution.nullity));
    } else {
      SetStatus(status, StatusCode::kDegenerate,
                "the 8-point system has a null space of dimension " + std::to_string(solution.nullity) +
                    " (all points on one plane, repeated rays, or a critical configuration)");
    }
    return 0;
  }

  // Undo the conditioning, then project onto the essential manifold.
  Eigen::Matrix3d e_conditioned;
  for (int r = 0; r < 3; ++r) e_conditioned.row(r) = solution.null_vector.segment<3>(3 * r).transpose();
  const Eigen::Matrix3d e_raw = t2.transpose() * e_conditioned * t1;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(e_raw, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d e = svd.matrixU() * Eigen::Vector3d(1.0, 1.0, 0.0).asDiagonal() * svd.matrixV().transpose();
  e /= e.norm();
  if (!e.allFinite()) {
    SetStatus(status, StatusCode::kNoSolution, "the essential matrix is not finite after undoing the conditioning");
    return 0;
  }

  ReducedEssential result;
  result.camera_class = CameraClass::kCentralFinite;
  result.matrix = e;
  result.unknowns.resize(kNumUnknowns);
  for (int r = 0; r < 3; ++r) result.unknowns.segment<3>(3 * r) = e.row(r).transpose();
  result.null_singular_value = solution.singular_values(0);
  result.next_singular_value = solution.singular_values(1);
  result.num_correspondences = n;
  solutions->push_back(result);
  return 1;
}

}  // namespace ncsfm
