#include "ncsfm/refine/cost_functions.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <ceres/ceres.h>
#include <ceres/sphere_manifold.h>
#include <gtest/gtest.h>

#include "ncsfm/refine/manifolds.h"
#include "ncsfm/testing/synthetic_scene.h"
#include "refine_test_utils.h"

namespace ncsfm {
namespace {

using testing_refine::AddDirectionNoise;

constexpr double kExactTol = 1e-12;            // residuals that are exact in exact arithmetic
constexpr double kJacobianTol = 1e-7;  // autodiff vs central differences (step 1e-6), relative to max(1, |J|)

std::vector<double> PoseBlock(const Rigid3d& pose) {
  const Eigen::Quaterniond q(pose.rotation);
  return {q.x(), q.y(), q.z(), q.w(), pose.translation.x(), pose.translation.y(), pose.translation.z()};
}

// Homogeneous point (X, L) / |(X, L)| * positive factor, as GoldStandardAngularError takes it with scale L.
Eigen::Vector4d Homogeneous(const Eigen::Vector3d& x, double scale) {
  Eigen::Vector4d h;
  h << x, scale;
  return 1.7 * h.normalized();
}
constexpr double kPointScale = 2.5;

TEST(AngleVector, NormIsTheAngleAndDirectionIsTheTangent) {
  Random rng(1);
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::Vector3d direction = rng.NormalVector3();  // one draw per statement
    const Ray ray(rng.NormalVector3(), direction);
    const internal::ObservedRay obs(ray);
    EXPECT_NEAR(obs.u.cross(obs.v).dot(obs.direction), 1.0, kExactTol);
    // Any direction, including behind the ray (angles up to pi).
    const Eigen::Vector3d p = rng.NormalVector3(3.0);
    double r[2];
    ASSERT_TRUE(internal::AngleVector(obs, p.data(), r));
    const double angle = AngleBetweenVectors(ray.direction, p);
    EXPECT_NEAR(std::hypot(r[0], r[1]), angle, kExactTol);
    // The angle vector points along the tangent component of p.
    const Eigen::Vector3d tangent = r[0] * obs.u + r[1] * obs.v;
    const Eigen::Vector3d p_perp = p - obs.direction * obs.direction.dot(p);
    EXPECT_NEAR(tangent.normalized().dot(p_perp.normalized()), 1.0, kExactTol);
  }
}

TEST(AngleVector, SeriesBranchIsContinuousAndExactAtZero) {
  const internal::ObservedRay obs(Ray(Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(0.3, -0.4, 2.0)));
  for (double angle : {0.0, 1e-9, 1e-5, 0.99e-4, 1.01e-4, 1e-3}) {
    // p at exactly `angle` from d, on both sides of the series threshold (x^2 = 1e-8, i.e. angle ~ 1e-4).
    const Eigen::Vector3d p = 4.0 * (std::cos(angle) * obs.direction + std::sin(angle) * obs.v);
    double r[2];
    ASSERT_TRUE(internal::AngleVector(obs, p.data(), r));
    EXPECT_NEAR(r[0], 0.0, 1e-15);
    EXPECT_NEAR(r[1], angle, 1e-16 + 1e-13 * angle) << "angle " << angle;
  }
  // Undefined at p = 0 and straight behind the ray.
  double r[2];
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const Eigen::Vector3d behind = -obs.direction;
  EXPECT_FALSE(internal::AngleVector(obs, zero.data(), r));
  EXPECT_FALSE(internal::AngleVector(obs, behind.data(), r));
}

class CostFunctionsOnScenes : public ::testing::TestWithParam<CameraClass> {};

TEST_P(CostFunctionsOnScenes, ZeroAtTheTruthAndAnglesOffIt) {
  SyntheticSceneOptions options;
  options.camera_class = GetParam();
  options.num_correspondences = 40;
  options.random_local_frames = true;
  options.seed = 11;
  const SyntheticScene scene = MakeSyntheticScene(options);
  const std::vector<double> pose = PoseBlock(scene.cam2_from_cam1);
  Random rng(5);
  for (size_t i = 0; i < scene.rays1.size(); ++i) {
    std::unique_ptr<ceres::CostFunction> gold(
        GoldStandardAngularError::Create(scene.rays1[i], scene.rays2[i], kPointScale));
    std::unique_ptr<ceres::CostFunction> sampson(SampsonAngularError::Create(scene.rays1[i], scene.rays2[i]));
    Eigen::Vector3d x = scene.points1[i];
    Eigen::Vector4d h = Homogeneous(x, kPointScale);
    const double* params[2] = {pose.data(), h.data()};
    double r[4];
    ASSERT_TRUE(gold->Evaluate(params, r, nullptr));
    for (double v : r) EXPECT_NEAR(v, 0.0, kExactTol);
    double s;
    ASSERT_TRUE(sampson->Evaluate(params, &s, nullptr));
    EXPECT_NEAR(s, 0.0, kExactTol);
    // Moving the point: the residual pairs are the angles seen from each ray's origin.
    x += rng.NormalVector3(0.05);
    h = Homogeneous(x, kPointScale);
    ASSERT_TRUE(gold->Evaluate(params, r, nullptr));
    const Eigen::Vector3d x2 = scene.cam2_from_cam1 * x;
    EXPECT_NEAR(std::hypot(r[0], r[1]), AngleBetweenVectors(scene.rays1[i].direction, x - scene.rays1[i].origin),
                kExactTol);
    EXPECT_NEAR(std::hypot(r[2], r[3]), AngleBetweenVectors(scene.rays2[i].direction, x2 - scene.rays2[i].origin),
                kExactTol);
    // A point at infinity in direction v is seen along v from every origin.
    const Eigen::Vector3d v = rng.UnitVector3();
    h << v, 0.0;
    ASSERT_TRUE(gold->Evaluate(params, r, nullptr));
    EXPECT_NEAR(std::hypot(r[0], r[1]), AngleBetweenVectors(scene.rays1[i].direction, v), kExactTol);
    EXPECT_NEAR(std::hypot(r[2], r[3]),
                AngleBetweenVectors(scene.rays2[i].direction, scene.cam2_from_cam1.rotation * v), kExactTol);
  }
}

// Largest |J_autodiff - J_numeric| / max(1, |J_autodiff|_max) over all parameter blocks of `cost` at `params`,
// both in the tangent spaces of `manifolds` (nullptr: Euclidean). The numeric Jacobian is the central difference
// of the residuals along x ⊞ (±h e_j). (ceres::GradientChecker is not used: it always applies Ridders' method
// in the AMBIENT space, and on these functions its estimates of the quaternion columns were off by up to 50%
// while tangent-space central differences agree with autodiff to 1e-9.)
double TangentJacobianError(const ceres::CostFunction& cost, const std::vector<double*>& params,
                            const std::vector<const ceres::Manifold*>& manifolds) {
  constexpr double kStep = 1e-6;
  const int m = cost.num_residuals();
  const std::vector<int32_t>& sizes = cost.parameter_block_sizes();
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> ambient(sizes.size());
  std::vector<double*> jacobians(sizes.size());
  for (size_t b = 0; b < sizes.size(); ++b) {
    ambient[b].resize(m, sizes[b]);
    jacobians[b] = ambient[b].data();
  }
  Eigen::VectorXd r0(m);
  EXPECT_TRUE(cost.Evaluate(params.data(), r0.data(), jacobians.data()));
  double worst = 0.0;
  for (size_t b = 0; b < sizes.size(); ++b) {
    const ceres::Manifold* manifold = manifolds[b];
    const int ambient_size = sizes[b];
    const int tangent_size = manifold ? manifold->TangentSize() : ambient_size;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> plus(ambient_size, tangent_size);
    if (manifold) {
      EXPECT_TRUE(manifold->PlusJacobian(params[b], plus.data()));
    } else {
      plus.setIdentity();
    }
    const Eigen::MatrixXd analytic = ambient[b] * plus;
    Eigen::MatrixXd numeric(m, tangent_size);
    const std::vector<double> x0(params[b], params[b] + ambient_size);
    for (int j = 0; j < tangent_size; ++j) {
      Eigen::VectorXd r_plus(m), r_minus(m);
      for (double sign : {1.0, -1.0}) {
        Eigen::VectorXd delta = Eigen::VectorXd::Zero(tangent_size);
        delta(j) = sign * kStep;
        std::vector<double> moved(ambient_size);
        if (manifold) {
          EXPECT_TRUE(manifold->Plus(x0.data(), delta.data(), moved.data()));
        } else {
          for (int i = 0; i < ambient_size; ++i) moved[i] = x0[i] + delta(i);
        }
        std::copy(moved.begin(), moved.end(), params[b]);
        EXPECT_TRUE(cost.Evaluate(params.data(), sign > 0 ? r_plus.data() : r_minus.data(), nullptr));
      }
      std::copy(x0.begin(), x0.end(), params[b]);
      numeric.col(j) = (r_plus - r_minus) / (2.0 * kStep);
    }
    worst = std::max(worst, (analytic - numeric).cwiseAbs().maxCoeff() /
                                std::max(1.0, analytic.cwiseAbs().maxCoeff()));
  }
  return worst;
}

// Autodiff Jacobians against finite differences, in the tangent space of the pose manifold, at random poses
// and points and at the truth (small residuals; zero for view 1 of the central-infinite scene, where
// AngleVector uses its series).
TEST_P(CostFunctionsOnScenes, JacobiansMatchFiniteDifferences) {
  SyntheticSceneOptions options;
  options.camera_class = GetParam();
  options.num_correspondences = 10;
  options.noise_rad = 1e-3;
  options.seed = 12;
  const SyntheticScene scene = MakeSyntheticScene(options);
  const std::unique_ptr<ceres::Manifold> pose_manifold = CreatePoseManifold(
      GetParam(), scene.rays1[0].direction, scene.rays2[0].direction);
  const ceres::SphereManifold<4> point_manifold;
  Random rng(6);
  for (size_t i = 0; i < scene.rays1.size(); ++i) {
    for (int variant = 0; variant < 3; ++variant) {
      const Rigid3d pose_value = variant == 0 ? scene.cam2_from_cam1
                                              : testing_refine::PerturbPose(scene.cam2_from_cam1, 0.1, 0.2, &rng);
      std::vector<double> pose = PoseBlock(pose_value);
      Eigen::Vector3d x = scene.points1[i];
      if (variant == 1) x += rng.NormalVector3(0.3);
      if (variant == 2) x = scene.rays1[i].origin + 5.0 * scene.rays1[i].direction.normalized();  // on ray 1
      Eigen::Vector4d h = Homogeneous(x, kPointScale);
      if (variant == 1 && i % 2 == 1) h << rng.UnitVector3(), 0.0;  // a point at infinity
      std::unique_ptr<ceres::CostFunction> gold(
          GoldStandardAngularError::Create(scene.rays1[i], scene.rays2[i], kPointScale));
      std::unique_ptr<ceres::CostFunction> sampson(SampsonAngularError::Create(scene.rays1[i], scene.rays2[i]));
      EXPECT_LT(TangentJacobianError(*gold, {pose.data(), h.data()}, {pose_manifold.get(), &point_manifold}),
                kJacobianTol) << "correspondence " << i << " variant " << variant;
      EXPECT_LT(TangentJacobianError(*sampson, {pose.data()}, {pose_manifold.get()}), kJacobianTol)
          << "correspondence " << i << " variant " << variant;
    }
  }
}

// The analytic halves the refinement uses (GoldStandardView1AngularError, GoldStandardView2AngularError) against
// automatic differentiation of the whole functor (GoldStandardAngularError::Create), in the AMBIENT coordinates
// both report: residuals and every Jacobian entry agree to rounding (both differentiate the same formulas). At the
// truth (series branch of AngleVector where a residual is ~0), at perturbed poses and points, at points at
// infinity, (nearly) behind ray 1 (angles near pi), and with a non-unit quaternion (Ceres evaluates unit ones
// only, but the formulas must agree everywhere).
TEST_P(CostFunctionsOnScenes, AnalyticGoldStandardHalvesMatchAutoDiff) {
  constexpr double kAgreementTol = 1e-11;  // relative to max(1, |J|_max)
  SyntheticSceneOptions options;
  options.camera_class = GetParam();
  options.num_correspondences = 20;
  options.noise_rad = 1e-3;
  options.random_local_frames = true;
  options.seed = 13;
  const SyntheticScene scene = MakeSyntheticScene(options);
  Random rng(8);
  int evaluated = 0;
  auto relative_difference = [](const auto& a, const auto& b) {
    return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
  };
  for (size_t i = 0; i < scene.rays1.size(); ++i) {
    for (int variant = 0; variant < 5; ++variant) {
      const Rigid3d pose_value = variant == 0 ? scene.cam2_from_cam1
                                              : testing_refine::PerturbPose(scene.cam2_from_cam1, 0.1, 0.2, &rng);
      std::vector<double> pose = PoseBlock(pose_value);
      if (variant == 4) {
        for (int j = 0; j < 4; ++j) pose[j] *= 1.3;
      }
      Eigen::Vector4d h = Homogeneous(scene.points1[i], kPointScale);
      if (variant == 1) h = Homogeneous(scene.points1[i] + rng.NormalVector3(0.3), kPointScale);
      if (variant == 2) h << rng.UnitVector3(), 0.0;  // at infinity
      if (variant == 3) {
        h = Homogeneous(scene.rays1[i].origin - 3.0 * scene.rays1[i].direction.normalized() + rng.NormalVector3(0.01),
                        kPointScale);  // (nearly) behind ray 1
      }
      std::unique_ptr<ceres::CostFunction> autodiff(
          GoldStandardAngularError::Create(scene.rays1[i], scene.rays2[i], kPointScale));
      const GoldStandardView1AngularError view1(scene.rays1[i], kPointScale);
      const GoldStandardView2AngularError view2(scene.rays2[i], kPointScale);
      const double* params[2] = {pose.data(), h.data()};
      Eigen::Matrix<double, 4, kPoseBlockSize, Eigen::RowMajor> jp_ref;
      Eigen::Matrix<double, 4, 4, Eigen::RowMajor> jh_ref;
      double* jac_ref[2] = {jp_ref.data(), jh_ref.data()};
      Eigen::Vector4d r_ref;
      const bool ok_ref = autodiff->Evaluate(params, r_ref.data(), jac_ref);
      Eigen::Matrix<double, 2, 4, Eigen::RowMajor> jh1, jh2;
      Eigen::Matrix<double, 2, kPoseBlockSize, Eigen::RowMajor> jp2;
      double* jac1[1] = {jh1.data()};
      double* jac2[2] = {jp2.data(), jh2.data()};
      Eigen::Vector4d r;
      const double* params1[1] = {h.data()};
      const bool ok1 = view1.Evaluate(params1, r.data(), jac1);
      const bool ok2 = view2.Evaluate(params, r.data() + 2, jac2);
      ASSERT_EQ(ok1 && ok2, ok_ref) << "correspondence " << i << " variant " << variant;
      if (!ok_ref) continue;
      ++evaluated;
      EXPECT_LT((r - r_ref).cwiseAbs().maxCoeff(), 1e-14) << "correspondence " << i << " variant " << variant;
      EXPECT_LT(relative_difference(jh1, jh_ref.topRows<2>()), kAgreementTol)
          << "view-1 point Jacobian, correspondence " << i << " variant " << variant;
      EXPECT_LT(relative_difference(jp2, jp_ref.bottomRows<2>()), kAgreementTol)
          << "view-2 pose Jacobian, correspondence " << i << " variant " << variant;
      EXPECT_LT(relative_difference(jh2, jh_ref.bottomRows<2>()), kAgreementTol)
          << "view-2 point Jacobian, correspondence " << i << " variant " << variant;
      EXPECT_EQ(jp_ref.topRows<2>().cwiseAbs().maxCoeff(), 0.0);  // view 1 does not see the pose
      // One Jacobian requested at a time (Ceres does that for constant blocks).
      double* only_point[2] = {nullptr, jh2.data()};
      jh2.setConstant(7.0);
      ASSERT_TRUE(view2.Evaluate(params, r.data() + 2, only_point));
      EXPECT_LT(relative_difference(jh2, jh_ref.bottomRows<2>()), kAgreementTol);
      double* only_pose[2] = {jp2.data(), nullptr};
      jp2.setConstant(7.0);
      ASSERT_TRUE(view2.Evaluate(params, r.data() + 2, only_pose));
      EXPECT_LT(relative_difference(jp2, jp_ref.bottomRows<2>()), kAgreementTol);
    }
  }
  EXPECT_GE(evaluated, 95);  // of 100: only exactly antipodal directions are not evaluable
}

// The analytic planar halves (PlanarGoldStandardView1/2AngularError) against automatic differentiation of
// PlanarGoldStandardAngularError, ambient coordinates: at the truth (plane parameters 0, the true points' plane
// coordinates), at perturbed poses, planes and points, with a non-unit quaternion.
TEST_P(CostFunctionsOnScenes, AnalyticPlanarHalvesMatchAutoDiff) {
  constexpr double kAgreementTol = 1e-11;  // relative to max(1, |J|_max)
  SyntheticSceneOptions options;
  options.camera_class = GetParam();
  options.num_correspondences = 20;
  options.planar_scene = true;
  options.random_local_frames = true;
  options.seed = 17;
  const SyntheticScene scene = MakeSyntheticScene(options);
  // The reference plane through three of the (coplanar) points.
  PlaneReference ref;
  ref.n0 = (scene.points1[1] - scene.points1[0]).cross(scene.points1[2] - scene.points1[0]).normalized();
  ref.c0 = scene.points1[0];
  ref.u0 = ref.n0.unitOrthogonal();
  ref.v0 = ref.n0.cross(ref.u0);
  Random rng(9);
  auto relative_difference = [](const auto& a, const auto& b) {
    return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
  };
  int evaluated = 0;
  for (size_t i = 0; i < scene.rays1.size(); ++i) {
    for (int variant = 0; variant < 4; ++variant) {
      const Rigid3d pose_value = variant == 0 ? scene.cam2_from_cam1
                                              : testing_refine::PerturbPose(scene.cam2_from_cam1, 0.1, 0.2, &rng);
      std::vector<double> pose = PoseBlock(pose_value);
      if (variant == 3) {
        for (int j = 0; j < 4; ++j) pose[j] *= 1.3;
      }
      const Eigen::Vector3d d = scene.points1[i] - ref.c0;
      double plane[3] = {0.0, 0.0, 0.0};
      double ab[2] = {ref.u0.dot(d), ref.v0.dot(d)};
      if (variant > 0) {
        for (double& p : plane) p += rng.Normal(0.0, 0.05);
        for (double& c : ab) c += rng.Normal(0.0, 0.3);
      }
      std::unique_ptr<ceres::CostFunction> autodiff(
          PlanarGoldStandardAngularError::Create(scene.rays1[i], scene.rays2[i], ref.c0, ref.u0, ref.v0, ref.n0));
      const PlanarGoldStandardView1AngularError view1(scene.rays1[i], ref);
      const PlanarGoldStandardView2AngularError view2(scene.rays2[i], ref);
      const double* params[3] = {pose.data(), plane, ab};
      Eigen::Matrix<double, 4, kPoseBlockSize, Eigen::RowMajor> jp_ref;
      Eigen::Matrix<double, 4, 3, Eigen::RowMajor> jq_ref;
      Eigen::Matrix<double, 4, 2, Eigen::RowMajor> jab_ref;
      double* jac_ref[3] = {jp_ref.data(), jq_ref.data(), jab_ref.data()};
      Eigen::Vector4d r_ref;
      const bool ok_ref = autodiff->Evaluate(params, r_ref.data(), jac_ref);
      Eigen::Matrix<double, 2, 3, Eigen::RowMajor> jq1, jq2;
      Eigen::Matrix<double, 2, 2, Eigen::RowMajor> jab1, jab2;
      Eigen::Matrix<double, 2, kPoseBlockSize, Eigen::RowMajor> jp2;
      double* jac1[2] = {jq1.data(), jab1.data()};
      double* jac2[3] = {jp2.data(), jq2.data(), jab2.data()};
      const double* params1[2] = {plane, ab};
      Eigen::Vector4d r;
      const bool ok1 = view1.Evaluate(params1, r.data(), jac1);
      const bool ok2 = view2.Evaluate(params, r.data() + 2, jac2);
      ASSERT_EQ(ok1 && ok2, ok_ref) << "correspondence " << i << " variant " << variant;
      if (!ok_ref) continue;
      ++evaluated;
      EXPECT_LT((r - r_ref).cwiseAbs().maxCoeff(), 1e-14) << "correspondence " << i << " variant " << variant;
      if (variant == 0) {
        EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-9);  // noiseless, at the truth
      }
      EXPECT_LT(relative_difference(jq1, jq_ref.topRows<2>()), kAgreementTol) << i << " " << variant;
      EXPECT_LT(relative_difference(jab1, jab_ref.topRows<2>()), kAgreementTol) << i << " " << variant;
      EXPECT_LT(relative_difference(jp2, jp_ref.bottomRows<2>()), kAgreementTol) << i << " " << variant;
      EXPECT_LT(relative_difference(jq2, jq_ref.bottomRows<2>()), kAgreementTol) << i << " " << variant;
      EXPECT_LT(relative_difference(jab2, jab_ref.bottomRows<2>()), kAgreementTol) << i << " " << variant;
      EXPECT_EQ(jp_ref.topRows<2>().cwiseAbs().maxCoeff(), 0.0);  // view 1 does not see the pose
      // One Jacobian at a time.
      double* only_ab[3] = {nullptr, nullptr, jab2.data()};
      jab2.setConstant(7.0);
      ASSERT_TRUE(view2.Evaluate(params, r.data() + 2, only_ab));
      EXPECT_LT(relative_difference(jab2, jab_ref.bottomRows<2>()), kAgreementTol);
    }
  }
  EXPECT_GE(evaluated, 76);  // of 80
}

