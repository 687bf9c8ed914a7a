#ifndef NCSFM_RANSAC_RELATIVE_POSE_ESTIMATOR_H_
#define NCSFM_RANSAC_RELATIVE_POSE_ESTIMATOR_H_

#include <cmath>
#include <utility>
#include <vector>

#include "ncsfm/classify/canonical_frame.h"
#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/pose/linear_relative_pose.h"

namespace ncsfm {

// How RelativePoseEstimator draws hypotheses from a minimal sample.
enum class MinimalSolver {
  kLinear,          // the class's linear solver on samples of its linear minimal size (17 ... 4)
  kCentral5pt,      // central-finite only: solvers/central_relative_pose_5pt.h, samples of 5
  kGeneralized6pt,  // non-central classes: solvers/generalized_relative_pose_6pt.h, samples of 6
};

// The default per class (measured; see RelativePoseEstimator).
MinimalSolver DefaultMinimalSolver(CameraClass camera_class);
// Sample size of a solver for a class: 5, 6, or MinimalCorrespondences(camera_class) for kLinear.
int MinimalSampleSize(CameraClass camera_class, MinimalSolver solver);

// A LoMsac estimator (ransac/ransac.h) for two-view generalised relative pose of one camera class.
// Residuals are angular errors (radians) from each ray's origin (pose/angular_error.h).
//
// Hypotheses (EstimateMinimal) come from small samples, so that 50% outliers are practical on every
// class: a sample of s rays is outlier-free with probability 0.5^s at 50% outliers, i.e. 1/32 for 5,
// 1/64 for 6, 1/16 for 4, but 1/131,000 for 17. By default:
//   central-finite    -> the five-point solver (5 rays);
//   central-infinite  -> its linear 4-point solver (already small);
//   every non-central class (axial, x-slit, non-central) -> the numerical six-point solver on the
//                        canonical rays, started from the direction-aligning rotation only, which
//                        reaches the true root in a fraction of the clean samples (it does not find
//                        every root: RANSAC makes up for it by drawing more samples).
//   The six-point solver starts from the direction-aligning rotation alone (axial-finite, x-slit with two
//   finite slits, non-central) or, for axial-infinite and x-slit-finite-infinite, whose directions lie in
//   planes so that this rotation is degenerate, from 2 (axial-infinite) or 3 (x-slit) rotations 180 deg
//   apart (elements of the Klein four-group), turned by a rotation drawn uniformly from a hash of the
//   sample's indices (deterministic: the same sample, the same starts).
//   Why random rather than fixed: of the 24 octahedral starts, each reached the true root of a clean
//   pushbroom sample in about 10% of the samples whatever its initial cost (robust-matrix pushbroom
//   problems, N = 100, 50% outliers, 1 px, 1,022 clean samples, a /tmp diagnostic; most descents that miss
//   converge to one of the problem's other real roots, in 5-10 iterations), so ranking them by that cost
//   (what the solver did here before 2026-12-24: the 4 of 24 with the lowest cost) bought nothing: the
//   truth among the roots of 32% of the samples, 31-34% (two draws) for 4 starts picked at random, 39% for
//   4 spread starts under a random rotation and 31% for 3 of them (one descent and the 24-start screening
//   less per sample than before, for the same share). Robust matrix, pushbroom (100 trials per cell):
//   N = 100 96 -> 97 (30%), 98 -> 99 (50%); N = 1000 100 -> 100, 99 -> 100; instructions (callgrind, 30
//   trials of N = 100, whole process) -19% at 50%, -12% at 30%; axial-infinite (2 starts, BM_Ransac50,
//   16 problems, all succeed before and after) -18%.
// Local optimisation (EstimateNonMinimal) solves by the class's LINEAR least squares on the inliers,
// which keeps every class on its most specific, best-conditioned model; below the linear minimal count
// it falls back to the six-point least squares (non-central classes) or the five-point solver
// (central-finite). That least squares descends from the current model's rotation alone, except for
// axial-finite cameras, where it keeps the 25 starts of the solver's default set (direction-aligning +
// octahedral). Measured (/tmp driver over RunRobustTrial, robust-matrix problems, N = 100, 300 trials per
// cell, 30% / 50% outliers): the same successes on rig, axial bar, spherical mirror, x-slit, random rays
// and pushbroom (50%: one more), wall-time medians -3 to -20% (rig 30% 2.9 -> 2.5 ms, x-slit 50% 11.9 -> 11.6 ms); on
// planar stereo (axial-finite) 394 / 400 and 377 / 400 against 394 and 378 with the 25 starts, but trial 1
// of the matrix's 100 at 30% fails (it passed by the extra search of those starts; trial 126 goes the other
// way), which would take that cell below 99%: so axial-finite keeps them. Re-measured after the optimisation of
// near-best hypotheses (ransac.h, local_optimization_margin): with the current-model start for axial-finite too,
// planar stereo 395 / 400 at 30% either way (trial 1 passes now) and 382 / 400 at 50% against 384, the matrix's
// 50% cell 97 -> 96 (trial 77): the exception stays, on that thin evidence.
// The x-slit poses are extracted from the linear fit by refining from the current model's rotation instead of
// the extraction's usual starts: for finite-infinite its multi-start scan (22% of a pushbroom run's
// instructions; robust matrix, 10 trials N = 100 50%, callgrind: -15% for the whole run, the same successes
// and failing trials in all four pushbroom cells of 100 trials), for finite-finite the closed form's 2-8
// starts (xslit: -4.5%, the same cells, and the same successes in 300 fresh-or-matrix trials at N = 100).
//
// Measured (bench/minimal_solvers_benchmark.cc, BM_Ransac50: N = 100, 50% outliers, 1 px, R up to
// 120 deg, 9-46 seeded problems per class; CPU time per problem, success = rotation < 1 deg and |dt| <
// 10% |t| where observable): all problems succeeded on every class;
//   central-finite 9 ms (218 samples; the linear 8-point: 46 ms, 1,750 samples), central-infinite 1.2 ms,
//   axial-finite 11 ms, axial-infinite 23 ms, x-slit 16 ms, x-slit-finite-infinite 42 ms,
//   non-central 10 ms. With the linear 11- and 10-point samples axial-infinite took 8.6 s and
//   x-slit-finite-infinite 54 s (2 of 5 succeeded) on similar problems.
//   2026-12-20 (after the six-point linear-algebra and polish speed-ups; 16 problems per class, same
//   samples and successes): callgrind instructions per problem -32% (axial-finite, x-slit, non-central),
//   -35% (axial-infinite), -37% (x-slit-finite-infinite); CPU on a shared 2-core machine: 6.0, 12.2,
//   9.9, 35.8 and 6.3 ms. Per sample axial-infinite and x-slit-finite-infinite still cost 1.9x and 3.4x
//   axial-finite (callgrind), because they descended from 2 and 4 screened starts instead of 1 (now 2 and 3
//   spread starts, see above); each descent reaches the truth in only 4-13% of clean samples, so fewer
//   descents cost successes.
// Known weakness: at the degenerate axial-infinite pose (R e1 = ±e1, MATH.md §5) the six-point
// least squares for t is singular at the truth, and its hypotheses explain fewer of the inliers than
// the linear 11-point ones (53-60 against 64-66 of ~70); the observable t1 is recovered by both.
//
// All data in the CANONICAL frames of the class (frame1 / frame2); models are canonical
// cam2_from_cam1 poses (X2 = R X1 + t).
//
// Hypotheses with a baseline |t| above kMaxBaselineToCameraExtent times the camera's own extent (the RMS
// spread of the ray origins) are discarded where the scale is observable: they come from near-degenerate
// samples whose null vector has an R block near zero, and at such baselines angular errors measured from
// the rays' origins can no longer tell them from the truth (measured on x-slit data: |t| of 1e7 to 1e9
// collecting 60-70% of the correspondences).
//
// Coincident axes (axial-finite, MATH.md §5): the shift along the common axis is unobservable, and the
// angular residual still depends on it through cheirality (a wrong shift moves points behind a ray's origin).
// Hypotheses whose axes coincide (flagged kTranslationAlongAxis by the linear solver, or within
// kCoincidentAxesAngleTol / kCoincidentAxesOffsetTol x the camera extent) get the shift that puts the most
// correspondences in front (pose/axis_shift.h, over all data); nearly coincident ones keep their own shift as
// well, as a second hypothesis.
//
// Coincident direction planes (x-slit-finite-infinite, e.g. pushbroom): at R n1 = ±n2 (n_i the normal of the
// plane view i's ray directions are parallel to) a pose with |t| growing without bound explains, in the limit,
// every correspondence whose heights n.X agree, outliers included (refine/pose_covariance.h reports that pose's
// lost directions). RANSAC can prefer such a pose to the truth (bench runner, pushbroom N = 1000, 50%
// outliers, trial 1: a hypothesis 0.006 deg from coincidence with |t| = 6670 for 1.28 had 527 inliers against
// the truth's ~500, and refinement slid to |t| = 4e5). Those poses also explain pairs that cannot correspond:
// 25% of shuffled pairs (i, j != i) there, against 0.2% for the truth. With an inlier threshold set
// (set_degeneracy_threshold), a hypothesis within kCoincidentPlanesGateRad of coincidence that explains more
// than 2 + 1% of kNumShuffledPairs fixed shuffled pairs is discarded as degenerate.
class RelativePoseEstimator {
 public:
  using Model = Rigid3d;

