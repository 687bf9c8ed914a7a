#ifndef NCSFM_CAMERA_PUSHBROOM_H_
#define NCSFM_CAMERA_PUSHBROOM_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/camera/camera_model.h"

namespace ncsfm {

// A linear pushbroom camera (Gupta & Hartley 1997): a 1-D perspective camera translated along a line (the
// slit) while it sweeps a family of parallel planes. Local frame: the slit is the y axis. Row v is the sensor
// position c(v) = (0, (v - cy) / fy, 0) (fy rows per unit length of travel); its scan plane passes through
// c(v) with unit normal n = (0, cos tilt, sin tilt). tilt = 0 is the perpendicular pushbroom (planes ⟂ slit),
// tilt != 0 an oblique one. Within the scan plane, column u looks along
//   f + ((u - cx) / fx) e1,   f = e1 x n = (0, -sin tilt, cos tilt)  (the forward direction, +z at tilt 0),
// with fx the 1-D camera's focal length in pixels. The ray of (u, v) has origin c(v) (on the slit).
struct PushbroomParams {
  int width = 0;
  int height = 0;
  double fx = 0.0, cx = 0.0;   // scan line: focal length (pixels), principal column
  double fy = 0.0, cy = 0.0;   // rows per unit length along the slit, row at the origin
  double tilt = 0.0;           // radians, |tilt| < pi/2 (cos tilt > 1e-6)

  bool IsValid(std::string* error) const;
};

// Class x-slit with a finite slit (the y axis) and an infinite one (0, n); canonical frame from them
// (CanonicalFrameXSlitInfinite). Project is closed form: the row from the scan plane through the point
// (n . X = n . c(v)), the column from the 1-D camera. Points with (X - c(v)) . f <= 0 are kBehind.
// Params() order: fx, cx, fy, cy, tilt.
class PushbroomModel : public CameraModel {
 public:
  static std::unique_ptr<PushbroomModel> Create(const PushbroomParams& params, std::string* error);

  const PushbroomParams& params() const { return params_; }
  PluckerLine slit() const;
  Eigen::Vector3d plane_normal() const;

  std::string model_name() const override { return "pushbroom"; }
  int width() const override { return params_.width; }
  int height() const override { return params_.height; }
  bool PixelToRay(const Eigen::Vector2d& pixel, Ray* ray) const override;
  ProjectionStatus Project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const override;
  CameraClass camera_class() const override { return CameraClass::kXSlitFiniteInfinite; }
  CanonicalFrame canonical_frame() const override;
  std::vector<std::string> ParamNames() const override;
  std::vector<double> Params() const override;
  bool SetParams(const std::vector<double>& params, std::string* error) override;
  std::unique_ptr<CameraModel> Clone() const override;

 private:
  explicit PushbroomModel(const PushbroomParams& params) : params_(params) {}

  PushbroomParams params_;
};

}  // namespace ncsfm

#endif  // NCSFM_CAMERA_PUSHBROOM_H_
