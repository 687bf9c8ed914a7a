// End-to-end tests of ncsfm_calibrate's pixel-match input (--matches with camera files written by
// ncsfm_datagen) and of its bad-input contract for matches and camera files: exit 2, one line naming the
// file and the line or key, no result file written, an existing one left untouched.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "calibrate_test_util.h"
#include "ncsfm/io/result_json.h"

namespace ncsfm {
namespace {

using testing_calibrate::CommandResult;
using testing_calibrate::ReadText;
using testing_calibrate::RotationErrorDeg;
using testing_calibrate::RunCommand;
using testing_calibrate::TempDir;
using testing_calibrate::WriteText;

constexpr double kMaxRotationErrorDeg = 0.5;         // 1 px noise, ~100 inliers: measured < 0.1 deg
constexpr double kMaxTranslationDirectionDeg = 5.0;  // central: the direction only
constexpr double kMaxRelativeTranslationError = 0.1; // non-central: |dt| < 10% |t| (or 3 sigma, below)
constexpr double kChi2ThreeDof999 = 16.27;

std::string Calibrate() { return std::string(NCSFM_CALIBRATE_BIN); }

struct Generated {
  std::string prefix;
  CalibrationResult truth;
};

Generated Generate(const std::string& family, const std::string& name, double outlier_ratio, int n = 150) {
  Generated g;
  g.prefix = TempDir() + "/" + name;
  const CommandResult gen = RunCommand(std::string(NCSFM_DATAGEN_BIN) + " --family=" + family +
                                       " --num_correspondences=" + std::to_string(n) +
                                       " --noise_px=1 --focal_px=800 --matches --outlier_ratio=" +
                                       std::to_string(outlier_ratio) + " --seed=7 --out=" + g.prefix);
  EXPECT_EQ(gen.exit_code, 0) << gen.output;
  std::string error;
  EXPECT_TRUE(ReadCalibrationResult(g.prefix + ".truth.json", &g.truth, &error)) << error;
  return g;
}

class CalibrateMatches : public ::testing::TestWithParam<const char*> {};

TEST_P(CalibrateMatches, MatchesTheGroundTruth) {
  const Generated g = Generate(GetParam(), std::string("matches_") + GetParam(), 0.3);
  const std::string out = g.prefix + ".result.json";
  const CommandResult cal =
      RunCommand(Calibrate() + " --matches=" + g.prefix + ".matches --camera1=" + g.prefix + ".camera.json" +
                 " --out=" + out);
  ASSERT_EQ(cal.exit_code, 0) << cal.output;
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(ReadCalibrationResult(out, &result, &error)) << error;
  EXPECT_EQ(result.camera_class, g.truth.camera_class);
  EXPECT_EQ(result.camera_class_detail, g.truth.camera_class_detail);
  EXPECT_EQ(result.num_correspondences, g.truth.num_correspondences);
  EXPECT_LT(RotationErrorDeg(result.rotation, g.truth.rotation), kMaxRotationErrorDeg) << cal.output;
  if (result.translation_scale_observable.value_or(false)) {
    const Eigen::Vector3d dt = result.translation - g.truth.translation;
    bool ok = dt.norm() < kMaxRelativeTranslationError * g.truth.translation.norm();
    if (!ok && result.covariance) {
      const Eigen::Matrix3d cov_t = result.covariance->bottomRightCorner<3, 3>();
      ok = dt.dot(cov_t.ldlt().solve(dt)) < kChi2ThreeDof999;
    }
    EXPECT_TRUE(ok) << "dt = " << dt.transpose() << "\n" << cal.output;
  } else {
    const double cos_angle = result.translation.normalized().dot(g.truth.translation.normalized());
    EXPECT_GT(cos_angle, std::cos(kMaxTranslationDirectionDeg * M_PI / 180.0)) << cal.output;
  }
  // Inliers: the true ones found, few outliers accepted.
  std::vector<char> is_true_inlier(g.truth.num_correspondences, 0);
  for (int i : g.truth.inliers) is_true_inlier[i] = 1;
  int recalled = 0, false_inliers = 0;
  for (int i : result.inliers) (is_true_inlier[i] ? recalled : false_inliers)++;
  EXPECT_GE(recalled, 0.85 * g.truth.num_inliers);
  EXPECT_LE(false_inliers, 0.05 * g.truth.num_correspondences);
  EXPECT_NE(cal.output.find("class: " + g.truth.camera_class_detail), std::string::npos) << cal.output;
  EXPECT_NE(cal.output.find("refined (CONVERGENCE"), std::string::npos) << cal.output;
  EXPECT_TRUE(result.covariance.has_value());
  // The matches through the camera file are the rays of the ray file: the same result from --rays.
  const std::string out_rays = g.prefix + ".result_rays.json";
  ASSERT_EQ(RunCommand(Calibrate() + " --rays=" + g.prefix + ".rays --out=" + out_rays).exit_code, 0);
  CalibrationResult from_rays;
  ASSERT_TRUE(ReadCalibrationResult(out_rays, &from_rays, &error)) << error;
  EXPECT_EQ(from_rays.inliers, result.inliers);
  EXPECT_LT(RotationErrorDeg(from_rays.rotation, result.rotation), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Families, CalibrateMatches,
                         ::testing::Values("fisheye", "generic_grid_fisheye", "pinhole_rig"),
                         [](const auto& info) { return std::string(info.param); });

// An EPI GLC data set from ncsfm_datagen (issue 8's "coplanar rays (EPI)", through data_gen): no pose is
// defined. From the rays the tool fails (exit 1) naming the coplanarity; from the pixel matches it refuses
// the camera file (exit 2: the model cannot be built) naming the EPI. Never a result file.
TEST(CalibrateEpi, DataGenEpiDataSetIsRefusedNamingTheDegeneracy) {
  for (const char* motion : {"in_plane", "generic"}) {
    SCOPED_TRACE(motion);
    const std::string prefix = TempDir() + "/epi_" + motion;
    // Under the generic motion a seed may have the views' planes meet out of view: take the first that works.
    CommandResult gen;
    for (int seed = 1; seed < 20; ++seed) {
      gen = RunCommand(std::string(NCSFM_DATAGEN_BIN) + " --family=glc_epi --motion=" + motion +
                       " --num_correspondences=80 --noise_px=1 --matches --outlier_ratio=0.1 --seed=" +
                       std::to_string(seed) + " --out=" + prefix);
      if (gen.exit_code == 0) break;
      EXPECT_EQ(gen.exit_code, 1) << gen.output;
    }
    ASSERT_EQ(gen.exit_code, 0) << gen.output;
    EXPECT_NE(gen.output.find(", none, "), std::string::npos) << gen.output;  // no Sturm class
    EXPECT_NE(ReadText(prefix + ".truth.json").find("\"pose_estimable\": false"), std::string::npos);

    const std::string out = prefix + ".result.json";
    std::filesystem::remove(out);
    const CommandResult from_rays = RunCommand(Calibrate() + " --rays=" + prefix + ".rays --out=" + out);
    EXPECT_EQ(from_rays.exit_code, 1) << from_rays.output;
    EXPECT_NE(from_rays.output.find("one plane"), std::string::npos) << from_rays.output;
    EXPECT_FALSE(std::filesystem::exists(out));
    const CommandResult forced =
        RunCommand(Calibrate() + " --rays=" + prefix + ".rays --camera_class=non-central --out=" + out);
    EXPECT_EQ(forced.exit_code, 1) << forced.output;
    EXPECT_NE(forced.output.find("null space"), std::string::npos) << forced.output;
    EXPECT_FALSE(std::filesystem::exists(out));
    const CommandResult from_matches = RunCommand(Calibrate() + " --matches=" + prefix + ".matches --camera1=" +
                                                  prefix + ".camera.json --out=" + out);
    EXPECT_EQ(from_matches.exit_code, 2) << from_matches.output;
    EXPECT_NE(from_matches.output.find("EPI"), std::string::npos) << from_matches.output;
    EXPECT_NE(from_matches.output.find("degenerate"), std::string::npos) << from_matches.output;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

TEST(CalibrateMatchesTwoCameraFiles, SecondCameraFileIsUsed) {
  const Generated g = Generate("fisheye", "two_files", 0.2);
  const std::string copy = g.prefix + ".copy.camera.json";
  WriteText(copy, ReadText(g.prefix + ".camera.json"));
  const std::string out = g.prefix + ".result.json";
  const CommandResult cal = RunCommand(Calibrate() + " --matches=" + g.prefix + ".matches --camera1=" + g.prefix +
                                       ".camera.json --camera2=" + copy + " --out=" + out + " --v=1");
  ASSERT_EQ(cal.exit_code, 0) << cal.output;
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(ReadCalibrationResult(out, &result, &error)) << error;
  EXPECT_LT(RotationErrorDeg(result.rotation, g.truth.rotation), kMaxRotationErrorDeg);
  EXPECT_NE(result.message.find("copy.camera.json"), std::string::npos) << result.message;
  // --v=1: the stages are logged.
  for (const char* needle : {"view 1: central-finite, null space dimension 3", "LO-MSAC: ", "local optimisations",
                             "gold standard refinement on ", "timings (ms): read "}) {
    EXPECT_NE(cal.output.find(needle), std::string::npos) << needle << "\n" << cal.output;
  }
}

// Bad input: exit 2, exactly one line of output, containing `expected`; the result file is not written.
class CalibrateMatchErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    g_ = Generate("pinhole_rig", "errors", 0.0, 40);
    camera_ = g_.prefix + ".camera.json";
    matches_ = g_.prefix + ".matches";
    WriteText(existing_, "previous result\n");
    std::filesystem::remove(fresh_);
  }
  void ExpectRefused(const std::string& args, const std::string& expected, const std::string& also_expected = "") {
    SCOPED_TRACE(args);
    for (const std::string& out : {existing_, fresh_}) {
      const CommandResult r = RunCommand(Calibrate() + " " + args + " --out=" + out);
      EXPECT_EQ(r.exit_code, 2) << r.output;
      EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
      EXPECT_NE(r.output.find(also_expected), std::string::npos) << r.output;
      EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    }
    EXPECT_EQ(ReadText(existing_), "previous result\n");
    EXPECT_FALSE(std::filesystem::exists(fresh_));
  }
  // A camera file with `text`, refused with a message starting "<file>: <expected>" and containing `detail`
  // (as the first or the second camera).
  void ExpectBadCamera(const std::string& name, const std::string& text, const std::string& expected,
                       const std::string& detail = "") {
    const std::string path = TempDir() + "/" + name;
    WriteText(path, text);
    ExpectRefused("--matches=" + matches_ + " --camera1=" + path, path + ": " + expected, detail);
    ExpectRefused("--matches=" + matches_ + " --camera1=" + camera_ + " --camera2=" + path, path + ": " + expected,
                  detail);
  }

  Generated g_;
  std::string camera_, matches_;
  const std::string existing_ = TempDir() + "/errors_existing.json";
  const std::string fresh_ = TempDir() + "/errors_fresh.json";
};

const char kPinhole[] = R"({"model": "pinhole", "params": {"width": 640, "height": 480, "fx": 500, "fy": 500,
  "cx": 320, "cy": 240}})";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST_F(CalibrateMatchErrors, UsageErrors) {
  ExpectRefused("--rays=" + g_.prefix + ".rays --matches=" + matches_ + " --camera1=" + camera_,
                "give exactly one input");
  ExpectRefused("", "give exactly one input");
  ExpectRefused("--matches=" + matches_, "--matches needs --camera1");
  ExpectRefused("--rays=" + g_.prefix + ".rays --camera1=" + camera_, "apply to --matches only");
  // Flags gflags itself would reject (with exit status 1).
  ExpectRefused("--matches=" + matches_ + " --camera1=" + camera_ + " --no_such_flag=1", "unknown flag --no_such_flag");
  ExpectRefused("--matches=" + matches_ + " --camera1=" + camera_ + " --seed=abc", "invalid value 'abc' for --seed");
  ExpectRefused("--matches=" + matches_ + " --camera1=" + camera_ + " --ransac=maybe", "for --ransac (bool)");
  ExpectRefused("--matches=" + matches_ + " --camera1=" + camera_ + " --refine_mode=fast", "--refine_mode must be");
  ExpectRefused("--matches=" + matches_ + " --camera1=" + camera_ + " --ransac_subsample=-1", "--ransac_subsample");
  ExpectRefused("--matches=" + matches_ + " --camera1=" + camera_ + " extra", "unexpected argument 'extra'");
}

