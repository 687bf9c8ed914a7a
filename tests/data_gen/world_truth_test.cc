#include "data_gen/world_truth.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "data_gen_test_util.h"
#include "ncsfm/camera/camera_file.h"
#include "ncsfm/camera/glc_classify.h"
#include "ncsfm/camera/pixel_matches.h"
#include "ncsfm/io/match_file.h"
#include "ncsfm/io/ray_file.h"
#include "ncsfm/io/result_json.h"

namespace ncsfm {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Pair;
using ::testing::StartsWith;
using testing_data_gen::Options;
using testing_data_gen::SameBits;
using testing_data_gen::SameRays;
using Json = nlohmann::json;

class WorldTruthTest : public testing_data_gen::ScratchDirTest {
 protected:
  SyntheticWorld Generate(const WorldOptions& o) {
    SyntheticWorld w;
    const Status s = GenerateWorld(o, &w);
    EXPECT_TRUE(s.ok()) << s.ToString();
    return w;
  }
  WorldFilePaths Write(const SyntheticWorld& w, const std::string& name, bool matches = false) {
    WorldFilePaths paths;
    std::string error;
    EXPECT_TRUE(WriteWorldFiles(w, Path(name), matches, &paths, &error)) << error;
    return paths;
  }
};

void ExpectSameResult(const CalibrationResult& a, const CalibrationResult& b) {
  EXPECT_EQ(a.format, b.format);
  EXPECT_EQ(a.camera_class, b.camera_class);
  EXPECT_EQ(a.camera_class_detail, b.camera_class_detail);
  EXPECT_EQ(a.essential_size, b.essential_size);
  EXPECT_TRUE(SameBits(a.rotation, b.rotation));
  EXPECT_TRUE(SameBits(a.translation, b.translation));
  EXPECT_EQ(a.num_correspondences, b.num_correspondences);
  EXPECT_EQ(a.num_inliers, b.num_inliers);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_TRUE(SameBits(a.rms_angular_error_deg, b.rms_angular_error_deg));
  EXPECT_EQ(a.translation_scale_observable, b.translation_scale_observable);
  EXPECT_EQ(a.unobservable, b.unobservable);
  ASSERT_EQ(a.xslit.has_value(), b.xslit.has_value());
  if (a.xslit.has_value()) {
    EXPECT_TRUE(SameBits(a.xslit->w1, b.xslit->w1));
    EXPECT_TRUE(SameBits(a.xslit->y1, b.xslit->y1));
    EXPECT_TRUE(SameBits(a.xslit->w2, b.xslit->w2));
    EXPECT_TRUE(SameBits(a.xslit->y2, b.xslit->y2));
  }
  EXPECT_EQ(a.version, b.version);
  EXPECT_EQ(a.message, b.message);
}

TEST_F(WorldTruthTest, FilesReadBackIdentically) {
  for (const WorldFamily& family : WorldFamilies()) {
    if (!family.camera_class.has_value()) continue;  // glc_epi: no result to read back (EpiTruthSaysThe...)
    WorldOptions o = Options(family.name, 12);
    o.noise_rad = 1e-3;
    o.outlier_ratio = 0.1;
    o.random_local_frames = true;
    const SyntheticWorld w = Generate(o);
    const WorldFilePaths paths = Write(w, family.name);
    EXPECT_EQ(paths.rays, Path(std::string(family.name) + ".rays"));
    EXPECT_EQ(paths.truth, Path(std::string(family.name) + ".truth.json"));
    EXPECT_TRUE(paths.matches.empty());

    RayCorrespondences rays;
    std::string error;
    ASSERT_TRUE(ReadRayFile(paths.rays, &rays, &error)) << error;
    EXPECT_TRUE(SameRays(rays.rays1, w.rays1)) << family.name;
    EXPECT_TRUE(SameRays(rays.rays2, w.rays2)) << family.name;
    EXPECT_EQ(rays.units(), "m");
    EXPECT_EQ(rays.camera_hint(), CameraFamilyName(*family.camera_class));
    EXPECT_EQ(rays.source(), WorldCommandLine(w.options));
    EXPECT_EQ(FindMetadata(rays.metadata, "camera_class"), CameraClassName(*family.camera_class));
    EXPECT_EQ(FindMetadata(rays.metadata, "family"), family.name);

    CalibrationResult truth;
    ASSERT_TRUE(ReadCalibrationResult(paths.truth, &truth, &error)) << error;
    ExpectSameResult(truth, MakeTruthResult(w));
  }
}

TEST_F(WorldTruthTest, TruthHasTheResultKeysAndTheGenerator) {
  WorldOptions o = Options("xslit", 4);
  o.noise_rad = 5e-4;
  o.outlier_ratio = 0.2;
  o.random_local_frames = true;
  const SyntheticWorld w = Generate(o);
  const CalibrationResult r = MakeTruthResult(w);
  EXPECT_EQ(r.camera_class, "x-slit");
  EXPECT_EQ(r.camera_class_detail, "x-slit-finite-finite");
  EXPECT_EQ(r.essential_size, 4);
  EXPECT_EQ(r.num_correspondences, 200);
  EXPECT_EQ(r.num_inliers, 160);
  EXPECT_EQ(r.inliers, w.InlierIndices());
  EXPECT_TRUE(SameBits(r.rms_angular_error_deg, w.rms_angular_noise_rad * 180.0 / M_PI));
  EXPECT_EQ(r.translation_scale_observable, true);
  EXPECT_TRUE(r.unobservable.empty());
  ASSERT_TRUE(r.xslit.has_value());
  EXPECT_EQ(r.xslit->w1, w.camera->xslit_w());
  EXPECT_EQ(r.xslit->y2, w.camera->xslit_y());
  EXPECT_TRUE(SameBits(r.rotation, w.cam2_from_cam1.rotation));
  EXPECT_THAT(r.version, StartsWith("ncsfm_datagen "));

  std::string json, error;
  ASSERT_TRUE(FormatTruthJson(w, &json, &error)) << error;
  std::string plain;
  ASSERT_TRUE(FormatCalibrationResult(r, &plain, &error));
  // The result part is exactly what the calibration tool's writer produces.
  EXPECT_EQ(json.compare(0, plain.size() - 3, plain, 0, plain.size() - 3), 0);
  const Json j = Json::parse(json);
  const Json& g = j.at("generator");
  EXPECT_EQ(g.at("family"), "xslit");
  EXPECT_EQ(g.at("motion"), "generic");
  EXPECT_EQ(g.at("seed"), 4);
  EXPECT_EQ(g.at("command"), WorldCommandLine(w.options));
  EXPECT_EQ(g.at("options").at("noise_rad").get<double>(), 5e-4);
  EXPECT_EQ(g.at("options").at("random_local_frames"), true);
  EXPECT_EQ(g.at("outliers").get<std::vector<int>>(), w.OutlierIndices());
  EXPECT_EQ(g.at("rms_angular_noise_rad").get<double>(), w.rms_angular_noise_rad);
  const Json& c = g.at("canonical_from_local");
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      EXPECT_EQ(c.at("rotation").at(row).at(col).get<double>(), w.canonical_from_local.rotation(row, col));
    }
    EXPECT_EQ(c.at("translation").at(row).get<double>(), w.canonical_from_local.translation(row));
    EXPECT_EQ(g.at("canonical_cam2_from_cam1").at("translation").at(row).get<double>(),
              w.canonical_cam2_from_cam1.translation(row));
  }
  EXPECT_EQ(g.at("camera").at("slit_b_point").at(1).get<double>(), w.camera->xslit_y());
  EXPECT_EQ(g.at("camera").at("max_origin_distance").get<double>(), 1.5 * 9.0 + 1.5);
}

