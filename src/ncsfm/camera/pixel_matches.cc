#include "ncsfm/camera/pixel_matches.h"

#include <sstream>

#include "ncsfm/camera/param_check.h"

namespace ncsfm {
namespace {

std::string PixelString(const Eigen::Vector2d& p) {
  std::ostringstream s;
  s << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}

// The ray of one pixel, or false with a message naming the camera.
bool OneRay(const CameraModel& cam, int camera_index, const Eigen::Vector2d& pixel, Ray* ray, std::string* error) {
  const std::string camera = "camera " + std::to_string(camera_index) + " (" + cam.model_name() + ")";
  if (!pixel.allFinite()) {
    return internal::Fail(error, "pixel of camera " + std::to_string(camera_index) + " is not finite " +
                                 PixelString(pixel));
  }
  if (!cam.IsInImage(pixel)) {
    return internal::Fail(error, "pixel " + PixelString(pixel) + " of " + camera + " is outside its " +
                                 std::to_string(cam.width()) + "x" + std::to_string(cam.height()) + " image");
  }
  if (!cam.PixelToRay(pixel, ray)) {
    return internal::Fail(error, camera + " has no ray for pixel " + PixelString(pixel) +
                                 " (outside its domain or not converged)");
  }
  return true;
}

}  // namespace

bool RaysFromPixelMatch(const CameraModel& cam1, const CameraModel& cam2, const Eigen::Vector2d& pixel1,
                        const Eigen::Vector2d& pixel2, Ray* ray1, Ray* ray2, std::string* reason) {
  return OneRay(cam1, 1, pixel1, ray1, reason) && OneRay(cam2, 2, pixel2, ray2, reason);
}

bool RaysFromPixelMatches(const CameraModel& cam1, const CameraModel& cam2, const std::vector<Eigen::Vector2d>& pixels1,
                          const std::vector<Eigen::Vector2d>& pixels2, std::vector<Ray>* rays1, std::vector<Ray>* rays2,
                          std::string* error) {
  rays1->clear();
  rays2->clear();
  if (pixels1.size() != pixels2.size()) {
    return internal::Fail(error, "pixel matches: " + std::to_string(pixels1.size()) + " pixels in camera 1 but " +
                                     std::to_string(pixels2.size()) + " in camera 2");
  }
  std::vector<Ray> out1(pixels1.size()), out2(pixels2.size());
  std::string reason;
  for (size_t i = 0; i < pixels1.size(); ++i) {
    if (!RaysFromPixelMatch(cam1, cam2, pixels1[i], pixels2[i], &out1[i], &out2[i], &reason)) {
      return internal::Fail(error, "match " + std::to_string(i) + ": " + reason);
    }
  }
  *rays1 = std::move(out1);
  *rays2 = std::move(out2);
  return true;
}

}  // namespace ncsfm
