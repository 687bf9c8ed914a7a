#include "data_gen/model_camera.h"

#include <utility>

#include <glog/logging.h>

namespace ncsfm {
namespace {

CameraParameter Scalar(const std::string& name, double v) {
  Eigen::MatrixXd m(1, 1);
  m(0, 0) = v;
  return {name, m, CameraParameter::Shape::kScalar};
}

}  // namespace

ModelWorldCamera::ModelWorldCamera(std::unique_ptr<CameraModel> model, std::vector<CameraParameter> parameters)
    : model_(std::move(model)), parameters_(std::move(parameters)) {
  CHECK(model_ != nullptr);
  frame_ = model_->canonical_frame();
  local_from_canonical_ = frame_.canonical_from_local.Inverse();
}

bool ModelWorldCamera::RayThrough(const Eigen::Vector3d& point, const Ray* /*reuse*/, Random* /*rng*/,
                                  Ray* ray) const {
  if (!point.allFinite()) return false;
  const Eigen::Vector3d p = local_from_canonical_ * point;
  Eigen::Vector2d pixel;
  if (model_->Project(p, &pixel) != ProjectionStatus::kOk) return false;
  Ray local;
  if (!model_->PixelToRay(pixel, &local)) return false;
  const Eigen::Vector3d v = p - local.origin;
  const Eigen::Vector3d d = local.direction.normalized();
  const double along = v.dot(d);
  if (!(along >= kWorldMinClearance)) return false;
  if (!((v - along * d).norm() <= kModelRayThroughTolerance * v.norm())) return false;
  *ray = local.Transformed(frame_.canonical_from_local);
  return ray->origin.allFinite() && ray->direction.allFinite();
}

std::optional<Eigen::Vector3d> ModelWorldCamera::PreferredViewDirection() const {
  Ray centre;
  const Eigen::Vector2d pixel(0.5 * (model_->width() - 1), 0.5 * (model_->height() - 1));
  if (!model_->PixelToRay(pixel, &centre)) return std::nullopt;
  return Eigen::Vector3d(frame_.canonical_from_local.rotation * centre.direction.normalized());
}

bool ModelWorldCamera::Project(const Ray& ray, Eigen::Vector2d* pixel) const {
  const Ray local = ray.Transformed(local_from_canonical_);
  const Eigen::Vector3d p = local.origin + kWorldMinClearance * local.direction.normalized();
  return model_->Project(p, pixel) == ProjectionStatus::kOk;
}

std::vector<CameraParameter> ModelWorldCamera::Parameters() const {
  std::vector<CameraParameter> p = {Scalar("width", model_->width()), Scalar("height", model_->height())};
  const std::vector<std::string> names = model_->ParamNames();
  const std::vector<double> values = model_->Params();
  for (size_t i = 0; i < names.size() && i < values.size(); ++i) p.push_back(Scalar(names[i], values[i]));
  p.insert(p.end(), parameters_.begin(), parameters_.end());
  p.push_back({"model_canonical_from_local_rotation", frame_.canonical_from_local.rotation, CameraParameter::Shape::kRows});
  p.push_back({"model_canonical_from_local_translation",
               Eigen::MatrixXd(frame_.canonical_from_local.translation.transpose()), CameraParameter::Shape::kList});
  return p;
}

}  // namespace ncsfm
