#include "ncsfm/solvers/essential_xslit_13pt.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ncsfm/geometry/skew.h"
#include "ncsfm/solvers/null_space.h"
#include "ncsfm/solvers/unknown_layout.h"

namespace ncsfm {
namespace {

constexpr int kNumUnknowns = kXSlitFiniteFiniteNumUnknowns;
constexpr int kMinimalCorrespondences = kNumUnknowns - 1;
// Up to this many correspondences the null vector comes from an SVD of the design matrix (full
// accuracy); above, from the normal equations (memory independent of N).
constexpr int kMaxCorrespondencesForSvd = 2000;
// Nullity tolerances on normalised singular values. The normal equations square the system, so their
// round-off floor is ~1e-8 instead of ~1e-16.
constexpr double kSvdNullityTolerance = 1e-9;
constexpr double kNormalEquationsNullityTolerance = 1e-6;

// Position (0-based row, column) of E_xff -> index into theta; -1 for the structural zero (4,4).
constexpr int kUnknownIndex[4][4] = {
    {0, 1, 2, 9},
    {3, 4, 5, 10},
    {6, 7, 8, 11},
    {12, 10, 13, -1},
};

// Coefficients of theta in r2^T E_xff r1.
XSlitFiniteFiniteUnknowns DesignRow(const Eigen::Vector4d& r1, const Eigen::Vector4d& r2) {
  XSlitFiniteFiniteUnknowns row = XSlitFiniteFiniteUnknowns::Zero();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (kUnknownIndex[i][j] >= 0) row(kUnknownIndex[i][j]) += r2(i) * r1(j);
    }
  }
  return row;
}

bool IsFinite(const PluckerLine& l) { return l.coordinates().allFinite(); }

Status CheckInput(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2) {
  if (rays1.size() != rays2.size()) {
    return Status(StatusCode::kInvalidArgument, "EssentialXSlit13pt: " + std::to_string(rays1.size()) +
                                                    " rays in view 1 but " + std::to_string(rays2.size()) +
                                                    " in view 2");
  }
  for (size_t i = 0; i < rays1.size(); ++i) {
    for (const PluckerLine* l : {&rays1[i], &rays2[i]}) {
      if (!IsFinite(*l)) {
        return Status(StatusCode::kInvalidArgument,
                      "EssentialXSlit13pt: correspondence " + std::to_string(i) + " has a non-finite coordinate");
      }
      if (!(l->direction().squaredNorm() > 0.0)) {
        return Status(StatusCode::kInvalidArgument,
                      "EssentialXSlit13pt: correspondence " + std::to_string(i) + " has a zero direction");
      }
    }
  }
  if (static_cast<int>(rays1.size()) < kMinimalCorrespondences) {
    return Status(StatusCode::kUnderdetermined, "EssentialXSlit13pt: " + std::to_string(rays1.size()) +
                                                    " correspondences, at least " +
                                                    std::to_string(kMinimalCorrespondences) + " needed");
  }
  return Status::Ok();
}

double CanonicalFormResidual(const PluckerLine& unit, double w, double y, bool known) {
  const Eigen::Vector3d& a = unit.direction();
  const Eigen::Vector3d& b = unit.moment();
  double residual = std::abs(b.z());
  if (known) residual += std::abs(b.x() - (w * a.x() - y * a.z()));
  return residual;
}

}  // namespace

Eigen::Vector4d XSlitFiniteFiniteReducedRay(const PluckerLine& line) {
  const Eigen::Vector3d& a = line.direction();
  return Eigen::Vector4d(a.x(), a.y(), a.z(), line.moment().y());
}

Eigen::Matrix<double, 6, 4> XSlitFiniteFiniteLift(double w, double y) {
  Eigen::Matrix<double, 6, 4> m = Eigen::Matrix<double, 6, 4>::Zero();
  m(0, 0) = 1.0;
  m(1, 1) = 1.0;
  m(2, 2) = 1.0;
  m(3, 0) = w;
  m(3, 2) = -y;
  m(4, 3) = 1.0;
  return m;
}

Eigen::Matrix4d XSlitFiniteFiniteEssentialFromBlocks(const Eigen::Matrix3d& e, const Eigen::Matrix3d& r,
                                                     const XSlitFiniteFiniteParameters& p) {
  // M(W2,Y2)^T [[e, r], [r, 0]] M(W1,Y1), written out (the product is checked in the tests).
  const Eigen::Vector3d w1(p.w1, 0.0, -p.y1), w2(p.w2, 0.0, -p.y2);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m.topLeftCorner<3, 3>() = e + r.col(0) * w1.transpose() + w2 * r.row(0);
  m.block<3, 1>(0, 3) = r.col(1);
  m.block<1, 3>(3, 0) = r.row(1);
  return m;
}

Eigen::Matrix4d XSlitFiniteFiniteEssentialFromPose(const Rigid3d& cam2_from_cam1,
                                                   const XSlitFiniteFiniteParameters& parameters) {
  const Eigen::Matrix3d& r = cam2_from_cam1.rotation;
  return XSlitFiniteFiniteEssentialFromBlocks(-Skew(cam2_from_cam1.translation) * r, r, parameters);
}

