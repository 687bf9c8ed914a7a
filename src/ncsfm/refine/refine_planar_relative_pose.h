#ifndef NCSFM_REFINE_REFINE_PLANAR_RELATIVE_POSE_H_
#define NCSFM_REFINE_REFINE_PLANAR_RELATIVE_POSE_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/classify/camera_class.h"
#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/geometry/scene_plane.h"
#include "ncsfm/refine/pose_covariance.h"
#include "ncsfm/util/status.h"

namespace ncsfm {

// Gold-standard refinement of a two-view generalised relative pose of a PLANAR scene, with Ceres: the pose, the
// plane and one point on the plane per correspondence, jointly.
//
// Pose: cam2_from_cam1, X2 = R X1 + t; rays in the local frames of their views (shared/RAYFILE.md); the plane
// (geometry/scene_plane.h) in view 1's frame.
//
// Error model as RefineRelativePose's gold standard (refine_relative_pose.h): isotropic direction noise of sigma
// rad per tangent axis, angles measured from each ray's origin; the cost is sum_i |theta_i1|^2 + |theta_i2|^2 with
// the point X_i confined to the plane (PlanarGoldStandardAngularError, cost_functions.h: 2 coordinates per point,
// the plane as 3 parameters about the initial plane), maximum likelihood when the scene points are on one plane.
// Each correspondence then brings 2 constraints beyond its point instead of 1: the pose is better determined, and
// a pose whose rays meet off the plane no longer fits. The point blocks are eliminated by the Schur complement.
// The pose has its 6 DOF (rotation on Eigen's quaternion manifold, t Euclidean): the camera class must observe
// the scale (not central-finite or central-infinite; those are refined by RefineRelativePose).
struct PlanarRefineOptions {
  int max_num_iterations = 100;
  // Ceres' convergence tests: relative cost change, max-norm of the projected gradient, relative step size.
  double function_tolerance = 1e-10;
  double gradient_tolerance = 1e-14;
  double parameter_tolerance = 1e-12;
  int num_threads = 1;
  bool compute_covariance = true;
  // Noise level that scales the covariance, radians per tangent axis of each ray. 0: estimated from the final
  // cost, sigma^2 = 2 cost / (2 N - 9) (each correspondence brings 2 constraints beyond its point; 9 = 6 pose +
  // 3 plane parameters).
  double noise_sigma_rad = 0.0;
  // Information eigenvalues below this times the largest are treated as unobservable (not inverted).
  double min_reciprocal_condition_number = 1e-12;

  bool IsValid(std::string* error) const;
};

struct PlanarRefineResult {
  Rigid3d cam2_from_cam1;  // refined pose, X2 = R X1 + t
  ScenePlane plane;        // refined plane, view-1 frame, distance >= 0
  // The refined scene points on the plane, view-1 frame, one per correspondence.
  std::vector<Eigen::Vector3d> points1;
  // Ceres' cost 0.5 sum (|theta_i1|^2 + |theta_i2|^2), radians^2, at the start and at the end.
  double initial_cost = 0.0;
  double final_cost = 0.0;
  // Per correspondence, sqrt(theta_i1^2 + theta_i2^2) at its refined point (radians); RMS over them, degrees.
  std::vector<double> angular_errors_rad;
  double rms_angular_error_deg = 0.0;
  int num_iterations = 0;        // successful + unsuccessful Ceres steps
  bool converged = false;        // Ceres reported CONVERGENCE
  std::string termination_type;  // ceres::TerminationTypeToString
  std::string message;           // Ceres' summary message
  // Covariance of the pose (pose_covariance.h: [omega, a left rotation in the view-2 frame; dt]) with the points
  // and the plane marginalised; has_covariance is false if it was not requested or could not be computed
  // (covariance_message says why).
  bool has_covariance = false;
  std::string covariance_message;
  PoseCovariance covariance;
  double total_time_s = 0.0;  // wall clock, seconds
};

// Refines initial_cam2_from_cam1 (X2 = R X1 + t, local frames) and initial_plane (view-1 frame) on the
// correspondences rays1[i] <-> rays2[i], all of which are taken to be of points on the plane (pass the plane's
// inliers, e.g. ScenePlaneFit::inlier_mask). Each point starts at PlanarPoint (geometry/scene_plane.h) of the
// initial pose and plane.
// Returns:
//   kInvalidArgument: bad options; sizes differ; a ray with a non-finite value or a zero direction; an initial
//     pose that is not finite or whose rotation is not orthonormal with det +1; an initial plane that is not
//     valid (ScenePlane::IsValid); a central camera class (its scale is not observable);
//   kUnderdetermined: fewer than 5 correspondences (9 pose and plane parameters, 2 constraints each);
//   kDegenerate: a correspondence neither of whose rays meets the initial plane in front of its origin (named);
//   kNoSolution: Ceres found no usable solution.
// On failure *result is unspecified except for the message of the returned Status.
Status RefinePlanarRelativePose(const PlanarRefineOptions& options, const std::vector<Ray>& rays1,
                                const std::vector<Ray>& rays2, CameraClass camera_class,
                                const Rigid3d& initial_cam2_from_cam1, const ScenePlane& initial_plane,
                                PlanarRefineResult* result);

}  // namespace ncsfm

#endif  // NCSFM_REFINE_REFINE_PLANAR_RELATIVE_POSE_H_
