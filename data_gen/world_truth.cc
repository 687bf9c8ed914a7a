#include "data_gen/world_truth.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <glog/logging.h>
#include <nlohmann/json.hpp>

#include "data_gen/epi_camera.h"
#include "data_gen/number_text.h"
#include "ncsfm/camera/camera_file.h"
#include "ncsfm/camera/camera_model.h"
#include "ncsfm/util/atomic_file.h"

#ifndef NCSFM_DATAGEN_VERSION
#error "NCSFM_DATAGEN_VERSION must be defined by the build"
#endif

namespace ncsfm {
namespace {

using Json = nlohmann::ordered_json;
using internal::ShortestDouble;

constexpr double kRadToDeg = 180.0 / M_PI;

const char* Bool(bool b) { return b ? "true" : "false"; }

Json MatrixJson(const Eigen::MatrixXd& m) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    Json row = Json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

Json VectorJson(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

Json PoseJson(const Rigid3d& pose) {
  Json j;
  j["rotation"] = MatrixJson(pose.rotation);
  j["translation"] = VectorJson(pose.translation);
  return j;
}

Json ParameterJson(const CameraParameter& p) {
  switch (p.shape) {
    case CameraParameter::Shape::kScalar:
      return p.value.size() > 0 ? Json(p.value(0, 0)) : Json();
    case CameraParameter::Shape::kList: {
      Json a = Json::array();
      for (Eigen::Index i = 0; i < p.value.rows(); ++i) {
        for (Eigen::Index j = 0; j < p.value.cols(); ++j) a.push_back(p.value(i, j));
      }
      return a;
    }
    case CameraParameter::Shape::kRows:
      break;
  }
  return MatrixJson(p.value);
}

Json OptionsJson(const WorldOptions& o) {
  Json j;
  j["num_correspondences"] = o.num_correspondences;
  j["noise_rad"] = o.noise_rad;
  j["outlier_ratio"] = o.outlier_ratio;
  j["min_rotation_deg"] = o.min_rotation_deg;
  j["max_rotation_deg"] = o.max_rotation_deg;
  j["min_translation"] = o.min_translation;
  j["max_translation"] = o.max_translation;
  j["min_depth"] = o.min_depth;
  j["max_depth"] = o.max_depth;
  j["planar"] = o.planar_scene;
  j["random_local_frames"] = o.random_local_frames;
  j["num_cameras"] = o.num_cameras;
  j["max_view_angle_deg"] = o.max_view_angle_deg;
  j["focal_px"] = o.focal_px;
  return j;
}

// The layout of io/result_json.h's writer: 2-space indent, arrays of scalars on one line.
bool IsScalarArray(const Json& j) {
  if (!j.is_array()) return false;
  for (const Json& x : j) {
    if (x.is_structured()) return false;
  }
  return true;
}

void AppendPretty(const Json& j, int indent, std::string* out) {
  const std::string inner(static_cast<std::size_t>(indent + 2), ' ');
  const std::string outer(static_cast<std::size_t>(indent), ' ');
  if (j.is_object() && !j.empty()) {
    *out += "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!first) *out += ",\n";
      first = false;
      *out += inner + Json(it.key()).dump() + ": ";
      AppendPretty(it.value(), indent + 2, out);
    }
    *out += "\n" + outer + "}";
  } else if (j.is_array() && !j.empty() && !IsScalarArray(j)) {
    *out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (i > 0) *out += ",\n";
      *out += inner;
      AppendPretty(j[i], indent + 2, out);
    }
    *out += "\n" + outer + "]";
  } else if (j.is_array()) {
    *out += "[";
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (i > 0) *out += ", ";
      *out += j[i].dump();
    }
    *out += "]";
  } else {
    *out += j.dump();
  }
}

std::string Join(const std::string& prefix, const char* suffix) { return prefix + suffix; }

// The truth of a world whose family has no Sturm class (glc_epi): the keys of a calibration result, in its
// order, with camera_class and essential_size null, the motion the data were made with, and
// "pose_estimable": false with the "degeneracy" (world_truth.h).
bool FormatNotEstimableTruth(const SyntheticWorld& world, std::string* text, std::string* error) {
  if (!world.cam2_from_cam1.rotation.allFinite() || !world.cam2_from_cam1.translation.allFinite() ||
      !std::isfinite(world.rms_angular_noise_rad)) {
    *error = "the ground truth has a non-finite value";
    return false;
  }
  const std::vector<int> inliers = world.InlierIndices();
  Json j;
  j["format"] = 1;
  j["camera_class"] = nullptr;
  j["essential_size"] = nullptr;
  j["rotation"] = MatrixJson(world.cam2_from_cam1.rotation);
  j["translation"] = VectorJson(world.cam2_from_cam1.translation);
  j["num_correspondences"] = world.rays1.size();
  j["num_inliers"] = inliers.size();
  j["inliers"] = inliers;
  j["rms_angular_error_deg"] = world.rms_angular_noise_rad * kRadToDeg;
  j["pose_estimable"] = false;
  j["degeneracy"] = kCoplanarRaysDegeneracy;
  j["version"] = std::string("ncsfm_datagen ") + NCSFM_DATAGEN_VERSION;
  j["message"] = std::string("ground truth: family ") + world.options.family + " (no Sturm class), motion " +
                 WorldMotionName(world.options.motion) + ", " + std::to_string(inliers.size()) + " of " +
                 std::to_string(world.rays1.size()) +
                 " correspondences are inliers; the relative pose is not estimable from these rays (rotation "
                 "and translation are the motion the data were made with); rms_angular_error_deg is the noise "
                 "drawn";
  text->clear();
  AppendPretty(j, 0, text);
  *text += "\n";
  return true;
}

}  // namespace

