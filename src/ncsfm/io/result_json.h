#ifndef NCSFM_IO_RESULT_JSON_H_
#define NCSFM_IO_RESULT_JSON_H_

// The calibration tool's result file (shared/RAYFILE.md "Result file"): one JSON object.
//
// Required keys, with these names and JSON types:
//   "format": 1                                   integer
//   "camera_class": "central" | "axial" | "x-slit" | "non-central"   string (CameraFamilyName)
//   "essential_size": 3 | 5 | 4 | 6              integer, the family's reduced-E size
//   "rotation": [[r11, r12, r13], [r21, ...], [r31, ...]]   3 rows of 3 numbers
//   "translation": [tx, ty, tz]                   3 numbers
//   "num_correspondences": N, "num_inliers": K   integers, 0 <= K <= N
//   "inliers": [i0, i1, ...]                      K integers, strictly increasing, in [0, N):
//                                                 0-based data-line indices of the ray file
//   "rms_angular_error_deg": e                    number >= 0, over inliers, after refinement
// (rotation, translation) is cam2_from_cam1: X2 = R X1 + t, points from the view-1 frame into the
// view-2 frame (NOT OpenGV's inverse). R must be a rotation (orthonormal to kRotationTolerance,
// det > 0).
// Optional keys (written only when set; read back as unset when missing):
//   "camera_class_detail": CameraClassName ("axial-finite", ...), consistent with camera_class
//   "translation_scale_observable": bool
//   "unobservable": [strings]        pose components two views cannot observe
//   "covariance": 6 rows of 6 numbers  (pose covariance, parameterisation chosen by the writer)
//   "reduced_essential": k rows of k numbers, k = essential_size
//   "xslit": {"w1", "y1", "w2", "y2"}  x-slit parameters W, Y (MATH.md §6) of view 1 and view 2
//   "scene_plane": {"normal": [nx, ny, nz], "distance": d}  the plane the scene was refined on (n . X1 = d in
//                                    the view-1 frame, |n| = 1 to kRotationTolerance), when it was
//   "timings_ms": {"stage": milliseconds >= 0, ...}
//   "version": string, "message": string
// Other keys are accepted and ignored by the reader (RAYFILE: "more keys are welcome").
// Every number must be finite: JSON has no NaN, so the writer refuses NaN/inf instead of writing
// null. Errors name the key: "<path>: key 'rotation': expected 3 rows of 3 numbers".
// The library never prints, throws or exits.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/classify/camera_class.h"
#include "ncsfm/geometry/rigid3.h"

namespace ncsfm {

// Max |R^T R - I| entry accepted for "rotation" (loose enough for files written with 6 decimals).
inline constexpr double kRotationTolerance = 1e-5;

struct CalibrationResult {
  struct XSlit {
    double w1 = 0.0, y1 = 0.0, w2 = 0.0, y2 = 0.0;
  };
  // A scene plane in the view-1 frame: n . X1 = d, |n| = 1 (geometry/scene_plane.h).
  struct Plane {
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    double distance = 0.0;
  };

  int format = 1;
  std::string camera_class;         // family: "central", "axial", "x-slit" or "non-central"
  std::string camera_class_detail;  // CameraClassName, or empty when not known
  int essential_size = 0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // cam2_from_cam1: X2 = R X1 + t
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  int num_correspondences = 0;
  int num_inliers = 0;
  std::vector<int> inliers;  // 0-based data-line indices, strictly increasing
  double rms_angular_error_deg = 0.0;

  std::optional<bool> translation_scale_observable;
  std::vector<std::string> unobservable;
  std::optional<Eigen::Matrix<double, 6, 6>> covariance;
  std::optional<Eigen::MatrixXd> reduced_essential;  // essential_size x essential_size
  std::optional<XSlit> xslit;
  std::optional<Plane> scene_plane;
  std::map<std::string, double> timings_ms;
  std::string version;
  std::string message;

  // Sets camera_class (CameraFamilyName), camera_class_detail (CameraClassName) and essential_size.
  void SetCameraClass(CameraClass c);
  // The detailed class, if camera_class_detail names one.
  std::optional<CameraClass> DetailedCameraClass() const;
  // (rotation, translation) as a transform: X2 = cam2_from_cam1 * X1.
  Rigid3d cam2_from_cam1() const { return Rigid3d(rotation, translation); }
  void set_cam2_from_cam1(const Rigid3d& cam2_from_cam1) {
    rotation = cam2_from_cam1.rotation;
    translation = cam2_from_cam1.translation;
  }
};

// Checks every rule of the header comment; *reason names the key ("key 'num_inliers': 5, but
// 'inliers' has 4 entries").
bool ValidateCalibrationResult(const CalibrationResult& result, std::string* reason);

// Pretty-printed JSON (2-space indent, keys in the order above, an array of numbers on one line so
// that "rotation" shows as three rows, round-trip exact numbers, trailing newline). Refuses invalid results (*error = the ValidateCalibrationResult reason).
bool FormatCalibrationResult(const CalibrationResult& result, std::string* json, std::string* error);

// Validates and writes atomically (util/atomic_file.h). *error = "<path>: cannot write: <reason>"
// or the atomic write's message.
bool WriteCalibrationResult(const std::string& path, const CalibrationResult& result, std::string* error);

// Reads and validates a result file. On failure returns false with *error = "<path>: <reason>"
// ("invalid JSON: ...", "key 'inliers': missing", ...) and *out reset to a default CalibrationResult.
bool ReadCalibrationResult(const std::string& path, CalibrationResult* out, std::string* error);
// The same for JSON text in memory; `name` replaces the path in messages.
bool ParseCalibrationResult(const std::string& json, const std::string& name, CalibrationResult* out,
                            std::string* error);

}  // namespace ncsfm

#endif  // NCSFM_IO_RESULT_JSON_H_
