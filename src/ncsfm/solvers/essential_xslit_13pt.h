#ifndef NCSFM_SOLVERS_ESSENTIAL_XSLIT_13PT_H_
#define NCSFM_SOLVERS_ESSENTIAL_XSLIT_13PT_H_

#include <vector>

#include <Eigen/Core>

#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/solvers/reduced_essential.h"
#include "ncsfm/util/status.h"

namespace ncsfm {

// X-slit camera with two finite slits (crossed-slit), in its canonical frame (MATH.md §2, §6):
//   slit A = the z axis, slit B = the line through (0, Y, 0) along (X, 0, Z), Y > 0, X != 0.
// Every ray meets both slits, so b3 = 0 and b1 = W a1 - Y a3 with W = Y Z / X (MATH.md §8 errata 1-2;
// NOT Y / X). The reduced coordinates of a ray are (a1, a2, a3, b2), and the full ray is
//   L = M(W, Y) (a1, a2, a3, b2),  M rows: e1, e2, e3, (W, 0, -Y, 0), e4, 0.
//
// Under a global scale of the frame by s (X -> s X) a ray (a, b) becomes (a, s b): Y and W both scale
// by s (W = Y Z / X with the direction (X, 0, Z) unchanged). The sign of W is intrinsic (MATH.md §6).

// (W, Y) of view 1 and view 2, each in its own canonical frame.
struct XSlitFiniteFiniteParameters {
  double w1 = 0.0;
  double y1 = 1.0;
  double w2 = 0.0;
  double y2 = 1.0;
};

// Distinct unknowns of E_xff (MATH.md §3: 16 entries - the zero (4,4) - the repeated R22).
inline constexpr int kXSlitFiniteFiniteNumUnknowns = 14;
using XSlitFiniteFiniteUnknowns = Eigen::Matrix<double, kXSlitFiniteFiniteNumUnknowns, 1>;

// (a1, a2, a3, b2) of a ray given in the canonical frame (no scaling applied).
Eigen::Vector4d XSlitFiniteFiniteReducedRay(const PluckerLine& line);
// The 6x4 matrix M(W, Y) above: L = M r for a ray of the camera.
Eigen::Matrix<double, 6, 4> XSlitFiniteFiniteLift(double w, double y);

// E_xff = M(W2, Y2)^T [[e, r], [r, 0]] M(W1, Y1) for arbitrary 3x3 blocks e and r. It is linear in
// (e, r) and affine in each of W1, Y1, W2, Y2. With e = E = -[t]x R and r = R it is the reduced
// essential matrix of cam2_from_cam1 = (R, t) (X2 = R X1 + t): L2r^T E_xff L1r = 0. Explicitly
//   top-left 3x3 = E + R(:,1) (W1, 0, -Y1) + (W2, 0, -Y2)^T R(1,:),  column 4 = (R(:,2); 0),
//   row 4 = (R(2,:), 0)   (MATH.md §2).
Eigen::Matrix4d XSlitFiniteFiniteEssentialFromBlocks(const Eigen::Matrix3d& e, const Eigen::Matrix3d& r,
                                                     const XSlitFiniteFiniteParameters& parameters);
// The same for a pose cam2_from_cam1 (frames: the canonical frames of view 1 and view 2).
Eigen::Matrix4d XSlitFiniteFiniteEssentialFromPose(const Rigid3d& cam2_from_cam1,
                                                   const XSlitFiniteFiniteParameters& parameters);

// The 14 distinct unknowns, in the solver's order:
//   theta(0..8)   = E(1:3, 1:3) row-major,
//   theta(9..11)  = E(1:3, 4) (theta(10) = E(2,4) = E(4,2) = R22),
//   theta(12..13) = E(4, 1), E(4, 3)      (1-based matrix indices; E(4,4) = 0).
// The two copies of R22 are averaged.
XSlitFiniteFiniteUnknowns XSlitFiniteFiniteUnknownsFromMatrix(const Eigen::Matrix4d& e);
Eigen::Matrix4d XSlitFiniteFiniteMatrixFromUnknowns(const XSlitFiniteFiniteUnknowns& theta);

// What the solver saw. On failure `status` says why and the other fields are filled as far as computed.
struct EssentialXSlit13ptDiagnostics {
  Status status;
  int num_correspondences = 0;
  // Null-space dimension of the conditioned design matrix (normalised singular values below tolerance).
  int nullity = 0;
  double null_singular_value = 0.0;  // smallest normalised singular value (residual of the fit)
  double next_singular_value = 0.0;  // second smallest (small: close to degenerate)
  // Conditioning: the frames were scaled by this s (b2 -> s b2) before solving, undone afterwards.
  double conditioning_scale = 1.0;
  // Largest deviation of a ray (scaled to |a| = 1) from the canonical form: |b3|, plus
  // |b1 - W a1 + Y a3| when the parameters are known. Not used to reject data.
  double max_canonical_form_residual = 0.0;
};

// Sturm's linear essential matrix for x-slit cameras with two finite slits (Sturm 2005, §4.3 and
// table 4, corrected per MATH.md §2 and §8): the 4x4 E_xff with 14 distinct unknowns, found as the null
// vector of one linear equation L2r^T E_xff L1r = 0 per correspondence.
//
// RAYS IN THE CANONICAL FRAMES of the two views (rays1 in view 1's, rays2 in view 2's, MATH.md §6).
// Minimal sample: 13 correspondences (MinimalCorrespondences(kXSlitFiniteFinite)); more are solved in the
// least-squares sense (SVD of the design matrix up to 2000 correspondences, normal equations above).
// The estimate needs only the reduced coordinates: it does NOT use W, Y. `known_parameters`, if not
// null, are copied into the result for pose extraction (calibrated W, Y) and used for the canonical-form
// diagnostic; pass nullptr when W, Y are unknown (the result then holds NaN for them and
// PoseFromXSlitEssential must estimate them from E).
//
// Conditioning: rays are scaled to |a| = 1, both frames are scaled by one common s (so that b2 has the
// spread of the directions; one s for both views keeps the shared R22 shared), and each reduced ray is
// normalised. The returned matrix is in the caller's frames (the scale undone, E = D E' D with
// D = diag(1, 1, 1, s)), scaled so that its unknowns have unit norm; its sign is arbitrary.
// Pose: cam2_from_cam1, X2 = R X1 + t; E = -[t]x R; Sturm lines b = a x p.
//
// Returns the number of solutions written to *solutions (cleared first): 1, or 0 with a reason in
// diagnostics->status when the input has a non-finite value or a zero direction or mismatched sizes
// (kInvalidArgument), fewer than 13 correspondences (kUnderdetermined), or a null space of dimension
// > 1 (kDegenerate). DEGENERATE for data of a more specific class (central, axial, the two slits of
// another x-slit camera...): use the most specific solver (MATH.md §3). Never throws.
int EssentialXSlit13pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                       const XSlitFiniteFiniteParameters* known_parameters,
                       std::vector<ReducedEssential>* solutions,
                       EssentialXSlit13ptDiagnostics* diagnostics = nullptr);

}  // namespace ncsfm

#endif  // NCSFM_SOLVERS_ESSENTIAL_XSLIT_13PT_H_
