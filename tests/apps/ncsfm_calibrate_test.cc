// End-to-end tests of ncsfm_calibrate on files written by ncsfm_datagen, and of its error contract
// (shared/RAYFILE.md: exit 0 / 1 / 2, file:line messages, no result file on failure).
#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "calibrate_test_util.h"
#include "ncsfm/io/result_json.h"

namespace ncsfm {
namespace {

using testing_calibrate::CommandResult;
using testing_calibrate::RunCommand;
using testing_calibrate::TempDir;
using testing_calibrate::WriteText;

struct Case {
  const char* family;
  double outlier_ratio;
};

class CalibrateEndToEnd : public ::testing::TestWithParam<Case> {};

TEST_P(CalibrateEndToEnd, MatchesTheGroundTruth) {
  const Case c = GetParam();
  const std::string prefix = TempDir() + "/" + c.family;
  const CommandResult gen = RunCommand(std::string(NCSFM_DATAGEN_BIN) + " --family=" + c.family +
                             " --num_correspondences=150 --noise_px=1 --focal_px=800 --random_local_frames" +
                             " --outlier_ratio=" + std::to_string(c.outlier_ratio) + " --seed=7 --out=" + prefix);
  ASSERT_EQ(gen.exit_code, 0) << gen.output;
  const CommandResult cal = RunCommand(std::string(NCSFM_CALIBRATE_BIN) + " --rays=" + prefix + ".rays --out=" + prefix +
                             ".result.json");
  ASSERT_EQ(cal.exit_code, 0) << cal.output;
  CalibrationResult truth, result;
  std::string error;
  ASSERT_TRUE(ReadCalibrationResult(prefix + ".truth.json", &truth, &error)) << error;
  ASSERT_TRUE(ReadCalibrationResult(prefix + ".result.json", &result, &error)) << error;
  EXPECT_EQ(result.camera_class, truth.camera_class);
  EXPECT_EQ(result.camera_class_detail, truth.camera_class_detail);
  EXPECT_EQ(result.essential_size, truth.essential_size);
  EXPECT_EQ(result.num_correspondences, truth.num_correspondences);
  const double rot_deg = std::acos(std::clamp(((result.rotation.transpose() * truth.rotation).trace() - 1.0) / 2.0,
                                              -1.0, 1.0)) * 180.0 / M_PI;
  if (truth.camera_class_detail != "central-infinite") {  // orthographic: rotation only partly observable
    EXPECT_LT(rot_deg, 1.0) << cal.output;
  }
  if (result.translation_scale_observable.value_or(false)) {
    // Within 10% of |t|, or, where the geometry allows no better (a small mirror is nearly central), within
    // 3 sigma of the reported covariance: chi-square with 3 dof below 16.27 (99.9%).
    const Eigen::Vector3d dt = result.translation - truth.translation;
    bool ok = dt.norm() < 0.1 * truth.translation.norm();
    if (!ok && result.covariance) {
      const Eigen::Matrix3d cov_t = result.covariance->bottomRightCorner<3, 3>();
      ok = dt.dot(cov_t.ldlt().solve(dt)) < 16.27;
    }
    EXPECT_TRUE(ok) << "dt = " << dt.transpose() << "\n" << cal.output;
  }
  // Inliers: most true inliers found, few outliers accepted.
  std::vector<char> is_true_inlier(truth.num_correspondences, 0), found(truth.num_correspondences, 0);
  for (int i : truth.inliers) is_true_inlier[i] = 1;
  for (int i : result.inliers) found[i] = 1;
  int recalled = 0, false_inliers = 0;
  for (int i = 0; i < truth.num_correspondences; ++i) {
    recalled += is_true_inlier[i] && found[i];
    false_inliers += !is_true_inlier[i] && found[i];
  }
  EXPECT_GE(recalled, 0.85 * truth.num_inliers);
  EXPECT_LE(false_inliers, 0.05 * truth.num_correspondences);
  EXPECT_NE(cal.output.find("class: " + truth.camera_class_detail), std::string::npos) << cal.output;
  EXPECT_NE(cal.output.find("refined (CONVERGENCE"), std::string::npos) << cal.output;
  EXPECT_TRUE(result.covariance.has_value());
}

INSTANTIATE_TEST_SUITE_P(Families, CalibrateEndToEnd,
                         // spherical_mirror (nearly central), seed 7, 20% outliers: a mismatch that triangulates
                         // at 1.2 m (the scene is at 4-9 m) fits the pose within 0.008 deg and carries 90% of the
                         // information on the scale; the deletion test of the refinement sets it aside.
                         ::testing::Values(Case{"rig", 0.3}, Case{"stereo_bar", 0.3},
                                           Case{"pinhole", 0.5}, Case{"orthographic", 0.5}, Case{"xslit", 0.3},
                                           Case{"pushbroom", 0.3}, Case{"axial_infinite", 0.3},
                                           Case{"spherical_mirror", 0.2}),
                         [](const auto& info) { return std::string(info.param.family); });

// A plane seen by a 2-camera stereo bar (ncsfm_datagen --planar), 50% outliers: the tool refines the scene on
// its plane and writes it ("scene_plane"); with --noplanar_scene it does not. Both poses are right on these
// seeds; the planar one is the more accurate on average (tests/refine/refine_planar_relative_pose_test.cc).
TEST(CalibratePlanarScene, RefinesOnThePlaneAndWritesIt) {
  for (int seed : {1, 2}) {
    const std::string prefix = TempDir() + "/planar" + std::to_string(seed);
    const CommandResult gen = RunCommand(std::string(NCSFM_DATAGEN_BIN) +
                                         " --family=stereo_bar --planar --num_correspondences=150 --noise_px=1 "
                                         "--focal_px=800 --random_local_frames --outlier_ratio=0.5 --seed=" +
                                         std::to_string(seed) + " --out=" + prefix);
    ASSERT_EQ(gen.exit_code, 0) << gen.output;
    CalibrationResult truth, planar, free;
    std::string error;
    ASSERT_TRUE(ReadCalibrationResult(prefix + ".truth.json", &truth, &error)) << error;
    for (const bool on : {true, false}) {
      const std::string out = prefix + (on ? ".planar.json" : ".free.json");
      const CommandResult cal = RunCommand(std::string(NCSFM_CALIBRATE_BIN) + " --rays=" + prefix + ".rays --out=" +
                                           out + (on ? "" : " --noplanar_scene"));
      ASSERT_EQ(cal.exit_code, 0) << cal.output;
      CalibrationResult& r = on ? planar : free;
      ASSERT_TRUE(ReadCalibrationResult(out, &r, &error)) << error;
      EXPECT_EQ(r.scene_plane.has_value(), on) << cal.output;
      EXPECT_EQ(cal.output.find("scene plane") != std::string::npos, on) << cal.output;
      EXPECT_LT(testing_calibrate::RotationErrorDeg(r.rotation, truth.rotation), 1.0) << cal.output;
      EXPECT_LT((r.translation - truth.translation).norm(), 0.1 * truth.translation.norm()) << cal.output;
      EXPECT_EQ(r.num_inliers, truth.num_inliers) << cal.output;
      EXPECT_TRUE(r.covariance.has_value());
    }
    ASSERT_TRUE(planar.scene_plane.has_value());
    EXPECT_GE(planar.scene_plane->distance, 0.0);
  }
}

// Mahalanobis distance^2 of the rotation error of `r` from the truth under r's covariance (pose_covariance.h:
// R_true = Exp([omega]x) R_est, omega first).
double RotationChi2(const CalibrationResult& r, const CalibrationResult& truth) {
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(truth.rotation * r.rotation.transpose()));
  const Eigen::Vector3d omega = aa.angle() * aa.axis();
  const Eigen::Matrix3d cov = r.covariance->topLeftCorner<3, 3>();
  return omega.dot(cov.ldlt().solve(omega));
}

// The large-input path on a small file: RANSAC on a subsample, then every row scored and refined, with the
// Sampson cost. It is within 3 sigma of the truth, as is the full gold-standard run's rotation (their robust
// costs differ: Huber on the 2-view angle vs on the Sampson residual, so they differ by up to ~2 sigma), and
// the two find the same inliers but a few.
TEST(CalibrateLargeInputPath, SubsampleAndSampsonAsAccurateAsTheFullRun) {
  constexpr double kChi2ThreeDof999 = 16.27;
  const std::string prefix = TempDir() + "/subsample";
  ASSERT_EQ(RunCommand(std::string(NCSFM_DATAGEN_BIN) + " --family=rig --num_correspondences=600 --noise_px=1 " +
                       "--outlier_ratio=0.3 --seed=5 --out=" + prefix)
                .exit_code,
            0);
  const CommandResult full = RunCommand(std::string(NCSFM_CALIBRATE_BIN) + " --rays=" + prefix + ".rays --out=" +
                                        prefix + ".full.json");
  ASSERT_EQ(full.exit_code, 0) << full.output;
  const CommandResult sub = RunCommand(std::string(NCSFM_CALIBRATE_BIN) + " --rays=" + prefix + ".rays --out=" +
                                       prefix + ".sub.json --ransac_subsample=150 --refine_mode=sampson");
  ASSERT_EQ(sub.exit_code, 0) << sub.output;
  EXPECT_NE(sub.output.find("on a subsample of 150"), std::string::npos) << sub.output;
  EXPECT_NE(sub.output.find("Sampson, "), std::string::npos) << sub.output;
  EXPECT_NE(full.output.find("gold standard, "), std::string::npos) << full.output;
  CalibrationResult a, b, truth;
  std::string error;
  ASSERT_TRUE(ReadCalibrationResult(prefix + ".full.json", &a, &error)) << error;
  ASSERT_TRUE(ReadCalibrationResult(prefix + ".sub.json", &b, &error)) << error;
  ASSERT_TRUE(ReadCalibrationResult(prefix + ".truth.json", &truth, &error)) << error;
  ASSERT_TRUE(a.covariance.has_value() && b.covariance.has_value());
  EXPECT_LT(RotationChi2(a, truth), kChi2ThreeDof999);
  EXPECT_LT(RotationChi2(b, truth), kChi2ThreeDof999);
  // Translation: the Sampson run within 3 sigma (chi2 6.9 here). The gold-standard run's translation is at
  // chi2 17.8 with its reported covariance (issue 5: that covariance under the Huber loss looks optimistic),
  // so it is held to the 10% of the end-to-end tests.
  const Eigen::Vector3d dt = b.translation - truth.translation;
  EXPECT_LT(dt.dot(b.covariance->bottomRightCorner<3, 3>().ldlt().solve(dt)), kChi2ThreeDof999);
  EXPECT_LT((a.translation - truth.translation).norm(), 0.1 * truth.translation.norm());
  EXPECT_EQ(b.num_correspondences, 600);
  EXPECT_NEAR(b.num_inliers, a.num_inliers, 0.02 * a.num_inliers);
}

class CalibrateErrors : public ::testing::Test {
 protected:
  std::string dir_ = TempDir();
  std::string out_ = dir_ + "/existing.json";
  void SetUp() override { WriteText(out_, "previous result\n"); }
  void ExpectUntouched() {
    std::ifstream in(out_);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "previous result");
  }
  CommandResult Calibrate(const std::string& args) { return RunCommand(std::string(NCSFM_CALIBRATE_BIN) + " " + args); }
};

