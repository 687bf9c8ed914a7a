#include "bench/runner/families.h"

#include <cmath>
#include <cstdio>

#include "data_gen/synthetic_world.h"
#include "ncsfm/classify/canonical_frame.h"
#include "ncsfm/testing/synthetic_scene.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace bench {
namespace {

struct FamilyInfo {
  Family family;
  const char* name;
  CameraClass camera_class;
  const char* world_family = nullptr;  // data_gen family (data_gen/families.h), or a SyntheticCamera
};

constexpr FamilyInfo kFamilies[] = {
    {Family::kRig, "rig", CameraClass::kNonCentral},
    {Family::kRandomRays, "random-rays", CameraClass::kNonCentral},
    {Family::kStereoBar, "stereo-bar", CameraClass::kAxialFinite},
    {Family::kAxialInfinite, "axial-infinite", CameraClass::kAxialInfinite},
    {Family::kXSlit, "x-slit", CameraClass::kXSlitFiniteFinite},
    {Family::kPushbroom, "pushbroom", CameraClass::kXSlitFiniteInfinite},
    {Family::kPushbroomPerpendicular, "pushbroom-perp", CameraClass::kXSlitFiniteInfinite},
    {Family::kPinhole, "pinhole", CameraClass::kCentralFinite},
    {Family::kOrthographic, "orthographic", CameraClass::kCentralInfinite},
    {Family::kGlcPinhole, "glc-pinhole", CameraClass::kCentralFinite, "glc_pinhole"},
    {Family::kGlcXSlit, "glc-xslit", CameraClass::kXSlitFiniteFinite, "glc_xslit"},
    {Family::kGlcPushbroom, "glc-pushbroom", CameraClass::kXSlitFiniteInfinite, "glc_pushbroom"},
    {Family::kGlcPencil, "glc-pencil", CameraClass::kAxialFinite, "glc_pencil"},
    {Family::kGlcTwistedOrthographic, "glc-twisted-ortho", CameraClass::kAxialInfinite, "glc_twisted_orthographic"},
    {Family::kGridFisheye, "grid-fisheye", CameraClass::kCentralFinite, "generic_grid_fisheye"},
    {Family::kGridAxial, "grid-axial", CameraClass::kAxialFinite, "generic_grid_axial"},
    {Family::kGridNonCentral, "grid-noncentral", CameraClass::kNonCentral, "generic_grid_noncentral"},
    {Family::kPlanarStereo, "planar-stereo", CameraClass::kAxialFinite},
};

const FamilyInfo& Info(Family family) {
  for (const FamilyInfo& info : kFamilies) {
    if (info.family == family) return info;
  }
  return kFamilies[0];
}

uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

uint64_t Fnv1a(const std::string& s) {
  uint64_t h = 0xCBF29CE484222325ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001B3ULL;
  }
  return h;
}

SyntheticCamera MakeCamera(Family family, Random* rng) {
  SyntheticCamera camera;
  switch (family) {
    case Family::kRig:
      return SyntheticCamera::Random(CameraClass::kNonCentral, rng);
    case Family::kRandomRays:
      camera = SyntheticCamera::Random(CameraClass::kNonCentral, rng);
      camera.rig_centres.clear();
      return camera;
    case Family::kStereoBar:
    case Family::kPlanarStereo: {
      // Two central cameras on the z axis: an axial camera whose axis is the baseline.
      camera = SyntheticCamera::Random(CameraClass::kAxialFinite, rng);
      const double h = camera.axis_half_length;
      camera.camera_class = CameraClass::kNonCentral;
      camera.rig_centres = {Eigen::Vector3d(0, 0, -h), Eigen::Vector3d(0, 0, h)};
      return camera;
    }
    case Family::kPushbroomPerpendicular:
      camera = SyntheticCamera::Random(CameraClass::kXSlitFiniteInfinite, rng);
      camera.pushbroom_theta = 0.5 * M_PI;
      return camera;
    default:
      return SyntheticCamera::Random(Info(family).camera_class, rng);
  }
}

