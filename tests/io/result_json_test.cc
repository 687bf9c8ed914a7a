#include "ncsfm/io/result_json.h"

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io_test_util.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

using ::testing::ElementsAre;
using ::testing::ElementsAreArray;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing_io::SameBits;
using Json = nlohmann::ordered_json;

class ResultJsonTest : public testing_io::ScratchDirTest {};

CalibrationResult FullResult() {
  Random rng(17);
  CalibrationResult r;
  r.SetCameraClass(CameraClass::kXSlitFiniteFinite);
  r.rotation = rng.UniformRotation();
  r.translation = rng.NormalVector3();
  r.num_correspondences = 50;
  r.inliers = {0, 3, 7, 49};
  r.num_inliers = 4;
  r.rms_angular_error_deg = 0.0123456789;
  r.translation_scale_observable = true;
  r.unobservable = {"rotation_twofold", "translation_along_axis"};
  Eigen::Matrix<double, 6, 6> a;
  for (int i = 0; i < 36; ++i) a(i / 6, i % 6) = rng.Normal();
  r.covariance = a * a.transpose() * 1e-7;
  Eigen::MatrixXd e(4, 4);
  for (int i = 0; i < 16; ++i) e(i / 4, i % 4) = rng.Normal();
  e(3, 3) = -0.0;
  r.reduced_essential = e;
  r.xslit = CalibrationResult::XSlit{rng.Normal(), 1.0 / 3.0, std::numeric_limits<double>::denorm_min(), 2.0};
  r.scene_plane = CalibrationResult::Plane{rng.UnitVector3(), -7.25 + 1e-13};
  r.timings_ms = {{"solve", 1.25}, {"refine", 30.0}, {"total", 0.1}};
  r.version = "0.1.0";
  r.message = "converged \xE2\x80\x94 4 of 50 inliers";  // UTF-8 em dash
  return r;
}

// The RAYFILE example, written by hand: required keys only, arbitrary layout.
const char kMinimalJson[] = R"({"format": 1, "camera_class": "central", "essential_size": 3,
  "rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], "translation": [0, 0, 1],
  "num_correspondences": 10, "num_inliers": 3, "inliers": [0, 4, 9],
  "rms_angular_error_deg": 0.25})";

void ExpectSameMatrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  for (Eigen::Index i = 0; i < a.size(); ++i) EXPECT_TRUE(SameBits(a(i), b(i))) << a(i) << " vs " << b(i);
}

TEST(ResultJson, RoundTripIsBitExactForEveryField) {
  const CalibrationResult r = FullResult();
  std::string json, error;
  ASSERT_TRUE(FormatCalibrationResult(r, &json, &error)) << error;
  CalibrationResult back;
  ASSERT_TRUE(ParseCalibrationResult(json, "r.json", &back, &error)) << error;
  EXPECT_EQ(back.format, 1);
  EXPECT_EQ(back.camera_class, "x-slit");
  EXPECT_EQ(back.camera_class_detail, "x-slit-finite-finite");
  EXPECT_EQ(back.DetailedCameraClass(), CameraClass::kXSlitFiniteFinite);
  EXPECT_EQ(back.essential_size, 4);
  ExpectSameMatrix(back.rotation, r.rotation);
  ExpectSameMatrix(back.translation, r.translation);
  EXPECT_EQ(back.num_correspondences, 50);
  EXPECT_EQ(back.num_inliers, 4);
  EXPECT_EQ(back.inliers, r.inliers);
  EXPECT_TRUE(SameBits(back.rms_angular_error_deg, r.rms_angular_error_deg));
  EXPECT_EQ(back.translation_scale_observable, true);
  EXPECT_EQ(back.unobservable, r.unobservable);
  ASSERT_TRUE(back.covariance.has_value());
  ExpectSameMatrix(*back.covariance, *r.covariance);
  ASSERT_TRUE(back.reduced_essential.has_value());
  ExpectSameMatrix(*back.reduced_essential, *r.reduced_essential);
  ASSERT_TRUE(back.xslit.has_value());
  EXPECT_TRUE(SameBits(back.xslit->w1, r.xslit->w1));
  EXPECT_TRUE(SameBits(back.xslit->y1, r.xslit->y1));
  EXPECT_TRUE(SameBits(back.xslit->w2, r.xslit->w2));
  EXPECT_TRUE(SameBits(back.xslit->y2, r.xslit->y2));
  ASSERT_TRUE(back.scene_plane.has_value());
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(SameBits(back.scene_plane->normal(k), r.scene_plane->normal(k)));
  EXPECT_TRUE(SameBits(back.scene_plane->distance, r.scene_plane->distance));
  EXPECT_EQ(back.timings_ms, r.timings_ms);
  EXPECT_EQ(back.version, r.version);
  EXPECT_EQ(back.message, r.message);

  std::string again;
  ASSERT_TRUE(FormatCalibrationResult(back, &again, &error)) << error;
  EXPECT_EQ(again, json);
}

