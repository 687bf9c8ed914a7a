#ifndef NCSFM_TWOVIEW_ESTIMATE_RELATIVE_POSE_REFINED_H_
#define NCSFM_TWOVIEW_ESTIMATE_RELATIVE_POSE_REFINED_H_

#include <cstdint>
#include <string>
#include <vector>

#include "ncsfm/classify/camera_class.h"
#include "ncsfm/classify/canonical_frame.h"
#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/geometry/scene_plane.h"
#include "ncsfm/refine/refine_planar_relative_pose.h"
#include "ncsfm/refine/refine_relative_pose.h"
#include "ncsfm/twoview/estimate_relative_pose_robust.h"
#include "ncsfm/util/status.h"

namespace ncsfm {

// Refinement of a robust estimate on its inliers, with the inliers re-decided:
//   1. RefineRelativePose on the inliers (gold standard by default), whose deletion test sets aside the
//      correspondences the others contradict (refine_relative_pose.h, RefineOptions::deletion_test_alpha);
//   2. the inliers re-decided under the refined pose with RANSAC's residual (angular error from each ray's
//      origin; the unsigned angular gap for orthographic cameras) below max_error, the correspondences set aside
//      in step 1 staying out, and step 1 repeated on the new set until it no longer changes, at most
//      max_refinement_rounds refinements in all. A linear estimate with a poor scale (nearly central cameras)
//      misses inliers that the refined pose recovers, and those carry much of the information on the scale.
//
// Pose convention: cam2_from_cam1, X2 = R X1 + t, in the caller's local frames (shared/RAYFILE.md).
struct InlierRefinementOptions {
  // No robust loss by default: the RANSAC threshold has removed the gross outliers and the deletion test the
  // subtle ones; a Huber loss at the scale of the noise would down-weight a quarter of the inliers and weaken
  // the test (which then sees the reweighted problem). Exception: orthographic (central-infinite) data get a
  // Huber loss at max_error / 3 when refine.loss is kNone (see the .cc for why and the measurement).
  RefineOptions refine;
  double max_error = RobustRelativePoseOptions::kDefaultMaxAngularErrorRad;  // radians
  int max_refinement_rounds = 3;