TEST_F(WorldTruthTest, UnobservableComponentsOfDegenerateMotions) {
  struct Case {
    const char* family;
    WorldMotion motion;
    std::vector<std::string> unobservable;
    bool scale_observable;
  };
  const Case cases[] = {
      {"stereo_bar", WorldMotion::kCoincidentAxes, {"translation_along_axis"}, true},
      {"spherical_mirror", WorldMotion::kGeneric, {}, true},
      {"axial_infinite", WorldMotion::kSameInfiniteAxis, {"rotation_about_infinite_axis", "translation_transverse"}, true},
      {"pinhole", WorldMotion::kPureRotation, {"translation_scale", "translation_direction"}, false},
      {"orthographic", WorldMotion::kGeneric, {"rotation_about_infinite_axis", "translation_transverse"}, false},
      {"pushbroom_perpendicular", WorldMotion::kGeneric, {"rotation_twofold"}, true},
      {"pushbroom", WorldMotion::kGeneric, {}, true},
  };
  for (const Case& c : cases) {
    WorldOptions o = Options(c.family, 1);
    o.motion = c.motion;
    const CalibrationResult r = MakeTruthResult(Generate(o));
    EXPECT_EQ(r.unobservable, c.unobservable) << c.family;
    EXPECT_EQ(r.translation_scale_observable, c.scale_observable) << c.family;
  }
  WorldOptions o = Options("pushbroom_perpendicular", 1);
  const CalibrationResult r = MakeTruthResult(Generate(o));
  ASSERT_TRUE(r.xslit.has_value());
  EXPECT_EQ(r.xslit->w1, 0.0);
  EXPECT_EQ(r.xslit->y1, 0.0);
}

