#include "ncsfm/refine/pose_covariance.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <ceres/ceres.h>
#include <ceres/product_manifold.h>
#include <ceres/sphere_manifold.h>
#include <gtest/gtest.h>

#include "ncsfm/pose/relative_pose_candidate.h"
#include "ncsfm/refine/cost_functions.h"
#include "ncsfm/refine/manifolds.h"
#include "ncsfm/refine/refine_relative_pose.h"
#include "ncsfm/testing/sanitizers.h"
#include "ncsfm/testing/synthetic_scene.h"
#include "ncsfm/util/dense_decompositions.h"
#include "refine_test_utils.h"

namespace ncsfm {
namespace {

using testing_refine::AddDirectionNoise;
using testing_refine::AddOrthographicNoise;
using testing_refine::kDegToRad;
using testing_refine::kOnePixelRad;
using testing_refine::PerturbPose;
using testing_refine::PoseError;

constexpr double kExactTol = 1e-9;

// A random Jacobian with the layout of the gold-standard problem: block i has 4 rows touching the pose columns
// and point i's 3 columns.
ceres::CRSMatrix BlockJacobian(int pose_size, int num_points, Random* rng, Eigen::MatrixXd* dense) {
  const int rows = 4 * num_points, cols = pose_size + 3 * num_points;
  *dense = Eigen::MatrixXd::Zero(rows, cols);
  for (int i = 0; i < num_points; ++i) {
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < pose_size; ++c) (*dense)(4 * i + r, c) = rng->Normal();
      for (int c = 0; c < 3; ++c) (*dense)(4 * i + r, pose_size + 3 * i + c) = rng->Normal();
    }
  }
  ceres::CRSMatrix crs;
  crs.num_rows = rows;
  crs.num_cols = cols;
  crs.rows.push_back(0);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if ((*dense)(r, c) != 0.0) {
        crs.cols.push_back(c);
        crs.values.push_back((*dense)(r, c));
      }
    }
    crs.rows.push_back(static_cast<int>(crs.cols.size()));
  }
  return crs;
}

TEST(SchurComplementPoseInformation, IsTheInverseOfThePoseBlockOfTheFullInverse) {
  Random rng(1);
  for (int pose_size : {3, 5, 6}) {
    Eigen::MatrixXd dense;
    const ceres::CRSMatrix crs = BlockJacobian(pose_size, 15, &rng, &dense);
    Eigen::MatrixXd information;
    ASSERT_TRUE(SchurComplementPoseInformation(crs, pose_size, 4, 15, &information));
    const Eigen::MatrixXd full_inverse = (dense.transpose() * dense).inverse();
    const Eigen::MatrixXd expected = full_inverse.topLeftCorner(pose_size, pose_size).inverse();
    EXPECT_LT((information - expected).norm(), kExactTol * expected.norm());
    // Pose only: S = J^T J of the pose columns.
    ceres::CRSMatrix sampson;
    Eigen::MatrixXd j(20, pose_size);
    for (int r = 0; r < 20; ++r) {
      for (int c = 0; c < pose_size; ++c) j(r, c) = rng.Normal();
    }
    sampson.num_rows = 20;
    sampson.num_cols = pose_size;
    sampson.rows.push_back(0);
    for (int r = 0; r < 20; ++r) {
      for (int c = 0; c < pose_size; ++c) {
        sampson.cols.push_back(c);
        sampson.values.push_back(j(r, c));
      }
      sampson.rows.push_back(static_cast<int>(sampson.cols.size()));
    }
    ASSERT_TRUE(SchurComplementPoseInformation(sampson, pose_size, 1, 0, &information));
    EXPECT_LT((information - j.transpose() * j).norm(), kExactTol * information.norm());
    // Layouts that do not match are refused.
    EXPECT_FALSE(SchurComplementPoseInformation(crs, pose_size, 4, 14, &information));
    EXPECT_FALSE(SchurComplementPoseInformation(crs, pose_size, 3, 15, &information));
  }
}

