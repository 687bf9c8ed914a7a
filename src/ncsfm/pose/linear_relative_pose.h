#ifndef NCSFM_POSE_LINEAR_RELATIVE_POSE_H_
#define NCSFM_POSE_LINEAR_RELATIVE_POSE_H_

#include <vector>

#include <Eigen/Core>

#include "ncsfm/classify/canonical_frame.h"
#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/pose/relative_pose_candidate.h"
#include "ncsfm/solvers/reduced_essential.h"
#include "ncsfm/util/status.h"

namespace ncsfm {

// Runs the linear essential-matrix solver of `camera_class` (the most specific one: MATH.md §3) and
// extracts every pose candidate (MATH.md §4). Lines must be in the canonical frames of the class
// (MATH.md §6; frame1 / frame2 give W, Y for x-slits). Candidates are in the CANONICAL frames,
// cam2_from_cam1 (X2 = R X1 + t), not yet ranked by cheirality. Works from the minimal count upwards
// (least squares beyond it). Returns the solver's status on failure (kUnderdetermined, kDegenerate,
// kInvalidArgument) and kNoSolution if no pose could be extracted.
struct LinearRelativePoseOptions {
  // X-slits: W, Y from the frames (calibrated) or recovered from E (MATH.md §4).
  bool xslit_parameters_known = true;
  // X-slits: rotations (canonical cam2_from_cam1) to refine the pose from instead of the extraction's usual
  // starts (PoseFromXSlitEssentialOptions::start_rotations: finite-infinite with known W, finite-finite), e.g.
  // the current model in RANSAC's local optimisation. Empty: the usual starts.
  std::vector<Eigen::Matrix3d> xslit_start_rotations;
};

Status LinearRelativePoseInCanonicalFrames(CameraClass camera_class, const LinearRelativePoseOptions& options,
                                           const std::vector<PluckerLine>& lines1,
                                           const std::vector<PluckerLine>& lines2, const CanonicalFrame& frame1,
                                           const CanonicalFrame& frame2, ReducedEssential* essential,
                                           std::vector<RelativePoseCandidate>* candidates);

// The first step alone: the class's linear essential matrix (the first solution of its solver) without
// pose extraction, e.g. to test a whole data set for degeneracy. Returns the solver's status (kOk,
// kUnderdetermined, kDegenerate, kInvalidArgument; kNoSolution if it returned no matrix).
Status LinearEssentialInCanonicalFrames(CameraClass camera_class, const LinearRelativePoseOptions& options,
                                        const std::vector<PluckerLine>& lines1,
                                        const std::vector<PluckerLine>& lines2, const CanonicalFrame& frame1,
                                        const CanonicalFrame& frame2, ReducedEssential* essential);

}  // namespace ncsfm

#endif  // NCSFM_POSE_LINEAR_RELATIVE_POSE_H_
