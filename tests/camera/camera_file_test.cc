#include "ncsfm/camera/camera_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ncsfm/camera/catadioptric_sphere.h"
#include "ncsfm/classify/classify_rays.h"
#include "ncsfm/camera/fisheye.h"
#include "ncsfm/camera/generic_grid.h"
#include "ncsfm/camera/glc.h"
#include "ncsfm/camera/orthographic.h"
#include "ncsfm/camera/pinhole.h"
#include "ncsfm/camera/pushbroom.h"
#include "ncsfm/camera/rig.h"
#include "ncsfm/camera/xslit.h"
#include "ncsfm/util/atomic_file.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

std::string TempDir() {
  const std::string dir = ::testing::TempDir() + "/camera_file_test_" + std::to_string(::getpid());
  mkdir(dir.c_str(), 0755);
  return dir;
}

PinholeParams Pinhole() {
  PinholeParams p;
  p.width = 64, p.height = 48;
  p.fx = 50.125, p.fy = 51.0 / 3.0, p.cx = 31.7, p.cy = 23.3;
  p.k1 = -0.1, p.k2 = 0.01, p.p1 = 1e-4, p.p2 = -2e-4, p.k3 = 1e-3;
  return p;
}

std::unique_ptr<CameraModel> GenericFromFisheye() {
  FisheyeParams f;
  f.width = f.height = 33, f.fx = f.fy = 10, f.cx = f.cy = 16, f.k1 = 0.01;
  std::string error;
  const auto fisheye = FisheyeModel::Create(f, &error);
  RayGrid g;
  g.num_cols = g.num_rows = 5, g.dx = g.dy = 8.0;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      Ray r;
      fisheye->PixelToRay(g.NodePixel(i, j), &r);
      g.rays.push_back(r);
    }
  }
  return GenericGridModel::Create(33, 33, g, fisheye->canonical_frame(), GenericGridOptions(), &error);
}

// One camera of every model.
std::vector<std::unique_ptr<CameraModel>> AllModels() {
  std::string error;
  std::vector<std::unique_ptr<CameraModel>> models;
  models.push_back(PinholeModel::Create(Pinhole(), &error));
  FisheyeParams f;
  f.width = 80, f.height = 60, f.fx = 30.1, f.fy = 30.2, f.cx = 40, f.cy = 30;
  f.k1 = 0.01, f.k2 = -0.002, f.k3 = 3e-4, f.k4 = -1e-5;
  models.push_back(FisheyeModel::Create(f, &error));
  OrthographicParams o;
  o.width = 20, o.height = 10, o.fx = 2.5, o.fy = 3.5, o.cx = 9.5, o.cy = 4.5;
  models.push_back(OrthographicModel::Create(o, &error));
  XSlitParams x;
  x.width = x.height = 50, x.fx = x.fy = 100, x.cx = x.cy = 25;
  x.slit_a_depth = 0.2, x.slit_a_angle = 0.1, x.slit_b_depth = 0.45, x.slit_b_angle = 1.4;
  models.push_back(XSlitModel::Create(x, &error));
  PushbroomParams pb;
  pb.width = 40, pb.height = 400, pb.fx = 60, pb.cx = 20, pb.fy = 30, pb.cy = 1, pb.tilt = -0.3;
  models.push_back(PushbroomModel::Create(pb, &error));
  GlcParams g;
  g.width = g.height = 30, g.f = 10, g.cx = g.cy = 5;
  g.generators = {Eigen::Vector4d(0.1, 0.2, 0.0, 0.0), Eigen::Vector4d(1.5, 0.1, 1.0, 0.0),
                  Eigen::Vector4d(0.3, 1.7, 0.0, 1.0)};
  models.push_back(GlcModel::Create(g, GlcOptions(), &error));
  CatadioptricSphereParams c;
  c.camera = Pinhole();
  c.sphere_centre = Eigen::Vector3d(0.1, 0.05, 2.0);
  c.sphere_radius = 0.6;
  models.push_back(CatadioptricSphereModel::Create(c, &error));
  std::vector<std::unique_ptr<CameraModel>> cams;
  cams.push_back(PinholeModel::Create(Pinhole(), &error));
  cams.push_back(OrthographicModel::Create(o, &error));
  cams.push_back(GenericFromFisheye());  // a central generic grid inside a rig: its own side file
  Random rng(4);
  auto random_pose = [&rng]() {
    const Eigen::Vector3d translation = rng.NormalVector3();  // one draw per statement
    return Rigid3d(rng.UniformRotation(), translation);
  };
  models.push_back(RigModel::Create(std::move(cams), {random_pose(), random_pose(), random_pose()},
                                    RigClassOptions(), &error));
  models.push_back(GenericFromFisheye());
  for (const auto& m : models) EXPECT_TRUE(m) << error;
  return models;
}