// The point's columns may be scaled without changing what the point absorbs: S depends on range(B_i) only.
// A point that collapsed onto a ray origin (seen in refinement: x-slit, CovarianceSpread, a correspondence whose
// point ended 3e-8 from the view-2 origin) has two point columns of size ~1e8; forming B^T B (~1e16) then lost
// the third direction to rounding, S came out with a negative eigenvalue (-0.03 against 0.3 to 99), and the
// covariance reported an unobservable direction in a well-posed problem. The scaled blocks must give the same S,
// and so the same influences.
TEST(SchurComplementPoseInformation, DependsOnTheRangeOfEachPointBlockOnly) {
  Random rng(11);
  constexpr int kPoseSize = 6, kPoints = 15;
  Eigen::MatrixXd dense;
  const ceres::CRSMatrix crs = BlockJacobian(kPoseSize, kPoints, &rng, &dense);
  Eigen::MatrixXd expected;
  ASSERT_TRUE(SchurComplementPoseInformation(crs, kPoseSize, 4, kPoints, &expected));
  for (const double scale : {1e4, 1e8, 1e12}) {
    // Point 0's first two columns scaled by `scale`, its third kept: B -> B diag(scale, scale, 1).
    ceres::CRSMatrix scaled = crs;
    for (int row = 0; row < 4; ++row) {
      for (int k = scaled.rows[row]; k < scaled.rows[row + 1]; ++k) {
        if (scaled.cols[k] == kPoseSize || scaled.cols[k] == kPoseSize + 1) scaled.values[k] *= scale;
      }
    }
    Eigen::MatrixXd information;
    ASSERT_TRUE(SchurComplementPoseInformation(scaled, kPoseSize, 4, kPoints, &information));
    EXPECT_LT((information - expected).norm(), kExactTol * expected.norm()) << "scale " << scale;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(information);
    EXPECT_GT(eig.eigenvalues()(0), 0.0) << "scale " << scale;
    std::vector<double> residuals(crs.num_rows);
    for (double& r : residuals) r = rng.Normal(0.0, 1e-3);
    const Eigen::MatrixXd none = Eigen::MatrixXd::Zero(kPoseSize, 0);
    std::vector<CorrespondenceInfluence> plain, with_scaled;
    ASSERT_TRUE(ComputeCorrespondenceInfluences(crs, residuals, kPoseSize, 4, kPoints, expected, none, 1e-3, 1e-12,
                                                &plain));
    ASSERT_TRUE(ComputeCorrespondenceInfluences(scaled, residuals, kPoseSize, 4, kPoints, information, none, 1e-3,
                                                1e-12, &with_scaled));
    for (int i = 0; i < kPoints; ++i) {
      EXPECT_EQ(with_scaled[i].dof, plain[i].dof) << "scale " << scale << " block " << i;
      EXPECT_NEAR(with_scaled[i].leverage, plain[i].leverage, 1e-9) << "scale " << scale << " block " << i;
      EXPECT_NEAR(with_scaled[i].deletion_chi2, plain[i].deletion_chi2, 1e-7 * (1.0 + plain[i].deletion_chi2))
          << "scale " << scale << " block " << i;
    }
  }
}

// On a linear least-squares problem with the gold-standard layout the diagnostics are exact: the deletion
// chi^2 of block i equals its residual (point re-fitted) under the pose solved WITHOUT block i, weighted by
// the inverse of its predicted covariance sigma^2 (I + G_i S_(i)^-1 G_i^T); the leverages sum to the pose size.
TEST(ComputeCorrespondenceInfluences, MatchLeaveOneOutOnALinearProblem) {
  Random rng(3);
  constexpr int kPoseSize = 6, kPoints = 12;
  constexpr double kSigma = 0.01;
  Eigen::MatrixXd dense;
  const ceres::CRSMatrix crs = BlockJacobian(kPoseSize, kPoints, &rng, &dense);
  Eigen::VectorXd y(dense.rows());
  for (int r = 0; r < y.size(); ++r) y(r) = kSigma * rng.Normal();
  y(4 * 5) += 0.2;  // block 5: an outlier
  // Full solution and its residuals r = J theta - y (Ceres' sign).
  const Eigen::VectorXd theta = dense.colPivHouseholderQr().solve(y);
  const Eigen::VectorXd r = dense * theta - y;
  const std::vector<double> residuals(r.data(), r.data() + r.size());
  Eigen::MatrixXd information;
  ASSERT_TRUE(SchurComplementPoseInformation(crs, kPoseSize, 4, kPoints, &information));
  std::vector<CorrespondenceInfluence> influences;
  ASSERT_TRUE(ComputeCorrespondenceInfluences(crs, residuals, kPoseSize, 4, kPoints, information,
                                              Eigen::MatrixXd::Zero(kPoseSize, 0), kSigma, 1e-12, &influences));
  ASSERT_EQ(influences.size(), static_cast<size_t>(kPoints));
  double total_leverage = 0.0;
  int worst = 0;
  for (int i = 0; i < kPoints; ++i) {
    const CorrespondenceInfluence& c = influences[i];
    total_leverage += c.leverage;
    EXPECT_EQ(c.dof, 1);
    EXPECT_TRUE(c.testable);
    if (c.deletion_chi2 > influences[worst].deletion_chi2) worst = i;
    // Leave block i out: its rows and its point's columns.
    std::vector<int> rows, cols;
    for (int row = 0; row < dense.rows(); ++row) {
      if (row / 4 != i) rows.push_back(row);
    }
    for (int col = 0; col < dense.cols(); ++col) {
      if (col < kPoseSize || (col - kPoseSize) / 3 != i) cols.push_back(col);
    }
    const Eigen::MatrixXd j_out = dense(rows, cols);
    const Eigen::VectorXd theta_out = j_out.colPivHouseholderQr().solve(y(rows));
    Eigen::MatrixXd s_out;
    {
      const Eigen::MatrixXd full_inverse = (j_out.transpose() * j_out).inverse();
      s_out = full_inverse.topLeftCorner(kPoseSize, kPoseSize).inverse();
    }
    const Eigen::MatrixXd a = dense.block(4 * i, 0, 4, kPoseSize);
    const Eigen::MatrixXd b = dense.block(4 * i, kPoseSize + 3 * i, 4, 3);
    const Eigen::Vector4d n = Eigen::JacobiSVD<Eigen::MatrixXd>(b, Eigen::ComputeFullU).matrixU().col(3);
    const double rho = n.dot(a * theta_out.head(kPoseSize) - y.segment(4 * i, 4));
    const Eigen::VectorXd g = a.transpose() * n;
    const double predicted_variance = kSigma * kSigma * (1.0 + g.dot(s_out.ldlt().solve(g)));
    EXPECT_NEAR(c.deletion_chi2, rho * rho / predicted_variance, 1e-8 * (1.0 + c.deletion_chi2)) << "block " << i;
    EXPECT_NEAR(c.leverage, g.dot(information.ldlt().solve(g)), 1e-10);
  }
  EXPECT_NEAR(total_leverage, kPoseSize, 1e-9);
  EXPECT_EQ(worst, 5);
  EXPECT_GT(influences[5].deletion_chi2, 25.0);  // 5 sigma
  // The unobservable motions are projected out: with one pose direction declared unobservable the leverages
  // sum to 5.
  Eigen::MatrixXd u = Eigen::MatrixXd::Zero(kPoseSize, 1);
  u(2, 0) = 1.0;
  ASSERT_TRUE(ComputeCorrespondenceInfluences(crs, residuals, kPoseSize, 4, kPoints, information, u, kSigma, 1e-12,
                                              &influences));
  total_leverage = 0.0;
  for (const CorrespondenceInfluence& c : influences) total_leverage += c.leverage;
  EXPECT_NEAR(total_leverage, kPoseSize - 1, 1e-9);
  // Bad input is refused.
  EXPECT_FALSE(ComputeCorrespondenceInfluences(crs, std::vector<double>(3), kPoseSize, 4, kPoints, information,
                                               Eigen::MatrixXd::Zero(kPoseSize, 0), kSigma, 1e-12, &influences));
  EXPECT_FALSE(ComputeCorrespondenceInfluences(crs, residuals, kPoseSize, 4, kPoints, information,
                                               Eigen::MatrixXd::Zero(kPoseSize, 0), 0.0, 1e-12, &influences));
}

