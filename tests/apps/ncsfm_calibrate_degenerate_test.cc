// The degenerate-geometry catalogue of issue 8 through the command line: each scene of
// tests/twoview/degenerate_scenes.h is written as a ray file and given to ncsfm_calibrate with its
// default flags (RANSAC, refinement). Each run must end, in bounded time, with either
//  - exit 0 and a result whose pose is close to the truth in what the result does not declare
//    unobservable, or
//  - exit 1 with a message naming what is degenerate, and no result file.
// Never exit 0 with a wrong pose, and never exit 2 (the files are valid input). The 1e6-correspondence
// CLI run is not here (it belongs to the calibration tests); the API catalogue covers 1e6 on the linear path.
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../twoview/degenerate_scenes.h"
#include "data_gen/robust_matrix.h"
#include "ncsfm/io/ray_file.h"
#include "ncsfm/io/result_json.h"

namespace ncsfm {
namespace {

using testing_util::DegenerateScene;

constexpr double kRadToDeg = 180.0 / M_PI;
// Noiseless data, refined: a correct pose is exact up to the refinement's tolerances.
constexpr double kMaxRotationErrorDeg = 1e-3;
constexpr double kMaxRelativeTranslationError = 1e-4;
constexpr double kMaxTranslationErrorPerDepth = 1e-5;  // t = 0: |t| against the scene's depth
// Only catches hangs: generous enough for sanitizer builds on a loaded machine (runs take < 1 s in Release).
constexpr double kMaxSecondsPerRun = 60.0;

std::string TempDir() {
  const char* dir = std::getenv("TEST_TMPDIR");
  std::string d = (dir ? std::string(dir) : ::testing::TempDir()) + "/degenerate";
  std::filesystem::create_directories(d);
  return d;
}

struct Run {
  int exit_code = -1;
  std::string output;  // stdout + stderr
  double seconds = 0.0;
};

Run Calibrate(const std::string& args) {
  Run run;
  const std::string log = TempDir() + "/calibrate.log";
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system((std::string(NCSFM_CALIBRATE_BIN) + " " + args + " > " + log + " 2>&1").c_str());
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  run.output = ss.str();
  return run;
}

struct Expectation {
  std::string flags;                  // extra ncsfm_calibrate flags, e.g. --camera_class=non-central
  bool must_fail = false;             // no pose is defined: exit 1 only
  std::vector<std::string> phrases;   // exit 1: the message contains one of these
  std::string unobservable;           // exit 0: the result must declare this component unobservable
  int min_inliers = 0;                // exit 0: at least this many inliers
};

// No pose is defined: exit 1 naming one of `phrases`.
Expectation MustFail(const std::string& flags, const std::vector<std::string>& phrases) {
  Expectation e;
  e.flags = flags;
  e.must_fail = true;
  e.phrases = phrases;
  return e;
}

// A correct pose (declaring `unobservable`, if given) or exit 1 naming one of `phrases`.
Expectation PoseOrFailure(const std::vector<std::string>& phrases, const std::string& unobservable = "") {
  Expectation e;
  e.phrases = phrases;
  e.unobservable = unobservable;
  return e;
}

// Runs the scene through the CLI; returns the exit code.
int RunScene(const DegenerateScene& scene, const Expectation& expect) {
  std::string file_stem = scene.name + expect.flags;
  for (char& ch : file_stem) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  const std::string rays = TempDir() + "/" + file_stem + ".rays";
  const std::string out = TempDir() + "/" + file_stem + ".result.json";
  std::filesystem::remove(out);
  RayCorrespondences data;
  data.rays1 = scene.rays1;
  data.rays2 = scene.rays2;
  std::string error;
  EXPECT_TRUE(WriteRayFile(rays, data, &error)) << error;
  const Run run = Calibrate("--rays=" + rays + " --out=" + out + " " + expect.flags);
  const std::string who = scene.name + " " + expect.flags;
  std::printf("%s: exit %d in %.2f s\n", who.c_str(), run.exit_code, run.seconds);
  EXPECT_LT(run.seconds, kMaxSecondsPerRun) << who;
  if (run.exit_code == 1) {
    bool named = false;
    for (const std::string& p : expect.phrases) named = named || run.output.find(p) != std::string::npos;
    EXPECT_TRUE(named) << who << ": the message does not say what is degenerate:\n" << run.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << who << ": a result was written on failure";
    return 1;
  }
  if (run.exit_code != 0) {
    ADD_FAILURE() << who << ": exit " << run.exit_code << "\n" << run.output;
    return run.exit_code;
  }
  EXPECT_FALSE(expect.must_fail) << who << ": exit 0 where no pose is defined\n" << run.output;
  CalibrationResult result;
  if (!ReadCalibrationResult(out, &result, &error)) {
    ADD_FAILURE() << who << ": " << error;
    return 0;
  }
  const auto unobservable = [&result](const char* name) {
    return std::find(result.unobservable.begin(), result.unobservable.end(), name) != result.unobservable.end();
  };
  if (!expect.unobservable.empty()) {
    EXPECT_TRUE(unobservable(expect.unobservable.c_str())) << who << ": " << expect.unobservable << " not declared";
  }
  EXPECT_GE(result.num_inliers, expect.min_inliers) << who << "\n" << run.output;
  EXPECT_LT(RotationAngleBetween(result.rotation, scene.truth.rotation) * kRadToDeg, kMaxRotationErrorDeg)
      << who << ": exit 0 with a wrong rotation\n" << run.output;
  const double t_norm = scene.truth.translation.norm();
  if (t_norm == 0.0) {
    EXPECT_LT(result.translation.norm(), kMaxTranslationErrorPerDepth * scene.scene_depth)
        << who << ": exit 0 with t = " << result.translation.transpose() << " for a pure rotation";
  } else if (!unobservable("translation_along_axis") && !unobservable("translation_scale")) {
    EXPECT_LT((result.translation - scene.truth.translation).norm(), kMaxRelativeTranslationError * t_norm)
        << who << ": exit 0 with t = " << result.translation.transpose() << ", truth "
        << scene.truth.translation.transpose();
  }
  return 0;
}

TEST(CalibrateDegenerate, NoPoseIsDefined) {
  RunScene(testing_util::IdenticalRaysScene(40), MustFail("", {"one line"}));
  RunScene(testing_util::IdenticalRaysScene(40), MustFail("--camera_class=non-central", {"null space"}));
  RunScene(testing_util::ThroughOnePointScene(60, 0),
           MustFail("--camera_class=non-central", {"null space of dimension 10"}));
  for (bool central : {false, true}) {
    const DegenerateScene epi = testing_util::CoplanarRaysScene(central, 50, 0);
    RunScene(epi, MustFail("", {"one plane"}));
    RunScene(epi, MustFail("--camera_class=non-central", {"null space"}));
  }
  RunScene(testing_util::PureRotationScene(CameraClass::kCentralFinite, 80, 0), MustFail("", {"no translation"}));
}

TEST(CalibrateDegenerate, FewerThanMinimal) {
  // Below the classifier's 8 rays (no hint in the file), and below each class's minimal count when forced.
  RunScene(testing_util::FewCorrespondencesScene(CameraClass::kNonCentral, 5), MustFail("", {"too few"}));
  for (CameraClass cls : kAllCameraClasses) {
    RunScene(testing_util::FewCorrespondencesScene(cls, MinimalCorrespondences(cls) - 1),
             MustFail(std::string("--camera_class=") + CameraClassName(cls), {"too few"}));
  }
}

TEST(CalibrateDegenerate, PoseOrStatus) {
  for (CameraClass cls : {CameraClass::kNonCentral, CameraClass::kAxialFinite}) {
    EXPECT_EQ(RunScene(testing_util::PureRotationScene(cls, 80, 0), PoseOrFailure({"no translation", "null space"})),
              0);
  }
  // Coincident axes: the shift along the axis is unobservable and declared so. RANSAC chooses it by cheirality
  // for the hypotheses whose axes coincide (pose/axis_shift.h): with the shift at 0 instead, only 31 of these 60
  // noiseless correspondences were inliers and the default 100000 samples took ~56 s (measured before the fix).
  const DegenerateScene axes = testing_util::CoincidentAxesScene(60, 0);
  Expectation coincident = PoseOrFailure({"axis", "null space"}, "translation_along_axis");
  coincident.min_inliers = 60;
  EXPECT_EQ(RunScene(axes, coincident), 0);
  for (double scale : {1e9, 1e-9}) {
    for (CameraClass cls : {CameraClass::kNonCentral, CameraClass::kAxialFinite, CameraClass::kXSlitFiniteFinite}) {
      // Well posed: the scale alone must not make them fail.
      EXPECT_EQ(RunScene(testing_util::ScaledScene(cls, scale, 3 * MinimalCorrespondences(cls) + 10),
                         PoseOrFailure({"null space"})),
                0);
    }
  }
}

// Pushbroom near coincident direction planes (robust matrix, pushbroom N = 100, 30% outliers, trial 39: the
// gold-standard cost has no minimum near the truth and refinement slides towards R n1 = n2, |t| -> inf). The
// tool keeps the robust estimate and says why: rotation within 1 deg and |t| of the truth's order, where the
// refinement it refused ended at |t| 65-3168 times the truth (seeds 1-3 and the trial's own). The robust
// estimate is only RANSAC's: with seed 1, t is 9 deg off in direction.
TEST(CalibrateDegenerate, PushbroomRefinementIntoTheValleyIsNotKept) {
  const uint64_t seed = RobustTrialSeed(RobustFamily::kPushbroom, 100, 0.3, 39);
  RobustCase c;
  std::string error;
  ASSERT_TRUE(MakeRobustCase(RobustFamily::kPushbroom, 100, 0.3, seed, &c, &error)) << error;
  RayCorrespondences data;
  data.rays1 = c.rays1;
  data.rays2 = c.rays2;
  const std::string rays = TempDir() + "/pushbroom_valley.rays", out = TempDir() + "/pushbroom_valley.result.json";
  ASSERT_TRUE(WriteRayFile(rays, data, &error)) << error;
  std::filesystem::remove(out);
  const ncsfm::Run run = Calibrate("--rays=" + rays + " --out=" + out + " --seed=1");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  CalibrationResult result;
  ASSERT_TRUE(ReadCalibrationResult(out, &result, &error)) << error;
  EXPECT_NE(result.message.find("coincident-planes valley"), std::string::npos) << result.message;
  EXPECT_LT(RotationAngleBetween(result.rotation, c.cam2_from_cam1.rotation) * kRadToDeg, 1.0);
  const double ratio = result.translation.norm() / c.cam2_from_cam1.translation.norm();
  EXPECT_GT(ratio, 0.5) << "t = " << result.translation.transpose();
  EXPECT_LT(ratio, 2.0) << "t = " << result.translation.transpose();
}

}  // namespace
}  // namespace ncsfm
