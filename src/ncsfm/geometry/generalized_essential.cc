#include "ncsfm/geometry/generalized_essential.h"

#include "ncsfm/geometry/skew.h"

namespace ncsfm {

Eigen::Matrix3d EssentialFromPose(const Rigid3d& cam2_from_cam1) {
  return -Skew(cam2_from_cam1.translation) * cam2_from_cam1.rotation;
}

Matrix6d GeneralizedEssentialFromPose(const Rigid3d& cam2_from_cam1) {
  Matrix6d e = Matrix6d::Zero();
  e.topLeftCorner<3, 3>() = EssentialFromPose(cam2_from_cam1);
  e.topRightCorner<3, 3>() = cam2_from_cam1.rotation;
  e.bottomLeftCorner<3, 3>() = cam2_from_cam1.rotation;
  return e;
}

}  // namespace ncsfm
