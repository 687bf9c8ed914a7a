#ifndef NCSFM_SOLVERS_CENTRAL_RELATIVE_POSE_5PT_H_
#define NCSFM_SOLVERS_CENTRAL_RELATIVE_POSE_5PT_H_

#include <string>
#include <vector>

#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/util/status.h"

namespace ncsfm {

// Minimal relative pose of a CENTRAL camera with a FINITE centre from 5 ray pairs: the five-point
// essential-matrix solvers of Nistér 2004 or Stewénius, Engels and Nistér 2006, as implemented by OpenGV
// (opengv::relative_pose::fivept_nister / fivept_stewenius), on the ray directions.
//
// Frames: lines1 / lines2 in the CANONICAL frames of views 1 and 2 (MATH.md §6: the centre at the
// origin, b = 0); only the directions a are read (their sign does not matter here; it matters for
// cheirality). Every essential matrix E (a2^T E a1 = 0, E ∝ -[t]x R) is decomposed by SVD into all four
// pose candidates cam2_from_cam1 (X2 = R X1 + t): R in {U W V^T, U W^T V^T}, t = ±u3 with |t| = 1 (only
// the direction of t is observable, MATH.md §5). No cheirality is applied: that is the caller's job.
//
// With more than 5 correspondences the first 5 give the essential matrices and the candidates are
// ordered by the RMS epipolar residual |a2^T E a1| (unit directions) over all of them, best first.
//
// Returns Ok with *cam2_from_cam1 (cleared first) holding 4 candidates per real essential matrix, or:
//   kInvalidArgument  sizes differ, a non-finite coordinate or a zero direction;
//   kUnderdetermined  fewer than 5 correspondences;
//   kDegenerate       two of the five directions coincide in both views (the sample has 4 equations);
//   kNoSolution       the five-point solver returned no real essential matrix.
enum class FivePointMethod { kNister, kStewenius };

struct CentralRelativePose5ptOptions {
  // Measured in tests/solvers/central_relative_pose_5pt_test.cc (200 noiseless samples, R up to 180 deg):
  // closest-candidate rotation error median / max 9e-16 / 0.17 rad for OpenGV's fivept_nister (a few
  // samples come out wrong) against 9e-15 / 3e-11 rad for fivept_stewenius, hence the default.
  FivePointMethod method = FivePointMethod::kStewenius;
};

Status CentralRelativePose5pt(const CentralRelativePose5ptOptions& options, const std::vector<PluckerLine>& lines1,
                              const std::vector<PluckerLine>& lines2, std::vector<Rigid3d>* cam2_from_cam1);

}  // namespace ncsfm

#endif  // NCSFM_SOLVERS_CENTRAL_RELATIVE_POSE_5PT_H_
