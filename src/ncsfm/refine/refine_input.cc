#include "ncsfm/refine/refine_input.h"

#include <string>

namespace ncsfm {
namespace internal {
namespace {

// |R^T R - I|_F above which an initial rotation is rejected.
constexpr double kMaxRotationOrthonormalityError = 1e-6;

}  // namespace

Status ValidateRefineRays(const std::vector<Ray>& rays, const char* view) {
  for (size_t i = 0; i < rays.size(); ++i) {
    if (!rays[i].origin.allFinite() || !rays[i].direction.allFinite()) {
      return Status(StatusCode::kInvalidArgument,
                    std::string(view) + " " + std::to_string(i) + " has a non-finite origin or direction");
    }
    if (!(rays[i].direction.squaredNorm() > 0.0)) {
      return Status(StatusCode::kInvalidArgument, std::string(view) + " " + std::to_string(i) + " has a zero direction");
    }
  }
  return Status::Ok();
}

Status ValidateInitialPose(const Rigid3d& initial) {
  const Eigen::Matrix3d& r = initial.rotation;
  if (!r.allFinite() || !initial.translation.allFinite() ||
      (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > kMaxRotationOrthonormalityError ||
      !(r.determinant() > 0.0)) {
    return Status(StatusCode::kInvalidArgument, "the initial pose is not finite or its rotation is not in SO(3)");
  }
  return Status::Ok();
}

}  // namespace internal
}  // namespace ncsfm
