#include "ncsfm/camera/rig.h"

#include <algorithm>
#include <cmath>

#include "ncsfm/camera/param_check.h"

namespace ncsfm {

bool RigClassOptions::IsValid(std::string* error) const {
  if (!(relative_tolerance >= 0.0 && relative_tolerance < 1.0)) {
    return internal::Fail(error, "relative_tolerance: must be in [0, 1)");
  }
  return true;
}

CanonicalFrame CanonicalFrameOfCentres(const std::vector<Eigen::Vector3d>& finite_centres,
                                       const std::vector<Eigen::Vector3d>& infinite_directions,
                                       const RigClassOptions& options) {
  const double tol = options.relative_tolerance;
  CanonicalFrame frame = CanonicalFrameNonCentral();

  // Rank of the centres at infinity: 1 = one point, 2 = one line at infinity, 3 = more.
  int infinite_rank = 0;
  Eigen::Vector3d d0 = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero();
  if (!infinite_directions.empty()) {
    d0 = infinite_directions[0].normalized();
    infinite_rank = 1;
    double best = 0.0;
    Eigen::Vector3d d1 = d0;
    for (const Eigen::Vector3d& d : infinite_directions) {
      const double s = d.normalized().cross(d0).norm();
      if (s > best) best = s, d1 = d.normalized();
    }
    if (best > tol) {
      infinite_rank = 2;
      normal = d0.cross(d1).normalized();
      for (const Eigen::Vector3d& d : infinite_directions) {
        if (std::abs(d.normalized().dot(normal)) > tol) infinite_rank = 3;
      }
    }
  }

  // Rank of the finite centres: 1 = coincident, 2 = collinear, 3 = more.
  int finite_rank = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), p = Eigen::Vector3d::Zero(), q = Eigen::Vector3d::Zero();
  if (!finite_centres.empty()) {
    for (const Eigen::Vector3d& c : finite_centres) mean += c;
    mean /= static_cast<double>(finite_centres.size());
    double spread = 0.0, scale = 0.0;
    for (const Eigen::Vector3d& c : finite_centres) {
      spread = std::max(spread, (c - mean).norm());
      scale = std::max(scale, c.norm());
    }
    finite_rank = 1;
    if (spread > tol * scale) {
      finite_rank = 2;
      double longest = -1.0;
      for (size_t i = 0; i < finite_centres.size(); ++i) {
        for (size_t j = i + 1; j < finite_centres.size(); ++j) {
          const double l = (finite_centres[i] - finite_centres[j]).norm();
          if (l > longest) longest = l, p = finite_centres[i], q = finite_centres[j];
        }
      }
      const PluckerLine line = PluckerLine::FromTwoPoints(p, q);
      for (const Eigen::Vector3d& c : finite_centres) {
        if (line.DistanceToPoint(c) > tol * longest) finite_rank = 3;
      }
    }
  }

  bool ok = false;
  if (infinite_rank == 0) {
    if (finite_rank == 1) ok = CanonicalFrameCentralFinite(mean, &frame);
    if (finite_rank == 2) ok = CanonicalFrameAxialFinite(PluckerLine::FromTwoPoints(p, q), &frame);
  } else if (finite_rank == 0) {
    if (infinite_rank == 1) ok = CanonicalFrameCentralInfinite(d0, &frame);
    if (infinite_rank == 2) ok = CanonicalFrameAxialInfinite(normal, &frame);
  } else if (infinite_rank == 1) {
    if (finite_rank == 1) ok = CanonicalFrameAxialFinite(PluckerLine::FromPointAndDirection(mean, d0), &frame);
    if (finite_rank == 2 && (q - p).normalized().cross(d0).norm() <= tol) {
      ok = CanonicalFrameAxialFinite(PluckerLine::FromTwoPoints(p, q), &frame);
    }
  }
  if (!ok) frame = CanonicalFrameNonCentral();
  return frame;
}