TEST(CalibrateHelp, DocumentsEveryFlag) {
  const CommandResult r = RunCommand(Calibrate() + " --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* flag : {"-rays ", "-matches ", "-camera1 ", "-camera2 ", "-out ", "-camera_class ", "-ransac ",
                           "-ransac_subsample ", "-refine ", "-refine_mode ", "-gold_standard_max_inliers ",
                           "-threshold_deg ", "-seed ", "-max_iterations ", "--v=1", "Exit codes: 0 success"}) {
    EXPECT_NE(r.output.find(flag), std::string::npos) << flag << "\n" << r.output;
  }
  EXPECT_EQ(r.output.find("-alsologtoemail"), std::string::npos) << "library flags only with --helpfull";
}

TEST_F(CalibrateMatchErrors, BadCameraFiles) {
  const std::string p = kPinhole;
  ExpectRefused("--matches=" + matches_ + " --camera1=" + TempDir() + "/no_such.camera.json", "no_such.camera.json");
  ExpectBadCamera("syntax.json", Replace(p, "\"fy\": 500,", "\"fy\": 500,,"), "invalid JSON: ");
  ExpectBadCamera("syntax_line.json", Replace(p, "\"cy\": 240", "\"cy\": 240,,"), "invalid JSON: ",
                  "parse error at line 2, column 24");
  ExpectBadCamera("empty.json", "", "invalid JSON");
  ExpectBadCamera("not_object.json", "[1, 2]", "camera: must be a JSON object");
  ExpectBadCamera("model.json", Replace(p, "pinhole", "pinhol"), "model");
  ExpectBadCamera("no_model.json", Replace(p, "\"model\": \"pinhole\",", ""), "model: missing key");
  ExpectBadCamera("negative_fx.json", Replace(p, "\"fx\": 500", "\"fx\": -1"), "params.fx: must be > 0");
  ExpectBadCamera("missing_width.json", Replace(p, "\"width\": 640, ", ""), "params.width");
  ExpectBadCamera("unknown_key.json", Replace(p, "\"cx\"", "\"cxx\": 1, \"cx\""), "params.cxx");
  ExpectBadCamera("string_fx.json", Replace(p, "\"fx\": 500", "\"fx\": \"500\""), "params.fx");
  ExpectBadCamera("huge_fx.json", Replace(p, "\"fx\": 500", "\"fx\": 1e999"), "invalid JSON: ", "overflow");
  ExpectBadCamera("fractional_width.json", Replace(p, "\"width\": 640", "\"width\": 640.5"), "params.width");
  ExpectBadCamera("rig_camera.json",
                  R"({"model": "rig", "params": {"cameras": [{"params": {}, "cam_from_rig": {}}]}})",
                  "params.cameras[0]");
  ExpectBadCamera("grid.json",
                  R"({"model": "generic_grid", "params": {"width": 10, "height": 10, "grid_file": "gone.grid"}})",
                  "params.grid_file: " + TempDir() + "/gone.grid: cannot open");
}

TEST_F(CalibrateMatchErrors, BadMatchFiles) {
  struct Case {
    const char* name;
    std::string text;
    std::string expected;  // after "<path>"
  } cases[] = {
      {"outside.matches", "# c\n10 20 30 40\n-5 20 30 40\n", ":3: pixel (-5, 20) of camera 1 (rig) is outside"},
      {"outside2.matches", "10 20 30 1e7\n", ":1: pixel (30, 1e+07) of camera 2 (rig) is outside"},
      {"count.matches", "10 20 30 40\n10 20 30\n", ":2: expected 4 numbers, found 3"},
      {"nan.matches", "10 20 nan 40\n", ":1: field 3 (x2): not a finite number"},
      {"empty.matches", "# only a comment\n", ": no matches"},
  };
  for (const Case& c : cases) {
    const std::string path = TempDir() + "/" + c.name;
    WriteText(path, c.text);
    ExpectRefused("--matches=" + path + " --camera1=" + camera_, path + c.expected);
  }
  ExpectRefused("--matches=" + TempDir() + "/no_such.matches --camera1=" + camera_, "no_such.matches");
}

}  // namespace
}  // namespace ncsfm