void ExpectSameCamera(const CameraModel& a, const CameraModel& b) {
  EXPECT_EQ(a.model_name(), b.model_name());
  EXPECT_EQ(a.width(), b.width());
  EXPECT_EQ(a.height(), b.height());
  EXPECT_EQ(a.Params(), b.Params()) << a.model_name();  // exact: 17 significant digits
  EXPECT_EQ(a.ParamNames(), b.ParamNames());
  EXPECT_EQ(a.camera_class(), b.camera_class());
  int compared = 0;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < 5; ++j) {
      const Eigen::Vector2d pixel((a.width() - 1) * j / 4.0, (a.height() - 1) * i / 4.0);
      Ray ra, rb;
      const bool ok = a.PixelToRay(pixel, &ra);
      ASSERT_EQ(ok, b.PixelToRay(pixel, &rb));
      if (!ok) continue;
      ++compared;
      EXPECT_LT((ra.origin - rb.origin).norm(), 1e-12) << a.model_name();
      EXPECT_LT((ra.direction - rb.direction).norm(), 1e-12) << a.model_name();
    }
  }
  EXPECT_GT(compared, 0) << a.model_name();
}

TEST(CameraFile, EveryModelRoundTripsThroughAFile) {
  const std::string dir = TempDir();
  for (const auto& model : AllModels()) {
    ASSERT_TRUE(model);
    const std::string path = dir + "/" + model->model_name() + ".json";
    std::string error;
    ASSERT_TRUE(WriteCameraFile(path, *model, &error)) << error;
    const auto back = ReadCameraFile(path, &error);
    ASSERT_TRUE(back) << error;
    ExpectSameCamera(*model, *back);
    // Writing what was read gives the same bytes.
    std::string first, second;
    ASSERT_TRUE(ReadFileToString(path, &first, &error));
    ASSERT_TRUE(WriteCameraFile(path, *back, &error)) << error;
    ASSERT_TRUE(ReadFileToString(path, &second, &error));
    EXPECT_EQ(first, second) << model->model_name();
  }
  // Side files next to the JSON.
  struct stat st;
  EXPECT_EQ(stat((dir + "/generic_grid.grid").c_str(), &st), 0);
  EXPECT_EQ(stat((dir + "/rig.camera2.grid").c_str(), &st), 0);
}

TEST(CameraFile, JsonStringRoundTripAndLayout) {
  std::string error, json;
  const auto cam = PinholeModel::Create(Pinhole(), &error);
  ASSERT_TRUE(CameraToJson(*cam, &json, &error)) << error;
  EXPECT_EQ(json.find("{\n  \"model\": \"pinhole\",\n  \"params\": {"), 0u) << json;
  const auto back = CameraFromJson(json, "", &error);
  ASSERT_TRUE(back) << error;
  ExpectSameCamera(*cam, *back);
  // Distortion keys are optional.
  const auto minimal = CameraFromJson(
      R"({"model": "pinhole", "params": {"width": 10, "height": 8, "fx": 5, "fy": 5, "cx": 4.5, "cy": 3.5}})", "",
      &error);
  ASSERT_TRUE(minimal) << error;
  EXPECT_EQ(minimal->Params()[4], 0.0);
  // Generic grids need a side file.
  EXPECT_FALSE(CameraToJson(*GenericFromFisheye(), &json, &error));
  EXPECT_NE(error.find("WriteCameraFile"), std::string::npos) << error;
}