// A block that alone fixes a pose direction cannot be checked by the others.
TEST(ComputeCorrespondenceInfluences, ABlockThatAloneFixesADirectionIsNotTestable) {
  // Pose-only, 1 residual per block: blocks 0..9 constrain pose columns 0-1, block 10 alone column 2.
  constexpr int kBlocks = 11;
  ceres::CRSMatrix crs;
  crs.num_rows = kBlocks;
  crs.num_cols = 3;
  crs.rows.push_back(0);
  Random rng(5);
  for (int i = 0; i < kBlocks; ++i) {
    if (i < kBlocks - 1) {
      crs.cols.insert(crs.cols.end(), {0, 1});
      crs.values.insert(crs.values.end(), {rng.Normal(), rng.Normal()});
    } else {
      crs.cols.push_back(2);
      crs.values.push_back(1.0);
    }
    crs.rows.push_back(static_cast<int>(crs.cols.size()));
  }
  Eigen::MatrixXd information;
  ASSERT_TRUE(SchurComplementPoseInformation(crs, 3, 1, 0, &information));
  std::vector<CorrespondenceInfluence> influences;
  ASSERT_TRUE(ComputeCorrespondenceInfluences(crs, std::vector<double>(kBlocks, 0.0), 3, 1, 0, information,
                                              Eigen::MatrixXd::Zero(3, 0), 0.01, 1e-12, &influences));
  EXPECT_NEAR(influences.back().leverage, 1.0, 1e-12);
  EXPECT_FALSE(influences.back().testable);
  EXPECT_TRUE(influences.front().testable);
}

TEST(ChiSquareSurvival, MatchesTabulatedQuantiles) {
  // 95% and 99.9% quantiles of chi^2(1..4).
  const double q95[] = {3.841459, 5.991465, 7.814728, 9.487729};
  const double q999[] = {10.827566, 13.815511, 16.266236, 18.466827};
  for (int dof = 1; dof <= 4; ++dof) {
    EXPECT_NEAR(ChiSquareSurvival(q95[dof - 1], dof), 0.05, 1e-7) << dof;
    EXPECT_NEAR(ChiSquareSurvival(q999[dof - 1], dof), 0.001, 1e-8) << dof;
  }
  EXPECT_EQ(ChiSquareSurvival(0.0, 1), 1.0);
  EXPECT_EQ(ChiSquareSurvival(-1.0, 3), 1.0);
  EXPECT_LT(ChiSquareSurvival(1e4, 2), 1e-300);
}

