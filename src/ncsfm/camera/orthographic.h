#ifndef NCSFM_CAMERA_ORTHOGRAPHIC_H_
#define NCSFM_CAMERA_ORTHOGRAPHIC_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/camera/camera_model.h"

namespace ncsfm {

// Orthographic camera: every ray is parallel to +z. The sensor is the plane z = 0 of the local frame and
// pixel (u, v) sees the ray with origin ((u - cx) / fx, (v - cy) / fy, 0) and direction (0, 0, 1).
// fx, fy are pixels per unit length. Central with the centre at infinity (0, 0, 1, 0).
struct OrthographicParams {
  int width = 0;
  int height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;

  bool IsValid(std::string* error) const;
};

// Project is closed form; points with Z <= 0 (not in front of the sensor plane) are kBehind.
// Params() order: fx, fy, cx, cy.
class OrthographicModel : public CameraModel {
 public:
  static std::unique_ptr<OrthographicModel> Create(const OrthographicParams& params, std::string* error);

  const OrthographicParams& params() const { return params_; }

  std::string model_name() const override { return "orthographic"; }
  int width() const override { return params_.width; }
  int height() const override { return params_.height; }
  bool PixelToRay(const Eigen::Vector2d& pixel, Ray* ray) const override;
  ProjectionStatus Project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const override;
  CameraClass camera_class() const override { return CameraClass::kCentralInfinite; }
  CanonicalFrame canonical_frame() const override;
  std::vector<std::string> ParamNames() const override;
  std::vector<double> Params() const override;
  bool SetParams(const std::vector<double>& params, std::string* error) override;
  std::unique_ptr<CameraModel> Clone() const override;

 private:
  explicit OrthographicModel(const OrthographicParams& params) : params_(params) {}

  OrthographicParams params_;
};

}  // namespace ncsfm

#endif  // NCSFM_CAMERA_ORTHOGRAPHIC_H_
