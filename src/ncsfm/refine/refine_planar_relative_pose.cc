#include "ncsfm/refine/refine_planar_relative_pose.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <utility>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <ceres/crs_matrix.h>
#include <ceres/ordered_groups.h>
#include <ceres/problem.h>
#include <ceres/product_manifold.h>
#include <ceres/solver.h>

#include "ncsfm/refine/cost_functions.h"
#include "ncsfm/refine/refine_input.h"
#include "ncsfm/refine/refine_relative_pose.h"

namespace ncsfm {
namespace {

using Clock = std::chrono::steady_clock;

// 6 pose + 3 plane parameters; 2 constraints per correspondence beyond its point.
constexpr int kNumGlobalParameters = 9;
constexpr int kMinCorrespondences = 5;

// The plane of the parameters (alpha, beta, gamma) about the reference (c0, u0, v0, n0) (cost_functions.h):
// points c0 + a u0 + b v0 + (alpha a + beta b + gamma) n0, normal n0 - alpha u0 - beta v0 (normalised).
ScenePlane PlaneFromParameters(const double* p, const Eigen::Vector3d& c0, const Eigen::Vector3d& u0,
                               const Eigen::Vector3d& v0, const Eigen::Vector3d& n0) {
  ScenePlane plane;
  plane.normal = (n0 - p[0] * u0 - p[1] * v0).normalized();
  plane.distance = plane.normal.dot(c0 + p[2] * n0);
  if (plane.distance < 0.0) {  // distance >= 0 (scene_plane.h)
    plane.normal = -plane.normal;
    plane.distance = -plane.distance;
  }
  return plane;
}

}  // namespace

bool PlanarRefineOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (max_num_iterations < 0) return fail("max_num_iterations must be >= 0");
  if (!(function_tolerance >= 0.0) || !(gradient_tolerance >= 0.0) || !(parameter_tolerance >= 0.0)) {
    return fail("tolerances must be >= 0");
  }
  if (num_threads < 1) return fail("num_threads must be >= 1");
  if (!(noise_sigma_rad >= 0.0) || !std::isfinite(noise_sigma_rad)) return fail("noise_sigma_rad must be >= 0");
  if (!(min_reciprocal_condition_number > 0.0 && min_reciprocal_condition_number < 1.0)) {
    return fail("min_reciprocal_condition_number must be in (0, 1)");
  }
  return true;
}

