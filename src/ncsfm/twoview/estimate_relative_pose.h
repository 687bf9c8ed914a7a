#ifndef NCSFM_TWOVIEW_ESTIMATE_RELATIVE_POSE_H_
#define NCSFM_TWOVIEW_ESTIMATE_RELATIVE_POSE_H_

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/classify/camera_class.h"
#include "ncsfm/classify/canonical_frame.h"
#include "ncsfm/classify/classify_rays.h"
#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/pose/cheirality.h"
#include "ncsfm/pose/relative_pose_candidate.h"
#include "ncsfm/solvers/reduced_essential.h"
#include "ncsfm/util/status.h"

namespace ncsfm {

// Two-view generalised relative pose, linear: the one call that takes rays of both views in any local
// frames and returns the pose.
//
//  1. Validates the input (equal sizes, finite numbers, nonzero directions).
//  2. Detects each view's Sturm class (ClassifyRays) unless options.camera_class is given, and moves
//     each view into its canonical frame (MATH.md §6). The class used is the most specific one both
//     views fit. Central or axial data are never fed to the 6x6 solver: it is degenerate on them (MATH.md §3).
//  3. Runs the linear solver of that class (minimal count or least squares), extracts every pose
//     candidate (MATH.md §4), maps them back to the caller's local frames
//     (cam2_from_cam1 = C2^-1 * canonical pose * C1) and ranks them by residual and cheirality.
//
// Pose convention: cam2_from_cam1 maps view-1 local coordinates into view-2 local coordinates,
// X2 = R X1 + t (shared/RAYFILE.md). Rays: origin + s * direction, s > 0 (the scene lies along +d).
//
// Two views of DIFFERENT classes (e.g. view 1 central, view 2 axial): with camera_class unset the call
// returns kInvalidArgument naming both classes, because the reduced forms differ per view; pass
// options.camera_class to force a common class (for example kNonCentral, which every ray set fits,
// accepting that the 6x6 system may then be degenerate and reported as such).
//
// What is not observable is never invented: see RelativePoseCandidate::unobservable (central finite:
// |t| = 1 returned; central infinite: beta, t3 and t_parallel; axial with coincident axes: the shift
// along the axis, returned as a shift that puts the most points in front, pose/axis_shift.h; x-slit with
// W = 0: the twofold rotation).
struct RelativePoseOptions {
  // Force a class instead of detecting it (both views are then put in that class's canonical frame,
  // fitted by the detector's geometry fit for that class).
  std::optional<CameraClass> camera_class;
  ClassifyOptions classify;
  // X-slit cameras: true = W, Y taken from the detected slit geometry (calibrated); false = W, Y treated
  // as unknown and recovered from E (MATH.md §4; for finite + infinite only |W|).
  bool xslit_parameters_known = true;
  CheiralityOptions cheirality;
  CandidateRankingOptions ranking;

  bool IsValid(std::string* error) const;
};

struct RelativePoseReport {
  Status status;
  CameraClass camera_class = CameraClass::kNonCentral;
  int essential_size = 0;
  int num_correspondences = 0;
  int minimal_correspondences = 0;
  // Each view's detection (or the forced class's fit) and canonical frame.
  RayClassification classification1, classification2;
  // The reduced essential matrix in the canonical frames, with the conditioning of the linear system
  // (next_singular_value small => nearly degenerate, e.g. a planar scene: expect a noisier estimate).
  ReducedEssential essential;
  // Every pose candidate in the caller's local frames, best first (after the residual gate).
  std::vector<RelativePoseCandidate> candidates;
  // Per correspondence: |L2^T E_n L1| of the best candidate with unit-direction lines (algebraic).
  std::vector<double> residuals;

  const RelativePoseCandidate* best() const { return candidates.empty() ? nullptr : &candidates.front(); }
};

// Returns report->status (also stored in the report). Never throws.
Status EstimateRelativePose(const RelativePoseOptions& options, const std::vector<Ray>& rays1,
                            const std::vector<Ray>& rays2, RelativePoseReport* report);

}  // namespace ncsfm

#endif  // NCSFM_TWOVIEW_ESTIMATE_RELATIVE_POSE_H_
