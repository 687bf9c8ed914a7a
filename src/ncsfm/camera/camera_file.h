#ifndef NCSFM_CAMERA_CAMERA_FILE_H_
#define NCSFM_CAMERA_CAMERA_FILE_H_

#include <memory>
#include <string>

#include "ncsfm/camera/camera_model.h"
#include "ncsfm/camera/glc.h"

namespace ncsfm {

// Camera files: one JSON object {"model": "<name>", "params": {...}} per camera. Numbers are JSON numbers
// (finite; NaN/inf are rejected), image sizes integers, vectors arrays of 3 numbers. Unknown keys are errors
// (so that a misspelt key is never silently ignored). Keys of "params" per model (angles in radians):
//   pinhole:      width, height, fx, fy, cx, cy, [k1, k2, p1, p2, k3 (default 0)]
//   fisheye:      width, height, fx, fy, cx, cy, [k1, k2, k3, k4 (default 0)]
//   orthographic: width, height, fx, fy, cx, cy
//   xslit:        width, height, fx, fy, cx, cy, slit_a_depth, slit_a_angle, slit_b_depth, slit_b_angle
//   pushbroom:    width, height, fx, cx, fy, cy, tilt
//   glc:          width, height, f, cx, cy, generators ([[s, t, u, v] x 3]), [relative_tolerance (1e-9)]
//   catadioptric_sphere: the pinhole keys, sphere_centre [x, y, z], sphere_radius
//   rig:          cameras: [{"model", "params", "cam_from_rig": {"rotation": [[3] x 3], "translation": [3]}}],
//                 [relative_tolerance (1e-9)]
//   generic_grid: width, height, grid_file (ray-grid side file, ray_grid.h, relative to the JSON's directory),
//                 [camera_class (CameraClassName; if absent, computed once from the node rays with ClassifyRays,
//                 non-central if the detected geometry does not fit at class_tolerance) with its geometry:
//                   central-finite: centre; central-infinite: direction; axial-finite: axis_point, axis_direction;
//                   axial-infinite: axis_normal; x-slit-finite-finite: slit_a_point, slit_a_direction,
//                   slit_b_point, slit_b_direction; x-slit-finite-infinite: slit_a_point, slit_a_direction,
//                   plane_normal], [class_tolerance (1e-6)]
// Errors name the key path, e.g. "params.fx: must be > 0, got -1" or "params.cameras[1].model: missing key".
// Nothing throws: JSON exceptions are caught and reported.

// Parses a camera from JSON text; base_directory resolves relative side files (generic_grid).
std::unique_ptr<CameraModel> CameraFromJson(const std::string& json_text, const std::string& base_directory,
                                            std::string* error);
// The camera as JSON text (2-space indent, 17 significant digits so doubles round-trip exactly). Fails for
// cameras that need a side file (generic_grid, alone or in a rig): use WriteCameraFile.
bool CameraToJson(const CameraModel& camera, std::string* json_text, std::string* error);
// The "glc" camera JSON of these parameters, as CameraToJson writes it for a GlcModel, whatever the GLC's
// type: also for an EPI GLC (all rays in one plane), which has no GlcModel, so that a data set made with
// one is described by a camera file. CameraFromJson and ReadCameraFile refuse that file with the model's
// message (it names the EPI degeneracy). Fails only for non-finite values (JSON has no NaN).
bool GlcCameraJson(const GlcParams& params, const GlcOptions& options, std::string* json_text, std::string* error);

// Reads a camera file (and its side files). Errors start with the file name.
std::unique_ptr<CameraModel> ReadCameraFile(const std::string& path, std::string* error);
// Writes a camera file atomically (temporary file + rename). A generic grid's rays go to a side file next to it:
// "<path without .json>.grid" (rig camera i: "<path without .json>.camera<i>.grid"), also written atomically,
// before the JSON.
bool WriteCameraFile(const std::string& path, const CameraModel& camera, std::string* error);

}  // namespace ncsfm

#endif  // NCSFM_CAMERA_CAMERA_FILE_H_
