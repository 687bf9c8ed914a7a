#ifndef NCSFM_SOLVERS_ESSENTIAL_AXIAL_INFINITE_11PT_H_
#define NCSFM_SOLVERS_ESSENTIAL_AXIAL_INFINITE_11PT_H_

#include <vector>

#include <Eigen/Core>

#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/solvers/essential_noncentral_17pt.h"
#include "ncsfm/solvers/reduced_essential.h"

namespace ncsfm {

// Linear reduced essential matrix of an AXIAL camera with an INFINITE axis (all rays perpendicular to
// one direction; Sturm 2005 §4.1 and table 4; MATH.md §2-§3) from N >= 11 ray correspondences. RAYS IN
// THE CANONICAL FRAME of each view: the axis is the line at infinity (0,0,0,1,0,0), i.e. every ray has
// a1 = 0 (classify/canonical_frame.h; the solver ignores a1). Reduced lines (a2, a3, b1, b2, b3);
// L2r^T E_ai L1r = 0 with E_ai = E_n rows/cols 2:6 = [[E(2:3, 2:3), R(2:3, :)], [R(:, 2:3), 0]],
// E = -[t]x R for cam2_from_cam1 (X2 = R X1 + t) in those frames. The 12 distinct unknowns
// (R22, R23, R32, R33 appear twice, R11 not at all) are
//   theta = (E22, E23, E32, E33, R12, R13, R21, R22, R23, R31, R32, R33)   (EssentialAxialInfiniteUnknowns),
// sign fixed so that the largest-magnitude entry is positive. R and the full metric t are observable
// (MATH.md §5) except at the special pose below; t needs R12 or R13 != 0 (MATH.md §4 ai).
//
// Conditioning: lines scaled to |a| = 1; each view's frame moved to the point m_i closest to all its
// rays (least squares; any translation keeps a1 = 0), then both scaled by the common s that makes the
// RMS line distance from the new origins 1. Mapped back exactly: E_ai = (A2^T E_cond A1 / s)
// restricted to rows/cols 2:6, A_i = [[I, 0], [s [m_i]x, s I]].
//
// SPECIAL POSE (MATH.md §5): the same infinite axis in both views (R e1 = ±e1, which includes pure
// translation): nullity 2; only t1 is observable, the rotation angle about e1, t2 and t3 are lost.
// Recognised when every member of the 2-D null space has R12 = R13 = R21 = R31 = 0; the member with
// R23 = R32 = 0 (rotation angle about e1 zero, modulo the sign branch) is returned with
// diagnostics->special_pose = kSameInfiniteAxis and next_singular_value ~ 0.
// DEGENERACIES (0 solutions, kDegenerate, measured nullity in diagnostics): any other nullity > 1, or
// rays of a view spanning fewer than 5 dimensions (data of a sub-class). N < 11: kUnderdetermined.
// Non-finite input: kInvalidArgument. Cost O(N). Returns the number of solutions (0 or 1).
int EssentialAxialInfinite11pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                               std::vector<ReducedEssential>* solutions);
int EssentialAxialInfinite11pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                               const LinearEssentialOptions& options, std::vector<ReducedEssential>* solutions,
                               LinearEssentialDiagnostics* diagnostics = nullptr);

// theta(R, t) of the axial-infinite system in the solver's order (not normalised).
Eigen::VectorXd EssentialAxialInfiniteUnknowns(const Rigid3d& cam2_from_cam1);
// The 5x5 E_ai from theta (any scale).
Eigen::MatrixXd EssentialAxialInfiniteMatrixFromUnknowns(const Eigen::VectorXd& theta);
// theta read off a 5x5 matrix of this form (entries shared by two blocks are averaged).
Eigen::VectorXd EssentialAxialInfiniteUnknownsFromMatrix(const Eigen::MatrixXd& reduced);

}  // namespace ncsfm

#endif  // NCSFM_SOLVERS_ESSENTIAL_AXIAL_INFINITE_11PT_H_
