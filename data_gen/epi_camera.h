#ifndef NCSFM_DATA_GEN_EPI_CAMERA_H_
#define NCSFM_DATA_GEN_EPI_CAMERA_H_

// The eighth General Linear Camera type of Yu & McMillan (2004), the EPI (epipolar plane image): every
// ray lies in one plane (MATH.md §7). Every line of that plane meets all rays, so the camera has no
// class in Sturm's hierarchy (ClassifyRays reports the rays as degenerate, GlcModel refuses the type),
// and two views of it do not determine the relative pose: any two coplanar lines meet, so the
// generalized epipolar constraint holds for a whole family of poses.
//
// Geometry, in the GLC's two-plane (local) frame of camera/glc.h (uv plane z = 0, st plane z = 1):
// the rays of the plane through the line {a e : a real} of z = 0 and the parallel line {c + b e} of
// z = 1, with e = (cos theta, sin theta), theta uniform in [0, pi), and a tilt c, |c_i| <= 0.1. A
// 640 x 480 image with f = 320 px per unit affine weight sees, at pixel (cx + f alpha, cy + f beta),
// the ray alpha r1 + beta r2 + (1 - alpha - beta) r3 with the generators
//   r3 = (s, t, u, v) = (c, 0)            the image centre: from the origin along (c, 1),
//   r1 = (c + h_u e, h_u e)               alpha shifts the ray's origin along e by alpha h_u,
//   r2 = (c + h_v e, 0)                   beta turns its direction: (c + beta h_v e, 1),
// h_u uniform in [0.3, 0.6] m and h_v = 2.3 (the image's half-height, beta = 0.75, sees 60 deg to
// either side of the centre ray within the plane). Each point of the plane in view is seen by the
// pixels of one image line (the rays of the plane through it), so a point has no unique pixel: the ray
// through it is drawn at random along that line (RayThrough).
//
// Camera frame (there is no canonical frame): origin at the origin of the centre ray (local (0, 0, 0)),
// z along the centre ray, x in the plane (the direction e made perpendicular to z), y = z x x the
// plane's normal; so the plane is y = 0 (RayPlane) and the camera looks along +z. The rays, pixels and
// camera file are in the local frame unless random_local_frames (DefaultCanonicalFromLocal =
// camera_from_local).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "data_gen/world_camera.h"
#include "ncsfm/camera/glc.h"
#include "ncsfm/util/random.h"

namespace ncsfm {

class EpiGlcCamera : public WorldCamera {
 public:
  // Draws the geometry above from rng. CHECK-fails if the generators are not classified as an EPI
  // (not expected: the three rays lie in one plane by construction).
  static std::unique_ptr<EpiGlcCamera> Draw(ncsfm::Random* rng);

  std::optional<CameraClass> camera_class() const override { return std::nullopt; }
  std::optional<Eigen::Vector4d> RayPlane() const override { return Eigen::Vector4d(0.0, 1.0, 0.0, 0.0); }
  // A ray of the camera through the point (camera frame), if the point lies in the plane (within 1e-9
  // relative), in front (local z > 0) and in view: the pixel is drawn uniformly from rng on the part
  // inside the image of the point's pixel line; with `reuse`, it is the point of that line nearest the
  // pixel of *reuse (a displaced point keeps its part of the image). The ray is the camera's ray of that
  // pixel, passing within kModelRayThroughTolerance (relative) of the point and starting at least
  // kWorldMinClearance before it.
  bool RayThrough(const Eigen::Vector3d& point, const Ray* reuse, ncsfm::Random* rng, Ray* ray) const override;
  std::optional<Eigen::Vector3d> PreferredViewDirection() const override { return Eigen::Vector3d::UnitZ(); }
  bool HasPixelModel() const override { return true; }
  // The pixel (inside the image) whose ray is `ray` (camera frame), to round-off; false otherwise.
  bool Project(const Ray& ray, Eigen::Vector2d* pixel) const override;
  // width, height, f, cx, cy, s1 .. v3 (as GlcModel::ParamNames), the drawn glc_line_direction_e, glc_tilt_c,
  // glc_half_width_u, glc_direction_spread_v, and model_camera_from_local_rotation / _translation.
  std::vector<CameraParameter> Parameters() const override;
  Rigid3d DefaultCanonicalFromLocal() const override { return camera_from_local_; }
  // The "glc" camera file of params() (GlcCameraJson).
  std::optional<std::string> CameraFileJson() const override;

  const GlcParams& params() const { return params_; }
  // The camera's ray of a pixel, local (2PP) frame: GlcRayAt of the pixel's affine weights.
  Ray LocalRayOfPixel(const Eigen::Vector2d& pixel) const;

 private:
  EpiGlcCamera() = default;
  bool InImage(const Eigen::Vector2d& pixel) const;

  GlcParams params_;
  Eigen::Vector2d line_direction_ = Eigen::Vector2d::UnitX();  // e
  Eigen::Vector2d tilt_ = Eigen::Vector2d::Zero();             // c
  double half_width_u_ = 0.0, direction_spread_v_ = 0.0;       // h_u, h_v
  Rigid3d camera_from_local_;
  Rigid3d local_from_camera_;
};

}  // namespace ncsfm

#endif  // NCSFM_DATA_GEN_EPI_CAMERA_H_
