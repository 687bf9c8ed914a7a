#include "data_gen/synthetic_world.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <glog/logging.h>

#include "ncsfm/classify/classify_rays.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
// Draws of a noisy ray for one clean ray (a displaced point may leave the field of view).
constexpr int kNoiseRetries = 100;
// Draws of an outlier's other point for one row.
constexpr int kOutlierRetries = 1000;
// Scene-point draws per requested correspondence before giving up.
constexpr int kAttemptsPerPoint = 1000;
// Planar scenes: the plane's normal is the camera's preferred view direction tilted by up to this.
constexpr double kPlaneMaxTiltRad = 0.3;
// Planar scenes: half-width of the square patch, relative to the plane's distance.
constexpr double kPlaneHalfWidth = 0.6;
constexpr int kMinRaysToVerify = 8;

// Independent random streams derived from the seed (splitmix64 finaliser).
enum Stream : uint64_t { kCameraStream = 1, kMotionStream, kPointStream, kNoiseStream, kOutlierStream };

uint64_t StreamSeed(uint64_t seed, Stream stream) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ULL * static_cast<uint64_t>(stream);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double RandomSign(Random* rng) { return rng->Uniform() < 0.5 ? -1.0 : 1.0; }

// canonical_cam2_from_cam1 for the motion (world_options.h); `plane_normal` is that of the camera's
// RayPlane (kInPlane only).
Rigid3d DrawMotion(const WorldOptions& o, const Eigen::Vector3d& plane_normal, Random* rng) {
  const double angle = rng->Uniform(o.min_rotation_deg, o.max_rotation_deg) * kDegToRad;
  const double shift = rng->Uniform(o.min_translation, o.max_translation);
  switch (o.motion) {
    case WorldMotion::kGeneric: {
      const Eigen::Matrix3d r = rng->RotationWithAngle(angle);
      return Rigid3d(r, rng->UnitVector3() * shift);
    }
    case WorldMotion::kCoincidentAxes: {
      const Eigen::Matrix3d r = Eigen::AngleAxisd(RandomSign(rng) * angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      return Rigid3d(r, Eigen::Vector3d(0.0, 0.0, RandomSign(rng) * shift));
    }
    case WorldMotion::kSameInfiniteAxis: {
      const Eigen::Matrix3d r = Eigen::AngleAxisd(RandomSign(rng) * angle, Eigen::Vector3d::UnitX()).toRotationMatrix();
      return Rigid3d(r, rng->UnitVector3() * shift);
    }
    case WorldMotion::kPureRotation:
      return Rigid3d(rng->RotationWithAngle(angle), Eigen::Vector3d::Zero());
    case WorldMotion::kPureTranslation:
      return Rigid3d(Eigen::Matrix3d::Identity(), rng->UnitVector3() * shift);
    case WorldMotion::kInPlane: {
      const Eigen::Matrix3d r = Eigen::AngleAxisd(RandomSign(rng) * angle, plane_normal).toRotationMatrix();
      const Eigen::Vector3d u = plane_normal.unitOrthogonal(), v = plane_normal.cross(u);
      const double phi = rng->Uniform(0.0, 2.0 * M_PI);
      return Rigid3d(r, shift * (std::cos(phi) * u + std::sin(phi) * v));
    }
  }
  return Rigid3d();
}

Status Fail(SyntheticWorld* world, StatusCode code, const std::string& message) {
  *world = SyntheticWorld();
  return Status(code, message);
}

// ClassifyRays on the written rays of one view. Without a class (coplanar rays), ClassifyRays must report
// them as degenerate.
Status VerifyClass(const std::vector<Ray>& rays, std::optional<CameraClass> expected_class, const char* view) {
  ClassifyOptions options;
  options.tolerance = kVerifyClassTolerance;
  RayClassification c;
  const Status s = ClassifyRays(rays, options, &c);
  if (!expected_class.has_value()) {
    if (s.code() == StatusCode::kDegenerate) return Status::Ok();
    return Status(StatusCode::kDegenerate, std::string(view) + " rays should have no class (all in one plane), but " +
                                               (s.ok() ? std::string("are of class ") + CameraClassName(c.camera_class)
                                                       : s.ToString()));
  }
  const CameraClass expected = *expected_class;
  if (!s.ok()) {
    return Status(StatusCode::kDegenerate, std::string(view) + " rays cannot be classified as " +
                                               CameraClassName(expected) + ": " + s.message());
  }
  if (c.camera_class != expected) {
    return Status(StatusCode::kDegenerate, std::string(view) + " rays are of class " +
                                               CameraClassName(c.camera_class) + ", not " +
                                               CameraClassName(expected) + " (" + c.description + ")");
  }
  return Status::Ok();
}

}  // namespace

