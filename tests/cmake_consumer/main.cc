// Links against an installed ncsfm and checks one identity, so a broken install fails loudly.
#include <cstdio>

#include "ncsfm/geometry/generalized_essential.h"

int main() {
  const ncsfm::Rigid3d cam2_from_cam1(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.0, 0.0, 0.0));
  const Eigen::Vector3d x1(0.3, -0.2, 5.0);
  const auto l1 = ncsfm::PluckerLine::FromTwoPoints(Eigen::Vector3d(0.1, 0, 0), x1);
  const auto l2 = ncsfm::PluckerLine::FromTwoPoints(Eigen::Vector3d(0, 0.2, 0), cam2_from_cam1 * x1);
  const double r = ncsfm::GeneralizedEpipolarResidual(ncsfm::GeneralizedEssentialFromPose(cam2_from_cam1), l1, l2);
  if (r > 1e-12 || r < -1e-12) {
    std::printf("cmake_consumer: FAILED (residual %g)\n", r);
    return 1;
  }
  std::printf("cmake_consumer: 1 passed, 0 failed\n");
  return 0;
}