void ExpectJsonError(const std::string& json, const std::string& fragment) {
  std::string error;
  EXPECT_FALSE(CameraFromJson(json, "", &error)) << json;
  EXPECT_NE(error.find(fragment), std::string::npos) << "error: " << error << "\njson: " << json;
}

const char* kPinholeParams = R"("width": 10, "height": 8, "fx": 5, "fy": 5, "cx": 4.5, "cy": 3.5)";

std::string PinholeJson(const std::string& replace_key, const std::string& with) {
  std::string params = kPinholeParams;
  const size_t at = params.find("\"" + replace_key + "\"");
  const size_t end = params.find(',', at);
  params.replace(at, (end == std::string::npos ? params.size() : end) - at, with);
  return R"({"model": "pinhole", "params": {)" + params + "}}";
}

TEST(CameraFile, BadJsonGivesClearErrors) {
  ExpectJsonError("{\"model\": \"pinhole\",", "invalid JSON");
  ExpectJsonError("[1, 2]", "camera: must be a JSON object");
  ExpectJsonError(R"({"params": {}})", "model: missing key");
  ExpectJsonError(R"({"model": 3, "params": {}})", "model: must be a string");
  ExpectJsonError(R"({"model": "lens", "params": {}})", "model: unknown camera model 'lens'");
  ExpectJsonError(R"({"model": "pinhole"})", "params: missing key");
  ExpectJsonError(R"({"model": "pinhole", "params": 4})", "params: must be a JSON object");
  ExpectJsonError(R"({"model": "pinhole", "params": {"width": 10, "height": 8, "fy": 5, "cx": 4.5, "cy": 3.5}})",
                  "params.fx: missing key");
  ExpectJsonError(PinholeJson("fx", R"("f": 5)"), "params.f: unknown key");
  ExpectJsonError(PinholeJson("fx", R"("fx": -5)"), "params.fx: must be > 0");
  ExpectJsonError(PinholeJson("fx", R"("fx": "5")"), "params.fx: must be a number, got string");
  ExpectJsonError(PinholeJson("fx", R"("fx": null)"), "params.fx: must be a number, got null");
  ExpectJsonError(PinholeJson("fx", R"("fx": NaN)"), "invalid JSON");
  ExpectJsonError(PinholeJson("cy", R"("cy": 1e999)"), "number overflow parsing '1e999'");
  ExpectJsonError(PinholeJson("width", R"("width": 10.5)"), "params.width: must be an integer");
  ExpectJsonError(PinholeJson("width", R"("width": 0)"), "params.width: must be > 0");
  ExpectJsonError(PinholeJson("height", R"("height": 99999999999)"), "params.height: integer out of range");
  ExpectJsonError(PinholeJson("cx", R"("cx": 4.5, "kk1": 0.1)"), "params.kk1: unknown key");
  ExpectJsonError(R"({"model": "fisheye", "params": {"width": 10, "height": 8, "fx": 5, "fy": 0, "cx": 1, "cy": 1}})",
                  "params.fy: must be > 0");
  ExpectJsonError(R"({"model": "xslit", "params": {"width": 10, "height": 8, "fx": 5, "fy": 5, "cx": 1, "cy": 1,
                   "slit_a_depth": 1, "slit_a_angle": 0, "slit_b_depth": 1, "slit_b_angle": 1}})",
                  "params.slit_b_depth: must differ");
  ExpectJsonError(R"({"model": "pushbroom", "params": {"width": 10, "height": 8, "fx": 5, "cx": 1, "fy": 2,
                   "cy": 1}})",
                  "params.tilt: missing key");
  ExpectJsonError(R"({"model": "glc", "params": {"width": 10, "height": 8, "f": 5, "cx": 1, "cy": 1,
                   "generators": [[0, 0, 0, 0], [1, 0, 1, 0]]}})",
                  "params.generators: must be an array of 3");
  ExpectJsonError(R"({"model": "glc", "params": {"width": 10, "height": 8, "f": 5, "cx": 1, "cy": 1,
                   "generators": [[0, 0, 0, 0], [1, 0, 1, 0], [0, 0, "a", 1]]}})",
                  "params.generators[2][2]: must be a number");
  ExpectJsonError(R"({"model": "glc", "params": {"width": 10, "height": 8, "f": 5, "cx": 1, "cy": 1,
                   "generators": [[0, 0, 0, 0], [0.1, 0, 1, 0], [2, 0, 3, 0]]}})",
                  "EPI");
  ExpectJsonError(std::string(R"({"model": "catadioptric_sphere", "params": {)") + kPinholeParams +
                      R"(, "sphere_centre": [0, 0, 1], "sphere_radius": 2}})",
                  "params.sphere_centre: the camera centre");
  ExpectJsonError(std::string(R"({"model": "catadioptric_sphere", "params": {)") + kPinholeParams +
                      R"(, "sphere_centre": [0, 0], "sphere_radius": 2}})",
                  "params.sphere_centre: must be an array of 3 numbers");
}