TEST(FSurvival, MatchesClosedFormsAndTables) {
  // d1 = 2: P(F > f) = (1 + 2 f / d2)^(-d2 / 2).
  for (int d2 : {1, 2, 7, 44}) {
    for (double f : {0.1, 1.0, 3.0, 20.0}) {
      EXPECT_NEAR(FSurvival(f, 2, d2), std::pow(1.0 + 2.0 * f / d2, -0.5 * d2), 1e-12) << d2 << " " << f;
    }
  }
  // Tabulated upper quantiles: 5% of F(1, 1), F(2, 10), F(10, 10); 1% of F(5, 10), F(20, 30).
  EXPECT_NEAR(FSurvival(161.4476, 1, 1), 0.05, 1e-6);
  EXPECT_NEAR(FSurvival(4.1028, 2, 10), 0.05, 1e-5);
  EXPECT_NEAR(FSurvival(2.9782, 10, 10), 0.05, 1e-5);
  EXPECT_NEAR(FSurvival(5.6363, 5, 10), 0.01, 1e-5);
  EXPECT_NEAR(FSurvival(2.5487, 20, 30), 0.01, 1e-5);
  // d1 F(d1, d2) -> chi^2(d1) as d2 grows.
  EXPECT_NEAR(FSurvival(16.266236 / 3.0, 3, 10000000), 0.001, 1e-6);
  EXPECT_EQ(FSurvival(0.0, 3, 5), 1.0);
  EXPECT_EQ(FSurvival(-1.0, 3, 5), 1.0);
  EXPECT_LT(FSurvival(1e6, 47, 44), 1e-100);
}

TEST(PoseCovarianceFromInformation, InvertsOnlyTheObservableDirections) {
  Random rng(2);
  Eigen::Matrix<double, 6, 6> a;
  for (int i = 0; i < 36; ++i) a(i) = rng.Normal();
  const Eigen::Matrix<double, 6, 6> full = a.transpose() * a + Eigen::Matrix<double, 6, 6>::Identity();
  PoseCovariance cov;
  // Nothing unobservable: sigma^2 S^-1.
  ASSERT_TRUE(PoseCovarianceFromInformation(full, Eigen::MatrixXd::Zero(6, 0), 2.0, 1e-12, &cov));
  EXPECT_EQ(cov.num_observable, 6);
  EXPECT_EQ(cov.unobservable_directions.cols(), 0);
  EXPECT_LT((cov.covariance - 4.0 * full.inverse()).norm(), kExactTol * cov.covariance.norm());
  // An exact null direction n of S (as the central scale): the Moore-Penrose pseudo-inverse, zero along n.
  Eigen::Matrix<double, 6, 1> n;
  for (int i = 0; i < 6; ++i) n(i) = rng.Normal();
  n.normalize();
  const Eigen::Matrix<double, 6, 6> p = Eigen::Matrix<double, 6, 6>::Identity() - n * n.transpose();
  const Eigen::Matrix<double, 6, 6> singular = p * full * p;
  ASSERT_TRUE(PoseCovarianceFromInformation(singular, n, 1.0, 1e-12, &cov));
  EXPECT_EQ(cov.num_observable, 5);
  EXPECT_LT((cov.covariance * n).norm(), kExactTol);
  EXPECT_LT((cov.covariance - singular.completeOrthogonalDecomposition().pseudoInverse()).norm(),
            kExactTol * cov.covariance.norm());
  EXPECT_NEAR(std::abs(cov.unobservable_directions.col(0).dot(n)), 1.0, kExactTol);
  // A null direction that is not declared is found by the eigenvalue threshold and reported too.
  ASSERT_TRUE(PoseCovarianceFromInformation(singular, Eigen::MatrixXd::Zero(6, 0), 1.0, 1e-10, &cov));
  EXPECT_EQ(cov.num_observable, 5);
  ASSERT_EQ(cov.unobservable_directions.cols(), 1);
  EXPECT_NEAR(std::abs(cov.unobservable_directions.col(0).dot(n)), 1.0, 1e-6);
  // Bad input.
  EXPECT_FALSE(PoseCovarianceFromInformation(full, Eigen::MatrixXd::Zero(6, 0), 0.0, 1e-12, &cov));
  EXPECT_FALSE(PoseCovarianceFromInformation(Eigen::Matrix<double, 6, 6>::Zero(), Eigen::MatrixXd::Zero(6, 0), 1.0,
                                             1e-12, &cov));
}

