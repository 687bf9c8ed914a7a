#include "bench/runner/crb.h"

#include <cmath>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace bench {
namespace {

Trial MakeTestTrial(Family family, int n, double noise_px, double outliers, uint64_t seed) {
  SceneParameters p;
  p.num_correspondences = n;
  p.noise_px = noise_px;
  p.outlier_ratio = outliers;
  Trial trial;
  std::string error;
  EXPECT_TRUE(MakeTrial(family, p, seed, &trial, &error)) << error;
  return trial;
}

TEST(Crb, NotComputedWithoutNoiseOrForOrthographicCameras) {
  PoseCrb crb;
  EXPECT_FALSE(ComputePoseCrb(MakeTestTrial(Family::kRig, 30, 0.0, 0.0, 1), &crb));
  EXPECT_FALSE(ComputePoseCrb(MakeTestTrial(Family::kOrthographic, 30, 1.0, 0.0, 1), &crb));
  for (Family f : AllFamilies()) {
    if (f == Family::kOrthographic) continue;
    EXPECT_TRUE(ComputePoseCrb(MakeTestTrial(f, 30, 1.0, 0.0, 1), &crb)) << FamilyName(f);
    EXPECT_GT(crb.rotation_rad, 0.0);
    EXPECT_GT(crb.translation, 0.0);
  }
}

// Observing every correspondence twice doubles the information: the bound shrinks by sqrt(2). Outliers carry
// no information.
TEST(Crb, ScalesWithTheInformation) {
  for (Family f : {Family::kRig, Family::kXSlit, Family::kPinhole}) {
    SCOPED_TRACE(FamilyName(f));
    const Trial trial = MakeTestTrial(f, 40, 1.0, 0.0, 2);
    Trial doubled = trial, with_outliers = trial, scaled = trial;
    for (size_t i = 0; i < trial.points1.size(); ++i) {
      doubled.points1.push_back(trial.points1[i]);
      doubled.problem.rays1.push_back(trial.problem.rays1[i]);
      doubled.problem.rays2.push_back(trial.problem.rays2[i]);
      doubled.is_outlier.push_back(false);
      // Junk correspondences flagged as outliers.
      with_outliers.points1.push_back(Eigen::Vector3d(0.1, 0.2, 3.0));
      with_outliers.problem.rays1.push_back(trial.problem.rays1[i]);
      with_outliers.problem.rays2.push_back(trial.problem.rays2[(i + 7) % trial.points1.size()]);
      with_outliers.is_outlier.push_back(true);
    }
    scaled.noise_rad *= 3.0;
    PoseCrb base, twice, junk, noisier;
    ASSERT_TRUE(ComputePoseCrb(trial, &base));
    ASSERT_TRUE(ComputePoseCrb(doubled, &twice));
    ASSERT_TRUE(ComputePoseCrb(with_outliers, &junk));
    ASSERT_TRUE(ComputePoseCrb(scaled, &noisier));
    EXPECT_NEAR(twice.rotation_rad * std::sqrt(2.0), base.rotation_rad, 1e-9 * base.rotation_rad);
    EXPECT_NEAR(twice.translation * std::sqrt(2.0), base.translation, 1e-9 * base.translation);
    EXPECT_NEAR(junk.rotation_rad, base.rotation_rad, 1e-12 * base.rotation_rad);
    EXPECT_NEAR(noisier.translation, 3.0 * base.translation, 1e-9 * base.translation);
  }
}

// The bound describes the data, not the frame they are written in: moving every ray and point of a trial
// into another local frame (and the pose and canonical frame with them) leaves it unchanged, central-finite
// included, whose translation-direction bound lives in the canonical frame.
TEST(Crb, DoesNotDependOnTheLocalFrame) {
  Random rng(5);
  for (Family f : {Family::kPinhole, Family::kGlcPinhole, Family::kGridFisheye, Family::kRig, Family::kGlcXSlit}) {
    SCOPED_TRACE(FamilyName(f));
    const Trial trial = MakeTestTrial(f, 40, 1.0, 0.0, 3);
    const Eigen::Vector3d moved_translation = rng.NormalVector3(2.0);  // one draw per statement
    const Rigid3d moved_from_local(rng.UniformRotation(), moved_translation);
    const Rigid3d local_from_moved = moved_from_local.Inverse();
    Trial moved = trial;
    moved.cam2_from_cam1 = moved_from_local * trial.cam2_from_cam1 * local_from_moved;
    moved.canonical_from_local = trial.canonical_from_local * local_from_moved;
    for (size_t i = 0; i < trial.points1.size(); ++i) {
      moved.points1[i] = moved_from_local * trial.points1[i];
      moved.problem.rays1[i] = trial.problem.rays1[i].Transformed(moved_from_local);
      moved.problem.rays2[i] = trial.problem.rays2[i].Transformed(moved_from_local);
    }
    PoseCrb a, b;
    ASSERT_TRUE(ComputePoseCrb(trial, &a));
    ASSERT_TRUE(ComputePoseCrb(moved, &b));
    EXPECT_NEAR(b.rotation_rad, a.rotation_rad, 1e-6 * a.rotation_rad);
    if (FamilyCameraClass(f) == CameraClass::kCentralFinite) {
      EXPECT_NEAR(b.translation, a.translation, 1e-6 * a.translation);
    }
  }
}

// Angular residual of one ray for the gold-standard problem: the unit vector from the ray's origin to the point
// (moved into view 2 by the pose for view-2 rays), in a tangent basis of the observed direction.
struct RayResidual {
  RayResidual(const Ray& ray, bool view2)
      : origin(ray.origin), u(ray.direction.normalized()), a(u.unitOrthogonal()), b(u.cross(a)), view2(view2) {}