TEST(ResultJson, HasTheRayfileKeysWithTheirJsonTypesInOrder) {
  std::string json, error;
  ASSERT_TRUE(FormatCalibrationResult(FullResult(), &json, &error)) << error;
  EXPECT_EQ(json.back(), '\n');
  const Json j = Json::parse(json);
  std::vector<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.push_back(it.key());
  EXPECT_THAT(keys, ElementsAre("format", "camera_class", "camera_class_detail", "essential_size", "rotation",
                                "translation", "num_correspondences", "num_inliers", "inliers",
                                "rms_angular_error_deg", "translation_scale_observable", "unobservable",
                                "covariance", "reduced_essential", "xslit", "scene_plane", "timings_ms", "version",
                                "message"));
  EXPECT_TRUE(j["format"].is_number_integer());
  EXPECT_EQ(j["format"], 1);
  EXPECT_EQ(j["camera_class"], "x-slit");
  EXPECT_TRUE(j["essential_size"].is_number_integer());
  ASSERT_TRUE(j["rotation"].is_array());
  ASSERT_EQ(j["rotation"].size(), 3u);
  for (const auto& row : j["rotation"]) {
    ASSERT_TRUE(row.is_array());
    ASSERT_EQ(row.size(), 3u);
    for (const auto& x : row) EXPECT_TRUE(x.is_number());
  }
  const Eigen::Matrix3d r = FullResult().rotation;
  EXPECT_EQ(j["rotation"][0][1].get<double>(), r(0, 1));  // rows, not columns
  ASSERT_EQ(j["translation"].size(), 3u);
  EXPECT_TRUE(j["num_correspondences"].is_number_integer());
  EXPECT_TRUE(j["num_inliers"].is_number_integer());
  EXPECT_EQ(j["inliers"], Json::array({0, 3, 7, 49}));
  EXPECT_TRUE(j["rms_angular_error_deg"].is_number_float());
  EXPECT_TRUE(j["translation_scale_observable"].is_boolean());
  EXPECT_EQ(j["xslit"]["y2"], 2.0);
  ASSERT_EQ(j["scene_plane"]["normal"].size(), 3u);
  EXPECT_EQ(j["scene_plane"]["distance"], -7.25 + 1e-13);
  EXPECT_EQ(j["timings_ms"]["refine"], 30.0);
}

TEST(ResultJson, PrettyPrintsRowsOnOneLine) {
  CalibrationResult r;
  r.SetCameraClass(CameraClass::kCentralFinite);
  r.translation = Eigen::Vector3d(0, 0, 1);
  r.num_correspondences = 3;
  r.inliers = {0, 2};
  r.num_inliers = 2;
  r.rms_angular_error_deg = 0.5;
  r.timings_ms = {{"solve", 1.5}};
  std::string json, error;
  ASSERT_TRUE(FormatCalibrationResult(r, &json, &error)) << error;
  EXPECT_EQ(json,
            "{\n"
            "  \"format\": 1,\n"
            "  \"camera_class\": \"central\",\n"
            "  \"camera_class_detail\": \"central-finite\",\n"
            "  \"essential_size\": 3,\n"
            "  \"rotation\": [\n"
            "    [1.0, 0.0, 0.0],\n"
            "    [0.0, 1.0, 0.0],\n"
            "    [0.0, 0.0, 1.0]\n"
            "  ],\n"
            "  \"translation\": [0.0, 0.0, 1.0],\n"
            "  \"num_correspondences\": 3,\n"
            "  \"num_inliers\": 2,\n"
            "  \"inliers\": [0, 2],\n"
            "  \"rms_angular_error_deg\": 0.5,\n"
            "  \"timings_ms\": {\n"
            "    \"solve\": 1.5\n"
            "  }\n"
            "}\n");
}

