#include "ncsfm/camera/pinhole.h"

#include <cmath>
#include <limits>

#include "ncsfm/camera/param_check.h"
#include "ncsfm/camera/polynomial.h"

namespace ncsfm {
namespace {

// Smallest r > 0 where d/dr [r (1 + k1 r^2 + k2 r^4 + k3 r^6)] = 1 + 3 k1 q + 5 k2 q^2 + 7 k3 q^3 (q = r^2)
// vanishes, or +inf.
double MonotoneRadius(const PinholeParams& p) {
  const double q = internal::SmallestRootInInterval({1.0, 3.0 * p.k1, 5.0 * p.k2, 7.0 * p.k3}, 0.0,
                                                    std::numeric_limits<double>::infinity());
  return std::sqrt(q);
}

}  // namespace

bool PinholeParams::IsValid(std::string* error) const {
  using internal::CheckFinite;
  using internal::CheckPositive;
  return internal::CheckImageSize(width, height, error) && CheckPositive("fx", fx, error) &&
         CheckPositive("fy", fy, error) && CheckFinite("cx", cx, error) && CheckFinite("cy", cy, error) &&
         CheckFinite("k1", k1, error) && CheckFinite("k2", k2, error) && CheckFinite("p1", p1, error) &&
         CheckFinite("p2", p2, error) && CheckFinite("k3", k3, error);
}

PinholeModel::PinholeModel(const PinholeParams& params) : params_(params), max_radius_(MonotoneRadius(params)) {}

std::unique_ptr<PinholeModel> PinholeModel::Create(const PinholeParams& params, std::string* error) {
  if (!params.IsValid(error)) return nullptr;
  return std::unique_ptr<PinholeModel>(new PinholeModel(params));
}

Eigen::Vector2d PinholeModel::Distort(const Eigen::Vector2d& u, Eigen::Matrix2d* jacobian) const {
  const PinholeParams& p = params_;
  const double x = u.x(), y = u.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (p.k1 + r2 * (p.k2 + r2 * p.k3));
  const Eigen::Vector2d d(x * radial + 2.0 * p.p1 * x * y + p.p2 * (r2 + 2.0 * x * x),
                          y * radial + p.p1 * (r2 + 2.0 * y * y) + 2.0 * p.p2 * x * y);
  if (jacobian) {
    const double dradial = p.k1 + r2 * (2.0 * p.k2 + 3.0 * p.k3 * r2);  // d radial / d r2
    const double cross = 2.0 * x * y * dradial;
    (*jacobian)(0, 0) = radial + 2.0 * x * x * dradial + 2.0 * p.p1 * y + 6.0 * p.p2 * x;
    (*jacobian)(0, 1) = cross + 2.0 * p.p1 * x + 2.0 * p.p2 * y;
    (*jacobian)(1, 0) = cross + 2.0 * p.p1 * x + 2.0 * p.p2 * y;
    (*jacobian)(1, 1) = radial + 2.0 * y * y * dradial + 6.0 * p.p1 * y + 2.0 * p.p2 * x;
  }
  return d;
}

bool PinholeModel::Undistort(const Eigen::Vector2d& distorted, Eigen::Vector2d* undistorted, int* iterations) const {
  if (!distorted.allFinite()) return false;
  const double tolerance = 1e-12 * (1.0 + distorted.norm());
  Eigen::Vector2d x = distorted;
  int it = 0;
  Eigen::Matrix2d jacobian;
  Eigen::Vector2d residual = Distort(x, &jacobian) - distorted;
  for (; it < kMaxUndistortIterations && residual.norm() > 1e-2 * tolerance; ++it) {
    const double det = jacobian.determinant();
    if (!(std::abs(det) > 1e-300)) break;
    Eigen::Vector2d step = jacobian.inverse() * residual;
    // Keep the iterate inside the monotone domain (Newton may overshoot near the fold).
    Eigen::Vector2d next = x - step;
    for (int halving = 0; halving < 30 && next.norm() > max_radius_; ++halving) {
      step *= 0.5;
      next = x - step;
    }
    x = next;
    residual = Distort(x, &jacobian) - distorted;
    if (step.norm() <= 1e-15 * (1.0 + x.norm())) {
      ++it;
      break;
    }
  }
  if (iterations) *iterations = it;
  if (!(residual.norm() <= tolerance) || !(x.norm() <= max_radius_)) return false;
  *undistorted = x;
  return true;
}

bool PinholeModel::PixelToRay(const Eigen::Vector2d& pixel, Ray* ray) const {
  if (!pixel.allFinite()) return false;
  const Eigen::Vector2d distorted((pixel.x() - params_.cx) / params_.fx, (pixel.y() - params_.cy) / params_.fy);
  Eigen::Vector2d x;
  if (!Undistort(distorted, &x)) return false;
  *ray = Ray(Eigen::Vector3d::Zero(), Eigen::Vector3d(x.x(), x.y(), 1.0).normalized());
  return true;
}

ProjectionStatus PinholeModel::Project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const {
  if (!point.allFinite()) return ProjectionStatus::kNotSupported;
  if (!(point.z() > 0.0)) return ProjectionStatus::kBehind;
  const Eigen::Vector2d x = point.head<2>() / point.z();
  if (!(x.norm() <= max_radius_)) return ProjectionStatus::kOutsideImage;
  const Eigen::Vector2d d = Distort(x);
  *pixel = Eigen::Vector2d(params_.fx * d.x() + params_.cx, params_.fy * d.y() + params_.cy);
  return IsInImage(*pixel) ? ProjectionStatus::kOk : ProjectionStatus::kOutsideImage;
}

CanonicalFrame PinholeModel::canonical_frame() const {
  CanonicalFrame frame;
  CanonicalFrameCentralFinite(Eigen::Vector3d::Zero(), &frame);
  return frame;
}

std::vector<std::string> PinholeModel::ParamNames() const {
  return {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "k3"};
}

std::vector<double> PinholeModel::Params() const {
  const PinholeParams& p = params_;
  return {p.fx, p.fy, p.cx, p.cy, p.k1, p.k2, p.p1, p.p2, p.k3};
}

bool PinholeModel::SetParams(const std::vector<double>& values, std::string* error) {
  if (!internal::CheckParamCount(9, values.size(), error)) return false;
  PinholeParams p = params_;
  p.fx = values[0], p.fy = values[1], p.cx = values[2], p.cy = values[3];
  p.k1 = values[4], p.k2 = values[5], p.p1 = values[6], p.p2 = values[7], p.k3 = values[8];
  if (!p.IsValid(error)) return false;
  params_ = p;
  max_radius_ = MonotoneRadius(p);
  return true;
}

std::unique_ptr<CameraModel> PinholeModel::Clone() const { return std::unique_ptr<CameraModel>(new PinholeModel(*this)); }

}  // namespace ncsfm
