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

Status ValidateRefineData(const std::vector<Ray>& rays1, const std::vector<Ray>& rays2, const Rigid3d& initial) {
  if (rays1.size() != rays2.size()) {
    return Status(StatusCode::kInvalidArgument, "rays1 and rays2 have different sizes (" +
                                                    std::to_string(rays1.size()) + " vs " +
                                                    std::to_string(rays2.size()) + ")");
  }
  Status status = ValidateRefineRays(rays1, "ray of view 1");
  if (!status.ok()) return status;
  status = ValidateRefineRays(rays2, "ray of view 2");
  if (!status.ok()) return status;
  return ValidateInitialPose(initial);
}

}  // namespace internal
}  // namespace ncsfm
