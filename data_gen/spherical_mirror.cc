#include "data_gen/spherical_mirror.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace ncsfm {
namespace {

// Grid intervals over the visible arc used to bracket the roots of g. g has one sign change on
// valid geometry; the grid only has to be finer than the spacing of any spurious pair (an
// antiparallel configuration: the point behind the mirror on a reflected ray's backward extension).
constexpr int kBracketIntervals = 256;
// The point must be this far off the axis (relative to its distance from the centre) to define the
// plane of reflection.
constexpr double kMinOffAxis = 1e-9;

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Reflection geometry in the plane of the axis and the point (see the header).
struct MeridionalPlane {
  double radius;
  Eigen::Vector2d eye;    // (0, -d)
  Eigen::Vector2d point;  // (rho > 0, zeta)

  Eigen::Vector2d MirrorPoint(double phi) const { return radius * Eigen::Vector2d(std::sin(phi), -std::cos(phi)); }
  // Unit reflected direction at M(phi) of the light going to the eye.
  Eigen::Vector2d Reflected(double phi) const {
    const Eigen::Vector2d n(std::sin(phi), -std::cos(phi));
    const Eigen::Vector2d u = (eye - radius * n).normalized();
    return 2.0 * u.dot(n) * n - u;
  }
  double G(double phi) const { return Cross2(Reflected(phi), point - MirrorPoint(phi)); }
};

// Whether the segment p -> q passes strictly within `radius` of `centre`.
bool SegmentHitsBall(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& centre,
                     double radius) {
  const Eigen::Vector3d d = q - p;
  const double len2 = d.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((centre - p).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p + s * d - centre).norm() < radius;
}

}  // namespace

int ReflectionPoints(const Eigen::Vector3d& eye, const SphereMirror& mirror, const Eigen::Vector3d& point,
                     std::vector<Eigen::Vector3d>* mirror_points) {
  mirror_points->clear();
  const double r = mirror.radius;
  if (!(r > 0.0) || !eye.allFinite() || !point.allFinite() || !mirror.centre.allFinite()) return 0;
  Eigen::Vector3d ez = mirror.centre - eye;
  const double d = ez.norm();
  const Eigen::Vector3d x = point - mirror.centre;
  if (!(d > r) || !(x.norm() > r)) return 0;
  ez /= d;
  const double zeta = x.dot(ez);
  const Eigen::Vector3d radial = x - zeta * ez;
  const double rho = radial.norm();
  if (!(rho > kMinOffAxis * x.norm())) return 0;
  const Eigen::Vector3d er = radial / rho;

  const MeridionalPlane plane{r, Eigen::Vector2d(0.0, -d), Eigen::Vector2d(rho, zeta)};
  const double phi_max = std::acos(r / d);
  double phi_lo = 0.0, g_lo = plane.G(0.0);
  for (int i = 1; i <= kBracketIntervals; ++i) {
    const double phi_hi = phi_max * static_cast<double>(i) / kBracketIntervals;
    const double g_hi = plane.G(phi_hi);
    if ((g_lo <= 0.0) != (g_hi <= 0.0)) {
      // Bisect [a, b] with g(a), g(b) of opposite signs down to adjacent doubles.
      double a = phi_lo, b = phi_hi;
      const bool a_nonpositive = g_lo <= 0.0;
      for (;;) {
        const double mid = 0.5 * (a + b);
        if (!(mid > a && mid < b)) break;
        if ((plane.G(mid) <= 0.0) == a_nonpositive) {
          a = mid;
        } else {
          b = mid;
        }
      }
      const double phi = std::abs(plane.G(a)) <= std::abs(plane.G(b)) ? a : b;
      const Eigen::Vector2d m = plane.MirrorPoint(phi);
      if (plane.Reflected(phi).dot(plane.point - m) > 0.0) {
        mirror_points->push_back(mirror.centre + m.x() * er + m.y() * ez);
      }
    }
    phi_lo = phi_hi;
    g_lo = g_hi;
  }
  return static_cast<int>(mirror_points->size());
}

