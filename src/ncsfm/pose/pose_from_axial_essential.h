#ifndef NCSFM_POSE_POSE_FROM_AXIAL_ESSENTIAL_H_
#define NCSFM_POSE_POSE_FROM_AXIAL_ESSENTIAL_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/pose/relative_pose_candidate.h"
#include "ncsfm/solvers/reduced_essential.h"

namespace ncsfm {

struct AxialPoseOptions {
  // Completing R from its known entries (alternating projection, MATH.md §4): stop when R changes by
  // less than completion_tolerance (Frobenius) or after max_completion_iterations.
  int max_completion_iterations = 200;
  double completion_tolerance = 1e-14;
  // Special poses (MATH.md §5) are flagged when the solver's second normalised singular value is at
  // most special_pose_singular_value (its null space was 2-D: the solvers' nullity tolerances are at
  // most 1e-6) and the recovered pose lies in the special family within special_pose_tolerance.
  double special_pose_singular_value = 1e-6;
  double special_pose_tolerance = 1e-6;

  bool IsValid(std::string* error) const;
};

// Pose candidates cam2_from_cam1 (X2 = R X1 + t) from an AXIAL, FINITE-AXIS reduced essential matrix
// E_hat ~ lambda E_af (EssentialAxial16pt), in the canonical frames the matrix is for (axis = z axis in
// both views). MATH.md §4 recipe af:
//   C = E_hat(1:3, 4:5) ~ lambda R(:, 1:2), Rw = E_hat(4:5, 1:3) ~ lambda R(1:2, :),
//   |lambda| = sqrt((|C|^2 + |Rw|^2) / 4). For EACH sign of lambda: the 8 known entries / lambda, R33
//   from (c1 x c2)_3, then R = projSO3 alternated with restoring the known entries; lambda refitted to
//   the R entries; t = unskew(-(E_hat(1:3, 1:3) / lambda) R^T).
// Both signs are returned (2 candidates), sorted by algebraic_residual = ||theta_hat - mu theta(R, t)|| /
// ||theta_hat|| at the best mu. When R e3 = ±e3 (R13 = R23 = 0) the R blocks cannot tell the signs apart
// (the other sign's entries are those of Rz(pi) R); the E block still does unless it vanishes (t = 0),
// where both candidates are exact and cheirality (pose/cheirality.h) must choose.
// SPECIAL POSE: coincident axes (R e3 = ±e3 and t1 = t2 = 0, recognised by EssentialAxial16pt): the
// shift along the axis is unobservable; such candidates carry kTranslationAlongAxis and t3 = 0. Flagged
// when next_singular_value <= options.special_pose_singular_value (the solver's null space was 2-D) and
// the candidate fits (algebraic_residual <= special_pose_tolerance) and lies in the family. Noisy data
// near such a pose are NOT flagged: the shift along the axis is then merely ill-determined (a small
// next/null singular value ratio shows it).
// Returns the number of candidates (0 for a matrix that is not 5x5 and finite, or bad options).
int PoseFromAxialEssential(const ReducedEssential& essential, std::vector<RelativePoseCandidate>* candidates);
int PoseFromAxialEssential(const ReducedEssential& essential, const AxialPoseOptions& options,
                           std::vector<RelativePoseCandidate>* candidates);

// Pose candidates from an AXIAL, INFINITE-AXIS reduced essential matrix E_hat ~ lambda E_ai
// (EssentialAxialInfinite11pt), in the canonical frames (rays ⟂ e1 in both views). MATH.md §4 recipe ai:
//   E_hat(1:2, 3:5) ~ lambda R(2:3, :), E_hat(3:5, 1:2) ~ lambda R(:, 2:3); |lambda| from their norms;
//   for EACH sign: complete R (R11 from (r2 x r3)_1, then alternating projection), refit lambda, and t by
//   least squares from [[R32, 0, -R12], [R33, 0, -R13], [-R22, R12, 0], [-R23, R13, 0]] t =
//   (E_hat11, E_hat12, E_hat21, E_hat22) / lambda (minimum-norm solution when R12 = R13 = 0).
// Both signs are returned, sorted by algebraic_residual.
// SPECIAL POSE: the same infinite axis (R e1 = ±e1, recognised by EssentialAxialInfinite11pt): only t1 is
// observable. Candidates carry kRotationAboutInfiniteAxis | kTranslationTransverse, t2 = t3 = 0, and the
// rotation angle about e1 is 0 modulo the sign branch: R in {I, Rx(pi)} (R e1 = e1) or
// {Rz(pi), Ry(pi)} (R e1 = -e1), one per sign. Flagged under the same conditions as for af.
int PoseFromAxialInfiniteEssential(const ReducedEssential& essential,
                                   std::vector<RelativePoseCandidate>* candidates);
int PoseFromAxialInfiniteEssential(const ReducedEssential& essential, const AxialPoseOptions& options,
                                   std::vector<RelativePoseCandidate>* candidates);

}  // namespace ncsfm

#endif  // NCSFM_POSE_POSE_FROM_AXIAL_ESSENTIAL_H_
