#include "ncsfm/testing/synthetic_scene.h"

#include <algorithm>
#include <cmath>

#include <glog/logging.h>

namespace ncsfm {
namespace {

// Where the line (p, d) meets the z axis, or false if it is (nearly) parallel to it.
bool MeetZAxis(const Eigen::Vector3d& p, const Eigen::Vector3d& d, Eigen::Vector3d* hit) {
  // Solve p + s d = (0, 0, z) in x, y (least squares: the line meets the axis by construction).
  const Eigen::Vector2d dxy = d.head<2>();
  const double n2 = dxy.squaredNorm();
  if (n2 < 1e-10 * d.squaredNorm()) return false;
  const double s = -dxy.dot(p.head<2>()) / n2;
  *hit = Eigen::Vector3d(0.0, 0.0, p.z() + s * d.z());
  return true;
}

constexpr double kMinClearance = 0.3;  // minimal distance of a point from a slit / centre

}  // namespace

double SyntheticCamera::W() const {
  if (camera_class == CameraClass::kXSlitFiniteFinite) {
    return xslit_y * second_slit_direction.z() / second_slit_direction.x();
  }
  if (camera_class == CameraClass::kXSlitFiniteInfinite) return -std::cos(pushbroom_theta) / std::sin(pushbroom_theta);
  return 0.0;
}

bool SyntheticCamera::RayThrough(const Eigen::Vector3d& point, const Ray* reuse, ncsfm::Random* rng,
                                 Ray* ray) const {
  const Eigen::Vector3d e3 = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  switch (camera_class) {
    case CameraClass::kCentralFinite:
      origin.setZero();
      break;
    case CameraClass::kCentralInfinite: {
      // Keep the distance along +e3 between origin and point.
      const double s = reuse ? (point - reuse->origin).dot(e3) : rng->Uniform(1.0, 2.0) + std::abs(point.z());
      origin = point - s * e3;
      *ray = Ray(origin, e3);
      return true;
    }
    case CameraClass::kAxialFinite:
      origin = reuse ? reuse->origin : Eigen::Vector3d(0, 0, rng->Uniform(-axis_half_length, axis_half_length));
      break;
    case CameraClass::kAxialInfinite: {
      // Direction ⟂ e1; the origin shares the point's x and lies near the x axis.
      if (reuse) {
        origin = reuse->origin;
        origin.x() = point.x();
      } else {
        const Eigen::Vector2d yz(point.y(), point.z());
        if (yz.norm() < kMinClearance) return false;
        const double phi = std::atan2(yz.y(), yz.x()) + rng->Uniform(-0.3, 0.3);
        const Eigen::Vector3d d(0.0, std::cos(phi), std::sin(phi));
        const double s = yz.dot(d.tail<2>());
        if (s < kMinClearance) return false;
        origin = point - s * d;
      }
      break;
    }
    case CameraClass::kXSlitFiniteFinite:
    case CameraClass::kXSlitFiniteInfinite: {
      const Eigen::Vector3d n_a = e3.cross(point);  // plane through the z axis and the point
      Eigen::Vector3d d;
      if (camera_class == CameraClass::kXSlitFiniteFinite) {
        const Eigen::Vector3d p_b(0.0, xslit_y, 0.0);
        const Eigen::Vector3d d_b = second_slit_direction.normalized();
        const Eigen::Vector3d n_b = d_b.cross(point - p_b);
        if (n_a.norm() < kMinClearance || n_b.norm() < kMinClearance) return false;
        d = n_a.normalized().cross(n_b.normalized());
      } else {
        const Eigen::Vector3d n(0.0, std::cos(pushbroom_theta), std::sin(pushbroom_theta));
        if (n_a.norm() < kMinClearance) return false;
        d = n_a.normalized().cross(n);
      }
      if (d.norm() < 1e-3 || !MeetZAxis(point, d, &origin)) return false;
      break;
    }
    case CameraClass::kNonCentral:
      if (reuse) {
        origin = reuse->origin;
      } else if (!rig_centres.empty()) {
        origin = rig_centres[rng->UniformInt(rig_centres.size())];
      } else {
        const double cbrt_u = std::cbrt(rng->Uniform());
        origin = rig_radius * rng->UnitVector3() * cbrt_u;
      }
      break;
  }
  const Eigen::Vector3d d = point - origin;
  if (d.norm() < kMinClearance) return false;
  *ray = Ray(origin, d.normalized());
  return true;
}

SyntheticCamera SyntheticCamera::Random(CameraClass camera_class, ncsfm::Random* rng) {
  SyntheticCamera cam;
  cam.camera_class = camera_class;
  cam.axis_half_length = rng->Uniform(0.3, 0.7);
  cam.xslit_y = rng->Uniform(0.5, 1.5);
  const double slit_angle_magnitude = rng->Uniform(0.4, M_PI - 0.4);
  const double slit_angle = slit_angle_magnitude * (rng->Uniform() < 0.5 ? 1.0 : -1.0);
  cam.second_slit_direction = Eigen::Vector3d(std::sin(slit_angle), 0.0, std::cos(slit_angle));
  cam.pushbroom_theta = rng->Uniform(0.4, M_PI - 0.4);
  if (camera_class == CameraClass::kNonCentral) {
    for (int i = 0; i < 4; ++i) cam.rig_centres.push_back(rng->NormalVector3(0.4));
  }
  return cam;
}

std::vector<PluckerLine> ToPluckerLines(const std::vector<Ray>& rays) {
  std::vector<PluckerLine> lines;
  lines.reserve(rays.size());
  for (const Ray& r : rays) lines.push_back(r.ToPlucker());
  return lines;
}

std::vector<PluckerLine> SyntheticScene::Lines1() const { return ToPluckerLines(rays1); }
std::vector<PluckerLine> SyntheticScene::Lines2() const { return ToPluckerLines(rays2); }

SyntheticScene MakeSyntheticScene(const SyntheticSceneOptions& options) {
  ncsfm::Random rng(options.seed * 0x9E3779B97F4A7C15ULL + 0x5851F42D4C957F2DULL);
  const SyntheticCamera camera = SyntheticCamera::Random(options.camera_class, &rng);
  SyntheticSceneOptions rest = options;
  rest.seed = rng.engine()();
  return MakeSyntheticScene(rest, camera);
}

SyntheticScene MakeSyntheticScene(const SyntheticSceneOptions& options, const SyntheticCamera& camera) {
  CHECK_GE(options.num_correspondences, 0);
  ncsfm::Random rng(options.seed ^ 0xD1B54A32D192ED03ULL);
  SyntheticScene scene;
  scene.camera_class = camera.camera_class;
  scene.camera = camera;

  // Pose in the canonical frames. One draw per statement (the order of draws inside one expression is
  // unspecified: GCC and clang differ); the order below is the one the scenes were first drawn in.
  const Eigen::Matrix3d r = rng.RotationWithAngle(rng.Uniform(options.min_rotation_rad, options.max_rotation_rad));
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  if (!options.pure_rotation) {
    const double baseline = rng.Uniform(options.min_translation, options.max_translation);
    t = rng.UnitVector3() * baseline;
  }
  scene.canonical_cam2_from_cam1 = Rigid3d(r, t);
  scene.canonical_from_local = Rigid3d::Identity();
  if (options.random_local_frames) {
    const Eigen::Vector3d local_translation = rng.NormalVector3(1.0);
    scene.canonical_from_local = Rigid3d(rng.UniformRotation(), local_translation);
  }
  const Rigid3d& c = scene.canonical_from_local;
  // P_loc = C^-1 P_can C (the same camera, hence the same local frame, in both views).
  scene.cam2_from_cam1 = c.Inverse() * scene.canonical_cam2_from_cam1 * c;

  // Plane for planar scenes: n . X = d, patch spanned by u, v.
  const Eigen::Vector3d plane_n = rng.UnitVector3();
  const Eigen::Vector3d plane_u = plane_n.unitOrthogonal(), plane_v = plane_n.cross(plane_u);
  const double plane_d = 0.5 * (options.min_depth + options.max_depth);

  auto draw_point = [&]() -> Eigen::Vector3d {
    if (options.planar_scene) {
      const double half = 0.6 * plane_d;
      const double b = rng.Uniform(-half, half);
      const double a = rng.Uniform(-half, half);
      return plane_d * plane_n + a * plane_u + b * plane_v;
    }
    if (options.max_view_angle_rad < M_PI) {
      // Uniform on the spherical cap: cos(angle) uniform in [cos(max), 1].
      const double cos_angle = rng.Uniform(std::cos(options.max_view_angle_rad), 1.0);
      const double azimuth = rng.Uniform(0.0, 2.0 * M_PI);
      const double sin_angle = std::sqrt(std::max(0.0, 1.0 - cos_angle * cos_angle));
      const Eigen::Vector3d direction(sin_angle * std::cos(azimuth), sin_angle * std::sin(azimuth), cos_angle);
      return direction * rng.Uniform(options.min_depth, options.max_depth);
    }
    const double depth = rng.Uniform(options.min_depth, options.max_depth);
    return rng.UnitVector3() * depth;
  };
  auto in_view = [&](const Eigen::Vector3d& x) {
    return options.max_view_angle_rad >= M_PI ||
           std::atan2(x.head<2>().norm(), x.z()) <= options.max_view_angle_rad;
  };
  auto noisy = [&](const Ray& clean, const Eigen::Vector3d& point, Ray* out) -> bool {
    if (options.noise_rad <= 0.0) {
      *out = clean;
      return true;
    }
    const Eigen::Vector3d d = clean.direction.normalized();
    const Eigen::Vector3d u = d.unitOrthogonal(), v = d.cross(u);
    const double range = (point - clean.origin).norm();
    const double gv = rng.Normal();
    const double gu = rng.Normal();
    const Eigen::Vector3d moved = point + options.noise_rad * range * (gu * u + gv * v);
    return camera.RayThrough(moved, &clean, &rng, out);
  };

  const int n = options.num_correspondences;
  const int num_outliers = static_cast<int>(std::lround(options.outlier_ratio * n));
  std::vector<char> outlier(n, 0);
  for (int i = 0; i < num_outliers; ++i) outlier[i] = 1;
  for (int i = n - 1; i > 0; --i) std::swap(outlier[i], outlier[rng.UniformInt(i + 1)]);  // shuffle

  const Rigid3d& pose = scene.canonical_cam2_from_cam1;
  const Rigid3d local_from_canonical = c.Inverse();
  int attempts = 0;
  while (static_cast<int>(scene.rays1.size()) < n) {
    CHECK_LT(++attempts, 1000 * (n + 10)) << "cannot place points for class " << CameraClassName(camera.camera_class);
    const Eigen::Vector3d x1 = draw_point();
    const Eigen::Vector3d x2 = pose * x1;
    if (!in_view(x1) || !in_view(x2)) continue;
    Ray clean1, clean2, ray1, ray2;
    if (!camera.RayThrough(x1, nullptr, &rng, &clean1) || !camera.RayThrough(x2, nullptr, &rng, &clean2)) continue;
    if (!noisy(clean1, x1, &ray1) || !noisy(clean2, x2, &ray2)) continue;
    const bool is_outlier = outlier[scene.rays1.size()] != 0;
    if (is_outlier) {
      // View 2 sees another, unrelated point.
      Eigen::Vector3d other = draw_point();
      if (!camera.RayThrough(pose * other, nullptr, &rng, &ray2)) continue;
    }
    scene.rays1.push_back(ray1.Transformed(local_from_canonical));
    scene.rays2.push_back(ray2.Transformed(local_from_canonical));
    scene.points1.push_back(local_from_canonical * x1);
    scene.is_outlier.push_back(is_outlier);
  }
  return scene;
}

}  // namespace ncsfm
