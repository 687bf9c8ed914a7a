#include "ncsfm/camera/fisheye.h"

#include <algorithm>
#include <cmath>

#include "ncsfm/camera/param_check.h"
#include "ncsfm/camera/polynomial.h"

namespace ncsfm {
namespace {

// First theta in (0, pi) where 1 + 3 k1 w + 5 k2 w^2 + 7 k3 w^3 + 9 k4 w^4 (w = theta^2) vanishes, else pi.
double MaxTheta(const FisheyeParams& p) {
  const double w = internal::SmallestRootInInterval({1.0, 3.0 * p.k1, 5.0 * p.k2, 7.0 * p.k3, 9.0 * p.k4}, 0.0,
                                                    M_PI * M_PI);
  return std::isfinite(w) ? std::sqrt(w) : M_PI;
}

}  // namespace

bool FisheyeParams::IsValid(std::string* error) const {
  using internal::CheckFinite;
  using internal::CheckPositive;
  return internal::CheckImageSize(width, height, error) && CheckPositive("fx", fx, error) &&
         CheckPositive("fy", fy, error) && CheckFinite("cx", cx, error) && CheckFinite("cy", cy, error) &&
         CheckFinite("k1", k1, error) && CheckFinite("k2", k2, error) && CheckFinite("k3", k3, error) &&
         CheckFinite("k4", k4, error);
}

FisheyeModel::FisheyeModel(const FisheyeParams& params) : params_(params), max_theta_(MaxTheta(params)) {}

std::unique_ptr<FisheyeModel> FisheyeModel::Create(const FisheyeParams& params, std::string* error) {
  if (!params.IsValid(error)) return nullptr;
  return std::unique_ptr<FisheyeModel>(new FisheyeModel(params));
}

double FisheyeModel::DistortAngle(double theta) const {
  const FisheyeParams& p = params_;
  const double t2 = theta * theta;
  return theta * (1.0 + t2 * (p.k1 + t2 * (p.k2 + t2 * (p.k3 + t2 * p.k4))));
}

bool FisheyeModel::UndistortAngle(double theta_d, double* theta) const {
  if (!std::isfinite(theta_d) || theta_d < 0.0) return false;
  const double max_d = DistortAngle(max_theta_);
  if (theta_d > max_d) return false;
  // theta_d(theta) is increasing on [0, max_theta]: Newton safeguarded by the bracket [lo, hi].
  const FisheyeParams& p = params_;
  double lo = 0.0, hi = max_theta_;
  double t = std::min(theta_d, max_theta_);
  for (int it = 0; it < 100; ++it) {
    const double f = DistortAngle(t) - theta_d;
    if (f == 0.0) break;
    if (f > 0.0) hi = t; else lo = t;
    const double t2 = t * t;
    const double df = 1.0 + t2 * (3.0 * p.k1 + t2 * (5.0 * p.k2 + t2 * (7.0 * p.k3 + t2 * 9.0 * p.k4)));
    double next = df > 0.0 ? t - f / df : 0.5 * (lo + hi);
    if (!(next >= lo && next <= hi)) next = 0.5 * (lo + hi);
    const bool done = std::abs(next - t) <= 1e-15 * (1.0 + t);
    t = next;
    if (done) break;
  }
  if (!(std::abs(DistortAngle(t) - theta_d) <= 1e-12 * (1.0 + theta_d))) return false;
  *theta = t;
  return true;
}

bool FisheyeModel::PixelToRay(const Eigen::Vector2d& pixel, Ray* ray) const {
  if (!pixel.allFinite()) return false;
  const Eigen::Vector2d xd((pixel.x() - params_.cx) / params_.fx, (pixel.y() - params_.cy) / params_.fy);
  const double theta_d = xd.norm();
  double theta;
  if (!UndistortAngle(theta_d, &theta)) return false;
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
  if (theta_d > 0.0) {
    const Eigen::Vector2d u = xd / theta_d;
    direction = Eigen::Vector3d(std::sin(theta) * u.x(), std::sin(theta) * u.y(), std::cos(theta));
  }
  *ray = Ray(Eigen::Vector3d::Zero(), direction);
  return true;
}

ProjectionStatus FisheyeModel::Project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const {
  if (!point.allFinite()) return ProjectionStatus::kNotSupported;
  const double r = point.head<2>().norm();
  if (r == 0.0 && point.z() == 0.0) return ProjectionStatus::kNotSupported;  // the centre itself
  const double theta = std::atan2(r, point.z());
  if (theta > max_theta_) return ProjectionStatus::kOutsideImage;
  if (r == 0.0 && theta > 0.0) return ProjectionStatus::kBehind;  // straight behind: no unique pixel
  const double theta_d = DistortAngle(theta);
  const Eigen::Vector2d xd = r > 0.0 ? Eigen::Vector2d(point.head<2>() * (theta_d / r)) : Eigen::Vector2d::Zero();
  *pixel = Eigen::Vector2d(params_.fx * xd.x() + params_.cx, params_.fy * xd.y() + params_.cy);
  return IsInImage(*pixel) ? ProjectionStatus::kOk : ProjectionStatus::kOutsideImage;
}

CanonicalFrame FisheyeModel::canonical_frame() const {
  CanonicalFrame frame;
  CanonicalFrameCentralFinite(Eigen::Vector3d::Zero(), &frame);
  return frame;
}

std::vector<std::string> FisheyeModel::ParamNames() const { return {"fx", "fy", "cx", "cy", "k1", "k2", "k3", "k4"}; }

std::vector<double> FisheyeModel::Params() const {
  const FisheyeParams& p = params_;
  return {p.fx, p.fy, p.cx, p.cy, p.k1, p.k2, p.k3, p.k4};
}

bool FisheyeModel::SetParams(const std::vector<double>& values, std::string* error) {
  if (!internal::CheckParamCount(8, values.size(), error)) return false;
  FisheyeParams p = params_;
  p.fx = values[0], p.fy = values[1], p.cx = values[2], p.cy = values[3];
  p.k1 = values[4], p.k2 = values[5], p.k3 = values[6], p.k4 = values[7];
  if (!p.IsValid(error)) return false;
  params_ = p;
  max_theta_ = MaxTheta(p);
  return true;
}

std::unique_ptr<CameraModel> FisheyeModel::Clone() const { return std::unique_ptr<CameraModel>(new FisheyeModel(*this)); }

}  // namespace ncsfm
