#ifndef NCSFM_REFINE_POSE_COVARIANCE_H_
#define NCSFM_REFINE_POSE_COVARIANCE_H_

#include <vector>

#include <Eigen/Core>
#include <ceres/crs_matrix.h>

#include "ncsfm/classify/camera_class.h"
#include "ncsfm/geometry/rigid3.h"

namespace ncsfm {

// Covariance of a refined relative pose cam2_from_cam1 (X2 = R X1 + t), in the pose coordinates
//   [omega (3, rad); dt (3)],   R_true = Exp([omega]x) R_est,  t_true = t_est + dt,
// i.e. a LEFT rotation perturbation expressed in the view-2 frame, and the translation in view-2 units.
// Directions the data do not determine (the scale for central-finite cameras; beta, t3 and t_par for
// central-infinite ones, MATH.md §5; and any direction whose information is numerically zero) are NOT
// inverted: the covariance is zero along them and they are listed in unobservable_directions.
struct PoseCovariance {
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  // Rank of `covariance`: the number of observable pose degrees of freedom.
  int num_observable = 0;
  // 6 x (6 - num_observable), orthonormal columns spanning the null space of `covariance`.
  Eigen::MatrixXd unobservable_directions;
  // The noise level the covariance is scaled by (radians per tangent axis of each ray).
  double sigma_rad = 0.0;
};

// Information matrix J^T J of the pose-tangent parameters with the point blocks eliminated (Schur complement,
// i.e. the marginal information of the pose):
//   S = sum_i A_i^T A_i - A_i^T B_i (B_i^T B_i)^+ B_i^T A_i,
// where A_i (pose columns) and B_i (point i's point_size columns) are the rows of residual block i. The jacobian's
// columns are [pose tangent (pose_size); point 0 (point_size); point 1 (point_size); ...] and its rows residual block after
// residual block (residuals_per_block rows each), block i involving point i; num_points = 0 means a
// pose-only problem (S = J^T J). point_size: the number of columns of each point (3 for the homogeneous points of
// the gold standard; 2 for points confined to a plane, refine_planar_relative_pose.h, whose "pose" columns are then
// the pose and the plane). (B_i^T B_i)^+ drops the directions where B_i's singular values are below 1e-6
// of its largest (a point whose position the data do not fix carries no information on the pose). Computed as
// S = sum_i G_i^T G_i, G_i = N_i^T A_i, with N_i an orthonormal basis of the complement of range(B_i) found from
// B_i itself (QR or SVD): equal in exact arithmetic, positive semi-definite always, and exact to rounding also
// where B_i is huge (a point collapsed onto a ray origin), where forming B_i^T B_i is not.
// The cost is linear in the number of blocks.
// Returns false (and leaves *information untouched) if the layout does not match the matrix.
bool SchurComplementPoseInformation(const ceres::CRSMatrix& jacobian, int pose_size, int residuals_per_block,
                                    int num_points, Eigen::MatrixXd* information, int point_size = 3);

// First-order regression diagnostics of one correspondence of a refined problem (points eliminated):
//   leverage: h_i = tr(G_i S^+ G_i^T) in [0, 1], the share of the pose information that correspondence i
//     carries (sum over i = the number of observable pose DOF). h_i near 1: the pose direction it fixes is fixed
//     by it alone, so the others cannot check it.
//   deletion_chi2: rho_i^T (I - H_i)^-1 rho_i / sigma^2, H_i = G_i S^+ G_i^T, the squared residual of
//     correspondence i under the pose the OTHER correspondences give, divided by its predicted variance
//     (externally studentised residual, squared; ~ chi^2(dof) for an inlier whatever its leverage). A
//     mismatch that happens to fit the final pose (small rho_i) but alone pulls a weakly observed direction
//     (large h_i) has a small residual and a large deletion_chi2.
//   dof: the number of residuals the point does not absorb (1 for a gold-standard block whose point is fixed by
//     its two rays, 1 for a Sampson block); 0 if nothing is left to test.
// Here G_i = N_i^T A_i and rho_i = N_i^T r_i, with N_i an orthonormal basis of the complement of the range of
// B_i (all of R^m without points), A_i, B_i the pose and point columns of block i and r_i its residuals.
struct CorrespondenceInfluence {
  double leverage = 0.0;
  double deletion_chi2 = 0.0;
  int dof = 0;
  // Whether the others determine every pose direction this correspondence constrains (h_i < 1 - 1e-9);
  // deletion_chi2 is 0 when not.
  bool testable = false;
};

// The diagnostics above for every residual block, from the Jacobian and residuals of one evaluation (same
// layout as SchurComplementPoseInformation), the pose information S of that Jacobian, the motions the class
// cannot observe in the same pose coordinates (pose_size x u, e.g. UnobservablePoseDirections mapped to them;
// S^+ is taken on their orthogonal complement V: V (V^T S V)^+ V^T, so that the numerically tiny information
// along an exact symmetry is never inverted) and the noise level sigma (radians). V^T S V is inverted on its
// eigenvalues above min_reciprocal_condition_number times the largest. Returns false if the layout does not
// match, residuals or unobservable have the wrong size, or sigma <= 0.
bool ComputeCorrespondenceInfluences(const ceres::CRSMatrix& jacobian, const std::vector<double>& residuals,
                                     int pose_size, int residuals_per_block, int num_points,
                                     const Eigen::MatrixXd& information, const Eigen::MatrixXd& unobservable,
                                     double sigma_rad, double min_reciprocal_condition_number,
                                     std::vector<CorrespondenceInfluence>* influences);

// P(chi^2(dof) > x), the upper tail of the chi-square distribution with dof >= 1 degrees of freedom (closed form
// for integer dof); 1 for x <= 0.
double ChiSquareSurvival(double x, int dof);
// P(F(d1, d2) > f), the upper tail of Fisher's F distribution with d1, d2 >= 1 degrees of freedom (Eigen's
// regularized incomplete beta: I_{d2 / (d2 + d1 f)}(d2 / 2, d1 / 2)); 1 for f <= 0.
double FSurvival(double f, int d1, int d2);

// The pose motions two views of the class cannot observe (MATH.md §5), as orthonormal columns in the pose
// coordinates above, at the pose cam2_from_cam1 (frames as the rays are given):
//   central-finite: the scale, (0, b / |b|) with b = R c1 + t - c2 the baseline (c_i: centre of view i);
//   central-infinite (d_i: the common ray direction of view i): beta, (n_perp, 0); t3, (0, d2); t_par, (0, n_par),
//     with n_par = unit((I - d2 d2^T) R d1) and n_perp = d2 x n_par (beta changes R by a rotation about n_perp);
//   x-slit finite + infinite (pushbroom; d_i: the unit normal n_i of the plane view i's ray directions are
//     parallel to): none, except at a pose that brings the two planes into coincidence, R n1 = +-n2 (within
//     kPushbroomCoincidentPlanesRad; XSlitInfinitePlanesCoincide). There every ray of both views is parallel to
//     one plane, two such rays meet iff they are at the same height along n2, and each correspondence only
//     says n2 . t = h2 - h1: the rotation about n2, (n2, 0), and the translation in the plane, (0, u), (0, v)
//     (u, v an orthonormal basis of n2's complement), are lost (like the axial-infinite camera with the same
//     infinite axis, MATH.md §5). Gold-standard refinement of data near that pose can slide into it with |t|
//     growing without bound, every correspondence fitted ever better (points far away): these directions
//     then say that the translation found there is not determined;
//   other classes: none (6 x 0).
// Each is an exact first-order null motion of the noiseless problem. (For cf and ci the data fix the other
// components in every frame: MATH.md's t_perp, defined in canonical frames, is a function of alpha, gamma and
// t . n_perp in any other.)
Eigen::MatrixXd UnobservablePoseDirections(CameraClass camera_class, const Rigid3d& cam2_from_cam1,
                                           const Eigen::Vector3d& c1, const Eigen::Vector3d& c2,
                                           const Eigen::Vector3d& d1, const Eigen::Vector3d& d2);

// Pushbroom (x-slit finite + infinite): whether R n1 = +-n2 within kPushbroomCoincidentPlanesRad, n_i the normal
// of the plane of view i's ray directions (see UnobservablePoseDirections).
inline constexpr double kPushbroomCoincidentPlanesRad = 1e-4;
bool XSlitInfinitePlanesCoincide(const Rigid3d& cam2_from_cam1, const Eigen::Vector3d& n1, const Eigen::Vector3d& n2);
// The angle (radians, in [0, pi/2]) between the plane of view 1's ray directions moved into view 2 and view 2's:
// the angle between R n1 and +-n2 (0 at R n1 = +-n2).
double XSlitInfinitePlanesAngle(const Rigid3d& cam2_from_cam1, const Eigen::Vector3d& n1, const Eigen::Vector3d& n2);

// The covariance from the 6 x 6 pose information S (in the pose coordinates above, points eliminated) and the
// unobservable motions U (6 x u, orthonormal, e.g. UnobservablePoseDirections):
//   covariance = sigma^2 V (V^T S V)^+ V^T,  V an orthonormal basis of the complement of U,
// i.e. the inverse of the information restricted to the observable directions, zero along U (where S is zero
// for an exact symmetry such as the central scale, this is the Moore-Penrose pseudo-inverse of S). Eigenvalues
// of V^T S V below min_reciprocal_condition_number times the largest are not inverted either: their
// directions join unobservable_directions. Returns false if S is not finite or has no positive eigenvalue.
bool PoseCovarianceFromInformation(const Eigen::Matrix<double, 6, 6>& information, const Eigen::MatrixXd& unobservable,
                                   double sigma_rad, double min_reciprocal_condition_number,
                                   PoseCovariance* covariance);

}  // namespace ncsfm

#endif  // NCSFM_REFINE_POSE_COVARIANCE_H_
