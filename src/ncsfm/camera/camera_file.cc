#include "ncsfm/camera/camera_file.h"

#include <cmath>
#include <limits>
#include <set>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ncsfm/camera/catadioptric_sphere.h"
#include "ncsfm/camera/fisheye.h"
#include "ncsfm/camera/generic_grid.h"
#include "ncsfm/camera/glc.h"
#include "ncsfm/camera/orthographic.h"
#include "ncsfm/camera/param_check.h"
#include "ncsfm/camera/pinhole.h"
#include "ncsfm/camera/pushbroom.h"
#include "ncsfm/camera/ray_grid.h"
#include "ncsfm/camera/rig.h"
#include "ncsfm/camera/xslit.h"
#include "ncsfm/util/atomic_file.h"

namespace ncsfm {
namespace {

using Json = nlohmann::ordered_json;
using internal::Fail;

constexpr const char* kKnownModels =
    "pinhole, fisheye, orthographic, xslit, pushbroom, glc, catadioptric_sphere, rig, generic_grid";

// ---------------------------------------------------------------------------------------------------------------
// Reading: typed access to an object's keys with messages naming the key path.

std::string Key(const std::string& where, const std::string& key) { return where.empty() ? key : where + "." + key; }

std::unique_ptr<CameraModel> FailNull(std::string* error, const std::string& message) {
  Fail(error, message);
  return nullptr;
}

const char* TypeName(const Json& j) { return j.type_name(); }

bool CheckObject(const Json& j, const std::string& where, std::string* error) {
  return j.is_object() || Fail(error, where + ": must be a JSON object, got " + TypeName(j));
}

// Every key of obj must be in `allowed`.
bool CheckKeys(const Json& obj, const std::string& where, const std::set<std::string>& allowed, std::string* error) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (!allowed.count(it.key())) return Fail(error, Key(where, it.key()) + ": unknown key");
  }
  return true;
}