std::vector<int> SyntheticWorld::InlierIndices() const {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(is_outlier.size()); ++i) {
    if (!is_outlier[i]) out.push_back(i);
  }
  return out;
}

std::vector<int> SyntheticWorld::OutlierIndices() const {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(is_outlier.size()); ++i) {
    if (is_outlier[i]) out.push_back(i);
  }
  return out;
}

Status GenerateWorld(const WorldOptions& options_in, SyntheticWorld* world) {
  *world = SyntheticWorld();
  std::string error;
  if (!options_in.IsValid(&error)) return Fail(world, StatusCode::kInvalidArgument, error);
  const WorldFamily* family = FindWorldFamily(options_in.family);
  WorldOptions options = options_in;
  family->fill_defaults(&options);

  Random camera_rng(StreamSeed(options.seed, kCameraStream));
  Random motion_rng(StreamSeed(options.seed, kMotionStream));
  Random point_rng(StreamSeed(options.seed, kPointStream));
  Random noise_rng(StreamSeed(options.seed, kNoiseStream));
  Random outlier_rng(StreamSeed(options.seed, kOutlierStream));

  const std::shared_ptr<const WorldCamera> camera = family->make_camera(options, &camera_rng);
  CHECK(camera != nullptr && camera->camera_class() == family->camera_class) << family->name;

  // Cameras whose rays lie in one plane n . X = plane_offset (glc_epi).
  const std::optional<Eigen::Vector4d> ray_plane = camera->RayPlane();
  const Eigen::Vector3d ray_plane_n = ray_plane ? Eigen::Vector3d(ray_plane->head<3>()) : Eigen::Vector3d::UnitY();
  const double ray_plane_offset = ray_plane ? (*ray_plane)(3) : 0.0;
  const Eigen::Vector3d ray_plane_u = ray_plane_n.unitOrthogonal(), ray_plane_v = ray_plane_n.cross(ray_plane_u);
  const Rigid3d pose = DrawMotion(options, ray_plane_n, &motion_rng);
  // One draw per statement (the order inside one expression is unspecified; the translation first is the
  // order the data were first generated in).
  Rigid3d c;
  if (options.random_local_frames) {
    const Eigen::Vector3d local_translation = motion_rng.NormalVector3(1.0);
    c = Rigid3d(motion_rng.UniformRotation(), local_translation);
  } else {
    c = camera->DefaultCanonicalFromLocal();
  }
  const Rigid3d local_from_canonical = c.Inverse();

  // Plane of planar scenes: n . X = plane_d, patch spanned by plane_u, plane_v (drawn in any case).
  const std::optional<Eigen::Vector3d> preferred = camera->PreferredViewDirection();
  const Eigen::Vector3d plane_n = preferred.has_value()
                                      ? Eigen::Vector3d(point_rng.RandomRotation(kPlaneMaxTiltRad) * *preferred)
                                      : point_rng.UnitVector3();
  const Eigen::Vector3d plane_u = plane_n.unitOrthogonal(), plane_v = plane_n.cross(plane_u);
  const double plane_d = 0.5 * (options.min_depth + options.max_depth);
  // Where both views of a RayPlane camera see points (view-1 camera frame): view 2's plane is
  // n . (R X + t) = d, i.e. (R^T n) . X = d - n . t. The whole plane if the motion keeps it, else the line
  // line_point + s line_direction (line_point the point nearest the origin), |X| in [min, max] for
  // |s| in [line_s_min, line_s_max].
  bool on_whole_plane = false;
  Eigen::Vector3d line_point = Eigen::Vector3d::Zero(), line_direction = Eigen::Vector3d::UnitX();
  double line_s_min = 0.0, line_s_max = 0.0;
  if (ray_plane) {
    const Eigen::Vector3d n2 = pose.rotation.transpose() * ray_plane_n;
    const double d2 = ray_plane_offset - ray_plane_n.dot(pose.translation);
    const Eigen::Vector3d cross = ray_plane_n.cross(n2);
    constexpr double kParallel = 1e-12;
    if (cross.norm() <= kParallel) {
      if (std::abs(d2 - ray_plane_offset) > kParallel * (1.0 + std::abs(ray_plane_offset))) {
        return Fail(world, StatusCode::kNoSolution,
                    std::string("family ") + family->name + ", motion " + WorldMotionName(options.motion) +
                        ": the motion moves the plane of the rays parallel to itself, so no scene point is seen by "
                        "both views");
      }
      on_whole_plane = true;
    } else {
      line_direction = cross.normalized();
      Eigen::Matrix3d a;
      a.row(0) = ray_plane_n.transpose();
      a.row(1) = n2.transpose();
      a.row(2) = line_direction.transpose();
      line_point = a.colPivHouseholderQr().solve(Eigen::Vector3d(ray_plane_offset, d2, 0.0));
      const double r2 = line_point.squaredNorm();
      if (r2 > options.max_depth * options.max_depth) {
        return Fail(world, StatusCode::kNoSolution,
                    std::string("family ") + family->name + ", motion " + WorldMotionName(options.motion) +
                        ": the planes of the rays of the two views meet in a line " +
                        std::to_string(std::sqrt(r2)) + " m from the camera, beyond max_depth; only its points are "
                        "seen by both views (try another seed, --motion=in_plane or a larger max_depth)");
      }
      line_s_min = std::sqrt(std::max(0.0, options.min_depth * options.min_depth - r2));
      line_s_max = std::sqrt(options.max_depth * options.max_depth - r2);
    }
  }
  auto draw_point = [&](Random* rng) -> Eigen::Vector3d {
    if (ray_plane && on_whole_plane) {
      const Eigen::Vector3d& u = ray_plane_u;
      const Eigen::Vector3d& v = ray_plane_v;
      const double phi = rng->Uniform(0.0, 2.0 * M_PI);
      const double r = rng->Uniform(options.min_depth, options.max_depth);
      return ray_plane_offset * ray_plane_n + r * (std::cos(phi) * u + std::sin(phi) * v);
    }
    if (ray_plane) {
      const double s = rng->Uniform(line_s_min, line_s_max);
      return line_point + RandomSign(rng) * s * line_direction;
    }
    if (options.planar_scene) {
      const double half = kPlaneHalfWidth * plane_d;
      const double a = rng->Uniform(-half, half), b = rng->Uniform(-half, half);
      return plane_d * plane_n + a * plane_u + b * plane_v;
    }
    const Eigen::Vector3d direction = rng->UnitVector3();
    return direction * rng->Uniform(options.min_depth, options.max_depth);
  };
  // A noisy version of `clean`, the ray through `point` (see WorldOptions::noise_rad).
  auto noisy = [&](const Ray& clean, const Eigen::Vector3d& point, Ray* out) -> bool {
    if (options.noise_rad <= 0.0) {
      *out = clean;
      return true;
    }
    const Eigen::Vector3d d = clean.direction.normalized();
    // Within the plane of a RayPlane camera: one axis only.
    const Eigen::Vector3d u = ray_plane ? Eigen::Vector3d(ray_plane_n.cross(d).normalized()) : d.unitOrthogonal();
    const Eigen::Vector3d v = d.cross(u);
    const double sigma = options.noise_rad * (point - clean.origin).norm();
    for (int k = 0; k < kNoiseRetries; ++k) {
      const double du = noise_rng.Normal(), dv = ray_plane ? 0.0 : noise_rng.Normal();
      if (camera->RayThrough(point + sigma * (du * u + dv * v), &clean, &noise_rng, out)) return true;
    }
    return false;
  };
  // A ray of view 2 through another scene point, clearly away from `point2`.
  auto outlier_ray = [&](const Eigen::Vector3d& point2, Ray* out) -> bool {
    for (int k = 0; k < kOutlierRetries; ++k) {
      const Eigen::Vector3d other2 = pose * draw_point(&outlier_rng);
      if (camera->RayThrough(other2, nullptr, &outlier_rng, out) &&
          AngleBetweenVectors(out->direction, point2 - out->origin) >= kMinOutlierAngleRad) {
        return true;
      }
    }
    return false;
  };

  const int n = options.num_correspondences;
  const int num_outliers = static_cast<int>(std::lround(options.outlier_ratio * n));
  std::vector<bool> outlier_mask(n, false);
  for (int i = 0; i < num_outliers; ++i) outlier_mask[i] = true;
  for (int i = n - 1; i > 0; --i) {
    const int j = static_cast<int>(outlier_rng.UniformInt(static_cast<uint64_t>(i) + 1));
    const bool tmp = outlier_mask[i];
    outlier_mask[i] = outlier_mask[j];
    outlier_mask[j] = tmp;
  }

  SyntheticWorld w;
  w.family = family;
  w.camera_class = family->camera_class;
  w.camera = camera;
  w.canonical_cam2_from_cam1 = pose;
  w.canonical_from_local = c;
  w.cam2_from_cam1 = local_from_canonical * pose * c;
  const bool with_pixels = camera->HasPixelModel() && !options.random_local_frames;
  double sum_squared_noise = 0.0;
  int num_noise_terms = 0;
  const long long max_attempts = static_cast<long long>(kAttemptsPerPoint) * (n + 10);
  long long attempts = 0;
  while (static_cast<int>(w.rays1.size()) < n) {
    if (++attempts > max_attempts) {
      return Fail(world, StatusCode::kNoSolution,
                  "could place only " + std::to_string(w.rays1.size()) + " of " + std::to_string(n) +
                      " correspondences in view of both views after " + std::to_string(max_attempts) +
                      " scene points (family " + family->name + ", motion " + WorldMotionName(options.motion) +
                      "): widen the field of view, reduce the rotation or translation, or change the depth range" +
                      (ray_plane && !on_whole_plane
                           ? std::string("; the rays lie in one plane, so both views see only the points of the "
                                         "line where their planes meet, and it is out of view (try another seed "
                                         "or --motion=in_plane)")
                           : std::string()));
    }
    const Eigen::Vector3d x1 = draw_point(&point_rng);
    const Eigen::Vector3d x2 = pose * x1;
    Ray clean1, clean2, ray1, ray2;
    if (!camera->RayThrough(x1, nullptr, &point_rng, &clean1) || !camera->RayThrough(x2, nullptr, &point_rng, &clean2)) {
      continue;
    }
    if (!noisy(clean1, x1, &ray1) || !noisy(clean2, x2, &ray2)) continue;
    const bool is_outlier = outlier_mask[w.rays1.size()];
    if (is_outlier && !outlier_ray(x2, &ray2)) continue;
    Eigen::Vector2d pixel1, pixel2;
    if (with_pixels && (!camera->Project(ray1, &pixel1) || !camera->Project(ray2, &pixel2))) continue;

    if (!is_outlier) {
      const double e1 = AngleBetweenVectors(ray1.direction, x1 - ray1.origin);
      const double e2 = AngleBetweenVectors(ray2.direction, x2 - ray2.origin);
      sum_squared_noise += e1 * e1 + e2 * e2;
      num_noise_terms += 2;
    }
    w.rays1.push_back(ray1.Transformed(local_from_canonical));
    w.rays2.push_back(ray2.Transformed(local_from_canonical));
    w.clean_rays1.push_back(clean1.Transformed(local_from_canonical));
    w.clean_rays2.push_back(clean2.Transformed(local_from_canonical));
    w.points1.push_back(local_from_canonical * x1);
    w.is_outlier.push_back(is_outlier);
    if (with_pixels) {
      w.pixels1.push_back(pixel1);
      w.pixels2.push_back(pixel2);
    }
  }
  w.rms_angular_noise_rad = num_noise_terms > 0 ? std::sqrt(sum_squared_noise / num_noise_terms) : 0.0;

  if (options.verify_class && n >= kMinRaysToVerify) {
    for (const auto& [rays, view] : {std::make_pair(&w.rays1, "view 1"), std::make_pair(&w.rays2, "view 2")}) {
      const Status s = VerifyClass(*rays, family->camera_class, view);
      if (!s.ok()) return Fail(world, s.code(), std::string("family ") + family->name + ": " + s.message());
    }
  }
  w.options = options;
  *world = std::move(w);
  return Status::Ok();
}

std::vector<std::string> UnobservableComponents(CameraClass camera_class, WorldMotion motion, double xslit_w) {
  switch (camera_class) {
    case CameraClass::kCentralFinite:
      if (motion == WorldMotion::kPureRotation) return {"translation_scale", "translation_direction"};
      return {"translation_scale"};
    case CameraClass::kCentralInfinite:
      return {"rotation_about_infinite_axis", "translation_transverse"};
    case CameraClass::kAxialFinite:
      if (motion == WorldMotion::kCoincidentAxes) return {"translation_along_axis"};
      return {};
    case CameraClass::kAxialInfinite:
      if (motion == WorldMotion::kSameInfiniteAxis || motion == WorldMotion::kPureTranslation) {
        return {"rotation_about_infinite_axis", "translation_transverse"};
      }
      return {};
    case CameraClass::kXSlitFiniteInfinite:
      if (xslit_w == 0.0) return {"rotation_twofold"};
      return {};
    case CameraClass::kXSlitFiniteFinite:
    case CameraClass::kNonCentral:
      return {};
  }
  return {};
}

}  // namespace ncsfm