INSTANTIATE_TEST_SUITE_P(AllClasses, CostFunctionsOnScenes, ::testing::ValuesIn(kAllCameraClasses),
                         [](const ::testing::TestParamInfo<CameraClass>& info) {
                           std::string name = CameraClassName(info.param);
                           for (char& c : name) {
                             if (c == '-') c = '_';
                           }
                           return name;
                         });

// The Sampson residual is the first-order approximation of the gold-standard error with the point optimised:
// |s| = min_X sqrt(theta1^2 + theta2^2) (1 + O(sigma)), at the true pose.
TEST(SampsonAngularError, ApproximatesTheOptimalGoldStandardError) {
  constexpr double kSigma = 1e-3;
  constexpr double kRelTol = 2e-2;
  for (CameraClass c : {CameraClass::kNonCentral, CameraClass::kAxialFinite, CameraClass::kCentralFinite}) {
    SyntheticSceneOptions options;
    options.camera_class = c;
    options.num_correspondences = 30;
    options.seed = 21;
    const SyntheticScene scene = MakeSyntheticScene(options);
    Random rng(7);
    const std::vector<Ray> rays1 = AddDirectionNoise(scene.rays1, kSigma, &rng);
    const std::vector<Ray> rays2 = AddDirectionNoise(scene.rays2, kSigma, &rng);
    std::vector<double> pose = PoseBlock(scene.cam2_from_cam1);
    for (size_t i = 0; i < rays1.size(); ++i) {
      // Optimise the point alone (pose constant).
      Eigen::Vector4d h = Homogeneous(scene.points1[i], kPointScale);
      ceres::Problem problem;
      problem.AddResidualBlock(GoldStandardAngularError::Create(rays1[i], rays2[i], kPointScale), nullptr,
                               pose.data(), h.data());
      problem.SetManifold(h.data(), new ceres::SphereManifold<4>);
      problem.SetParameterBlockConstant(pose.data());
      ceres::Solver::Options solver_options;
      solver_options.linear_solver_type = ceres::DENSE_QR;
      solver_options.function_tolerance = 1e-14;
      solver_options.logging_type = ceres::SILENT;
      ceres::Solver::Summary summary;
      ceres::Solve(solver_options, &problem, &summary);
      const double gold_error = std::sqrt(2.0 * summary.final_cost);
      std::unique_ptr<ceres::CostFunction> sampson(SampsonAngularError::Create(rays1[i], rays2[i]));
      const double* params[1] = {pose.data()};
      double s;
      ASSERT_TRUE(sampson->Evaluate(params, &s, nullptr));
      EXPECT_NEAR(std::abs(s), gold_error, kRelTol * gold_error + 1e-9)
          << CameraClassName(c) << " correspondence " << i;
    }
  }
}