// The refinement's covariance against ceres::Covariance (sparse QR over pose and points, which are full rank on
// their manifolds) on the same problem. (Not DENSE_SVD: in sanitizer builds our Eigen allocates differently from
// the prebuilt Ceres, and its SVD then frees memory our instantiation allocated.)
TEST(RefineCovariance, MatchesCeresCovarianceOnTheSameProblem) {
  constexpr double kRelTol = 1e-6;
  for (CameraClass c : {CameraClass::kNonCentral, CameraClass::kAxialFinite}) {
    SyntheticSceneOptions scene_options;
    scene_options.camera_class = c;
    scene_options.num_correspondences = 20;
    scene_options.noise_rad = kOnePixelRad;
    scene_options.seed = 5;
    const SyntheticScene scene = MakeSyntheticScene(scene_options);
    RefineOptions options;
    options.noise_sigma_rad = 1.0;  // the raw inverse information
    RefineResult result;
    ASSERT_TRUE(RefineRelativePose(options, scene.rays1, scene.rays2, c, scene.cam2_from_cam1, &result).ok());
    ASSERT_TRUE(result.has_covariance) << result.covariance_message;

    // Rebuild the problem at the optimum: pose (quaternion x Euclidean), homogeneous points (sphere, scale 1).
    const Eigen::Quaterniond q(result.cam2_from_cam1.rotation);
    double pose[7] = {q.x(), q.y(), q.z(), q.w(), result.cam2_from_cam1.translation.x(),
                      result.cam2_from_cam1.translation.y(), result.cam2_from_cam1.translation.z()};
    std::vector<Eigen::Vector4d> points = result.points1;
    ceres::Problem problem;
    problem.AddParameterBlock(pose, 7, CreatePoseManifold(c).release());
    for (size_t i = 0; i < points.size(); ++i) {
      problem.AddResidualBlock(GoldStandardAngularError::Create(scene.rays1[i], scene.rays2[i], 1.0), nullptr, pose,
                               points[i].data());
      problem.SetManifold(points[i].data(), new ceres::SphereManifold<4>);
    }
    Eigen::Matrix<double, 6, 6> expected;
    ASSERT_TRUE(testing_refine::CeresPoseCovariance(&problem, pose, &expected));
    EXPECT_LT((result.covariance.covariance - expected).norm(), kRelTol * expected.norm()) << CameraClassName(c);
  }
}

struct SpreadCase {
  CameraClass camera_class;
  RefineMode mode;
};

class CovarianceSpread : public ::testing::TestWithParam<SpreadCase> {};

// The reported covariance matches the spread of the estimates: over 200 trials at 1 px, the mean of
// e^T Sigma^+ e (e = [omega; dt] error of the estimate, Sigma^+ the pseudo-inverse: observable directions only)
// is within 15 % of the number of observable degrees of freedom. Sigma is scaled by the a-posteriori noise.
TEST_P(CovarianceSpread, NormalisedErrorsMatchTheObservableDof) {
  NCSFM_SKIP_STATISTICAL_TEST_UNDER_SANITIZERS();
  constexpr int kTrials = 200;
  constexpr double kRelTol = 0.15;
  const CameraClass c = GetParam().camera_class;
  const int dof = PoseTangentSize(c);
  SyntheticSceneOptions scene_options;
  scene_options.camera_class = c;
  scene_options.num_correspondences = 100;
  scene_options.random_local_frames = true;
  scene_options.seed = 8;
  const SyntheticScene scene = MakeSyntheticScene(scene_options);
  const Rigid3d& truth = scene.cam2_from_cam1;
  // The unobservable components keep their start values, so start from the truth moved along observable
  // directions only: the pose manifold at the truth (orthographic: the truth's leaf; central: |baseline|).
  const Eigen::Vector3d d = scene.rays1[0].direction.normalized();
  const std::unique_ptr<ceres::Manifold> manifold = CreatePoseManifold(c, d, d);
  const Eigen::Vector3d centre = scene.canonical_from_local.Inverse().translation;
  Random rng(31);
  double sum_nse = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::vector<Ray> rays1, rays2;
    if (c == CameraClass::kCentralInfinite) {
      std::vector<Eigen::Vector3d> points2;
      for (const Eigen::Vector3d& x : scene.points1) points2.push_back(truth * x);
      rays1 = AddOrthographicNoise(scene.rays1, scene.points1, kOnePixelRad, &rng);
      rays2 = AddOrthographicNoise(scene.rays2, points2, kOnePixelRad, &rng);
    } else {
      rays1 = AddDirectionNoise(scene.rays1, kOnePixelRad, &rng);
      rays2 = AddDirectionNoise(scene.rays2, kOnePixelRad, &rng);
    }
    // Start: in central-finite frames centred on the camera (as the refinement works) move by a random tangent
    // step; the manifold keeps |baseline| (central-finite) or beta, t3, t_par (central-infinite).
    const Rigid3d shift(Eigen::Matrix3d::Identity(), -centre);
    const Rigid3d centred = c == CameraClass::kCentralFinite ? shift * truth * shift.Inverse() : truth;
    const Eigen::Quaterniond q(centred.rotation);
    double x[7] = {q.x(), q.y(), q.z(), q.w(), centred.translation.x(), centred.translation.y(),
                   centred.translation.z()};
    Eigen::VectorXd delta(dof);
    for (int i = 0; i < dof; ++i) delta(i) = rng.Normal(0.0, 0.01);
    double y[7];
    ASSERT_TRUE(manifold->Plus(x, delta.data(), y));
    const Eigen::Matrix3d r = Eigen::Quaterniond(y[3], y[0], y[1], y[2]).normalized().toRotationMatrix();
    Rigid3d start(r, Eigen::Vector3d(y[4], y[5], y[6]));
    if (c == CameraClass::kCentralFinite) start = shift.Inverse() * start * shift;

    RefineOptions options;
    options.mode = GetParam().mode;
    RefineResult result;
    ASSERT_TRUE(RefineRelativePose(options, rays1, rays2, c, start, &result).ok());
    ASSERT_TRUE(result.has_covariance) << result.covariance_message;
    const PoseCovariance& cov = result.covariance;
    ASSERT_EQ(cov.num_observable, dof);
    ASSERT_EQ(cov.unobservable_directions.cols(), 6 - dof);
    if (6 - dof > 0) {
      EXPECT_LT((cov.covariance * cov.unobservable_directions).norm(), 1e-12 * cov.covariance.norm());
    }
    const Eigen::Matrix<double, 6, 1> e = PoseError(result.cam2_from_cam1, truth);
    sum_nse += e.dot(cov.covariance.completeOrthogonalDecomposition().pseudoInverse() * e);
  }
  const double mean_nse = sum_nse / kTrials;
  std::printf("[ spread   ] %s %s: mean normalised squared error %.3f for %d observable DOF\n", CameraClassName(c),
              GetParam().mode == RefineMode::kGoldStandard ? "gold" : "sampson", mean_nse, dof);
  EXPECT_NEAR(mean_nse / dof, 1.0, kRelTol);
}