std::unique_ptr<RigModel> RigModel::Create(std::vector<std::unique_ptr<CameraModel>> cameras,
                                           const std::vector<Rigid3d>& cams_from_rig, const RigClassOptions& options,
                                           std::string* error) {
  const auto fail = [error](const std::string& message) {
    internal::Fail(error, message);
    return std::unique_ptr<RigModel>();
  };
  if (!options.IsValid(error)) return nullptr;
  if (cameras.empty()) return fail("cameras: a rig needs at least one camera");
  if (cameras.size() != cams_from_rig.size()) {
    return fail("cams_from_rig: " + std::to_string(cams_from_rig.size()) + " extrinsics for " +
                           std::to_string(cameras.size()) + " cameras");
  }
  std::unique_ptr<RigModel> rig(new RigModel());
  std::vector<Eigen::Vector3d> finite, infinite;
  for (size_t i = 0; i < cameras.size(); ++i) {
    const std::string name = "cameras[" + std::to_string(i) + "]";
    if (!cameras[i]) return fail(name + ": null camera");
    const CameraClass c = cameras[i]->camera_class();
    if (c != CameraClass::kCentralFinite && c != CameraClass::kCentralInfinite) {
      return fail(name + ": a rig camera must be central, got " + cameras[i]->model_name() + " (" +
                             CameraClassName(c) + ")");
    }
    const Rigid3d& pose = cams_from_rig[i];
    const Eigen::Matrix3d& r = pose.rotation;
    if (!r.allFinite() || !pose.translation.allFinite()) {
      return fail(name + ".cam_from_rig: must be finite");
    }
    if ((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-9 || r.determinant() < 0.0) {
      return fail(name + ".cam_from_rig.rotation: not a rotation matrix (orthonormal, det +1)");
    }
    const Rigid3d rig_from_cam = pose.Inverse();
    const CanonicalFrame f = cameras[i]->canonical_frame();
    if (c == CameraClass::kCentralFinite) {
      finite.push_back(rig_from_cam * f.centre);
    } else {
      infinite.push_back(rig_from_cam.rotation * f.direction);
    }
    rig->row_offsets_.push_back(rig->height_);
    rig->height_ += cameras[i]->height();
    rig->width_ = std::max(rig->width_, cameras[i]->width());
    rig->rig_from_cams_.push_back(rig_from_cam);
  }
  rig->cameras_ = std::move(cameras);
  rig->cams_from_rig_ = cams_from_rig;
  rig->options_ = options;
  rig->frame_ = CanonicalFrameOfCentres(finite, infinite, options);
  return rig;
}

Eigen::Vector2d RigModel::RigPixel(int camera, const Eigen::Vector2d& camera_pixel) const {
  return Eigen::Vector2d(camera_pixel.x(), camera_pixel.y() + row_offsets_.at(camera));
}

bool RigModel::CameraPixel(const Eigen::Vector2d& rig_pixel, int* camera, Eigen::Vector2d* camera_pixel) const {
  if (!rig_pixel.allFinite()) return false;
  for (int i = 0; i < num_cameras(); ++i) {
    const double y = rig_pixel.y() - row_offsets_[i];
    const bool last = i + 1 == num_cameras();
    if (y < -0.5 || (last ? y > cameras_[i]->height() - 0.5 : y >= cameras_[i]->height() - 0.5)) continue;
    const Eigen::Vector2d local(rig_pixel.x(), y);
    if (!cameras_[i]->IsInImage(local)) return false;
    *camera = i;
    *camera_pixel = local;
    return true;
  }
  return false;
}

bool RigModel::PixelToRay(int camera, const Eigen::Vector2d& camera_pixel, Ray* ray) const {
  if (camera < 0 || camera >= num_cameras()) return false;
  Ray local;
  if (!cameras_[camera]->PixelToRay(camera_pixel, &local)) return false;
  *ray = local.Transformed(rig_from_cams_[camera]);
  return true;
}

ProjectionStatus RigModel::Project(int camera, const Eigen::Vector3d& point_in_rig,
                                   Eigen::Vector2d* camera_pixel) const {
  if (camera < 0 || camera >= num_cameras()) return ProjectionStatus::kNotSupported;
  return cameras_[camera]->Project(cams_from_rig_[camera] * point_in_rig, camera_pixel);
}

bool RigModel::PixelToRay(const Eigen::Vector2d& rig_pixel, Ray* ray) const {
  int camera;
  Eigen::Vector2d local;
  return CameraPixel(rig_pixel, &camera, &local) && PixelToRay(camera, local, ray);
}

ProjectionStatus RigModel::Project(const Eigen::Vector3d& point_in_rig, Eigen::Vector2d* rig_pixel) const {
  bool not_converged = false, outside = false, behind = false;
  for (int i = 0; i < num_cameras(); ++i) {
    Eigen::Vector2d local;
    const ProjectionStatus s = Project(i, point_in_rig, &local);
    if (s == ProjectionStatus::kOk) {
      *rig_pixel = RigPixel(i, local);
      return s;
    }
    not_converged |= s == ProjectionStatus::kNotConverged;
    outside |= s == ProjectionStatus::kOutsideImage;
    behind |= s == ProjectionStatus::kBehind;
  }
  if (not_converged) return ProjectionStatus::kNotConverged;
  if (outside) return ProjectionStatus::kOutsideImage;
  return behind ? ProjectionStatus::kBehind : ProjectionStatus::kNotSupported;
}

std::vector<std::string> RigModel::ParamNames() const {
  std::vector<std::string> names;
  for (int i = 0; i < num_cameras(); ++i) {
    for (const std::string& n : cameras_[i]->ParamNames()) names.push_back("camera" + std::to_string(i) + "." + n);
  }
  return names;
}

std::vector<double> RigModel::Params() const {
  std::vector<double> values;
  for (const auto& c : cameras_) {
    const std::vector<double> v = c->Params();
    values.insert(values.end(), v.begin(), v.end());
  }
  return values;
}

bool RigModel::SetParams(const std::vector<double>& values, std::string* error) {
  if (!internal::CheckParamCount(Params().size(), values.size(), error)) return false;
  // Validate on copies first so that a failure leaves the rig unchanged.
  std::vector<std::unique_ptr<CameraModel>> updated;
  size_t offset = 0;
  for (int i = 0; i < num_cameras(); ++i) {
    std::unique_ptr<CameraModel> copy = cameras_[i]->Clone();
    const size_t n = copy->Params().size();
    std::string message;
    if (!copy->SetParams(std::vector<double>(values.begin() + offset, values.begin() + offset + n), &message)) {
      return internal::Fail(error, "camera" + std::to_string(i) + "." + message);
    }
    offset += n;
    updated.push_back(std::move(copy));
  }
  cameras_ = std::move(updated);
  return true;
}

std::unique_ptr<CameraModel> RigModel::Clone() const {
  std::unique_ptr<RigModel> rig(new RigModel());
  for (const auto& c : cameras_) rig->cameras_.push_back(c->Clone());
  rig->cams_from_rig_ = cams_from_rig_;
  rig->rig_from_cams_ = rig_from_cams_;
  rig->row_offsets_ = row_offsets_;
  rig->options_ = options_;
  rig->frame_ = frame_;
  rig->width_ = width_;
  rig->height_ = height_;
  return rig;
}

}  // namespace ncsfm