  template <typename T>
  bool operator()(const T* pose, const T* x, T* residual) const {
    T y[3] = {x[0], x[1], x[2]};
    if (view2) {
      ceres::AngleAxisRotatePoint(pose, x, y);
      for (int k = 0; k < 3; ++k) y[k] += pose[3 + k];
    }
    T v[3];
    for (int k = 0; k < 3; ++k) v[k] = y[k] - origin[k];
    const T norm = ceres::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    residual[0] = (v[0] * a[0] + v[1] * a[1] + v[2] * a[2]) / norm;
    residual[1] = (v[0] * b[0] + v[1] * b[1] + v[2] * b[2]) / norm;
    return true;
  }

  Eigen::Vector3d origin, u, a, b;
  bool view2;
};

// Maximum likelihood (bundle adjustment over pose and points, started at the truth) attains the bound: the RMS
// error over trials matches sqrt(mean CRB^2) to within the Monte-Carlo spread (about 5 % for 60 trials).
TEST(Crb, MaximumLikelihoodAttainsTheBound) {
  for (Family family : {Family::kRig, Family::kStereoBar}) {
    SCOPED_TRACE(FamilyName(family));
    double sum_err2_rot = 0.0, sum_crb2_rot = 0.0, sum_err2_t = 0.0, sum_crb2_t = 0.0;
    constexpr int kTrials = 60;
    for (int i = 0; i < kTrials; ++i) {
      const Trial trial = MakeTestTrial(family, 40, 1.0, 0.0, 100 + i);
      PoseCrb crb;
      ASSERT_TRUE(ComputePoseCrb(trial, &crb));
      const Eigen::AngleAxisd angle_axis(trial.cam2_from_cam1.rotation);
      double pose[6];
      Eigen::Map<Eigen::Vector3d> pose_rotation(pose), pose_translation(pose + 3);
      pose_rotation = angle_axis.angle() * angle_axis.axis();
      pose_translation = trial.cam2_from_cam1.translation;
      std::vector<Eigen::Vector3d> points = trial.points1;
      ceres::Problem problem;
      for (size_t k = 0; k < points.size(); ++k) {
        for (bool view2 : {false, true}) {
          const Ray& ray = view2 ? trial.problem.rays2[k] : trial.problem.rays1[k];
          problem.AddResidualBlock(
              new ceres::AutoDiffCostFunction<RayResidual, 2, 6, 3>(new RayResidual(ray, view2)), nullptr, pose,
              points[k].data());
        }
      }
      ceres::Solver::Options options;
      options.function_tolerance = 1e-14;
      options.parameter_tolerance = 1e-14;
      ceres::Solver::Summary summary;
      ceres::Solve(options, &problem, &summary);
      ASSERT_TRUE(summary.IsSolutionUsable());
      const Eigen::Vector3d w(pose[0], pose[1], pose[2]);
      const Eigen::Matrix3d r = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
      const double rot = RotationAngleBetween(r, trial.cam2_from_cam1.rotation);
      const double trans = (Eigen::Vector3d(pose[3], pose[4], pose[5]) - trial.cam2_from_cam1.translation).norm() /
                           trial.cam2_from_cam1.translation.norm();
      sum_err2_rot += rot * rot;
      sum_crb2_rot += crb.rotation_rad * crb.rotation_rad;
      sum_err2_t += trans * trans;
      sum_crb2_t += crb.translation * crb.translation;
    }
    const double rot_ratio = std::sqrt(sum_err2_rot / sum_crb2_rot);
    const double trans_ratio = std::sqrt(sum_err2_t / sum_crb2_t);
    EXPECT_GT(rot_ratio, 0.85);
    EXPECT_LT(rot_ratio, 1.15);
    EXPECT_GT(trans_ratio, 0.85);
    EXPECT_LT(trans_ratio, 1.15);
  }
}

}  // namespace
}  // namespace bench
}  // namespace ncsfm
