#include "ncsfm/solvers/essential_central_infinite_4pt.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "ncsfm/solvers/null_space.h"

namespace ncsfm {
namespace {

constexpr int kMinimalSample = 4;
constexpr int kNumUnknowns = 5;
// See essential_central_8pt.cc.
constexpr double kNullityTolerance = 1e-10;
// A ray counts as along ±e3 if |(a1, a2)| <= this times |a|.
constexpr double kCanonicalDirectionTolerance = 1e-6;
// A degenerate system is reported as "rotation about the viewing direction only" if one 2D rigid motion
// maps the view-1 positions onto the view-2 positions to within this fraction of their RMS spread.
constexpr double kPlanarMotionTolerance = 1e-7;

void SetStatus(Status* status, StatusCode code, const std::string& message) {
  if (status != nullptr) *status = Status(code, message);
}

// A ray in the canonical frame, normalised to |a| = 1: its sign s = a3 = ±1 and the point (x, y) where it
// crosses z = 0 (b = s e3 x p = s (-y, x, 0)).
struct OrthographicRay {
  double sign = 1.0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
};

bool ToOrthographicRays(const std::vector<PluckerLine>& lines, const char* view, std::vector<OrthographicRay>* out,
                        std::string* error) {
  out->clear();
  out->reserve(lines.size());
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string where = std::string("ray ") + std::to_string(i) + " of " + view;
    if (!lines[i].coordinates().allFinite()) {
      *error = where + " has a non-finite coordinate";
      return false;
    }
    const Eigen::Vector3d& a = lines[i].direction();
    const double norm = a.norm();
    if (!(norm > 0.0)) {
      *error = where + " has a zero direction";
      return false;
    }
    if (a.head<2>().norm() > kCanonicalDirectionTolerance * norm) {
      *error = where + " is not along +-e3 (|(a1, a2)| / |a| = " + std::to_string(a.head<2>().norm() / norm) +
               "): give the rays in the central-infinite canonical frame";
      return false;
    }
    OrthographicRay ray;
    ray.sign = a.z() > 0.0 ? 1.0 : -1.0;
    const Eigen::Vector3d b = lines[i].moment() / norm;
    ray.position = Eigen::Vector2d(b.y(), -b.x()) / ray.sign;
    out->push_back(ray);
  }
  return true;
}

// Shift to the centroid and isotropic scale to RMS distance sqrt(2), as the 3x3 map on (a3, b1, b2).
Eigen::Matrix3d ConditioningTransform(const std::vector<OrthographicRay>& rays) {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  for (const OrthographicRay& r : rays) centroid += r.position;
  centroid /= static_cast<double>(rays.size());
  double sum_sq = 0.0;
  for (const OrthographicRay& r : rays) sum_sq += (r.position - centroid).squaredNorm();
  const double rms = std::sqrt(sum_sq / static_cast<double>(rays.size()));
  // All positions equal: no scale to fix; the system is degenerate anyway and says so.
  const double s = rms > 0.0 ? std::sqrt(2.0) / rms : 1.0;
  Eigen::Matrix3d t;
  t << 1.0, 0.0, 0.0,
       s * centroid.y(), s, 0.0,
       -s * centroid.x(), 0.0, s;
  return t;
}

// Largest residual of the best 2D rigid motion (rotation + translation, no reflection) from the view-1
// positions to the view-2 positions, relative to the RMS spread of the view-1 positions.
double PlanarRigidFitError(const std::vector<OrthographicRay>& r1, const std::vector<OrthographicRay>& r2) {
  const double n = static_cast<double>(r1.size());
  Eigen::Vector2d c1 = Eigen::Vector2d::Zero(), c2 = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < r1.size(); ++i) {
    c1 += r1[i].position / n;
    c2 += r2[i].position / n;
  }
  double dot = 0.0, cross = 0.0, spread = 0.0;
  for (size_t i = 0; i < r1.size(); ++i) {
    const Eigen::Vector2d p = r1[i].position - c1, q = r2[i].position - c2;
    dot += p.dot(q);
    cross += p.x() * q.y() - p.y() * q.x();
    spread += p.squaredNorm();
  }
  const double phi = std::atan2(cross, dot);
  const Eigen::Matrix2d rot = Eigen::Rotation2Dd(phi).toRotationMatrix();
  double worst = 0.0;
  for (size_t i = 0; i < r1.size(); ++i) {
    worst = std::max(worst, (rot * (r1[i].position - c1) - (r2[i].position - c2)).norm());
  }
  const double rms = std::sqrt(spread / n);
  return rms > 0.0 ? worst / rms : 0.0;
}

}  // namespace

