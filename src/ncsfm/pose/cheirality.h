#ifndef NCSFM_POSE_CHEIRALITY_H_
#define NCSFM_POSE_CHEIRALITY_H_

#include <vector>

#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/pose/relative_pose_candidate.h"

namespace ncsfm {

// Cheirality with oriented rays: a pose cam2_from_cam1 (X2 = R X1 + t) is consistent with a
// correspondence if the midpoint triangulation of ray 1 (moved into frame 2) and ray 2 lies along +d
// of both rays. Rays are given in the frames the pose refers to (view 1's and view 2's local frames).
struct CheiralityOptions {
  // At most this many correspondences are tested, evenly spaced over the input (0: all).
  int max_tested = 200;
  // Rays closer to parallel than this (sine of the angle) are skipped: they carry no depth.
  double parallel_tol = 1e-9;
};

// Fills num_in_front and num_tested of every candidate.
void EvaluateCheirality(const std::vector<Ray>& rays1, const std::vector<Ray>& rays2,
                        const CheiralityOptions& options, std::vector<RelativePoseCandidate>* candidates);

struct CandidateRankingOptions {
  // Candidates whose algebraic residual exceeds max(relative * best, best + absolute) are dropped
  // before cheirality decides: a branch that does not fit E is not a pose, whatever its depths say.
  double residual_relative = 10.0;
  double residual_absolute = 1e-3;
};

// Orders candidates best first: first by residual gate (see options), then most points in front,
// then smallest algebraic residual. Candidates failing the residual gate are removed. Returns the
// number kept (>= 1 if the input was non-empty).
int RankCandidates(const CandidateRankingOptions& options, std::vector<RelativePoseCandidate>* candidates);

}  // namespace ncsfm

#endif  // NCSFM_POSE_CHEIRALITY_H_