// The calibrated class geometry in the local frame, turned into the library's canonical frame.
bool MakeFrame(Family family, const SyntheticCamera& camera, const Rigid3d& canonical_from_local,
               CanonicalFrame* frame) {
  const Rigid3d local_from_canonical = canonical_from_local.Inverse();
  const Eigen::Matrix3d& r_lc = local_from_canonical.rotation;
  const PluckerLine z_axis = PluckerLine::FromPointAndDirection(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ())
                                 .Transformed(local_from_canonical);
  switch (Info(family).camera_class) {
    case CameraClass::kNonCentral:
      *frame = CanonicalFrameNonCentral();
      return true;
    case CameraClass::kAxialFinite:
      return CanonicalFrameAxialFinite(z_axis, frame);
    case CameraClass::kAxialInfinite:
      return CanonicalFrameAxialInfinite(r_lc * Eigen::Vector3d::UnitX(), frame);
    case CameraClass::kXSlitFiniteFinite: {
      const PluckerLine slit_b =
          PluckerLine::FromPointAndDirection(Eigen::Vector3d(0, camera.xslit_y, 0), camera.second_slit_direction)
              .Transformed(local_from_canonical);
      return CanonicalFrameXSlit(z_axis, slit_b, frame);
    }
    case CameraClass::kXSlitFiniteInfinite: {
      const Eigen::Vector3d n(0.0, std::cos(camera.pushbroom_theta), std::sin(camera.pushbroom_theta));
      return CanonicalFrameXSlitInfinite(z_axis, r_lc * n, frame);
    }
    case CameraClass::kCentralFinite:
      return CanonicalFrameCentralFinite(local_from_canonical.translation, frame);
    case CameraClass::kCentralInfinite:
      return CanonicalFrameCentralInfinite(r_lc * Eigen::Vector3d::UnitZ(), frame);
  }
  return false;
}

// The canonical frame of a class from its canonical-frame geometry (canonical_frame.h) moved into the local
// frame: C = canonical_from_local, x-slit parameters W, Y.
bool FrameFromCanonical(CameraClass camera_class, const Rigid3d& canonical_from_local, double w, double y,
                        CanonicalFrame* frame) {
  const Rigid3d local_from_canonical = canonical_from_local.Inverse();
  const Eigen::Matrix3d& r_lc = local_from_canonical.rotation;
  const PluckerLine z_axis = PluckerLine::FromPointAndDirection(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ())
                                 .Transformed(local_from_canonical);
  switch (camera_class) {
    case CameraClass::kNonCentral:
      *frame = CanonicalFrameNonCentral();
      return true;
    case CameraClass::kAxialFinite:
      return CanonicalFrameAxialFinite(z_axis, frame);
    case CameraClass::kAxialInfinite:
      return CanonicalFrameAxialInfinite(r_lc * Eigen::Vector3d::UnitX(), frame);
    case CameraClass::kXSlitFiniteFinite: {
      // Slit B through (0, Y, 0) along (X, 0, Z) with W = YZ/X: (Y, 0, W).
      const PluckerLine slit_b = PluckerLine::FromPointAndDirection(Eigen::Vector3d(0, y, 0), Eigen::Vector3d(y, 0, w))
                                     .Transformed(local_from_canonical);
      return CanonicalFrameXSlit(z_axis, slit_b, frame);
    }
    case CameraClass::kXSlitFiniteInfinite:
      // Infinite slit (0, n) with n_c = (0, -W, 1): W = -n_c2 / n_c3.
      return CanonicalFrameXSlitInfinite(z_axis, r_lc * Eigen::Vector3d(0.0, -w, 1.0).normalized(), frame);
    case CameraClass::kCentralFinite:
      return CanonicalFrameCentralFinite(local_from_canonical.translation, frame);
    case CameraClass::kCentralInfinite:
      return CanonicalFrameCentralInfinite(r_lc * Eigen::Vector3d::UnitZ(), frame);
  }
  return false;
}

// A trial of a data_gen family: GenerateWorld with the cell's parameters, seeded by the trial seed.
bool MakeWorldTrial(const FamilyInfo& info, const SceneParameters& parameters, uint64_t seed, Trial* trial,
                    std::string* error) {
  WorldOptions options;
  options.family = info.world_family;
  options.num_correspondences = parameters.num_correspondences;
  options.noise_rad = parameters.noise_px / parameters.focal_px;
  options.outlier_ratio = parameters.outlier_ratio;
  options.min_rotation_deg = parameters.min_rotation_rad * 180.0 / M_PI;
  options.max_rotation_deg = parameters.max_rotation_rad * 180.0 / M_PI;
  options.min_translation = parameters.min_translation;
  options.max_translation = parameters.max_translation;
  options.random_local_frames = parameters.random_local_frames;
  options.focal_px = parameters.focal_px;
  // The data_gen tests check every family's class; a benchmark cell must not fail on a rare seed.
  options.verify_class = false;
  options.seed = SplitMix64(seed);
  SyntheticWorld world;
  const Status status = GenerateWorld(options, &world);
  if (!status.ok()) {
    *error = std::string("family ") + info.name + ": " + status.ToString();
    return false;
  }
  *trial = Trial();
  trial->family = info.family;
  trial->problem.rays1 = world.rays1;
  trial->problem.rays2 = world.rays2;
  trial->problem.camera_class = info.camera_class;
  if (world.camera_class != info.camera_class ||
      !FrameFromCanonical(info.camera_class, world.canonical_from_local, world.camera->xslit_w(),
                          world.camera->xslit_y(), &trial->problem.frame)) {
    *error = std::string("cannot build the canonical frame of family ") + info.name;
    return false;
  }
  trial->cam2_from_cam1 = world.cam2_from_cam1;
  trial->canonical_from_local = world.canonical_from_local;
  trial->points1 = world.points1;
  trial->is_outlier = world.is_outlier;
  trial->noise_rad = options.noise_rad;
  return true;
}

}  // namespace

