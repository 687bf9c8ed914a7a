#include "apps/calibrate_input.h"

#include <cstdio>
#include <memory>
#include <utility>

#include "ncsfm/camera/camera_file.h"
#include "ncsfm/camera/pixel_matches.h"
#include "ncsfm/classify/camera_class.h"
#include "ncsfm/io/match_file.h"
#include "ncsfm/io/ray_file.h"

namespace ncsfm {
namespace internal {
namespace {

// The number of lines of a file (an upper bound on its data rows), 0 if it cannot be read: the
// reader reports that itself.
size_t CountLines(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return 0;
  constexpr size_t kChunk = 1 << 16;
  std::vector<char> buffer(kChunk);
  size_t lines = 1, n = 0;
  while ((n = std::fread(buffer.data(), 1, kChunk, f)) > 0) {
    for (size_t i = 0; i < n; ++i) lines += buffer[i] == '\n';
  }
  std::fclose(f);
  return lines;
}

void Reserve(const std::string& path, CalibrationInput* input) {
  const size_t lines = CountLines(path);
  input->rays1.reserve(lines);
  input->rays2.reserve(lines);
}

}  // namespace

bool LoadRayInput(const std::string& rays_path, CalibrationInput* input, std::string* error) {
  *input = CalibrationInput();
  Reserve(rays_path, input);
  FileMetadata metadata;
  const RayRowCallback on_row = [input](const Ray& ray1, const Ray& ray2, int, std::string*) {
    input->rays1.push_back(ray1);
    input->rays2.push_back(ray2);
    return true;
  };
  if (!StreamRayFile(rays_path, on_row, &metadata, error)) {
    *input = CalibrationInput();
    return false;
  }
  input->camera_hint = FindMetadata(metadata, "camera");
  input->description = "ray file " + rays_path;
  return true;
}

bool LoadMatchInput(const std::string& matches_path, const std::string& camera1_path,
                    const std::string& camera2_path, CalibrationInput* input, std::string* error) {
  *input = CalibrationInput();
  const std::unique_ptr<CameraModel> camera1 = ReadCameraFile(camera1_path, error);
  if (camera1 == nullptr) return false;
  std::unique_ptr<CameraModel> camera2_storage;
  if (!camera2_path.empty() && camera2_path != camera1_path) {
    camera2_storage = ReadCameraFile(camera2_path, error);
    if (camera2_storage == nullptr) return false;
  }
  const CameraModel& camera2 = camera2_storage != nullptr ? *camera2_storage : *camera1;

  Reserve(matches_path, input);
  const MatchRowCallback on_row = [&](const Eigen::Vector2d& pixel1, const Eigen::Vector2d& pixel2, int,
                                      std::string* reason) {
    Ray ray1, ray2;
    if (!RaysFromPixelMatch(*camera1, camera2, pixel1, pixel2, &ray1, &ray2, reason)) return false;
    input->rays1.push_back(ray1);
    input->rays2.push_back(ray2);
    return true;
  };
  if (!StreamMatchFile(matches_path, on_row, nullptr, error)) {
    *input = CalibrationInput();
    return false;
  }
  const char* family1 = CameraFamilyName(camera1->camera_class());
  if (std::string(family1) == CameraFamilyName(camera2.camera_class())) input->camera_hint = family1;
  input->description = "pixel matches " + matches_path + " through " + camera1_path + " (" + camera1->model_name() +
                       ", " + CameraClassName(camera1->camera_class()) + ")";
  if (camera2_storage != nullptr) {
    input->description += " and " + camera2_path + " (" + camera2.model_name() + ", " +
                          CameraClassName(camera2.camera_class()) + ")";
  }
  return true;
}

}  // namespace internal
}  // namespace ncsfm
