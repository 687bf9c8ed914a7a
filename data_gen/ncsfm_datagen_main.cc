// ncsfm_datagen: writes a reproducible synthetic two-view world of a named camera family as a ray
// file plus its ground truth (data_gen/world_truth.h). Exit codes: 0 ok, 2 bad flags or usage,
// 1 the scene cannot be generated or the files cannot be written.

#include <cstdio>
#include <iostream>
#include <string>

#include <gflags/gflags.h>

#include "apps/flag_check.h"
#include "data_gen/families.h"
#include "data_gen/number_text.h"
#include "data_gen/synthetic_world.h"
#include "data_gen/world_options.h"
#include "data_gen/world_truth.h"

namespace {
const ncsfm::WorldOptions kDefaults;
}  // namespace

DEFINE_string(family, "", "Camera family to generate (required; --list_families lists them).");
DEFINE_bool(list_families, false, "Print the families (name, Sturm class, description) and exit.");
DEFINE_string(motion, "generic",
              "Relative motion: generic | coincident_axes (axial-finite families: rotation about the axis plus a "
              "shift along it) | same_infinite_axis (axial_infinite: rotation about e1 plus any translation) | "
              "pure_rotation (t = 0 about the camera frame's origin) | pure_translation (R = I) | in_plane (glc_epi: "
              "rotation about the normal of the plane of the rays plus a translation in it).");
DEFINE_int32(num_correspondences, kDefaults.num_correspondences, "Number of correspondences (rows).");
DEFINE_double(noise_px, 0.0,
              "Pixel noise (px, per axis) at focal length --focal_px: sets --noise_rad = noise_px / focal_px. "
              "Give --noise_px or --noise_rad, not both.");
DEFINE_double(focal_px, kDefaults.focal_px,
              "Focal length (px) for --noise_px and for the pixel model of --matches.");
DEFINE_double(noise_rad, kDefaults.noise_rad,
              "Angular noise (rad, per axis): each ray is rebuilt through its scene point displaced "
              "perpendicular to it by N(0, (noise_rad * range)^2) per axis, so it stays in its class.");
DEFINE_double(outlier_ratio, kDefaults.outlier_ratio,
              "Fraction of rows whose view-2 ray sees another scene point (in [0, 1]).");
DEFINE_double(min_rotation_deg, kDefaults.min_rotation_deg, "Smallest rotation angle (degrees).");
DEFINE_double(max_rotation_deg, kDefaults.max_rotation_deg,
              "Largest rotation angle (degrees); the angle is uniform in [min, max].");
DEFINE_double(min_translation, kDefaults.min_translation, "Smallest |t| (m).");
DEFINE_double(max_translation, kDefaults.max_translation, "Largest |t| (m); |t| is uniform in [min, max].");
DEFINE_double(min_depth, kDefaults.min_depth, "Smallest distance (m) of scene points from the camera frame's origin.");
DEFINE_double(max_depth, kDefaults.max_depth, "Largest distance (m) of scene points from the camera frame's origin.");
DEFINE_bool(planar, kDefaults.planar_scene,
            "All scene points on one plane at distance (min_depth + max_depth) / 2 (a calibration board).");
DEFINE_bool(random_local_frames, kDefaults.random_local_frames,
            "Write the rays in a random local frame (the same for both views) instead of the camera frame (the "
            "model's own frame for glc_* and generic_grid_*).");
DEFINE_int32(num_cameras, kDefaults.num_cameras,
             "Cameras of a rig or stereo bar (0 = the family's default; only for those families).");
DEFINE_double(max_view_angle_deg, kDefaults.max_view_angle_deg,
              "Half-angle (degrees) of each pinhole's field of view (0 = the family's default; pinhole, "
              "stereo_bar, rig, rig_divergent).");
DEFINE_uint64(seed, kDefaults.seed, "Random seed: the same flags and seed give the same bytes.");
DEFINE_string(out, "", "Output prefix (required): writes PREFIX.rays and PREFIX.truth.json.");
DEFINE_bool(matches, false,
            "Also write PREFIX.matches, the pixels of the rays (families with a pixel model: pinhole, fisheye, "
            "pinhole_rig, glc_*, generic_grid_*; not with --random_local_frames), and for the families built on a "
            "camera model (all of those but pinhole) PREFIX.camera.json, the camera file (generic_grid_*: also "
            "PREFIX.camera.grid).");
DEFINE_bool(camera_file, false,
            "Also write PREFIX.camera.json, the camera file of the model the rays come from (fisheye, pinhole_rig, "
            "glc_*, generic_grid_*: with PREFIX.matches it reproduces the rays; --matches writes it too; not with "
            "--random_local_frames).");
DEFINE_bool(verify_class, kDefaults.verify_class,
            "Check that ClassifyRays assigns the generated rays the family's class (exit 1 if not).");

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

const char kUsage[] =
    "writes a synthetic two-view world of a camera family, reproducible bit for bit.\n"
    "\n"
    "  ncsfm_datagen --family=NAME --out=PREFIX [flags]\n"
    "  ncsfm_datagen --list_families\n"
    "\n"
    "Outputs: PREFIX.rays (ray correspondences, shared/RAYFILE.md, with '# camera:', '# source:' and\n"
    "'# units: m' metadata), PREFIX.truth.json (the ground truth in the calibration tool's result format:\n"
    "camera class, cam2_from_cam1 with X2 = R X1 + t, inliers, the RMS angular noise, unobservable pose\n"
    "components, x-slit W/Y, and a 'generator' object), PREFIX.matches (+ PREFIX.camera.json for camera\n"
    "models) with --matches, PREFIX.camera.json with --camera_file.\n"
    "Exit codes: 0 ok, 2 bad flags or usage, 1 the scene cannot be generated or written.";

