#ifndef NCSFM_CAMERA_CAMERA_MODEL_H_
#define NCSFM_CAMERA_CAMERA_MODEL_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/classify/camera_class.h"
#include "ncsfm/classify/canonical_frame.h"
#include "ncsfm/geometry/plucker_line.h"

namespace ncsfm {

// Outcome of CameraModel::Project.
enum class ProjectionStatus {
  kOk = 0,
  kBehind,         // the point is behind the camera (not on the half-line of any ray)
  kOutsideImage,   // the point's pixel lies outside the image, or the point is outside the model's
                   // field of view (e.g. beyond the radius where a distortion polynomial folds back)
  kNotConverged,   // an iterative projection did not converge
  kNotSupported,   // the model cannot project this point (no unique ray: a point on a slit or at the
                   // centre; a model without a projection)
};

// "ok", "behind", "outside-image", "not-converged", "not-supported".
const char* ProjectionStatusName(ProjectionStatus status);

// A camera: a map from pixels to rays (Sturm 2005's generalised camera) and back.
//
// Pixel coordinates follow OpenCV: x to the right, y down, the centre of the top-left pixel is (0, 0);
// the image covers [-0.5, width - 0.5] x [-0.5, height - 0.5] (IsInImage).
//
// Rays are in the camera's LOCAL frame (the frame the model's parameters are given in). A ray's origin is
// where the light reaches the camera (the centre of a pinhole, the reflection point on a mirror, the point on
// the sensor plane of a slit camera) and its direction is a unit vector pointing to the scene: the scene
// point lies on origin + s * direction with s > 0 (shared/RAYFILE.md).
//
// Every model reports its Sturm class (camera_class) and the canonical frame of that class
// (canonical_frame, MATH.md §6), computed from the model's own parameters, never fitted to its rays.
//
// Models change only through SetParams; their const methods are thread-safe (no mutable state).
class CameraModel {
 public:
  virtual ~CameraModel() = default;

  // Stable identifier used in camera files: "pinhole", "fisheye", "orthographic", "rig",
  // "catadioptric_sphere", "xslit", "pushbroom", "glc", "generic_grid".
  virtual std::string model_name() const = 0;
  virtual int width() const = 0;
  virtual int height() const = 0;

  // The ray of a pixel, in the local frame. Returns false (leaving *ray untouched) if the pixel is not
  // finite or the model has no ray there: outside the model's domain (e.g. beyond a fisheye's maximal
  // angle, a catadioptric pixel that misses the mirror) or an iterative inversion that did not converge.
  // Pixels outside the image are accepted as long as the model is defined there; use IsInImage to restrict.
  virtual bool PixelToRay(const Eigen::Vector2d& pixel, Ray* ray) const = 0;

  // The pixel whose ray passes through `point` (local frame). *pixel is written for kOk and kOutsideImage
  // (where the point falls, if that is defined) and left untouched otherwise.
  virtual ProjectionStatus Project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const = 0;

  virtual CameraClass camera_class() const = 0;
  // The class's canonical frame (canonical_from_local and the defining geometry, in the local frame).
  virtual CanonicalFrame canonical_frame() const = 0;

  // Named scalar parameters (the model's intrinsics), in a fixed order documented per model. Models without
  // scalar parameters (a generic grid) return empty vectors.
  virtual std::vector<std::string> ParamNames() const = 0;
  virtual std::vector<double> Params() const = 0;
  // Replaces the parameters (same order and length as Params()). On invalid values returns false with a
  // message naming the parameter, and leaves the model unchanged.
  virtual bool SetParams(const std::vector<double>& params, std::string* error) = 0;

  virtual std::unique_ptr<CameraModel> Clone() const = 0;

  // -0.5 <= x <= width - 0.5 and -0.5 <= y <= height - 0.5 (and finite).
  bool IsInImage(const Eigen::Vector2d& pixel) const;
};

}  // namespace ncsfm

#endif  // NCSFM_CAMERA_CAMERA_MODEL_H_
