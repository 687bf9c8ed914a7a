#ifndef NCSFM_TESTS_REFINE_REFINE_TEST_UTILS_H_
#define NCSFM_TESTS_REFINE_REFINE_TEST_UTILS_H_

// Helpers shared by the refine tests (header-only, test code).

#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ceres/covariance.h>
#include <ceres/problem.h>

#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace testing_refine {

inline constexpr double kDegToRad = M_PI / 180.0;
inline constexpr double kOnePixelRad = 1.0 / 800.0;  // 1 px at a focal length of 800 px

// The rotation vector w with R_a = Exp([w]x) R_b (left difference, view-2 frame).
inline Eigen::Vector3d LeftRotationError(const Eigen::Matrix3d& r_a, const Eigen::Matrix3d& r_b) {
  const Eigen::AngleAxisd aa(r_a * r_b.transpose());
  return aa.angle() * aa.axis();
}

// [omega; dt] of `estimate` relative to `truth` in the coordinates of PoseCovariance.
inline Eigen::Matrix<double, 6, 1> PoseError(const Rigid3d& estimate, const Rigid3d& truth) {
  Eigen::Matrix<double, 6, 1> e;
  e << LeftRotationError(estimate.rotation, truth.rotation), estimate.translation - truth.translation;
  return e;
}

// The truth moved by a rotation of exactly rotation_rad about a random axis (on the left) and a translation
// change of relative size translation_fraction * |t| in a random direction.
// One draw per statement (the order inside one expression is unspecified: GCC and clang differ).
inline Rigid3d PerturbPose(const Rigid3d& truth, double rotation_rad, double translation_fraction, Random* rng) {
  const Eigen::Vector3d direction = rng->UnitVector3();
  return Rigid3d(rng->RotationWithAngle(rotation_rad) * truth.rotation,
                 truth.translation + translation_fraction * truth.translation.norm() * direction);
}

// Direction noise of MakeSyntheticScene for rays that keep their origin (non-central rigs, axial, central-finite):
// d' = unit(d + sigma (g1 u + g2 v)), u = d.unitOrthogonal(), v = d x u, g ~ N(0, I). (synthetic_scene.cc moves
// the point by sigma * range along u, v and rebuilds the ray from the same origin, which is the same thing.)
inline std::vector<Ray> AddDirectionNoise(const std::vector<Ray>& rays, double sigma, Random* rng) {
  std::vector<Ray> out;
  out.reserve(rays.size());
  for (const Ray& r : rays) {
    const Eigen::Vector3d d = r.direction.normalized();
    const Eigen::Vector3d u = d.unitOrthogonal(), v = d.cross(u);
    const double g1 = rng->Normal(), g2 = rng->Normal();
    out.emplace_back(r.origin, (d + sigma * (g1 * u + g2 * v)).normalized());
  }
  return out;
}

// Noise of MakeSyntheticScene for central-infinite (orthographic) rays, which keep their direction d: the
// origin moves perpendicular to d by sigma * s * (g1 u + g2 v), with s the distance along the ray to the true
// point (synthetic_scene.cc moves the point and rebuilds the ray at the same distance). Seen from the moved
// origin, the true point is off the ray by atan(sigma |g|): sigma rad per tangent axis.
inline std::vector<Ray> AddOrthographicNoise(const std::vector<Ray>& rays, const std::vector<Eigen::Vector3d>& points,
                                             double sigma, Random* rng) {
  std::vector<Ray> out;
  out.reserve(rays.size());
  for (size_t i = 0; i < rays.size(); ++i) {
    const Eigen::Vector3d d = rays[i].direction.normalized();
    const Eigen::Vector3d u = d.unitOrthogonal(), v = d.cross(u);
    const double s = d.dot(points[i] - rays[i].origin);
    const double g1 = rng->Normal(), g2 = rng->Normal();
    out.emplace_back(rays[i].origin + sigma * s * (g1 * u + g2 * v), rays[i].direction);
  }
  return out;
}

// Central-infinite pose components in canonical frames (rays along e3), MATH.md §4-§5:
// R = Rz(alpha) Ry(beta) Rz(gamma), t_perp = t2 cos(alpha) - t1 sin(alpha) (observable), and
// t_par = t1 cos(alpha) + t2 sin(alpha), t3 (not observable, like beta).
struct OrthographicComponents {
  double alpha, beta, gamma, t_perp, t_par, t3;
};
inline OrthographicComponents DecomposeOrthographic(const Rigid3d& canonical_pose) {
  const Eigen::Matrix3d& r = canonical_pose.rotation;
  const Eigen::Vector3d& t = canonical_pose.translation;
  OrthographicComponents c;
  c.alpha = std::atan2(r(1, 2), r(0, 2));
  c.gamma = std::atan2(r(2, 1), -r(2, 0));
  c.beta = std::atan2(std::hypot(r(0, 2), r(1, 2)), r(2, 2));
  c.t_perp = t.y() * std::cos(c.alpha) - t.x() * std::sin(c.alpha);
  c.t_par = t.x() * std::cos(c.alpha) + t.y() * std::sin(c.alpha);
  c.t3 = t.z();
  return c;
}
// Difference of two angles, wrapped to (-pi, pi].
inline double AngleDifference(double a, double b) { return std::remainder(a - b, 2.0 * M_PI); }

// ceres::Covariance of the pose block (quaternion x Euclidean manifold) of a problem at its optimum, in the pose
// coordinates of PoseCovariance ([omega; dt]; Ceres' tangent is (half rotation vector, t): omega = 2 delta). Sparse
// QR: in sanitizer builds our Eigen allocates differently from the prebuilt Ceres, and Ceres' DENSE_SVD then frees
// memory our instantiation allocated. False if Ceres cannot compute it.
inline bool CeresPoseCovariance(ceres::Problem* problem, const double* pose, Eigen::Matrix<double, 6, 6>* out) {
  ceres::Covariance::Options cov_options;
  cov_options.algorithm_type = ceres::SPARSE_QR;
  ceres::Covariance covariance(cov_options);
  const std::vector<std::pair<const double*, const double*>> blocks = {{pose, pose}};
  if (!covariance.Compute(blocks, problem)) return false;
  Eigen::Matrix<double, 6, 6, Eigen::RowMajor> tangent;
  if (!covariance.GetCovarianceMatrixInTangentSpace({pose}, tangent.data())) return false;
  Eigen::Matrix<double, 6, 6> to_pose = Eigen::Matrix<double, 6, 6>::Identity();
  to_pose.topLeftCorner<3, 3>() *= 2.0;
  *out = to_pose * tangent * to_pose.transpose();
  return true;
}

}  // namespace testing_refine
}  // namespace ncsfm

#endif  // NCSFM_TESTS_REFINE_REFINE_TEST_UTILS_H_
