#ifndef NCSFM_SOLVERS_GENERALIZED_RELATIVE_POSE_6PT_H_
#define NCSFM_SOLVERS_GENERALIZED_RELATIVE_POSE_6PT_H_

#include <string>
#include <vector>

#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/util/status.h"

namespace ncsfm {

// Generalised relative pose from 6 (minimal) or more Plücker ray pairs of a NON-CENTRAL camera: the
// problem of Stewénius, Nistér, Oskarsson and Åström 2005 (64 complex solutions), solved NUMERICALLY.
//
// Pose convention: every solution is cam2_from_cam1, X2 = R X1 + t, with lines1 in view 1's frame and
// lines2 in view 2's frame, Sturm lines (b = a x p). Each correspondence gives one equation
// (generalized_essential.h, E = -[t]x R):
//   L2^T [[E, R], [R, 0]] L1 = -t . (R a1 x a2) + a2 . R b1 + b2 . R a1 = 0,
// i.e. a row m(R) of the N x 4 system M(R) [t; 1] = 0, linear in t for fixed R.
//
// Method (variable projection): for a rotation R, t(R) is the least-squares solution of M(R) [t; 1] = 0,
// and the residual rho(R) = M(R) [t(R); 1] vanishes exactly at the solutions. Levenberg-Marquardt on R
// (multiplicative updates R <- exp([w]x) R, so no chart singularity at any angle, 180 deg included;
// Kaufman's Jacobian of the projected residual) runs from a deterministic set of start rotations: the
// rotation that best aligns the ray directions (exact for distant points), then `num_start_sets` copies
// of the 24-rotation octahedral group, each turned by a fixed offset. Converged points are polished by
// Gauss-Newton on (R, t) jointly (Newton on the square 6 x 6 system when N = 6) and deduplicated.
//
// ALL REAL SOLUTIONS ARE NOT GUARANTEED: the solver returns the real roots reachable from its starts.
// On noiseless random problems (tests/solvers/generalized_relative_pose_6pt_test.cc: rotations up to
// 180 deg, random rigs, x-slits, pushbrooms, axial cameras, random rays; ~10-17 real roots each) the true
// pose was among the returned solutions in 87% of the problems with the default options (74% axial to
// 100% axial-infinite). Real roots cluster: of descents started 1 deg from the true rotation of rigs,
// 8% ended on another root about 1 deg away; such basins are small and easy to miss. OpenGV's algebraic
// sixpt found 95% of the same rigs. More starts trade time for coverage (noiseless, five families,
// 300 problems, CPU): num_start_sets 1 / 4 / 8 / 16 / 24 / 32 -> 72 / 87 / 93 / 97 / 98 / 98.7% at
// 0.25 / 1.2 / 2.2 / 4.1 / 6.1 / 8.0 ms. Cost (CPU, bench/minimal_solvers_benchmark.cc, rigs): about 12 us
// per start, 1.1-1.3 ms with the defaults (OpenGV's sixpt: 1.6 ms); 16 us from the direction-aligning
// start alone (num_start_sets = 0, max_iterations = 15; RANSAC uses 10 since 2026-12-24), which reaches the
// true root in ~38% of rigs.
// (Those times predate the fixed-size polish, the cached start sets and the Jacobian-on-acceptance of
// 2026-12; under valgrind --tool=callgrind the same benchmarks then took 29% (defaults) and 32% (RANSAC
// start) less CPU, with unchanged roots: the found fractions above are the same to the problem. Then the
// written-out 3 x 3 LDL^T and the QR-first isolation test of 2026-12-20 took the instruction count of
// bench/minimal_solvers_benchmark.cc's BM_Ransac50 (whole LoMsac::Estimate, callgrind) on axial-finite,
// axial-infinite, x-slit, x-slit-finite-infinite and non-central down by 30, 31, 29, 32 and 30%, with
// the same samples drawn and the same successes; the polish that stops once its Newton step is below
// 1e-10 (1 + |t|) and hands its Jacobian to the isolation test took another 4-5% off (axial-infinite,
// x-slit-finite-infinite). 2026-12-24: the variable-projection kernels work on N x 3 blocks a column at a time
// (structure of arrays, vectorised): -7.9% instructions of a robust-matrix pushbroom run, the same matrix cells.)
//
// N = 6: the solutions are the isolated roots (max |row residual| <= root_tolerance); a root where the
// 6 x 6 Jacobian is singular (a curve of solutions, e.g. rays all through one point) is not returned.
// N > 6: least squares of the same algebraic residual; the distinct converged local minima are returned,
// lowest cost first (with exact data the true pose has cost 0 and comes first).
//
// Returns Ok with *solutions (cleared first) holding at least one pose, or, with *solutions empty:
//   kInvalidArgument  sizes differ, a non-finite coordinate, a zero direction (line at infinity), options;
//   kUnderdetermined  fewer than 6 correspondences;
//   kDegenerate       two correspondences are the same pair of lines (the sample carries 5 equations), or
//                     every ray of a view passes through one point (central data: the scale of t is not
//                     observable, use the central solver), or only non-isolated roots were found;
//   kNoSolution       no start converged to a root.
// Lines are normalised internally (|a| = 1); they need not be unit.
struct GeneralizedRelativePose6ptOptions {
  // Starts: the rotation aligning the ray directions (Procrustes; exact for distant points), then
  // num_start_sets x 24 fixed rotations (0: the direction-aligning start alone, for RANSAC).
  int num_start_sets = 4;
  // false: no direction-aligning start. For axial-infinite and x-slit-finite-infinite cameras, whose
  // directions lie in planes, that rotation keeps the planes fixed and its descent reached the true pose
  // (rotation < 10 deg) in 0 of 1,600 clean RANSAC samples each (N = 100, 50% outliers, 1 px, the
  // problems of BM_Ransac50), against 4-11% for each of the best-screened fixed starts (measured then, with the
  // screening by initial cost since removed: it chose no better than chance, ransac/relative_pose_estimator.h).
  bool direction_aligning_start = true;
  int max_iterations = 40;        // Levenberg-Marquardt iterations per start
  double root_tolerance = 1e-8;   // max |row residual| / (1 + |t|) of an accepted minimal-case root

