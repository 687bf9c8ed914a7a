#ifndef NCSFM_SOLVERS_ESSENTIAL_XSLIT_INFINITE_10PT_H_
#define NCSFM_SOLVERS_ESSENTIAL_XSLIT_INFINITE_10PT_H_

#include <vector>

#include <Eigen/Core>

#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/solvers/reduced_essential.h"
#include "ncsfm/util/status.h"

namespace ncsfm {

// X-slit camera with one finite and one infinite slit (pushbroom), in its canonical frame (MATH.md §2,
// §6): slit A = the z axis, infinite slit (0, 0, 0, 0, cos th, sin th), i.e. every ray is ⟂ (0, cos th,
// sin th). So b3 = 0 and a3 = W a2 with W = -cot th (MATH.md §8 erratum 3: reduced coordinates
// (a1, a2, b1, b2), NOT Sturm's printed (a1, a3, b1, b2) with W = -tan th). The full ray is
//   L = M(W) (a1, a2, b1, b2),  M rows: e1, e2, (0, W, 0, 0), e3, e4, 0.
// W = 0 is the classic perpendicular pushbroom. W does not change under a shift along z or a scale of
// the frame; its sign flips when the frame is rotated by pi about z (and cannot be observed, MATH.md §5).

// W of view 1 and view 2, each in its own canonical frame.
struct XSlitFiniteInfiniteParameters {
  double w1 = 0.0;
  double w2 = 0.0;
};

// Distinct unknowns of E_xfi (MATH.md §3: 16 entries - 4 zeros - the repeated R11).
inline constexpr int kXSlitFiniteInfiniteNumUnknowns = 11;
using XSlitFiniteInfiniteUnknowns = Eigen::Matrix<double, kXSlitFiniteInfiniteNumUnknowns, 1>;

// (a1, a2, b1, b2) of a ray given in the canonical frame (no scaling applied).
Eigen::Vector4d XSlitFiniteInfiniteReducedRay(const PluckerLine& line);
// The 6x4 matrix M(W) above: L = M r for a ray of the camera.
Eigen::Matrix<double, 6, 4> XSlitFiniteInfiniteLift(double w);

// E_xfi = M(W2)^T [[e, r], [r, 0]] M(W1) for arbitrary 3x3 blocks e and r; linear in (e, r) and affine
// in each of W1, W2. With U_i = [e1, e2 + W_i e3] and P = [e1 e2]^T (MATH.md §2):
//   E_xfi = [[U2^T e U1, U2^T r P^T], [P r U1, 0]].
// With e = -[t]x R and r = R it is the reduced essential matrix of cam2_from_cam1 = (R, t).
Eigen::Matrix4d XSlitFiniteInfiniteEssentialFromBlocks(const Eigen::Matrix3d& e, const Eigen::Matrix3d& r,
                                                       const XSlitFiniteInfiniteParameters& parameters);
// The same for a pose cam2_from_cam1, X2 = R X1 + t (canonical frames of view 1 and view 2).
Eigen::Matrix4d XSlitFiniteInfiniteEssentialFromPose(const Rigid3d& cam2_from_cam1,
                                                     const XSlitFiniteInfiniteParameters& parameters);

// The 11 distinct unknowns, in the solver's order (1-based matrix indices):
//   theta(0..3)  = E(1,1), E(1,2), E(2,1), E(2,2)           (U2^T E U1),
//   theta(4..7)  = E(1,3), E(1,4), E(2,3), E(2,4)           (theta(4) = E(1,3) = E(3,1) = R11),
//   theta(8..10) = E(3,2), E(4,1), E(4,2);   E(3:4, 3:4) = 0.
// The two copies of R11 are averaged.
XSlitFiniteInfiniteUnknowns XSlitFiniteInfiniteUnknownsFromMatrix(const Eigen::Matrix4d& e);
Eigen::Matrix4d XSlitFiniteInfiniteMatrixFromUnknowns(const XSlitFiniteInfiniteUnknowns& theta);
// XSlitFiniteInfiniteUnknownsFromMatrix(XSlitFiniteInfiniteEssentialFromBlocks(e, r, parameters)) written out
// (equal to rounding; the pose extraction evaluates it for every start and step):
//   theta = (e11, e12 + W1 e13, e21 + W2 e31, e22 + W1 e23 + W2 (e32 + W1 e33),
//            r11, r12, r21 + W2 r31, r22 + W2 r32, r12 + W1 r13, r21, r22 + W1 r23).
XSlitFiniteInfiniteUnknowns XSlitFiniteInfiniteUnknownsFromBlocks(const Eigen::Matrix3d& e, const Eigen::Matrix3d& r,
                                                                 const XSlitFiniteInfiniteParameters& parameters);

// What the solver saw. On failure `status` says why and the other fields are filled as far as computed.
struct EssentialXSlitInfinite10ptDiagnostics {
  Status status;
  int num_correspondences = 0;
  int nullity = 0;                   // null-space dimension of the conditioned design matrix
  double null_singular_value = 0.0;  // smallest normalised singular value
  double next_singular_value = 0.0;  // second smallest (small: close to degenerate)
  // Conditioning, undone afterwards: view i's frame was shifted along z by shift_i (X -> X + shift_i e3),
  // then both frames were scaled by one common conditioning_scale.
  double shift1 = 0.0;
  double shift2 = 0.0;
  double conditioning_scale = 1.0;
  // Largest deviation of a ray (scaled to |a| = 1) from the canonical form: |b3|, plus |a3 - W a2| when
  // the parameters are known. Not used to reject data.
  double max_canonical_form_residual = 0.0;
};

// Sturm's linear essential matrix for x-slit cameras with a finite and an infinite slit (Sturm 2005,
// §4.3 and table 4, corrected per MATH.md §2 and §8): the 4x4 E_xfi with 11 distinct unknowns, found as
// the null vector of one linear equation L2r^T E_xfi L1r = 0 per correspondence.
//
// RAYS IN THE CANONICAL FRAMES of the two views (MATH.md §6). Minimal sample: 10 correspondences
// (MinimalCorrespondences(kXSlitFiniteInfinite)); more are solved in the least-squares sense (SVD of the
// design matrix up to 2000 correspondences, normal equations above). The estimate uses only
// (a1, a2, b1, b2), not W.
// `known_parameters`, if not null, are copied into the result for pose extraction and used for the
// canonical-form diagnostic; pass nullptr when W is unknown (the result then holds NaN for w1, w2;
// PoseFromXSlitEssential can then recover |W1|, |W2| only, MATH.md §5). y1, y2 are set to 0.
//
// Conditioning: rays are scaled to |a| = 1, each view's frame is shifted along z to centre the points
// where its rays cross slit A, both frames are scaled by one common factor, and each reduced ray is
// normalised. These moves keep the canonical form and W. The returned matrix is in the caller's frames
// (E = T2^T E' T1 with T_i the reduced-ray maps of the moves), scaled so that its unknowns have unit norm;
// its sign is arbitrary. Pose: cam2_from_cam1, X2 = R X1 + t; E = -[t]x R; Sturm lines b = a x p.
//
// Returns 1 solution, or 0 with a reason in diagnostics->status: non-finite input, a zero direction or
// mismatched sizes (kInvalidArgument), fewer than 10 correspondences (kUnderdetermined), a null space
// of dimension > 1 (kDegenerate: data of a more specific class). Never throws.
int EssentialXSlitInfinite10pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                               const XSlitFiniteInfiniteParameters* known_parameters,
                               std::vector<ReducedEssential>* solutions,
                               EssentialXSlitInfinite10ptDiagnostics* diagnostics = nullptr);

}  // namespace ncsfm

#endif  // NCSFM_SOLVERS_ESSENTIAL_XSLIT_INFINITE_10PT_H_
