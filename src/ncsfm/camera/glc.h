#ifndef NCSFM_CAMERA_GLC_H_
#define NCSFM_CAMERA_GLC_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/camera/camera_model.h"
#include "ncsfm/camera/glc_classify.h"

namespace ncsfm {

// A General Linear Camera as a pixel -> ray model. The local frame is the 2PP frame (uv plane z = 0, st
// plane z = 1; glc_classify.h). Pixel (x, y) has affine weights
//   alpha = (x - cx) / f,  beta = (y - cy) / f
// and sees the ray alpha r1 + beta r2 + (1 - alpha - beta) r3 (so pixel (cx, cy) sees generator 3,
// (cx + f, cy) generator 1 and (cx, cy + f) generator 2), with origin on z = 0 and direction towards +z.
struct GlcParams {
  int width = 0;
  int height = 0;
  double f = 0.0, cx = 0.0, cy = 0.0;   // pixels per unit affine weight, pixel of generator 3
  GlcGenerators generators = {Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero(), Eigen::Vector4d::Zero()};

  // Sizes and f > 0, everything finite (the generators' geometry is checked by GlcModel::Create).
  bool IsValid(std::string* error) const;
};

// The camera class is the Sturm class of the GLC's type (SturmClassOfGlcType) and the canonical frame comes
// from its geometry (GlcCanonicalFrame). Create refuses EPI GLCs (all rays coplanar: degenerate, no class)
// and affinely dependent generators.
// Project is closed form: at the point's depth Z the rays' points are (1 - Z) uv(alpha, beta) + Z st(alpha,
// beta), affine in (alpha, beta), so a 2x2 linear solve gives the weights. The solve is singular exactly on
// the lines every ray meets (det M(Z) is the characteristic polynomial at Z): such points are kNotSupported.
// Points with Z <= 0 are kBehind.
// Params() order: f, cx, cy, then s, t, u, v of generators 1, 2, 3 (15 values).
class GlcModel : public CameraModel {
 public:
  static std::unique_ptr<GlcModel> Create(const GlcParams& params, const GlcOptions& options, std::string* error);

  const GlcParams& params() const { return params_; }
  const GlcOptions& options() const { return options_; }
  const GlcClassification& classification() const { return classification_; }
  GlcType glc_type() const { return classification_.type; }

  std::string model_name() const override { return "glc"; }
  int width() const override { return params_.width; }
  int height() const override { return params_.height; }
  bool PixelToRay(const Eigen::Vector2d& pixel, Ray* ray) const override;
  ProjectionStatus Project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const override;
  CameraClass camera_class() const override { return frame_.camera_class; }
  CanonicalFrame canonical_frame() const override { return frame_; }
  std::vector<std::string> ParamNames() const override;
  std::vector<double> Params() const override;
  // May change the GLC type (and so the class); refuses EPI like Create.
  bool SetParams(const std::vector<double>& params, std::string* error) override;
  std::unique_ptr<CameraModel> Clone() const override;

 private:
  GlcModel() = default;
  // Validates, classifies and fills everything; on failure leaves *this unchanged.
  bool Init(const GlcParams& params, const GlcOptions& options, std::string* error);

  GlcParams params_;
  GlcOptions options_;
  GlcClassification classification_;
  CanonicalFrame frame_;
};

}  // namespace ncsfm

#endif  // NCSFM_CAMERA_GLC_H_