  bool IsValid(std::string* error) const;
};

Status GeneralizedRelativePose6pt(const GeneralizedRelativePose6ptOptions& options,
                                  const std::vector<PluckerLine>& lines1, const std::vector<PluckerLine>& lines2,
                                  std::vector<Rigid3d>* solutions);

// The same solver descending from the caller's start rotations (each a cam2_from_cam1 rotation, e.g. a prior
// from an IMU, or RANSAC's randomised starts, ransac/relative_pose_estimator.h) instead of the options'
// start sets: options.max_iterations and root_tolerance apply, num_start_sets and direction_aligning_start
// are ignored. Returns kInvalidArgument, besides the cases above, if `starts` is empty or a start is not a
// rotation (non-finite, |R^T R - I| > 1e-6 or det R < 0).
Status GeneralizedRelativePose6ptFromStarts(const GeneralizedRelativePose6ptOptions& options,
                                            const std::vector<PluckerLine>& lines1,
                                            const std::vector<PluckerLine>& lines2,
                                            const std::vector<Eigen::Matrix3d>& starts,
                                            std::vector<Rigid3d>* solutions);

namespace internal {
// The deterministic start rotations: 24 per set (set 0 is the octahedral group itself).
std::vector<Eigen::Matrix3d> GeneralizedRelativePose6ptStarts(int num_start_sets);
}  // namespace internal

}  // namespace ncsfm

#endif  // NCSFM_SOLVERS_GENERALIZED_RELATIVE_POSE_6PT_H_