INSTANTIATE_TEST_SUITE_P(
    SimpleNoiseClasses, CovarianceSpread,
    ::testing::Values(SpreadCase{CameraClass::kNonCentral, RefineMode::kGoldStandard},
                      SpreadCase{CameraClass::kAxialFinite, RefineMode::kGoldStandard},
                      SpreadCase{CameraClass::kCentralFinite, RefineMode::kGoldStandard},
                      SpreadCase{CameraClass::kCentralInfinite, RefineMode::kGoldStandard},
                      SpreadCase{CameraClass::kAxialInfinite, RefineMode::kGoldStandard},
                      SpreadCase{CameraClass::kXSlitFiniteFinite, RefineMode::kGoldStandard},
                      SpreadCase{CameraClass::kXSlitFiniteInfinite, RefineMode::kGoldStandard},
                      SpreadCase{CameraClass::kNonCentral, RefineMode::kSampson},
                      SpreadCase{CameraClass::kCentralInfinite, RefineMode::kSampson}),
    [](const ::testing::TestParamInfo<SpreadCase>& info) {
      std::string name = CameraClassName(info.param.camera_class);
      for (char& ch : name) {
        if (ch == '-') ch = '_';
      }
      return std::string(info.param.mode == RefineMode::kGoldStandard ? "gold_" : "sampson_") + name;
    });

// The pose moved by delta = [omega; dt] in the coordinates of PoseCovariance: R' = Exp(omega) R, t' = t + dt.
Rigid3d MovePose(const Rigid3d& pose, const Eigen::Matrix<double, 6, 1>& delta) {
  const Eigen::Vector3d w = delta.head<3>();
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(w.norm(), w.norm() > 0 ? w.normalized() : Eigen::Vector3d::UnitX()).toRotationMatrix();
  return Rigid3d(r * pose.rotation, pose.translation + delta.tail<3>());
}

// The largest |SampsonAngularError| over the ray pairs at `pose` (zero where every pair of rays meets).
double MaxSampsonResidual(const std::vector<Ray>& rays1, const std::vector<Ray>& rays2, const Rigid3d& pose) {
  const Eigen::Quaterniond q(pose.rotation);
  const double params_pose[7] = {q.x(), q.y(), q.z(), q.w(), pose.translation.x(), pose.translation.y(),
                                 pose.translation.z()};
  const double* params[1] = {params_pose};
  double worst = 0.0;
  for (size_t i = 0; i < rays1.size(); ++i) {
    std::unique_ptr<ceres::CostFunction> f(SampsonAngularError::Create(rays1[i], rays2[i]));
    double residual;
    EXPECT_TRUE(f->Evaluate(params, &residual, nullptr));
    worst = std::max(worst, std::abs(residual));
  }
  return worst;
}

TEST(UnobservablePoseDirections, AreNullMotionsOfTheNoiselessProblem) {
  // Moving the truth along a reported direction keeps every ray pair intersecting (zero Sampson residuals)
  // to first order; moving it along any other direction does not.
  constexpr double kStep = 1e-6;
  for (CameraClass c : {CameraClass::kCentralFinite, CameraClass::kCentralInfinite}) {
    SyntheticSceneOptions scene_options;
    scene_options.camera_class = c;
    scene_options.num_correspondences = 30;
    scene_options.random_local_frames = true;
    scene_options.seed = 4;
    const SyntheticScene scene = MakeSyntheticScene(scene_options);
    const Rigid3d& truth = scene.cam2_from_cam1;
    const Eigen::Vector3d centre = scene.canonical_from_local.Inverse().translation;
    const Eigen::Vector3d d = scene.rays1[0].direction.normalized();
    const Eigen::MatrixXd u = UnobservablePoseDirections(c, truth, centre, centre, d, d);
    ASSERT_EQ(u.cols(), c == CameraClass::kCentralFinite ? 1 : 3);
    EXPECT_LT((u.transpose() * u - Eigen::MatrixXd::Identity(u.cols(), u.cols())).norm(), 1e-12);
    auto max_residual = [&](const Eigen::Matrix<double, 6, 1>& motion) {
      return MaxSampsonResidual(scene.rays1, scene.rays2, MovePose(truth, kStep * motion));
    };
    for (int j = 0; j < u.cols(); ++j) {
      EXPECT_LT(max_residual(u.col(j)), 1e-3 * kStep) << CameraClassName(c) << " direction " << j;
    }
    // The observable complement moves the residuals at first order.
    const Eigen::MatrixXd q = Eigen::JacobiSVD<Eigen::MatrixXd>(u, Eigen::ComputeFullU).matrixU();
    for (int j = static_cast<int>(u.cols()); j < 6; ++j) {
      EXPECT_GT(max_residual(q.col(j)), 1e-2 * kStep) << CameraClassName(c) << " complement " << j;
    }
  }
}