TEST(ResultJson, ReadsTheMinimalRayfileExampleAndIgnoresUnknownKeys) {
  std::string text = kMinimalJson;
  text.insert(text.size() - 1, R"(, "extra": {"anything": [1, "x", null]}, "note": "hi")");
  CalibrationResult r;
  std::string error;
  ASSERT_TRUE(ParseCalibrationResult(text, "min.json", &r, &error)) << error;
  EXPECT_EQ(r.camera_class, "central");
  EXPECT_EQ(r.camera_class_detail, "");
  EXPECT_EQ(r.DetailedCameraClass(), std::nullopt);
  EXPECT_EQ(r.rotation, Eigen::Matrix3d::Identity());
  EXPECT_EQ(r.translation, Eigen::Vector3d(0, 0, 1));
  EXPECT_THAT(r.inliers, ElementsAre(0, 4, 9));
  EXPECT_EQ(r.rms_angular_error_deg, 0.25);
  EXPECT_FALSE(r.translation_scale_observable.has_value());
  EXPECT_TRUE(r.unobservable.empty());
  EXPECT_FALSE(r.covariance.has_value());
  EXPECT_FALSE(r.reduced_essential.has_value());
  EXPECT_FALSE(r.xslit.has_value());
  EXPECT_FALSE(r.scene_plane.has_value());
  EXPECT_TRUE(r.timings_ms.empty());
  // And the minimal result writes only the required keys.
  std::string json;
  ASSERT_TRUE(FormatCalibrationResult(r, &json, &error)) << error;
  EXPECT_EQ(Json::parse(json).size(), 9u);
}

TEST(ResultJson, CameraPoseConvention) {
  CalibrationResult r;
  Random rng(2);
  const Eigen::Vector3d translation = rng.NormalVector3();  // one draw per statement
  const Rigid3d cam2_from_cam1(rng.UniformRotation(), translation);
  r.set_cam2_from_cam1(cam2_from_cam1);
  EXPECT_EQ(r.rotation, cam2_from_cam1.rotation);
  EXPECT_EQ(r.translation, cam2_from_cam1.translation);
  const Eigen::Vector3d x1(1, 2, 3);
  EXPECT_EQ(r.cam2_from_cam1() * x1, cam2_from_cam1.rotation * x1 + cam2_from_cam1.translation);
}

TEST(ResultJson, SetCameraClassIsConsistentForEveryClass) {
  for (const CameraClass c : kAllCameraClasses) {
    CalibrationResult r;
    r.SetCameraClass(c);
    EXPECT_EQ(r.camera_class, CameraFamilyName(c));
    EXPECT_EQ(r.camera_class_detail, CameraClassName(c));
    EXPECT_EQ(r.essential_size, EssentialMatrixSize(c));
    EXPECT_EQ(r.DetailedCameraClass(), c);
    std::string reason;
    EXPECT_TRUE(ValidateCalibrationResult(r, &reason)) << CameraClassName(c) << ": " << reason;
  }
}

// ---- Reader errors: start from the minimal file, break one thing.

struct JsonErrorCase {
  const char* label;
  std::function<void(Json*)> edit;
  std::string error;
};

