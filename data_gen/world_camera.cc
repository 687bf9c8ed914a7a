#include "data_gen/world_camera.h"

#include <cmath>
#include <limits>
#include <utility>

#include "ncsfm/geometry/rigid3.h"

namespace ncsfm {
namespace {

using Shape = CameraParameter::Shape;

}  // namespace

PinholeSetCamera::PinholeSetCamera(CameraClass camera_class, std::vector<PinholeElement> elements,
                                   double focal_px)
    : camera_class_(camera_class), elements_(std::move(elements)), focal_px_(focal_px) {}

bool PinholeSetCamera::Sees(const PinholeElement& e, const Eigen::Vector3d& point) const {
  const Eigen::Vector3d d = point - e.centre;
  if (!(d.norm() >= kWorldMinClearance)) return false;  // also rejects NaN
  return AngleBetweenVectors(d, e.frame_from_pinhole.col(2)) <= e.max_view_angle_rad;
}

bool PinholeSetCamera::RayThrough(const Eigen::Vector3d& point, const Ray* reuse, Random* rng,
                                  Ray* ray) const {
  if (elements_.empty() || !point.allFinite()) return false;
  const PinholeElement* chosen = nullptr;
  if (reuse != nullptr) {
    double best = std::numeric_limits<double>::infinity();
    for (const PinholeElement& e : elements_) {
      const double dist = (e.centre - reuse->origin).squaredNorm();
      if (dist < best) best = dist, chosen = &e;
    }
    if (chosen == nullptr || !Sees(*chosen, point)) return false;
  } else {
    std::vector<const PinholeElement*> seeing;
    for (const PinholeElement& e : elements_) {
      if (Sees(e, point)) seeing.push_back(&e);
    }
    if (seeing.empty()) return false;
    chosen = seeing.size() == 1 ? seeing[0] : seeing[rng->UniformInt(seeing.size())];
  }
  *ray = Ray(chosen->centre, (point - chosen->centre).normalized());
  return true;
}

std::optional<Eigen::Vector3d> PinholeSetCamera::PreferredViewDirection() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const PinholeElement& e : elements_) sum += e.frame_from_pinhole.col(2);
  constexpr double kMinMeanAxisLength = 1e-6;
  if (elements_.empty() || sum.norm() < kMinMeanAxisLength * static_cast<double>(elements_.size())) {
    return std::nullopt;
  }
  return sum.normalized();
}

bool PinholeSetCamera::Project(const Ray& ray, Eigen::Vector2d* pixel) const {
  if (!HasPixelModel()) return false;
  const Eigen::Vector3d d = elements_[0].frame_from_pinhole.transpose() * ray.direction;
  if (!(d.z() > 0.0)) return false;
  *pixel = focal_px_ * d.head<2>() / d.z();
  return pixel->allFinite();
}

std::vector<CameraParameter> PinholeSetCamera::Parameters() const {
  const int n = static_cast<int>(elements_.size());
  Eigen::MatrixXd centres(n, 3), axes(n, 3), fov(n, 1);
  for (int i = 0; i < n; ++i) {
    centres.row(i) = elements_[i].centre.transpose();
    axes.row(i) = elements_[i].frame_from_pinhole.col(2).transpose();
    fov(i, 0) = elements_[i].max_view_angle_rad * 180.0 / M_PI;
  }
  std::vector<CameraParameter> p = {{"centres", centres, Shape::kRows},
                                    {"optical_axes", axes, Shape::kRows},
                                    {"max_view_angle_deg", fov, Shape::kList}};
  if (HasPixelModel()) p.push_back(ScalarParameter("focal_px", focal_px_));
  return p;
}

bool OrthographicCamera::RayThrough(const Eigen::Vector3d& point, const Ray* /*reuse*/, Random* /*rng*/,
                                    Ray* ray) const {
  if (!point.allFinite() || !(point.z() - image_plane_z_ >= kWorldMinClearance)) return false;
  *ray = Ray(Eigen::Vector3d(point.x(), point.y(), image_plane_z_), Eigen::Vector3d::UnitZ());
  return true;
}

std::vector<CameraParameter> OrthographicCamera::Parameters() const {
  return {ListParameter("direction", Eigen::Vector3d::UnitZ()), ScalarParameter("image_plane_z", image_plane_z_)};
}

bool SyntheticCameraAdapter::RayThrough(const Eigen::Vector3d& point, const Ray* reuse, Random* rng,
                                        Ray* ray) const {
  if (!point.allFinite()) return false;
  return camera_.RayThrough(point, reuse, rng, ray) && ray->origin.allFinite() && ray->direction.allFinite() &&
         ray->origin.norm() <= max_origin_distance_;
}

std::vector<CameraParameter> SyntheticCameraAdapter::Parameters() const {
  std::vector<CameraParameter> p = ClassParameters();
  p.push_back(ScalarParameter("max_origin_distance", max_origin_distance_));
  return p;
}

std::vector<CameraParameter> SyntheticCameraAdapter::ClassParameters() const {
  switch (camera_.camera_class) {
    case CameraClass::kAxialInfinite:
      return {ListParameter("infinite_axis_normal", Eigen::Vector3d::UnitX())};
    case CameraClass::kXSlitFiniteFinite:
      return {ListParameter("slit_a_direction", Eigen::Vector3d::UnitZ()),
              ListParameter("slit_b_point", Eigen::Vector3d(0.0, camera_.xslit_y, 0.0)),
              ListParameter("slit_b_direction", camera_.second_slit_direction.normalized())};
    case CameraClass::kXSlitFiniteInfinite: {
      const double th = camera_.pushbroom_theta;
      return {ListParameter("slit_a_direction", Eigen::Vector3d::UnitZ()),
              ListParameter("infinite_slit_normal", Eigen::Vector3d(0.0, std::cos(th), std::sin(th))),
              ScalarParameter("pushbroom_theta_rad", th)};
    }
    case CameraClass::kAxialFinite:
      return {ListParameter("axis_direction", Eigen::Vector3d::UnitZ()),
              ScalarParameter("axis_half_length", camera_.axis_half_length)};
    case CameraClass::kNonCentral:
      if (!camera_.rig_centres.empty()) {
        Eigen::MatrixXd centres(static_cast<int>(camera_.rig_centres.size()), 3);
        for (int i = 0; i < centres.rows(); ++i) centres.row(i) = camera_.rig_centres[i].transpose();
        return {{"centres", centres, Shape::kRows}};
      }
      return {ScalarParameter("origin_ball_radius", camera_.rig_radius)};
    case CameraClass::kCentralFinite:
    case CameraClass::kCentralInfinite:
      break;
  }
  return {};
}

}  // namespace ncsfm
