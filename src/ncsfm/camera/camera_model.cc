#include "ncsfm/camera/camera_model.h"

namespace ncsfm {

const char* ProjectionStatusName(ProjectionStatus status) {
  switch (status) {
    case ProjectionStatus::kOk: return "ok";
    case ProjectionStatus::kBehind: return "behind";
    case ProjectionStatus::kOutsideImage: return "outside-image";
    case ProjectionStatus::kNotConverged: return "not-converged";
    case ProjectionStatus::kNotSupported: return "not-supported";
  }
  return "unknown";
}

bool CameraModel::IsInImage(const Eigen::Vector2d& pixel) const {
  return pixel.allFinite() && pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() <= width() - 0.5 &&
         pixel.y() <= height() - 0.5;
}

}  // namespace ncsfm
