#ifndef NCSFM_CAMERA_CATADIOPTRIC_SPHERE_H_
#define NCSFM_CAMERA_CATADIOPTRIC_SPHERE_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/camera/camera_model.h"
#include "ncsfm/camera/pinhole.h"

namespace ncsfm {

// A pinhole camera looking at a convex spherical mirror. The local frame is the pinhole's frame (centre at
// the origin, looking along +z); the mirror is the sphere |X - sphere_centre| = sphere_radius, with the
// camera outside it.
struct CatadioptricSphereParams {
  PinholeParams camera;
  Eigen::Vector3d sphere_centre = Eigen::Vector3d::Zero();
  double sphere_radius = 0.0;

  // camera valid, radius > 0, centre finite, |sphere_centre| > sphere_radius (1 + 1e-9).
  bool IsValid(std::string* error) const;
};

// Where the light from `scene_point` reflects on the sphere towards `camera_centre` (Alhazen's problem for a
// spherical mirror), written to *reflection_point:
//   kOk            the unique physically valid reflection point (visible from both the camera and the point);
//   kBehind        the point is inside (or on) the mirror;
//   kOutsideImage  no valid reflection point: the point is in the mirror's blind region behind the sphere;
//   kNotConverged  the polished roots did not satisfy the law of reflection to 1e-8.
// Method: in the plane through the sphere centre, the camera centre and the point (any plane containing the
// first two if the point lies on their line), in units of the radius, with the x axis bisecting the directions
// to the camera (angle -g/2) and to the point (angle +g/2), the reflection point z = e^{i phi} makes
// (c - z)(x - z) / z^2 real; with c = a e^{-ig/2}, x = b e^{ig/2} this is
//   g(phi) = -ab sin 2 phi - S_i cos phi + S_r sin phi = 0,   S = c + x,
// and t = tan(phi / 2) turns it into the quartic S_i t^4 + (4ab + 2 S_r) t^3 + (2 S_r - 4ab) t - S_i = 0.
// Its real roots (companion matrix), Newton-polished on g, are kept if phi lies between the two directions,
// both c and x lie outside the tangent plane at z, and the law of reflection holds; the valid root is unique
// for a convex mirror.
ProjectionStatus SphereReflectionPoint(const Eigen::Vector3d& camera_centre, const Eigen::Vector3d& sphere_centre,
                                       double sphere_radius, const Eigen::Vector3d& scene_point,
                                       Eigen::Vector3d* reflection_point);

// The catadioptric camera. PixelToRay: the pinhole ray of the pixel meets the sphere first at m (no ray if it
// misses the mirror); the ray has origin m and the mirrored direction d - 2 (d . N) N, N the outward normal.
//
// Class: AXIAL (finite axis = the line through the camera centre and the sphere centre), for EVERY sphere
// position, whether or not the sphere centre lies on the pinhole's optical axis. Reason: by the law of
// reflection the incident ray (through the camera centre c), the normal at m (through the sphere centre s) and
// the reflected ray are coplanar, so the plane of reflection contains c and s, hence the line cs; the
// reflected ray and the line cs are coplanar, so they meet (at infinity if parallel). For a mirror of
// revolution "axial iff the camera lies on the mirror's axis"; for a sphere every line through s is an axis
// of revolution, and the one through c always contains c. (Central only if c = s, excluded because the
// camera is outside the mirror.) The canonical frame is CanonicalFrameAxialFinite(line c s).
//
// Project solves the reflection point with SphereReflectionPoint (closed form up to root polishing), then
// projects it with the pinhole (points whose mirror point the pinhole does not see are kOutsideImage).
// Params() order: the pinhole's fx, fy, cx, cy, k1, k2, p1, p2, k3, then sphere_centre_x, sphere_centre_y,
// sphere_centre_z, sphere_radius.
class CatadioptricSphereModel : public CameraModel {
 public:
  static std::unique_ptr<CatadioptricSphereModel> Create(const CatadioptricSphereParams& params, std::string* error);

  const CatadioptricSphereParams& params() const { return params_; }
  const PinholeModel& camera() const { return *camera_; }

  std::string model_name() const override { return "catadioptric_sphere"; }
  int width() const override { return params_.camera.width; }
  int height() const override { return params_.camera.height; }
  bool PixelToRay(const Eigen::Vector2d& pixel, Ray* ray) const override;
  ProjectionStatus Project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const override;
  CameraClass camera_class() const override { return CameraClass::kAxialFinite; }
  CanonicalFrame canonical_frame() const override;
  std::vector<std::string> ParamNames() const override;
  std::vector<double> Params() const override;
  bool SetParams(const std::vector<double>& params, std::string* error) override;
  std::unique_ptr<CameraModel> Clone() const override;

 private:
  CatadioptricSphereModel() = default;

  CatadioptricSphereParams params_;
  std::unique_ptr<PinholeModel> camera_;
};

}  // namespace ncsfm

#endif  // NCSFM_CAMERA_CATADIOPTRIC_SPHERE_H_