int EssentialCentralInfinite4pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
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
              std::to_string(n) + " correspondences; the central-infinite 4-point solver needs at least 4");
    return 0;
  }
  std::vector<OrthographicRay> o1, o2;
  std::string error;
  if (!ToOrthographicRays(rays1, "view 1", &o1, &error) || !ToOrthographicRays(rays2, "view 2", &o2, &error)) {
    SetStatus(status, StatusCode::kInvalidArgument, error);
    return 0;
  }

  // Conditioned reduced coordinates l = T (a3, b1, b2) and the design row of
  // l2^T E' l1 = E11 a3' a3 + E12 a3' b1 + E13 a3' b2 + E21 b1' a3 + E31 b2' a3 (primes: view 2).
  const Eigen::Matrix3d t1 = ConditioningTransform(o1), t2 = ConditioningTransform(o2);
  auto reduced = [](const OrthographicRay& r) {
    return Eigen::Vector3d(r.sign, -r.sign * r.position.y(), r.sign * r.position.x());
  };
  Eigen::MatrixXd design(n, kNumUnknowns);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d l1 = t1 * reduced(o1[i]), l2 = t2 * reduced(o2[i]);
    design.row(i) << l2(0) * l1(0), l2(0) * l1(1), l2(0) * l1(2), l2(1) * l1(0), l2(2) * l1(0);
  }
  const HomogeneousSolution solution = SolveHomogeneousFromDesign(design, kNullityTolerance);
  if (!solution.null_vector.allFinite()) {
    SetStatus(status, StatusCode::kNoSolution, "the SVD of the design matrix did not produce a finite null vector");
    return 0;
  }
  if (solution.nullity > 1) {
    const double planar_error = PlanarRigidFitError(o1, o2);
    if (planar_error < kPlanarMotionTolerance) {
      SetStatus(status, StatusCode::kDegenerate,
                "rotation about the viewing direction only (beta = 0): the images differ by a 2D rigid motion "
                "(relative error " + std::to_string(planar_error) + "), so E_ci = 0 and the null space has dimension " +
                    std::to_string(solution.nullity));
    } else {
      SetStatus(status, StatusCode::kDegenerate,
                "the central-infinite 4-point system has a null space of dimension " +
                    std::to_string(solution.nullity) + " (collinear or repeated ray positions)");
    }
    return 0;
  }

  // Undo the conditioning: E = T2^T E' T1 keeps the zero block exactly (T is lower triangular with a
  // diagonal lower-right block); set it anyway so that the invariant holds by construction.
  const Eigen::VectorXd& th = solution.null_vector;
  Eigen::Matrix3d e_conditioned;
  e_conditioned << th(0), th(1), th(2),
                   th(3), 0.0, 0.0,
                   th(4), 0.0, 0.0;
  Eigen::Matrix3d e = t2.transpose() * e_conditioned * t1;
  e.bottomRightCorner<2, 2>().setZero();
  Eigen::VectorXd unknowns(kNumUnknowns);
  unknowns << e(0, 0), e(0, 1), e(0, 2), e(1, 0), e(2, 0);
  const double norm = unknowns.norm();
  if (!(norm > 0.0) || !unknowns.allFinite()) {
    SetStatus(status, StatusCode::kNoSolution, "the essential matrix is not finite after undoing the conditioning");
    return 0;
  }

  ReducedEssential result;
  result.camera_class = CameraClass::kCentralInfinite;
  result.matrix = e / norm;
  result.unknowns = unknowns / norm;
  result.null_singular_value = solution.singular_values(0);
  result.next_singular_value = solution.singular_values(1);
  result.num_correspondences = n;
  solutions->push_back(result);
  return 1;
}

}  // namespace ncsfm
