#include "ncsfm/refine/manifolds.h"

#include <ceres/autodiff_manifold.h>
#include <ceres/product_manifold.h>
#include <ceres/sphere_manifold.h>

#include "ncsfm/refine/cost_functions.h"

namespace ncsfm {

int PoseTangentSize(CameraClass camera_class) {
  switch (camera_class) {
    case CameraClass::kCentralFinite: return 5;
    case CameraClass::kCentralInfinite: return 3;
    default: return 6;
  }
}

std::unique_ptr<ceres::Manifold> CreatePoseManifold(CameraClass camera_class, const Eigen::Vector3d& d1,
                                                    const Eigen::Vector3d& d2) {
  switch (camera_class) {
    case CameraClass::kCentralFinite:
      return std::make_unique<ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::SphereManifold<3>>>();
    case CameraClass::kCentralInfinite: {
      auto* param = new OrthographicPoseParametrization;
      param->d1 = d1.normalized();
      param->d2 = d2.normalized();
      return std::make_unique<ceres::AutoDiffManifold<OrthographicPoseParametrization, kPoseBlockSize, 3>>(param);
    }
    default:
      return std::make_unique<ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>>>();
  }
}

}  // namespace ncsfm
