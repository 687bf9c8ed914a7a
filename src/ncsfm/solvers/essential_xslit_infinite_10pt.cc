#include "ncsfm/solvers/essential_xslit_infinite_10pt.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "ncsfm/geometry/skew.h"
#include "ncsfm/solvers/null_space.h"
#include "ncsfm/solvers/unknown_layout.h"

namespace ncsfm {
namespace {

constexpr int kNumUnknowns = kXSlitFiniteInfiniteNumUnknowns;
constexpr int kMinimalCorrespondences = kNumUnknowns - 1;
// Up to this many correspondences the null vector comes from an SVD of the design matrix (full
// accuracy); above, from the normal equations (memory independent of N).
constexpr int kMaxCorrespondencesForSvd = 2000;
// Nullity tolerances on normalised singular values; the normal equations square the round-off.
constexpr double kSvdNullityTolerance = 1e-9;
constexpr double kNormalEquationsNullityTolerance = 1e-6;

// Position (0-based row, column) of E_xfi -> index into theta; -1 for the structural zeros.
constexpr int kUnknownIndex[4][4] = {
    {0, 1, 4, 5},
    {2, 3, 6, 7},
    {4, 8, -1, -1},
    {9, 10, -1, -1},
};

XSlitFiniteInfiniteUnknowns DesignRow(const Eigen::Vector4d& r1, const Eigen::Vector4d& r2) {
  XSlitFiniteInfiniteUnknowns row = XSlitFiniteInfiniteUnknowns::Zero();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (kUnknownIndex[i][j] >= 0) row(kUnknownIndex[i][j]) += r2(i) * r1(j);
    }
  }
  return row;
}

Status CheckInput(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2) {
  if (rays1.size() != rays2.size()) {
    return Status(StatusCode::kInvalidArgument, "EssentialXSlitInfinite10pt: " + std::to_string(rays1.size()) +
                                                    " rays in view 1 but " + std::to_string(rays2.size()) +
                                                    " in view 2");
  }
  for (size_t i = 0; i < rays1.size(); ++i) {
    for (const PluckerLine* l : {&rays1[i], &rays2[i]}) {
      if (!l->coordinates().allFinite()) {
        return Status(StatusCode::kInvalidArgument, "EssentialXSlitInfinite10pt: correspondence " +
                                                        std::to_string(i) + " has a non-finite coordinate");
      }
      if (!(l->direction().squaredNorm() > 0.0)) {
        return Status(StatusCode::kInvalidArgument,
                      "EssentialXSlitInfinite10pt: correspondence " + std::to_string(i) + " has a zero direction");
      }
    }
  }
  if (static_cast<int>(rays1.size()) < kMinimalCorrespondences) {
    return Status(StatusCode::kUnderdetermined, "EssentialXSlitInfinite10pt: " + std::to_string(rays1.size()) +
                                                    " correspondences, at least " +
                                                    std::to_string(kMinimalCorrespondences) + " needed");
  }
  return Status::Ok();
}

// Reduced-ray map of "shift the frame by c e3, then scale it by s": b -> s (b - [c e3]x a), i.e.
// (a1, a2, b1, b2) -> (a1, a2, s (b1 + c a2), s (b2 - c a1)).
Eigen::Matrix4d ConditioningMap(double c, double s) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t(2, 1) = s * c;
  t(2, 2) = s;
  t(3, 0) = -s * c;
  t(3, 3) = s;
  return t;
}

// The shift c minimising sum |b + c (a2, -a1)|^2: minus the mean height where the rays cross the z axis.
double CentringShift(const std::vector<Eigen::Vector4d>& reduced) {
  double num = 0.0, den = 0.0;
  for (const Eigen::Vector4d& r : reduced) {
    num += r(2) * r(1) - r(3) * r(0);
    den += r(0) * r(0) + r(1) * r(1);
  }
  return den > 0.0 ? -num / den : 0.0;
}

}  // namespace

Eigen::Vector4d XSlitFiniteInfiniteReducedRay(const PluckerLine& line) {
  const Eigen::Vector3d& a = line.direction();
  const Eigen::Vector3d& b = line.moment();
  return Eigen::Vector4d(a.x(), a.y(), b.x(), b.y());
}