  bool IsValid(std::string* error) const;
};

struct InlierRefinementReport {
  // The final pose: the last successful refinement, or the initial pose if the first one failed.
  Rigid3d cam2_from_cam1;
  bool refined = false;           // cam2_from_cam1 comes from a refinement
  Status refine_status;           // of the last refinement attempted
  RefineResult refinement;        // the last successful refinement (covariance included)
  int num_refinement_rounds = 0;  // refinements run
  // Final inliers: the residual under cam2_from_cam1 below max_error, minus the rejected ones. They are the
  // correspondences `refinement` was computed on unless the last refinement failed.
  std::vector<char> inlier_mask;
  int num_inliers = 0;
  std::vector<double> angular_errors_rad;  // the residual of every correspondence under cam2_from_cam1
  std::vector<int> rejected;               // set aside by the deletion test (indices into the input), all rounds
};

// Refines initial_cam2_from_cam1 on the correspondences with initial_inlier_mask[i] != 0. Returns
// kInvalidArgument for invalid options or sizes that differ, else OK: a failed refinement is not an error (the
// report keeps the last good pose and refine_status says why). Never throws.
Status RefineRelativePoseOnInliers(const InlierRefinementOptions& options, const std::vector<Ray>& rays1,
                                   const std::vector<Ray>& rays2, CameraClass camera_class,
                                   const Rigid3d& initial_cam2_from_cam1, const std::vector<char>& initial_inlier_mask,
                                   InlierRefinementReport* report);

// Pushbroom (x-slit-finite-infinite) data near coincident direction planes: where the gold-standard cost falls
// towards the valley R n1 = +-n2, |t| -> inf (robust_matrix_test.cc: no minimum near the truth in some trials),
// refinement can end there, where the rotation about n2 and the translation across it are undetermined. True if
// both frames are x-slit-finite-infinite and `refined` lies in that valley (R n1 = +-n2 within
// kPushbroomCoincidentPlanesRad, refine/pose_covariance.h, or explaining shuffled pairs:
// RelativePoseEstimator::IsModelDegenerate), or has slid along it (within 1 deg of coincidence, the angle to it at
// least 5x smaller and |t| in the canonical frames at least 5x longer than at `start`), while `start` is not in it; false for every
// other class. Used by EstimateRelativePoseRefined and ncsfm_calibrate to keep the start then (robust matrix,
// pushbroom N = 100, 30% outliers: 97 -> 98 of 100 trials). frame1, frame2: each view's canonical frame
// (RayClassification::frame); rays and poses (cam2_from_cam1, X2 = R X1 + t) in the caller's local frames;
// max_error: RANSAC's inlier threshold (radians).
bool RefinedIntoCoincidentPlanesValley(const CanonicalFrame& frame1, const CanonicalFrame& frame2,
                                       const std::vector<Ray>& rays1, const std::vector<Ray>& rays2, double max_error,
                                       const Rigid3d& start, const Rigid3d& refined);
// Why a refinement for which RefinedIntoCoincidentPlanesValley holds is not kept: `refined` and `start` as there,
// `start_name` what the caller keeps instead (e.g. "robust estimate").
std::string CoincidentPlanesValleyMessage(const Rigid3d& start, const Rigid3d& refined, const std::string& start_name);

// The planar step of EstimateRelativePoseRefined (below), for callers with their own refinement (ncsfm_calibrate).
// Given a refinement *report of rays1[i] <-> rays2[i] (pose X2 = R X1 + t, local frames; inliers by
// AngularError < max_error, e.g. from RefineRelativePoseOnInliers), FitScenePlane (geometry/scene_plane.h) looks
// for a plane through the triangulated inliers. If one explains at least min_plane_support of them
// (PlanarAngularError < max_error), the pose is refined with the scene confined to that plane
// (RefinePlanarRelativePose, refine/refine_planar_relative_pose.h) on the plane's inliers among ALL
// correspondences, which are re-decided by PlanarAngularError under the result up to max_refinement_rounds
// times. If a solve succeeded, the final planar inliers number at least min_planar_support times the report's,
// the planar model fits its correspondences no worse than noise allows against the unconstrained pose (below),
// and the planar pose does not explain (by RANSAC's residual) more than max(max_off_plane_inliers,
// max_off_plane_inlier_fraction x the number of correspondences off the plane) of the correspondences off the plane
// (below), *report is replaced by the planar model (pose; inliers, num_inliers and angular_errors_rad by
// PlanarAngularError over all correspondences; refinement: the last planar solve on its correspondences, points
// (X, 1) normalised, covariance with the plane marginalised; rejected empty: no deletion test), *plane receives
// the plane (view-1 frame; may be null) and true is returned. Otherwise (central classes, which do not observe
// the scale; no plane; a failed solve; too few planar inliers: a scene only partly on the plane; a misfit; invalid
// options or sizes) false and nothing changes.
// The misfit test (the F test of the nested least-squares models): over the m correspondences of the last planar
// solve, F = [(sum r_planar^2 - sum r_free^2) / (m - 3)] / [sum r_free^2 / (m - 6)], with r_planar the planar
// refinement's residuals and r_free the Sampson residuals (cost_functions.h) under the report's pose; on a planar
// scene F ~ F(m - 3, m - 6) (each point loses a coordinate, the plane takes 3; the noise level is estimated from
// r_free); the planar model is kept if P(F(m - 3, m - 6) > F) >= min_fit_p_value (FSurvival, pose_covariance.h).
// A chi-square test with the noise level taken as known rejected 5 of 400 planar robust-matrix trials at 1e-3
// (and a bench trial where the planar model was 0.20 deg off against 0.74 for the unconstrained one). Why: points off the plane by less than the inlier threshold pass as
// plane inliers, and then bias the pose. Measured (2-camera rig, N = 100, 0% outliers, points off the plane by
// uniform(-delta, delta) at 4-9 m, 60 scenes, median rotation error of the pipeline's result with / without the
// planar step): delta = 0.4 m: 0.157 / 0.133 deg without the test (the planar model kept in 30), 0.133 / 0.133
// with it (kept in none); delta = 0.2 m: 0.145 / 0.147 (kept in 11); delta = 0.1 m: 0.115 / 0.162 with or
// without the test (kept in 48 with it); delta = 0: kept in 59 of 60 either way. (The off-plane test below changes
// this by one scene: 0.2 m kept in 10.)
// The off-plane test: points in depth beside the plane fit the planar pose but not the plane, and the planar model
// would drop them as outliers, with the information they carry. Mismatches fit a correct pose by chance only
// rarely (robust matrix, planar stereo, 50% outliers: at most 3 of the 50 off the plane at N = 100 over 400
// trials, 1 or fewer in 377; at most 10 of 500 at N = 1000 over 100 trials). Measured (2-camera rig, 40 deg,
// 70 true correspondences of which a share in depth, 30 mismatches, 60 scenes; mean inlier recall and median
// rotation error with / without the planar step): 5% in depth: without the test the planar model was kept in 60,
// recall 0.946 / 0.999 and 0.142 / 0.097 deg; with it kept in 2, 0.998 / 0.999 and 0.097 / 0.097 deg; 8%: kept
// in 0 (was 59); 3% (2 points in depth, within max_off_plane_inliers): kept in 47, recall 0.980 / 0.999 and 0.158
// / 0.127 deg (a model with those points off the plane would be the remedy).
struct ScenePlaneRefinementOptions {
  double max_error = RobustRelativePoseOptions::kDefaultMaxAngularErrorRad;  // radians
  double min_plane_support = 0.5;   // in (0, 1]
  double min_planar_support = 0.9;  // in (0, 1]
  int max_refinement_rounds = 3;    // >= 1
  double min_fit_p_value = 1e-3;    // in [0, 1); 0 disables the misfit test
  int max_off_plane_inliers = 2;                // >= 0
  double max_off_plane_inlier_fraction = 0.05;  // in [0, 1]
  uint64_t seed = 0;                // FitScenePlane's samples
  PlanarRefineOptions refine;

