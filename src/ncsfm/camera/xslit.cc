#include "ncsfm/camera/xslit.h"

#include <algorithm>
#include <cmath>

#include "ncsfm/camera/param_check.h"

namespace ncsfm {
namespace {

Eigen::Vector3d SlitDirection(double angle) { return Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0); }

}  // namespace

bool XSlitParams::IsValid(std::string* error) const {
  using internal::CheckFinite;
  using internal::CheckPositive;
  if (!internal::CheckImageSize(width, height, error) || !CheckPositive("fx", fx, error) ||
      !CheckPositive("fy", fy, error) || !CheckFinite("cx", cx, error) || !CheckFinite("cy", cy, error) ||
      !CheckPositive("slit_a_depth", slit_a_depth, error) || !CheckFinite("slit_a_angle", slit_a_angle, error) ||
      !CheckPositive("slit_b_depth", slit_b_depth, error) || !CheckFinite("slit_b_angle", slit_b_angle, error)) {
    return false;
  }
  if (!(std::abs(slit_a_depth - slit_b_depth) > 1e-9 * std::max(slit_a_depth, slit_b_depth))) {
    return internal::Fail(error, "slit_b_depth: must differ from slit_a_depth (the slits would meet)");
  }
  if (!(std::abs(std::sin(slit_a_angle - slit_b_angle)) > 1e-9)) {
    return internal::Fail(error, "slit_b_angle: the slits must not be parallel (slit_a_angle - slit_b_angle != k pi)");
  }
  return true;
}

std::unique_ptr<XSlitModel> XSlitModel::Create(const XSlitParams& params, std::string* error) {
  if (!params.IsValid(error)) return nullptr;
  return std::unique_ptr<XSlitModel>(new XSlitModel(params));
}

PluckerLine XSlitModel::slit_a() const {
  return PluckerLine::FromPointAndDirection(Eigen::Vector3d(0, 0, params_.slit_a_depth), SlitDirection(params_.slit_a_angle));
}

PluckerLine XSlitModel::slit_b() const {
  return PluckerLine::FromPointAndDirection(Eigen::Vector3d(0, 0, params_.slit_b_depth), SlitDirection(params_.slit_b_angle));
}

bool XSlitModel::PixelToRay(const Eigen::Vector2d& pixel, Ray* ray) const {
  if (!pixel.allFinite()) return false;
  const Eigen::Vector3d q((pixel.x() - params_.cx) / params_.fx, (pixel.y() - params_.cy) / params_.fy, 0.0);
  // The ray lies in the plane through q and slit A and in the plane through q and slit B.
  const Eigen::Vector3d n_a = SlitDirection(params_.slit_a_angle).cross(q - Eigen::Vector3d(0, 0, params_.slit_a_depth));
  const Eigen::Vector3d n_b = SlitDirection(params_.slit_b_angle).cross(q - Eigen::Vector3d(0, 0, params_.slit_b_depth));
  Eigen::Vector3d d = n_a.cross(n_b);
  // q is below both slits, so the transversal through q is never parallel to the sensor: d.z != 0.
  if (!(std::abs(d.z()) > 0.0) || !d.allFinite()) return false;
  if (d.z() < 0.0) d = -d;
  *ray = Ray(q, d.normalized());
  return true;
}

ProjectionStatus XSlitModel::Project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const {
  if (!point.allFinite()) return ProjectionStatus::kNotSupported;
  if (!(point.z() > std::max(params_.slit_a_depth, params_.slit_b_depth))) return ProjectionStatus::kBehind;
  const Eigen::Vector3d da = SlitDirection(params_.slit_a_angle), db = SlitDirection(params_.slit_b_angle);
  const Eigen::Vector3d ra = point - Eigen::Vector3d(0, 0, params_.slit_a_depth);
  const Eigen::Vector3d rb = point - Eigen::Vector3d(0, 0, params_.slit_b_depth);
  const Eigen::Vector3d n_a = da.cross(ra), n_b = db.cross(rb);
  // A point on a slit sees a whole pencil of rays (its plane with the other slit).
  if (n_a.norm() <= 1e-14 * ra.norm() || n_b.norm() <= 1e-14 * rb.norm()) return ProjectionStatus::kNotSupported;
  const Eigen::Vector3d d = n_a.cross(n_b);
  if (!(std::abs(d.z()) > 0.0)) return ProjectionStatus::kNotSupported;
  const Eigen::Vector3d q = point - (point.z() / d.z()) * d;
  *pixel = Eigen::Vector2d(params_.fx * q.x() + params_.cx, params_.fy * q.y() + params_.cy);
  return IsInImage(*pixel) ? ProjectionStatus::kOk : ProjectionStatus::kOutsideImage;
}

CanonicalFrame XSlitModel::canonical_frame() const {
  CanonicalFrame frame;
  CanonicalFrameXSlit(slit_a(), slit_b(), &frame);  // cannot fail: IsValid guarantees skew slits
  return frame;
}

std::vector<std::string> XSlitModel::ParamNames() const {
  return {"fx", "fy", "cx", "cy", "slit_a_depth", "slit_a_angle", "slit_b_depth", "slit_b_angle"};
}

std::vector<double> XSlitModel::Params() const {
  const XSlitParams& p = params_;
  return {p.fx, p.fy, p.cx, p.cy, p.slit_a_depth, p.slit_a_angle, p.slit_b_depth, p.slit_b_angle};
}

bool XSlitModel::SetParams(const std::vector<double>& values, std::string* error) {
  if (!internal::CheckParamCount(8, values.size(), error)) return false;
  XSlitParams p = params_;
  p.fx = values[0], p.fy = values[1], p.cx = values[2], p.cy = values[3];
  p.slit_a_depth = values[4], p.slit_a_angle = values[5], p.slit_b_depth = values[6], p.slit_b_angle = values[7];
  if (!p.IsValid(error)) return false;
  params_ = p;
  return true;
}

std::unique_ptr<CameraModel> XSlitModel::Clone() const { return std::unique_ptr<CameraModel>(new XSlitModel(*this)); }

}  // namespace ncsfm