const std::vector<Family>& AllFamilies() {
  static const std::vector<Family>* families = [] {
    auto* v = new std::vector<Family>;
    for (const FamilyInfo& info : kFamilies) v->push_back(info.family);
    return v;
  }();
  return *families;
}

const char* FamilyName(Family family) { return Info(family).name; }

std::optional<Family> FamilyFromName(const std::string& name) {
  for (const FamilyInfo& info : kFamilies) {
    if (name == info.name) return info.family;
  }
  return std::nullopt;
}

CameraClass FamilyCameraClass(Family family) { return Info(family).camera_class; }

std::optional<std::string> ExcludedFamilyReason(const std::string& name) {
  if (name == "glc-epi" || name == "glc_epi") {
    return std::string("the EPI GLC has all rays in one plane: no Sturm class, ClassifyRays reports the rays as "
                       "degenerate and the relative pose is not estimable, so no method can be scored on it "
                       "(ncsfm_datagen --family=glc_epi writes such data sets; ncsfm_calibrate refuses them)");
  }
  if (name == "glc-orthographic" || name == "glc_orthographic") {
    return std::string("the orthographic GLC is central-infinite like 'orthographic', which covers it: only 4 of 7 "
                       "pose components are observable (MATH.md §5)");
  }
  if (name == "glc-bilinear" || name == "glc_bilinear") {
    return std::string("the bilinear GLC is non-central only nominally (no real line meets its rays): the 17-point "
                       "system has a 5-D null space and there is no class-specific linear method");
  }
  return std::nullopt;
}

bool MakeTrial(Family family, const SceneParameters& parameters, uint64_t seed, Trial* trial, std::string* error) {
  if (Info(family).world_family != nullptr) return MakeWorldTrial(Info(family), parameters, seed, trial, error);
  Random rng(SplitMix64(seed));
  const SyntheticCamera camera = MakeCamera(family, &rng);
  SyntheticSceneOptions options;
  options.camera_class = camera.camera_class;
  options.num_correspondences = parameters.num_correspondences;
  options.noise_rad = parameters.noise_px / parameters.focal_px;
  options.outlier_ratio = parameters.outlier_ratio;
  options.min_rotation_rad = parameters.min_rotation_rad;
  options.max_rotation_rad = parameters.max_rotation_rad;
  options.min_translation = parameters.min_translation;
  options.max_translation = parameters.max_translation;
  options.random_local_frames = parameters.random_local_frames;
  options.planar_scene = family == Family::kPlanarStereo;
  options.seed = rng.engine()();
  const SyntheticScene scene = MakeSyntheticScene(options, camera);

  *trial = Trial();
  trial->family = family;
  trial->problem.rays1 = scene.rays1;
  trial->problem.rays2 = scene.rays2;
  trial->problem.camera_class = FamilyCameraClass(family);
  if (!MakeFrame(family, camera, scene.canonical_from_local, &trial->problem.frame)) {
    *error = std::string("cannot build the canonical frame of family ") + FamilyName(family);
    return false;
  }
  trial->cam2_from_cam1 = scene.cam2_from_cam1;
  trial->canonical_from_local = scene.canonical_from_local;
  trial->points1 = scene.points1;
  trial->is_outlier = scene.is_outlier;
  trial->noise_rad = options.noise_rad;
  return true;
}

uint64_t TrialSeed(uint64_t base_seed, Family family, int num_correspondences, double noise_px,
                   double outlier_ratio, int trial_index) {
  char key[256];
  std::snprintf(key, sizeof(key), "%s|%d|%.17g|%.17g|%d", FamilyName(family), num_correspondences, noise_px,
                outlier_ratio, trial_index);
  return SplitMix64(base_seed ^ Fnv1a(key));
}

uint64_t MethodSeed(uint64_t trial_seed, const std::string& method_name) {
  return SplitMix64(trial_seed ^ SplitMix64(Fnv1a(method_name)));
}

}  // namespace bench
}  // namespace ncsfm