// GlcCameraJson writes what CameraToJson writes for a GlcModel, also for an EPI GLC (no model), which the
// reader then refuses naming the degeneracy.
TEST(CameraFile, GlcCameraJsonMatchesTheModelsAndDescribesAnEpi) {
  GlcParams g;
  g.width = g.height = 30, g.f = 10, g.cx = g.cy = 5;
  g.generators = {Eigen::Vector4d(0.1, 0.2, 0.0, 0.0), Eigen::Vector4d(1.5, 0.1, 1.0, 0.0),
                  Eigen::Vector4d(0.3, 1.7, 0.0, 1.0)};
  std::string error, from_model, from_params;
  const std::unique_ptr<GlcModel> model = GlcModel::Create(g, GlcOptions(), &error);
  ASSERT_NE(model, nullptr) << error;
  ASSERT_TRUE(CameraToJson(*model, &from_model, &error)) << error;
  ASSERT_TRUE(GlcCameraJson(g, GlcOptions(), &from_params, &error)) << error;
  EXPECT_EQ(from_params, from_model);
  // Three coplanar rays: an EPI.
  g.generators = {Eigen::Vector4d(0.0, 0.0, 0.0, 0.0), Eigen::Vector4d(0.1, 0.0, 1.0, 0.0),
                  Eigen::Vector4d(2.0, 0.0, 3.0, 0.0)};
  ASSERT_TRUE(GlcCameraJson(g, GlcOptions(), &from_params, &error)) << error;
  EXPECT_EQ(CameraFromJson(from_params, "", &error), nullptr);
  EXPECT_NE(error.find("EPI"), std::string::npos) << error;
  g.f = std::nan("");
  EXPECT_FALSE(GlcCameraJson(g, GlcOptions(), &from_params, &error));
  EXPECT_NE(error.find("finite"), std::string::npos) << error;
}

TEST(CameraFile, BadRigAndGridGiveClearErrors) {
  // A camera object without its closing brace, so that keys can be appended.
  const std::string cam_open = std::string(R"({"model": "pinhole", "params": {)") + kPinholeParams + "}";
  const std::string cam = cam_open + "}";
  ExpectJsonError(R"({"model": "rig", "params": {"cameras": []}})", "params.cameras: must be a non-empty array");
  ExpectJsonError(R"({"model": "rig", "params": {"cameras": [)" + cam + "]}}",
                  "params.cameras[0].cam_from_rig: missing key");
  ExpectJsonError(R"({"model": "rig", "params": {"cameras": [)" + cam_open +
                      R"(, "cam_from_rig": {"rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 2]], "translation": [0, 0, 0]}}]}})",
                  "params.cameras[0].cam_from_rig.rotation: not a rotation matrix");
  ExpectJsonError(R"({"model": "rig", "params": {"cameras": [)" + cam_open +
                      R"(, "cam_from_rig": {"rotation": [[1, 0, 0], [0, 1, 0]], "translation": [0, 0, 0]}}]}})",
                  "params.cameras[0].cam_from_rig.rotation: must be a 3x3 array");
  ExpectJsonError(R"({"model": "rig", "params": {"cameras": [{"model": "pinhole", "params": {"width": 1}}]}})",
                  "params.cameras[0].params.height: missing key");
  ExpectJsonError(R"({"model": "generic_grid", "params": {"width": 10, "height": 10, "grid_file": "none.grid"}})",
                  "params.grid_file: none.grid: cannot open");
  ExpectJsonError(R"({"model": "generic_grid", "params": {"width": 10, "height": 10, "grid_file": "x.grid",
                   "camera_class": "round"}})",
                  "params.camera_class: unknown camera class 'round'");
  ExpectJsonError(R"({"model": "generic_grid", "params": {"width": 10, "height": 10, "grid_file": "x.grid",
                   "camera_class": "axial-finite", "axis_point": [0, 0, 0]}})",
                  "params.axis_direction: missing key");
  ExpectJsonError(R"({"model": "generic_grid", "params": {"width": 10, "height": 10, "grid_file": "x.grid",
                   "camera_class": "central-finite", "centre": [0, 0, 0], "axis_point": [0, 0, 0]}})",
                  "params.axis_point: unknown key");
  ExpectJsonError(R"({"model": "generic_grid", "params": {"width": 10, "height": 10, "grid_file": "x.grid",
                   "camera_class": "central-infinite", "direction": [0, 0, 0]}})",
                  "geometry is degenerate");
}