int Usage(const std::string& message) {
  std::cerr << "ncsfm_datagen: " << message << "\n(see --help)\n";
  return kExitUsage;
}

bool IsDefault(const char* flag) {
  gflags::CommandLineFlagInfo info;
  return gflags::GetCommandLineFlagInfo(flag, &info) && info.is_default;
}

void ListFamilies() {
  for (const ncsfm::WorldFamily& f : ncsfm::WorldFamilies()) {
    std::cout << f.name << "  [" << ncsfm::WorldClassName(f.camera_class) << "]  " << f.description << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  gflags::SetUsageMessage(kUsage);
  bool help = false;
  std::string error;
  if (!ncsfm::internal::CheckCommandLine(argc, argv, &help, &error)) return Usage(error);
  if (help) {
    gflags::ShowUsageWithFlagsRestrict(argv[0], "data_gen/ncsfm_datagen_main");
    return kExitOk;
  }
  gflags::ParseCommandLineFlags(&argc, &argv, /*remove_flags=*/true);
  if (FLAGS_list_families) {
    ListFamilies();
    return kExitOk;
  }
  if (FLAGS_family.empty()) return Usage("--family is required (--list_families lists the families)");
  if (FLAGS_out.empty()) return Usage("--out=PREFIX is required");

  ncsfm::WorldOptions options;
  options.family = FLAGS_family;
  const std::optional<ncsfm::WorldMotion> motion = ncsfm::WorldMotionFromName(FLAGS_motion);
  if (!motion.has_value()) {
    return Usage("unknown --motion '" + FLAGS_motion +
                 "' (generic, coincident_axes, same_infinite_axis, pure_rotation, pure_translation, in_plane)");
  }
  options.motion = *motion;
  options.num_correspondences = FLAGS_num_correspondences;
  options.focal_px = FLAGS_focal_px;
  options.noise_rad = FLAGS_noise_rad;
  if (!IsDefault("noise_px")) {
    if (!IsDefault("noise_rad")) return Usage("give --noise_px or --noise_rad, not both");
    if (!(FLAGS_noise_px >= 0.0)) return Usage("--noise_px must be >= 0");
    if (!(FLAGS_focal_px > 0.0)) return Usage("--focal_px must be > 0");
    options.noise_rad = FLAGS_noise_px / FLAGS_focal_px;
  }
  options.outlier_ratio = FLAGS_outlier_ratio;
  options.min_rotation_deg = FLAGS_min_rotation_deg;
  options.max_rotation_deg = FLAGS_max_rotation_deg;
  options.min_translation = FLAGS_min_translation;
  options.max_translation = FLAGS_max_translation;
  options.min_depth = FLAGS_min_depth;
  options.max_depth = FLAGS_max_depth;
  options.planar_scene = FLAGS_planar;
  options.random_local_frames = FLAGS_random_local_frames;
  options.num_cameras = FLAGS_num_cameras;
  options.max_view_angle_deg = FLAGS_max_view_angle_deg;
  options.verify_class = FLAGS_verify_class;
  options.seed = FLAGS_seed;
  if (!options.IsValid(&error)) return Usage(error);
  if (FLAGS_matches) {
    const ncsfm::WorldFamily* family = ncsfm::FindWorldFamily(options.family);
    if (!family->has_pixel_model) return Usage("--matches: family " + options.family + " has no pixel model");
    if (options.random_local_frames) return Usage("--matches cannot be combined with --random_local_frames");
  }
  if (FLAGS_camera_file && options.random_local_frames) {
    return Usage("--camera_file cannot be combined with --random_local_frames");
  }

  ncsfm::SyntheticWorld world;
  const ncsfm::Status status = ncsfm::GenerateWorld(options, &world);
  if (!status.ok()) {
    std::cerr << "ncsfm_datagen: cannot generate the scene: " << status.ToString() << "\n";
    return status.code() == ncsfm::StatusCode::kInvalidArgument ? kExitUsage : kExitFailure;
  }
  if (FLAGS_camera_file && world.camera->camera_model() == nullptr && !world.camera->CameraFileJson()) {
    return Usage("--camera_file: family " + options.family +
                 " is not built on a camera model (fisheye, pinhole_rig, glc_*, generic_grid_*)");
  }
  ncsfm::WorldFilePaths paths;
  if (!ncsfm::WriteWorldFiles(world, FLAGS_out, FLAGS_matches, &paths, &error)) {
    std::cerr << "ncsfm_datagen: " << error << "\n";
    return kExitFailure;
  }
  std::cout << "ncsfm_datagen: wrote " << paths.rays << " (" << world.rays1.size() << " correspondences, "
            << world.OutlierIndices().size() << " outliers, "
            << ncsfm::WorldClassName(world.camera_class) << ", RMS noise "
            << ncsfm::internal::ShortestDouble(world.rms_angular_noise_rad * 180.0 / M_PI) << " deg), " << paths.truth;
  if (!paths.matches.empty()) std::cout << ", " << paths.matches;
  if (FLAGS_camera_file && paths.camera.empty() &&
      !ncsfm::WriteWorldCameraFile(world, FLAGS_out, &paths.camera, &error)) {
    std::cout << "\n";
    std::cerr << "ncsfm_datagen: --camera_file: " << error << "\n";
    return kExitFailure;
  }
  if (!paths.camera.empty()) std::cout << ", " << paths.camera;
  std::cout << "\n";
  return kExitOk;
}
