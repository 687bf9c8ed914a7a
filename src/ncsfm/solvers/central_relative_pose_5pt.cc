#include "ncsfm/solvers/central_relative_pose_5pt.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/SVD>
#include <opengv/relative_pose/CentralRelativeAdapter.hpp>
#include <opengv/relative_pose/methods.hpp>

#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace {

constexpr int kMinimal = 5;
// Two unit directions closer than this are the same ray.
constexpr double kDuplicateTol = 1e-12;
// Imaginary parts of Stewénius's essential matrices below this (relative to |E|) count as real.
constexpr double kRealTol = 1e-8;

// All four cam2_from_cam1 candidates of an essential matrix E ∝ -[t]x R (Hartley & Zisserman §9.6.2).
void Decompose(const Eigen::Matrix3d& E, std::vector<Rigid3d>* out) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU(), V = svd.matrixV();
  if (U.determinant() < 0.0) U = -U;
  if (V.determinant() < 0.0) V = -V;
  Eigen::Matrix3d W;
  W << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Eigen::Vector3d u3 = U.col(2);
  for (const Eigen::Matrix3d& R : {Eigen::Matrix3d(U * W * V.transpose()), Eigen::Matrix3d(U * W.transpose() * V.transpose())}) {
    out->emplace_back(R, u3);
    out->emplace_back(R, -u3);
  }
}

}  // namespace

Status CentralRelativePose5pt(const CentralRelativePose5ptOptions& options, const std::vector<PluckerLine>& lines1,
                              const std::vector<PluckerLine>& lines2, std::vector<Rigid3d>* cam2_from_cam1) {
  cam2_from_cam1->clear();
  if (lines1.size() != lines2.size()) return Status(StatusCode::kInvalidArgument, "lines1 and lines2 differ in size");
  const int n = static_cast<int>(lines1.size());
  if (n < kMinimal) {
    return Status(StatusCode::kUnderdetermined, std::to_string(n) + " correspondences; the 5-point solver needs 5");
  }
  opengv::bearingVectors_t f1, f2;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d a1 = lines1[i].direction(), a2 = lines2[i].direction();
    if (!a1.allFinite() || !a2.allFinite()) return Status(StatusCode::kInvalidArgument, "non-finite direction");
    if (!(a1.norm() > 0.0) || !(a2.norm() > 0.0)) return Status(StatusCode::kInvalidArgument, "zero direction");
    f1.push_back(a1.normalized());
    f2.push_back(a2.normalized());
  }
  for (int i = 0; i < kMinimal; ++i) {
    for (int j = i + 1; j < kMinimal; ++j) {
      auto same = [](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
        return std::min((x - y).norm(), (x + y).norm()) <= kDuplicateTol;
      };
      if (same(f1[i], f1[j]) && same(f2[i], f2[j])) {
        return Status(StatusCode::kDegenerate, "two of the five correspondences are the same ray pair");
      }
    }
  }
  // OpenGV's E_ogv satisfies f1^T E_ogv f2 = 0 (R from view 2 to view 1), so ours is its transpose.
  const opengv::relative_pose::CentralRelativeAdapter adapter(f1, f2);
  const std::vector<int> indices = {0, 1, 2, 3, 4};
  std::vector<Eigen::Matrix3d> essentials;
  if (options.method == FivePointMethod::kNister) {
    for (const Eigen::Matrix3d& e : opengv::relative_pose::fivept_nister(adapter, indices)) {
      if (e.allFinite()) essentials.push_back(e.transpose());
    }
  } else {
    for (const Eigen::Matrix3cd& e : opengv::relative_pose::fivept_stewenius(adapter, indices)) {
      const double scale = e.norm();
      if (!(scale > 0.0) || !std::isfinite(scale) || e.imag().norm() > kRealTol * scale) continue;
      essentials.push_back(e.real().transpose());
    }
  }
  struct Scored {
    Rigid3d pose;
    double residual;
  };
  std::vector<Scored> scored;
  for (const Eigen::Matrix3d& e : essentials) {
    const double norm = e.norm();
    if (!(norm > 0.0)) continue;
    double sum_sq = 0.0;
    for (int i = 0; i < n; ++i) {
      const double r = f2[i].dot(e * f1[i]) / norm;
      sum_sq += r * r;
    }
    std::vector<Rigid3d> poses;
    Decompose(e, &poses);
    for (const Rigid3d& p : poses) scored.push_back({p, std::sqrt(sum_sq / n)});
  }
  std::stable_sort(scored.begin(), scored.end(), [](const Scored& a, const Scored& b) { return a.residual < b.residual; });
  for (const Scored& s : scored) cam2_from_cam1->push_back(s.pose);
  if (cam2_from_cam1->empty()) return Status(StatusCode::kNoSolution, "no real essential matrix");
  return Status::Ok();
}

}  // namespace ncsfm
