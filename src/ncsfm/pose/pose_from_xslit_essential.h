#ifndef NCSFM_POSE_POSE_FROM_XSLIT_ESSENTIAL_H_
#define NCSFM_POSE_POSE_FROM_XSLIT_ESSENTIAL_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/pose/relative_pose_candidate.h"
#include "ncsfm/solvers/reduced_essential.h"
#include "ncsfm/util/status.h"

namespace ncsfm {

struct PoseFromXSlitEssentialOptions {
  // false: W (and Y) are calibrated and taken from the ReducedEssential (they must be finite there).
  // true:  they are unknown and recovered from E together with the pose (MATH.md §4-§5):
  //        finite-finite: W1, Y1, W2, Y2 (all observable);
  //        finite-infinite: |W1|, |W2| only. CONVENTION: the recovered W_i are >= 0, and the pose is
  //        expressed in canonical frames oriented so that they are. If the caller's frame i has W_i < 0,
  //        its frame rotated by pi about z has W_i > 0 and the same reduced rays up to sign; the returned
  //        pose is then the pose between those frames: Rz(pi)^[W2<0] P Rz(pi)^[W1<0].
  bool estimate_parameters = false;
  // Finite-finite only: polish the closed form by Levenberg-Marquardt on all 14 entries (recommended; the
  // closed form uses only 6 of them). Finite-infinite always refines: its starts are approximate.
  bool refine = true;
  // Per start. Most starts stop far earlier (relative cost decrease < 1e-9); near-degenerate poses need
  // up to ~100.
  int max_iterations = 100;
  // Finite-infinite: |W_i| (given or recovered) at or below this is treated as the perpendicular
  // pushbroom W_i = 0: the exact twin candidates are added and flagged kRotationTwofold (MATH.md §5).
  double pushbroom_tolerance = 1e-9;
  // Refine from these rotations (canonical cam2_from_cam1, e.g. a current estimate of the pose) instead of the
  // usual starts: for finite-infinite with calibrated W (estimate_parameters false; ignored otherwise) the
  // multi-start scan, which costs ~30 refinements' worth; for finite-finite the closed form's 2-8 starts.
  // Empty (the default): the usual starts.
  std::vector<Eigen::Matrix3d> start_rotations;

  bool IsValid(std::string* error) const;
};

// Relative-pose candidates from Sturm's x-slit essential matrix (the output of EssentialXSlit13pt or
// EssentialXSlitInfinite10pt), after MATH.md §4. Every candidate minimises || theta_hat - lambda theta ||
// over (lambda, R, t [, W, Y]) locally, by variable projection: for a fixed R (and W for finite-infinite)
// the prediction is linear in (lambda, lambda t [, lambda W, lambda Y for finite-finite]), which are solved
// for, and Levenberg-Marquardt runs on the rotation [and the finite-infinite W] only.
//   finite-finite (4x4 E_xff, 14 unknowns): |lambda| from column 4 and row 4 (lambda R(:,2), lambda R(2,:)),
//     both signs of lambda; R = Q1 Ry(phi) (MATH.md's closed form, plus starts phi + k pi/2 when
//     R e2 ~ +-e2 leaves phi ill-determined); then the refinement.
//   finite-infinite (4x4 E_xfi, 11 unknowns): multi-start. Starts from a scan of lambda in each sign branch
//     (given lambda, lambda R11, lambda R12 and lambda R21 fix R up to the signs of R13 and R31, and W by
//     least squares if unknown), plus MATH.md's direct start when |W1|, |W2| > 0.05.
//     For W_i = 0 (perpendicular pushbroom) every ray maps to itself, reversed, under a rotation of pi about
//     view i's finite slit, so P, P Rz(pi) (W1 = 0), Rz(pi) P (W2 = 0) and Rz(pi) P Rz(pi) (both) have
//     equal residuals: all are returned and flagged kRotationTwofold. Only oriented rays (cheirality, not
//     done here) tell them apart.
//   DEGENERATE (finite-infinite, W unknown): rotations about e1 or e3 (any angle) leave a one-parameter
//     family of (pose, W); small rotations about axes in the x-z plane are ill-conditioned.
//
// Poses are cam2_from_cam1 (X2 = R X1 + t) between the CANONICAL FRAMES the solver was given rays in,
// with metric translation in their units. Each candidate carries algebraic_residual =
// || theta_hat - lambda theta(R, t, W, Y) || with theta_hat the unit-norm unknowns of essential.matrix
// (the entries weighted as they come, in the caller's units), and w1, y1, w2, y2 (those assumed, or those
// recovered; y = 0 for finite-infinite). Candidates are the distinct local minima found (the other sign
// branches included), sorted by increasing residual; on exact data the first is the true pose.
// Cheirality is NOT evaluated (num_in_front = num_tested = 0).
//
// Returns the number of candidates (cleared first); 0 with a reason in *status (if not null) for a
// matrix of another class or size, non-finite entries, missing calibrated parameters, invalid options,
// or a matrix whose rotation blocks vanish. Never throws.
int PoseFromXSlitEssential(const ReducedEssential& essential, const PoseFromXSlitEssentialOptions& options,
                           std::vector<RelativePoseCandidate>* candidates, Status* status = nullptr);

}  // namespace ncsfm

#endif  // NCSFM_POSE_POSE_FROM_XSLIT_ESSENTIAL_H_
