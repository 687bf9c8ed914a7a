#ifndef NCSFM_SOLVERS_ESSENTIAL_NONCENTRAL_17PT_H_
#define NCSFM_SOLVERS_ESSENTIAL_NONCENTRAL_17PT_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/classify/camera_class.h"
#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/solvers/reduced_essential.h"
#include "ncsfm/util/status.h"

namespace ncsfm {

// Options of the linear essential-matrix solvers of the non-central family: EssentialNoncentral17pt,
// EssentialAxial16pt and EssentialAxialInfinite11pt.
struct LinearEssentialOptions {
  // Move and scale the two views' frames before building the linear system (each solver's header says
  // how); the returned matrix is always for the caller's frames. Off: rays are only normalised (|a| = 1).
  bool condition_data = true;
  // Below this many correspondences the null space comes from a Householder QR of the N x u design
  // matrix (the accuracy of an SVD: errors ~eps sigma_max / sigma_2); from it on, from the normal matrix
  // A^T A, accumulated in blocks (memory O(u^2), errors ~eps (sigma_max / sigma_2)^2). Measured
  // (tests/solvers, bench/): at the minimal count sigma_2 / sigma_max goes down to ~1e-5 and the normal
  // equations give rotation errors up to 1.3e-6 deg on exact data (QR: 5e-11 deg); from 2x the minimal
  // count on both give < 1e-9 deg. QR costs 2 N u^2 against N u^2: at N = 64 it is ~25% slower, at
  // N = 100 ~40%. So QR up to 63 correspondences (RANSAC samples, small sets), normal equations above.
  int min_correspondences_for_normal_equations = 64;
  // A normalised singular value (divided by the largest one) below the tolerance of the path used
  // counts as zero. The SVD path resolves singular values down to ~1e-15; squaring A in the normal
  // equations puts the floor at ~sqrt(eps) = 1.5e-8 (measured up to 6e-8 on exactly degenerate data).
  double svd_nullity_tolerance = 1e-10;
  double normal_equations_nullity_tolerance = 1e-6;
  // The rays of each view span a linear subspace of (reduced) Plücker space. A smallest normalised
  // singular value of the N x k matrix of a view's (conditioned, reduced) lines below this means that
  // the rays lie in a linear complex, i.e. belong to a more special class (an axial rig fed to the 6x6
  // solver, ...). This is exact even with noise, which the system's nullity is not: see the .cc.
  double ray_space_tolerance = 1e-6;
  // The solvers find the null vector and the two smallest singular values by inverse iteration on a
  // triangular factor (QR of the design matrix, or Cholesky of the normal matrix), and fall back to the
  // full SVD / eigen-decomposition of null_space.h only when the null space may be 2-D or larger. Set
  // this to always run the full decomposition (diagnostics->singular_values then has every value).
  bool full_spectrum = false;
  // Also return the normal matrix of the linear system in the caller's frames
  // (LinearEssentialDiagnostics::normal_matrix), for RefineCandidatesOnAlgebraicError. Costs ~u^3.
  bool compute_normal_matrix = false;

  bool IsValid(std::string* error) const;
};

// What a linear solver saw. Filled on success and on failure.
struct LinearEssentialDiagnostics {
  // kOk, or why no solution was returned: kInvalidArgument (sizes differ, non-finite coordinates, a
  // zero direction, bad options), kUnderdetermined (fewer than the minimal count), kDegenerate.
  Status status;
  CameraClass camera_class = CameraClass::kNonCentral;
  int num_unknowns = 0;
  int num_correspondences = 0;
  // Number of normalised singular values of the conditioned design matrix below the tolerance of the
  // path used; -1 if the system was not solved (invalid or under-determined input). 1 for exact data of
  // the class, 0 with noise; > 1 means a degenerate configuration (MATH.md §3 table for sub-class data).
  int nullity = -1;
  // Normalised singular values of the conditioned design matrix, ascending: the two smallest after the
  // fast solve, all num_unknowns after a full decomposition (degenerate data, options.full_spectrum).
  Eigen::VectorXd singular_values;
  bool used_normal_equations = false;
  // Smallest normalised singular value of each view's (conditioned, reduced) line matrix, and the
  // number of singular values of that matrix above ray_space_tolerance (6 for generic non-central rays,
  // 5 for axial rays in the 6x6 solver or generic rays in the 5x5 ones; less for sub-class data).
  double ray_space_singular_value1 = 0.0;
  double ray_space_singular_value2 = 0.0;
  int ray_space_rank1 = 0;
  int ray_space_rank2 = 0;
  // Special relative poses at which the problem itself loses part of the pose (MATH.md §5). The axial
  // solvers recognise them (nullity exactly 2 and the null space is the known family) and return the
  // member whose unobservable components are zero instead of failing.
  enum class SpecialPose { kNone, kCoincidentAxes, kSameInfiniteAxis };
  SpecialPose special_pose = SpecialPose::kNone;
  // If options.compute_normal_matrix: the u x u matrix M (caller's frames, the solver's theta order) with
  // theta^T M theta = sum over correspondences of (L2^T E(theta) L1)^2 for the |a| = 1 normalised rays,
  // up to a positive factor. Empty otherwise.
  Eigen::MatrixXd normal_matrix;
  // Conditioning that was applied (view i: L -> (a, s (b + m_i x a)) with |a| = 1, i.e. the frame
  // X -> s (X - m_i)).
  Eigen::Vector3d conditioning_shift1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d conditioning_shift2 = Eigen::Vector3d::Zero();
  double conditioning_scale = 1.0;
};

// Linear generalised essential matrix of a NON-CENTRAL camera (Sturm 2005 §3, eq. 3 and table 4; MATH.md
// §2-§3) from N >= 17 Plücker ray correspondences: L2^T E_n L1 = 0 with E_n = [[E, R], [R, 0]],
// E = -[t]x R for the pose cam2_from_cam1 (X2 = R X1 + t; lines in Sturm's convention b = a x p, see
// geometry/generalized_essential.h). rays1 are in view 1's local frame, rays2 in view 2's (any frames;
// a rig's frame is the natural one). Only the 18 distinct unknowns are estimated,
//   theta = (E11, E12, ..., E33, R11, R12, ..., R33)   (row-major, EssentialNoncentralUnknowns),
// one row per correspondence; theta is the (least-squares, |theta| = 1) null vector, for N = 17 the
// exact one. The sign of theta is fixed so that its largest-magnitude entry is positive; pose/
// recovers scale and sign (PoseFromNoncentralEssential).
//
// Conditioning (condition_data): every line is scaled to |a| = 1, each view's frame is moved to the
// point m_i closest to all its rays (least squares; e.g. the rig's centre) and both are scaled by the
// common s that makes the RMS distance of the lines from the new origins 1: L -> (a, s (b + m_i x a)), a
// line map A_i. The result is mapped back exactly: E_n = A2^T E_cond A1 / s (the block structure is kept).
//
// DEGENERACIES (0 solutions, status kDegenerate, diagnostics->nullity = measured nullity): data of any
// special class: axial (nullity 2, finite axis; 7, infinite axis), x-slit (5; 8 with an infinite slit),
// central (10; 14 at infinity), GLC bilinear / pencil (5): use the class's own solver. Noise breaks the
// nullity of the true solution but not the structural one, so noisy sub-class data are also caught by
// the ray-space test (diagnostics->ray_space_rank < 6). N < 17: kUnderdetermined. Non-finite input or
// a zero direction: kInvalidArgument. Never throws.
//
// Cost O(N): a QR factorisation of the N x 18 design matrix below
// options.min_correspondences_for_normal_equations, accumulated normal equations from there on, then
// inverse iteration (see LinearEssentialOptions::full_spectrum). Returns the number of solutions (0 or 1).
int EssentialNoncentral17pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                            std::vector<ReducedEssential>* solutions);
int EssentialNoncentral17pt(const std::vector<PluckerLine>& rays1, const std::vector<PluckerLine>& rays2,
                            const LinearEssentialOptions& options, std::vector<ReducedEssential>* solutions,
                            LinearEssentialDiagnostics* diagnostics = nullptr);

