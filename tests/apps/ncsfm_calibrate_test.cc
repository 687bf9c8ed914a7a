// End-to-end tests of ncsfm_calibrate on files written by ncsfm_datagen, and of its error contract
// (shared/RAYFILE.md: exit 0 / 1 / 2, file:line messages, no result file on failure).
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "ncsfm/io/result_json.h"

namespace ncsfm {
namespace {

std::string TempDir() {
  const char* dir = std::getenv("TEST_TMPDIR");
  std::string d = dir ? dir : ::testing::TempDir();
  std::filesystem::create_directories(d);
  return d;
}

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout + stderr
};

CommandResult RunCommand(const std::string& command) {
  CommandResult run;
  const std::string log = TempDir() + "/command.log";
  const int status = std::system((command + " > " + log + " 2>&1").c_str());
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  run.output = ss.str();
  return run;
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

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
