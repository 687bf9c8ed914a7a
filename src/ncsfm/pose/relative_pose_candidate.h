#ifndef NCSFM_POSE_RELATIVE_POSE_CANDIDATE_H_
#define NCSFM_POSE_RELATIVE_POSE_CANDIDATE_H_

#include <string>

#include "ncsfm/geometry/rigid3.h"

namespace ncsfm {

// Bit flags for pose components that two views of a class cannot observe (MATH.md §5). A component
// flagged here is set to a documented neutral value (0, or unit norm), never reported as measured.
enum UnobservableComponent : unsigned {
  kObservableAll = 0,
  kTranslationScale = 1u << 0,             // central-finite: only the direction of t (|t| = 1 returned)
  // axial, coincident axes: shift along the axis (0 from the solvers; the two-view entry points and RANSAC
  // replace it by a shift that puts the most points in front, pose/axis_shift.h)
  kTranslationAlongAxis = 1u << 1,
  kRotationAboutInfiniteAxis = 1u << 2,    // axial-infinite, same infinite axis; central-infinite: beta
  kTranslationTransverse = 1u << 3,        // axial-infinite same axis: t2, t3; central-infinite: t3, t_par
  kRotationTwofold = 1u << 4,              // x-slit with W = 0 (perpendicular pushbroom): R vs R Rz(pi)
};

// One pose hypothesis extracted from a reduced essential matrix, in the frames the rays were given in.
struct RelativePoseCandidate {
  Rigid3d cam2_from_cam1;           // X2 = R X1 + t
  // || theta_hat - lambda theta(R, t, ...) || / || theta_hat || after the best scale lambda (MATH.md §4).
  double algebraic_residual = 0.0;
  // Number of correspondences (of those given to cheirality) whose scene point lies along +d of both
  // rays, and how many were tested; 0 / 0 if cheirality was not evaluated.
  int num_in_front = 0;
  int num_tested = 0;
  unsigned unobservable = kObservableAll;  // UnobservableComponent flags
  // x-slit parameters recovered from E (when the solver ran with them unknown).
  double w1 = 0.0, y1 = 0.0, w2 = 0.0, y2 = 0.0;
};

}  // namespace ncsfm

#endif  // NCSFM_POSE_RELATIVE_POSE_CANDIDATE_H_