bool NumberValue(const Json& j, const std::string& name, double* out, std::string* error) {
  if (!j.is_number()) return Fail(error, name + ": must be a number, got " + TypeName(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) return Fail(error, name + ": must be a finite number");
  *out = v;
  return true;
}

// required = false leaves *out unchanged when the key is absent.
bool GetNumber(const Json& obj, const std::string& where, const std::string& key, bool required, double* out,
               std::string* error) {
  const auto it = obj.find(key);
  if (it == obj.end()) return !required || Fail(error, Key(where, key) + ": missing key");
  return NumberValue(*it, Key(where, key), out, error);
}

bool GetInt(const Json& obj, const std::string& where, const std::string& key, int* out, std::string* error) {
  const auto it = obj.find(key);
  if (it == obj.end()) return Fail(error, Key(where, key) + ": missing key");
  if (!it->is_number_integer()) return Fail(error, Key(where, key) + ": must be an integer, got " + TypeName(*it));
  if (it->is_number_unsigned() ? it->get<uint64_t>() > static_cast<uint64_t>(std::numeric_limits<int>::max())
                               : (it->get<int64_t>() > std::numeric_limits<int>::max() ||
                                  it->get<int64_t>() < std::numeric_limits<int>::min())) {
    return Fail(error, Key(where, key) + ": integer out of range");
  }
  *out = it->get<int>();
  return true;
}

bool GetString(const Json& obj, const std::string& where, const std::string& key, std::string* out,
               std::string* error) {
  const auto it = obj.find(key);
  if (it == obj.end()) return Fail(error, Key(where, key) + ": missing key");
  if (!it->is_string()) return Fail(error, Key(where, key) + ": must be a string, got " + TypeName(*it));
  *out = it->get<std::string>();
  return true;
}

bool NumberArray(const Json& j, const std::string& name, size_t size, double* out, std::string* error) {
  if (!j.is_array() || j.size() != size) {
    return Fail(error, name + ": must be an array of " + std::to_string(size) + " numbers");
  }
  for (size_t i = 0; i < size; ++i) {
    if (!NumberValue(j[i], name + "[" + std::to_string(i) + "]", &out[i], error)) return false;
  }
  return true;
}

bool GetVector3(const Json& obj, const std::string& where, const std::string& key, Eigen::Vector3d* out,
                std::string* error) {
  const auto it = obj.find(key);
  if (it == obj.end()) return Fail(error, Key(where, key) + ": missing key");
  return NumberArray(*it, Key(where, key), 3, out->data(), error);
}

// A model's own validation message ("fx: must be > 0") prefixed with the params path.
bool Validated(bool ok, const std::string& where, const std::string& message, std::string* error) {
  return ok || Fail(error, Key(where, message));
}

// ---------------------------------------------------------------------------------------------------------------
// Per-model readers. `p` is the params object, `where` its path ("params", "params.cameras[0].params").

const std::set<std::string> kPinholeKeys = {"width", "height", "fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};

bool ReadPinholeParams(const Json& p, const std::string& where, PinholeParams* out, std::string* error) {
  PinholeParams q;
  if (!GetInt(p, where, "width", &q.width, error) || !GetInt(p, where, "height", &q.height, error) ||
      !GetNumber(p, where, "fx", true, &q.fx, error) || !GetNumber(p, where, "fy", true, &q.fy, error) ||
      !GetNumber(p, where, "cx", true, &q.cx, error) || !GetNumber(p, where, "cy", true, &q.cy, error) ||
      !GetNumber(p, where, "k1", false, &q.k1, error) || !GetNumber(p, where, "k2", false, &q.k2, error) ||
      !GetNumber(p, where, "p1", false, &q.p1, error) || !GetNumber(p, where, "p2", false, &q.p2, error) ||
      !GetNumber(p, where, "k3", false, &q.k3, error)) {
    return false;
  }
  std::string message;
  if (!Validated(q.IsValid(&message), where, message, error)) return false;
  *out = q;
  return true;
}

std::unique_ptr<CameraModel> ReadPinhole(const Json& p, const std::string& where, std::string* error) {
  PinholeParams q;
  if (!CheckKeys(p, where, kPinholeKeys, error) || !ReadPinholeParams(p, where, &q, error)) return nullptr;
  return PinholeModel::Create(q, error);
}

std::unique_ptr<CameraModel> ReadFisheye(const Json& p, const std::string& where, std::string* error) {
  FisheyeParams q;
  if (!CheckKeys(p, where, {"width", "height", "fx", "fy", "cx", "cy", "k1", "k2", "k3", "k4"}, error) ||
      !GetInt(p, where, "width", &q.width, error) || !GetInt(p, where, "height", &q.height, error) ||
      !GetNumber(p, where, "fx", true, &q.fx, error) || !GetNumber(p, where, "fy", true, &q.fy, error) ||
      !GetNumber(p, where, "cx", true, &q.cx, error) || !GetNumber(p, where, "cy", true, &q.cy, error) ||
      !GetNumber(p, where, "k1", false, &q.k1, error) || !GetNumber(p, where, "k2", false, &q.k2, error) ||
      !GetNumber(p, where, "k3", false, &q.k3, error) || !GetNumber(p, where, "k4", false, &q.k4, error)) {
    return nullptr;
  }
  std::string message;
  if (!Validated(q.IsValid(&message), where, message, error)) return nullptr;
  return FisheyeModel::Create(q, error);
}

std::unique_ptr<CameraModel> ReadOrthographic(const Json& p, const std::string& where, std::string* error) {
  OrthographicParams q;
  if (!CheckKeys(p, where, {"width", "height", "fx", "fy", "cx", "cy"}, error) ||
      !GetInt(p, where, "width", &q.width, error) || !GetInt(p, where, "height", &q.height, error) ||
      !GetNumber(p, where, "fx", true, &q.fx, error) || !GetNumber(p, where, "fy", true, &q.fy, error) ||
      !GetNumber(p, where, "cx", true, &q.cx, error) || !GetNumber(p, where, "cy", true, &q.cy, error)) {
    return nullptr;
  }
  std::string message;
  if (!Validated(q.IsValid(&message), where, message, error)) return nullptr;
  return OrthographicModel::Create(q, error);
}

std::unique_ptr<CameraModel> ReadXSlit(const Json& p, const std::string& where, std::string* error) {
  XSlitParams q;
  if (!CheckKeys(p, where,
                 {"width", "height", "fx", "fy", "cx", "cy", "slit_a_depth", "slit_a_angle", "slit_b_depth",
                  "slit_b_angle"},
                 error) ||
      !GetInt(p, where, "width", &q.width, error) || !GetInt(p, where, "height", &q.height, error) ||
      !GetNumber(p, where, "fx", true, &q.fx, error) || !GetNumber(p, where, "fy", true, &q.fy, error) ||
      !GetNumber(p, where, "cx", true, &q.cx, error) || !GetNumber(p, where, "cy", true, &q.cy, error) ||
      !GetNumber(p, where, "slit_a_depth", true, &q.slit_a_depth, error) ||
      !GetNumber(p, where, "slit_a_angle", true, &q.slit_a_angle, error) ||
      !GetNumber(p, where, "slit_b_depth", true, &q.slit_b_depth, error) ||
      !GetNumber(p, where, "slit_b_angle", true, &q.slit_b_angle, error)) {
    return nullptr;
  }
  std::string message;
  if (!Validated(q.IsValid(&message), where, message, error)) return nullptr;
  return XSlitModel::Create(q, error);
}

std::unique_ptr<CameraModel> ReadPushbroom(const Json& p, const std::string& where, std::string* error) {
  PushbroomParams q;
  if (!CheckKeys(p, where, {"width", "height", "fx", "cx", "fy", "cy", "tilt"}, error) ||
      !GetInt(p, where, "width", &q.width, error) || !GetInt(p, where, "height", &q.height, error) ||
      !GetNumber(p, where, "fx", true, &q.fx, error) || !GetNumber(p, where, "cx", true, &q.cx, error) ||
      !GetNumber(p, where, "fy", true, &q.fy, error) || !GetNumber(p, where, "cy", true, &q.cy, error) ||
      !GetNumber(p, where, "tilt", true, &q.tilt, error)) {
    return nullptr;
  }
  std::string message;
  if (!Validated(q.IsValid(&message), where, message, error)) return nullptr;
  return PushbroomModel::Create(q, error);
}

std::unique_ptr<CameraModel> ReadGlc(const Json& p, const std::string& where, std::string* error) {
  GlcParams q;
  GlcOptions options;
  if (!CheckKeys(p, where, {"width", "height", "f", "cx", "cy", "generators", "relative_tolerance"}, error) ||
      !GetInt(p, where, "width", &q.width, error) || !GetInt(p, where, "height", &q.height, error) ||
      !GetNumber(p, where, "f", true, &q.f, error) || !GetNumber(p, where, "cx", true, &q.cx, error) ||
      !GetNumber(p, where, "cy", true, &q.cy, error) ||
      !GetNumber(p, where, "relative_tolerance", false, &options.relative_tolerance, error)) {
    return nullptr;
  }
  const auto it = p.find("generators");
  const std::string name = Key(where, "generators");
  if (it == p.end()) return FailNull(error, name + ": missing key");
  if (!it->is_array() || it->size() != 3) return FailNull(error, name + ": must be an array of 3 [s, t, u, v] arrays");
  for (int i = 0; i < 3; ++i) {
    if (!NumberArray((*it)[i], name + "[" + std::to_string(i) + "]", 4, q.generators[i].data(), error)) return nullptr;
  }
  std::string message;
  if (!Validated(options.IsValid(&message), where, message, error)) return nullptr;
  if (!Validated(q.IsValid(&message), where, message, error)) return nullptr;
  std::unique_ptr<GlcModel> model = GlcModel::Create(q, options, &message);
  if (!model) return FailNull(error, Key(where, message));
  return model;
}

std::unique_ptr<CameraModel> ReadCatadioptric(const Json& p, const std::string& where, std::string* error) {
  std::set<std::string> keys = kPinholeKeys;
  keys.insert({"sphere_centre", "sphere_radius"});
  CatadioptricSphereParams q;
  if (!CheckKeys(p, where, keys, error) || !ReadPinholeParams(p, where, &q.camera, error) ||
      !GetVector3(p, where, "sphere_centre", &q.sphere_centre, error) ||
      !GetNumber(p, where, "sphere_radius", true, &q.sphere_radius, error)) {
    return nullptr;
  }
  std::string message;
  if (!Validated(q.IsValid(&message), where, message, error)) return nullptr;
  return CatadioptricSphereModel::Create(q, error);
}

std::unique_ptr<CameraModel> ReadCamera(const Json& j, const std::string& where, const std::string& base_directory,
                                        std::string* error);

std::unique_ptr<CameraModel> ReadRig(const Json& p, const std::string& where, const std::string& base_directory,
                                     std::string* error) {
  RigClassOptions options;
  if (!CheckKeys(p, where, {"cameras", "relative_tolerance"}, error) ||
      !GetNumber(p, where, "relative_tolerance", false, &options.relative_tolerance, error)) {
    return nullptr;
  }
  std::string message;
  if (!Validated(options.IsValid(&message), where, message, error)) return nullptr;
  const auto it = p.find("cameras");
  const std::string name = Key(where, "cameras");
  if (it == p.end()) return FailNull(error, name + ": missing key");
  if (!it->is_array() || it->empty()) return FailNull(error, name + ": must be a non-empty array of cameras");
  std::vector<std::unique_ptr<CameraModel>> cameras;
  std::vector<Rigid3d> cams_from_rig;
  for (size_t i = 0; i < it->size(); ++i) {
    const std::string entry = name + "[" + std::to_string(i) + "]";
    const Json& c = (*it)[i];
    if (!CheckObject(c, entry, error) || !CheckKeys(c, entry, {"model", "params", "cam_from_rig"}, error)) {
      return nullptr;
    }
    std::unique_ptr<CameraModel> camera = ReadCamera(c, entry, base_directory, error);
    if (!camera) return nullptr;
    const auto pose = c.find("cam_from_rig");
    const std::string pose_name = Key(entry, "cam_from_rig");
    if (pose == c.end()) return FailNull(error, pose_name + ": missing key");
    if (!CheckObject(*pose, pose_name, error) || !CheckKeys(*pose, pose_name, {"rotation", "translation"}, error)) {
      return nullptr;
    }
    Rigid3d cam_from_rig;
    const auto rotation = pose->find("rotation");
    if (rotation == pose->end()) return FailNull(error, Key(pose_name, "rotation") + ": missing key");
    if (!rotation->is_array() || rotation->size() != 3) {
      return FailNull(error, Key(pose_name, "rotation") + ": must be a 3x3 array of rows");
    }
    for (int r = 0; r < 3; ++r) {
      double row[3];
      if (!NumberArray((*rotation)[r], Key(pose_name, "rotation") + "[" + std::to_string(r) + "]", 3, row, error)) {
        return nullptr;
      }
      cam_from_rig.rotation.row(r) = Eigen::Vector3d(row[0], row[1], row[2]).transpose();
    }
    if (!GetVector3(*pose, pose_name, "translation", &cam_from_rig.translation, error)) return nullptr;
    cameras.push_back(std::move(camera));
    cams_from_rig.push_back(cam_from_rig);
  }
  std::unique_ptr<RigModel> rig = RigModel::Create(std::move(cameras), cams_from_rig, options, &message);
  if (!rig) return FailNull(error, Key(where, message));
  return rig;
}

// The declared class geometry of a generic grid -> canonical frame.
bool ReadDeclaredClass(const Json& p, const std::string& where, CanonicalFrame* frame, std::string* error) {
  std::string class_name = CameraClassName(CameraClass::kNonCentral);
  if (p.contains("camera_class") && !GetString(p, where, "camera_class", &class_name, error)) return false;
  const std::optional<CameraClass> cls = CameraClassFromName(class_name);
  if (!cls) return Fail(error, Key(where, "camera_class") + ": unknown camera class '" + class_name + "'");
  std::set<std::string> keys = {"width", "height", "grid_file", "camera_class", "class_tolerance"};
  Eigen::Vector3d p1, d1, p2, d2;
  bool ok = false;
  const std::string bad = Key(where, "camera_class") + ": the declared " + class_name + " geometry is degenerate";
  switch (*cls) {
    case CameraClass::kCentralFinite:
      keys.insert("centre");
      if (!GetVector3(p, where, "centre", &p1, error)) return false;
      ok = CanonicalFrameCentralFinite(p1, frame);
      break;
    case CameraClass::kCentralInfinite:
      keys.insert("direction");
      if (!GetVector3(p, where, "direction", &d1, error)) return false;
      ok = CanonicalFrameCentralInfinite(d1, frame);
      break;
    case CameraClass::kAxialFinite:
      keys.insert({"axis_point", "axis_direction"});
      if (!GetVector3(p, where, "axis_point", &p1, error) || !GetVector3(p, where, "axis_direction", &d1, error)) {
        return false;
      }
      ok = CanonicalFrameAxialFinite(PluckerLine::FromPointAndDirection(p1, d1), frame);
      break;
    case CameraClass::kAxialInfinite:
      keys.insert("axis_normal");
      if (!GetVector3(p, where, "axis_normal", &d1, error)) return false;
      ok = CanonicalFrameAxialInfinite(d1, frame);
      break;
    case CameraClass::kXSlitFiniteFinite:
      keys.insert({"slit_a_point", "slit_a_direction", "slit_b_point", "slit_b_direction"});
      if (!GetVector3(p, where, "slit_a_point", &p1, error) || !GetVector3(p, where, "slit_a_direction", &d1, error) ||
          !GetVector3(p, where, "slit_b_point", &p2, error) || !GetVector3(p, where, "slit_b_direction", &d2, error)) {
        return false;
      }
      ok = CanonicalFrameXSlit(PluckerLine::FromPointAndDirection(p1, d1), PluckerLine::FromPointAndDirection(p2, d2),
                               frame);
      break;
    case CameraClass::kXSlitFiniteInfinite:
      keys.insert({"slit_a_point", "slit_a_direction", "plane_normal"});
      if (!GetVector3(p, where, "slit_a_point", &p1, error) || !GetVector3(p, where, "slit_a_direction", &d1, error) ||
          !GetVector3(p, where, "plane_normal", &d2, error)) {
        return false;
      }
      ok = CanonicalFrameXSlitInfinite(PluckerLine::FromPointAndDirection(p1, d1), d2, frame);
      break;
    case CameraClass::kNonCentral:
      *frame = CanonicalFrameNonCentral();
      ok = true;
      break;
  }
  if (!CheckKeys(p, where, keys, error)) return false;
  return ok || Fail(error, bad);
}

bool IsAbsolute(const std::string& path) { return !path.empty() && path[0] == '/'; }

std::unique_ptr<CameraModel> ReadGenericGrid(const Json& p, const std::string& where,
                                             const std::string& base_directory, std::string* error) {
  int width = 0, height = 0;
  std::string grid_file;
  GenericGridOptions options;
  CanonicalFrame declared;
  if (!GetInt(p, where, "width", &width, error) || !GetInt(p, where, "height", &height, error) ||
      !GetString(p, where, "grid_file", &grid_file, error) ||
      !GetNumber(p, where, "class_tolerance", false, &options.class_tolerance, error) ||
      !ReadDeclaredClass(p, where, &declared, error)) {
    return nullptr;
  }
  if (grid_file.empty()) return FailNull(error, Key(where, "grid_file") + ": must not be empty");
  const std::string path = IsAbsolute(grid_file) || base_directory.empty() ? grid_file : base_directory + "/" + grid_file;
  RayGrid grid;
  std::string message;
  if (!ReadRayGridFile(path, &grid, &message)) return FailNull(error, Key(where, "grid_file") + ": " + message);
  // No declared class: computed once from the node rays.
  std::unique_ptr<GenericGridModel> model =
      p.contains("camera_class")
          ? GenericGridModel::Create(width, height, std::move(grid), declared, options, &message)
          : GenericGridModel::CreateWithDetectedClass(width, height, std::move(grid), options, ClassifyOptions(),
                                                      &message);
  if (!model) return FailNull(error, Key(where, message));
  return model;
}

std::unique_ptr<CameraModel> ReadCamera(const Json& j, const std::string& where, const std::string& base_directory,
                                        std::string* error) {
  if (!CheckObject(j, where.empty() ? "camera" : where, error)) return nullptr;
  std::string model;
  if (!GetString(j, where, "model", &model, error)) return nullptr;
  const auto params = j.find("params");
  const std::string p_where = Key(where, "params");
  if (params == j.end()) return FailNull(error, p_where + ": missing key");
  if (!CheckObject(*params, p_where, error)) return nullptr;
  const Json& p = *params;
  if (model == "pinhole") return ReadPinhole(p, p_where, error);
  if (model == "fisheye") return ReadFisheye(p, p_where, error);
  if (model == "orthographic") return ReadOrthographic(p, p_where, error);
  if (model == "xslit") return ReadXSlit(p, p_where, error);
  if (model == "pushbroom") return ReadPushbroom(p, p_where, error);
  if (model == "glc") return ReadGlc(p, p_where, error);
  if (model == "catadioptric_sphere") return ReadCatadioptric(p, p_where, error);
  if (model == "rig") return ReadRig(p, p_where, base_directory, error);
  if (model == "generic_grid") return ReadGenericGrid(p, p_where, base_directory, error);
  return FailNull(error, Key(where, "model") + ": unknown camera model '" + model + "' (known: " + kKnownModels + ")");
}

// ---------------------------------------------------------------------------------------------------------------
// Writing.

struct SideFile {
  std::string name;   // relative to the JSON's directory
  const RayGrid* grid;
};

Json Vec3(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

void WritePinholeParams(const PinholeParams& q, Json* p) {
  (*p)["width"] = q.width;
  (*p)["height"] = q.height;
  (*p)["fx"] = q.fx;
  (*p)["fy"] = q.fy;
  (*p)["cx"] = q.cx;
  (*p)["cy"] = q.cy;
  (*p)["k1"] = q.k1;
  (*p)["k2"] = q.k2;
  (*p)["p1"] = q.p1;
  (*p)["p2"] = q.p2;
  (*p)["k3"] = q.k3;
}

void WriteDeclaredClass(const CanonicalFrame& f, Json* p) {
  (*p)["camera_class"] = CameraClassName(f.camera_class);
  switch (f.camera_class) {
    case CameraClass::kCentralFinite: (*p)["centre"] = Vec3(f.centre); break;
    case CameraClass::kCentralInfinite: (*p)["direction"] = Vec3(f.direction); break;
    case CameraClass::kAxialFinite:
      (*p)["axis_point"] = Vec3(f.axis.ClosestPointToOrigin());
      (*p)["axis_direction"] = Vec3(f.axis.direction());
      break;
    case CameraClass::kAxialInfinite: (*p)["axis_normal"] = Vec3(f.axis.moment()); break;
    case CameraClass::kXSlitFiniteFinite:
      (*p)["slit_a_point"] = Vec3(f.axis.ClosestPointToOrigin());
      (*p)["slit_a_direction"] = Vec3(f.axis.direction());
      (*p)["slit_b_point"] = Vec3(f.second_axis.ClosestPointToOrigin());
      (*p)["slit_b_direction"] = Vec3(f.second_axis.direction());
      break;
    case CameraClass::kXSlitFiniteInfinite:
      (*p)["slit_a_point"] = Vec3(f.axis.ClosestPointToOrigin());
      (*p)["slit_a_direction"] = Vec3(f.axis.direction());
      (*p)["plane_normal"] = Vec3(f.second_axis.moment());
      break;
    case CameraClass::kNonCentral: break;
  }
}

void WriteGlcParams(const GlcParams& q, const GlcOptions& options, Json* p) {
  *p = {{"width", q.width}, {"height", q.height}, {"f", q.f}, {"cx", q.cx}, {"cy", q.cy}};
  Json generators = Json::array();
  for (const Eigen::Vector4d& r : q.generators) generators.push_back(Json::array({r(0), r(1), r(2), r(3)}));
  (*p)["generators"] = generators;
  (*p)["relative_tolerance"] = options.relative_tolerance;
}

// side_stem: base name for side files ("" = side files not allowed).
bool WriteCamera(const CameraModel& camera, const std::string& side_stem, Json* out, std::vector<SideFile>* side_files,
                 std::string* error) {
  Json j;
  j["model"] = camera.model_name();
  Json p = Json::object();
  if (const auto* m = dynamic_cast<const PinholeModel*>(&camera)) {
    WritePinholeParams(m->params(), &p);
  } else if (const auto* m = dynamic_cast<const FisheyeModel*>(&camera)) {
    const FisheyeParams& q = m->params();
    p = {{"width", q.width}, {"height", q.height}, {"fx", q.fx}, {"fy", q.fy}, {"cx", q.cx},
         {"cy", q.cy},       {"k1", q.k1},         {"k2", q.k2}, {"k3", q.k3}, {"k4", q.k4}};
  } else if (const auto* m = dynamic_cast<const OrthographicModel*>(&camera)) {
    const OrthographicParams& q = m->params();
    p = {{"width", q.width}, {"height", q.height}, {"fx", q.fx}, {"fy", q.fy}, {"cx", q.cx}, {"cy", q.cy}};
  } else if (const auto* m = dynamic_cast<const XSlitModel*>(&camera)) {
    const XSlitParams& q = m->params();
    p = {{"width", q.width},
         {"height", q.height},
         {"fx", q.fx},
         {"fy", q.fy},
         {"cx", q.cx},
         {"cy", q.cy},
         {"slit_a_depth", q.slit_a_depth},
         {"slit_a_angle", q.slit_a_angle},
         {"slit_b_depth", q.slit_b_depth},
         {"slit_b_angle", q.slit_b_angle}};
  } else if (const auto* m = dynamic_cast<const PushbroomModel*>(&camera)) {
    const PushbroomParams& q = m->params();
    p = {{"width", q.width}, {"height", q.height}, {"fx", q.fx}, {"cx", q.cx},
         {"fy", q.fy},       {"cy", q.cy},         {"tilt", q.tilt}};
  } else if (const auto* m = dynamic_cast<const GlcModel*>(&camera)) {
    WriteGlcParams(m->params(), m->options(), &p);
  } else if (const auto* m = dynamic_cast<const CatadioptricSphereModel*>(&camera)) {
    WritePinholeParams(m->params().camera, &p);
    p["sphere_centre"] = Vec3(m->params().sphere_centre);
    p["sphere_radius"] = m->params().sphere_radius;
  } else if (const auto* m = dynamic_cast<const RigModel*>(&camera)) {
    Json cameras = Json::array();
    for (int i = 0; i < m->num_cameras(); ++i) {
      Json c;
      const std::string stem = side_stem.empty() ? "" : side_stem + ".camera" + std::to_string(i);
      if (!WriteCamera(m->camera(i), stem, &c, side_files, error)) return false;
      const Rigid3d& pose = m->cam_from_rig(i);
      Json rotation = Json::array();
      for (int r = 0; r < 3; ++r) rotation.push_back(Vec3(pose.rotation.row(r).transpose()));
      c["cam_from_rig"] = {{"rotation", rotation}, {"translation", Vec3(pose.translation)}};
      cameras.push_back(c);
    }
    p["cameras"] = cameras;
    p["relative_tolerance"] = m->options().relative_tolerance;
  } else if (const auto* m = dynamic_cast<const GenericGridModel*>(&camera)) {
    if (side_stem.empty()) {
      return Fail(error, "generic_grid: the rays go to a side file; use WriteCameraFile");
    }
    const std::string name = side_stem + ".grid";
    side_files->push_back({name, &m->grid()});
    p = {{"width", m->width()}, {"height", m->height()}, {"grid_file", name}};
    WriteDeclaredClass(m->canonical_frame(), &p);
    p["class_tolerance"] = m->options().class_tolerance;
  } else {
    return Fail(error, "camera model '" + camera.model_name() + "' cannot be written to a camera file");
  }
  j["params"] = p;
  *out = j;
  return true;
}

std::string DirectoryOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return "";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

std::unique_ptr<CameraModel> CameraFromJson(const std::string& json_text, const std::string& base_directory,
                                            std::string* error) {
  try {
    const Json j = Json::parse(json_text);
    return ReadCamera(j, "", base_directory, error);
  } catch (const nlohmann::json::exception& e) {
    Fail(error, std::string("invalid JSON: ") + e.what());
    return nullptr;
  }
}

bool GlcCameraJson(const GlcParams& params, const GlcOptions& options, std::string* json_text, std::string* error) {
  bool finite = std::isfinite(params.f) && std::isfinite(params.cx) && std::isfinite(params.cy) &&
                std::isfinite(options.relative_tolerance);
  for (const Eigen::Vector4d& r : params.generators) finite = finite && r.allFinite();
  if (!finite) return Fail(error, "glc: every parameter must be finite");
  try {
    Json j;
    j["model"] = "glc";
    Json p;
    WriteGlcParams(params, options, &p);
    j["params"] = p;
    *json_text = j.dump(2) + "\n";
    return true;
  } catch (const nlohmann::json::exception& e) {
    return Fail(error, std::string("JSON error: ") + e.what());
  }
}

bool CameraToJson(const CameraModel& camera, std::string* json_text, std::string* error) {
  try {
    Json j;
    std::vector<SideFile> side_files;
    if (!WriteCamera(camera, "", &j, &side_files, error)) return false;
    *json_text = j.dump(2) + "\n";
    return true;
  } catch (const nlohmann::json::exception& e) {
    return Fail(error, std::string("JSON error: ") + e.what());
  }
}

std::unique_ptr<CameraModel> ReadCameraFile(const std::string& path, std::string* error) {
  std::string text, message;
  if (!ReadFileToString(path, &text, &message)) return FailNull(error, message);
  std::unique_ptr<CameraModel> camera = CameraFromJson(text, DirectoryOf(path), &message);
  if (!camera) return FailNull(error, path + ": " + message);
  return camera;
}

bool WriteCameraFile(const std::string& path, const CameraModel& camera, std::string* error) {
  std::string base = path;
  const size_t slash = base.find_last_of('/');
  base = slash == std::string::npos ? base : base.substr(slash + 1);
  if (base.size() > 5 && base.compare(base.size() - 5, 5, ".json") == 0) base.resize(base.size() - 5);
  if (base.empty()) return Fail(error, path + ": not a file name");
  std::string text;
  try {
    Json j;
    std::vector<SideFile> side_files;
    std::string message;
    if (!WriteCamera(camera, base, &j, &side_files, &message)) return Fail(error, path + ": " + message);
    const std::string dir = DirectoryOf(path);
    for (const SideFile& s : side_files) {
      if (!WriteRayGridFile(dir.empty() ? s.name : dir + "/" + s.name, *s.grid, error)) return false;
    }
    text = j.dump(2) + "\n";
  } catch (const nlohmann::json::exception& e) {
    return Fail(error, path + ": JSON error: " + e.what());
  }
  return WriteFileAtomically(path, text, error);
}

}  // namespace ncsfm
