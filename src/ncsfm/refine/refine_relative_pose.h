#ifndef NCSFM_REFINE_REFINE_RELATIVE_POSE_H_
#define NCSFM_REFINE_REFINE_RELATIVE_POSE_H_

#include <string>
#include <vector>

#include <Eigen/Core>
#include <ceres/types.h>

#include "ncsfm/classify/camera_class.h"
#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/refine/pose_covariance.h"
#include "ncsfm/util/status.h"

namespace ncsfm {

// Non-linear refinement of a two-view generalised relative pose (issue 5), with Ceres.
//
// Pose: cam2_from_cam1, X2 = R X1 + t; rays in the local frames of their views (shared/RAYFILE.md).
//
// Error model: each observed ray is its origin o plus a direction d perturbed by isotropic noise of sigma rad
// per tangent axis; angles are measured from the ray's ORIGIN (where light reaches the camera).
//   kGoldStandard: pose plus one scene point X_i per correspondence (homogeneous, so that points may go to
//     infinity; initialised by midpoint triangulation with the initial pose), minimising
//     sum_i [rho(theta_i1^2) + rho(theta_i2^2)], (theta_i1, theta_i2) = the angle-vector pairs of
//     GoldStandardAngularError (cost_functions.h), one residual block per view with analytic Jacobians: maximum
//     likelihood under the model above (rho(s) = s). The point blocks are eliminated by the Schur complement (the
//     blocks have a shape Ceres' eliminator is specialised for): an iteration costs O(N).
//   kSampson: pose only, r_i = SampsonAngularError, the first-order approximation of the same angular
//     distance. Faster (no points) and as accurate to first order in sigma.
// Pose manifold per class (manifolds.h, MATH.md §5): all 6 pose DOF for axial, x-slit and non-central
// cameras; central-finite: R and the direction of the baseline b = R c1 + t - c2 (c_i the centre of view i in
// its frame, the least-squares intersection of its rays), |b| stays at its initial value (the scale is lost);
// central-infinite: alpha, gamma and t_perp only; beta = angle(R d1, d2), t.d2 and t_par keep their initial
// values (they are not observable, so they are fixed rather than estimated, and excluded from the covariance).
enum class RefineMode { kGoldStandard, kSampson };
// SPARSE_SCHUR if this Ceres has a sparse linear algebra library (SuiteSparse or Eigen), else DENSE_SCHUR.
ceres::LinearSolverType DefaultGoldStandardLinearSolver();
enum class RobustLossType { kNone, kHuber, kCauchy };

struct RefineOptions {
  RefineMode mode = RefineMode::kGoldStandard;
  // Robust loss on the squared angular errors s: in gold-standard mode on each view's s = |theta_v|^2 (the angle
  // at the ray origin between the observed ray of view v and the direction to the point), in Sampson mode on
  // s = the squared Sampson residual of the correspondence; with scale a = loss_scale_rad:
  //   Huber: rho(s) = s for s <= a^2, 2 a sqrt(s) - a^2 beyond;  Cauchy: rho(s) = a^2 log(1 + s / a^2).
  RobustLossType loss = RobustLossType::kNone;
  double loss_scale_rad = 0.005;
  int max_num_iterations = 100;
  // Ceres' convergence tests: relative cost change, max-norm of the projected gradient, relative step size.
  double function_tolerance = 1e-10;
  double gradient_tolerance = 1e-14;
  double parameter_tolerance = 1e-12;
  int num_threads = 1;
  // Gold standard only: the linear solver of each step. The Schur solvers (SPARSE_SCHUR, DENSE_SCHUR,
  // ITERATIVE_SCHUR with the Schur-Jacobi preconditioner) eliminate the points, so a step costs O(N); the
  // reduced system is at most 6 x 6, and the three took the same time within 3% (thread CPU time, non-central,
  // 1 px, N = 100 / 1000, measured with the earlier single 4-residual block per correspondence, when the
  // elimination itself was not specialised). The default is SPARSE_SCHUR when Ceres has a sparse library: on data with
  // outliers DENSE_SCHUR's dense Cholesky of the reduced system repeatedly failed (logged warnings, rejected
  // steps) where SPARSE_SCHUR did not; DENSE_SCHUR otherwise. Sampson mode always uses DENSE_QR (N x k).
  ceres::LinearSolverType linear_solver_type = DefaultGoldStandardLinearSolver();
  bool compute_covariance = true;
  // Noise level used to scale the covariance, radians per tangent axis of each ray. 0: estimated from the
  // final cost, sigma^2 = 2 cost / (N - k), with N - k the redundancy (each correspondence brings one
  // constraint beyond its point; k pose DOF). With a robust loss this uses the robustified cost: pass the
  // known sigma when there are outliers.
  double noise_sigma_rad = 0.0;
  // Information eigenvalues below this times the largest are treated as unobservable (not inverted).
  double min_reciprocal_condition_number = 1e-12;
  // Deletion test (Baarda's data snooping) after the solve: each correspondence's residual under the pose the
  // OTHERS give, in units of its predicted standard deviation (pose_covariance.h, CorrespondenceInfluence:
  // deletion_chi2 ~ chi^2(dof) for an inlier, whatever its leverage h_i, with sigma the noise level above).
  // Correspondence i is tested at level alpha h_i / sum_j h_j (weighted Bonferroni: an outlier-free set loses a
  // correspondence with probability <= alpha; N equal leverages: |t| > 3.5 sigma at N = 120, 4.1 at N = 1000;
  // h = 0.9 of 6: 2.7 sigma). While some correspondence fails, the one with the smallest p-value / level is set
  // aside and the problem solved again from the current estimate, at most max_num_rejections times.
  // This is what a residual threshold and a robust loss cannot do: a mismatch that triangulates where it fits
  // the pose and alone fixes a weakly observed direction (a near point that carries 90% of the information on
  // the scale of a nearly central camera) has a small residual and pulls the pose by many sigma. With a robust
  // loss the test sees the reweighted problem and is weaker. 0 disables the test.
  double deletion_test_alpha = 0.05;
  int max_num_rejections = 10;