TEST(ResultJson, ReaderNamesTheOffendingKey) {
  const Json base = Json::parse(kMinimalJson);
  std::vector<JsonErrorCase> cases;
  for (const char* key : {"format", "camera_class", "essential_size", "rotation", "translation",
                          "num_correspondences", "num_inliers", "inliers", "rms_angular_error_deg"}) {
    cases.push_back({key, [key](Json* j) { j->erase(key); }, std::string("key '") + key + "': missing"});
  }
  const std::string family_list = " (expected central, axial, x-slit or non-central)";
  cases.insert(
      cases.end(),
      {
          {"Format2", [](Json* j) { (*j)["format"] = 2; }, "key 'format': unsupported format 2 (this reader knows 1)"},
          {"FormatString", [](Json* j) { (*j)["format"] = "1"; }, "key 'format': expected an integer"},
          {"FormatFloat", [](Json* j) { (*j)["format"] = 1.0; }, "key 'format': expected an integer"},
          {"Family", [](Json* j) { (*j)["camera_class"] = "pinhole"; },
           "key 'camera_class': unknown camera family 'pinhole'" + family_list},
          {"FamilyDetailName", [](Json* j) { (*j)["camera_class"] = "central-finite"; },
           "key 'camera_class': unknown camera family 'central-finite'" + family_list},
          {"FamilyType", [](Json* j) { (*j)["camera_class"] = 3; }, "key 'camera_class': expected a string"},
          {"EssentialSize", [](Json* j) { (*j)["essential_size"] = 6; },
           "key 'essential_size': 6, but the 'central' family has a 3x3 essential matrix"},
          {"DetailFamily", [](Json* j) { (*j)["camera_class_detail"] = "axial-finite"; },
           "key 'camera_class_detail': 'axial-finite' is not of family 'central'"},
          {"DetailUnknown", [](Json* j) { (*j)["camera_class_detail"] = "central"; },
           "key 'camera_class_detail': unknown camera class 'central'"},
          {"RotationRows", [](Json* j) { (*j)["rotation"].erase(2); },
           "key 'rotation': expected 3 rows of 3 numbers, found 2 rows"},
          {"RotationFlat", [](Json* j) { (*j)["rotation"] = Json::array({1, 0, 0}); },
           "key 'rotation': expected 3 rows of 3 numbers (row 1 is not a list of 3)"},
          {"RotationEntry", [](Json* j) { (*j)["rotation"][1][2] = "0"; },
           "key 'rotation': row 2, column 3: expected a number"},
          {"RotationScaled", [](Json* j) { (*j)["rotation"][0][0] = 2; },
           "key 'rotation': not a rotation matrix (max |R^T R - I| = 3.000000, det = 2.000000)"},
          {"RotationReflection", [](Json* j) { (*j)["rotation"][2][2] = -1; },
           "key 'rotation': not a rotation matrix (max |R^T R - I| = 0.000000, det = -1.000000)"},
          {"TranslationSize", [](Json* j) { (*j)["translation"].erase(0); },
           "key 'translation': expected a list of 3 numbers"},
          {"TranslationEntry", [](Json* j) { (*j)["translation"][0] = nullptr; },
           "key 'translation': expected a number"},
          {"NumInliers", [](Json* j) { (*j)["num_inliers"] = 2; }, "key 'num_inliers': 2, but 'inliers' has 3 entries"},
          {"TooManyInliers", [](Json* j) { (*j)["num_inliers"] = 11; },
           "key 'num_inliers': 11 is not in [0, num_correspondences = 10]"},
          {"NegativeCount", [](Json* j) { (*j)["num_correspondences"] = -1; }, "key 'num_correspondences': negative"},
          {"HugeCount", [](Json* j) { (*j)["num_correspondences"] = 10000000000LL; },
           "key 'num_correspondences': integer out of range"},
          {"Unsorted", [](Json* j) { (*j)["inliers"] = Json::array({4, 0, 9}); },
           "key 'inliers': not strictly increasing at entry 1"},
          {"Duplicate", [](Json* j) { (*j)["inliers"] = Json::array({0, 4, 4}); },
           "key 'inliers': not strictly increasing at entry 2"},
          {"OutOfRange", [](Json* j) { (*j)["inliers"] = Json::array({0, 4, 10}); },
           "key 'inliers': entry 2 = 10 is not a data-line index in [0, 10)"},
          {"NegativeIndex", [](Json* j) { (*j)["inliers"] = Json::array({-1, 4, 9}); },
           "key 'inliers': entry 0 = -1 is not a data-line index in [0, 10)"},
          {"IndexType", [](Json* j) { (*j)["inliers"][1] = 4.5; }, "key 'inliers': entry 1: expected an integer"},
          {"InliersType", [](Json* j) { (*j)["inliers"] = "0 4 9"; }, "key 'inliers': expected a list of integers"},
          {"NegativeRms", [](Json* j) { (*j)["rms_angular_error_deg"] = -0.1; }, "key 'rms_angular_error_deg': negative"},
          {"RmsType", [](Json* j) { (*j)["rms_angular_error_deg"] = "0.1"; },
           "key 'rms_angular_error_deg': expected a number"},
          {"ScaleObservable", [](Json* j) { (*j)["translation_scale_observable"] = "yes"; },
           "key 'translation_scale_observable': expected true or false"},
          {"Unobservable", [](Json* j) { (*j)["unobservable"] = Json::array({1}); },
           "key 'unobservable': expected a list of strings"},
          {"UnobservableEmpty", [](Json* j) { (*j)["unobservable"] = Json::array({""}); },
           "key 'unobservable': empty string"},
          {"Covariance", [](Json* j) { (*j)["covariance"] = Json::array({Json::array({1, 2, 3, 4, 5, 6})}); },
           "key 'covariance': expected 6 rows of 6 numbers, found 1 rows"},
          {"ReducedSize",
           [](Json* j) {
             (*j)["reduced_essential"] = Json::array({Json::array({1, 0}), Json::array({0, 1})});
           },
           "key 'reduced_essential': is 2x2, expected essential_size x essential_size = 3x3"},
          {"ReducedRagged",
           [](Json* j) {
             (*j)["reduced_essential"] = Json::array({Json::array({1, 0}), Json::array({0})});
           },
           "key 'reduced_essential': expected a square list of rows of numbers (row 2 is not a list of 2)"},
          {"XSlitMissing", [](Json* j) { (*j)["xslit"] = {{"w1", 0}, {"y1", 1}, {"w2", 0}}; },
           "key 'xslit.y2': missing"},
          {"XSlitType", [](Json* j) { (*j)["xslit"] = Json::array({0, 1, 0, 1}); },
           "key 'xslit': expected an object with w1, y1, w2, y2"},
          {"PlaneType", [](Json* j) { (*j)["scene_plane"] = Json::array({0, 0, 1, 2}); },
           "key 'scene_plane': expected an object with normal and distance"},
          {"PlaneNormalMissing", [](Json* j) { (*j)["scene_plane"] = {{"distance", 2}}; },
           "key 'scene_plane.normal': missing"},
          {"PlaneNormalSize", [](Json* j) { (*j)["scene_plane"] = {{"normal", {0, 1}}, {"distance", 2}}; },
           "key 'scene_plane.normal': expected 3 numbers"},
          {"PlaneDistanceMissing", [](Json* j) { (*j)["scene_plane"] = {{"normal", {0, 0, 1}}}; },
           "key 'scene_plane.distance': missing"},
          {"PlaneNotUnit", [](Json* j) { (*j)["scene_plane"] = {{"normal", {0, 0, 2}}, {"distance", 2}}; },
           "key 'scene_plane.normal': is not of unit length (|n| = 2.000000)"},
          {"TimingType", [](Json* j) { (*j)["timings_ms"] = {{"solve", "fast"}}; },
           "key 'timings_ms.solve': expected a number"},
          {"TimingNegative", [](Json* j) { (*j)["timings_ms"] = {{"solve", -1}}; },
           "key 'timings_ms.solve': not a finite number >= 0"},
          {"Version", [](Json* j) { (*j)["version"] = 1; }, "key 'version': expected a string"},
          {"NotAnObject", [](Json* j) { *j = Json::array({1, 2}); }, "expected a JSON object at the top level"},
      });
  for (const JsonErrorCase& c : cases) {
    Json j = base;
    c.edit(&j);
    CalibrationResult r = FullResult();
    std::string error;
    EXPECT_FALSE(ParseCalibrationResult(j.dump(), "r.json", &r, &error)) << c.label;
    EXPECT_EQ(error, "r.json: " + c.error) << c.label;
    EXPECT_TRUE(r.inliers.empty()) << c.label;  // reset, nothing half-read
    EXPECT_TRUE(r.camera_class.empty()) << c.label;
  }
}

