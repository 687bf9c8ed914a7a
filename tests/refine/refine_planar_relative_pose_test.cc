#include "ncsfm/refine/refine_planar_relative_pose.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <ceres/covariance.h>
#include <ceres/problem.h>
#include <ceres/product_manifold.h>
#include <gtest/gtest.h>
#include <opengv/relative_pose/NoncentralRelativeAdapter.hpp>
#include <opengv/relative_pose/methods.hpp>

#include "ncsfm/refine/cost_functions.h"
#include "ncsfm/refine/refine_relative_pose.h"
#include "ncsfm/testing/sanitizers.h"
#include "ncsfm/testing/synthetic_scene.h"
#include "refine_test_utils.h"

namespace ncsfm {
namespace {

using testing_refine::AddDirectionNoise;
using testing_refine::kDegToRad;
using testing_refine::kOnePixelRad;
using testing_refine::PerturbPose;
using testing_refine::PoseError;

// A noiseless planar scene (MakeSyntheticScene: a 2-camera rig for axial-finite, 4 centres for non-central).
SyntheticScene PlanarScene(CameraClass camera_class, int n, uint64_t seed) {
  SyntheticSceneOptions options;
  options.camera_class = camera_class;
  options.num_correspondences = n;
  options.planar_scene = true;
  options.random_local_frames = true;
  options.seed = seed;
  return MakeSyntheticScene(options);
}

ScenePlane TruePlane(const SyntheticScene& scene) {
  // Three of the (noiseless, coplanar) points fix it.
  const Eigen::Vector3d& a = scene.points1[0];
  ScenePlane plane;
  plane.normal = (scene.points1[1] - a).cross(scene.points1[2] - a).normalized();
  plane.distance = plane.normal.dot(a);
  return plane;
}

// The plane tilted by angle_rad about a random axis in it and moved by shift along its normal.
ScenePlane PerturbPlane(const ScenePlane& plane, double angle_rad, double shift, Random* rng) {
  const Eigen::Vector3d axis = plane.normal.cross(rng->UnitVector3()).normalized();
  ScenePlane p;
  p.normal = Eigen::AngleAxisd(angle_rad, axis) * plane.normal;
  p.distance = plane.distance + shift;
  return p;
}

double RotationErrorDeg(const Rigid3d& a, const Rigid3d& b) {
  return RotationAngleBetween(a.rotation, b.rotation) / kDegToRad;
}

class NoiselessPlanarRefinement : public ::testing::TestWithParam<CameraClass> {};

TEST_P(NoiselessPlanarRefinement, ConvergesToTheTruth) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const SyntheticScene scene = PlanarScene(GetParam(), 40, seed);
    const Rigid3d& truth = scene.cam2_from_cam1;
    const ScenePlane plane = TruePlane(scene);
    Random rng(seed);
    const Rigid3d start = PerturbPose(truth, 1.0 * kDegToRad, 0.03, &rng);
    const ScenePlane plane_start = PerturbPlane(plane, 1.0 * kDegToRad, 0.02 * plane.distance, &rng);
    PlanarRefineOptions options;
    options.noise_sigma_rad = kOnePixelRad;  // the cost is zero: the covariance needs a noise level
    PlanarRefineResult result;
    ASSERT_TRUE(
        RefinePlanarRelativePose(options, scene.rays1, scene.rays2, GetParam(), start, plane_start, &result).ok());
    EXPECT_LT(RotationErrorDeg(result.cam2_from_cam1, truth), 1e-8) << seed;
    EXPECT_LT((result.cam2_from_cam1.translation - truth.translation).norm(), 1e-8 * truth.translation.norm())
        << seed;
    const double sign = result.plane.normal.dot(plane.normal) > 0.0 ? 1.0 : -1.0;
    EXPECT_LT((sign * result.plane.normal - plane.normal).norm(), 1e-8) << seed;
    EXPECT_NEAR(sign * result.plane.distance, plane.distance, 1e-8 * std::abs(plane.distance)) << seed;
    ASSERT_EQ(result.points1.size(), scene.points1.size());
    for (size_t i = 0; i < scene.points1.size(); ++i) {
      EXPECT_LT((result.points1[i] - scene.points1[i]).norm(), 1e-7) << seed << " " << i;
      EXPECT_LT(result.angular_errors_rad[i], 1e-9);
    }
    EXPECT_LT(result.final_cost, 1e-18);
    EXPECT_GT(result.initial_cost, 1e-8);
    ASSERT_TRUE(result.has_covariance) << result.covariance_message;
    EXPECT_EQ(result.covariance.num_observable, 6);
  }
}

