#include "ncsfm/refine/refine_relative_pose.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "ncsfm/geometry/skew.h"
#include "ncsfm/pose/relative_pose_candidate.h"
#include "ncsfm/testing/sanitizers.h"
#include "ncsfm/testing/synthetic_scene.h"
#include "refine_test_utils.h"

namespace ncsfm {
namespace {

using testing_refine::AddDirectionNoise;
using testing_refine::AngleDifference;
using testing_refine::DecomposeOrthographic;
using testing_refine::kDegToRad;
using testing_refine::kOnePixelRad;
using testing_refine::LeftRotationError;
using testing_refine::PerturbPose;

constexpr double kNoiselessRotationTolDeg = 1e-8;
constexpr double kNoiselessRelTranslationTol = 1e-8;
constexpr double kStartRotationRad = 2.0 * kDegToRad;  // perturbation of the start: 2 deg, 5 % of |t|
constexpr double kStartTranslationFraction = 0.05;

std::string ClassLabel(CameraClass c) {
  std::string name = CameraClassName(c);
  for (char& ch : name) {
    if (ch == '-') ch = '_';
  }
  return name;
}

// The camera centre of a central-finite scene in its local frame (the same for both views).
Eigen::Vector3d LocalCentre(const SyntheticScene& scene) { return scene.canonical_from_local.Inverse().translation; }
// Central-finite baseline in the view-2 frame: R c + t - c.
Eigen::Vector3d Baseline(const Rigid3d& pose, const Eigen::Vector3d& c) {
  return pose.rotation * c + pose.translation - c;
}
// A start for central-finite scenes: the perturbed pose with the baseline rescaled to the true length (the
// refinement keeps |baseline|, so the truth is then reachable).
Rigid3d CentralStart(const Rigid3d& perturbed, const Rigid3d& truth, const Eigen::Vector3d& c) {
  const Eigen::Vector3d b = Baseline(perturbed, c);
  const Eigen::Vector3d b_scaled = b * (Baseline(truth, c).norm() / b.norm());
  return Rigid3d(perturbed.rotation, b_scaled - perturbed.rotation * c + c);
}

struct ModeAndClass {
  RefineMode mode;
  CameraClass camera_class;
};

class NoiselessRefinement : public ::testing::TestWithParam<ModeAndClass> {};

TEST_P(NoiselessRefinement, ConvergesToTheTruth) {
  const CameraClass c = GetParam().camera_class;
  const bool central = c == CameraClass::kCentralFinite;
  for (int seed = 0; seed < 5; ++seed) {
    SyntheticSceneOptions scene_options;
    scene_options.camera_class = c;
    scene_options.num_correspondences = 50;
    scene_options.random_local_frames = true;
    scene_options.seed = seed;
    const SyntheticScene scene = MakeSyntheticScene(scene_options);
    const Rigid3d& truth = scene.cam2_from_cam1;
    Random rng(100 + seed);
    Rigid3d start = PerturbPose(truth, kStartRotationRad, kStartTranslationFraction, &rng);
    if (central) start = CentralStart(start, truth, LocalCentre(scene));

    RefineOptions options;
    options.mode = GetParam().mode;
    RefineResult result;
    const Status status = RefineRelativePose(options, scene.rays1, scene.rays2, c, start, &result);
    ASSERT_TRUE(status.ok()) << status.ToString();
    EXPECT_TRUE(result.converged) << result.message;
    EXPECT_LT(RotationAngleBetween(result.cam2_from_cam1.rotation, truth.rotation) / kDegToRad,
              kNoiselessRotationTolDeg) << "seed " << seed;
    if (central) {  // up to scale: the baseline direction, with |baseline| kept from the start
      const Eigen::Vector3d c0 = LocalCentre(scene);
      EXPECT_LT(AngleBetweenVectors(Baseline(result.cam2_from_cam1, c0), Baseline(truth, c0)),
                kNoiselessRotationTolDeg * kDegToRad) << "seed " << seed;
      EXPECT_NEAR(Baseline(result.cam2_from_cam1, c0).norm(), Baseline(start, c0).norm(), 1e-12);
    } else {
      EXPECT_LT((result.cam2_from_cam1.translation - truth.translation).norm() / truth.translation.norm(),
                kNoiselessRelTranslationTol) << "seed " << seed;
    }
    // Result bookkeeping.
    EXPECT_GT(result.initial_cost, 0.0);
    EXPECT_LT(result.final_cost, 1e-18);
    EXPECT_GT(result.num_iterations, 0);
    ASSERT_EQ(result.angular_errors_rad.size(), scene.rays1.size());
    for (double e : result.angular_errors_rad) EXPECT_LT(e, 1e-9);
    EXPECT_LT(result.rms_angular_error_deg, 1e-9);
    EXPECT_GE(result.solve_time_s, 0.0);
    EXPECT_GE(result.total_time_s, result.solve_time_s);
    EXPECT_EQ(result.unobservable, central ? unsigned{kTranslationScale} : unsigned{kObservableAll});
    if (GetParam().mode == RefineMode::kGoldStandard) {
      ASSERT_EQ(result.points1.size(), scene.points1.size());
      if (!central) {  // the points are metric too
        for (size_t i = 0; i < scene.points1.size(); ++i) {
          const Eigen::Vector3d x = result.points1[i].head<3>() / result.points1[i](3);
          EXPECT_LT((x - scene.points1[i]).norm(), 1e-7 * scene.points1[i].norm());
        }
      }
    } else {
      EXPECT_TRUE(result.points1.empty());
    }
  }
}

std::vector<ModeAndClass> NoiselessCases() {
  std::vector<ModeAndClass> cases;
  for (RefineMode mode : {RefineMode::kGoldStandard, RefineMode::kSampson}) {
    for (CameraClass c : kAllCameraClasses) {
      if (c != CameraClass::kCentralInfinite) cases.push_back({mode, c});
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(AllButOrthographic, NoiselessRefinement, ::testing::ValuesIn(NoiselessCases()),
                         [](const ::testing::TestParamInfo<ModeAndClass>& info) {
                           return std::string(info.param.mode == RefineMode::kGoldStandard ? "gold_" : "sampson_") +
                                  ClassLabel(info.param.camera_class);
                         });

// Orthographic cameras: alpha, gamma and t_perp converge to the truth; beta, t3 and t_par are not observable
// and keep their values from the start (MATH.md §5).
TEST(OrthographicRefinement, RecoversTheObservableComponentsAndKeepsTheRest) {
  constexpr double kTol = 1e-9;
  for (RefineMode mode : {RefineMode::kGoldStandard, RefineMode::kSampson}) {
    for (int seed = 0; seed < 5; ++seed) {
      SyntheticSceneOptions scene_options;
      scene_options.camera_class = CameraClass::kCentralInfinite;
      scene_options.num_correspondences = 50;
      scene_options.random_local_frames = true;
      scene_options.seed = seed;
      const SyntheticScene scene = MakeSyntheticScene(scene_options);
      Random rng(200 + seed);
      const Rigid3d start = PerturbPose(scene.cam2_from_cam1, kStartRotationRad, kStartTranslationFraction, &rng);
      RefineOptions options;
      options.mode = mode;
      RefineResult result;
      const Status status =
          RefineRelativePose(options, scene.rays1, scene.rays2, CameraClass::kCentralInfinite, start, &result);
      ASSERT_TRUE(status.ok()) << status.ToString();
      EXPECT_TRUE(result.converged) << result.message;
      EXPECT_EQ(result.unobservable, unsigned{kRotationAboutInfiniteAxis | kTranslationTransverse});
      const Rigid3d& c = scene.canonical_from_local;
      const auto truth = DecomposeOrthographic(c * scene.cam2_from_cam1 * c.Inverse());
      const auto first = DecomposeOrthographic(c * start * c.Inverse());
      const auto refined = DecomposeOrthographic(c * result.cam2_from_cam1 * c.Inverse());
      EXPECT_NEAR(AngleDifference(refined.alpha, truth.alpha), 0.0, kTol) << "seed " << seed;
      EXPECT_NEAR(AngleDifference(refined.gamma, truth.gamma), 0.0, kTol) << "seed " << seed;
      EXPECT_NEAR(refined.t_perp, truth.t_perp, kTol) << "seed " << seed;
      // The start was off in every component; the unobservable ones stay where they started. They are fixed in
      // the frames the rays are given in (manifolds.h): beta = angle(R d, d), t.d and t.n_par.
      const Eigen::Vector3d d = scene.rays1[0].direction.normalized();  // both views: the same local direction
      auto fixed_components = [&d](const Rigid3d& pose) {
        const Eigen::Vector3d rd = pose.rotation * d;
        const Eigen::Vector3d n_par = (rd - d * d.dot(rd)).normalized();
        return Eigen::Vector3d(AngleBetweenVectors(rd, d), pose.translation.dot(d), pose.translation.dot(n_par));
      };
      EXPECT_GT(std::abs(first.beta - truth.beta), 1e-4);
      EXPECT_LT((fixed_components(result.cam2_from_cam1) - fixed_components(start)).norm(), kTol);
      EXPECT_NEAR(refined.beta, first.beta, kTol);  // beta is the same in any frame
      EXPECT_LT(result.rms_angular_error_deg, 1e-9);
    }
  }
}

// Cramér-Rao bound of the pose at the ground truth, for direction noise of sigma per tangent axis on every ray:
// the Fisher information J^T J / sigma^2 of the tangent-plane coordinates of all 2N ray directions with respect to
// (pose, points), inverted as a whole (the pose block of the inverse is the inverse of the Schur complement).
// The pose is parametrised as the refinement's: R = Exp(omega) R_true, and t free, or for central-finite cameras
// the baseline b = R c + t - c moved in the plane ⟂ b (its length is the gauge). Returns the covariance of
// [omega; dt]. Computed here by central differences, independently of the library's Jacobians.
Eigen::Matrix<double, 6, 6> CramerRaoBound(const SyntheticScene& scene, bool central, double sigma) {
  const int n = static_cast<int>(scene.rays1.size());
  const int kp = central ? 5 : 6;
  const Rigid3d& truth = scene.cam2_from_cam1;
  const Eigen::Vector3d c = central ? LocalCentre(scene) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d b = Baseline(truth, c);
  Eigen::Matrix<double, 3, 2> basis;
  basis.col(0) = b.normalized().unitOrthogonal();
  basis.col(1) = b.normalized().cross(basis.col(0));
  // Pose columns -> [omega; dt].
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(6, kp);
  g.topLeftCorner<3, 3>().setIdentity();
  if (central) {
    g.block<3, 3>(3, 0) = Skew(truth.rotation * c);  // t = b - R c + c with b fixed
    g.block<3, 2>(3, 3) = basis;
  } else {
    g.block<3, 3>(3, 3).setIdentity();
  }
  auto tangent = [](const Eigen::Vector3d& d, const Eigen::Vector3d& p) {
    const Eigen::Vector3d dn = d.normalized(), u = dn.unitOrthogonal(), v = dn.cross(u), q = p.normalized();
    return Eigen::Vector2d(u.dot(q), v.dot(q));
  };
  auto residuals = [&](const Rigid3d& pose, const std::vector<Eigen::Vector3d>& x) {
    Eigen::VectorXd r(4 * n);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d d1 = scene.points1[i] - scene.rays1[i].origin;
      const Eigen::Vector3d d2 = truth * scene.points1[i] - scene.rays2[i].origin;
      r.segment<2>(4 * i) = tangent(d1, x[i] - scene.rays1[i].origin);
      r.segment<2>(4 * i + 2) = tangent(d2, pose * x[i] - scene.rays2[i].origin);
    }
    return r;
  };
  auto moved_pose = [&](const Eigen::VectorXd& delta) {  // first order in delta is all that matters
    const Eigen::Vector3d omega = delta.head<3>();
    const Eigen::Matrix3d r = Eigen::AngleAxisd(omega.norm(), omega.norm() > 0 ? omega.normalized()
                                                                                 : Eigen::Vector3d::UnitX())
                                  .toRotationMatrix() *
                              truth.rotation;
    Eigen::Vector3d t = central ? Eigen::Vector3d(b + basis * delta.tail<2>() - r * c + c)
                                : Eigen::Vector3d(truth.translation + delta.tail<3>());
    return Rigid3d(r, t);
  };
  constexpr double kStep = 1e-6;
  Eigen::MatrixXd j(4 * n, kp + 3 * n);
  for (int k = 0; k < kp; ++k) {
    Eigen::VectorXd delta = Eigen::VectorXd::Zero(kp);
    delta(k) = kStep;
    const Eigen::VectorXd plus = residuals(moved_pose(delta), scene.points1);
    delta(k) = -kStep;
    const Eigen::VectorXd minus = residuals(moved_pose(delta), scene.points1);
    j.col(k) = (plus - minus) / (2.0 * kStep);
  }
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      std::vector<Eigen::Vector3d> x = scene.points1;
      x[i](a) += kStep;
      const Eigen::VectorXd plus = residuals(truth, x);
      x[i](a) -= 2.0 * kStep;
      const Eigen::VectorXd minus = residuals(truth, x);
      j.col(kp + 3 * i + a) = (plus - minus) / (2.0 * kStep);
    }
  }
  const Eigen::MatrixXd fisher = j.transpose() * j / (sigma * sigma);
  const Eigen::MatrixXd crb = fisher.ldlt().solve(Eigen::MatrixXd::Identity(fisher.rows(), fisher.cols()));
  return g * crb.topLeftCorner(kp, kp) * g.transpose();
}

struct CramerRaoCase {
  CameraClass camera_class;
  RefineMode mode;
};

class CramerRao : public ::testing::TestWithParam<CramerRaoCase> {};

// At 1 px (sigma = 1/800 rad per axis) the RMS rotation and translation errors over 200 noisy trials are within
// 10 % of the bound: the refinement is an efficient estimator. (Classes whose rays keep their origin under
// MakeSyntheticScene's noise, so that its noise is exactly sigma per tangent axis of each ray.)
TEST_P(CramerRao, ErrorsReachTheBound) {
  NCSFM_SKIP_STATISTICAL_TEST_UNDER_SANITIZERS();
  constexpr int kNumCorrespondences = 100;
  constexpr int kTrials = 200;
  constexpr double kRelTol = 0.10;
  const CameraClass c = GetParam().camera_class;
  const bool central = c == CameraClass::kCentralFinite;
  SyntheticSceneOptions scene_options;
  scene_options.camera_class = c;
  scene_options.num_correspondences = kNumCorrespondences;
  scene_options.random_local_frames = true;
  scene_options.seed = 3;
  const SyntheticScene scene = MakeSyntheticScene(scene_options);
  const Rigid3d& truth = scene.cam2_from_cam1;
  const Eigen::Matrix<double, 6, 6> crb = CramerRaoBound(scene, central, kOnePixelRad);
  const double crb_rotation = std::sqrt(crb.topLeftCorner<3, 3>().trace());
  const double crb_translation = std::sqrt(crb.bottomRightCorner<3, 3>().trace());

  Random rng(77);
  double sum_sq_rotation = 0.0, sum_sq_translation = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const std::vector<Ray> rays1 = AddDirectionNoise(scene.rays1, kOnePixelRad, &rng);
    const std::vector<Ray> rays2 = AddDirectionNoise(scene.rays2, kOnePixelRad, &rng);
    Rigid3d start = PerturbPose(truth, 1.0 * kDegToRad, 0.02, &rng);
    if (central) start = CentralStart(start, truth, LocalCentre(scene));
    RefineOptions options;
    options.mode = GetParam().mode;
    options.compute_covariance = false;
    RefineResult result;
    ASSERT_TRUE(RefineRelativePose(options, rays1, rays2, c, start, &result).ok());
    sum_sq_rotation += LeftRotationError(result.cam2_from_cam1.rotation, truth.rotation).squaredNorm();
    sum_sq_translation += (result.cam2_from_cam1.translation - truth.translation).squaredNorm();
  }
  const double rms_rotation = std::sqrt(sum_sq_rotation / kTrials);
  const double rms_translation = std::sqrt(sum_sq_translation / kTrials);
  std::printf("[ CRB      ] %s %s: RMS rotation %.4g rad vs bound %.4g (%.3f), RMS translation %.4g vs %.4g (%.3f)\n",
              CameraClassName(c), GetParam().mode == RefineMode::kGoldStandard ? "gold" : "sampson", rms_rotation,
              crb_rotation, rms_rotation / crb_rotation, rms_translation, crb_translation,
              rms_translation / crb_translation);
  EXPECT_NEAR(rms_rotation / crb_rotation, 1.0, kRelTol);
  EXPECT_NEAR(rms_translation / crb_translation, 1.0, kRelTol);
}

INSTANTIATE_TEST_SUITE_P(
    SimpleNoiseClasses, CramerRao,
    ::testing::Values(CramerRaoCase{CameraClass::kNonCentral, RefineMode::kGoldStandard},
                      CramerRaoCase{CameraClass::kAxialFinite, RefineMode::kGoldStandard},
                      CramerRaoCase{CameraClass::kCentralFinite, RefineMode::kGoldStandard},
                      CramerRaoCase{CameraClass::kAxialInfinite, RefineMode::kGoldStandard},
                      CramerRaoCase{CameraClass::kXSlitFiniteFinite, RefineMode::kGoldStandard},
                      CramerRaoCase{CameraClass::kXSlitFiniteInfinite, RefineMode::kGoldStandard},
                      CramerRaoCase{CameraClass::kNonCentral, RefineMode::kSampson},
                      CramerRaoCase{CameraClass::kCentralFinite, RefineMode::kSampson}),
    [](const ::testing::TestParamInfo<CramerRaoCase>& info) {
      return std::string(info.param.mode == RefineMode::kGoldStandard ? "gold_" : "sampson_") +
             ClassLabel(info.param.camera_class);
    });

// 20 % gross outliers (view-2 rays through unrelated points), 1 px noise: least squares is dragged away by
// degrees, Huber stays within a fraction of a degree, Cauchy within a few times the noise-limited error, and
// the per-correspondence errors then separate inliers from outliers. The deletion test is off: this compares the
// losses alone (with it, least squares sets aside up to max_num_rejections of the 20 outliers first).
TEST(RobustRefinement, LossesResistGrossOutliers) {
  constexpr double kLeastSquaresMinErrorDeg = 2.0;
  constexpr double kHuberMaxErrorDeg = 1.0;
  constexpr double kCauchyMaxErrorDeg = 0.1;
  constexpr double kCauchyMaxRelTranslationError = 0.03;
  constexpr double kInlierThresholdRad = 5.0 * kOnePixelRad;
  for (int seed = 0; seed < 3; ++seed) {
    SyntheticSceneOptions scene_options;
    scene_options.num_correspondences = 100;
    scene_options.noise_rad = kOnePixelRad;
    scene_options.outlier_ratio = 0.2;
    scene_options.seed = seed;
    const SyntheticScene scene = MakeSyntheticScene(scene_options);
    const Rigid3d& truth = scene.cam2_from_cam1;
    Random rng(seed);
    const Rigid3d start = PerturbPose(truth, kStartRotationRad, kStartTranslationFraction, &rng);
    double error_deg[3];
    for (RobustLossType loss : {RobustLossType::kNone, RobustLossType::kHuber, RobustLossType::kCauchy}) {
      RefineOptions options;
      options.loss = loss;
      options.loss_scale_rad = 2.0 * kOnePixelRad;
      options.compute_covariance = false;
      options.deletion_test_alpha = 0.0;
      RefineResult result;
      ASSERT_TRUE(RefineRelativePose(options, scene.rays1, scene.rays2, CameraClass::kNonCentral, start, &result).ok());
      const int index = static_cast<int>(loss);
      error_deg[index] = RotationAngleBetween(result.cam2_from_cam1.rotation, truth.rotation) / kDegToRad;
      if (loss == RobustLossType::kCauchy) {
        EXPECT_LT((result.cam2_from_cam1.translation - truth.translation).norm() / truth.translation.norm(),
                  kCauchyMaxRelTranslationError);
        int correct = 0;
        for (size_t i = 0; i < scene.is_outlier.size(); ++i) {
          correct += (result.angular_errors_rad[i] > kInlierThresholdRad) == scene.is_outlier[i];
        }
        EXPECT_GE(correct, 97) << "seed " << seed;
      }
    }
    std::printf("[ robust   ] seed %d rotation error: least squares %.3f deg, Huber %.3f deg, Cauchy %.4f deg\n", seed,
                error_deg[0], error_deg[1], error_deg[2]);
    EXPECT_GT(error_deg[0], kLeastSquaresMinErrorDeg) << "seed " << seed;
    EXPECT_LT(error_deg[1], kHuberMaxErrorDeg) << "seed " << seed;
    EXPECT_LT(error_deg[2], kCauchyMaxErrorDeg) << "seed " << seed;
  }
}

// Two threads give the same refinement as one (Ceres evaluates the blocks in parallel; sums may be reordered).
TEST(RefineRelativePose, ThreadsDoNotChangeTheResult) {
  SyntheticSceneOptions scene_options;
  scene_options.num_correspondences = 200;
  scene_options.noise_rad = kOnePixelRad;
  scene_options.seed = 12;
  const SyntheticScene scene = MakeSyntheticScene(scene_options);
  Random rng(12);
  const Rigid3d start = PerturbPose(scene.cam2_from_cam1, kStartRotationRad, kStartTranslationFraction, &rng);
  RefineOptions options;
  RefineResult one, two;
  ASSERT_TRUE(RefineRelativePose(options, scene.rays1, scene.rays2, CameraClass::kNonCentral, start, &one).ok());
  options.num_threads = 2;
  ASSERT_TRUE(RefineRelativePose(options, scene.rays1, scene.rays2, CameraClass::kNonCentral, start, &two).ok());
  EXPECT_LT(RotationAngleBetween(one.cam2_from_cam1.rotation, two.cam2_from_cam1.rotation), 1e-10);
  EXPECT_LT((one.cam2_from_cam1.translation - two.cam2_from_cam1.translation).norm(), 1e-10);
  EXPECT_LT((one.covariance.covariance - two.covariance.covariance).norm(), 1e-8 * one.covariance.covariance.norm());
}

class InvalidInput : public ::testing::Test {
 protected:
  void SetUp() override {
    SyntheticSceneOptions scene_options;
    scene_options.num_correspondences = 20;
    scene_options.seed = 9;
    scene_ = MakeSyntheticScene(scene_options);
  }
  StatusCode Run(const std::vector<Ray>& rays1, const std::vector<Ray>& rays2, CameraClass c, const Rigid3d& start,
                 const RefineOptions& options = RefineOptions()) {
    RefineResult result;
    const Status status = RefineRelativePose(options, rays1, rays2, c, start, &result);
    EXPECT_FALSE(status.message().empty() && !status.ok());
    return status.code();
  }
  SyntheticScene scene_;
};

TEST_F(InvalidInput, ReturnsAStatusAndNeverCrashes) {
  const Rigid3d& truth = scene_.cam2_from_cam1;
  const CameraClass nc = CameraClass::kNonCentral;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (RefineMode mode : {RefineMode::kGoldStandard, RefineMode::kSampson}) {
    RefineOptions options;
    options.mode = mode;
    EXPECT_EQ(Run(scene_.rays1, scene_.rays2, nc, truth, options), StatusCode::kOk);
    std::vector<Ray> bad = scene_.rays1;
    bad[3].origin.x() = nan;
    EXPECT_EQ(Run(bad, scene_.rays2, nc, truth, options), StatusCode::kInvalidArgument);
    bad = scene_.rays2;
    bad[5].direction.z() = inf;
    EXPECT_EQ(Run(scene_.rays1, bad, nc, truth, options), StatusCode::kInvalidArgument);
    bad = scene_.rays2;
    bad[0].direction.setZero();
    EXPECT_EQ(Run(scene_.rays1, bad, nc, truth, options), StatusCode::kInvalidArgument);
    bad = scene_.rays1;
    bad.pop_back();
    EXPECT_EQ(Run(bad, scene_.rays2, nc, truth, options), StatusCode::kInvalidArgument);
    // Fewer correspondences than pose DOF: 6 (non-central), 5 (central-finite), 3 (central-infinite).
    const std::vector<Ray> five1(scene_.rays1.begin(), scene_.rays1.begin() + 5);
    const std::vector<Ray> five2(scene_.rays2.begin(), scene_.rays2.begin() + 5);
    EXPECT_EQ(Run(five1, five2, nc, truth, options), StatusCode::kUnderdetermined);
    EXPECT_EQ(Run({}, {}, nc, truth, options), StatusCode::kUnderdetermined);
    // Bad initial poses.
    Rigid3d bad_pose = truth;
    bad_pose.translation.y() = nan;
    EXPECT_EQ(Run(scene_.rays1, scene_.rays2, nc, bad_pose, options), StatusCode::kInvalidArgument);
    bad_pose = truth;
    bad_pose.rotation *= 1.01;
    EXPECT_EQ(Run(scene_.rays1, scene_.rays2, nc, bad_pose, options), StatusCode::kInvalidArgument);
    bad_pose = truth;
    bad_pose.rotation = -truth.rotation;  // det -1
    EXPECT_EQ(Run(scene_.rays1, scene_.rays2, nc, bad_pose, options), StatusCode::kInvalidArgument);
  }
  // Bad options.
  RefineOptions options;
  options.max_num_iterations = -1;
  EXPECT_EQ(Run(scene_.rays1, scene_.rays2, nc, truth, options), StatusCode::kInvalidArgument);
  options = RefineOptions();
  options.loss = RobustLossType::kHuber;
  options.loss_scale_rad = 0.0;
  EXPECT_EQ(Run(scene_.rays1, scene_.rays2, nc, truth, options), StatusCode::kInvalidArgument);
  options = RefineOptions();
  options.num_threads = 0;
  EXPECT_EQ(Run(scene_.rays1, scene_.rays2, nc, truth, options), StatusCode::kInvalidArgument);
  options = RefineOptions();
  options.noise_sigma_rad = nan;
  EXPECT_EQ(Run(scene_.rays1, scene_.rays2, nc, truth, options), StatusCode::kInvalidArgument);
  std::string error;
  EXPECT_TRUE(RefineOptions().IsValid(&error)) << error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_FALSE(error.empty());
}

TEST_F(InvalidInput, ClassSpecificDegeneracies) {
  // Central-finite: a zero baseline leaves no scale to keep.
  SyntheticSceneOptions scene_options;
  scene_options.camera_class = CameraClass::kCentralFinite;
  scene_options.num_correspondences = 20;
  const SyntheticScene central = MakeSyntheticScene(scene_options);
  const Eigen::Vector3d c = LocalCentre(central);
  const Rigid3d no_baseline(central.cam2_from_cam1.rotation, c - central.cam2_from_cam1.rotation * c);
  EXPECT_EQ(Run(central.rays1, central.rays2, CameraClass::kCentralFinite, no_baseline), StatusCode::kInvalidArgument);
  const std::vector<Ray> four1(central.rays1.begin(), central.rays1.begin() + 4);
  const std::vector<Ray> four2(central.rays2.begin(), central.rays2.begin() + 4);
  EXPECT_EQ(Run(four1, four2, CameraClass::kCentralFinite, central.cam2_from_cam1), StatusCode::kUnderdetermined);
  // Central-infinite: rays of a view must be parallel, and R d1 must not be parallel to d2.
  scene_options.camera_class = CameraClass::kCentralInfinite;
  const SyntheticScene ortho = MakeSyntheticScene(scene_options);
  EXPECT_EQ(Run(ortho.rays1, ortho.rays2, CameraClass::kCentralInfinite, ortho.cam2_from_cam1), StatusCode::kOk);
  EXPECT_EQ(Run(scene_.rays1, scene_.rays2, CameraClass::kCentralInfinite, scene_.cam2_from_cam1),
            StatusCode::kInvalidArgument);
  const Eigen::Vector3d d = ortho.rays1[0].direction.normalized();
  const Rigid3d beta_zero(Eigen::AngleAxisd(0.3, d).toRotationMatrix(), Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(Run(ortho.rays1, ortho.rays2, CameraClass::kCentralInfinite, beta_zero), StatusCode::kDegenerate);
  const std::vector<Ray> two1(ortho.rays1.begin(), ortho.rays1.begin() + 2);
  const std::vector<Ray> two2(ortho.rays2.begin(), ortho.rays2.begin() + 2);
  EXPECT_EQ(Run(two1, two2, CameraClass::kCentralInfinite, ortho.cam2_from_cam1), StatusCode::kUnderdetermined);
}

}  // namespace
}  // namespace ncsfm
