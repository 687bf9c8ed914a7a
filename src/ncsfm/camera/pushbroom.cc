#include "ncsfm/camera/pushbroom.h"

#include <cmath>

#include "ncsfm/camera/param_check.h"

namespace ncsfm {

bool PushbroomParams::IsValid(std::string* error) const {
  using internal::CheckFinite;
  using internal::CheckPositive;
  if (!internal::CheckImageSize(width, height, error) || !CheckPositive("fx", fx, error) ||
      !CheckFinite("cx", cx, error) || !CheckPositive("fy", fy, error) || !CheckFinite("cy", cy, error) ||
      !CheckFinite("tilt", tilt, error)) {
    return false;
  }
  if (!(std::abs(tilt) < M_PI / 2 && std::cos(tilt) > 1e-6)) {
    return internal::Fail(error, "tilt: must satisfy |tilt| < pi/2 (scan planes containing the slit give no camera)");
  }
  return true;
}

std::unique_ptr<PushbroomModel> PushbroomModel::Create(const PushbroomParams& params, std::string* error) {
  if (!params.IsValid(error)) return nullptr;
  return std::unique_ptr<PushbroomModel>(new PushbroomModel(params));
}

PluckerLine PushbroomModel::slit() const {
  return PluckerLine::FromPointAndDirection(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY());
}

Eigen::Vector3d PushbroomModel::plane_normal() const {
  return Eigen::Vector3d(0.0, std::cos(params_.tilt), std::sin(params_.tilt));
}

bool PushbroomModel::PixelToRay(const Eigen::Vector2d& pixel, Ray* ray) const {
  if (!pixel.allFinite()) return false;
  const Eigen::Vector3d forward(0.0, -std::sin(params_.tilt), std::cos(params_.tilt));
  const Eigen::Vector3d origin(0.0, (pixel.y() - params_.cy) / params_.fy, 0.0);
  const Eigen::Vector3d d = forward + ((pixel.x() - params_.cx) / params_.fx) * Eigen::Vector3d::UnitX();
  *ray = Ray(origin, d.normalized());
  return true;
}

ProjectionStatus PushbroomModel::Project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const {
  if (!point.allFinite()) return ProjectionStatus::kNotSupported;
  const Eigen::Vector3d n = plane_normal();
  const Eigen::Vector3d forward(0.0, -std::sin(params_.tilt), std::cos(params_.tilt));
  const double y = n.dot(point) / n.y();  // n . (X - c) = 0 with c = (0, y, 0)
  const Eigen::Vector3d d = point - Eigen::Vector3d(0.0, y, 0.0);
  const double depth = d.dot(forward);
  if (!(depth > 0.0)) return ProjectionStatus::kBehind;
  *pixel = Eigen::Vector2d(params_.cx + params_.fx * d.x() / depth, params_.cy + params_.fy * y);
  return IsInImage(*pixel) ? ProjectionStatus::kOk : ProjectionStatus::kOutsideImage;
}

CanonicalFrame PushbroomModel::canonical_frame() const {
  CanonicalFrame frame;
  CanonicalFrameXSlitInfinite(slit(), plane_normal(), &frame);  // cannot fail: cos tilt > 0, n not ⟂ slit
  return frame;
}

std::vector<std::string> PushbroomModel::ParamNames() const { return {"fx", "cx", "fy", "cy", "tilt"}; }

std::vector<double> PushbroomModel::Params() const {
  return {params_.fx, params_.cx, params_.fy, params_.cy, params_.tilt};
}

bool PushbroomModel::SetParams(const std::vector<double>& values, std::string* error) {
  if (!internal::CheckParamCount(5, values.size(), error)) return false;
  PushbroomParams p = params_;
  p.fx = values[0], p.cx = values[1], p.fy = values[2], p.cy = values[3], p.tilt = values[4];
  if (!p.IsValid(error)) return false;
  params_ = p;
  return true;
}

std::unique_ptr<CameraModel> PushbroomModel::Clone() const {
  return std::unique_ptr<CameraModel>(new PushbroomModel(*this));
}

}  // namespace ncsfm