std::string WorldCommandLine(const WorldOptions& o) {
  const WorldFamily* f = FindWorldFamily(o.family);
  std::string s = "ncsfm_datagen --family=" + o.family;
  s += std::string(" --motion=") + WorldMotionName(o.motion);
  s += " --num_correspondences=" + std::to_string(o.num_correspondences);
  s += " --noise_rad=" + ShortestDouble(o.noise_rad);
  s += " --outlier_ratio=" + ShortestDouble(o.outlier_ratio);
  s += " --min_rotation_deg=" + ShortestDouble(o.min_rotation_deg);
  s += " --max_rotation_deg=" + ShortestDouble(o.max_rotation_deg);
  s += " --min_translation=" + ShortestDouble(o.min_translation);
  s += " --max_translation=" + ShortestDouble(o.max_translation);
  s += " --min_depth=" + ShortestDouble(o.min_depth);
  s += " --max_depth=" + ShortestDouble(o.max_depth);
  s += std::string(" --planar=") + Bool(o.planar_scene);
  s += std::string(" --random_local_frames=") + Bool(o.random_local_frames);
  if (f != nullptr && f->uses_num_cameras) s += " --num_cameras=" + std::to_string(o.num_cameras);
  if (f != nullptr && f->uses_view_angle) s += " --max_view_angle_deg=" + ShortestDouble(o.max_view_angle_deg);
  if (f != nullptr && f->has_pixel_model) s += " --focal_px=" + ShortestDouble(o.focal_px);
  s += " --seed=" + std::to_string(o.seed);
  return s;
}

CalibrationResult MakeTruthResult(const SyntheticWorld& world) {
  CHECK(world.camera_class.has_value()) << "family " << world.options.family
                                        << " has no Sturm class and no calibration result (FormatTruthJson)";
  CalibrationResult r;
  r.SetCameraClass(*world.camera_class);
  r.set_cam2_from_cam1(world.cam2_from_cam1);
  r.num_correspondences = static_cast<int>(world.rays1.size());
  r.inliers = world.InlierIndices();
  r.num_inliers = static_cast<int>(r.inliers.size());
  r.rms_angular_error_deg = world.rms_angular_noise_rad * kRadToDeg;
  r.translation_scale_observable = IsScaleObservable(*world.camera_class);
  const double w = world.camera != nullptr ? world.camera->xslit_w() : 0.0;
  r.unobservable = UnobservableComponents(*world.camera_class, world.options.motion, w);
  if (world.camera_class == CameraClass::kXSlitFiniteFinite ||
      world.camera_class == CameraClass::kXSlitFiniteInfinite) {
    const double y = world.camera->xslit_y();
    r.xslit = CalibrationResult::XSlit{w, y, w, y};
  }
  r.version = std::string("ncsfm_datagen ") + NCSFM_DATAGEN_VERSION;
  r.message = std::string("ground truth: family ") + world.options.family + " (" +
              CameraClassName(*world.camera_class) + "), motion " + WorldMotionName(world.options.motion) + ", " +
              std::to_string(r.num_inliers) + " of " + std::to_string(r.num_correspondences) +
              " correspondences are inliers; rms_angular_error_deg is the noise drawn";
  return r;
}

bool FormatTruthJson(const SyntheticWorld& world, std::string* json, std::string* error) {
  if (world.camera == nullptr || world.rays1.empty()) {
    *error = "empty world (GenerateWorld did not succeed)";
    return false;
  }
  std::string text;
  if (world.camera_class.has_value()) {
    if (!FormatCalibrationResult(MakeTruthResult(world), &text, error)) return false;
  } else if (!FormatNotEstimableTruth(world, &text, error)) {
    return false;
  }
  const std::string kEnd = "\n}\n";
  if (text.size() < kEnd.size() || text.compare(text.size() - kEnd.size(), kEnd.size(), kEnd) != 0) {
    *error = "unexpected layout of FormatCalibrationResult's output (no closing brace)";
    return false;
  }
  Json g;
  g["family"] = world.options.family;
  g["motion"] = WorldMotionName(world.options.motion);
  g["seed"] = world.options.seed;
  g["command"] = WorldCommandLine(world.options);
  g["options"] = OptionsJson(world.options);
  g["outliers"] = world.OutlierIndices();
  g["rms_angular_noise_rad"] = world.rms_angular_noise_rad;
  g["canonical_from_local"] = PoseJson(world.canonical_from_local);
  g["canonical_cam2_from_cam1"] = PoseJson(world.canonical_cam2_from_cam1);
  Json camera = Json::object();
  for (const CameraParameter& p : world.camera->Parameters()) camera[p.name] = ParameterJson(p);
  g["camera"] = std::move(camera);

  text.resize(text.size() - kEnd.size());
  text += ",\n  \"generator\": ";
  AppendPretty(g, 2, &text);
  text += kEnd;
  *json = std::move(text);
  return true;
}

