#ifndef NCSFM_DATA_GEN_ROBUST_MATRIX_H_
#define NCSFM_DATA_GEN_ROBUST_MATRIX_H_

// The robust test matrix of issue 5: seeded two-view problems of each camera family at 1 px noise
// (f = 800 px), rotations up to 120 deg, a given outlier ratio and size, and the scoring of ncsfm's robust
// pipeline on them (twoview/estimate_relative_pose_refined.h). Shared by tests/twoview/robust_matrix_test.cc
// (CTest subset) and ncsfm_bench --preset=robust_matrix (all 100 trials per cell).
//
// Families (cameras from testing/synthetic_scene.h, whole-sphere fields of view, except the mirror):
//   rig             4 central cameras at random centres, N(0, 0.4^2) m per axis (non-central);
//   axial_bar       rays meeting a bar of half-length [0.3, 0.7] m (axial-finite);
//   spherical_mirror ncsfm_datagen's pinhole + convex spherical mirror (axial-finite, nearly central);
//   central         one centre (central-finite);
//   xslit           two finite slits (x-slit-finite-finite);
//   pushbroom       finite slit + line at infinity, W != 0 (x-slit-finite-infinite);
//   random_rays     a fresh origin per ray in a ball of radius 0.5 m (non-central);
//   planar_stereo   a 2-camera stereo rig (centres at +-h on a line: axial-finite) seeing points on one plane.
//
// Frames: rays in random local frames (the same for both views); the pose is judged in the canonical frame of
// the class (MATH.md §6: the camera's own frame: centre, axis or slit at the origin), where the translation is
// the physical baseline. Pose convention: cam2_from_cam1, X2 = R X1 + t.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/classify/camera_class.h"
#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/twoview/estimate_relative_pose_refined.h"

namespace ncsfm {

enum class RobustFamily { kRig, kAxialBar, kSphericalMirror, kCentral, kXSlit, kPushbroom, kRandomRays, kPlanarStereo };

const std::vector<RobustFamily>& AllRobustFamilies();
const char* RobustFamilyName(RobustFamily family);
bool RobustFamilyFromName(const std::string& name, RobustFamily* family);

inline constexpr double kRobustNoiseRad = 1.0 / 800.0;  // 1 px at f = 800 px, per axis
inline constexpr double kRobustMaxRotationDeg = 120.0;

// One trial's problem and its truth.
struct RobustCase {
  CameraClass camera_class = CameraClass::kNonCentral;  // the family's class (the pipeline detects its own)
  std::vector<Ray> rays1, rays2;                         // local frames, noisy, with outliers
  std::vector<bool> is_outlier;
  std::vector<Eigen::Vector3d> points1;                  // true scene points, local frame of view 1
  Rigid3d cam2_from_cam1;                                // ground truth, local frames
  Rigid3d canonical_from_local;                          // the same for both views
};

// Reproducible: the same (family, N, outlier ratio, seed) give the same case. Returns false with *error set
// if the scene cannot be built (e.g. too few points seen by both views of the mirror).
bool MakeRobustCase(RobustFamily family, int num_correspondences, double outlier_ratio, uint64_t seed,
                    RobustCase* robust_case, std::string* error);

// Success thresholds of issue 5 (rotation < 1 deg, translation direction < 5 deg, |t| within 10% where the
// scale is observable), each widened to 3 sigma of the Cramér-Rao bound of the gold-standard problem at the
// truth (inliers only, noise kRobustNoiseRad per axis, canonical frames) where the geometry allows no better.
// The scale's widening applies to 1/|t|: | |t| / |t_est| - 1 | < 3 sigma (the same bound to first order). Where
// the scale is poorly observed (the nearly central spherical mirror, sigma 5-25% of |t|), the data constrain
// 1/|t| linearly (the parallax of the camera's small extent over a baseline), and the error of |t| is skewed:
// measured over 200 trials per cell of the mirror (robust pipeline, N = 100, 30% and 50% outliers), the error of
// |t| in units of sigma had skewness +0.9 and +2.9 and 3 resp. 4 trials beyond 3 sigma, that of 1/|t| skewness
// -0.04 and +0.29, standard deviation 0.99 and 1.04 (the bound is attained) and 1 resp. 2 beyond 3 sigma (at
// N = 1000, sigma 0.4-8%, the two are closer: skewness +0.28 against -0.07 at 30%). The failures this
// removed (2 of 100 in the mirror's N = 1000 30% and N = 100 50% cells) were the gold-standard optimum itself:
// refinement from the truth on the true inliers ended at the same pose, |t| 20-140% long, 1/|t| within 3 sigma.
struct RobustTolerances {
  double rotation_deg = 1.0;
  double direction_deg = 5.0;
  double scale_fraction = 0.1;  // on | |t_est| / |t| - 1 | if 0.1, else (3 sigma) on | |t| / |t_est| - 1 |
  bool scale_observable = true;  // false for central cameras
  // The bounds themselves (1 sigma): sqrt(trace) of the rotation block (deg), of t ⟂ t divided by |t| (deg),
  // and sqrt(t^T C t) / |t|^2 (fraction of |t|).
  double rotation_crb_deg = 0.0;
  double direction_crb_deg = 0.0;
  double scale_crb_fraction = 0.0;
};
RobustTolerances RobustTolerancesFor(const RobustCase& robust_case);

struct RobustTrialResult {
  bool success = false;           // pose within the tolerances and recall >= kRobustMinRecall
  bool pose_ok = false;
  double rotation_error_deg = 0.0;
  double direction_error_deg = 0.0;
  double scale_error_fraction = 0.0;  // | |t_est| / |t| - 1 | (canonical frames), 0 for central cameras
  double inverse_scale_error_fraction = 0.0;  // | |t| / |t_est| - 1 |, judged against 3 sigma (see above)
  // Recalled / true inliers whose residual under the true pose is below the threshold (the others cannot be
  // told from outliers by any estimator: see robust_matrix.cc).
  double recall = 0.0;
  int false_inliers = 0;
  double time_ms = 0.0;               // wall time of EstimateRelativePoseRefined
  RobustTolerances tolerances;
  std::string message;                // why it failed
};
inline constexpr double kRobustMinRecall = 0.95;

// Runs EstimateRelativePoseRefined (options.robust.ransac.random_seed is set to `seed`) on the case and scores it.
RobustTrialResult RunRobustTrial(const RobustCase& robust_case, RefinedRelativePoseOptions options, uint64_t seed);

// Trial seed of trial `index` of a cell (family, N, outlier ratio): a fixed function of the four.
uint64_t RobustTrialSeed(RobustFamily family, int num_correspondences, double outlier_ratio, int index);

}  // namespace ncsfm

#endif  // NCSFM_DATA_GEN_ROBUST_MATRIX_H_