  // With DefaultMinimalSolver(camera_class).
  RelativePoseEstimator(CameraClass camera_class, const LinearRelativePoseOptions& options,
                        const CanonicalFrame& frame1, const CanonicalFrame& frame2, std::vector<Ray> rays1,
                        std::vector<Ray> rays2);
  // With a given hypothesis solver (kCentral5pt only for central-finite, kGeneralized6pt not for central
  // classes; anything else falls back to kLinear).
  RelativePoseEstimator(CameraClass camera_class, const LinearRelativePoseOptions& options,
                        const CanonicalFrame& frame1, const CanonicalFrame& frame2, std::vector<Ray> rays1,
                        std::vector<Ray> rays2, MinimalSolver solver);

  const int kMinNumSamples;
  static constexpr double kMaxBaselineToCameraExtent = 1e4;
  static constexpr double kCoincidentPlanesGateRad = 1.0 * M_PI / 180.0;
  static constexpr int kNumShuffledPairs = 200;
  static constexpr double kCoincidentAxesAngleTol = 1e-2;   // radians
  static constexpr double kCoincidentAxesOffsetTol = 1e-2;  // times the camera extent

  // The residual below which a shuffled pair counts as explained in the coincident-planes check (the class
  // comment); RANSAC's inlier threshold (radians). 0 (the default): no check.
  void set_degeneracy_threshold(double max_error_rad) { degeneracy_threshold_ = max_error_rad; }

