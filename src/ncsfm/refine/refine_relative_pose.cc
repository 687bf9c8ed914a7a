#include "ncsfm/refine/refine_relative_pose.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include <Eigen/Eigenvalues>
#include <ceres/loss_function.h>
#include <ceres/ordered_groups.h>
#include <ceres/problem.h>
#include <ceres/product_manifold.h>
#include <ceres/solver.h>
#include <ceres/sphere_manifold.h>
#include <glog/logging.h>

#include "ncsfm/geometry/skew.h"
#include "ncsfm/geometry/triangulation.h"
#include "ncsfm/pose/relative_pose_candidate.h"
#include "ncsfm/refine/cost_functions.h"
#include "ncsfm/refine/manifolds.h"
#include "ncsfm/refine/refine_input.h"
#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace {

using Clock = std::chrono::steady_clock;

// Central-infinite: largest angle (rad) of a ray from its view's mean direction.
constexpr double kCentralInfiniteMaxSpreadRad = 1e-2;
// Central-infinite: smallest beta = angle(R d1, d2) (rad) the orthographic manifold accepts.
constexpr double kMinOrthographicBetaRad = 1e-6;

double Seconds(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

// The common direction of parallel rays: the normalised mean of the unit directions. Fails if some ray
// deviates from it by more than max_spread_rad (the rays are not those of an orthographic camera).
bool CommonDirection(const std::vector<Ray>& rays, double max_spread_rad, Eigen::Vector3d* direction) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Ray& r : rays) sum += r.direction.normalized();
  if (!(sum.norm() > 0.0)) return false;
  const Eigen::Vector3d d = sum.normalized();
  for (const Ray& r : rays) {
    if (AngleBetweenVectors(d, r.direction) > max_spread_rad) return false;
  }
  *direction = d;
  return true;
}

// The unit normal of the plane the rays' directions are closest to (least squares: the eigenvector of the
// smallest eigenvalue of sum d d^T over the unit directions); zero if there are no rays.
Eigen::Vector3d DirectionPlaneNormal(const std::vector<Ray>& rays) {
  if (rays.empty()) return Eigen::Vector3d::Zero();
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Ray& r : rays) {
    const Eigen::Vector3d d = r.direction.normalized();
    scatter += d * d.transpose();
  }
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(0);
}

unsigned UnobservableFlags(CameraClass camera_class) {
  switch (camera_class) {
    case CameraClass::kCentralFinite: return kTranslationScale;
    case CameraClass::kCentralInfinite: return kRotationAboutInfiniteAxis | kTranslationTransverse;
    default: return kObservableAll;
  }
}

bool IsSchurSolver(ceres::LinearSolverType type) {
  return type == ceres::DENSE_SCHUR || type == ceres::SPARSE_SCHUR || type == ceres::ITERATIVE_SCHUR;
}