Status RefinePlanarRelativePose(const PlanarRefineOptions& options, const std::vector<Ray>& rays1,
                                const std::vector<Ray>& rays2, CameraClass camera_class,
                                const Rigid3d& initial_cam2_from_cam1, const ScenePlane& initial_plane,
                                PlanarRefineResult* result) {
  const Clock::time_point start = Clock::now();
  std::string error;
  if (!options.IsValid(&error)) return Status(StatusCode::kInvalidArgument, "PlanarRefineOptions: " + error);
  const Status status = internal::ValidateRefineData(rays1, rays2, initial_cam2_from_cam1);
  if (!status.ok()) return status;
  if (!initial_plane.IsValid()) {
    return Status(StatusCode::kInvalidArgument, "the initial plane is not finite or its normal is not of unit length");
  }
  if (camera_class == CameraClass::kCentralFinite || camera_class == CameraClass::kCentralInfinite) {
    return Status(StatusCode::kInvalidArgument,
                  std::string("planar refinement estimates all 6 pose DOF; a ") + CameraClassName(camera_class) +
                      " camera does not observe them (use RefineRelativePose)");
  }
  const int n = static_cast<int>(rays1.size());
  if (n < kMinCorrespondences) {
    return Status(StatusCode::kUnderdetermined, std::to_string(n) + " correspondences for the 9 pose and plane "
                                                    "parameters (at least 5: 2 constraints each)");
  }

  // Reference plane: the initial one; the parameters start at 0.
  const Eigen::Vector3d n0 = initial_plane.normal;
  const Eigen::Vector3d c0 = initial_plane.distance * n0;
  const Eigen::Vector3d u0 = n0.unitOrthogonal(), v0 = n0.cross(u0);
  const Rigid3d& initial = initial_cam2_from_cam1;
  std::vector<Eigen::Vector2d> points(n);
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d m;
    if (PlanarPoint(initial, initial_plane, rays1[i], rays2[i], &m) == 0) {
      return Status(StatusCode::kDegenerate, "correspondence " + std::to_string(i) +
                                                 ": neither ray meets the initial plane in front of its origin");
    }
    points[i] = Eigen::Vector2d(u0.dot(m - c0), v0.dot(m - c0));
  }

  const Eigen::Quaterniond q(initial.rotation);
  double pose[kPoseBlockSize] = {q.x(), q.y(), q.z(), q.w(), initial.translation.x(), initial.translation.y(),
                                 initial.translation.z()};
  double plane[3] = {0.0, 0.0, 0.0};
  ceres::Problem problem;
  problem.AddParameterBlock(pose, kPoseBlockSize,
                            new ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>);
  problem.AddParameterBlock(plane, 3);
  // Two residual blocks per correspondence (cost_functions.h: the analytic halves), view 1 then view 2, so that
  // an evaluated Jacobian has PlanarGoldStandardAngularError's 4 rows per correspondence.
  const PlaneReference reference{c0, u0, v0, n0};
  std::vector<ceres::ResidualBlockId> blocks;
  blocks.reserve(2 * n);
  for (int i = 0; i < n; ++i) {
    blocks.push_back(problem.AddResidualBlock(new PlanarGoldStandardView1AngularError(rays1[i], reference), nullptr,
                                              plane, points[i].data()));
    blocks.push_back(problem.AddResidualBlock(new PlanarGoldStandardView2AngularError(rays2[i], reference), nullptr,
                                              pose, plane, points[i].data()));
  }
  ceres::Solver::Options solver_options = internal::BasicSolverOptions(options);
  solver_options.linear_solver_type = DefaultGoldStandardLinearSolver();
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  for (Eigen::Vector2d& p : points) ordering->AddElementToGroup(p.data(), 0);
  ordering->AddElementToGroup(pose, 1);
  ordering->AddElementToGroup(plane, 1);
  solver_options.linear_solver_ordering = ordering;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    return Status(StatusCode::kNoSolution, "Ceres: " + std::string(ceres::TerminationTypeToString(
                                                           summary.termination_type)) + ": " + summary.message);
  }

  PlanarRefineResult out;
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.num_iterations = summary.num_successful_steps + summary.num_unsuccessful_steps;
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.termination_type = ceres::TerminationTypeToString(summary.termination_type);
  out.message = summary.message;
  out.cam2_from_cam1 = Rigid3d(Eigen::Map<const Eigen::Quaterniond>(pose).normalized().toRotationMatrix(),
                               Eigen::Map<const Eigen::Vector3d>(pose + 4));
  out.plane = PlaneFromParameters(plane, c0, u0, v0, n0);
  out.points1.reserve(n);
  out.angular_errors_rad.resize(n);
  double sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d& ab = points[i];
    out.points1.push_back(c0 + ab(0) * u0 + ab(1) * v0 + (plane[0] * ab(0) + plane[1] * ab(1) + plane[2]) * n0);
    const PlanarGoldStandardAngularError cost(rays1[i], rays2[i], c0, u0, v0, n0);
    double r[4];
    out.angular_errors_rad[i] = cost(pose, plane, ab.data(), r) ? Eigen::Map<const Eigen::Vector4d>(r).norm() : M_PI;
    sum_sq += out.angular_errors_rad[i] * out.angular_errors_rad[i];
  }
  out.rms_angular_error_deg = std::sqrt(sum_sq / n) * 180.0 / M_PI;

  if (options.compute_covariance) {
    const int redundancy = 2 * n - kNumGlobalParameters;
    const double sigma =
        options.noise_sigma_rad > 0.0 ? options.noise_sigma_rad : std::sqrt(2.0 * out.final_cost / redundancy);
    ceres::Problem::EvaluateOptions eval;
    eval.residual_blocks = blocks;
    eval.parameter_blocks = {pose, plane};
    for (Eigen::Vector2d& p : points) eval.parameter_blocks.push_back(p.data());
    eval.num_threads = options.num_threads;
    ceres::CRSMatrix jacobian;
    Eigen::MatrixXd information;  // [delta (half rotation vector, left); dt; plane] with the points eliminated
    if (!(sigma > 0.0)) {
      out.covariance_message = "the final cost is zero: no noise level to scale the covariance";
    } else if (!problem.Evaluate(eval, nullptr, nullptr, nullptr, &jacobian) ||
               !SchurComplementPoseInformation(jacobian, kNumGlobalParameters, 4, n, &information, 2)) {
      out.covariance_message = "the Jacobian could not be evaluated";
    } else {
      // Marginalise the plane: S_pose = S_pp - S_pq S_qq^+ S_qp (pseudo-inverse on the eigenvalues above
      // min_reciprocal_condition_number of the largest).
      const Eigen::Matrix<double, 6, 6> s_pp = information.topLeftCorner<6, 6>();
      const Eigen::Matrix<double, 6, 3> s_pq = information.topRightCorner<6, 3>();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(information.bottomRightCorner<3, 3>());
      Eigen::Vector3d inv = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) {
        if (eig.eigenvalues()(k) > options.min_reciprocal_condition_number * eig.eigenvalues()(2)) {
          inv(k) = 1.0 / eig.eigenvalues()(k);
        }
      }
      const Eigen::Matrix3d s_qq_pinv = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
      Eigen::Matrix<double, 6, 6> s_pose = s_pp - s_pq * s_qq_pinv * s_pq.transpose();
      // [delta; dt] -> [omega; dt]: delta = omega / 2.
      Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Identity();
      m.topLeftCorner<3, 3>() *= 0.5;
      s_pose = m.transpose() * s_pose * m;
      s_pose = 0.5 * (s_pose + s_pose.transpose()).eval();
      if (PoseCovarianceFromInformation(s_pose, Eigen::MatrixXd(6, 0), sigma,
                                        options.min_reciprocal_condition_number, &out.covariance)) {
        out.has_covariance = true;
      } else {
        out.covariance_message = "the pose information matrix is zero or not finite";
      }
    }
  }
  out.total_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  *result = std::move(out);
  return Status::Ok();
}

}  // namespace ncsfm