// A pushbroom (x-slit finite + infinite) in its canonical frame: slit the z axis, every ray direction
// perpendicular to n = unit(0, -W, 1). The ray of point X leaves the slit at height (n . X) / n_z.
Ray PushbroomRay(const Eigen::Vector3d& n, const Eigen::Vector3d& x) {
  const Eigen::Vector3d origin(0.0, 0.0, n.dot(x) / n.z());
  return Ray(origin, (x - origin).normalized());
}

struct PushbroomPair {
  std::vector<Ray> rays1, rays2;
};

PushbroomPair MakePushbroomPair(const Eigen::Vector3d& n, const Rigid3d& cam2_from_cam1, int num_points, Random* rng) {
  PushbroomPair p;
  for (int i = 0; i < num_points; ++i) {
    const Eigen::Vector3d direction = rng->UnitVector3();  // one draw per statement
    const Eigen::Vector3d x = rng->Uniform(4.0, 9.0) * direction;
    p.rays1.push_back(PushbroomRay(n, x));
    p.rays2.push_back(PushbroomRay(n, cam2_from_cam1 * x));
  }
  return p;
}

// Pushbroom with R n = n (the planes of the two views' ray directions in coincidence): the rotation about n
// and the translation perpendicular to it are null motions of every ray pair, the other three are not; at a
// pose 0.01 rad away from coincidence nothing is reported.
TEST(UnobservablePoseDirections, PushbroomWithCoincidentPlanesLosesTheInPlaneMotion) {
  constexpr double kStep = 1e-6;
  Random rng(9);
  const Eigen::Vector3d n = Eigen::Vector3d(0.0, 0.7, 1.0).normalized();  // W = -0.7
  const Rigid3d degenerate(Eigen::AngleAxisd(0.6, n).toRotationMatrix(), Eigen::Vector3d(0.8, -0.3, 0.4));
  const PushbroomPair pair = MakePushbroomPair(n, degenerate, 30, &rng);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const Eigen::MatrixXd u = UnobservablePoseDirections(CameraClass::kXSlitFiniteInfinite, degenerate, zero, zero, n, n);
  ASSERT_EQ(u.cols(), 3);
  EXPECT_LT((u.transpose() * u - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  auto max_residual = [&](const Eigen::Matrix<double, 6, 1>& motion) {
    return MaxSampsonResidual(pair.rays1, pair.rays2, MovePose(degenerate, kStep * motion));
  };
  for (int j = 0; j < 3; ++j) EXPECT_LT(max_residual(u.col(j)), 1e-3 * kStep) << "direction " << j;
  const Eigen::MatrixXd q = Eigen::JacobiSVD<Eigen::MatrixXd>(u, Eigen::ComputeFullU).matrixU();
  for (int j = 3; j < 6; ++j) EXPECT_GT(max_residual(q.col(j)), 1e-2 * kStep) << "complement " << j;
  // Off coincidence (R n tilted by 0.01 rad) the pose is observable; the planes' normals may be given either way.
  const Rigid3d tilted(Eigen::AngleAxisd(0.01, n.unitOrthogonal()).toRotationMatrix() * degenerate.rotation,
                       degenerate.translation);
  EXPECT_EQ(UnobservablePoseDirections(CameraClass::kXSlitFiniteInfinite, tilted, zero, zero, n, n).cols(), 0);
  EXPECT_EQ(UnobservablePoseDirections(CameraClass::kXSlitFiniteInfinite, degenerate, zero, zero, n, -n).cols(), 3);
  EXPECT_TRUE(XSlitInfinitePlanesCoincide(degenerate, n, n));
  EXPECT_FALSE(XSlitInfinitePlanesCoincide(tilted, n, n));
  // Other classes are not affected by the normals passed.
  EXPECT_EQ(UnobservablePoseDirections(CameraClass::kXSlitFiniteFinite, degenerate, zero, zero, n, n).cols(), 0);
}

// Refinement of a pushbroom pair at the coincident-planes pose reports the lost motion (flags and covariance),
// and the covariance of a pair off coincidence has all six directions.
TEST(RefineCovariance, PushbroomWithCoincidentPlanesReportsTheLostMotion) {
  Random rng(10);
  const Eigen::Vector3d n = Eigen::Vector3d(0.0, 0.7, 1.0).normalized();
  const Rigid3d degenerate(Eigen::AngleAxisd(0.6, n).toRotationMatrix(), Eigen::Vector3d(0.8, -0.3, 0.4));
  const Rigid3d generic(Eigen::AngleAxisd(0.6, Eigen::Vector3d(1.0, 0.2, 0.3).normalized()).toRotationMatrix(),
                        Eigen::Vector3d(0.8, -0.3, 0.4));
  RefineOptions options;
  options.noise_sigma_rad = kOnePixelRad;  // noiseless data: the covariance at the given noise level
  for (const Rigid3d* pose : {&degenerate, &generic}) {
    const PushbroomPair pair = MakePushbroomPair(n, *pose, 40, &rng);
    RefineResult result;
    ASSERT_TRUE(RefineRelativePose(options, pair.rays1, pair.rays2, CameraClass::kXSlitFiniteInfinite, *pose, &result)
                    .ok());
    ASSERT_TRUE(result.has_covariance) << result.covariance_message;
    const bool coincident = pose == &degenerate;
    const unsigned lost = kRotationAboutInfiniteAxis | kTranslationTransverse;
    EXPECT_EQ(result.unobservable, coincident ? lost : 0u);
    EXPECT_EQ(result.covariance.num_observable, coincident ? 3 : 6);
    EXPECT_EQ(result.covariance.unobservable_directions.cols(), coincident ? 3 : 0);
  }
}

// A camera facing a small spherical mirror is nearly central: emulated by a non-central camera whose ray
// origins lie within 1 cm (a fresh origin per ray). Rotation stays as well determined as with a 0.5 m rig,
// but the scale of t is barely observable: its reported standard deviation is a large fraction of |t|, and
// matches the spread of |t| over repeated noise.
TEST(RefineCovariance, NearlyCentralCameraHasAWeakScale) {
  NCSFM_SKIP_STATISTICAL_TEST_UNDER_SANITIZERS();
  constexpr int kTrials = 200;
  auto refine_scene = [](double rig_radius, int trials, double* scale_std, double* rotation_std,
                         double* scale_rms_error, double* t_norm) {
    SyntheticCamera camera;
    camera.camera_class = CameraClass::kNonCentral;
    camera.rig_radius = rig_radius;  // rig_centres empty: a fresh origin per ray
    SyntheticSceneOptions scene_options;
    scene_options.num_correspondences = 100;
    scene_options.seed = 4;
    const SyntheticScene scene = MakeSyntheticScene(scene_options, camera);
    const Rigid3d& truth = scene.cam2_from_cam1;
    const Eigen::Vector3d t_hat = truth.translation.normalized();
    Random rng(6);
    double sum_var = 0.0, sum_rot_var = 0.0, sum_sq = 0.0;
    for (int trial = 0; trial < trials; ++trial) {
      const std::vector<Ray> rays1 = AddDirectionNoise(scene.rays1, kOnePixelRad, &rng);
      const std::vector<Ray> rays2 = AddDirectionNoise(scene.rays2, kOnePixelRad, &rng);
      RefineResult result;
      EXPECT_TRUE(RefineRelativePose(RefineOptions(), rays1, rays2, CameraClass::kNonCentral,
                                     PerturbPose(truth, 1.0 * kDegToRad, 0.02, &rng), &result)
                      .ok());
      EXPECT_TRUE(result.has_covariance);
      sum_var += t_hat.dot(result.covariance.covariance.bottomRightCorner<3, 3>() * t_hat);
      sum_rot_var += result.covariance.covariance.topLeftCorner<3, 3>().trace();
      const double scale_error = result.cam2_from_cam1.translation.dot(t_hat) - truth.translation.norm();
      sum_sq += scale_error * scale_error;
    }
    *scale_std = std::sqrt(sum_var / trials);
    *rotation_std = std::sqrt(sum_rot_var / trials);
    *scale_rms_error = std::sqrt(sum_sq / trials);
    *t_norm = truth.translation.norm();
  };
  double rig_scale, rig_rotation, rig_rms, rig_t;
  double mirror_scale, mirror_rotation, mirror_rms, mirror_t;
  refine_scene(0.5, 20, &rig_scale, &rig_rotation, &rig_rms, &rig_t);
  refine_scene(0.01, kTrials, &mirror_scale, &mirror_rotation, &mirror_rms, &mirror_t);
  std::printf("[ scale    ] origins within 0.5 m: std(|t|) %.4g (%.2f %% of |t| = %.3f), rotation std %.3g rad\n",
              rig_scale, 100.0 * rig_scale / rig_t, rig_t, rig_rotation);
  std::printf("[ scale    ] origins within 1 cm: std(|t|) %.4g (%.1f %% of |t|), rotation std %.3g rad; "
              "RMS |t| error over %d trials %.4g\n",
              mirror_scale, 100.0 * mirror_scale / mirror_t, mirror_rotation, kTrials, mirror_rms);
  EXPECT_GT(mirror_scale / mirror_t, 0.1);
  EXPECT_GT(mirror_scale, 20.0 * rig_scale);
  EXPECT_LT(mirror_rotation, 1.5 * rig_rotation);
  EXPECT_NEAR(mirror_rms / mirror_scale, 1.0, 0.25);
}

}  // namespace
}  // namespace ncsfm