// Initial scene points in the view-1 frame, homogeneous with the scale of GoldStandardAngularError:
// h = (X, L) / |(X, L)| (X = L x / w). Where the midpoint of ray 1 and ray 2 (moved into frame 1 by the initial
// pose) lies in front of both rays, X is that midpoint. Otherwise (parallel rays, or a midpoint behind a ray,
// as happens for rays of small parallax under a wrong pose or for outliers; the angle vector is singular at
// pi and the cost descends very slowly from there) the point starts at infinity along the bisector of the two
// directions, h = (unit(d1 + R^T d2), 0): both angles are then half the angle between the directions.
// *scale receives L, the median distance of the midpoints from their ray-1 origins (1 if there are none).
std::vector<Eigen::Vector4d> InitialPoints(const std::vector<Ray>& rays1, const std::vector<Ray>& rays2,
                                           const Rigid3d& cam2_from_cam1, double* scale) {
  const Rigid3d cam1_from_cam2 = cam2_from_cam1.Inverse();
  const size_t n = rays1.size();
  std::vector<Eigen::Vector4d> points(n);
  std::vector<Eigen::Vector3d> midpoints(n);
  std::vector<char> ok(n, 0);
  std::vector<double> depths;
  for (size_t i = 0; i < n; ++i) {
    TwoRayTriangulation tri;
    if (TriangulateMidpoint(rays1[i], rays2[i].Transformed(cam1_from_cam2), &tri) && tri.point.allFinite() &&
        tri.in_front()) {
      midpoints[i] = tri.point;
      ok[i] = 1;
      depths.push_back((tri.point - rays1[i].origin).norm());
    }
  }
  double l = 1.0;
  if (!depths.empty()) {
    std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
    if (depths[depths.size() / 2] > 0.0) l = depths[depths.size() / 2];
  }
  for (size_t i = 0; i < n; ++i) {
    if (ok[i]) {
      points[i] << midpoints[i], l;
    } else {
      const Eigen::Vector3d bisector =
          rays1[i].direction.normalized() + cam1_from_cam2.rotation * rays2[i].direction.normalized();
      const Eigen::Vector3d w = bisector.norm() > 1e-9 ? bisector.normalized() : rays1[i].direction.normalized();
      points[i] << w, 0.0;
    }
    points[i].normalize();
  }
  *scale = l;
  return points;
}

ceres::LossFunction* MakeLoss(const RefineOptions& options) {
  switch (options.loss) {
    case RobustLossType::kHuber: return new ceres::HuberLoss(options.loss_scale_rad);
    case RobustLossType::kCauchy: return new ceres::CauchyLoss(options.loss_scale_rad);
    case RobustLossType::kNone: break;
  }
  return nullptr;
}

}  // namespace

ceres::LinearSolverType DefaultGoldStandardLinearSolver() {
  return ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ||
                 ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::EIGEN_SPARSE)
             ? ceres::SPARSE_SCHUR
             : ceres::DENSE_SCHUR;
}

bool RefineOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (mode != RefineMode::kGoldStandard && mode != RefineMode::kSampson) return fail("unknown mode");
  if (loss != RobustLossType::kNone && loss != RobustLossType::kHuber && loss != RobustLossType::kCauchy) {
    return fail("unknown robust loss");
  }
  if (loss != RobustLossType::kNone && !(loss_scale_rad > 0.0 && std::isfinite(loss_scale_rad))) {
    return fail("loss_scale_rad must be positive and finite");
  }
  if (max_num_iterations < 0) return fail("max_num_iterations must be >= 0");
  if (!(function_tolerance >= 0.0) || !(gradient_tolerance >= 0.0) || !(parameter_tolerance >= 0.0)) {
    return fail("tolerances must be >= 0");
  }
  if (num_threads < 1) return fail("num_threads must be >= 1");
  if ((linear_solver_type == ceres::SPARSE_SCHUR || linear_solver_type == ceres::SPARSE_NORMAL_CHOLESKY) &&
      DefaultGoldStandardLinearSolver() != ceres::SPARSE_SCHUR) {
    return fail("the sparse linear solvers need a sparse linear algebra library, and this Ceres has none");
  }
  if (!(noise_sigma_rad >= 0.0) || !std::isfinite(noise_sigma_rad)) return fail("noise_sigma_rad must be >= 0");
  if (!(deletion_test_alpha >= 0.0 && deletion_test_alpha < 1.0)) return fail("deletion_test_alpha must be in [0, 1)");
  if (max_num_rejections < 0) return fail("max_num_rejections must be >= 0");
  if (!(min_reciprocal_condition_number > 0.0 && min_reciprocal_condition_number < 1.0)) {
    return fail("min_reciprocal_condition_number must be in (0, 1)");
  }
  return true;
}