TEST_F(CalibrateErrors, BadInputExitsTwoWithFileAndLine) {
  const std::string good = "0 0 0 0 0 1  0 0 0 0 0 1\n";
  const struct {
    const char* name;
    std::string text;
    std::string expected;
  } cases[] = {
      {"nan.rays", good + "0 0 0 nan 0 1  0 0 0 0 0 1\n", ":2: "},
      {"inf.rays", good + good + "0 0 0 1 0 1  0 0 0 0 0 inf\n", ":3: "},
      {"overflow.rays", "0 0 0 1e999 0 1  0 0 0 0 0 1\n", ":1: "},
      {"count.rays", "# units: m\n0 0 0 1 0 1  0 0 0 0 0\n", ":2: "},
      {"zero.rays", "0 0 0 0 0 0  0 0 0 0 0 1\n", ":1: "},
      {"empty.rays", "", ": no correspondences"},
  };
  for (const auto& c : cases) {
    const std::string path = dir_ + "/" + c.name;
    WriteText(path, c.text);
    const CommandResult r = Calibrate("--rays=" + path + " --out=" + out_);
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find(path + c.expected), std::string::npos) << c.name << ": " << r.output;
    ExpectUntouched();
  }
  CommandResult r = Calibrate("--rays=" + dir_ + "/missing.rays --out=" + out_);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("missing.rays"), std::string::npos);
  r = Calibrate("--out=" + out_);
  EXPECT_EQ(r.exit_code, 2);
  r = Calibrate("--rays=x.rays --out=" + out_ + " --camera_class=fisheye");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--camera_class"), std::string::npos);
  r = Calibrate("--rays=x.rays --out=" + out_ + " --threshold_deg=-1");
  EXPECT_EQ(r.exit_code, 2);
  ExpectUntouched();
}

TEST_F(CalibrateErrors, TooFewCorrespondencesExitOneNamingTheClass) {
  const std::string prefix = dir_ + "/five";
  ASSERT_EQ(RunCommand(std::string(NCSFM_DATAGEN_BIN) + " --family=rig --num_correspondences=5 --seed=1 --out=" +
                       prefix + " --verify_class=false")
                .exit_code,
            0);
  CommandResult r = Calibrate("--rays=" + prefix + ".rays --out=" + out_ + " --camera_class=non-central");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("too few correspondences for class non-central (needs 17"), std::string::npos)
      << r.output;
  ExpectUntouched();
  // Without --camera_class, the file's "# camera:" hint names the class.
  r = Calibrate("--rays=" + prefix + ".rays --out=" + out_);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("too few correspondences for class"), std::string::npos) << r.output;
  ExpectUntouched();
}

}  // namespace
}  // namespace ncsfm
