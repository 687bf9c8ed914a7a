#ifndef NCSFM_SOLVERS_ESSENTIAL_CENTRAL_INFINITE_4PT_H_
#define NCSFM_SOLVERS_ESSENTIAL_CENTRAL_INFINITE_4PT_H_

#include <vector>

#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/solvers/reduced_essential.h"
#include "ncsfm/util/status.h"

namespace ncsfm {

// Linear essential matrix of a CENTRAL camera with its centre AT INFINITY (orthographic: all rays
// parallel) from >= 4 ray pairs (Sturm 2005, table 4; MATH.md §2-§3). 5 unknowns, minimal sample 4,
// linear least squares beyond 4.
//
// Frames: rays1 / rays2 are Sturm lines (b = a x p) in the CANONICAL frames of views 1 and 2 (MATH.md §6):
// every ray along ±e3, i.e. the centre is the point at infinity (0,0,1,0). The reduced coordinates of a
// ray are (a3, b1, b2) (a1 = a2 = b3 = 0); for a ray through (x, y, .) along s e3 (s = ±1 after
// normalisation) they are s (1, -y, x).
//
// Output: at most one ReducedEssential (camera_class kCentralInfinite) with a 3x3 `matrix`
//   E_ci = E_n rows/cols 3:5 = [[t2 R13 - t1 R23, R31, R32], [R13, 0, 0], [R23, 0, 0]]   (up to scale and sign)
// for cam2_from_cam1 (X2 = R X1 + t), satisfying (a3, b1, b2)_2 E_ci (a3, b1, b2)_1^T = 0. `unknowns` are the
// five free entries (E11, E12, E13, E21, E31) ∝ (t2 R13 - t1 R23, R31, R32, R13, R23), unit norm; the
// lower-right 2x2 block of `matrix` is exactly zero. null_singular_value / next_singular_value are the
// two smallest normalised singular values of the conditioned 5-column design matrix.
//
// Conditioning (Hartley-style, legitimate for the orthographic class): each view's frame is shifted in
// x, y to the centroid of its ray positions and scaled so that the RMS distance from it is sqrt(2). Both
// keep every ray along ±e3, act linearly on (a3, b1, b2) as T = [[1,0,0],[s cy, s, 0],[-s cx, 0, s]], and
// keep the zero block of E_ci; they are undone exactly, E_ci = T2^T E' T1. Directions are scaled to |a| = 1
// first, so every correspondence has the same weight.
//
// Returns the number of solutions written (0 or 1); *solutions is cleared first. With 0 solutions,
// *status (if given) says why; on success it is Ok:
//   kInvalidArgument  rays1.size() != rays2.size(), a non-finite coordinate, a zero direction, or a ray
//                     that is not along ±e3 (|(a1, a2)| > 1e-6 |a|: not in the canonical frame);
//   kUnderdetermined  fewer than 4 correspondences;
//   kDegenerate       the design matrix has a null space of dimension > 1 (normalised singular values
//                     below 1e-10), in particular
//                       - rotation about the viewing direction only (beta = 0 in R = Rz(α) Ry(β) Rz(γ),
//                         pure translation included): the two images differ by a 2D rigid motion,
//                         E_ci = 0 and the nullity is 2 — the message starts with "rotation about the
//                         viewing direction only";
//                       - collinear or repeated ray positions.
// As for the 8-point solver, only exact (noise-free) degeneracy is detected; near it, expect a small gap
// between next_singular_value and null_singular_value. The sample size is checked at run time (not DCHECKed).
int EssentialCentralInfinite4pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                                std::vector<ReducedEssential>* solutions, Status* status = nullptr);

}  // namespace ncsfm

#endif  // NCSFM_SOLVERS_ESSENTIAL_CENTRAL_INFINITE_4PT_H_
