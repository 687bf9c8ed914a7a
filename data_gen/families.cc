#include "data_gen/families.h"

#include <cmath>
#include <utility>

#include <Eigen/Geometry>

#include <glog/logging.h>

#include "data_gen/epi_camera.h"
#include "data_gen/model_camera.h"
#include "data_gen/model_families.h"
#include "data_gen/number_text.h"
#include "data_gen/spherical_mirror.h"
#include "ncsfm/camera/fisheye.h"
#include "ncsfm/camera/pinhole.h"
#include "ncsfm/camera/rig.h"
#include "ncsfm/testing/synthetic_scene.h"

namespace ncsfm {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// ---- Family parameters.

constexpr double kPinholeViewAngleDeg = 60.0;
constexpr double kStereoBarSpacing = 0.3;        // m, between neighbouring centres, +-20%
constexpr double kRigCentreStddev = 0.3;         // m, per axis
constexpr double kRigMaxTiltRad = 20.0 * kDegToRad;
constexpr double kRigViewAngleDeg = 50.0;
constexpr double kRingRadius = 0.3;              // m, divergent rig
constexpr double kDivergentViewAngleFraction = 0.9;  // of the non-overlap limit 180 / N degrees
constexpr double kEyeBodyRadius = 0.05;          // m
constexpr double kRandomRaysRadius = 0.5;        // m
constexpr int kMaxCameras = 64;
// Camera-model families (camera/ models, with camera files and pixel matches).
constexpr double kFisheyeFocalFraction = 0.5;    // fisheye focal length = 0.5 focal_px (px per rad)
constexpr double kFisheyeHalfSideRad = 1.7;      // image half-side = f * 1.7 rad: 97 deg along the axes
constexpr double kFisheyeMaxK1 = 0.02;           // k1 in [0, 0.02], k2 in [0, 0.002]: theta_d monotone
constexpr double kFisheyeMaxK2 = 0.002;
constexpr int kGridSpacingPx = 16;               // fisheye image side: a multiple of this, plus 1
constexpr double kPinholeRigMaxK1 = 0.02;        // pinhole_rig: radial distortion k1 in [-0.02, 0.02]
constexpr double kPinholeRigViewAngleDeg = 45.0; // half-angle along the image axes

std::string FamilyPrefix(const char* name) { return std::string("family ") + name + ": "; }

void NoDefaults(WorldOptions* /*options*/) {}
bool NoCheck(const WorldOptions& /*options*/, std::string* /*error*/) { return true; }

bool CheckViewAngle(const char* family, const WorldOptions& o, double max_deg, std::string* error) {
  if (!(o.max_view_angle_deg > 0.0 && o.max_view_angle_deg <= max_deg)) {
    *error = FamilyPrefix(family) + "max_view_angle_deg must be in (0, " + internal::ShortestDouble(max_deg) + "], got " +
             internal::ShortestDouble(o.max_view_angle_deg);
    return false;
  }
  return true;
}

bool CheckNumCameras(const char* family, const WorldOptions& o, int min, const char* why, std::string* error) {
  if (o.num_cameras < min || o.num_cameras > kMaxCameras) {
    *error = FamilyPrefix(family) + "num_cameras must be in [" + std::to_string(min) + ", " +
             std::to_string(kMaxCameras) + "] (" + why + "), got " + std::to_string(o.num_cameras);
    return false;
  }
  return true;
}

// frame_from_pinhole for a pinhole looking along `axis` (unit), with its y axis as close to `up` as
// possible (any perpendicular if up is parallel to axis).
Eigen::Matrix3d LookingAlong(const Eigen::Vector3d& axis, const Eigen::Vector3d& up) {
  constexpr double kParallel = 1e-9;
  Eigen::Vector3d y = up - up.dot(axis) * axis;
  if (y.norm() < kParallel) y = axis.unitOrthogonal();
  y.normalize();
  Eigen::Matrix3d r;
  r.col(0) = y.cross(axis);
  r.col(1) = y;
  r.col(2) = axis;
  return r;
}

// A bound on the distance of the scene points of both views from the camera frame's origin:
// points are within 1.5 max_depth of it (planar patches included), and the motion moves them by at
// most max_translation. Cameras whose rays may start anywhere (on a slit, say) keep their origins
// within it.
double SceneRadius(const WorldOptions& o) { return 1.5 * o.max_depth + o.max_translation; }

// ---- pinhole
std::unique_ptr<WorldCamera> MakePinhole(const WorldOptions& o, Random* /*rng*/) {
  PinholeElement e;
  e.max_view_angle_rad = o.max_view_angle_deg * kDegToRad;
  return std::make_unique<PinholeSetCamera>(CameraClass::kCentralFinite, std::vector<PinholeElement>{e}, o.focal_px);
}

// ---- orthographic
std::unique_ptr<WorldCamera> MakeOrthographic(const WorldOptions& o, Random* /*rng*/) {
  // Behind every scene point of both views.
  return std::make_unique<OrthographicCamera>(-(SceneRadius(o) + 1.0));
}

// ---- stereo_bar
std::unique_ptr<WorldCamera> MakeStereoBar(const WorldOptions& o, Random* rng) {
  std::vector<PinholeElement> elements(o.num_cameras);
  double z = 0.0, sum = 0.0;
  for (int k = 0; k < o.num_cameras; ++k) {
    if (k > 0) z += kStereoBarSpacing * rng->Uniform(0.8, 1.2);
    elements[k].centre = Eigen::Vector3d(0.0, 0.0, z);
    sum += z;
  }
  for (PinholeElement& e : elements) {
    e.centre.z() -= sum / o.num_cameras;
    e.frame_from_pinhole = LookingAlong(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
    e.max_view_angle_rad = o.max_view_angle_deg * kDegToRad;
  }
  return std::make_unique<PinholeSetCamera>(CameraClass::kAxialFinite, std::move(elements));
}

// ---- rig (overlapping fields of view)
std::unique_ptr<WorldCamera> MakeRig(const WorldOptions& o, Random* rng) {
  std::vector<PinholeElement> elements(o.num_cameras);
  for (PinholeElement& e : elements) {
    e.centre = rng->NormalVector3(kRigCentreStddev);
    const Eigen::Vector3d axis = rng->RandomRotation(kRigMaxTiltRad) * Eigen::Vector3d::UnitZ();
    e.frame_from_pinhole = LookingAlong(axis, Eigen::Vector3d::UnitY());
    e.max_view_angle_rad = o.max_view_angle_deg * kDegToRad;
  }
  return std::make_unique<PinholeSetCamera>(CameraClass::kNonCentral, std::move(elements));
}

// ---- rig_divergent (non-overlapping fields of view on a ring, looking outwards)
void DivergentDefaults(WorldOptions* o) {
  if (o->num_cameras == 0) o->num_cameras = 4;
  if (o->max_view_angle_deg == 0.0) o->max_view_angle_deg = kDivergentViewAngleFraction * 180.0 / o->num_cameras;
}
bool CheckDivergent(const WorldOptions& o, std::string* error) {
  if (!CheckNumCameras("rig_divergent", o, 3, "2 centres make an axial camera", error)) return false;
  // A cone whose apex lies on its axis, 0.3 m out from the origin, is contained in the cone of the
  // same axis and half-angle from the origin; those about horizontal axes 360/N degrees apart are
  // disjoint iff alpha < 180/N.
  if (!(o.max_view_angle_deg < 180.0 / o.num_cameras) || !(o.max_view_angle_deg > 0.0)) {
    *error = "family rig_divergent: max_view_angle_deg must be in (0, 180/num_cameras) = (0, " +
             internal::ShortestDouble(180.0 / o.num_cameras) + ") so that the fields of view do not overlap, got " +
             internal::ShortestDouble(o.max_view_angle_deg);
    return false;
  }
  return true;
}
std::unique_ptr<WorldCamera> MakeDivergentRig(const WorldOptions& o, Random* /*rng*/) {
  std::vector<PinholeElement> elements(o.num_cameras);
  for (int k = 0; k < o.num_cameras; ++k) {
    const double azimuth = 2.0 * M_PI * k / o.num_cameras;
    const Eigen::Vector3d axis(std::cos(azimuth), std::sin(azimuth), 0.0);
    elements[k].centre = kRingRadius * axis;
    elements[k].frame_from_pinhole = LookingAlong(axis, Eigen::Vector3d::UnitZ());
    elements[k].max_view_angle_rad = o.max_view_angle_deg * kDegToRad;
  }
  return std::make_unique<PinholeSetCamera>(CameraClass::kNonCentral, std::move(elements));
}

// ---- spherical_mirror
std::unique_ptr<WorldCamera> MakeSphericalMirror(const WorldOptions& /*o*/, Random* rng) {
  SphereMirror mirror;
  mirror.radius = rng->Uniform(0.15, 0.3);
  const double distance = rng->Uniform(0.6, 1.0);
  return std::make_unique<SphericalMirrorCamera>(CameraClass::kAxialFinite, Eigen::Vector3d(0.0, 0.0, -distance),
                                                 std::vector<SphereMirror>{mirror}, kEyeBodyRadius,
                                                 Eigen::Vector3d::UnitX());
}

// ---- two_sphere_mirrors
std::unique_ptr<WorldCamera> MakeTwoSphereMirrors(const WorldOptions& /*o*/, Random* rng) {
  std::vector<SphereMirror> mirrors(2);
  for (int k = 0; k < 2; ++k) {
    const double side = k == 0 ? -1.0 : 1.0;
    // |x| >= 0.3 and radius <= 0.25: the spheres are >= 0.1 m apart; z >= 0.8: the eye is outside.
    // One draw per statement (z, y, x: the order the data were first generated in).
    const double z = rng->Uniform(0.8, 1.2);
    const double y = rng->Uniform(-0.05, 0.05);
    const double x = side * rng->Uniform(0.3, 0.45);
    mirrors[k].centre = Eigen::Vector3d(x, y, z);
    mirrors[k].radius = rng->Uniform(0.15, 0.25);
  }
  return std::make_unique<SphericalMirrorCamera>(CameraClass::kNonCentral, Eigen::Vector3d::Zero(), std::move(mirrors),
                                                 kEyeBodyRadius, Eigen::Vector3d::UnitY());
}

// ---- Families built on testing/synthetic_scene.h's SyntheticCamera.

std::unique_ptr<WorldCamera> MakeAxialInfinite(const WorldOptions& o, Random* /*rng*/) {
  SyntheticCamera camera;
  camera.camera_class = CameraClass::kAxialInfinite;
  return std::make_unique<SyntheticCameraAdapter>(camera, 0.0, SceneRadius(o));
}

std::unique_ptr<WorldCamera> MakeXSlit(const WorldOptions& o, Random* rng) {
  SyntheticCamera camera;
  camera.camera_class = CameraClass::kXSlitFiniteFinite;
  camera.xslit_y = rng->Uniform(0.5, 1.5);
  // Second slit at 0.4 .. pi - 0.4 rad from the first, either handedness.
  const double magnitude = rng->Uniform(0.4, M_PI - 0.4);
  const double angle = magnitude * (rng->Uniform() < 0.5 ? 1.0 : -1.0);
  camera.second_slit_direction = Eigen::Vector3d(std::sin(angle), 0.0, std::cos(angle));
  return std::make_unique<SyntheticCameraAdapter>(camera, camera.W(), SceneRadius(o));
}

std::unique_ptr<WorldCamera> MakePushbroom(const WorldOptions& o, Random* rng) {
  SyntheticCamera camera;
  camera.camera_class = CameraClass::kXSlitFiniteInfinite;
  // Oblique planes: theta at 0.2 .. pi/2 - 0.4 rad from pi/2 (|W| = |cot theta| in [0.2, 2.4]).
  const double magnitude = rng->Uniform(0.2, M_PI / 2 - 0.4);
  const double off = magnitude * (rng->Uniform() < 0.5 ? 1.0 : -1.0);
  camera.pushbroom_theta = M_PI / 2 + off;
  return std::make_unique<SyntheticCameraAdapter>(camera, -std::abs(camera.W()), SceneRadius(o));
}

std::unique_ptr<WorldCamera> MakePerpendicularPushbroom(const WorldOptions& o, Random* /*rng*/) {
  SyntheticCamera camera;
  camera.camera_class = CameraClass::kXSlitFiniteInfinite;
  camera.pushbroom_theta = M_PI / 2;  // planes perpendicular to the finite slit: W = 0
  return std::make_unique<SyntheticCameraAdapter>(camera, 0.0, SceneRadius(o));
}

std::unique_ptr<WorldCamera> MakeRandomRays(const WorldOptions& o, Random* /*rng*/) {
  SyntheticCamera camera;
  camera.camera_class = CameraClass::kNonCentral;
  camera.rig_radius = kRandomRaysRadius;
  return std::make_unique<SyntheticCameraAdapter>(camera, 0.0, SceneRadius(o));
}

// ---- Camera-model families: the rays are a camera/ model's rays of pixels (data_gen/model_camera.h).

std::unique_ptr<WorldCamera> ModelCamera(std::shared_ptr<const CameraModel> model,
                                         std::optional<Eigen::Vector3d> preferred_view_direction) {
  std::string error;
  std::unique_ptr<ModelWorldCamera> camera =
      ModelWorldCamera::Create(std::move(model), {}, preferred_view_direction, &error);
  CHECK(camera != nullptr) << error;
  return camera;
}

// Equidistant-like Kannala-Brandt fisheye, square image, principal point at the centre.
FisheyeParams DrawFisheye(const WorldOptions& o, Random* rng) {
  FisheyeParams p;
  p.fx = p.fy = kFisheyeFocalFraction * o.focal_px;
  // Odd side with (side - 1) a multiple of the grid spacing, so a node grid covers the image exactly.
  const int cells = static_cast<int>(std::ceil(2.0 * p.fx * kFisheyeHalfSideRad / kGridSpacingPx));
  p.width = p.height = cells * kGridSpacingPx + 1;
  p.cx = p.cy = 0.5 * (p.width - 1);
  p.k1 = rng->Uniform(0.0, kFisheyeMaxK1);
  p.k2 = rng->Uniform(0.0, kFisheyeMaxK2);
  return p;
}

std::unique_ptr<FisheyeModel> CreateFisheye(const FisheyeParams& p) {
  std::string error;
  std::unique_ptr<FisheyeModel> fisheye = FisheyeModel::Create(p, &error);
  CHECK(fisheye != nullptr) << error;
  return fisheye;
}

std::unique_ptr<WorldCamera> MakeFisheye(const WorldOptions& o, Random* rng) {
  return ModelCamera(CreateFisheye(DrawFisheye(o, rng)), Eigen::Vector3d::UnitZ());
}

// The rig family's layout as a camera/ rig of pinhole models with small radial distortion; each
// image is square, its half-side subtending max_view_angle_deg at the focal length focal_px.
std::unique_ptr<WorldCamera> MakePinholeRig(const WorldOptions& o, Random* rng) {
  std::vector<std::unique_ptr<CameraModel>> cameras;
  std::vector<Rigid3d> cams_from_rig;
  Eigen::Vector3d axes_sum = Eigen::Vector3d::Zero();
  std::string error;
  for (int k = 0; k < o.num_cameras; ++k) {
    const Eigen::Vector3d centre = rng->NormalVector3(kRigCentreStddev);
    const Eigen::Vector3d axis = rng->RandomRotation(kRigMaxTiltRad) * Eigen::Vector3d::UnitZ();
    const Eigen::Matrix3d rig_from_cam = LookingAlong(axis, Eigen::Vector3d::UnitY());
    axes_sum += axis;
    PinholeParams p;
    p.fx = p.fy = o.focal_px;
    p.width = p.height = 2 * static_cast<int>(std::ceil(o.focal_px * std::tan(o.max_view_angle_deg * kDegToRad)));
    p.cx = p.cy = 0.5 * (p.width - 1);
    p.k1 = rng->Uniform(-kPinholeRigMaxK1, kPinholeRigMaxK1);
    std::unique_ptr<PinholeModel> pinhole = PinholeModel::Create(p, &error);
    CHECK(pinhole != nullptr) << error;
    cameras.push_back(std::move(pinhole));
    cams_from_rig.push_back(Rigid3d(rig_from_cam.transpose(), -rig_from_cam.transpose() * centre));
  }
  std::shared_ptr<const CameraModel> rig =
      RigModel::Create(std::move(cameras), cams_from_rig, RigClassOptions(), &error);
  CHECK(rig != nullptr) << error;
  return ModelCamera(std::move(rig), axes_sum.normalized());
}

// ---- GLCs and generic grids (data_gen/model_families.h).
template <GlcType kType>
std::unique_ptr<WorldCamera> MakeGlc(const WorldOptions& /*o*/, Random* rng) {
  return MakeGlcCamera(kType, rng);
}
// ---- glc_epi (data_gen/epi_camera.h): no Sturm class.
bool CheckEpi(const WorldOptions& o, std::string* error) {
  if (o.planar_scene) {
    *error = "family glc_epi: planar does not apply (the scene of an EPI camera is already in the plane of its "
             "rays)";
    return false;
  }
  return true;
}
std::unique_ptr<WorldCamera> MakeEpi(const WorldOptions& /*o*/, Random* rng) { return EpiGlcCamera::Draw(rng); }

template <GridCameraKind kKind>
std::unique_ptr<WorldCamera> MakeGrid(const WorldOptions& /*o*/, Random* rng) {
  return MakeGridCamera(kKind, rng);
}

std::vector<WorldFamily> BuildFamilies() {
  return {
      {"pinhole", CameraClass::kCentralFinite,
       "one pinhole at the origin looking along +z, circular field of view (default half-angle 60 deg); "
       "pixel model x = f X/Z, y = f Y/Z (focal_px)",
       false, true, true,
       [](WorldOptions* o) { if (o->max_view_angle_deg == 0.0) o->max_view_angle_deg = kPinholeViewAngleDeg; },
       [](const WorldOptions& o, std::string* e) { return CheckViewAngle("pinhole", o, 89.0, e); }, MakePinhole},
      {"orthographic", CameraClass::kCentralInfinite,
       "telecentric camera: rays along +z from an image plane behind the whole scene", false, false, false,
       NoDefaults, NoCheck, MakeOrthographic},
      {"stereo_bar", CameraClass::kAxialFinite,
       "num_cameras (default 2) pinholes with collinear centres on the z axis, 0.3 m +-20% apart, all looking "
       "along +x (default half-angle 60 deg)",
       true, true, false,
       [](WorldOptions* o) {
         if (o->num_cameras == 0) o->num_cameras = 2;
         if (o->max_view_angle_deg == 0.0) o->max_view_angle_deg = kPinholeViewAngleDeg;
       },
       [](const WorldOptions& o, std::string* e) {
         return CheckNumCameras("stereo_bar", o, 2, "one pinhole is central", e) &&
                CheckViewAngle("stereo_bar", o, 180.0, e);
       },
       MakeStereoBar},
      {"spherical_mirror", CameraClass::kAxialFinite,
       "pinhole at (0, 0, -d), d in [0.6, 1] m, looking at a convex spherical mirror of radius [0.15, 0.3] m "
       "centred at the origin; exact reflection, axis = z",
       false, false, false, NoDefaults, NoCheck, MakeSphericalMirror},
      {"axial_infinite", CameraClass::kAxialInfinite,
       "rays perpendicular to e1 (they meet the line at infinity (0, e1)), any position", false, false, false,
       NoDefaults, NoCheck, MakeAxialInfinite},
      {"xslit", CameraClass::kXSlitFiniteFinite,
       "crossed-slit camera: slit A = z axis, slit B through (0, Y, 0), Y in [0.5, 1.5] m, at 0.4 to pi - 0.4 "
       "rad from A",
       false, false, false, NoDefaults, NoCheck, MakeXSlit},
      {"pushbroom", CameraClass::kXSlitFiniteInfinite,
       "oblique pushbroom: rays meet the z axis and lie in planes at 0.2 to 1.17 rad from perpendicular to it "
       "(W != 0)",
       false, false, false, NoDefaults, NoCheck, MakePushbroom},
      {"pushbroom_perpendicular", CameraClass::kXSlitFiniteInfinite,
       "classic pushbroom: rays meet the z axis in planes perpendicular to it (W = 0: twofold pose ambiguity)",
       false, false, false, NoDefaults, NoCheck, MakePerpendicularPushbroom},
      {"rig", CameraClass::kNonCentral,
       "num_cameras (default 4) pinholes with centres N(0, 0.3^2) m, looking along +z tilted by up to 20 deg, "
       "overlapping fields of view (default half-angle 50 deg)",
       true, true, false,
       [](WorldOptions* o) {
         if (o->num_cameras == 0) o->num_cameras = 4;
         if (o->max_view_angle_deg == 0.0) o->max_view_angle_deg = kRigViewAngleDeg;
       },
       [](const WorldOptions& o, std::string* e) {
         return CheckNumCameras("rig", o, 3, "2 centres make an axial camera", e) &&
                CheckViewAngle("rig", o, 180.0, e);
       },
       MakeRig},
      {"rig_divergent", CameraClass::kNonCentral,
       "num_cameras (default 4) pinholes on a ring of radius 0.3 m looking outwards, non-overlapping fields of "
       "view (default half-angle 0.9 * 180/num_cameras deg): correspondences come from the camera pairs that "
       "see the same point",
       true, true, false, DivergentDefaults, CheckDivergent, MakeDivergentRig},
      {"random_rays", CameraClass::kNonCentral,
       "generic non-central rays: a fresh origin per ray, uniform in a ball of radius 0.5 m", false, false, false,
       NoDefaults, NoCheck, MakeRandomRays},
      {"two_sphere_mirrors", CameraClass::kNonCentral,
       "one pinhole at the origin and two convex spherical mirrors in front of it (catadioptric stereo): two "
       "different axes, so no line meets all rays",
       false, false, false, NoDefaults, NoCheck, MakeTwoSphereMirrors},
      {"fisheye", CameraClass::kCentralFinite,
       "Kannala-Brandt fisheye at the origin looking along +z (camera/fisheye.h): f = focal_px / 2, square image "
       "of half-side f * 1.7 rad, k1 in [0, 0.02], k2 in [0, 0.002]; camera file and pixel matches",
       false, false, true, NoDefaults, NoCheck, MakeFisheye},
      {"pinhole_rig", CameraClass::kNonCentral,
       "the rig family's layout as a camera/ rig of num_cameras (default 4) distorted pinholes (f = focal_px, "
       "k1 in [-0.02, 0.02], square images of half-angle max_view_angle_deg, default 45); camera file and "
       "pixel matches (the images stacked vertically)",
       true, true, true,
       [](WorldOptions* o) {
         if (o->num_cameras == 0) o->num_cameras = 4;
         if (o->max_view_angle_deg == 0.0) o->max_view_angle_deg = kPinholeRigViewAngleDeg;
       },
       [](const WorldOptions& o, std::string* e) {
         return CheckNumCameras("pinhole_rig", o, 3, "2 centres make an axial camera", e) &&
                CheckViewAngle("pinhole_rig", o, 75.0, e);
       },
       MakePinholeRig},
      {"glc_pinhole", CameraClass::kCentralFinite,
       "General Linear Camera (Yu-McMillan), pinhole type: the 2PP map (s,t) = (I + mu I)(u,v) + c, centre at depth "
       "-1/mu, mu in [0.7, 1.5]; 640x480 GLC pixel model",
       false, false, true, NoDefaults, NoCheck, MakeGlc<GlcType::kPinhole>},
      {"glc_orthographic", CameraClass::kCentralInfinite,
       "GLC, orthographic type: parallel rays from an 18 x 13.5 m uv rectangle; GLC pixel model", false, false, true,
       NoDefaults, NoCheck, MakeGlc<GlcType::kOrthographic>},
      {"glc_pencil", CameraClass::kAxialFinite,
       "GLC, pencil type: J a Jordan block, every ray meets one (double) line; GLC pixel model", false, false, true,
       NoDefaults, NoCheck, MakeGlc<GlcType::kPencil>},
      {"glc_twisted_orthographic", CameraClass::kAxialInfinite,
       "GLC, twisted orthographic type: J nilpotent, directions in one plane, no finite line; GLC pixel model",
       false, false, true, NoDefaults, NoCheck, MakeGlc<GlcType::kTwistedOrthographic>},
      {"glc_xslit", CameraClass::kXSlitFiniteFinite,
       "GLC, XSlit type: J with two real eigenvalues, two slits at depths -1/mu_k; GLC pixel model", false, false,
       true, NoDefaults, NoCheck, MakeGlc<GlcType::kXSlit>},
      {"glc_pushbroom", CameraClass::kXSlitFiniteInfinite,
       "GLC, pushbroom type: J = diag(0, mu), one slit plus directions in one plane (oblique, |W| in [0.3, 0.8]); "
       "GLC pixel model",
       false, false, true, NoDefaults, NoCheck, MakeGlc<GlcType::kPushbroom>},
      {"glc_bilinear", CameraClass::kNonCentral,
       "GLC, bilinear type: J with complex eigenvalues, no real line meets all rays (non-central only nominally: "
       "a linear congruence); GLC pixel model",
       false, false, true, NoDefaults, NoCheck, MakeGlc<GlcType::kBilinear>},
      {"glc_epi", std::nullopt,
       "GLC, EPI type: every ray in one plane (+-60 deg within it, origins spread 0.3-0.6 m along it); NO Sturm "
       "class, so the relative pose is NOT estimable and the truth file says so; scene points where both views "
       "see them: the whole plane with --motion=in_plane, else the line where the two views' planes meet (out of "
       "view for about 1 seed in 3 of the generic motion: no scene); GLC pixel model, and a glc camera file that "
       "ncsfm refuses as degenerate",
       false, false, true, NoDefaults, CheckEpi, MakeEpi},
      {"generic_grid_fisheye", CameraClass::kCentralFinite,
       "generic per-pixel camera: a 40x40-node ray grid calibrated from a Kannala-Brandt fisheye (half-width 80-100 "
       "deg), interpolated in its class; grid pixel model",
       false, false, true, NoDefaults, NoCheck, MakeGrid<GridCameraKind::kFisheye>},
      {"generic_grid_axial", CameraClass::kAxialFinite,
       "generic per-pixel camera: ray grid of a fisheye whose entrance pupil moves along the axis by 0.05-0.15 m "
       "theta^2 (non-single-viewpoint lens); grid pixel model",
       false, false, true, NoDefaults, NoCheck, MakeGrid<GridCameraKind::kAxial>},
      {"generic_grid_noncentral", CameraClass::kNonCentral,
       "generic per-pixel camera: ray grid of a fisheye with an axial plus a tangential pupil shift (rays miss the "
       "axis); grid pixel model",
       false, false, true, NoDefaults, NoCheck, MakeGrid<GridCameraKind::kNonCentral>},
  };
}

}  // namespace

const std::vector<WorldFamily>& WorldFamilies() {
  static const std::vector<WorldFamily>* const families = new std::vector<WorldFamily>(BuildFamilies());
  return *families;
}

const WorldFamily* FindWorldFamily(const std::string& name) {
  for (const WorldFamily& f : WorldFamilies()) {
    if (name == f.name) return &f;
  }
  return nullptr;
}

bool MotionAppliesTo(WorldMotion motion, std::optional<CameraClass> camera_class) {
  switch (motion) {
    case WorldMotion::kCoincidentAxes: return camera_class == CameraClass::kAxialFinite;
    case WorldMotion::kSameInfiniteAxis: return camera_class == CameraClass::kAxialInfinite;
    case WorldMotion::kInPlane: return !camera_class.has_value();
    case WorldMotion::kPureTranslation: return camera_class.has_value();
    case WorldMotion::kGeneric:
    case WorldMotion::kPureRotation: return true;
  }
  return false;
}

const char* WorldClassName(std::optional<CameraClass> camera_class) {
  return camera_class.has_value() ? CameraClassName(*camera_class) : "none";
}

}  // namespace ncsfm
