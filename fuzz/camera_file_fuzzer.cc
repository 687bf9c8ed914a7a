// libFuzzer target: the camera-file reader (camera/camera_file.h) on arbitrary bytes, every model.
//
// The reader resolves a generic grid's "grid_file" against a base directory: the target points it at
// its scratch directory, which holds a valid central grid ("grid.grid", 3 x 3 nodes) and a corrupt one
// ("bad.grid"), so that the seeds and the fuzzer reach the generic-grid and rig paths. Inputs whose JSON
// holds a string with a '/' are skipped, so the reader never opens a file outside that directory.
//
// Contract checked on every input:
//  - nothing escapes (no exception, no abort); a failure returns null with a nonempty message, and the
//    file reader (ReadCameraFile on the same bytes) fails too, with a message that starts with the path;
//  - a success is a known model with a positive image size, as many finite parameters as names, a class
//    whose canonical frame is of that class with a finite rigid canonical_from_local; the file reader
//    gives the same parameters bit for bit;
//  - on a lattice of pixels (corners, centre, outside the image), PixelToRay either fails or gives a
//    finite origin and a unit direction; projecting a point on that ray gives a documented status and
//    a finite pixel when it writes one;
//  - SetParams(Params()) succeeds on a clone and changes nothing;
//  - CameraToJson writes every camera without a side file (it fails, with a message, only for a generic
//    grid alone or inside a rig); reading that text gives the same model, class and parameters bit for
//    bit, and writing it again gives the same text (the format is a fixed point).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fuzz_support.h"
#include "ncsfm/camera/camera_file.h"
#include "ncsfm/camera/ray_grid.h"

namespace ncsfm {
namespace fuzzing {
namespace {

constexpr double kUnitDirectionTolerance = 1e-9;
constexpr double kRotationTolerance = 1e-9;

const char* const kModels[] = {"pinhole", "fisheye",   "orthographic",        "xslit",       "pushbroom",
                               "glc",     "rig",       "catadioptric_sphere", "generic_grid"};

bool KnownModel(const std::string& name) {
  for (const char* m : kModels) {
    if (name == m) return true;
  }
  return false;
}

bool SameParams(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!SameBits(a[i], b[i])) return false;
  }
  return true;
}

// Whether any string (key or value) of the JSON contains a '/', i.e. could name a path outside the
// scratch directory.
bool HasSlash(const nlohmann::ordered_json& j) {
  if (j.is_string()) return j.get_ref<const std::string&>().find('/') != std::string::npos;
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.key().find('/') != std::string::npos || HasSlash(it.value())) return true;
    }
  }
  if (j.is_array()) {
    for (const auto& v : j) {
      if (HasSlash(v)) return true;
    }
  }
  return false;
}

// The scratch directory with the two grid side files, created once.
const std::string& BaseDirectory() {
  static const std::string dir = [] {
    const std::string grid_path = ScratchPath("grid.grid");
    RayGrid grid;
    grid.num_cols = grid.num_rows = 3;
    grid.x0 = grid.y0 = 0.0;
    grid.dx = grid.dy = 4.0;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        grid.rays.push_back(Ray{Eigen::Vector3d::Zero(), Eigen::Vector3d(j - 1.0, i - 1.0, 2.0)});
      }
    }
    std::string error;
    NCSFM_FUZZ_CHECK(WriteRayGridFile(grid_path, grid, &error), "cannot write the grid side file: " + error);
    const std::string bad = "NCSFMGRD\x01";
    WriteBytes(ScratchPath("bad.grid"), reinterpret_cast<const uint8_t*>(bad.data()), bad.size());
    return grid_path.substr(0, grid_path.find_last_of('/'));
  }();
  return dir;
}

void CheckRays(const CameraModel& camera, const std::string& context) {
  const double w = camera.width(), h = camera.height();
  const double xs[] = {-0.5, 0.0, 0.5 * (w - 1.0), w - 1.0, w - 0.5, -0.25 * w, 1.5 * w};
  const double ys[] = {-0.5, 0.0, 0.5 * (h - 1.0), h - 1.0, h - 0.5, -0.25 * h, 1.5 * h};
  for (double x : xs) {
    for (double y : ys) {
      const Eigen::Vector2d pixel(x, y);
      Ray ray;
      if (!camera.PixelToRay(pixel, &ray)) continue;
      const std::string where = context + "pixel (" + std::to_string(x) + ", " + std::to_string(y) + "): ";
      NCSFM_FUZZ_CHECK(ray.origin.allFinite() && ray.direction.allFinite(), where + "non-finite ray");
      NCSFM_FUZZ_CHECK(std::abs(ray.direction.norm() - 1.0) <= kUnitDirectionTolerance,
                       where + "direction not unit: " + ToText(ray.direction));
      const double scale = 1.0 + ray.origin.norm();
      for (double s : {0.5 * scale, 10.0 * scale}) {
        Eigen::Vector2d back(0.25, 0.75);
        const ProjectionStatus status = camera.Project(ray.origin + s * ray.direction, &back);
        switch (status) {
          case ProjectionStatus::kOk:
          case ProjectionStatus::kOutsideImage:
            NCSFM_FUZZ_CHECK(back.allFinite(), where + "non-finite projection");
            break;
          case ProjectionStatus::kBehind:
          case ProjectionStatus::kNotConverged:
          case ProjectionStatus::kNotSupported:
            NCSFM_FUZZ_CHECK(back == Eigen::Vector2d(0.25, 0.75), where + "pixel written for a failed projection");
            break;
          default:
            NCSFM_FUZZ_CHECK(false, where + "undocumented projection status");
        }
      }
    }
  }
}

