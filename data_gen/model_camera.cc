#include "data_gen/model_camera.h"

#include <limits>
#include <string>
#include <utility>

#include "ncsfm/camera/rig.h"

namespace ncsfm {
namespace {

using Shape = CameraParameter::Shape;

// canonical_from_local = identity within this (rotation entries, translation in m).
constexpr double kIdentityTol = 1e-12;
// Distance along a ray of the point Project(ray) projects: any positive distance gives the pixel of
// a central camera's ray; far enough that a generic grid's projection is well conditioned.
constexpr double kProjectionDistance = 10.0;
// The model's ray of the projected pixel must reproduce the ray up to the round-off of an iterative
// inversion (rad for directions, m for the origin's offset from the line).
constexpr double kRayRoundTripTol = 1e-7;

CameraParameter Scalar(const std::string& name, double v) {
  Eigen::MatrixXd m(1, 1);
  m(0, 0) = v;
  return {name, m, Shape::kScalar};
}

bool SameLine(const Ray& a, const Ray& b) {
  const Eigen::Vector3d da = a.direction.normalized(), db = b.direction.normalized();
  if (!(da.dot(db) > 0.0) || !(da.cross(db).norm() <= kRayRoundTripTol)) return false;
  const Eigen::Vector3d offset = b.origin - a.origin;
  return (offset - offset.dot(da) * da).norm() <= kRayRoundTripTol * (1.0 + offset.norm());
}

}  // namespace

std::unique_ptr<ModelWorldCamera> ModelWorldCamera::Create(std::shared_ptr<const CameraModel> model,
                                                           std::optional<Eigen::Vector3d> preferred_view_direction,
                                                           std::string* error) {
  if (model == nullptr) {
    *error = "no camera model";
    return nullptr;
  }
  const Rigid3d c = model->canonical_frame().canonical_from_local;
  if (!((c.rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= kIdentityTol &&
        c.translation.cwiseAbs().maxCoeff() <= kIdentityTol)) {
    *error = "camera model " + model->model_name() + ": its local frame is not the canonical frame of its class (" +
             CameraClassName(model->camera_class()) + ")";
    return nullptr;
  }
  return std::unique_ptr<ModelWorldCamera>(new ModelWorldCamera(std::move(model), preferred_view_direction));
}

ModelWorldCamera::ModelWorldCamera(std::shared_ptr<const CameraModel> model, std::optional<Eigen::Vector3d> preferred)
    : model_(std::move(model)), preferred_view_direction_(preferred) {
  if (const auto* rig = dynamic_cast<const RigModel*>(model_.get())) {
    for (int i = 0; i < rig->num_cameras(); ++i) rig_centres_.push_back(rig->cam_from_rig(i).Inverse().translation);
  }
}

int ModelWorldCamera::NearestRigCamera(const Eigen::Vector3d& origin) const {
  int best = -1;
  double best_dist = std::numeric_limits<double>::infinity();
  for (int i = 0; i < static_cast<int>(rig_centres_.size()); ++i) {
    const double d = (rig_centres_[i] - origin).squaredNorm();
    if (d < best_dist) best_dist = d, best = i;
  }
  return best;
}

bool ModelWorldCamera::PixelOf(const Eigen::Vector3d& point, int rig_camera, Eigen::Vector2d* pixel) const {
  if (rig_camera < 0) {
    return model_->Project(point, pixel) == ProjectionStatus::kOk && model_->IsInImage(*pixel);
  }
  const auto& rig = static_cast<const RigModel&>(*model_);
  Eigen::Vector2d local;
  if (rig.Project(rig_camera, point, &local) != ProjectionStatus::kOk || !rig.camera(rig_camera).IsInImage(local)) {
    return false;
  }
  *pixel = rig.RigPixel(rig_camera, local);
  return true;
}

bool ModelWorldCamera::RayThrough(const Eigen::Vector3d& point, const Ray* reuse, Random* rng, Ray* ray) const {
  if (!point.allFinite()) return false;
  Eigen::Vector2d pixel;
  if (rig_centres_.empty()) {
    if (!PixelOf(point, -1, &pixel)) return false;
  } else if (reuse != nullptr) {
    if (!PixelOf(point, NearestRigCamera(reuse->origin), &pixel)) return false;
  } else {
    std::vector<Eigen::Vector2d> seeing;
    for (int i = 0; i < static_cast<int>(rig_centres_.size()); ++i) {
      if (PixelOf(point, i, &pixel)) seeing.push_back(pixel);
    }
    if (seeing.empty()) return false;
    pixel = seeing.size() == 1 ? seeing[0] : seeing[rng->UniformInt(seeing.size())];
  }
  Ray r;
  if (!model_->PixelToRay(pixel, &r)) return false;
  const Eigen::Vector3d to_point = point - r.origin;
  if (!(to_point.norm() >= kWorldMinClearance) || !(to_point.dot(r.direction) > 0.0)) return false;
  *ray = r;
  return true;
}

bool ModelWorldCamera::Project(const Ray& ray, Eigen::Vector2d* pixel) const {
  if (!ray.origin.allFinite() || !ray.direction.allFinite() || !(ray.direction.norm() > 0.0)) return false;
  const Eigen::Vector3d point = ray.origin + kProjectionDistance * ray.direction.normalized();
  Eigen::Vector2d p;
  if (!PixelOf(point, rig_centres_.empty() ? -1 : NearestRigCamera(ray.origin), &p)) return false;
  Ray back;
  if (!model_->PixelToRay(p, &back) || !SameLine(ray, back)) return false;
  *pixel = p;
  return true;
}

std::vector<CameraParameter> ModelWorldCamera::Parameters() const {
  std::vector<CameraParameter> params = {Scalar("width", model_->width()), Scalar("height", model_->height())};
  const std::vector<std::string> names = model_->ParamNames();
  const std::vector<double> values = model_->Params();
  for (size_t i = 0; i < names.size() && i < values.size(); ++i) params.push_back(Scalar(names[i], values[i]));
  if (!rig_centres_.empty()) {
    Eigen::MatrixXd centres(static_cast<int>(rig_centres_.size()), 3);
    for (int i = 0; i < centres.rows(); ++i) centres.row(i) = rig_centres_[i].transpose();
    params.push_back({"centres", centres, Shape::kRows});
  }
  return params;
}

}  // namespace ncsfm