TEST(ResultJson, ReaderRejectsInvalidJsonAndNonFiniteNumbers) {
  CalibrationResult r;
  std::string error;
  EXPECT_FALSE(ParseCalibrationResult("{\"format\": 1,\n  \"camera_class\": }", "r.json", &r, &error));
  EXPECT_THAT(error, StartsWith("r.json: invalid JSON: parse error at line 2, column 19"));
  EXPECT_FALSE(ParseCalibrationResult("{\"format\": NaN}", "r.json", &r, &error));
  EXPECT_THAT(error, StartsWith("r.json: invalid JSON: parse error at line 1"));
  EXPECT_FALSE(ParseCalibrationResult("", "r.json", &r, &error));
  EXPECT_THAT(error, StartsWith("r.json: invalid JSON: "));
  std::string overflow = kMinimalJson;
  overflow.replace(overflow.find("0.25"), 4, "1e999");
  EXPECT_FALSE(ParseCalibrationResult(overflow, "r.json", &r, &error));
  EXPECT_EQ(error, "r.json: invalid JSON: number overflow parsing '1e999'");
}

// ---- Writer.

TEST(ResultJson, WriterRefusesNonFiniteAndInvalidResults) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::pair<std::function<void(CalibrationResult*)>, std::string>> cases = {
      {[&](CalibrationResult* r) { r->rotation(1, 1) = nan; }, "key 'rotation': contains a number that is not finite"},
      {[&](CalibrationResult* r) { r->translation.z() = inf; },
       "key 'translation': contains a number that is not finite"},
      {[&](CalibrationResult* r) { r->rms_angular_error_deg = nan; }, "key 'rms_angular_error_deg': not a finite number"},
      {[&](CalibrationResult* r) { (*r->covariance)(5, 0) = nan; },
       "key 'covariance': contains a number that is not finite"},
      {[&](CalibrationResult* r) { (*r->reduced_essential)(0, 0) = -inf; },
       "key 'reduced_essential': contains a number that is not finite"},
      {[&](CalibrationResult* r) { r->reduced_essential = Eigen::MatrixXd::Zero(3, 3); },
       "key 'reduced_essential': is 3x3, expected essential_size x essential_size = 4x4"},
      {[&](CalibrationResult* r) { r->xslit->y1 = nan; }, "key 'xslit': contains a number that is not finite"},
      {[&](CalibrationResult* r) { r->scene_plane->distance = inf; },
       "key 'scene_plane': contains a number that is not finite"},
      {[&](CalibrationResult* r) { r->timings_ms["solve"] = nan; }, "key 'timings_ms.solve': not a finite number >= 0"},
      {[&](CalibrationResult* r) { r->timings_ms[""] = 1.0; }, "key 'timings_ms': empty stage name"},
      {[&](CalibrationResult* r) { r->message = "bad \xFF byte"; }, "key 'message': not valid UTF-8"},
      {[&](CalibrationResult* r) { r->version = "\xC0\xAF"; }, "key 'version': not valid UTF-8"},  // overlong
      {[&](CalibrationResult* r) { r->unobservable.push_back("\xED\xA0\x80"); },  // surrogate
       "key 'unobservable': not valid UTF-8"},
      {[&](CalibrationResult* r) { r->format = 2; }, "key 'format': must be 1, not 2"},
      {[&](CalibrationResult* r) { *r = CalibrationResult(); },
       "key 'camera_class': unknown camera family '' (expected central, axial, x-slit or non-central)"},
      {[&](CalibrationResult* r) { r->inliers.pop_back(); }, "key 'num_inliers': 4, but 'inliers' has 3 entries"},
      {[&](CalibrationResult* r) { r->rotation = -r->rotation; },
       "key 'rotation': not a rotation matrix (max |R^T R - I| = 0.000000, det = -1.000000)"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    CalibrationResult r = FullResult();
    cases[i].first(&r);
    std::string json = "untouched", error;
    EXPECT_FALSE(FormatCalibrationResult(r, &json, &error)) << i;
    EXPECT_EQ(error, cases[i].second) << i;
    EXPECT_EQ(json, "untouched") << i;
  }
}