XSlitFiniteFiniteUnknowns XSlitFiniteFiniteUnknownsFromMatrix(const Eigen::Matrix4d& e) {
  return internal::UnknownsFromMatrix<4, kXSlitFiniteFiniteNumUnknowns>(e, kUnknownIndex);
}

Eigen::Matrix4d XSlitFiniteFiniteMatrixFromUnknowns(const XSlitFiniteFiniteUnknowns& theta) {
  return internal::MatrixFromUnknowns<4, kXSlitFiniteFiniteNumUnknowns>(theta, kUnknownIndex);
}

int EssentialXSlit13pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                       const XSlitFiniteFiniteParameters* known_parameters,
                       std::vector<ReducedEssential>* solutions, EssentialXSlit13ptDiagnostics* diagnostics) {
  solutions->clear();
  EssentialXSlit13ptDiagnostics local_diagnostics;
  EssentialXSlit13ptDiagnostics& diag = diagnostics ? *diagnostics : local_diagnostics;
  diag = EssentialXSlit13ptDiagnostics();
  diag.num_correspondences = static_cast<int>(rays1.size());
  diag.status = CheckInput(rays1, rays2);
  if (!diag.status.ok()) return 0;

  const int n = static_cast<int>(rays1.size());
  const bool known = known_parameters != nullptr;
  const XSlitFiniteFiniteParameters p = known ? *known_parameters : XSlitFiniteFiniteParameters();

  // Reduced rays with |a| = 1, and the common frame scale s that gives b2 the spread of a.
  std::vector<Eigen::Vector4d> reduced1(n), reduced2(n);
  double sum_b2_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const PluckerLine l1 = rays1[i].Normalized(), l2 = rays2[i].Normalized();
    diag.max_canonical_form_residual =
        std::max({diag.max_canonical_form_residual, CanonicalFormResidual(l1, p.w1, p.y1, known),
                  CanonicalFormResidual(l2, p.w2, p.y2, known)});
    reduced1[i] = XSlitFiniteFiniteReducedRay(l1);
    reduced2[i] = XSlitFiniteFiniteReducedRay(l2);
    sum_b2_sq += reduced1[i](3) * reduced1[i](3) + reduced2[i](3) * reduced2[i](3);
  }
  // mean(b2^2) -> mean(a_k^2) = 1/3.
  const double mean_b2_sq = sum_b2_sq / (2.0 * n);
  const double s = mean_b2_sq > 1e-24 ? std::sqrt(1.0 / (3.0 * mean_b2_sq)) : 1.0;
  diag.conditioning_scale = s;

  // Design rows in the scaled frames, one per correspondence, each of unit-norm reduced rays.
  HomogeneousRows rows(n, kNumUnknowns, kMaxCorrespondencesForSvd);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector4d r1 = reduced1[i], r2 = reduced2[i];
    r1(3) *= s;
    r2(3) *= s;
    rows.SetRow(i, DesignRow(r1.normalized(), r2.normalized()));
  }
  const HomogeneousSolution h = rows.Solve(kSvdNullityTolerance, kNormalEquationsNullityTolerance);
  diag.nullity = h.nullity;
  diag.null_singular_value = h.singular_values(0);
  diag.next_singular_value = h.singular_values(1);
  if (!h.null_vector.allFinite()) {
    diag.status = Status(StatusCode::kNoSolution, "EssentialXSlit13pt: the null vector is not finite");
    return 0;
  }
  if (h.nullity > 1) {
    diag.status = Status(StatusCode::kDegenerate,
                         "EssentialXSlit13pt: null space of dimension " + std::to_string(h.nullity) +
                             " (data of a more specific class, e.g. central or axial?)");
    return 0;
  }

  // Undo the scale: r' = D r with D = diag(1, 1, 1, s), so E = D E' D.
  const Eigen::Matrix4d e_scaled = XSlitFiniteFiniteMatrixFromUnknowns(h.null_vector);
  const Eigen::Vector4d d(1.0, 1.0, 1.0, s);
  const Eigen::Matrix4d e = d.asDiagonal() * e_scaled * d.asDiagonal();
  XSlitFiniteFiniteUnknowns theta = XSlitFiniteFiniteUnknownsFromMatrix(e);
  theta.normalize();

  ReducedEssential result;
  result.camera_class = CameraClass::kXSlitFiniteFinite;
  result.matrix = XSlitFiniteFiniteMatrixFromUnknowns(theta);
  result.unknowns = theta;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  result.w1 = known ? p.w1 : nan;
  result.y1 = known ? p.y1 : nan;
  result.w2 = known ? p.w2 : nan;
  result.y2 = known ? p.y2 : nan;
  result.null_singular_value = diag.null_singular_value;
  result.next_singular_value = diag.next_singular_value;
  result.num_correspondences = n;
  solutions->push_back(result);
  return 1;
}

}  // namespace ncsfm
