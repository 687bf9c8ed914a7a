#include "ncsfm/camera/orthographic.h"

#include "ncsfm/camera/param_check.h"

namespace ncsfm {

bool OrthographicParams::IsValid(std::string* error) const {
  return internal::CheckImageSize(width, height, error) && internal::CheckPositive("fx", fx, error) &&
         internal::CheckPositive("fy", fy, error) && internal::CheckFinite("cx", cx, error) &&
         internal::CheckFinite("cy", cy, error);
}

std::unique_ptr<OrthographicModel> OrthographicModel::Create(const OrthographicParams& params, std::string* error) {
  if (!params.IsValid(error)) return nullptr;
  return std::unique_ptr<OrthographicModel>(new OrthographicModel(params));
}

bool OrthographicModel::PixelToRay(const Eigen::Vector2d& pixel, Ray* ray) const {
  if (!pixel.allFinite()) return false;
  *ray = Ray(Eigen::Vector3d((pixel.x() - params_.cx) / params_.fx, (pixel.y() - params_.cy) / params_.fy, 0.0),
             Eigen::Vector3d::UnitZ());
  return true;
}

ProjectionStatus OrthographicModel::Project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const {
  if (!point.allFinite()) return ProjectionStatus::kNotSupported;
  if (!(point.z() > 0.0)) return ProjectionStatus::kBehind;
  *pixel = Eigen::Vector2d(params_.fx * point.x() + params_.cx, params_.fy * point.y() + params_.cy);
  return IsInImage(*pixel) ? ProjectionStatus::kOk : ProjectionStatus::kOutsideImage;
}

CanonicalFrame OrthographicModel::canonical_frame() const {
  CanonicalFrame frame;
  CanonicalFrameCentralInfinite(Eigen::Vector3d::UnitZ(), &frame);
  return frame;
}

std::vector<std::string> OrthographicModel::ParamNames() const { return {"fx", "fy", "cx", "cy"}; }

std::vector<double> OrthographicModel::Params() const { return {params_.fx, params_.fy, params_.cx, params_.cy}; }

bool OrthographicModel::SetParams(const std::vector<double>& values, std::string* error) {
  if (!internal::CheckParamCount(4, values.size(), error)) return false;
  OrthographicParams p = params_;
  p.fx = values[0], p.fy = values[1], p.cx = values[2], p.cy = values[3];
  if (!p.IsValid(error)) return false;
  params_ = p;
  return true;
}

std::unique_ptr<CameraModel> OrthographicModel::Clone() const {
  return std::unique_ptr<CameraModel>(new OrthographicModel(*this));
}

}  // namespace ncsfm