// theta(R, t) of the 6x6 system in the solver's order (not normalised).
Eigen::VectorXd EssentialNoncentralUnknowns(const Rigid3d& cam2_from_cam1);
// [[E, R], [R, 0]] from theta (any scale).
Matrix6d EssentialNoncentralMatrixFromUnknowns(const Eigen::VectorXd& theta);
// theta read off a 6x6 matrix of this form (the two R blocks are averaged).
Eigen::VectorXd EssentialNoncentralUnknownsFromMatrix(const Eigen::MatrixXd& e_n);

namespace internal {

// The shared engine of the three linear solvers above (not API; used by essential_axial_16pt.cc and
// essential_axial_infinite_11pt.cc). A class is described by how its unknowns sit in the full 6x6
// matrix, which Plücker coordinates form its reduced lines and which frame moves it allows.
struct LinearEssentialSpec {
  CameraClass camera_class = CameraClass::kNonCentral;
  int num_unknowns = 18;
  // Reduced line coordinates: indices into (a1, a2, a3, b1, b2, b3), in order.
  int reduced_size = 6;
  int reduced_indices[6] = {0, 1, 2, 3, 4, 5};
  // Unknown k is entry (row, col) of the 6x6 matrix E_n; R entries appear at (r, c + 3) and (r + 3, c).
  // kind 0: E entry (r, c); kind 1: R entry (r, c) (both places).
  struct Unknown {
    int kind;
    int r, c;
  };
  Unknown unknowns[18];
  // Translation allowed by the canonical frame when conditioning: any (non-central, axial-infinite) or
  // along the z axis only (axial-finite).
  bool shift_along_z_only = false;
  // For the axial classes: recognise the special pose family in a 2-D null space (MATH.md §5). Given an
  // orthonormal basis (u x 2) of the null space mapped to the caller's frames, returns true and the
  // member with the unobservable components zero if the space is the family.
  bool (*special_pose)(const Eigen::MatrixXd& basis, Eigen::VectorXd* theta) = nullptr;
  LinearEssentialDiagnostics::SpecialPose special_pose_kind = LinearEssentialDiagnostics::SpecialPose::kNone;
};

int SolveLinearEssential(const LinearEssentialSpec& spec, const std::vector<PluckerLine>& rays1,
                         const std::vector<PluckerLine>& rays2, const LinearEssentialOptions& options,
                         std::vector<ReducedEssential>* solutions, LinearEssentialDiagnostics* diagnostics);

// theta <-> the full 6x6 matrix (entries of the class's unknowns only; others zero).
Matrix6d EmbedUnknowns(const LinearEssentialSpec& spec, const Eigen::VectorXd& theta);
Eigen::VectorXd ExtractUnknowns(const LinearEssentialSpec& spec, const Matrix6d& e_n);
// The reduced k x k matrix (rows / cols reduced_indices of e_n).
Eigen::MatrixXd ReducedMatrix(const LinearEssentialSpec& spec, const Matrix6d& e_n);
// The inverse of ReducedMatrix: the k x k matrix put back at its rows / cols of a zero 6x6 matrix.
Matrix6d EmbedReducedMatrix(const LinearEssentialSpec& spec, const Eigen::MatrixXd& reduced);

}  // namespace internal
}  // namespace ncsfm

#endif  // NCSFM_SOLVERS_ESSENTIAL_NONCENTRAL_17PT_H_