namespace {

// Everything but the data checks of RefineRelativePose: returns kInvalidArgument or kUnderdetermined.
Status ValidateInput(const RefineOptions& options, const std::vector<Ray>& rays1, const std::vector<Ray>& rays2,
                     CameraClass camera_class, const Rigid3d& initial) {
  std::string error;
  if (!options.IsValid(&error)) return Status(StatusCode::kInvalidArgument, "RefineOptions: " + error);
  const Status status = internal::ValidateRefineData(rays1, rays2, initial);
  if (!status.ok()) return status;
  const int k = PoseTangentSize(camera_class);
  if (static_cast<int>(rays1.size()) < k) {
    return Status(StatusCode::kUnderdetermined, std::to_string(rays1.size()) + " correspondences for the " +
                                                    std::to_string(k) + " pose degrees of freedom of a " +
                                                    CameraClassName(camera_class) + " camera");
  }
  return Status::Ok();
}

// The frames the problem is solved in, and the class geometry the manifolds need.
// Central-finite: frames centred on each view's centre c_i (the least-squares intersection of its rays),
// X'_i = X_i - c_i, so that t' = R c1 + t - c2 is the baseline and SphereManifold<3> on t' fixes exactly the
// unobservable scale. (On t itself, |t| = const is not the scale gauge when a centre is off the frame origin: it
// meets the family of equally good poses t = s b - R c1 + c2 twice, and the refinement was seen to converge to
// the wrong one.) Translating a frame moves origins and points together, so the angles are unchanged.
// Other classes: c_i = 0. Central-infinite: d_i, the common ray direction of view i.
struct WorkingFrames {
  Eigen::Vector3d c1 = Eigen::Vector3d::Zero(), c2 = Eigen::Vector3d::Zero();
  // Central-infinite: the common ray direction of each view; x-slit finite + infinite: the normal of the plane
  // of its ray directions (UnobservablePoseDirections).
  Eigen::Vector3d d1 = Eigen::Vector3d::UnitZ(), d2 = Eigen::Vector3d::UnitZ();
  std::vector<Ray> rays1, rays2;
  Rigid3d initial;  // X'2 = R X'1 + t',  t' = R c1 + t - c2
};

Status MakeWorkingFrames(const std::vector<Ray>& rays1, const std::vector<Ray>& rays2, CameraClass camera_class,
                         const Rigid3d& initial, WorkingFrames* frames) {
  WorkingFrames& f = *frames;
  if (camera_class == CameraClass::kCentralFinite) {
    MultiRayTriangulation centre;
    if (!TriangulateRays(rays1, &centre)) {
      return Status(StatusCode::kDegenerate, "central-finite: the rays of view 1 do not define a centre");
    }
    f.c1 = centre.point;
    if (!TriangulateRays(rays2, &centre)) {
      return Status(StatusCode::kDegenerate, "central-finite: the rays of view 2 do not define a centre");
    }
    f.c2 = centre.point;
  }
  f.rays1 = rays1;
  f.rays2 = rays2;
  for (Ray& r : f.rays1) r.origin -= f.c1;
  for (Ray& r : f.rays2) r.origin -= f.c2;
  f.initial = Rigid3d(initial.rotation, initial.rotation * f.c1 + initial.translation - f.c2);
  if (camera_class == CameraClass::kCentralFinite && !(f.initial.translation.norm() > 0.0)) {
    return Status(StatusCode::kInvalidArgument,
                  "central-finite: the initial baseline R c1 + t - c2 is zero (its norm fixes the unobservable scale)");
  }
  if (camera_class == CameraClass::kXSlitFiniteInfinite) {
    f.d1 = DirectionPlaneNormal(rays1);
    f.d2 = DirectionPlaneNormal(rays2);
  }
  if (camera_class == CameraClass::kCentralInfinite) {
    if (!CommonDirection(rays1, kCentralInfiniteMaxSpreadRad, &f.d1) ||
        !CommonDirection(rays2, kCentralInfiniteMaxSpreadRad, &f.d2)) {
      return Status(StatusCode::kInvalidArgument, "central-infinite: the rays of a view are not parallel");
    }
    const double beta = AngleBetweenVectors(initial.rotation * f.d1, f.d2);
    if (beta < kMinOrthographicBetaRad || beta > M_PI - kMinOrthographicBetaRad) {
      return Status(StatusCode::kDegenerate,
                    "central-infinite: R d1 is parallel to d2 (beta = 0): the two views do not determine the pose");
    }
  }
  return Status::Ok();
}

// Pushbroom (x-slit finite + infinite): stops the solver once R n1 = +-n2 (XSlitInfinitePlanesCoincide, in the
// working frames). There the rotation about n2 and the translation across it are undetermined (the result
// reports them so), and the gold-standard cost can keep falling towards |t| -> inf along that valley: iterating
// on only moves |t| (robust preset, pushbroom N = 1000, 0% outliers, trial 2: 2 s of three 100-iteration rounds
// to |t| 460 for 0.75).
class CoincidentPlanesStop : public ceres::IterationCallback {
 public:
  CoincidentPlanesStop(const double* pose, const Eigen::Vector3d& n1, const Eigen::Vector3d& n2)
      : pose_(pose), n1_(n1), n2_(n2) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& /*summary*/) override {
    const Eigen::Matrix3d r = Eigen::Map<const Eigen::Quaterniond>(pose_).normalized().toRotationMatrix();
    if (XSlitInfinitePlanesCoincide(Rigid3d(r, Eigen::Vector3d::Zero()), n1_, n2_)) {
      stopped_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool stopped() const { return stopped_; }

 private:
  const double* pose_;
  Eigen::Vector3d n1_, n2_;
  bool stopped_ = false;
};

ceres::Solver::Options SolverOptions(const RefineOptions& options, bool gold, double* pose,
                                     const std::vector<double*>& points) {
  ceres::Solver::Options solver_options = internal::BasicSolverOptions(options);
  if (!gold) {
    solver_options.linear_solver_type = ceres::DENSE_QR;
    return solver_options;
  }
  solver_options.linear_solver_type = options.linear_solver_type;
  if (IsSchurSolver(options.linear_solver_type)) {
    auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
    for (double* h : points) ordering->AddElementToGroup(h, 0);
    ordering->AddElementToGroup(pose, 1);
    solver_options.linear_solver_ordering = ordering;
    if (options.linear_solver_type == ceres::ITERATIVE_SCHUR) solver_options.preconditioner_type = ceres::SCHUR_JACOBI;
  }
  return solver_options;
}

// One Ceres problem over the correspondences in `active` (indices into the working-frame rays), sharing the
// pose block and the points with the caller, who keeps them between rounds of the deletion test.
struct RefinementProblem {
  ceres::Problem problem;
  std::vector<int> active;
  // Sampson: residual_blocks[k] is correspondence active[k]. Gold standard: residual_blocks[2k] and [2k + 1] are
  // the view-1 and view-2 halves of correspondence active[k] (cost_functions.h), so the rows of an evaluated
  // Jacobian are those of GoldStandardAngularError, 4 per correspondence.
  std::vector<ceres::ResidualBlockId> residual_blocks;
  std::vector<double*> point_blocks;                    // empty for kSampson
};

void BuildProblem(const RefineOptions& options, CameraClass camera_class, const WorkingFrames& frames,
                  double point_scale, const std::vector<int>& active, double* pose,
                  std::vector<Eigen::Vector4d>* points,
                  RefinementProblem* p) {
  const bool gold = options.mode == RefineMode::kGoldStandard;
  p->active = active;
  p->problem.AddParameterBlock(pose, kPoseBlockSize, CreatePoseManifold(camera_class, frames.d1, frames.d2).release());
  ceres::LossFunction* loss = MakeLoss(options);  // shared by all blocks; the problem deletes it once
  // One manifold for all points (Problem::SetManifold allows sharing; the problem deletes it once).
  ceres::Manifold* point_manifold = gold && !active.empty() ? new ceres::SphereManifold<4> : nullptr;
  p->residual_blocks.reserve((gold ? 2 : 1) * active.size());
  for (int i : active) {
    if (gold) {
      double* h = (*points)[i].data();
      p->residual_blocks.push_back(
          p->problem.AddResidualBlock(new GoldStandardView1AngularError(frames.rays1[i], point_scale), loss, h));
      p->residual_blocks.push_back(p->problem.AddResidualBlock(
          new GoldStandardView2AngularError(frames.rays2[i], point_scale), loss, pose, h));
      p->problem.SetManifold(h, point_manifold);
      p->point_blocks.push_back(h);
    } else {
      p->residual_blocks.push_back(
          p->problem.AddResidualBlock(SampsonAngularError::Create(frames.rays1[i], frames.rays2[i]), loss, pose));
    }
  }
}

// The Jacobian and residuals of the solved problem with respect to the unconstrained 6-DOF pose (tangent: half
// rotation vector on the left, then t') and the points, the loss applied, and the pose information S with the
// points eliminated (in those coordinates). Changes the pose manifold of the problem: it cannot be solved again.
bool EvaluateFullPoseJacobian(const RefineOptions& options, double* pose, RefinementProblem* p,
                              ceres::CRSMatrix* jacobian, std::vector<double>* residuals,
                              Eigen::MatrixXd* information) {
  p->problem.SetManifold(pose,
                         new ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>);
  ceres::Problem::EvaluateOptions eval;
  eval.residual_blocks = p->residual_blocks;
  eval.parameter_blocks.push_back(pose);
  for (double* h : p->point_blocks) eval.parameter_blocks.push_back(h);
  eval.apply_loss_function = true;
  eval.num_threads = options.num_threads;
  const int num_points = static_cast<int>(p->point_blocks.size());
  const bool gold = num_points > 0;
  return p->problem.Evaluate(eval, nullptr, residuals, nullptr, jacobian) &&
         SchurComplementPoseInformation(*jacobian, 6, gold ? 4 : 1, num_points, information);
}

// The noise level of RefineOptions::noise_sigma_rad: given, or sqrt(2 cost / (N - k)); 0 if neither.
double NoiseSigma(const RefineOptions& options, CameraClass camera_class, int num_correspondences, double final_cost) {
  if (options.noise_sigma_rad > 0.0) return options.noise_sigma_rad;
  const int redundancy = num_correspondences - PoseTangentSize(camera_class);
  return redundancy > 0 ? std::sqrt(2.0 * final_cost / redundancy) : 0.0;
}

// The linear map from the pose coordinates of pose_covariance.h, [omega; dt] (original frames), to those of the
// evaluated Jacobian, [delta; dt'] (half rotation vector, working-frame translation): delta = omega / 2 and,
// from t' = t + R c1 - c2, dt' = dt - [R c1]x omega.
Eigen::Matrix<double, 6, 6> JacobianCoordinatesFromPose(const Rigid3d& cam2_from_cam1, const Eigen::Vector3d& c1) {
  Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Identity();
  m.topLeftCorner<3, 3>() *= 0.5;
  m.bottomLeftCorner<3, 3>() = -Skew(cam2_from_cam1.rotation * c1);
  return m;
}

// The position in p.active of the correspondence the deletion test sets aside, or -1.
int WorstDeletionResidual(const RefineOptions& options, CameraClass camera_class, const WorkingFrames& frames,
                          const double* pose, const ceres::CRSMatrix& jacobian, const std::vector<double>& residuals,
                          const Eigen::MatrixXd& information, double sigma, const RefinementProblem& p) {
  const bool gold = !p.point_blocks.empty();
  // The class's unobservable motions, from [omega; dt] (original frames) to the Jacobian's [delta; dt'].
  const Eigen::Matrix3d r = Eigen::Map<const Eigen::Quaterniond>(pose).normalized().toRotationMatrix();
  const Rigid3d cam2_from_cam1(r, Eigen::Map<const Eigen::Vector3d>(pose + 4) - r * frames.c1 + frames.c2);
  const Eigen::MatrixXd unobservable =
      JacobianCoordinatesFromPose(cam2_from_cam1, frames.c1) *
      UnobservablePoseDirections(camera_class, cam2_from_cam1, frames.c1, frames.c2, frames.d1, frames.d2);
  std::vector<CorrespondenceInfluence> influences;
  if (!ComputeCorrespondenceInfluences(jacobian, residuals, 6, gold ? 4 : 1,
                                       gold ? static_cast<int>(p.point_blocks.size()) : 0, information, unobservable,
                                       sigma, options.min_reciprocal_condition_number, &influences)) {
    return -1;
  }
  // Weighted Bonferroni: correspondence i is tested at level alpha h_i / sum_j h_j. The weights sum to 1, so
  // an outlier-free set loses a correspondence with probability <= alpha, and a correspondence that carries a
  // large share of the information (whose error would do the most harm) is tested most strictly.
  double total_leverage = 0.0;
  for (const CorrespondenceInfluence& c : influences) total_leverage += c.leverage;
  if (!(total_leverage > 0.0)) return -1;
  int worst = -1;
  double worst_ratio = 1.0;  // p-value / level
  for (size_t k = 0; k < influences.size(); ++k) {
    const CorrespondenceInfluence& c = influences[k];
    if (!c.testable || c.dof == 0 || !(c.leverage > 0.0)) continue;
    const double level = options.deletion_test_alpha * c.leverage / total_leverage;
    const double ratio = ChiSquareSurvival(c.deletion_chi2, c.dof) / level;
    if (ratio < worst_ratio) {
      worst_ratio = ratio;
      worst = static_cast<int>(k);
    }
  }
  return worst;
}

// Fills result->covariance from the pose information of the evaluated Jacobian (see RefineOptions::noise_sigma_rad
// and pose_covariance.h), in the coordinates [omega; dt] of the original frames.
void ComputeCovariance(const RefineOptions& options, CameraClass camera_class, const WorkingFrames& frames,
                       double sigma, const Eigen::MatrixXd& information, RefineResult* result) {
  const Eigen::Matrix<double, 6, 6> m = JacobianCoordinatesFromPose(result->cam2_from_cam1, frames.c1);
  const Eigen::Matrix<double, 6, 6> pose_information = m.transpose() * information * m;
  const Eigen::MatrixXd unobservable =
      UnobservablePoseDirections(camera_class, result->cam2_from_cam1, frames.c1, frames.c2, frames.d1, frames.d2);
  if (PoseCovarianceFromInformation(pose_information, unobservable, sigma, options.min_reciprocal_condition_number,
                                    &result->covariance)) {
    result->has_covariance = true;
  } else {
    result->covariance_message = "the pose information matrix is zero or not finite";
  }
}

// The norm of correspondence i's residual block (no loss) at `pose` and, in gold-standard mode, `point`.
double ResidualNorm(const RefineOptions& options, const WorkingFrames& frames, int i, double point_scale,
                    const double* pose, const Eigen::Vector4d& point) {
  if (options.mode == RefineMode::kGoldStandard) {
    const GoldStandardAngularError cost(frames.rays1[i], frames.rays2[i], point_scale);
    double r[4];
    return cost(pose, point.data(), r) ? Eigen::Map<const Eigen::Vector4d>(r).norm() : M_PI;
  }
  const SampsonAngularError cost(frames.rays1[i], frames.rays2[i]);
  double r = 0.0;
  return cost(pose, &r) ? std::abs(r) : M_PI;
}

}  // namespace

Status RefineRelativePose(const RefineOptions& options, const std::vector<Ray>& rays1, const std::vector<Ray>& rays2,
                          CameraClass camera_class, const Rigid3d& initial_cam2_from_cam1, RefineResult* result) {
  CHECK(result != nullptr);
  const Clock::time_point start = Clock::now();
  Status status = ValidateInput(options, rays1, rays2, camera_class, initial_cam2_from_cam1);
  if (!status.ok()) return status;
  WorkingFrames frames;
  status = MakeWorkingFrames(rays1, rays2, camera_class, initial_cam2_from_cam1, &frames);
  if (!status.ok()) return status;

  const int n = static_cast<int>(rays1.size());
  const int k = PoseTangentSize(camera_class);
  const bool gold = options.mode == RefineMode::kGoldStandard;
  RefineResult out;
  out.unobservable = UnobservableFlags(camera_class);

  // Pose block (qx, qy, qz, qw, t') and homogeneous points, in the working frames.
  double pose[kPoseBlockSize];
  const Eigen::Quaterniond q0 = Eigen::Quaterniond(frames.initial.rotation).normalized();
  std::copy(q0.coeffs().data(), q0.coeffs().data() + 4, pose);
  std::copy(frames.initial.translation.data(), frames.initial.translation.data() + 3, pose + 4);
  std::vector<Eigen::Vector4d> points;
  double point_scale = 1.0;
  if (gold) points = InitialPoints(frames.rays1, frames.rays2, frames.initial, &point_scale);

  // Solve; then, while the deletion test finds a correspondence the others contradict, set it aside and solve
  // again from the current estimate. The last problem's Jacobian also gives the covariance.
  std::vector<int> active(n);
  for (int i = 0; i < n; ++i) active[i] = i;
  std::unique_ptr<RefinementProblem> problem;
  ceres::Solver::Summary summary;
  ceres::CRSMatrix jacobian;
  std::vector<double> residuals;
  Eigen::MatrixXd information;
  bool have_jacobian = false;
  bool stopped_at_coincidence = false;
  double sigma = 0.0;
  out.setup_time_s = Seconds(start, Clock::now());
  for (int round = 0;; ++round) {
    problem = std::make_unique<RefinementProblem>();
    BuildProblem(options, camera_class, frames, point_scale, active, pose, &points, problem.get());
    const Clock::time_point solve_start = Clock::now();
    ceres::Solver::Options solver_options = SolverOptions(options, gold, pose, problem->point_blocks);
    CoincidentPlanesStop coincident_stop(pose, frames.d1, frames.d2);
    if (camera_class == CameraClass::kXSlitFiniteInfinite) {
      solver_options.update_state_every_iteration = true;  // the callback reads the pose block
      solver_options.callbacks.push_back(&coincident_stop);
    }
    ceres::Solve(solver_options, &problem->problem, &summary);
    stopped_at_coincidence = stopped_at_coincidence || coincident_stop.stopped();
    out.solve_time_s += Seconds(solve_start, Clock::now());
    if (!summary.IsSolutionUsable()) {
      return Status(StatusCode::kNoSolution,
                    "Ceres: " + std::string(ceres::TerminationTypeToString(summary.termination_type)) + ": " +
                        summary.message);
    }
    if (round == 0) out.initial_cost = summary.initial_cost;
    out.num_iterations += summary.num_successful_steps + summary.num_unsuccessful_steps;
    sigma = NoiseSigma(options, camera_class, static_cast<int>(active.size()), summary.final_cost);
    const bool test = options.deletion_test_alpha > 0.0 && round < options.max_num_rejections &&
                      static_cast<int>(active.size()) > k + 1 && sigma > 0.0;
    have_jacobian = false;
    if (!test && !options.compute_covariance) break;
    const Clock::time_point evaluate_start = Clock::now();
    have_jacobian = EvaluateFullPoseJacobian(options, pose, problem.get(), &jacobian, &residuals, &information);
    out.covariance_time_s += Seconds(evaluate_start, Clock::now());
    if (!test || !have_jacobian) break;
    const int worst =
        WorstDeletionResidual(options, camera_class, frames, pose, jacobian, residuals, information, sigma, *problem);
    if (worst < 0) break;
    out.rejected.push_back(active[worst]);
    active.erase(active.begin() + worst);
  }
  out.termination_type = ceres::TerminationTypeToString(summary.termination_type);
  out.message = summary.message;
  if (stopped_at_coincidence) {
    out.message = "stopped at R n1 = +-n2 (the planes of the two views' ray directions in coincidence, within " +
                  std::to_string(kPushbroomCoincidentPlanesRad) +
                  " rad): the rotation about n2 and the translation across it are not determined there";
  }
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.final_cost = summary.final_cost;

  // Back from the working frames: t = t' - R c1 + c2; X'1 = L x / w -> (x, w / L) -> X1 = X'1 + c1.
  const Eigen::Matrix3d r = Eigen::Map<const Eigen::Quaterniond>(pose).normalized().toRotationMatrix();
  out.cam2_from_cam1 = Rigid3d(r, Eigen::Map<const Eigen::Vector3d>(pose + 4) - r * frames.c1 + frames.c2);
  if (camera_class == CameraClass::kXSlitFiniteInfinite &&
      XSlitInfinitePlanesCoincide(out.cam2_from_cam1, frames.d1, frames.d2)) {
    out.unobservable |= kRotationAboutInfiniteAxis | kTranslationTransverse;  // see UnobservablePoseDirections
  }
  if (gold && !out.rejected.empty()) {
    // Rejected correspondences: the midpoint of their rays under the refined pose (working frames).
    std::vector<Ray> r1, r2;
    for (int i : out.rejected) {
      r1.push_back(frames.rays1[i]);
      r2.push_back(frames.rays2[i]);
    }
    const Rigid3d refined_working(r, Eigen::Map<const Eigen::Vector3d>(pose + 4));
    double rejected_scale = 1.0;
    const std::vector<Eigen::Vector4d> h = InitialPoints(r1, r2, refined_working, &rejected_scale);
    for (size_t j = 0; j < h.size(); ++j) {
      // Same homogeneous scale as the other points: X = L x / w.
      const Eigen::Vector4d p(h[j](0), h[j](1), h[j](2), h[j](3) * point_scale / rejected_scale);
      points[out.rejected[j]] = p.normalized();
    }
  }
  if (gold) {
    out.points1.reserve(points.size());
    for (const Eigen::Vector4d& h : points) {
      const double w = h(3) / point_scale;
      out.points1.push_back((Eigen::Vector4d() << h.head<3>() + w * frames.c1, w).finished().normalized());
    }
  }

  // Per-correspondence angular errors: the residual norms without the loss.
  out.angular_errors_rad.resize(n);
  std::vector<char> is_rejected(n, 0);
  for (int i : out.rejected) is_rejected[i] = 1;
  double sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector4d point = gold ? points[i] : Eigen::Vector4d::Zero();
    out.angular_errors_rad[i] = ResidualNorm(options, frames, i, point_scale, pose, point);
    if (!is_rejected[i]) sum_sq += out.angular_errors_rad[i] * out.angular_errors_rad[i];
  }
  out.rms_angular_error_deg = std::sqrt(sum_sq / static_cast<double>(active.size())) * 180.0 / M_PI;

  if (options.compute_covariance) {
    if (!(sigma > 0.0)) {
      const int redundancy = static_cast<int>(active.size()) - k;
      out.covariance_message = redundancy > 0 ? "the final cost is zero: no noise level to scale the covariance"
                                              : "no redundancy (N = k) to estimate the noise: set noise_sigma_rad";
    } else if (!have_jacobian) {
      out.covariance_message = "the Jacobian could not be evaluated";
    } else {
      const Clock::time_point cov_start = Clock::now();
      ComputeCovariance(options, camera_class, frames, sigma, information, &out);
      out.covariance_time_s += Seconds(cov_start, Clock::now());
    }
  }
  out.total_time_s = Seconds(start, Clock::now());
  *result = std::move(out);
  return Status::Ok();
}

}  // namespace ncsfm
