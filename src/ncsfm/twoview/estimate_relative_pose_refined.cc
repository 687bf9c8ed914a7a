#include "ncsfm/twoview/estimate_relative_pose_refined.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include <Eigen/Geometry>

#include "ncsfm/classify/canonical_frame.h"
#include "ncsfm/pose/angular_error.h"
#include "ncsfm/ransac/relative_pose_estimator.h"
#include "ncsfm/refine/cost_functions.h"
#include "ncsfm/refine/pose_covariance.h"
#include "ncsfm/refine/refine_planar_relative_pose.h"

namespace ncsfm {
namespace {

// A pushbroom refinement that brought the direction planes this many times closer to coincidence and made |t|
// this many times longer has slid along the coincident-planes valley (RefinedIntoCoincidentPlanesValley).
constexpr double kValleySlideFactor = 5.0;

// Seed offset between RANSAC runs (RefinedRelativePoseOptions::num_ransac_runs): odd, so runs differ.
constexpr uint64_t kRansacRunSeedStep = 0x9E3779B97F4A7C15ULL;

// RANSAC's residual (ransac/relative_pose_estimator.h).
double InlierResidual(CameraClass camera_class, const Rigid3d& cam2_from_cam1, const Ray& ray1, const Ray& ray2) {
  return camera_class == CameraClass::kCentralInfinite ? UnsignedAngularGap(cam2_from_cam1, ray1, ray2)
                                                       : AngularError(cam2_from_cam1, ray1, ray2);
}

// Keeps the robust estimate unrefined in place of *report's refinement (see EstimateRelativePoseRefined).
void KeepRobustEstimate(const RobustRelativePoseReport& robust, InlierRefinementReport* report) {
  InlierRefinementReport kept;
  kept.cam2_from_cam1 = robust.two_view.best()->cam2_from_cam1;
  kept.refine_status =
      Status(StatusCode::kDegenerate,
             CoincidentPlanesValleyMessage(kept.cam2_from_cam1, report->cam2_from_cam1, "robust estimate"));
  kept.num_refinement_rounds = report->num_refinement_rounds;
  kept.inlier_mask = robust.inlier_mask;
  kept.num_inliers = robust.num_inliers;
  kept.angular_errors_rad = robust.angular_errors_rad;
  *report = std::move(kept);
}

// The planar refinement's result as the refinement of *report (see RefineOnScenePlane): its pose, the inliers and
// PlanarAngularError residuals of every correspondence under it, and the RefineResult of the planar solve (points
// homogeneous, (X, 1) normalised).
void KeepPlanarRefinement(PlanarRefineResult planar, std::vector<char> inlier_mask, int num_inliers,
                          std::vector<double> planar_errors, int rounds, InlierRefinementReport* report) {
  InlierRefinementReport kept;
  kept.cam2_from_cam1 = planar.cam2_from_cam1;
  kept.refined = true;
  kept.refine_status = Status::Ok();
  kept.num_refinement_rounds = rounds;
  kept.inlier_mask = std::move(inlier_mask);
  kept.num_inliers = num_inliers;
  kept.angular_errors_rad = std::move(planar_errors);
  RefineResult& r = kept.refinement;
  r.cam2_from_cam1 = planar.cam2_from_cam1;
  r.points1.reserve(planar.points1.size());
  for (const Eigen::Vector3d& x : planar.points1) r.points1.push_back((Eigen::Vector4d() << x, 1.0).finished().normalized());
  r.initial_cost = planar.initial_cost;
  r.final_cost = planar.final_cost;
  r.angular_errors_rad = std::move(planar.angular_errors_rad);
  r.rms_angular_error_deg = planar.rms_angular_error_deg;
  r.num_iterations = planar.num_iterations;
  r.converged = planar.converged;
  r.termination_type = std::move(planar.termination_type);
  r.message = std::move(planar.message);
  r.has_covariance = planar.has_covariance;
  r.covariance_message = std::move(planar.covariance_message);
  r.covariance = planar.covariance;
  r.total_time_s = planar.total_time_s;
  *report = std::move(kept);
}

// The checks of IsValid shared by the options of this file: `refine` valid, max_error positive and finite.
template <typename Options>
bool RefineOptionsAndThresholdValid(const Options& refine, double max_error, std::string* error) {
  std::string e;
  if (!refine.IsValid(&e)) {
    if (error) *error = "refine: " + e;
    return false;
  }
  if (!(max_error > 0.0) || !std::isfinite(max_error)) {
    if (error) *error = "max_error must be positive and finite";
    return false;
  }
  return true;
}

// The p-value of the planar model's misfit beyond the unconstrained pose's (RefineOnScenePlane): over the m
// correspondences of the planar solve, F = [(sum r_planar^2 - sum r_free^2) / (m - 3)] / [sum r_free^2 / (m - 6)],
// r_free the Sampson residual under the unconstrained pose; P(F(m - 3, m - 6) > F). 1 if m <= 6.
double PlanarMisfitPValue(const Rigid3d& unconstrained, const std::vector<Ray>& rays1, const std::vector<Ray>& rays2,
                          const std::vector<double>& planar_errors) {
  const int m = static_cast<int>(rays1.size());
  if (m <= 6) return 1.0;
  const Eigen::Quaterniond q(unconstrained.rotation);
  const Eigen::Vector3d& t = unconstrained.translation;
  const double pose[kPoseBlockSize] = {q.x(), q.y(), q.z(), q.w(), t.x(), t.y(), t.z()};
  double free_sq = 0.0, planar_sq = 0.0;
  for (int k = 0; k < m; ++k) {
    double r = 0.0;
    if (SampsonAngularError(rays1[k], rays2[k])(pose, &r)) free_sq += r * r;
    planar_sq += planar_errors[k] * planar_errors[k];
  }
  if (!(free_sq > 0.0)) return planar_sq > 0.0 ? 0.0 : 1.0;
  return FSurvival(((planar_sq - free_sq) / (m - 3)) / (free_sq / (m - 6)), m - 3, m - 6);
}

// The planar step's options from the pipeline's.
ScenePlaneRefinementOptions PlanarStepOptions(const RefinedRelativePoseOptions& options) {
  ScenePlaneRefinementOptions o;
  o.max_error = options.robust.ransac.max_error;
  o.min_plane_support = options.min_plane_support;
  o.min_planar_support = options.min_planar_support;
  o.max_refinement_rounds = options.max_refinement_rounds;
  o.seed = options.robust.ransac.random_seed;
  o.refine = PlanarRefineOptionsFrom(options.refine);
  return o;
}

}  // namespace

PlanarRefineOptions PlanarRefineOptionsFrom(const RefineOptions& refine) {
  PlanarRefineOptions p;
  p.max_num_iterations = refine.max_num_iterations;
  p.function_tolerance = refine.function_tolerance;
  p.gradient_tolerance = refine.gradient_tolerance;
  p.parameter_tolerance = refine.parameter_tolerance;
  p.num_threads = refine.num_threads;
  p.compute_covariance = refine.compute_covariance;
  p.noise_sigma_rad = refine.noise_sigma_rad;
  p.min_reciprocal_condition_number = refine.min_reciprocal_condition_number;
  return p;
}

bool InlierRefinementOptions::IsValid(std::string* error) const {
  if (!RefineOptionsAndThresholdValid(refine, max_error, error)) return false;
  if (max_refinement_rounds < 1) {
    if (error) *error = "max_refinement_rounds must be >= 1";
    return false;
  }
  return true;
}

Status RefineRelativePoseOnInliers(const InlierRefinementOptions& options, const std::vector<Ray>& rays1,
                                   const std::vector<Ray>& rays2, CameraClass camera_class,
                                   const Rigid3d& initial_cam2_from_cam1, const std::vector<char>& initial_inlier_mask,
                                   InlierRefinementReport* report) {
  *report = InlierRefinementReport();
  std::string error;
  if (!options.IsValid(&error)) return Status(StatusCode::kInvalidArgument, "invalid options: " + error);
  const size_t n = rays1.size();
  if (rays2.size() != n || initial_inlier_mask.size() != n) {
    return Status(StatusCode::kInvalidArgument, "rays1, rays2 and the inlier mask must have the same size");
  }
  // Orthographic cameras observe no depth: the gold-standard points can slide far along the common viewing
  // direction, where the angular errors measured from the rays' origins stop constraining the pose, and an
  // unweighted cost lets the few correspondences that end up with large residuals pull the rotation
  // (orthographic family, N = 100, 0.5 px, 10 trials: median rotation error 0.56 deg without a loss, 0.055 deg
  // with Huber at max_error / 3, linear estimate 0.048 deg). There a Huber loss is used unless the caller chose one.
  RefineOptions refine_options = options.refine;
  if (camera_class == CameraClass::kCentralInfinite && refine_options.loss == RobustLossType::kNone) {
    refine_options.loss = RobustLossType::kHuber;
    refine_options.loss_scale_rad = options.max_error / 3.0;
  }
  report->cam2_from_cam1 = initial_cam2_from_cam1;
  report->inlier_mask = initial_inlier_mask;
  report->angular_errors_rad.resize(n);
  for (size_t i = 0; i < n; ++i) {
    report->angular_errors_rad[i] = InlierResidual(camera_class, initial_cam2_from_cam1, rays1[i], rays2[i]);
  }
  std::vector<char> is_rejected(n, 0);
  for (int round = 0; round < options.max_refinement_rounds; ++round) {
    std::vector<Ray> in1, in2;
    std::vector<int> index;
    for (size_t i = 0; i < n; ++i) {
      if (!report->inlier_mask[i]) continue;
      in1.push_back(rays1[i]);
      in2.push_back(rays2[i]);
      index.push_back(static_cast<int>(i));
    }
    RefineResult refined;
    report->refine_status =
        RefineRelativePose(refine_options, in1, in2, camera_class, report->cam2_from_cam1, &refined);
    ++report->num_refinement_rounds;
    if (!report->refine_status.ok()) break;
    for (int& j : refined.rejected) {
      j = index[j];  // into the input
      is_rejected[j] = 1;
      report->rejected.push_back(j);
    }
    report->cam2_from_cam1 = refined.cam2_from_cam1;
    report->refinement = std::move(refined);
    report->refined = true;
    // Inliers under the refined pose. If they are the set just refined less its rejections, that refinement
    // is final.
    bool same_set = true;
    for (size_t i = 0; i < n; ++i) {
      report->angular_errors_rad[i] = InlierResidual(camera_class, report->cam2_from_cam1, rays1[i], rays2[i]);
      const char inlier = !is_rejected[i] && report->angular_errors_rad[i] < options.max_error;
      same_set &= inlier == (report->inlier_mask[i] && !is_rejected[i]);
      report->inlier_mask[i] = inlier;
    }
    if (same_set) break;
  }
  report->num_inliers = 0;
  for (char m : report->inlier_mask) report->num_inliers += m;
  return Status::Ok();
}

bool ScenePlaneRefinementOptions::IsValid(std::string* error) const {
  if (!RefineOptionsAndThresholdValid(refine, max_error, error)) return false;
  if (!(min_plane_support > 0.0 && min_plane_support <= 1.0)) {
    if (error) *error = "min_plane_support must be in (0, 1]";
    return false;
  }
  if (!(min_planar_support > 0.0 && min_planar_support <= 1.0)) {
    if (error) *error = "min_planar_support must be in (0, 1]";
    return false;
  }
  if (max_refinement_rounds < 1) {
    if (error) *error = "max_refinement_rounds must be >= 1";
    return false;
  }
  if (!(min_fit_p_value >= 0.0 && min_fit_p_value < 1.0)) {
    if (error) *error = "min_fit_p_value must be in [0, 1)";
    return false;
  }
  if (max_off_plane_inliers < 0) {
    if (error) *error = "max_off_plane_inliers must be >= 0";
    return false;
  }
  if (!(max_off_plane_inlier_fraction >= 0.0 && max_off_plane_inlier_fraction <= 1.0)) {
    if (error) *error = "max_off_plane_inlier_fraction must be in [0, 1]";
    return false;
  }
  return true;
}

bool RefineOnScenePlane(const ScenePlaneRefinementOptions& options, const std::vector<Ray>& rays1,
                        const std::vector<Ray>& rays2, CameraClass camera_class, InlierRefinementReport* report,
                        ScenePlane* plane_out) {
  if (!options.IsValid(nullptr) || camera_class == CameraClass::kCentralFinite ||
      camera_class == CameraClass::kCentralInfinite || rays2.size() != rays1.size() ||
      report->inlier_mask.size() != rays1.size()) {
    return false;
  }
  const InlierRefinementReport& current = *report;
  const double max_error = options.max_error;
  ScenePlaneFit fit;
  if (current.num_inliers < 1 ||
      !FitScenePlane(current.cam2_from_cam1, rays1, rays2, current.inlier_mask, max_error, options.seed, &fit) ||
      fit.num_supporting < options.min_plane_support * current.num_inliers) {
    return false;
  }
  Rigid3d pose = current.cam2_from_cam1;
  ScenePlane plane = fit.plane;
  std::vector<char> mask = fit.inlier_mask;
  std::vector<double> errors(mask.size());  // PlanarAngularError under (pose, plane)
  PlanarRefineResult planar;
  std::vector<Ray> solved1, solved2;  // the correspondences of `planar`
  bool have = false;
  int rounds = 0;
  for (int round = 0; round < options.max_refinement_rounds; ++round) {
    std::vector<Ray> in1, in2;
    for (size_t i = 0; i < mask.size(); ++i) {
      if (!mask[i]) continue;
      in1.push_back(rays1[i]);
      in2.push_back(rays2[i]);
    }
    PlanarRefineResult r;
    ++rounds;
    if (!RefinePlanarRelativePose(options.refine, in1, in2, camera_class, pose, plane, &r).ok()) break;
    pose = r.cam2_from_cam1;
    plane = r.plane;
    planar = std::move(r);
    solved1 = std::move(in1);
    solved2 = std::move(in2);
    have = true;
    bool same_set = true;
    for (size_t i = 0; i < mask.size(); ++i) {
      errors[i] = PlanarAngularError(pose, plane, rays1[i], rays2[i]);
      const char inlier = errors[i] < max_error;
      same_set &= inlier == mask[i];
      mask[i] = inlier;
    }
    if (same_set) break;
  }
  int num_planar_inliers = 0;
  for (char m : mask) num_planar_inliers += m;
  if (!have || num_planar_inliers < options.min_planar_support * current.num_inliers) return false;
  if (PlanarMisfitPValue(current.cam2_from_cam1, solved1, solved2, planar.angular_errors_rad) <
      options.min_fit_p_value) {
    return false;
  }
  // Correspondences the planar pose explains (RANSAC's residual) off the plane: points in depth beside the plane.
  int off_plane = 0;
  for (size_t i = 0; i < mask.size(); ++i) {
    off_plane += !mask[i] && InlierResidual(camera_class, pose, rays1[i], rays2[i]) < max_error;
  }
  const int num_off = static_cast<int>(mask.size()) - num_planar_inliers;
  if (off_plane > std::max<double>(options.max_off_plane_inliers, options.max_off_plane_inlier_fraction * num_off)) {
    return false;
  }
  if (plane_out != nullptr) *plane_out = planar.plane;
  KeepPlanarRefinement(std::move(planar), std::move(mask), num_planar_inliers, std::move(errors), rounds, report);
  return true;
}

bool RefinedRelativePoseOptions::IsValid(std::string* error) const {
  std::string e;
  if (!robust.IsValid(&e)) {
    if (error) *error = e;
    return false;
  }
  if (num_ransac_runs < 1) {
    if (error) *error = "num_ransac_runs must be >= 1";
    return false;
  }
  if (planar_scene != PlanarSceneMode::kOff && planar_scene != PlanarSceneMode::kDetect) {
    if (error) *error = "unknown planar_scene mode";
    return false;
  }
  if (!PlanarStepOptions(*this).IsValid(&e)) {
    if (error) *error = "planar step: " + e;
    return false;
  }
  InlierRefinementOptions r;
  r.refine = refine;
  r.max_error = robust.ransac.max_error;
  r.max_refinement_rounds = max_refinement_rounds;
  return r.IsValid(error);
}

bool RefinedIntoCoincidentPlanesValley(const CanonicalFrame& frame1, const CanonicalFrame& frame2,
                                       const std::vector<Ray>& rays1, const std::vector<Ray>& rays2, double max_error,
                                       const Rigid3d& start, const Rigid3d& refined) {
  if (frame1.camera_class != CameraClass::kXSlitFiniteInfinite ||
      frame2.camera_class != CameraClass::kXSlitFiniteInfinite || rays1.size() != rays2.size() ||
      !(max_error > 0.0)) {
    return false;
  }
  std::vector<Ray> can1, can2;
  can1.reserve(rays1.size());
  can2.reserve(rays2.size());
  for (const Ray& r : rays1) can1.push_back(r.Transformed(frame1.canonical_from_local));
  for (const Ray& r : rays2) can2.push_back(r.Transformed(frame2.canonical_from_local));
  RelativePoseEstimator estimator(CameraClass::kXSlitFiniteInfinite, LinearRelativePoseOptions(), frame1, frame2,
                                  std::move(can1), std::move(can2));
  estimator.set_degeneracy_threshold(max_error);
  // Everything in the canonical frames, where |t| is the baseline between the slits (in a local frame it
  // also carries the frame's offset) and the plane normals are XSlitInfinitePlaneNormalCanonical.
  const Eigen::Vector3d n1 = XSlitInfinitePlaneNormalCanonical(frame1);
  const Eigen::Vector3d n2 = XSlitInfinitePlaneNormalCanonical(frame2);
  const Rigid3d start_c = CanonicalPoseFromLocal(start, frame1, frame2);
  const Rigid3d refined_c = CanonicalPoseFromLocal(refined, frame1, frame2);
  auto in_valley = [&](const Rigid3d& pose) {
    return XSlitInfinitePlanesCoincide(pose, n1, n2) || estimator.IsModelDegenerate(pose);
  };
  if (in_valley(start_c)) return false;
  if (in_valley(refined_c)) return true;
  // Along the valley: the planes closed in and |t| grew, each by kValleySlideFactor or more.
  const double a_start = XSlitInfinitePlanesAngle(start_c, n1, n2);
  const double a_refined = XSlitInfinitePlanesAngle(refined_c, n1, n2);
  return a_refined < RelativePoseEstimator::kCoincidentPlanesGateRad && a_refined * kValleySlideFactor <= a_start &&
         refined_c.translation.norm() >= kValleySlideFactor * start_c.translation.norm();
}

std::string CoincidentPlanesValleyMessage(const Rigid3d& start, const Rigid3d& refined, const std::string& start_name) {
  return "refinement went into the coincident-planes valley of the x-slit-finite-infinite class (towards R n1 = +-n2 "
         "and |t| -> inf, where the rotation about n2 and the translation across it are undetermined; |t| = " +
         std::to_string(refined.translation.norm()) + " against " + std::to_string(start.translation.norm()) +
         " for the " + start_name + "): the " + start_name + " is kept, unrefined";
}

Status EstimateRelativePoseRefined(const RefinedRelativePoseOptions& options, const std::vector<Ray>& rays1,
                                   const std::vector<Ray>& rays2, RefinedRelativePoseReport* report) {
  *report = RefinedRelativePoseReport();
  std::string error;
  if (!options.IsValid(&error)) {
    report->robust.two_view.status = Status(StatusCode::kInvalidArgument, "invalid options: " + error);
    return report->robust.two_view.status;
  }
  InlierRefinementOptions refine;
  refine.refine = options.refine;
  refine.max_error = options.robust.ransac.max_error;
  refine.max_refinement_rounds = options.max_refinement_rounds;
  const double max_error_sq = refine.max_error * refine.max_error;
  RobustRelativePoseReport first;  // the first run's, returned if no run succeeds
  bool have = false;
  for (int run = 0; run < options.num_ransac_runs; ++run) {
    RobustRelativePoseOptions robust = options.robust;
    robust.ransac.random_seed += static_cast<uint64_t>(run) * kRansacRunSeedStep;
    RefinedRelativePoseReport r;
    const Status s = EstimateRelativePoseRobust(robust, rays1, rays2, &r.robust);
    if (!s.ok()) {
      if (run == 0) first = std::move(r.robust);
      // Only RANSAC's own failure depends on the seed; degenerate or invalid data fail every run.
      if (s.code() != StatusCode::kNoSolution) break;
      continue;
    }
    RefineRelativePoseOnInliers(refine, rays1, rays2, r.robust.two_view.camera_class,
                                r.robust.two_view.best()->cam2_from_cam1, r.robust.inlier_mask, &r.refinement);
    if (r.refinement.refined &&
        RefinedIntoCoincidentPlanesValley(r.robust.two_view.classification1.frame,
                                          r.robust.two_view.classification2.frame, rays1, rays2, refine.max_error,
                                          r.robust.two_view.best()->cam2_from_cam1, r.refinement.cam2_from_cam1)) {
      KeepRobustEstimate(r.robust, &r.refinement);
    }
    r.ransac_run = run;
    r.msac_score = 0.0;
    for (double e : r.refinement.angular_errors_rad) r.msac_score += std::min(e * e, max_error_sq);
    if (!have || r.msac_score < report->msac_score) {
      *report = std::move(r);
      have = true;
    }
  }
  if (!have) {
    report->robust = std::move(first);
  } else if (options.planar_scene == PlanarSceneMode::kDetect &&
             RefineOnScenePlane(PlanarStepOptions(options), rays1, rays2, report->robust.two_view.camera_class,
                                &report->refinement, &report->scene_plane)) {
    report->planar = true;
    report->msac_score = 0.0;
    for (double e : report->refinement.angular_errors_rad) report->msac_score += std::min(e * e, max_error_sq);
  }
  return report->status();
}

}  // namespace ncsfm