bool ReflectEyeRay(const Eigen::Vector3d& eye, const Eigen::Vector3d& direction, const SphereMirror& mirror,
                   Ray* reflected) {
  const double len = direction.norm();
  if (!(len > 0.0) || !std::isfinite(len) || !(mirror.radius > 0.0)) return false;
  const Eigen::Vector3d u = direction / len;
  const Eigen::Vector3d oc = eye - mirror.centre;
  const double c = oc.squaredNorm() - mirror.radius * mirror.radius;
  if (!(c > 0.0)) return false;  // eye inside or on the mirror
  // |oc + s u|^2 = r^2: s^2 + 2 b s + c = 0, first root s = -b - sqrt(b^2 - c) > 0.
  const double b = oc.dot(u);
  const double disc = b * b - c;
  if (!(disc >= 0.0) || !(b < 0.0)) return false;
  const double s = -b - std::sqrt(disc);
  const Eigen::Vector3d m = eye + s * u;
  const Eigen::Vector3d n = (m - mirror.centre) / mirror.radius;
  *reflected = Ray(m, (u - 2.0 * u.dot(n) * n).normalized());
  return true;
}

SphericalMirrorCamera::SphericalMirrorCamera(CameraClass camera_class, const Eigen::Vector3d& eye,
                                             std::vector<SphereMirror> mirrors, double body_radius,
                                             const Eigen::Vector3d& preferred_view_direction)
    : camera_class_(camera_class),
      eye_(eye),
      mirrors_(std::move(mirrors)),
      body_radius_(body_radius),
      preferred_view_direction_(preferred_view_direction.normalized()) {}

bool SphericalMirrorCamera::SeenThrough(int k, const Eigen::Vector3d& point, Eigen::Vector3d* mirror_point) const {
  std::vector<Eigen::Vector3d> hits;
  if (ReflectionPoints(eye_, mirrors_[k], point, &hits) == 0) return false;
  const Eigen::Vector3d& m = hits.front();
  if (!((point - m).norm() >= kWorldMinClearance)) return false;
  if (body_radius_ > 0.0 && SegmentHitsBall(m, point, eye_, body_radius_)) return false;
  for (int j = 0; j < static_cast<int>(mirrors_.size()); ++j) {
    if (j == k) continue;
    const SphereMirror& other = mirrors_[j];
    if (SegmentHitsBall(eye_, m, other.centre, other.radius) || SegmentHitsBall(m, point, other.centre, other.radius)) {
      return false;
    }
  }
  *mirror_point = m;
  return true;
}

bool SphericalMirrorCamera::RayThrough(const Eigen::Vector3d& point, const Ray* reuse, Random* rng,
                                       Ray* ray) const {
  if (mirrors_.empty() || !point.allFinite()) return false;
  Eigen::Vector3d m;
  if (reuse != nullptr) {
    int nearest = 0;
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < static_cast<int>(mirrors_.size()); ++k) {
      const double gap = std::abs((reuse->origin - mirrors_[k].centre).norm() - mirrors_[k].radius);
      if (gap < best) best = gap, nearest = k;
    }
    if (!SeenThrough(nearest, point, &m)) return false;
  } else {
    std::vector<Eigen::Vector3d> seen;
    for (int k = 0; k < static_cast<int>(mirrors_.size()); ++k) {
      if (SeenThrough(k, point, &m)) seen.push_back(m);
    }
    if (seen.empty()) return false;
    m = seen.size() == 1 ? seen[0] : seen[rng->UniformInt(seen.size())];
  }
  *ray = Ray(m, (point - m).normalized());
  return true;
}

std::vector<CameraParameter> SphericalMirrorCamera::Parameters() const {
  const int n = static_cast<int>(mirrors_.size());
  Eigen::MatrixXd centres(n, 3), radii(n, 1);
  for (int k = 0; k < n; ++k) {
    centres.row(k) = mirrors_[k].centre.transpose();
    radii(k, 0) = mirrors_[k].radius;
  }
  Eigen::MatrixXd eye(1, 3), body(1, 1);
  eye.row(0) = eye_.transpose();
  body(0, 0) = body_radius_;
  using Shape = CameraParameter::Shape;
  return {{"eye", eye, Shape::kList},
          {"mirror_centres", centres, Shape::kRows},
          {"mirror_radii", radii, Shape::kList},
          {"eye_body_radius", body, Shape::kScalar}};
}

}  // namespace ncsfm