// Both residuals are angles: scaling the whole scene (origins, points, t, and the point scale) leaves them
// unchanged.
TEST(CostFunctions, InvariantToTheSceneScale) {
  constexpr double kScale = 7.5;
  SyntheticSceneOptions options;
  options.num_correspondences = 20;
  options.noise_rad = 1e-3;
  options.seed = 31;
  const SyntheticScene scene = MakeSyntheticScene(options);
  Random rng(3);
  const Rigid3d pose = testing_refine::PerturbPose(scene.cam2_from_cam1, 0.02, 0.05, &rng);
  Rigid3d scaled_pose = pose;
  scaled_pose.translation *= kScale;
  const std::vector<double> p = PoseBlock(pose), p_scaled = PoseBlock(scaled_pose);
  for (size_t i = 0; i < scene.rays1.size(); ++i) {
    const Ray r1 = scene.rays1[i], r2 = scene.rays2[i];
    const Ray s1(kScale * r1.origin, r1.direction), s2(kScale * r2.origin, r2.direction);
    const Eigen::Vector3d x = scene.points1[i] + Eigen::Vector3d(0.01, -0.02, 0.03);
    Eigen::Vector4d h = Homogeneous(x, kPointScale);
    Eigen::Vector4d hs = Homogeneous(kScale * x, kScale * kPointScale);
    std::unique_ptr<ceres::CostFunction> gold(GoldStandardAngularError::Create(r1, r2, kPointScale));
    std::unique_ptr<ceres::CostFunction> gold_scaled(GoldStandardAngularError::Create(s1, s2, kScale * kPointScale));
    std::unique_ptr<ceres::CostFunction> sampson(SampsonAngularError::Create(r1, r2));
    std::unique_ptr<ceres::CostFunction> sampson_scaled(SampsonAngularError::Create(s1, s2));
    const double* a[2] = {p.data(), h.data()};
    const double* b[2] = {p_scaled.data(), hs.data()};
    double ra[4], rb[4], sa, sb;
    ASSERT_TRUE(gold->Evaluate(a, ra, nullptr));
    ASSERT_TRUE(gold_scaled->Evaluate(b, rb, nullptr));
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(ra[j], rb[j], kExactTol);
    ASSERT_TRUE(sampson->Evaluate(a, &sa, nullptr));
    ASSERT_TRUE(sampson_scaled->Evaluate(b, &sb, nullptr));
    EXPECT_NEAR(sa, sb, kExactTol);
  }
}

}  // namespace
}  // namespace ncsfm
