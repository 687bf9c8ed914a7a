#ifndef NCSFM_POSE_POSE_FROM_NONCENTRAL_ESSENTIAL_H_
#define NCSFM_POSE_POSE_FROM_NONCENTRAL_ESSENTIAL_H_

#include <vector>

#include <Eigen/Core>

#include "ncsfm/pose/relative_pose_candidate.h"
#include "ncsfm/solvers/reduced_essential.h"

namespace ncsfm {

// The metric relative pose cam2_from_cam1 (X2 = R X1 + t) from a non-central 6x6 essential matrix
// E_hat ~ lambda [[-[t]x R, R], [R, 0]] (EssentialNoncentral17pt), in the frames the matrix is for
// (MATH.md §4 recipe n):
//   S = (E_hat12 + E_hat21) / 2;  R = projSO3(sign(det S) S);  lambda = trace(R^T S) / 3 (the least-squares
//   scale of the R block, = sign(det S) mean(singular values of S) when projSO3 needs no reflection);
//   t = unskew(-(E_hat11 / lambda) R^T) (least squares over the 9 entries of E_hat11).
// There is exactly ONE candidate: lambda R appears linearly with det R = +1, so the sign of lambda is
// that of det S (the other sign would need an improper R). Its algebraic_residual is
// ||theta_hat - mu theta(R, t)|| / ||theta_hat|| at the best mu (theta as in EssentialNoncentral17pt).
// R and the full metric t are observable (MATH.md §5): unobservable = kObservableAll. Cheirality is
// not evaluated (num_in_front = num_tested = 0).
// Returns the number of candidates: 0 if the matrix is not 6x6, not finite, or its R block is singular.
int PoseFromNoncentralEssential(const ReducedEssential& essential, std::vector<RelativePoseCandidate>* candidates);

// Refines every candidate (in place) on the ALGEBRAIC error of the linear system it came from: minimises
// theta(R, t)^T M theta(R, t) / |theta(R, t)|^2 over (R, t) by Gauss-Newton (rotation updated as
// exp([w]x) R), where M = LinearEssentialDiagnostics::normal_matrix (LinearEssentialOptions::
// compute_normal_matrix) and theta(R, t) is the class's unknown vector (non-central, axial-finite or
// axial-infinite, from essential.camera_class). This is the constrained least-squares solution of the same
// linear system, i.e. of sum_i (L2i^T E(R, t) L1i)^2: it uses the E and R blocks together, with the
// data's own weighting, instead of reading R from the R blocks alone (MATH.md §4), and costs O(u^2) per
// iteration, independent of N. Candidates with an unobservable component (special poses) are left as
// they are (the cost is flat along that component). algebraic_residual is recomputed against
// essential.unknowns and the list re-sorted. Returns the number of candidates refined (0 if M does not
// match the class).
int RefineCandidatesOnAlgebraicError(const ReducedEssential& essential, const Eigen::MatrixXd& normal_matrix,
                                     std::vector<RelativePoseCandidate>* candidates);

namespace internal {
// ||theta_hat - mu theta|| / ||theta_hat|| at the best mu (theta_hat . theta / |theta|^2); 1 if theta = 0.
double AlgebraicResidual(const Eigen::VectorXd& theta_hat, const Eigen::VectorXd& theta);
}  // namespace internal

}  // namespace ncsfm

#endif  // NCSFM_POSE_POSE_FROM_NONCENTRAL_ESSENTIAL_H_
