#include "ncsfm/twoview/estimate_relative_pose.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "ncsfm/pose/pose_from_central_essential.h"
#include "ncsfm/testing/synthetic_scene.h"

namespace ncsfm {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

struct PoseErrors {
  double rotation_deg = 0.0;
  double translation = 0.0;  // relative |dt|/|t|, or the direction angle (rad) for central-finite
};

// Errors of the best candidate in observable quantities only (MATH.md §5).
PoseErrors Errors(const SyntheticScene& scene, const RelativePoseReport& report) {
  const Rigid3d& est = report.best()->cam2_from_cam1;
  const Rigid3d& truth = scene.cam2_from_cam1;
  const CanonicalFrame& f1 = report.classification1.frame;
  const CanonicalFrame& f2 = report.classification2.frame;
  PoseErrors e;
  switch (report.camera_class) {
    case CameraClass::kCentralFinite: {
      e.rotation_deg = RotationAngleBetween(est.rotation, truth.rotation) * kRadToDeg;
      e.translation = AngleBetweenVectors(CanonicalPoseFromLocal(est, f1, f2).translation,
                                          CanonicalPoseFromLocal(truth, f1, f2).translation);
      break;
    }
    case CameraClass::kCentralInfinite: {
      CentralInfiniteObservables o_est, o_true;
      EXPECT_TRUE(CentralInfiniteObservablesFromPose(CanonicalPoseFromLocal(est, f1, f2), &o_est));
      EXPECT_TRUE(CentralInfiniteObservablesFromPose(CanonicalPoseFromLocal(truth, f1, f2), &o_true));
      auto wrap = [](double a) { return std::abs(std::remainder(a, 2.0 * M_PI)); };
      // (alpha, gamma, t_perp) ~ (alpha + pi, gamma + pi, -t_perp).
      const double same = std::max(wrap(o_est.alpha - o_true.alpha), wrap(o_est.gamma - o_true.gamma));
      const double flipped =
          std::max(wrap(o_est.alpha - o_true.alpha - M_PI), wrap(o_est.gamma - o_true.gamma - M_PI));
      e.rotation_deg = std::min(same, flipped) * kRadToDeg;
      e.translation = (same <= flipped ? std::abs(o_est.t_perp - o_true.t_perp)
                                       : std::abs(o_est.t_perp + o_true.t_perp)) /
                      truth.translation.norm();
      break;
    }
    default:
      e.rotation_deg = RotationAngleBetween(est.rotation, truth.rotation) * kRadToDeg;
      e.translation = (est.translation - truth.translation).norm() / truth.translation.norm();
  }
  return e;
}

class EstimateRelativePoseTest : public ::testing::TestWithParam<CameraClass> {};

// Noiseless, randomly moved local frames, rotations anywhere up to 180 deg: the class is detected, the
// reduced solver of that class runs, and the pose is exact.
TEST_P(EstimateRelativePoseTest, NoiselessInRandomLocalFrames) {
  const CameraClass cls = GetParam();
  for (int multiple : {1, 3}) {
    for (int seed = 0; seed < 40; ++seed) {
      SyntheticSceneOptions options;
      options.camera_class = cls;
      options.num_correspondences = std::max(3 * MinimalCorrespondences(cls), 30) * multiple;
      options.random_local_frames = true;
      options.seed = 1000 + seed;
      const SyntheticScene scene = MakeSyntheticScene(options);
      RelativePoseReport report;
      const Status s = EstimateRelativePose(RelativePoseOptions(), scene.rays1, scene.rays2, &report);
      ASSERT_TRUE(s.ok()) << s.ToString() << " seed " << seed;
      EXPECT_EQ(report.camera_class, cls);
      EXPECT_EQ(report.essential_size, EssentialMatrixSize(cls));
      ASSERT_NE(report.best(), nullptr);
      const PoseErrors e = Errors(scene, report);
      EXPECT_LT(e.rotation_deg, 1e-7) << "seed " << seed;
      EXPECT_LT(e.translation, 1e-8) << "seed " << seed;
      // Orthographic: the returned representative fixes the unobservable beta, t3 and t_parallel, so
      // depths along the rays are not meaningful there.
      if (cls != CameraClass::kCentralInfinite) {
        EXPECT_EQ(report.best()->num_in_front, report.best()->num_tested);
      }
      for (double r : report.residuals) EXPECT_LT(r, 1e-9);
    }
  }
}

// 1e-3 rad RMS per ray (MATH.md §4's noise model), N = 100: medians stay well inside a degree.
TEST_P(EstimateRelativePoseTest, NoiseGivesSmallErrors) {
  const CameraClass cls = GetParam();
  std::vector<double> rot, trans;
  for (int seed = 0; seed < 40; ++seed) {
    SyntheticSceneOptions options;
    options.camera_class = cls;
    options.num_correspondences = 100;
    options.noise_rad = 1e-3 / std::sqrt(2.0);
    options.max_rotation_rad = 40.0 / kRadToDeg;
    options.random_local_frames = true;
    options.seed = 2000 + seed;
    const SyntheticScene scene = MakeSyntheticScene(options);
    RelativePoseReport report;
    const Status s = EstimateRelativePose(RelativePoseOptions(), scene.rays1, scene.rays2, &report);
    ASSERT_TRUE(s.ok()) << s.ToString();
    EXPECT_EQ(report.camera_class, cls) << "seed " << seed;
    const PoseErrors e = Errors(scene, report);
    rot.push_back(e.rotation_deg);
    trans.push_back(e.translation);
  }
  std::nth_element(rot.begin(), rot.begin() + rot.size() / 2, rot.end());
  std::nth_element(trans.begin(), trans.begin() + trans.size() / 2, trans.end());
  EXPECT_LT(rot[rot.size() / 2], 0.5);
  EXPECT_LT(trans[trans.size() / 2], 0.1);
}

TEST_P(EstimateRelativePoseTest, OneBelowMinimalIsUnderdetermined) {
  const CameraClass cls = GetParam();
  SyntheticSceneOptions options;
  options.camera_class = cls;
  options.num_correspondences = MinimalCorrespondences(cls) - 1;
  options.seed = 3;
  const SyntheticScene scene = MakeSyntheticScene(options);
  RelativePoseOptions pose_options;
  pose_options.camera_class = cls;  // the caller knows the class: the count is checked against it
  RelativePoseReport report;
  const Status s = EstimateRelativePose(pose_options, scene.rays1, scene.rays2, &report);
  EXPECT_EQ(s.code(), StatusCode::kUnderdetermined) << s.ToString();
  EXPECT_TRUE(report.candidates.empty());
  EXPECT_NE(s.message().find(std::string("too few correspondences for class ") + CameraClassName(cls) + " (needs " +
                             std::to_string(MinimalCorrespondences(cls)) + ","),
            std::string::npos)
      << s.message();
  // Detected rather than forced: still under-determined (by the detector or by the count), never a pose.
  const Status detected = EstimateRelativePose(RelativePoseOptions(), scene.rays1, scene.rays2, &report);
  EXPECT_FALSE(detected.ok());
  EXPECT_TRUE(report.candidates.empty());
}

INSTANTIATE_TEST_SUITE_P(AllClasses, EstimateRelativePoseTest, ::testing::ValuesIn(kAllCameraClasses),
                         [](const auto& info) {
                           std::string name = CameraClassName(info.param);
                           for (char& ch : name) if (ch == '-') ch = '_';
                           return name;
                         });

// MATH.md §3: central data in the 6x6 system leave a 10-dimensional null space. Forced non-central, the
// entry point reports the degeneracy; left to detect the class, it uses the 3x3 matrix and succeeds.
TEST(EstimateRelativePose, SixBySixOnCentralDataIsDegenerateButDetectionSolvesIt) {
  SyntheticSceneOptions options;
  options.camera_class = CameraClass::kCentralFinite;
  options.num_correspondences = 60;
  options.random_local_frames = true;
  options.seed = 5;
  const SyntheticScene scene = MakeSyntheticScene(options);
  RelativePoseOptions forced;
  forced.camera_class = CameraClass::kNonCentral;
  RelativePoseReport report;
  Status s = EstimateRelativePose(forced, scene.rays1, scene.rays2, &report);
  EXPECT_EQ(s.code(), StatusCode::kDegenerate) << s.ToString();
  EXPECT_TRUE(report.candidates.empty());
  s = EstimateRelativePose(RelativePoseOptions(), scene.rays1, scene.rays2, &report);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(report.camera_class, CameraClass::kCentralFinite);
  EXPECT_EQ(report.essential_size, 3);
}

TEST(EstimateRelativePose, ForcedClassIsFittedEvenAboveTheDefaultTolerance) {
  SyntheticSceneOptions options;
  options.camera_class = CameraClass::kAxialFinite;
  options.num_correspondences = 100;
  options.noise_rad = 1e-2;  // noisier than the detector's default tolerance expects
  options.seed = 6;
  const SyntheticScene scene = MakeSyntheticScene(options);
  RelativePoseOptions forced;
  forced.camera_class = CameraClass::kAxialFinite;
  RelativePoseReport report;
  const Status s = EstimateRelativePose(forced, scene.rays1, scene.rays2, &report);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(report.camera_class, CameraClass::kAxialFinite);
  EXPECT_LT(RotationAngleBetween(report.best()->cam2_from_cam1.rotation, scene.cam2_from_cam1.rotation) * kRadToDeg,
            10.0);
}

TEST(EstimateRelativePose, PlanarSceneReportsWorseConditioning) {
  double next_planar = 0.0, next_general = 0.0;
  for (bool planar : {true, false}) {
    SyntheticSceneOptions options;
    options.camera_class = CameraClass::kNonCentral;
    options.num_correspondences = 100;
    options.planar_scene = planar;
    options.seed = 8;
    const SyntheticScene scene = MakeSyntheticScene(options);
    RelativePoseReport report;
    const Status s = EstimateRelativePose(RelativePoseOptions(), scene.rays1, scene.rays2, &report);
    ASSERT_TRUE(s.ok()) << s.ToString();
    EXPECT_LT(RotationAngleBetween(report.best()->cam2_from_cam1.rotation, scene.cam2_from_cam1.rotation), 1e-8);
    (planar ? next_planar : next_general) = report.essential.next_singular_value;
  }
  EXPECT_LT(next_planar, next_general);
}

TEST(EstimateRelativePose, BadInputGivesClearErrors) {
  SyntheticSceneOptions options;
  options.num_correspondences = 40;
  const SyntheticScene scene = MakeSyntheticScene(options);
  RelativePoseReport report;
  std::vector<Ray> short2(scene.rays2.begin(), scene.rays2.end() - 1);
  Status s = EstimateRelativePose(RelativePoseOptions(), scene.rays1, short2, &report);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("different numbers"), std::string::npos);
  std::vector<Ray> bad = scene.rays1;
  bad[7].direction.x() = NAN;
  s = EstimateRelativePose(RelativePoseOptions(), bad, scene.rays2, &report);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("correspondence 7"), std::string::npos) << s.message();
  bad = scene.rays2;
  bad[3].direction.setZero();
  s = EstimateRelativePose(RelativePoseOptions(), scene.rays1, bad, &report);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("view 2, correspondence 3: zero direction"), std::string::npos) << s.message();
  // Regression (fuzz/estimate_relative_pose): directions that cannot be normalised, as the ray-file reader
  // rejects them; |d| ~ 1e300 used to pass and reach the solvers as lines of infinite norm.
  bad = scene.rays1;
  bad[5].direction = Eigen::Vector3d(1e300, -2e300, 1e299);
  s = EstimateRelativePose(RelativePoseOptions(), bad, scene.rays2, &report);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("view 1, correspondence 5: direction too long"), std::string::npos) << s.message();
  bad[5].direction = Eigen::Vector3d(1e-170, 0.0, -1e-170);
  s = EstimateRelativePose(RelativePoseOptions(), bad, scene.rays2, &report);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("view 1, correspondence 5: direction too short"), std::string::npos) << s.message();
}

TEST(EstimateRelativePose, DifferentClassesPerViewAreRefusedClearly) {
  SyntheticSceneOptions options;
  options.num_correspondences = 60;
  options.camera_class = CameraClass::kCentralFinite;
  const SyntheticScene central = MakeSyntheticScene(options);
  options.camera_class = CameraClass::kAxialFinite;
  const SyntheticScene axial = MakeSyntheticScene(options);
  RelativePoseReport report;
  const Status s = EstimateRelativePose(RelativePoseOptions(), central.rays1, axial.rays2, &report);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("central-finite"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("axial-finite"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace ncsfm
