#ifndef NCSFM_CAMERA_XSLIT_H_
#define NCSFM_CAMERA_XSLIT_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/camera/camera_model.h"

namespace ncsfm {

// A crossed-slits (x-slit) camera (Zomet et al. 2003; Pajdla 2002): every ray passes through two skew lines.
// Local frame: the sensor is the plane z = 0; pixel (u, v) is the sensor point
//   q = ((u - cx) / fx, (v - cy) / fy, 0)        (fx, fy in pixels per unit length).
// Slit A is the line through (0, 0, slit_a_depth) along (cos slit_a_angle, sin slit_a_angle, 0), slit B the
// line through (0, 0, slit_b_depth) along (cos slit_b_angle, sin slit_b_angle, 0): both parallel to the sensor,
// with the z axis their common perpendicular (any two skew slits can be put in this form; offsets of the
// sensor are absorbed by cx, cy). The ray of pixel (u, v) is the unique line through q meeting both slits,
// with origin q and direction towards +z (through the slits to the scene).
struct XSlitParams {
  int width = 0;
  int height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  double slit_a_depth = 0.0, slit_a_angle = 0.0;
  double slit_b_depth = 0.0, slit_b_angle = 0.0;

  // Sizes and focal lengths > 0, depths > 0 and distinct (relative difference > 1e-9), slits not parallel
  // (|sin(slit_a_angle - slit_b_angle)| > 1e-9), everything finite.
  bool IsValid(std::string* error) const;
};

// Class x-slit with two finite slits; canonical frame from the two slits (CanonicalFrameXSlit).
// Project is closed form: the transversal through the point meeting both slits, intersected with the sensor.
// Points with Z <= max(slit depths) are kBehind (light from them cannot pass through both slits); points on a
// slit have no unique ray (kNotSupported).
// Params() order: fx, fy, cx, cy, slit_a_depth, slit_a_angle, slit_b_depth, slit_b_angle.
class XSlitModel : public CameraModel {
 public:
  static std::unique_ptr<XSlitModel> Create(const XSlitParams& params, std::string* error);

  const XSlitParams& params() const { return params_; }
  PluckerLine slit_a() const;
  PluckerLine slit_b() const;

  std::string model_name() const override { return "xslit"; }
  int width() const override { return params_.width; }
  int height() const override { return params_.height; }
  bool PixelToRay(const Eigen::Vector2d& pixel, Ray* ray) const override;
  ProjectionStatus Project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const override;
  CameraClass camera_class() const override { return CameraClass::kXSlitFiniteFinite; }
  CanonicalFrame canonical_frame() const override;
  std::vector<std::string> ParamNames() const override;
  std::vector<double> Params() const override;
  bool SetParams(const std::vector<double>& params, std::string* error) override;
  std::unique_ptr<CameraModel> Clone() const override;

 private:
  explicit XSlitModel(const XSlitParams& params) : params_(params) {}

  XSlitParams params_;
};

}  // namespace ncsfm

#endif  // NCSFM_CAMERA_XSLIT_H_