Eigen::Matrix<double, 6, 4> XSlitFiniteInfiniteLift(double w) {
  Eigen::Matrix<double, 6, 4> m = Eigen::Matrix<double, 6, 4>::Zero();
  m(0, 0) = 1.0;
  m(1, 1) = 1.0;
  m(2, 1) = w;
  m(3, 2) = 1.0;
  m(4, 3) = 1.0;
  return m;
}

Eigen::Matrix4d XSlitFiniteInfiniteEssentialFromBlocks(const Eigen::Matrix3d& e, const Eigen::Matrix3d& r,
                                                       const XSlitFiniteInfiniteParameters& p) {
  // M(W2)^T [[e, r], [r, 0]] M(W1) = [[U2^T e U1, U2^T r P^T], [P r U1, 0]], written out (the product is
  // checked in the tests).
  Eigen::Matrix<double, 3, 2> u1, u2;
  u1 << 1.0, 0.0, 0.0, 1.0, 0.0, p.w1;
  u2 << 1.0, 0.0, 0.0, 1.0, 0.0, p.w2;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m.topLeftCorner<2, 2>() = u2.transpose() * e * u1;
  m.topRightCorner<2, 2>() = u2.transpose() * r.leftCols<2>();
  m.bottomLeftCorner<2, 2>() = r.topRows<2>() * u1;
  return m;
}

Eigen::Matrix4d XSlitFiniteInfiniteEssentialFromPose(const Rigid3d& cam2_from_cam1,
                                                     const XSlitFiniteInfiniteParameters& parameters) {
  const Eigen::Matrix3d& r = cam2_from_cam1.rotation;
  return XSlitFiniteInfiniteEssentialFromBlocks(-Skew(cam2_from_cam1.translation) * r, r, parameters);
}

XSlitFiniteInfiniteUnknowns XSlitFiniteInfiniteUnknownsFromMatrix(const Eigen::Matrix4d& e) {
  return internal::UnknownsFromMatrix<4, kXSlitFiniteInfiniteNumUnknowns>(e, kUnknownIndex);
}

XSlitFiniteInfiniteUnknowns XSlitFiniteInfiniteUnknownsFromBlocks(const Eigen::Matrix3d& e, const Eigen::Matrix3d& r,
                                                                 const XSlitFiniteInfiniteParameters& p) {
  XSlitFiniteInfiniteUnknowns theta;
  theta << e(0, 0), e(0, 1) + p.w1 * e(0, 2), e(1, 0) + p.w2 * e(2, 0),
      e(1, 1) + p.w1 * e(1, 2) + p.w2 * (e(2, 1) + p.w1 * e(2, 2)), r(0, 0), r(0, 1), r(1, 0) + p.w2 * r(2, 0),
      r(1, 1) + p.w2 * r(2, 1), r(0, 1) + p.w1 * r(0, 2), r(1, 0), r(1, 1) + p.w1 * r(1, 2);
  return theta;
}

Eigen::Matrix4d XSlitFiniteInfiniteMatrixFromUnknowns(const XSlitFiniteInfiniteUnknowns& theta) {
  return internal::MatrixFromUnknowns<4, kXSlitFiniteInfiniteNumUnknowns>(theta, kUnknownIndex);
}