RayCorrespondences WorldRayCorrespondences(const SyntheticWorld& world) {
  RayCorrespondences data;
  data.rays1 = world.rays1;
  data.rays2 = world.rays2;
  if (world.camera_class.has_value()) {
    data.metadata = {{"units", "m"},
                     {"camera", CameraFamilyName(*world.camera_class)},
                     {"camera_class", CameraClassName(*world.camera_class)}};
  } else {
    // No class hint: there is none to give.
    data.metadata = {{"units", "m"}, {"camera_class", "none"}, {"degeneracy", kCoplanarRaysDegeneracy}};
  }
  data.metadata.push_back({"family", world.options.family});
  data.metadata.push_back({"source", WorldCommandLine(world.options)});
  return data;
}

bool WorldPixelMatches(const SyntheticWorld& world, PixelMatches* matches) {
  if (world.pixels1.empty() || world.pixels1.size() != world.rays1.size()) return false;
  matches->clear();
  matches->pixels1 = world.pixels1;
  matches->pixels2 = world.pixels2;
  if (const auto* epi = dynamic_cast<const EpiGlcCamera*>(world.camera.get())) {
    matches->metadata = {{"pixel_model", "camera model glc (the camera file PREFIX" + std::string(kCameraFileSuffix) +
                                             ", an EPI GLC, which ncsfm refuses as degenerate); its ray of a pixel "
                                             "is the written ray, in the model's frame"},
                         {"image_size_px",
                          std::to_string(epi->params().width) + " " + std::to_string(epi->params().height)}};
  } else if (const CameraModel* model = world.camera != nullptr ? world.camera->camera_model() : nullptr) {
    matches->metadata = {{"pixel_model", "camera model " + model->model_name() + " (the camera file PREFIX" +
                                             kCameraFileSuffix + "); its ray of a pixel is the written ray, in "
                                             "the model's frame"},
                         {"image_size_px", std::to_string(model->width()) + " " + std::to_string(model->height())}};
  } else {
    matches->metadata = {{"pixel_model", "pinhole: x = f X/Z, y = f Y/Z in the camera frame (the rays' frame)"},
                         {"focal_px", ShortestDouble(world.options.focal_px)},
                         {"principal_point_px", "0 0"}};
  }
  matches->metadata.push_back({"family", world.options.family});
  matches->metadata.push_back({"source", WorldCommandLine(world.options)});
  return true;
}

bool WriteWorldCameraFile(const SyntheticWorld& world, const std::string& prefix, std::string* path,
                          std::string* error) {
  const CameraModel* model = world.camera != nullptr ? world.camera->camera_model() : nullptr;
  const std::optional<std::string> text =
      world.camera != nullptr ? world.camera->CameraFileJson() : std::optional<std::string>();
  if (model == nullptr && !text.has_value()) {
    *error = "family " + world.options.family + ": no camera model, so no camera file";
    return false;
  }
  if (world.options.random_local_frames) {
    *error = "family " + world.options.family + ": the rays are in a random local frame, not the camera model's";
    return false;
  }
  const std::string camera_path = Join(prefix, kCameraFileSuffix);
  if (model != nullptr ? !WriteCameraFile(camera_path, *model, error)
                       : !WriteFileAtomically(camera_path, *text, error)) {
    return false;
  }
  *path = camera_path;
  return true;
}

bool WriteWorldFiles(const SyntheticWorld& world, const std::string& prefix, bool write_matches,
                     WorldFilePaths* paths, std::string* error) {
  *paths = WorldFilePaths();
  PixelMatches matches;
  if (write_matches && !WorldPixelMatches(world, &matches)) {
    *error = "family " + world.options.family + ": no pixel matches (no pixel model, or random local frames)";
    return false;
  }
  std::string truth;
  if (!FormatTruthJson(world, &truth, error)) return false;
  const std::string rays_path = Join(prefix, ".rays");
  if (!WriteRayFile(rays_path, WorldRayCorrespondences(world), error)) return false;
  paths->rays = rays_path;
  const std::string truth_path = Join(prefix, ".truth.json");
  if (!WriteFileAtomically(truth_path, truth, error)) return false;
  paths->truth = truth_path;
  if (write_matches) {
    const std::string matches_path = Join(prefix, ".matches");
    if (!WriteMatchFile(matches_path, matches, error)) return false;
    paths->matches = matches_path;
    if ((world.camera->camera_model() != nullptr || world.camera->CameraFileJson().has_value()) &&
        !WriteWorldCameraFile(world, prefix, &paths->camera, error)) {
      return false;
    }
  }
  return true;
}

}  // namespace ncsfm
