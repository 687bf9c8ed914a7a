#ifndef NCSFM_CAMERA_PINHOLE_H_
#define NCSFM_CAMERA_PINHOLE_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/camera/camera_model.h"

namespace ncsfm {

// Intrinsics of a pinhole camera with OpenCV's radial-tangential ("plumb bob") distortion.
// In the local frame the centre is the origin and the camera looks along +z. A point X with Z > 0 has
// normalised coordinates (x, y) = (X/Z, Y/Z), r^2 = x^2 + y^2, distorted to
//   x_d = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2)
//   y_d = y (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y^2) + 2 p2 x y
// and the pixel is (fx x_d + cx, fy y_d + cy) (OpenCV's cv::projectPoints with 5 coefficients).
struct PinholeParams {
  int width = 0;
  int height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;

  // width, height > 0; fx, fy > 0; everything finite. Messages name the parameter.
  bool IsValid(std::string* error) const;
};

// Pinhole camera with radial-tangential distortion: central, finite centre at the local origin.
//
// Domain: the radial polynomial r (1 + k1 r^2 + k2 r^4 + k3 r^6) folds back where its derivative
// 1 + 3 k1 r^2 + 5 k2 r^4 + 7 k3 r^6 first vanishes; that radius (max_undistorted_radius, +inf if never) bounds
// the field of view. Project reports kOutsideImage beyond it and PixelToRay rejects pixels whose inversion
// would lie beyond it, so that the two are inverse bijections on the domain (tangential terms are small
// and not included in the bound).
//
// Projection is closed form. PixelToRay inverts the distortion by Newton's method (Undistort), which
// reports whether it converged.
// Params() order: fx, fy, cx, cy, k1, k2, p1, p2, k3.
class PinholeModel : public CameraModel {
 public:
  // nullptr with *error set if !params.IsValid().
  static std::unique_ptr<PinholeModel> Create(const PinholeParams& params, std::string* error);

  const PinholeParams& params() const { return params_; }
  double max_undistorted_radius() const { return max_radius_; }

  // Normalised undistorted (x, y) -> distorted (x_d, y_d), and its 2x2 Jacobian if requested.
  Eigen::Vector2d Distort(const Eigen::Vector2d& undistorted, Eigen::Matrix2d* jacobian = nullptr) const;
  // Inverse of Distort by Newton's method started at the distorted point (at most kMaxUndistortIterations
  // steps). Returns true if it converged to |Distort(x) - distorted| <= 1e-12 (1 + |distorted|) within the
  // domain; *iterations (optional) receives the number of steps taken.
  bool Undistort(const Eigen::Vector2d& distorted, Eigen::Vector2d* undistorted, int* iterations = nullptr) const;
  static constexpr int kMaxUndistortIterations = 50;

  std::string model_name() const override { return "pinhole"; }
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
  explicit PinholeModel(const PinholeParams& params);

  PinholeParams params_;
  double max_radius_;
};

}  // namespace ncsfm

#endif  // NCSFM_CAMERA_PINHOLE_H_