TEST(CameraFile, FileErrorsNameTheFile) {
  const std::string dir = TempDir();
  std::string error;
  EXPECT_FALSE(ReadCameraFile(dir + "/missing.json", &error));
  EXPECT_NE(error.find("missing.json"), std::string::npos) << error;
  const std::string bad = dir + "/bad.json";
  ASSERT_TRUE(WriteFileAtomically(bad, R"({"model": "pinhole", "params": {"width": 3}})", &error));
  EXPECT_FALSE(ReadCameraFile(bad, &error));
  EXPECT_EQ(error.find(bad + ": params.height: missing key"), 0u) << error;
  const auto cam = PinholeModel::Create(Pinhole(), &error);
  EXPECT_FALSE(WriteCameraFile("/nonexistent_dir_for_ncsfm/cam.json", *cam, &error));
  EXPECT_NE(error.find("/nonexistent_dir_for_ncsfm/cam.json"), std::string::npos) << error;
  // A corrupt side file is reported through the camera file.
  const std::string path = dir + "/grid_cam.json";
  ASSERT_TRUE(WriteCameraFile(path, *GenericFromFisheye(), &error)) << error;
  std::string bytes;
  ASSERT_TRUE(ReadFileToString(dir + "/grid_cam.grid", &bytes, &error));
  bytes[100] ^= 1;
  ASSERT_TRUE(WriteFileAtomically(dir + "/grid_cam.grid", bytes, &error));
  EXPECT_FALSE(ReadCameraFile(path, &error));
  EXPECT_NE(error.find("params.grid_file: "), std::string::npos) << error;
  EXPECT_NE(error.find("checksum mismatch"), std::string::npos) << error;
  ASSERT_TRUE(WriteFileAtomically(dir + "/grid_cam.grid", bytes.substr(0, 200), &error));
  EXPECT_FALSE(ReadCameraFile(path, &error));
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
}

// Issue 4: every model's rays pass the class detector as the model's declared class (the declaration
// comes from the model's own parameters, never from fitting).
TEST(CameraModels, RaysPassTheClassDetectorAsDeclared) {
  for (const auto& model : AllModels()) {
    ASSERT_TRUE(model);
    std::vector<Ray> rays;
    const int steps = 15;
    for (int i = 0; i < steps; ++i) {
      for (int j = 0; j < steps; ++j) {
        const Eigen::Vector2d pixel((model->width() - 1) * (i + 0.5) / steps, (model->height() - 1) * (j + 0.5) / steps);
        Ray ray;
        if (model->PixelToRay(pixel, &ray)) rays.push_back(ray);
      }
    }
    ASSERT_GE(rays.size(), 20u) << model->model_name();
    RayClassification detected;
    const Status s = ClassifyRays(rays, ClassifyOptions(), &detected);
    ASSERT_TRUE(s.ok()) << model->model_name() << ": " << s.ToString();
    EXPECT_EQ(detected.camera_class, model->camera_class())
        << model->model_name() << ": declared " << CameraClassName(model->camera_class()) << ", detected "
        << CameraClassName(detected.camera_class) << " (" << detected.description << ")";
  }
}

}  // namespace
}  // namespace ncsfm