TEST_F(ResultJsonTest, WritesAtomicallyAndReadsBack) {
  const CalibrationResult r = FullResult();
  std::string error;
  ASSERT_TRUE(WriteCalibrationResult(Path("result.json"), r, &error)) << error;
  CalibrationResult back;
  ASSERT_TRUE(ReadCalibrationResult(Path("result.json"), &back, &error)) << error;
  EXPECT_EQ(back.inliers, r.inliers);
  ExpectSameMatrix(back.rotation, r.rotation);

  CalibrationResult bad = r;
  bad.rms_angular_error_deg = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(WriteCalibrationResult(Path("result.json"), bad, &error));
  EXPECT_EQ(error, Path("result.json") + ": cannot write: key 'rms_angular_error_deg': not a finite number");
  ASSERT_TRUE(ReadCalibrationResult(Path("result.json"), &back, &error)) << error;  // old file intact
  EXPECT_THAT(ListDir(), ElementsAre("result.json"));

  EXPECT_FALSE(WriteCalibrationResult(Path("no/dir/result.json"), r, &error));
  EXPECT_THAT(error, StartsWith(Path("no/dir/result.json") + ": cannot create a temporary file"));
  EXPECT_THAT(ListDir(), ElementsAre("result.json"));
}

TEST_F(ResultJsonTest, ReadErrorsNameThePath) {
  CalibrationResult r = FullResult();
  std::string error;
  EXPECT_FALSE(ReadCalibrationResult(Path("missing.json"), &r, &error));
  EXPECT_EQ(error, Path("missing.json") + ": cannot open: No such file or directory");
  EXPECT_TRUE(r.inliers.empty());
  WriteRaw(Path("bad.json"), "{\"format\": 1}");
  EXPECT_FALSE(ReadCalibrationResult(Path("bad.json"), &r, &error));
  EXPECT_EQ(error, Path("bad.json") + ": key 'camera_class': missing");
}

}  // namespace
}  // namespace ncsfm
