#ifndef NCSFM_CAMERA_FISHEYE_H_
#define NCSFM_CAMERA_FISHEYE_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/camera/camera_model.h"

namespace ncsfm {

// Intrinsics of a Kannala-Brandt fisheye (OpenCV's cv::fisheye model, without skew). In the local frame
// the centre is the origin and the optical axis is +z. A point X at angle theta = atan2(|(X, Y)|, Z) from
// the axis maps to
//   theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8),
//   (x_d, y_d) = theta_d (X, Y) / |(X, Y)|,   pixel = (fx x_d + cx, fy y_d + cy).
// k1 = k2 = k3 = k4 = 0 is the equidistant projection r = f theta.
struct FisheyeParams {
  int width = 0;
  int height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  double k1 = 0.0, k2 = 0.0, k3 = 0.0, k4 = 0.0;

  // width, height > 0; fx, fy > 0; everything finite.
  bool IsValid(std::string* error) const;
};

// Fisheye camera: central, finite centre at the local origin. Unlike a pinhole it sees points with Z <= 0
// (theta up to pi). Its field of view is theta <= max_theta(): pi, or the first angle where d theta_d /
// d theta = 1 + 3 k1 theta^2 + 5 k2 theta^4 + 7 k3 theta^6 + 9 k4 theta^8 vanishes (the polynomial folds back).
// Project is closed form (kOutsideImage beyond max_theta); PixelToRay inverts theta_d(theta) by safeguarded
// Newton (always converges on the monotone domain; pixels whose theta_d exceeds theta_d(max_theta) have no
// ray).
// Params() order: fx, fy, cx, cy, k1, k2, k3, k4.
class FisheyeModel : public CameraModel {
 public:
  static std::unique_ptr<FisheyeModel> Create(const FisheyeParams& params, std::string* error);

  const FisheyeParams& params() const { return params_; }
  double max_theta() const { return max_theta_; }
  // theta_d(theta).
  double DistortAngle(double theta) const;
  // theta with DistortAngle(theta) = theta_d in [0, max_theta]; false if theta_d is beyond the domain.
  bool UndistortAngle(double theta_d, double* theta) const;

  std::string model_name() const override { return "fisheye"; }
  int width() const override { return params_.width; }
  int height() const override { return params_.height; }
  bool PixelToRay(const Eigen::Vector2d& pixel, Ray* ray) const override;
  ProjectionStatus Project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const override;
  CameraClass camera_class() const override { return CameraClass::kCentralFinite; }
  CanonicalFrame canonical_frame() const override;
  std::vector<std::string> ParamNames() const override;
  std::vector<double> Params() const override;
  bool SetParams(const std::vector<double>& params, std::string* error) override;
  std::unique_ptr<CameraModel> Clone() const override;

 private:
  explicit FisheyeModel(const FisheyeParams& params);

  FisheyeParams params_;
  double max_theta_;
};

}  // namespace ncsfm

#endif  // NCSFM_CAMERA_FISHEYE_H_
