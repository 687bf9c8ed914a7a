#include "data_gen/model_camera.h"

#include <limits>
#include <utility>

#include "ncsfm/camera/rig.h"

namespace ncsfm {
namespace {

using Shape = CameraParameter::Shape;

// Distance along a ray of the point Project(ray) projects: any positive distance gives the pixel of
// a central camera's ray; far enough that a generic grid's projection is well conditioned.
constexpr double kProjectionDistance = 10.0;
// The model's ray of the projected pixel must reproduce the ray up to the round-off of an iterative
// inversion (rad for directions, m for the origin's offset from the line).
constexpr double kRayRoundTripTol = 1e-7;

bool SameLine(const Ray& a, const Ray& b) {
  const Eigen::Vector3d da = a.direction.normalized(), db = b.direction.normalized();
  if (!(da.dot(db) > 0.0) || !(da.cross(db).norm() <= kRayRoundTripTol)) return false;
  const Eigen::Vector3d offset = b.origin - a.origin;
  return (offset - offset.dot(da) * da).norm() <= kRayRoundTripTol * (1.0 + offset.norm());
}

}  // namespace

bool AcceptRayThrough(const Ray& local, const Eigen::Vector3d& p, const Rigid3d& out_from_local, Ray* ray) {
  const Eigen::Vector3d v = p - local.origin;
  const Eigen::Vector3d d = local.direction.normalized();
  const double along = v.dot(d);
  if (!(along >= kWorldMinClearance)) return false;
  if (!((v - along * d).norm() <= kModelRayThroughTolerance * v.norm())) return false;
  *ray = local.Transformed(out_from_local);
  return ray->origin.allFinite() && ray->direction.allFinite();
}

std::unique_ptr<ModelWorldCamera> ModelWorldCamera::Create(std::shared_ptr<const CameraModel> model,
                                                           std::vector<CameraParameter> parameters,
                                                           std::optional<Eigen::Vector3d> preferred_view_direction,
                                                           std::string* error) {
  if (model == nullptr) {
    *error = "no camera model";
    return nullptr;
  }
  return std::unique_ptr<ModelWorldCamera>(
      new ModelWorldCamera(std::move(model), std::move(parameters), preferred_view_direction));
}

ModelWorldCamera::ModelWorldCamera(std::shared_ptr<const CameraModel> model, std::vector<CameraParameter> parameters,
                                   std::optional<Eigen::Vector3d> preferred_view_direction)
    : model_(std::move(model)),
      parameters_(std::move(parameters)),
      preferred_view_direction_(preferred_view_direction),
      frame_(model_->canonical_frame()),
      local_from_canonical_(frame_.canonical_from_local.Inverse()) {
  // A zero translation computed as -R c comes out as -0.0; adding +0.0 makes it +0.0 (IEEE 754), so that
  // the truth file writes 0.0 for the identity frame.
  frame_.canonical_from_local.translation.array() += 0.0;
  if (const auto* rig = dynamic_cast<const RigModel*>(model_.get())) {
    for (int i = 0; i < rig->num_cameras(); ++i) rig_centres_.push_back(rig->cam_from_rig(i).Inverse().translation);
  }
}

int ModelWorldCamera::NearestRigCamera(const Eigen::Vector3d& origin_local) const {
  int best = -1;
  double best_dist = std::numeric_limits<double>::infinity();
  for (int i = 0; i < static_cast<int>(rig_centres_.size()); ++i) {
    const double d = (rig_centres_[i] - origin_local).squaredNorm();
    if (d < best_dist) best_dist = d, best = i;
  }
  return best;
}

bool ModelWorldCamera::PixelOf(const Eigen::Vector3d& point_local, int rig_camera, Eigen::Vector2d* pixel) const {
  if (rig_camera < 0) {
    return model_->Project(point_local, pixel) == ProjectionStatus::kOk && model_->IsInImage(*pixel);
  }
  const auto& rig = static_cast<const RigModel&>(*model_);
  Eigen::Vector2d local;
  if (rig.Project(rig_camera, point_local, &local) != ProjectionStatus::kOk ||
      !rig.camera(rig_camera).IsInImage(local)) {
    return false;
  }
  *pixel = rig.RigPixel(rig_camera, local);
  return true;
}

bool ModelWorldCamera::RayThrough(const Eigen::Vector3d& point, const Ray* reuse, Random* rng, Ray* ray) const {
  if (!point.allFinite()) return false;
  const Eigen::Vector3d p = local_from_canonical_ * point;
  Eigen::Vector2d pixel;
  if (rig_centres_.empty()) {
    if (!PixelOf(p, -1, &pixel)) return false;
  } else if (reuse != nullptr) {
    if (!PixelOf(p, NearestRigCamera(local_from_canonical_ * reuse->origin), &pixel)) return false;
  } else {
    std::vector<Eigen::Vector2d> seeing;
    for (int i = 0; i < static_cast<int>(rig_centres_.size()); ++i) {
      if (PixelOf(p, i, &pixel)) seeing.push_back(pixel);
    }
    if (seeing.empty()) return false;
    pixel = seeing.size() == 1 ? seeing[0] : seeing[rng->UniformInt(seeing.size())];
  }
  Ray local;
  if (!model_->PixelToRay(pixel, &local)) return false;
  return AcceptRayThrough(local, p, frame_.canonical_from_local, ray);
}

std::optional<Eigen::Vector3d> ModelWorldCamera::PreferredViewDirection() const {
  if (preferred_view_direction_) return preferred_view_direction_;
  Ray centre;
  const Eigen::Vector2d pixel(0.5 * (model_->width() - 1), 0.5 * (model_->height() - 1));
  if (!model_->PixelToRay(pixel, &centre)) return std::nullopt;
  return Eigen::Vector3d(frame_.canonical_from_local.rotation * centre.direction.normalized());
}

bool ModelWorldCamera::Project(const Ray& ray, Eigen::Vector2d* pixel) const {
  if (!ray.origin.allFinite() || !ray.direction.allFinite() || !(ray.direction.norm() > 0.0)) return false;
  const Ray local = ray.Transformed(local_from_canonical_);
  const Eigen::Vector3d point = local.origin + kProjectionDistance * local.direction.normalized();
  Eigen::Vector2d p;
  if (!PixelOf(point, rig_centres_.empty() ? -1 : NearestRigCamera(local.origin), &p)) return false;
  Ray back;
  if (!model_->PixelToRay(p, &back) || !SameLine(local, back)) return false;
  *pixel = p;
  return true;
}

std::vector<CameraParameter> ModelWorldCamera::Parameters() const {
  std::vector<CameraParameter> params = {ScalarParameter("width", model_->width()),
                                         ScalarParameter("height", model_->height())};
  const std::vector<std::string> names = model_->ParamNames();
  const std::vector<double> values = model_->Params();
  for (size_t i = 0; i < names.size() && i < values.size(); ++i) params.push_back(ScalarParameter(names[i], values[i]));
  params.insert(params.end(), parameters_.begin(), parameters_.end());
  if (!rig_centres_.empty()) {
    Eigen::MatrixXd centres(static_cast<int>(rig_centres_.size()), 3);
    for (int i = 0; i < centres.rows(); ++i) {
      centres.row(i) = (frame_.canonical_from_local * rig_centres_[i]).transpose();
    }
    params.push_back({"centres", centres, Shape::kRows});
  }
  params.push_back({"model_canonical_from_local_rotation", frame_.canonical_from_local.rotation, Shape::kRows});
  params.push_back(ListParameter("model_canonical_from_local_translation", frame_.canonical_from_local.translation));
  return params;
}

}  // namespace ncsfm
