#include "ncsfm/refine/cost_functions.h"

#include <ceres/autodiff_cost_function.h>

namespace ncsfm {
namespace internal {

ObservedRay::ObservedRay(const Ray& ray)
    : origin(ray.origin), direction(ray.direction.normalized()) {
  u = direction.unitOrthogonal();
  v = direction.cross(u);
}

}  // namespace internal

ceres::CostFunction* GoldStandardAngularError::Create(const Ray& ray1, const Ray& ray2, double point_scale) {
  return new ceres::AutoDiffCostFunction<GoldStandardAngularError, 4, kPoseBlockSize, 4>(
      new GoldStandardAngularError(ray1, ray2, point_scale));
}

SampsonAngularError::SampsonAngularError(const Ray& ray1, const Ray& ray2) {
  a1_ = ray1.direction.normalized();
  b1_ = a1_.cross(ray1.origin);
  o1_ = ray1.origin;
  a2_ = ray2.direction.normalized();
  b2_ = a2_.cross(ray2.origin);
  o2_ = ray2.origin;
}

ceres::CostFunction* SampsonAngularError::Create(const Ray& ray1, const Ray& ray2) {
  return new ceres::AutoDiffCostFunction<SampsonAngularError, 1, kPoseBlockSize>(
      new SampsonAngularError(ray1, ray2));
}

}  // namespace ncsfm