  bool IsValid(std::string* error) const;
};
bool RefineOnScenePlane(const ScenePlaneRefinementOptions& options, const std::vector<Ray>& rays1,
                        const std::vector<Ray>& rays2, CameraClass camera_class, InlierRefinementReport* report,
                        ScenePlane* plane);
// The planar refinement's options that correspond to a RefineOptions (iterations, tolerances, threads,
// covariance, noise level, condition number; the robust loss, mode, solver and deletion test do not apply).
PlanarRefineOptions PlanarRefineOptionsFrom(const RefineOptions& refine);

// ncsfm's robust two-view pipeline with refinement (issue 5): EstimateRelativePoseRobust (class detection,
// canonical frames, LO-MSAC, linear fit on the inliers), then RefineRelativePoseOnInliers from its best
// candidate and inliers, with the same threshold (options.robust.ransac.max_error).
//
// This runs num_ransac_runs times with independent RANSAC seeds (run k > 0: the seed plus k times a fixed odd
// constant); the run kept is the one whose refined pose has the lowest MSAC score, sum_i min(e_i^2, max_error^2)
// over all correspondences with RANSAC's residual e_i (ties: the earlier run). Why: RANSAC stops at the first
// consensus that is good enough for its termination test, and refinement from it converges within that
// consensus (the refined pose re-decides the same inliers). On weakly conditioned data (a plane seen by a
// 2-camera rig, 50% outliers; the linear fit of local optimisation is about 10x worse conditioned there, MATH.md
// §5) that consensus was several times a neighbouring pose with a few outliers in it (rotation 0.6-5.7 deg off)
// whose MSAC score is worse than the truth's; an independent second run found the truth's consensus in 4 of the
// 6 failing trials of 200 (robust matrix, planar_stereo, 50% outliers, N = 100 and 1000) but made 2 others fail
// (a wrong pose scoring better), and it doubles the time of the robust estimate: so one run by default, and two
// are an option for callers who can spend the time (planar_stereo N = 1000 50%: 98 -> 99 of 100 trials).
//
// Pushbroom (x-slit-finite-infinite) data: if refinement ends in the coincident-planes valley and the robust
// estimate does not (RefinedIntoCoincidentPlanesValley above), the robust estimate is kept unrefined:
// refinement.refined is false and refinement.refine_status is kDegenerate with the reason.
//
// Planar scenes (planar_scene = kDetect, the default): after the run is kept, RefineOnScenePlane (above) with
// max_error = robust.ransac.max_error, this struct's min_plane_support, min_planar_support and
// max_refinement_rounds, the RANSAC seed, PlanarRefineOptionsFrom(refine) and the default min_fit_p_value. If it replaces the refinement,
// `planar` is set in the report and `scene_plane` is the plane. Why: a pose whose rays meet off the
// plane also satisfies the generalised epipolar constraint; near a plane seen by a 2-camera rig such poses 0.7-1.5
// deg from the truth took up 1-5 outliers and scored better than the truth (robust matrix, planar_stereo, 50%
// outliers: 16 failures in 400 trials at N = 100 without this step, none with it; README.md).
enum class PlanarSceneMode { kOff, kDetect };

struct RefinedRelativePoseOptions {
  RobustRelativePoseOptions robust;
  RefineOptions refine;
  int max_refinement_rounds = 3;
  int num_ransac_runs = 1;  // >= 1
  PlanarSceneMode planar_scene = PlanarSceneMode::kDetect;
  double min_plane_support = 0.5;   // in (0, 1]
  double min_planar_support = 0.9;  // in (0, 1]

  bool IsValid(std::string* error) const;
};

struct RefinedRelativePoseReport {
  RobustRelativePoseReport robust;     // of the run kept: class, frames, essential matrix, candidates, inliers
  InlierRefinementReport refinement;   // the final pose and inliers
  int ransac_run = 0;                  // the run kept (0-based)
  double msac_score = 0.0;             // its score (radians^2, see RefinedRelativePoseOptions)
  // The final pose comes from the planar refinement (RefinedRelativePoseOptions::planar_scene); then
  // scene_plane is its plane, view-1 frame (n . X1 = d), and msac_score is over PlanarAngularError.
  bool planar = false;
  ScenePlane scene_plane;

  const Status& status() const { return robust.status(); }
};

// Returns the kept run's robust status, or the first run's if none succeeded (kInvalidArgument also for invalid
// options). Never throws.
Status EstimateRelativePoseRefined(const RefinedRelativePoseOptions& options, const std::vector<Ray>& rays1,
                                   const std::vector<Ray>& rays2, RefinedRelativePoseReport* report);

}  // namespace ncsfm

#endif  // NCSFM_TWOVIEW_ESTIMATE_RELATIVE_POSE_REFINED_H_