std::string ClassName(const ::testing::TestParamInfo<CameraClass>& info) {
  std::string name = CameraClassName(info.param);
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(ScaleObservableClasses, NoiselessPlanarRefinement,
                         ::testing::Values(CameraClass::kNonCentral, CameraClass::kAxialFinite,
                                           CameraClass::kXSlitFiniteFinite),
                         ClassName);

// Over 100 noisy planar scenes of a 2-camera rig (N = 50, from a start 1 deg off): the errors grow in proportion
// to the noise, the reported covariance matches their spread (mean normalised squared error within 15% of the 6
// DOF), and they are smaller than those of the unconstrained gold standard (RefineRelativePose) and of OpenGV's
// optimize_nonlinear on the same data and start: the plane adds a constraint per correspondence.
TEST(PlanarRefinement, NoiseCovarianceAndComparison) {
  NCSFM_SKIP_STATISTICAL_TEST_UNDER_SANITIZERS();
  constexpr int kTrials = 100;
  double rms_rot[2] = {0.0, 0.0};
  double nees = 0.0, rms_rot_free = 0.0, rms_rot_opengv = 0.0, rms_t = 0.0, rms_t_free = 0.0, rms_t_opengv = 0.0;
  for (int level = 0; level < 2; ++level) {
    const double sigma = (level + 1) * kOnePixelRad;
    for (int trial = 0; trial < kTrials; ++trial) {
      const SyntheticScene scene = PlanarScene(CameraClass::kAxialFinite, 50, 100 + trial);
      const Rigid3d& truth = scene.cam2_from_cam1;
      Random rng(500 + trial);
      const std::vector<Ray> rays1 = AddDirectionNoise(scene.rays1, sigma, &rng);
      const std::vector<Ray> rays2 = AddDirectionNoise(scene.rays2, sigma, &rng);
      const Rigid3d start = PerturbPose(truth, 1.0 * kDegToRad, 0.03, &rng);
      PlanarRefineOptions options;
      options.noise_sigma_rad = sigma;
      PlanarRefineResult result;
      ASSERT_TRUE(RefinePlanarRelativePose(options, rays1, rays2, CameraClass::kAxialFinite, start, TruePlane(scene),
                                           &result)
                      .ok());
      const double rot = RotationErrorDeg(result.cam2_from_cam1, truth);
      rms_rot[level] += rot * rot / kTrials;
      if (level > 0) continue;
      ASSERT_TRUE(result.has_covariance);
      const Eigen::Matrix<double, 6, 1> e = PoseError(result.cam2_from_cam1, truth);
      nees += e.dot(result.covariance.covariance.ldlt().solve(e)) / kTrials;
      rms_t += (result.cam2_from_cam1.translation - truth.translation).squaredNorm() / kTrials;

      RefineOptions free_options;
      free_options.noise_sigma_rad = sigma;
      free_options.deletion_test_alpha = 0.0;
      RefineResult free;
      ASSERT_TRUE(RefineRelativePose(free_options, rays1, rays2, CameraClass::kAxialFinite, start, &free).ok());
      const double rot_free = RotationErrorDeg(free.cam2_from_cam1, truth);
      rms_rot_free += rot_free * rot_free / kTrials;
      rms_t_free += (free.cam2_from_cam1.translation - truth.translation).squaredNorm() / kTrials;

      // OpenGV: one "camera" per ray (offset = its origin), its (R12, t12) the inverse of our pose.
      opengv::bearingVectors_t b1, b2;
      std::vector<int> cams1, cams2;
      opengv::translations_t offsets;
      opengv::rotations_t rotations;
      for (size_t i = 0; i < rays1.size(); ++i) {
        b1.push_back(rays1[i].direction.normalized());
        b2.push_back(rays2[i].direction.normalized());
        cams1.push_back(static_cast<int>(2 * i));
        cams2.push_back(static_cast<int>(2 * i + 1));
        offsets.push_back(rays1[i].origin);
        offsets.push_back(rays2[i].origin);
        rotations.push_back(Eigen::Matrix3d::Identity());
        rotations.push_back(Eigen::Matrix3d::Identity());
      }
      const Rigid3d start12 = start.ToOpenGV();
      opengv::relative_pose::NoncentralRelativeAdapter adapter(b1, b2, cams1, cams2, offsets, rotations,
                                                               start12.translation, start12.rotation);
      const opengv::transformation_t t12 = opengv::relative_pose::optimize_nonlinear(adapter);
      const Rigid3d opengv_pose = Rigid3d::FromOpenGV(t12.leftCols<3>(), t12.col(3));
      const double rot_opengv = RotationErrorDeg(opengv_pose, truth);
      rms_rot_opengv += rot_opengv * rot_opengv / kTrials;
      rms_t_opengv += (opengv_pose.translation - truth.translation).squaredNorm() / kTrials;
    }
  }
  for (double* v : {&rms_rot[0], &rms_rot[1], &rms_rot_free, &rms_rot_opengv, &rms_t, &rms_t_free, &rms_t_opengv}) {
    *v = std::sqrt(*v);
  }
  std::printf("[planar   ] RMS rotation error at 1 px %.4f deg, 2 px %.4f deg; NEES %.2f (6 DOF); at 1 px: "
              "unconstrained %.4f deg, OpenGV optimize_nonlinear %.4f deg; RMS |dt| planar %.4f, unconstrained %.4f, "
              "OpenGV %.4f\n",
              rms_rot[0], rms_rot[1], nees, rms_rot_free, rms_rot_opengv, rms_t, rms_t_free, rms_t_opengv);
  EXPECT_GT(rms_rot[1] / rms_rot[0], 1.7);
  EXPECT_LT(rms_rot[1] / rms_rot[0], 2.3);
  EXPECT_NEAR(nees, 6.0, 0.15 * 6.0);
  EXPECT_LT(rms_rot[0], rms_rot_free);
  EXPECT_LT(rms_rot[0], rms_rot_opengv);
  EXPECT_LT(rms_t, rms_t_free);
  EXPECT_LT(rms_t, rms_t_opengv);
}

// The planar refinement's pose covariance (the plane and the points marginalised by our Schur complements)
// against ceres::Covariance on the same problem rebuilt at the optimum: the analytic halves on the pose
// (quaternion x Euclidean), the plane parameters about the refined plane (0) and the points' plane coordinates.
// (The marginal of the pose does not depend on how the plane is parametrised.)
TEST(PlanarRefinement, CovarianceMatchesCeresCovarianceOnTheSameProblem) {
  constexpr double kRelTol = 1e-6;
  for (CameraClass c : {CameraClass::kNonCentral, CameraClass::kAxialFinite}) {
    const SyntheticScene scene = PlanarScene(c, 25, 9);
    Random rng(4);
    const std::vector<Ray> rays1 = AddDirectionNoise(scene.rays1, kOnePixelRad, &rng);
    const std::vector<Ray> rays2 = AddDirectionNoise(scene.rays2, kOnePixelRad, &rng);
    PlanarRefineOptions options;
    options.noise_sigma_rad = 1.0;  // the raw inverse information
    PlanarRefineResult result;
    ASSERT_TRUE(
        RefinePlanarRelativePose(options, rays1, rays2, c, scene.cam2_from_cam1, TruePlane(scene), &result).ok());
    ASSERT_TRUE(result.has_covariance) << result.covariance_message;

    PlaneReference ref;
    ref.n0 = result.plane.normal;
    ref.c0 = result.plane.distance * ref.n0;
    ref.u0 = ref.n0.unitOrthogonal();
    ref.v0 = ref.n0.cross(ref.u0);
    const Eigen::Quaterniond q(result.cam2_from_cam1.rotation);
    double pose[7] = {q.x(), q.y(), q.z(), q.w(), result.cam2_from_cam1.translation.x(),
                      result.cam2_from_cam1.translation.y(), result.cam2_from_cam1.translation.z()};
    double plane[3] = {0.0, 0.0, 0.0};
    std::vector<Eigen::Vector2d> ab;
    for (const Eigen::Vector3d& x : result.points1) ab.emplace_back(ref.u0.dot(x - ref.c0), ref.v0.dot(x - ref.c0));
    ceres::Problem problem;
    problem.AddParameterBlock(pose, 7,
                              new ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>);
    for (size_t i = 0; i < ab.size(); ++i) {
      problem.AddResidualBlock(new PlanarGoldStandardView1AngularError(rays1[i], ref), nullptr, plane, ab[i].data());
      problem.AddResidualBlock(new PlanarGoldStandardView2AngularError(rays2[i], ref), nullptr, pose, plane,
                               ab[i].data());
    }
    Eigen::Matrix<double, 6, 6> expected;
    ASSERT_TRUE(testing_refine::CeresPoseCovariance(&problem, pose, &expected));
    EXPECT_LT((result.covariance.covariance - expected).norm(), kRelTol * expected.norm()) << CameraClassName(c);
  }
}

TEST(PlanarRefinement, InvalidInputReturnsAStatus) {
  const SyntheticScene scene = PlanarScene(CameraClass::kNonCentral, 20, 3);
  const Rigid3d& pose = scene.cam2_from_cam1;
  const ScenePlane plane = TruePlane(scene);
  PlanarRefineResult result;
  auto code = [&](const PlanarRefineOptions& o, const std::vector<Ray>& r1, const std::vector<Ray>& r2,
                  CameraClass c, const Rigid3d& p, const ScenePlane& pl) {
    return RefinePlanarRelativePose(o, r1, r2, c, p, pl, &result).code();
  };
  const PlanarRefineOptions ok;
  const CameraClass nc = CameraClass::kNonCentral;
  ASSERT_EQ(code(ok, scene.rays1, scene.rays2, nc, pose, plane), StatusCode::kOk);
  PlanarRefineOptions bad = ok;
  bad.num_threads = 0;
  EXPECT_EQ(code(bad, scene.rays1, scene.rays2, nc, pose, plane), StatusCode::kInvalidArgument);
  bad = ok;
  bad.noise_sigma_rad = -1.0;
  EXPECT_EQ(code(bad, scene.rays1, scene.rays2, nc, pose, plane), StatusCode::kInvalidArgument);
  bad = ok;
  bad.min_reciprocal_condition_number = 0.0;
  EXPECT_EQ(code(bad, scene.rays1, scene.rays2, nc, pose, plane), StatusCode::kInvalidArgument);
  const std::vector<Ray> shorter(scene.rays2.begin(), scene.rays2.end() - 1);
  EXPECT_EQ(code(ok, scene.rays1, shorter, nc, pose, plane), StatusCode::kInvalidArgument);
  std::vector<Ray> nan_rays = scene.rays1;
  nan_rays[4].origin.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(code(ok, nan_rays, scene.rays2, nc, pose, plane), StatusCode::kInvalidArgument);
  EXPECT_NE(RefinePlanarRelativePose(ok, nan_rays, scene.rays2, nc, pose, plane, &result).message().find("4"),
            std::string::npos);
  std::vector<Ray> zero = scene.rays2;
  zero[2].direction.setZero();
  EXPECT_EQ(code(ok, scene.rays1, zero, nc, pose, plane), StatusCode::kInvalidArgument);
  Rigid3d not_rotation = pose;
  not_rotation.rotation *= 1.1;
  EXPECT_EQ(code(ok, scene.rays1, scene.rays2, nc, not_rotation, plane), StatusCode::kInvalidArgument);
  ScenePlane bad_plane = plane;
  bad_plane.normal.setZero();
  EXPECT_EQ(code(ok, scene.rays1, scene.rays2, nc, pose, bad_plane), StatusCode::kInvalidArgument);
  EXPECT_EQ(code(ok, scene.rays1, scene.rays2, CameraClass::kCentralFinite, pose, plane), StatusCode::kInvalidArgument);
  EXPECT_EQ(code(ok, scene.rays1, scene.rays2, CameraClass::kCentralInfinite, pose, plane),
            StatusCode::kInvalidArgument);
  const std::vector<Ray> four1(scene.rays1.begin(), scene.rays1.begin() + 4);
  const std::vector<Ray> four2(scene.rays2.begin(), scene.rays2.begin() + 4);
  EXPECT_EQ(code(ok, four1, four2, nc, pose, plane), StatusCode::kUnderdetermined);
  // A correspondence whose rays both miss the plane (reversed directions: the plane is behind them).
  std::vector<Ray> away1 = scene.rays1, away2 = scene.rays2;
  away1[6].direction = -away1[6].direction;
  away2[6].direction = -away2[6].direction;
  const Status s = RefinePlanarRelativePose(ok, away1, away2, nc, pose, plane, &result);
  EXPECT_EQ(s.code(), StatusCode::kDegenerate);
  EXPECT_NE(s.message().find("correspondence 6"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace ncsfm