int EssentialXSlitInfinite10pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                               const XSlitFiniteInfiniteParameters* known_parameters,
                               std::vector<ReducedEssential>* solutions,
                               EssentialXSlitInfinite10ptDiagnostics* diagnostics) {
  solutions->clear();
  EssentialXSlitInfinite10ptDiagnostics local_diagnostics;
  EssentialXSlitInfinite10ptDiagnostics& diag = diagnostics ? *diagnostics : local_diagnostics;
  diag = EssentialXSlitInfinite10ptDiagnostics();
  diag.num_correspondences = static_cast<int>(rays1.size());
  diag.status = CheckInput(rays1, rays2);
  if (!diag.status.ok()) return 0;

  const int n = static_cast<int>(rays1.size());
  const bool known = known_parameters != nullptr;
  std::vector<Eigen::Vector4d> reduced1(n), reduced2(n);
  for (int i = 0; i < n; ++i) {
    const PluckerLine l1 = rays1[i].Normalized(), l2 = rays2[i].Normalized();
    double residual1 = std::abs(l1.moment().z()), residual2 = std::abs(l2.moment().z());
    if (known) {
      residual1 += std::abs(l1.direction().z() - known_parameters->w1 * l1.direction().y());
      residual2 += std::abs(l2.direction().z() - known_parameters->w2 * l2.direction().y());
    }
    diag.max_canonical_form_residual = std::max({diag.max_canonical_form_residual, residual1, residual2});
    reduced1[i] = XSlitFiniteInfiniteReducedRay(l1);
    reduced2[i] = XSlitFiniteInfiniteReducedRay(l2);
  }

  // Conditioning: per-view shift along z, then one common scale (mean |b|^2 -> mean a1^2 + a2^2).
  diag.shift1 = CentringShift(reduced1);
  diag.shift2 = CentringShift(reduced2);
  const Eigen::Matrix4d shift1 = ConditioningMap(diag.shift1, 1.0), shift2 = ConditioningMap(diag.shift2, 1.0);
  double sum_a_sq = 0.0, sum_b_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector4d r1 = shift1 * reduced1[i], r2 = shift2 * reduced2[i];
    sum_a_sq += r1.head<2>().squaredNorm() + r2.head<2>().squaredNorm();
    sum_b_sq += r1.tail<2>().squaredNorm() + r2.tail<2>().squaredNorm();
  }
  const double s = sum_b_sq > 1e-24 * sum_a_sq && sum_a_sq > 0.0 ? std::sqrt(sum_a_sq / sum_b_sq) : 1.0;
  diag.conditioning_scale = s;
  const Eigen::Matrix4d t1 = ConditioningMap(diag.shift1, s), t2 = ConditioningMap(diag.shift2, s);

  HomogeneousRows rows(n, kNumUnknowns, kMaxCorrespondencesForSvd);
  for (int i = 0; i < n; ++i) {
    rows.SetRow(i, DesignRow((t1 * reduced1[i]).normalized(), (t2 * reduced2[i]).normalized()));
  }
  const HomogeneousSolution h = rows.Solve(kSvdNullityTolerance, kNormalEquationsNullityTolerance);
  diag.nullity = h.nullity;
  diag.null_singular_value = h.singular_values(0);
  diag.next_singular_value = h.singular_values(1);
  if (!h.null_vector.allFinite()) {
    diag.status = Status(StatusCode::kNoSolution, "EssentialXSlitInfinite10pt: the null vector is not finite");
    return 0;
  }
  if (h.nullity > 1) {
    diag.status = Status(StatusCode::kDegenerate,
                         "EssentialXSlitInfinite10pt: null space of dimension " + std::to_string(h.nullity) +
                             " (data of a more specific class, e.g. central or axial?)");
    return 0;
  }

  // Undo the conditioning: r' = T r, so E = T2^T E' T1 (the structure is preserved exactly: the maps
  // leave the (1,2) and (2,1) blocks alone and only add multiples of them to the (1,1) block).
  const Eigen::Matrix4d e = t2.transpose() * XSlitFiniteInfiniteMatrixFromUnknowns(h.null_vector) * t1;
  XSlitFiniteInfiniteUnknowns theta = XSlitFiniteInfiniteUnknownsFromMatrix(e);
  theta.normalize();

  ReducedEssential result;
  result.camera_class = CameraClass::kXSlitFiniteInfinite;
  result.matrix = XSlitFiniteInfiniteMatrixFromUnknowns(theta);
  result.unknowns = theta;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  result.w1 = known ? known_parameters->w1 : nan;
  result.w2 = known ? known_parameters->w2 : nan;
  result.y1 = 0.0;
  result.y2 = 0.0;
  result.null_singular_value = diag.null_singular_value;
  result.next_singular_value = diag.next_singular_value;
  result.num_correspondences = n;
  solutions->push_back(result);
  return 1;
}

}  // namespace ncsfm
