#ifndef NCSFM_SOLVERS_ESSENTIAL_AXIAL_16PT_H_
#define NCSFM_SOLVERS_ESSENTIAL_AXIAL_16PT_H_

#include <vector>

#include <Eigen/Core>

#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/solvers/essential_noncentral_17pt.h"
#include "ncsfm/solvers/reduced_essential.h"

namespace ncsfm {

// Linear reduced essential matrix of an AXIAL camera with a FINITE axis (Sturm 2005 §4.1 and table 4;
// MATH.md §2-§3) from N >= 16 ray correspondences. RAYS IN THE AXIAL CANONICAL FRAME of each view: the
// axis is the z axis, so every ray has b3 = 0 (classify/canonical_frame.h; the solver ignores b3).
// Reduced lines (a1, a2, a3, b1, b2); L2r^T E_af L1r = 0 with E_af = E_n rows/cols 1:5 =
// [[E, R(:, 1:2)], [R(1:2, :), 0]], E = -[t]x R for cam2_from_cam1 (X2 = R X1 + t) in those frames.
// The 17 distinct unknowns (R11, R12, R21, R22 appear twice, R33 not at all) are
//   theta = (E11, ..., E33, R11, R12, R13, R21, R22, R23, R31, R32)   (EssentialAxialUnknowns),
// sign fixed so that the largest-magnitude entry is positive. R and the full metric t are observable
// (MATH.md §5), including the translation along the axis, except at the special pose below.
//
// Conditioning: lines scaled to |a| = 1; each view's frame shifted along its axis to the weighted mean
// height m_i at which its rays meet the axis, then both scaled by the common s that makes the RMS line
// distance from the new origins 1 (X -> s (X - m_i e3): moves that keep the axis on z). Mapped back
// exactly: E_af = (A2^T E_cond A1 / s) restricted to rows/cols 1:5, A_i = [[I, 0], [s [m_i e3]x, s I]].
//
// SPECIAL POSE (MATH.md §5): coincident axes (motion = rotation about the axis, possibly flipping it,
// plus a shift along it): nullity 2, the shift along the axis is unobservable. Recognised when the 2-D
// null space contains a member with E = 0 and R e3 = ±e3; that member (t = 0 in the caller's frames)
// is returned with diagnostics->special_pose = kCoincidentAxes and next_singular_value ~ 0.
// DEGENERACIES (0 solutions, kDegenerate, measured nullity in diagnostics): any other nullity > 1,
// e.g. data of a sub-class (x-slit ff 4, x-slit fi 7, central 9; MATH.md §3) or rays of a view spanning
// fewer than 5 dimensions. N < 16: kUnderdetermined. Non-finite input: kInvalidArgument.
// Cost O(N) (see LinearEssentialOptions). Returns the number of solutions (0 or 1).
int EssentialAxial16pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                       std::vector<ReducedEssential>* solutions);
int EssentialAxial16pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                       const LinearEssentialOptions& options, std::vector<ReducedEssential>* solutions,
                       LinearEssentialDiagnostics* diagnostics = nullptr);

// theta(R, t) of the axial system in the solver's order (not normalised); pose in the canonical frames.
Eigen::VectorXd EssentialAxialUnknowns(const Rigid3d& cam2_from_cam1);
// The 5x5 E_af from theta (any scale).
Eigen::MatrixXd EssentialAxialMatrixFromUnknowns(const Eigen::VectorXd& theta);
// theta read off a 5x5 matrix of this form (entries shared by two blocks are averaged).
Eigen::VectorXd EssentialAxialUnknownsFromMatrix(const Eigen::MatrixXd& reduced);

}  // namespace ncsfm

#endif  // NCSFM_SOLVERS_ESSENTIAL_AXIAL_16PT_H_