TEST_F(WorldTruthTest, SameOptionsSameBytesAnotherSeedOtherBytes) {
  WorldOptions o = Options("rig", 21);
  o.noise_rad = 1e-3;
  o.outlier_ratio = 0.15;
  o.planar_scene = true;
  o.random_local_frames = true;
  const WorldFilePaths a = Write(Generate(o), "a");
  const WorldFilePaths b = Write(Generate(o), "b");
  o.seed = 22;
  const WorldFilePaths c = Write(Generate(o), "c");
  const std::string rays_a = ReadAll(a.rays), truth_a = ReadAll(a.truth);
  ASSERT_FALSE(rays_a.empty());
  EXPECT_EQ(rays_a, ReadAll(b.rays));
  EXPECT_EQ(truth_a, ReadAll(b.truth));
  EXPECT_NE(rays_a, ReadAll(c.rays));
  EXPECT_NE(truth_a, ReadAll(c.truth));
}

TEST_F(WorldTruthTest, CommandLineNamesEveryParameter) {
  WorldOptions o = Options("stereo_bar", 77);
  o.noise_rad = 1.0 / 800.0;
  o.max_view_angle_deg = 45.0;
  const SyntheticWorld w = Generate(o);
  EXPECT_EQ(WorldCommandLine(w.options),
            "ncsfm_datagen --family=stereo_bar --motion=generic --num_correspondences=200 --noise_rad=0.00125 "
            "--outlier_ratio=0 --min_rotation_deg=0 --max_rotation_deg=30 --min_translation=0.5 --max_translation=1.5 "
            "--min_depth=4 --max_depth=9 --planar=false --random_local_frames=false --num_cameras=2 "
            "--max_view_angle_deg=45 --seed=77");
  EXPECT_THAT(WorldCommandLine(Options("pinhole", 1)), HasSubstr("--focal_px=800"));
  EXPECT_THAT(WorldCommandLine(Options("xslit", 1)), ::testing::Not(HasSubstr("--num_cameras")));
}

TEST_F(WorldTruthTest, PinholeMatchesAreThePixelsOfTheRays) {
  WorldOptions o = Options("pinhole", 5);
  o.noise_rad = 1.0 / 800.0;
  o.outlier_ratio = 0.1;
  o.focal_px = 600.0;
  const SyntheticWorld w = Generate(o);
  const WorldFilePaths paths = Write(w, "pin", /*matches=*/true);
  ASSERT_EQ(paths.matches, Path("pin.matches"));
  PixelMatches m;
  std::string error;
  ASSERT_TRUE(ReadMatchFile(paths.matches, &m, &error)) << error;
  ASSERT_EQ(m.size(), w.rays1.size());
  EXPECT_THAT(m.metadata[1], Pair("focal_px", "600"));
  constexpr double kPixelTol = 1e-12;
  for (std::size_t i = 0; i < m.size(); ++i) {
    const Eigen::Vector3d d1 = Eigen::Vector3d(m.pixels1[i].x() / 600.0, m.pixels1[i].y() / 600.0, 1.0).normalized();
    const Eigen::Vector3d d2 = Eigen::Vector3d(m.pixels2[i].x() / 600.0, m.pixels2[i].y() / 600.0, 1.0).normalized();
    EXPECT_LT((d1 - w.rays1[i].direction).norm(), kPixelTol) << i;
    EXPECT_LT((d2 - w.rays2[i].direction).norm(), kPixelTol) << i;
  }
}

