#ifndef NCSFM_POSE_POSE_FROM_CENTRAL_ESSENTIAL_H_
#define NCSFM_POSE_POSE_FROM_CENTRAL_ESSENTIAL_H_

#include <vector>

#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/pose/relative_pose_candidate.h"
#include "ncsfm/solvers/reduced_essential.h"
#include "ncsfm/util/status.h"

namespace ncsfm {

// Relative-pose candidates from the reduced essential matrix of a CENTRAL camera (MATH.md §4-§5).
//
// Every candidate is cam2_from_cam1 (X2 = R X1 + t) in the CANONICAL frames the solver was given rays
// in (map back to local frames with MATH.md §6: R = R_c2^T R_can R_c1, t = R_c2^T (R_can t_c1 + t_can - t_c2)).
// No cheirality is applied: all sign / branch candidates are returned (num_in_front = num_tested = 0),
// sorted by algebraic_residual = ||theta_hat - lambda theta(R, t)|| / ||theta_hat|| with the best lambda,
// where theta_hat are the solver's distinct unknowns (read from `matrix`) and theta(R, t) those of the
// candidate. Each function clears *candidates and returns how many it wrote; with 0, *status (if given)
// says why (kInvalidArgument: wrong class or size, non-finite or zero matrix; kDegenerate: see below).

// CENTRAL, FINITE centre (E_cf ∝ E = -[t]x R, 3x3). The standard SVD decomposition (Hartley & Zisserman
// §9.6.2): with E = U diag(s1, s2, s3) V^T, det U = det V = +1 and W = [[0,-1,0],[1,0,0],[0,0,1]],
// the 4 candidates {U W V^T, U W^T V^T} x {+u3, -u3}. Every candidate has |t| = 1 and the flag
// kTranslationScale: only the DIRECTION of t is observable (MATH.md §5). All four reproduce E up to sign,
// so their algebraic residuals are equal (the distance of E from the essential manifold; ~1e-16 for the
// projected output of EssentialCentral8pt): only cheirality separates them.
int PoseFromCentralFiniteEssential(const ReducedEssential& essential, std::vector<RelativePoseCandidate>* candidates,
                                   Status* status = nullptr);

// The observable part of a central-infinite (orthographic) relative pose (MATH.md §4-§5). Write
// R = Rz(alpha) Ry(beta) Rz(gamma) (z-y-z Euler angles) with sin(beta) > 0. Then alpha, gamma and the metric
//   t_perp = t2 cos(alpha) - t1 sin(alpha)
// are observable; beta (any value in (0, pi)), t3 and t_par = t1 cos(alpha) + t2 sin(alpha) are not.
// The same data are also explained by the mirror family (alpha + pi, gamma + pi, -t_perp), i.e. sin(beta) < 0
// with the same alpha, gamma, t_perp: the orthographic depth-reversal ambiguity.
struct CentralInfiniteObservables {
  double alpha = 0.0;   // radians, (-pi, pi]
  double gamma = 0.0;   // radians, (-pi, pi]
  double t_perp = 0.0;  // same length unit as t
};

// (alpha, gamma, t_perp) of a pose in the sin(beta) > 0 convention. Returns false (and leaves *observables
// untouched) if sin(beta) = |(R13, R23)| <= 1e-12, where alpha and gamma are undefined (the pose is the
// degenerate beta = 0 of EssentialCentralInfinite4pt).
bool CentralInfiniteObservablesFromPose(const Rigid3d& cam2_from_cam1, CentralInfiniteObservables* observables);

// The representative pose of the family with the given observables that PoseFromCentralInfiniteEssential
// returns: beta = +pi/2 (or -pi/2 for the mirror family), t_par = 0, t3 = 0, i.e.
//   R = Rz(alpha) Ry(±pi/2) Rz(gamma),   t = t_perp (-sin(alpha), cos(alpha), 0).
// beta = ±pi/2 is chosen because beta = 0 is the one value the data exclude (it makes E_ci = 0 and merges
// alpha and gamma into alpha + gamma); at ±pi/2, R13, R23, R31, R32 have unit norm, so alpha and gamma can
// be read back from R (CentralInfiniteObservablesFromPose gives (alpha, gamma, t_perp) for +pi/2 and the
// mirror triple (alpha + pi, gamma + pi, -t_perp) for -pi/2).
Rigid3d CentralInfiniteRepresentativePose(const CentralInfiniteObservables& observables, bool positive_beta = true);

// CENTRAL, INFINITE centre (E_ci = [[t2 R13 - t1 R23, R31, R32], [R13, 0, 0], [R23, 0, 0]] up to scale and sign).
// MATH.md §4: alpha = atan2(E31, E21), gamma = atan2(E13, -E12), t_perp = E11 / k with
// k = (|(E21, E31)| + |(E12, E13)|) / 2 (the least-squares scale; MATH takes |(E21, E31)| alone).
// Returns the 2 candidates CentralInfiniteRepresentativePose({alpha, gamma, t_perp}, +) and (..., -): the two
// sign branches (alpha, gamma, t_perp) and (alpha + pi, gamma + pi, -t_perp) of MATH.md §4, as beta = +pi/2 and
// beta = -pi/2 of the same triple. Both have the flags kRotationAboutInfiniteAxis | kTranslationTransverse
// and equal algebraic residuals (the mismatch of the two k's). kDegenerate if the rotation entries of
// E_ci vanish (beta = 0).
int PoseFromCentralInfiniteEssential(const ReducedEssential& essential,
                                     std::vector<RelativePoseCandidate>* candidates, Status* status = nullptr);

// Dispatches on essential.camera_class (kCentralFinite or kCentralInfinite; anything else is
// kInvalidArgument).
int PoseFromCentralEssential(const ReducedEssential& essential, std::vector<RelativePoseCandidate>* candidates,
                             Status* status = nullptr);

}  // namespace ncsfm

#endif  // NCSFM_POSE_POSE_FROM_CENTRAL_ESSENTIAL_H_
