#ifndef NCSFM_DATA_GEN_WORLD_TRUTH_H_
#define NCSFM_DATA_GEN_WORLD_TRUTH_H_

// The files of a synthetic world:
//   PREFIX.rays        the correspondences (shared/RAYFILE.md, io/ray_file.h), with metadata
//                      `# units: m`, `# camera: <family hint>`, `# camera_class: <detailed class>`,
//                      `# family: <world family>`, `# source: ncsfm_datagen <arguments>` (glc_epi: no
//                      `camera` hint, `# camera_class: none` and `# degeneracy: <kCoplanarRaysDegeneracy>`);
//   PREFIX.truth.json  the ground truth, shaped like the calibration tool's result (io/result_json.h)
//                      so that result and truth compare key by key, plus a "generator" object;
//   PREFIX.matches     (optional, families with a pixel model) the pixels of the rays (io/match_file.h);
//   PREFIX.camera.json (families built on a camera/ model: with the matches, or alone with
//                      WriteWorldCameraFile) the camera file (camera/camera_file.h; a generic grid adds
//                      PREFIX.camera.grid). The model's ray of the pixels in row i is row i of PREFIX.rays
//                      (both views: the same camera).
// The bytes depend only on the world (hence on the WorldOptions), not on the prefix or the time.

#include <string>

#include "data_gen/synthetic_world.h"
#include "data_gen/world_options.h"
#include "ncsfm/io/match_file.h"
#include "ncsfm/io/ray_file.h"
#include "ncsfm/io/result_json.h"

namespace ncsfm {

// The "degeneracy" of a family without a Sturm class (glc_epi), in its truth file and ray-file metadata.
inline constexpr const char* kCoplanarRaysDegeneracy =
    "coplanar rays (EPI): all rays of each view lie in one plane, every line of that plane meets them all, so the "
    "camera has no Sturm class and two views do not determine the relative pose";

// Suffix of the camera file: PREFIX.camera.json.
inline constexpr const char* kCameraFileSuffix = ".camera.json";

// The arguments that regenerate the world, in a fixed order and with round-trip exact numbers:
// "ncsfm_datagen --family=rig --motion=generic --num_correspondences=200 ... --seed=7". Family
// parameters (--num_cameras, --max_view_angle_deg, --focal_px) appear when the family uses them;
// --out and --verify_class do not (they do not change the data).
std::string WorldCommandLine(const WorldOptions& options);

// The ground truth as a calibration result: camera_class (family name), camera_class_detail,
// essential_size of the family's class; rotation and translation = cam2_from_cam1 in the local
// frames (X2 = R X1 + t); num_correspondences; inliers = the rows that are not outliers;
// rms_angular_error_deg = SyntheticWorld::rms_angular_noise_rad in degrees (the noise drawn, over
// the inliers and both views); translation_scale_observable = IsScaleObservable(class);
// unobservable = UnobservableComponents(class, motion, W); xslit = {W, Y, W, Y} for x-slit classes
// (the same camera in both views, WorldCamera::xslit_w/xslit_y conventions); version; message.
// Only for worlds of a family with a Sturm class (CHECK-fails otherwise: see FormatTruthJson).
CalibrationResult MakeTruthResult(const SyntheticWorld& world);

// FormatCalibrationResult(MakeTruthResult(world)) with one more key at the end, "generator":
//   {"family", "motion", "seed", "command" (WorldCommandLine), "options" (every WorldOptions value
//    used), "outliers" (row indices), "rms_angular_noise_rad",
//    "canonical_from_local" and "canonical_cam2_from_cam1" ({"rotation", "translation"}),
//    "camera" (WorldCamera::Parameters, camera frame)}.
// ReadCalibrationResult reads the file (it ignores unknown keys).
//
// A family without a Sturm class (glc_epi) has no calibration result: ncsfm_calibrate fails on its data
// (exit 1, naming the degeneracy). RAYFILE.md has no key for that, so its truth has the result's keys in
// the same order, with
//   "camera_class": null, "essential_size": null      (there is no class)
//   "rotation", "translation"                         the motion the data were made with (X2 = R X1 + t,
//                                                     local frames), NOT estimable from them
//   "num_correspondences", "num_inliers", "inliers", "rms_angular_error_deg"   as for the others
//   "pose_estimable": false                           written only for such families (absent = true)
//   "degeneracy": kCoplanarRaysDegeneracy
//   "version", "message", "generator"                 as for the others
// and no camera_class_detail, translation_scale_observable, unobservable or xslit. ReadCalibrationResult
// refuses it (camera_class is not a string): it is not a result the tool can produce.
bool FormatTruthJson(const SyntheticWorld& world, std::string* json, std::string* error);

// The rays with their metadata, ready for WriteRayFile.
RayCorrespondences WorldRayCorrespondences(const SyntheticWorld& world);
// The pixels (SyntheticWorld::pixels1/2) with metadata describing the pixel model; false if the
// world has no pixels.
bool WorldPixelMatches(const SyntheticWorld& world, PixelMatches* matches);

// Writes PREFIX.camera.json (PREFIX + kCameraFileSuffix), the camera file (camera/camera_file.h) of a
// family built on a camera model (data_gen/model_camera.h: fisheye, rig, GLC, generic grid; a grid also
// writes its ray-grid side file PREFIX.camera.grid). With the pixel matches it reproduces the rays: the
// model's ray of pixels1[i] is rays1[i] (to round-off). Fails (false, *error) for families without a
// camera model and for random_local_frames (the rays are then not in the model's frame). *path is the
// JSON file written. WriteWorldFiles calls it with the matches.
bool WriteWorldCameraFile(const SyntheticWorld& world, const std::string& prefix, std::string* path,
                          std::string* error);

struct WorldFilePaths {
  std::string rays;     // PREFIX.rays
  std::string truth;    // PREFIX.truth.json
  std::string matches;  // PREFIX.matches, empty if not written
  std::string camera;   // PREFIX.camera.json, empty if not written
};

// Writes the files (each atomically, util/atomic_file.h). write_matches needs a world with pixels;
// for a world whose camera is a camera model it also writes the camera file (WriteWorldCameraFile).
// On failure returns false with *error naming the file; files written before the failure remain.
bool WriteWorldFiles(const SyntheticWorld& world, const std::string& prefix, bool write_matches,
                     WorldFilePaths* paths, std::string* error);

}  // namespace ncsfm

#endif  // NCSFM_DATA_GEN_WORLD_TRUTH_H_