  bool IsValid(std::string* error) const;
};

struct RefineResult {
  Rigid3d cam2_from_cam1;  // refined pose, X2 = R X1 + t
  // Gold standard: the refined scene points in the view-1 frame, one per correspondence (empty for kSampson),
  // homogeneous and of unit norm: h = (x, w), X = x / w; w = 0 for a point at infinity in direction x.
  // The fitted rays point from each origin o towards x - w o (view 1), i.e. towards X when w > 0. A rejected
  // correspondence (see `rejected`) gets the midpoint of its two rays under the refined pose.
  std::vector<Eigen::Vector4d> points1;
  // Ceres' cost 0.5 sum rho(s) over the residual blocks (above), radians^2, before the first and after the last
  // solve (without the rejected correspondences).
  double initial_cost = 0.0;
  double final_cost = 0.0;
  // Per correspondence i, e_i in radians: gold standard sqrt(theta1^2 + theta2^2) with theta_v the angle at
  // the ray origin between observed ray v and the direction to the refined point (the norm of r_i, no loss);
  // Sampson |r_i|. Under the noise model e_i^2 / sigma^2 is ~ chi^2(1), so the RMS is ~ sigma.
  // Rejected correspondences (see RefineOptions::deletion_test_alpha) have no part in the pose; their e_i is
  // measured at the midpoint of the two rays under the refined pose.
  std::vector<double> angular_errors_rad;
  double rms_angular_error_deg = 0.0;  // sqrt(mean_i e_i^2), degrees, over the correspondences not rejected
  // Indices (into the input) of the correspondences the deletion test set aside, in the order they were.
  std::vector<int> rejected;
  int num_iterations = 0;              // successful + unsuccessful Ceres steps, all rounds
  bool converged = false;              // Ceres reported CONVERGENCE
  std::string termination_type;        // ceres::TerminationTypeToString
  std::string message;                 // Ceres' summary message, or why the solve was stopped
  // UnobservableComponent flags (pose/relative_pose_candidate.h): those of the class, plus, for a pushbroom
  // (x-slit finite + infinite) refined into R n1 = +-n2 (the planes of the two views' ray directions in
  // coincidence, pose_covariance.h: UnobservablePoseDirections), kRotationAboutInfiniteAxis |
  // kTranslationTransverse: the rotation about n2 and the translation perpendicular to it are then not
  // determined (the covariance excludes them), whatever |t| the refinement ended at. The solve stops as soon as
  // it reaches that pose (termination_type USER_SUCCESS, message saying so): the cost can keep falling there
  // along a valley towards |t| -> inf that only moves the undetermined part.
  unsigned unobservable = 0;
  // Covariance of the refined pose (pose_covariance.h: [omega, a left rotation in the view-2 frame; dt]), zero
  // along the unobservable motions it lists (the scale for central-finite, beta, t3, t_par for central-infinite);
  // has_covariance is false if it was not requested or could not be computed (covariance_message says why).
  bool has_covariance = false;
  std::string covariance_message;
  PoseCovariance covariance;
  // Wall-clock times, seconds.
  double setup_time_s = 0.0;       // validation, triangulation, problem construction
  double solve_time_s = 0.0;       // ceres::Solve, all rounds of the deletion test
  double covariance_time_s = 0.0;  // Jacobian evaluations (each round of the deletion test), Schur complement
  double total_time_s = 0.0;
};

// Refines initial_cam2_from_cam1 (X2 = R X1 + t, local frames) on the correspondences rays1[i] <-> rays2[i].
// Returns:
//   kInvalidArgument: bad options; sizes differ; a ray with a non-finite value or a zero direction; an initial
//     pose that is not finite or whose rotation is not orthonormal with det +1; central-finite with a zero
//     initial baseline (|b| fixes the scale); central-infinite rays that are not parallel within a view (1e-2 rad);
//   kUnderdetermined: fewer correspondences than the k pose DOF of the class (6, 5 or 3);
//   kDegenerate: central-infinite with R d1 (anti)parallel to d2 (beta = 0: E = 0, MATH.md §5); central-finite
//     rays of a view that do not define a centre (all parallel);
//   kNoSolution: Ceres found no usable solution (e.g. a residual not evaluable at the start).
// On failure *result is unspecified except for the message of the returned Status.
Status RefineRelativePose(const RefineOptions& options, const std::vector<Ray>& rays1, const std::vector<Ray>& rays2,
                          CameraClass camera_class, const Rigid3d& initial_cam2_from_cam1, RefineResult* result);

}  // namespace ncsfm

#endif  // NCSFM_REFINE_REFINE_RELATIVE_POSE_H_
