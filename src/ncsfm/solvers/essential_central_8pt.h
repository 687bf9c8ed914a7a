#ifndef NCSFM_SOLVERS_ESSENTIAL_CENTRAL_8PT_H_
#define NCSFM_SOLVERS_ESSENTIAL_CENTRAL_8PT_H_

#include <vector>

#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/solvers/reduced_essential.h"
#include "ncsfm/util/status.h"

namespace ncsfm {

// Linear essential matrix of a CENTRAL camera with a FINITE centre from >= 8 ray pairs: the classic
// eight-point algorithm (Longuet-Higgins 1981, Hartley 1997) on ray directions, which is Sturm 2005's
// E_cf = E (MATH.md §2). 9 unknowns, minimal sample 8 (MATH.md §3).
//
// Frames: rays1 / rays2 are Sturm lines in the CANONICAL frames of views 1 and 2 (MATH.md §6: the
// centre at the origin, b = 0), so the reduced coordinates are the directions a. Only the directions
// are read; the moments are ignored. Directions need not be unit and may point either way along the
// line (the constraint is bilinear, so orientation does not matter here; it matters for cheirality).
//
// Output: at most one ReducedEssential (camera_class kCentralFinite) whose 3x3 `matrix` satisfies
//   a2^T matrix a1 = 0,   matrix ∝ E = -[t]x R  (up to scale and sign)   for cam2_from_cam1: X2 = R X1 + t.
// `unknowns` is `matrix` in row-major order (E11, E12, ..., E33), unit norm. The matrix IS projected onto
// the essential manifold (two equal singular values, one zero: the Frobenius-nearest essential matrix)
// after the conditioning has been undone. The projection leaves the singular vectors, hence the pose
// candidates of PoseFromCentralFiniteEssential, unchanged; it makes `matrix` a valid essential matrix for
// epipolar / Sampson errors. null_singular_value / next_singular_value are the two smallest normalised
// singular values of the conditioned design matrix (before projection).
//
// Conditioning (the Hartley normalisation, adapted to directions): the directions of each view are
// unit-normalised and then whitened, a' = C^{-1/2} a with C = mean(a a^T) (eigenvalues clamped from below
// at 1e-8 of the largest). For an image-like bundle (directions clustered about one axis) this is the
// Hartley transform up to a rotation: the axis becomes e3 and the transverse spread is scaled to match
// it, so the 9 columns of the design matrix have comparable size. For a bundle spread over the sphere
// (omnidirectional) C ≈ I/3 and it changes nothing. The transform is linear on directions and is undone
// exactly: E = T2^T E' T1.
//
// Returns the number of solutions written (0 or 1); *solutions is cleared first. With 0 solutions,
// *status (if given) says why; on success it is Ok:
//   kInvalidArgument  rays1.size() != rays2.size(), a non-finite coordinate, or a zero direction;
//   kUnderdetermined  fewer than 8 correspondences;
//   kDegenerate       the design matrix has a null space of dimension > 1 (normalised singular values
//                     below 1e-10), in particular
//                       - no translation (pure rotation: a2 ∝ R a1 for one rotation R; then E = 0 and
//                         every [v]x R fits, nullity 3) — the message starts with "no translation"
//                         (this diagnosis assumes rays oriented towards the scene);
//                       - all points on one plane (a2 ∝ H a1: nullity >= 3), or too few distinct rays.
// Degeneracy is detected only when it is exact to that tolerance: with noisy data a near-pure rotation
// gives nullity 1 and next_singular_value close to null_singular_value (gap ~ 1; in the tests, at 1e-3 rad
// noise and N = 100, at most 1.3 against at least 59 with translation); callers should treat a small gap as
// "translation not determined". (The rotation candidate of such an E is still close to the true rotation,
// 0.04 deg in those tests; only t is arbitrary.)
// The sample size is checked at run time (not DCHECKed): a short sample is an ordinary failure here.
// Other degeneracies of the 8-point method (points on a critical quadric through both centres) show as
// a small next_singular_value.
int EssentialCentral8pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                        std::vector<ReducedEssential>* solutions, Status* status = nullptr);

}  // namespace ncsfm

#endif  // NCSFM_SOLVERS_ESSENTIAL_CENTRAL_8PT_H_