void CheckCamera(const CameraModel& camera, const std::string& context) {
  NCSFM_FUZZ_CHECK(KnownModel(camera.model_name()), context + "unknown model " + camera.model_name());
  NCSFM_FUZZ_CHECK(camera.width() > 0 && camera.height() > 0, context + "image size");
  const std::vector<double> params = camera.Params();
  NCSFM_FUZZ_CHECK(params.size() == camera.ParamNames().size(),
                   context + "parameter names and values differ in number");
  for (double p : params) NCSFM_FUZZ_CHECK(std::isfinite(p), context + "non-finite parameter");
  const CanonicalFrame frame = camera.canonical_frame();
  NCSFM_FUZZ_CHECK(frame.camera_class == camera.camera_class(), context + "canonical frame of another class");
  NCSFM_FUZZ_CHECK(IsRotation(frame.canonical_from_local.rotation, kRotationTolerance) &&
                       frame.canonical_from_local.translation.allFinite(),
                   context + "canonical_from_local is not a finite rigid motion");
  CheckRays(camera, context);

  std::unique_ptr<CameraModel> clone = camera.Clone();
  NCSFM_FUZZ_CHECK(clone != nullptr, context + "Clone returned null");
  std::string error;
  NCSFM_FUZZ_CHECK(clone->SetParams(params, &error), context + "SetParams(Params()) failed: " + error);
  NCSFM_FUZZ_CHECK(SameParams(clone->Params(), params), context + "SetParams(Params()) changed the parameters");
}

void FuzzCameraFile(const uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const nlohmann::ordered_json parsed = nlohmann::ordered_json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!parsed.is_discarded() && HasSlash(parsed)) return;
  const std::string& dir = BaseDirectory();

  std::string error;
  const std::unique_ptr<CameraModel> camera = CameraFromJson(text, dir, &error);
  static const std::string path = ScratchPath("input.json");
  WriteBytes(path, data, size);
  std::string file_error;
  const std::unique_ptr<CameraModel> from_file = ReadCameraFile(path, &file_error);
  if (Verbose()) {
    std::fprintf(stderr, "camera_file: %s\n", camera ? camera->model_name().c_str() : ("error: " + error).c_str());
  }
  if (!camera) {
    NCSFM_FUZZ_CHECK(!error.empty(), "failure without a message");
    NCSFM_FUZZ_CHECK(from_file == nullptr, "the file reader accepted what the text reader rejected: " + error);
    NCSFM_FUZZ_CHECK(file_error.compare(0, path.size(), path) == 0, "file error does not name the file: " + file_error);
    return;
  }
  NCSFM_FUZZ_CHECK(from_file != nullptr, "the file reader rejected what the text reader accepted: " + file_error);
  NCSFM_FUZZ_CHECK(from_file->model_name() == camera->model_name() && SameParams(from_file->Params(), camera->Params()),
                   "the file reader read another camera");
  CheckCamera(*camera, camera->model_name() + ": ");

  std::string json;
  if (!CameraToJson(*camera, &json, &error)) {
    NCSFM_FUZZ_CHECK(camera->model_name() == "generic_grid" || camera->model_name() == "rig",
                     "CameraToJson failed for " + camera->model_name() + ": " + error);
    NCSFM_FUZZ_CHECK(!error.empty(), "CameraToJson failed without a message");
    return;
  }
  const std::unique_ptr<CameraModel> back = CameraFromJson(json, dir, &error);
  NCSFM_FUZZ_CHECK(back != nullptr, "what CameraToJson wrote does not read back: " + error + "\n" + json);
  NCSFM_FUZZ_CHECK(back->model_name() == camera->model_name() && back->camera_class() == camera->camera_class() &&
                       back->width() == camera->width() && back->height() == camera->height(),
                   "the round trip changed the model, class or size");
  NCSFM_FUZZ_CHECK(SameParams(back->Params(), camera->Params()), "the round trip changed the parameters");
  std::string again;
  NCSFM_FUZZ_CHECK(CameraToJson(*back, &again, &error), "cannot write what was read back: " + error);
  NCSFM_FUZZ_CHECK(again == json, "the written format is not a fixed point");
}

}  // namespace
}  // namespace fuzzing
}  // namespace ncsfm

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ncsfm::fuzzing::FuzzCameraFile(data, size);
  return 0;
}