  size_t NumData() const { return rays1_.size(); }
  MinimalSolver minimal_solver() const { return solver_; }
  // Cheap pre-checks: a repeated ray pair (same lines in both views) and, for the six-point solver, a
  // sample whose rays all start at one origin in a view (a central sub-sample: no metric scale). The
  // linear solvers detect the remaining degeneracies themselves (nullity > 1).
  bool IsSampleDegenerate(const std::vector<int>& sample) const;
  // Hypotheses from a minimal sample (see the class comment); returns the candidates that put the most
  // sample points in front.
  int EstimateMinimal(const std::vector<int>& sample, std::vector<Model>* models) const;
  // Least squares on the sample (linear, or the fallbacks above); the same candidate selection.
  // `current` (the model whose inliers the sample is) is where the x-slit pose extraction starts its
  // refinement, and below the linear minimum the six-point least squares its descent (see the class comment).
  int EstimateNonMinimal(const std::vector<int>& sample, const Model& current, std::vector<Model>* models) const;
  // Angular error (radians) of correspondence i. Orthographic cameras (central-infinite) observe no
  // depth (beta, t3 and t_parallel are free, MATH.md §5), so there the residual is the distance between
  // the two rays divided by their larger |depth|: the angle the gap subtends, without cheirality.
  double Residual(const Model& model, int i) const;
  // The coincident-planes check of the class comment: true for an x-slit-finite-infinite model within
  // kCoincidentPlanesGateRad of R n1 = ±n2 that explains too many shuffled pairs (only with a degeneracy
  // threshold set; always false for the other classes). Hypotheses for which it holds are discarded.
  bool IsModelDegenerate(const Model& model) const;

 private:
  // Keeps the candidates as good as the best on cheirality over the sample, within the baseline bound.
  int SelectCandidates(const std::vector<int>& sample, std::vector<RelativePoseCandidate>* candidates,
                       std::vector<Model>* models) const;
  // Coincident axes (see the class comment); may append candidates.
  void ResolveAxisShift(std::vector<RelativePoseCandidate>* candidates) const;
  int EstimateLinear(const std::vector<int>& sample, const LinearRelativePoseOptions& options,
                     std::vector<Model>* models) const;
  // current: nullptr for a minimal sample, else the model whose inliers the sample is.
  int EstimateWithPoses(const std::vector<int>& sample, const Model* current, std::vector<Model>* models) const;

  CameraClass camera_class_;
  MinimalSolver solver_;
  LinearRelativePoseOptions options_;
  CanonicalFrame frame1_, frame2_;
  std::vector<Ray> rays1_, rays2_;
  std::vector<PluckerLine> lines1_, lines2_;
  double extent_ = 0.0;        // RMS spread of the ray origins (0 for central classes)
  double max_baseline_ = 0.0;  // 0: no bound (central classes, or rays from one point)
  double degeneracy_threshold_ = 0.0;
  Eigen::Vector3d plane_normal1_ = Eigen::Vector3d::Zero(), plane_normal2_ = Eigen::Vector3d::Zero();
  std::vector<std::pair<int, int>> shuffled_pairs_;  // (i, j != i), x-slit-finite-infinite only
};

}  // namespace ncsfm

#endif  // NCSFM_RANSAC_RELATIVE_POSE_ESTIMATOR_H_
