#include "ncsfm/camera/catadioptric_sphere.h"

#include <cmath>
#include <limits>

#include "ncsfm/camera/param_check.h"
#include "ncsfm/camera/polynomial.h"

namespace ncsfm {
namespace {

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

bool CatadioptricSphereParams::IsValid(std::string* error) const {
  std::string message;
  if (!camera.IsValid(&message)) return internal::Fail(error, "camera." + message);
  if (!internal::CheckPositive("sphere_radius", sphere_radius, error) ||
      !internal::CheckFiniteVector("sphere_centre", sphere_centre, error)) {
    return false;
  }
  if (!(sphere_centre.norm() > sphere_radius * (1.0 + 1e-9))) {
    return internal::Fail(error, "sphere_centre: the camera centre (the origin) must be outside the mirror "
                                 "(|sphere_centre| > sphere_radius)");
  }
  return true;
}

ProjectionStatus SphereReflectionPoint(const Eigen::Vector3d& camera_centre, const Eigen::Vector3d& sphere_centre,
                                       double sphere_radius, const Eigen::Vector3d& scene_point,
                                       Eigen::Vector3d* reflection_point) {
  if (!camera_centre.allFinite() || !sphere_centre.allFinite() || !scene_point.allFinite() ||
      !(sphere_radius > 0.0)) {
    return ProjectionStatus::kNotSupported;
  }
  const Eigen::Vector3d cv = (camera_centre - sphere_centre) / sphere_radius;
  const Eigen::Vector3d xv = (scene_point - sphere_centre) / sphere_radius;
  const double a = cv.norm(), b = xv.norm();
  if (!(a > 1.0)) return ProjectionStatus::kNotSupported;  // the camera must be outside the mirror
  if (!(b > 1.0)) return ProjectionStatus::kBehind;
  // Plane of reflection: e1 towards the camera, e2 towards the point's component orthogonal to e1.
  const Eigen::Vector3d e1 = cv / a;
  const Eigen::Vector3d rejection = xv - xv.dot(e1) * e1;
  const double rejection_norm = rejection.norm();
  const Eigen::Vector3d e2 = rejection_norm > 0.0 ? Eigen::Vector3d(rejection / rejection_norm) : e1.unitOrthogonal();
  const double gamma = std::atan2(rejection_norm, xv.dot(e1));  // angle camera-centre-point, in [0, pi]
  // Basis (f1, f2) with f1 on the bisector: the camera at angle -gamma/2, the point at +gamma/2.
  const double ch = std::cos(0.5 * gamma), sh = std::sin(0.5 * gamma);
  const Eigen::Vector3d f1 = ch * e1 + sh * e2, f2 = -sh * e1 + ch * e2;
  const Eigen::Vector2d c2(a * ch, -a * sh), x2(b * ch, b * sh);
  const double p = a * b;                        // c x = ab (real)
  const double sr = (a + b) * ch, si = (b - a) * sh;  // S = c + x
  const auto g = [&](double phi) { return -p * std::sin(2 * phi) - si * std::cos(phi) + sr * std::sin(phi); };
  const auto dg = [&](double phi) { return -2 * p * std::cos(2 * phi) + si * std::sin(phi) + sr * std::cos(phi); };
  const std::vector<double> quartic = {-si, 2.0 * sr - 4.0 * p, 0.0, 4.0 * p + 2.0 * sr, si};

  double best_residual = std::numeric_limits<double>::infinity();
  double best_phi = 0.0;
  bool any_candidate = false;
  for (const double t : internal::RealPolynomialRoots(quartic)) {
    double phi = 2.0 * std::atan(t);
    for (int it = 0; it < 5; ++it) {
      const double d = dg(phi);
      if (d == 0.0) break;
      const double step = g(phi) / d;
      phi -= step;
      if (std::abs(step) < 1e-16) break;
    }
    if (phi < -0.5 * gamma - 1e-9 || phi > 0.5 * gamma + 1e-9) continue;
    const Eigen::Vector2d m(std::cos(phi), std::sin(phi));
    const Eigen::Vector2d to_c = c2 - m, to_x = x2 - m;
    if (!(to_c.dot(m) > 0.0) || !(to_x.dot(m) > 0.0)) continue;  // hidden from the camera or the point
    any_candidate = true;
    const Eigen::Vector2d bisector = to_c.normalized() + to_x.normalized();
    const double residual = std::abs(Cross2(m, bisector));
    if (bisector.dot(m) > 0.0 && residual < best_residual) best_residual = residual, best_phi = phi;
  }
  if (!any_candidate) return ProjectionStatus::kOutsideImage;
  if (!(best_residual <= 1e-8)) return ProjectionStatus::kNotConverged;
  *reflection_point = sphere_centre + sphere_radius * (std::cos(best_phi) * f1 + std::sin(best_phi) * f2);
  return ProjectionStatus::kOk;
}

std::unique_ptr<CatadioptricSphereModel> CatadioptricSphereModel::Create(const CatadioptricSphereParams& params,
                                                                         std::string* error) {
  if (!params.IsValid(error)) return nullptr;
  std::unique_ptr<CatadioptricSphereModel> model(new CatadioptricSphereModel());
  model->params_ = params;
  model->camera_ = PinholeModel::Create(params.camera, error);
  return model;
}

bool CatadioptricSphereModel::PixelToRay(const Eigen::Vector2d& pixel, Ray* ray) const {
  Ray incident;
  if (!camera_->PixelToRay(pixel, &incident)) return false;
  const Eigen::Vector3d& d = incident.direction;  // unit, from the origin
  const Eigen::Vector3d& s = params_.sphere_centre;
  const double rho = params_.sphere_radius;
  // |lambda d - s|^2 = rho^2: lambda^2 - 2 lambda (d . s) + |s|^2 - rho^2 = 0; nearer root, stable form.
  const double ds = d.dot(s);
  const double c0 = s.squaredNorm() - rho * rho;  // > 0: the camera is outside
  const double disc = ds * ds - c0;
  if (!(ds > 0.0) || !(disc >= 0.0)) return false;  // the pixel misses the mirror
  const double lambda = c0 / (ds + std::sqrt(disc));
  const Eigen::Vector3d m = lambda * d;
  const Eigen::Vector3d normal = (m - s) / rho;
  const Eigen::Vector3d reflected = d - 2.0 * d.dot(normal) * normal;
  *ray = Ray(m, reflected.normalized());
  return true;
}

ProjectionStatus CatadioptricSphereModel::Project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const {
  Eigen::Vector3d m;
  const ProjectionStatus s =
      SphereReflectionPoint(Eigen::Vector3d::Zero(), params_.sphere_centre, params_.sphere_radius, point, &m);
  if (s != ProjectionStatus::kOk) return s;
  const ProjectionStatus p = camera_->Project(m, pixel);
  // The mirror point is not in the pinhole's field of view: the point is outside the image.
  return p == ProjectionStatus::kBehind ? ProjectionStatus::kOutsideImage : p;
}

CanonicalFrame CatadioptricSphereModel::canonical_frame() const {
  CanonicalFrame frame;
  // Cannot fail: the sphere centre is away from the camera centre.
  CanonicalFrameAxialFinite(PluckerLine::FromTwoPoints(Eigen::Vector3d::Zero(), params_.sphere_centre), &frame);
  return frame;
}

std::vector<std::string> CatadioptricSphereModel::ParamNames() const {
  std::vector<std::string> names = camera_->ParamNames();
  for (const char* n : {"sphere_centre_x", "sphere_centre_y", "sphere_centre_z", "sphere_radius"}) names.push_back(n);
  return names;
}

std::vector<double> CatadioptricSphereModel::Params() const {
  std::vector<double> values = camera_->Params();
  values.insert(values.end(), params_.sphere_centre.data(), params_.sphere_centre.data() + 3);
  values.push_back(params_.sphere_radius);
  return values;
}

bool CatadioptricSphereModel::SetParams(const std::vector<double>& values, std::string* error) {
  if (!internal::CheckParamCount(13, values.size(), error)) return false;
  CatadioptricSphereParams p = params_;
  std::unique_ptr<CameraModel> camera = camera_->Clone();
  std::string message;
  if (!camera->SetParams(std::vector<double>(values.begin(), values.begin() + 9), &message)) {
    return internal::Fail(error, "camera." + message);
  }
  p.camera = static_cast<const PinholeModel&>(*camera).params();
  p.sphere_centre = Eigen::Vector3d(values[9], values[10], values[11]);
  p.sphere_radius = values[12];
  if (!p.IsValid(error)) return false;
  params_ = p;
  camera_ = PinholeModel::Create(p.camera, error);
  return true;
}

std::unique_ptr<CameraModel> CatadioptricSphereModel::Clone() const {
  std::unique_ptr<CatadioptricSphereModel> model(new CatadioptricSphereModel());
  model->params_ = params_;
  model->camera_ = PinholeModel::Create(params_.camera, nullptr);
  return model;
}

}  // namespace ncsfm