// The camera-model families write a camera file whose rays of the matched pixels are the written rays.
TEST_F(WorldTruthTest, CameraFileRaysOfTheMatchesAreTheRays) {
  constexpr double kRayTol = 1e-9;  // iterative inversions (distortion, grid projection) to round-off
  for (const char* family : {"fisheye", "generic_grid_fisheye", "pinhole_rig"}) {
    SCOPED_TRACE(family);
    WorldOptions o = Options(family, 3);
    o.num_correspondences = 60;
    o.noise_rad = 1.0 / 800.0;
    o.outlier_ratio = 0.2;
    const SyntheticWorld w = Generate(o);
    const WorldFilePaths paths = Write(w, family, /*matches=*/true);
    ASSERT_EQ(paths.camera, Path(std::string(family) + ".camera.json"));
    std::string error;
    const std::unique_ptr<CameraModel> camera = ReadCameraFile(paths.camera, &error);
    ASSERT_NE(camera, nullptr) << error;
    EXPECT_EQ(camera->camera_class(), FindWorldFamily(family)->camera_class);
    PixelMatches m;
    ASSERT_TRUE(ReadMatchFile(paths.matches, &m, &error)) << error;
    EXPECT_THAT(m.metadata[0].second, HasSubstr("camera model " + camera->model_name() + " (the camera file"));
    std::vector<Ray> rays1, rays2;
    ASSERT_TRUE(RaysFromPixelMatches(*camera, *camera, m.pixels1, m.pixels2, &rays1, &rays2, &error)) << error;
    ASSERT_EQ(rays1.size(), w.rays1.size());
    for (std::size_t i = 0; i < rays1.size(); ++i) {
      EXPECT_LT((rays1[i].direction - w.rays1[i].direction).norm(), kRayTol) << i;
      EXPECT_LT((rays1[i].origin - w.rays1[i].origin).norm(), kRayTol) << i;
      EXPECT_LT((rays2[i].direction - w.rays2[i].direction).norm(), kRayTol) << i;
      EXPECT_LT((rays2[i].origin - w.rays2[i].origin).norm(), kRayTol) << i;
    }
  }
}

// For the families built on camera models the camera file and the pixel matches reproduce the rays: reading
// both back and mapping the pixels through the model gives the written rays (noisy ones included).
TEST_F(WorldTruthTest, CameraFileAndMatchesReproduceTheRays) {
  constexpr double kDirectionTol = 1e-9;   // unit directions
  constexpr double kDistanceTol = 1e-9;    // m: the model's ray passes through the written origin
  for (const char* family : {"glc_pinhole", "glc_orthographic", "glc_pencil", "glc_twisted_orthographic",
                             "glc_xslit", "glc_pushbroom", "glc_bilinear", "generic_grid_fisheye",
                             "generic_grid_axial", "generic_grid_noncentral"}) {
    SCOPED_TRACE(family);
    WorldOptions o = Options(family, 3);
    o.num_correspondences = 60;
    o.noise_rad = 1e-3;
    o.outlier_ratio = 0.1;
    const SyntheticWorld w = Generate(o);
    ASSERT_EQ(w.pixels1.size(), w.rays1.size());
    const WorldFilePaths paths = Write(w, family, /*matches=*/true);
    std::string camera_path, error;
    ASSERT_TRUE(WriteWorldCameraFile(w, Path(family), &camera_path, &error)) << error;
    EXPECT_EQ(camera_path, Path(std::string(family) + ".camera.json"));
    EXPECT_EQ(paths.camera, camera_path);  // --matches wrote it already, through the same function
    const std::unique_ptr<CameraModel> camera = ReadCameraFile(camera_path, &error);
    ASSERT_NE(camera, nullptr) << error;
    EXPECT_EQ(camera->camera_class(), w.camera_class);
    PixelMatches m;
    RayCorrespondences rays;
    ASSERT_TRUE(ReadMatchFile(paths.matches, &m, &error)) << error;
    ASSERT_TRUE(ReadRayFile(paths.rays, &rays, &error)) << error;
    std::vector<Ray> rays1, rays2;
    ASSERT_TRUE(RaysFromPixelMatches(*camera, *camera, m.pixels1, m.pixels2, &rays1, &rays2, &error)) << error;
    ASSERT_EQ(rays1.size(), rays.rays1.size());
    for (std::size_t i = 0; i < rays1.size(); ++i) {
      for (const auto& [model_ray, written] :
           {std::make_pair(rays1[i], rays.rays1[i]), std::make_pair(rays2[i], rays.rays2[i])}) {
        const Eigen::Vector3d d = written.direction.normalized();
        EXPECT_LT((model_ray.direction.normalized() - d).norm(), kDirectionTol) << "row " << i;
        const Eigen::Vector3d v = written.origin - model_ray.origin;
        EXPECT_LT((v - v.dot(d) * d).norm(), kDistanceTol) << "row " << i;
      }
    }
  }
  // No model, or rays not in the model's frame: no camera file.
  std::string path, error;
  EXPECT_FALSE(WriteWorldCameraFile(Generate(Options("rig", 1)), Path("rig"), &path, &error));
  EXPECT_THAT(error, HasSubstr("no camera model"));
  WorldOptions local = Options("glc_xslit", 1);
  local.random_local_frames = true;
  EXPECT_FALSE(WriteWorldCameraFile(Generate(local), Path("glc"), &path, &error));
  EXPECT_THAT(error, HasSubstr("random local frame"));
}

// glc_epi (no Sturm class): the truth has the result's keys, but no class and "pose_estimable": false; the
// ray file gives no class hint; the camera file and the matches reproduce the rays; everything is
// reproducible bit for bit.
TEST_F(WorldTruthTest, EpiTruthSaysThePoseIsNotEstimable) {
  for (const WorldMotion motion : {WorldMotion::kInPlane, WorldMotion::kGeneric}) {
    SCOPED_TRACE(WorldMotionName(motion));
    WorldOptions o = Options("glc_epi", 2);
    o.motion = motion;
    o.num_correspondences = 60;
    o.noise_rad = 1e-3;
    o.outlier_ratio = 0.1;
    // Under the generic motion some seeds have the views' planes meet out of view (epi_camera_test): take
    // the first seed that generates.
    SyntheticWorld probe;
    while (o.seed < 20 && !GenerateWorld(o, &probe).ok()) ++o.seed;
    const SyntheticWorld w = Generate(o);
    ASSERT_EQ(w.rays1.size(), 60u);
    const std::string name = std::string("epi_") + WorldMotionName(motion);
    const WorldFilePaths paths = Write(w, name, /*matches=*/true);
    ASSERT_EQ(paths.camera, Path(name + ".camera.json"));

    const Json truth = Json::parse(ReadAll(paths.truth));
    EXPECT_EQ(truth["format"], 1);
    EXPECT_TRUE(truth["camera_class"].is_null());
    EXPECT_TRUE(truth["essential_size"].is_null());
    EXPECT_EQ(truth["pose_estimable"], false);
    EXPECT_THAT(truth["degeneracy"].get<std::string>(), HasSubstr("coplanar rays (EPI)"));
    EXPECT_FALSE(truth.contains("camera_class_detail"));
    EXPECT_FALSE(truth.contains("unobservable"));
    for (int r = 0; r < 3; ++r) {
      EXPECT_TRUE(SameBits(truth["translation"][r].get<double>(), w.cam2_from_cam1.translation(r)));
      for (int k = 0; k < 3; ++k) {
        EXPECT_TRUE(SameBits(truth["rotation"][r][k].get<double>(), w.cam2_from_cam1.rotation(r, k)));
      }
    }
    EXPECT_EQ(truth["num_correspondences"], 60);
    EXPECT_EQ(truth["num_inliers"], 54);
    EXPECT_EQ(truth["inliers"].get<std::vector<int>>(), w.InlierIndices());
    EXPECT_EQ(truth["generator"]["family"], "glc_epi");
    EXPECT_EQ(truth["generator"]["motion"], WorldMotionName(motion));
    // Not a calibration result: the reader refuses it.
    CalibrationResult result;
    std::string error;
    EXPECT_FALSE(ReadCalibrationResult(paths.truth, &result, &error));
    EXPECT_THAT(error, HasSubstr("camera_class"));

    RayCorrespondences rays;
    ASSERT_TRUE(ReadRayFile(paths.rays, &rays, &error)) << error;
    EXPECT_TRUE(SameRays(rays.rays1, w.rays1));
    EXPECT_FALSE(rays.camera_hint().has_value());
    EXPECT_EQ(FindMetadata(rays.metadata, "camera_class"), "none");
    EXPECT_THAT(FindMetadata(rays.metadata, "degeneracy").value_or(""), HasSubstr("coplanar rays (EPI)"));

    // The camera file is a glc file that the reader refuses as an EPI; its generators and the matched
    // pixels give the written rays.
    EXPECT_EQ(ReadCameraFile(paths.camera, &error), nullptr);
    EXPECT_THAT(error, HasSubstr("EPI"));
    const Json camera = Json::parse(ReadAll(paths.camera));
    ASSERT_EQ(camera["model"], "glc");
    const Json& p = camera["params"];
    GlcGenerators g;
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < 4; ++k) g[i](k) = p["generators"][i][k].get<double>();
    }
    const double f = p["f"].get<double>(), cx = p["cx"].get<double>(), cy = p["cy"].get<double>();
    PixelMatches m;
    ASSERT_TRUE(ReadMatchFile(paths.matches, &m, &error)) << error;
    ASSERT_EQ(m.pixels1.size(), w.rays1.size());
    EXPECT_THAT(m.metadata[0].second, HasSubstr("camera model glc"));
    for (std::size_t i = 0; i < m.pixels1.size(); ++i) {
      for (const auto& [pixel, written] :
           {std::make_pair(m.pixels1[i], rays.rays1[i]), std::make_pair(m.pixels2[i], rays.rays2[i])}) {
        const Ray model_ray = GlcRayAt(g, (pixel.x() - cx) / f, (pixel.y() - cy) / f);
        const Eigen::Vector3d d = written.direction.normalized();
        EXPECT_LT((model_ray.direction.normalized() - d).norm(), 1e-9) << "row " << i;
        const Eigen::Vector3d v = written.origin - model_ray.origin;
        EXPECT_LT((v - v.dot(d) * d).norm(), 1e-9) << "row " << i;
      }
    }

    // Bit for bit: the same options write the same bytes.
    const WorldFilePaths again = Write(Generate(o), name + "_again", /*matches=*/true);
    for (const auto& [a, b] : {std::make_pair(paths.rays, again.rays), std::make_pair(paths.truth, again.truth),
                               std::make_pair(paths.matches, again.matches),
                               std::make_pair(paths.camera, again.camera)}) {
      EXPECT_EQ(ReadAll(a), ReadAll(b)) << a;
    }
  }
}

TEST_F(WorldTruthTest, WritingFailuresAreReported) {
  const SyntheticWorld rig = Generate(Options("rig", 1));
  WorldFilePaths paths;
  std::string error;
  EXPECT_FALSE(WriteWorldFiles(rig, Path("rig"), /*write_matches=*/true, &paths, &error));
  EXPECT_THAT(error, HasSubstr("no pixel matches"));
  EXPECT_TRUE(ListDirEmpty());
  EXPECT_FALSE(WriteWorldFiles(rig, Path("missing/dir/rig"), false, &paths, &error));
  EXPECT_THAT(error, HasSubstr("missing/dir/rig.rays"));
  EXPECT_TRUE(paths.rays.empty());
  EXPECT_FALSE(WriteWorldFiles(SyntheticWorld(), Path("empty"), false, &paths, &error));
  EXPECT_THAT(error, HasSubstr("empty world"));
  WorldOptions local = Options("pinhole", 1);
  local.random_local_frames = true;  // pixels would not match the rays' frame
  EXPECT_FALSE(WriteWorldFiles(Generate(local), Path("pin"), true, &paths, &error));
}

}  // namespace
}  // namespace ncsfm
