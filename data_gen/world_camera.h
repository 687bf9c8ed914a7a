#ifndef NCSFM_DATA_GEN_WORLD_CAMERA_H_
#define NCSFM_DATA_GEN_WORLD_CAMERA_H_

// The cameras of ncsfm_datagen's synthetic worlds (data_gen/families.h lists them by name).
//
// A WorldCamera is one exact ray model: given a scene point in the camera frame it returns the ray
// of the camera that sees the point, or reports that no ray does (out of the field of view, in a
// mirror's shadow, too close to a centre or slit). Every camera is described in its CAMERA FRAME,
// which is the canonical frame of its Sturm class (MATH.md §6): central-finite centre at the origin,
// central-infinite rays along +e3, axial axis = z axis, axial-infinite rays ⟂ e1, x-slit slits as in
// classify/canonical_frame.h, non-central any frame. The degenerate motions of MATH.md §5 are
// defined in this frame (data_gen/synthetic_world.h).
//
// Rays follow shared/RAYFILE.md: origin = where the light reaches the camera (a pinhole's centre, the
// reflection point on a mirror, the point on an orthographic image plane), direction towards the
// scene, so the point lies at origin + s * direction with s > 0.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/classify/camera_class.h"
#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/testing/synthetic_scene.h"
#include "ncsfm/util/random.h"

namespace ncsfm {

class CameraModel;  // ncsfm/camera/camera_model.h

// Smallest distance (m) between a scene point and the origin of its ray, or a centre or slit.
inline constexpr double kWorldMinClearance = 0.3;

// A named camera parameter for the ground-truth file (generator.camera), written as a number
// (kScalar: value(0, 0)), a list (kList: the entries of value in row-major order) or a list of rows
// (kRows: one per rig camera, say, even if there is one).
struct CameraParameter {
  enum class Shape { kScalar, kList, kRows };
  std::string name;
  Eigen::MatrixXd value;
  Shape shape = Shape::kScalar;
};

// A named scalar, and a named list (a 1 x n row).
inline CameraParameter ScalarParameter(const std::string& name, double v) {
  return {name, Eigen::MatrixXd::Constant(1, 1, v), CameraParameter::Shape::kScalar};
}
inline CameraParameter ListParameter(const std::string& name, const Eigen::VectorXd& v) {
  return {name, Eigen::MatrixXd(v.transpose()), CameraParameter::Shape::kList};
}

class WorldCamera {
 public:
  virtual ~WorldCamera() = default;

  // The Sturm class of every ray set this camera produces (if it has enough rays); std::nullopt for a
  // degenerate camera that has none (the EPI GLC, data_gen/epi_camera.h: all rays in one plane).
  virtual std::optional<CameraClass> camera_class() const = 0;

  // The plane (n, d), n unit, n . X = d in the camera frame, that every ray of the camera lies in, for
  // cameras whose rays are all coplanar (the EPI GLC); std::nullopt for the others. GenerateWorld then
  // draws the scene points where both views can see them (on that plane or on the line where the two
  // views' planes meet) and displaces points for noise within the plane.
  virtual std::optional<Eigen::Vector4d> RayPlane() const { return std::nullopt; }

  // The ray through `point` (camera frame). Free choices (which rig camera or mirror sees the
  // point, where on an axis the ray starts) are drawn from rng, unless `reuse` is given: then they
  // are taken from that earlier ray of this camera (the same rig camera, the same mirror), which is
  // how a displaced point gives a noisy version of a ray. Returns false if no ray of the camera
  // sees the point. Never aborts on any finite input.
  virtual bool RayThrough(const Eigen::Vector3d& point, const Ray* reuse, Random* rng, Ray* ray) const = 0;

  // Unit direction (camera frame) that a planar target should face the camera from, for cameras
  // that see only part of the sphere of directions; std::nullopt: any direction.
  virtual std::optional<Eigen::Vector3d> PreferredViewDirection() const { return std::nullopt; }

  // Pixel model: the pixel of a ray of this camera (camera frame), for pixel-match files.
  // The default camera has none.
  virtual bool HasPixelModel() const { return false; }
  virtual bool Project(const Ray& /*ray*/, Eigen::Vector2d* /*pixel*/) const { return false; }

  // x-slit parameters W, Y in the conventions of classify/canonical_frame.h (0 for other classes):
  // two finite slits: W = YZ/X (its sign is intrinsic), Y > 0; finite + infinite slit: W <= 0
  // (only |W| is intrinsic, MATH.md §5), Y = 0.
  virtual double xslit_w() const { return 0.0; }
  virtual double xslit_y() const { return 0.0; }

  // The camera's geometry for the ground-truth file, in the camera frame.
  virtual std::vector<CameraParameter> Parameters() const = 0;

  // canonical_from_local of the frame the rays are written in when WorldOptions::random_local_frames is
  // off: the identity (the camera frame itself) unless the camera is a camera model with a frame of its
  // own (data_gen/model_camera.h), whose rays, pixels and camera file are then in that frame.
  virtual Rigid3d DefaultCanonicalFromLocal() const { return Rigid3d::Identity(); }
  // The camera/ model the rays and the pixels of Project come from, for camera files
  // (camera/camera_file.h); nullptr if there is none. Its local frame is the frame of
  // DefaultCanonicalFromLocal.
  virtual const CameraModel* camera_model() const { return nullptr; }
  // The camera file (camera/camera_file.h) of a camera that has one but no camera/ model to write it from
  // (the EPI GLC: a "glc" file that GlcModel, and so ReadCameraFile, refuses as degenerate); std::nullopt
  // for the others. Its local frame is the frame of DefaultCanonicalFromLocal.
  virtual std::optional<std::string> CameraFileJson() const { return std::nullopt; }
};

// A set of pinholes, each with a centre, an orientation and a circular field of view: one pinhole
// (central), pinholes on a line (a stereo bar: axial) or a multi-camera rig (non-central). The
// class is given by the family that builds the set; data_gen/synthetic_world.h checks it on the rays.
struct PinholeElement {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  // frame_from_pinhole: the pinhole looks along its +z axis, frame_from_pinhole.col(2).
  Eigen::Matrix3d frame_from_pinhole = Eigen::Matrix3d::Identity();
  double max_view_angle_rad = M_PI;  // half-angle of the field of view; pi = omnidirectional
};

class PinholeSetCamera : public WorldCamera {
 public:
  // focal_px > 0 gives a pixel model (only for a single pinhole): x = f X/Z, y = f Y/Z in the
  // pinhole's frame, relative to the principal point.
  PinholeSetCamera(CameraClass camera_class, std::vector<PinholeElement> elements, double focal_px = 0.0);

  std::optional<CameraClass> camera_class() const override { return camera_class_; }
  // A pinhole that sees the point (|point - centre| >= kWorldMinClearance and inside its field of
  // view), drawn uniformly among those that do; with `reuse`, the pinhole whose centre is nearest
  // reuse->origin.
  bool RayThrough(const Eigen::Vector3d& point, const Ray* reuse, Random* rng, Ray* ray) const override;
  // The normalised mean of the optical axes (if nonzero).
  std::optional<Eigen::Vector3d> PreferredViewDirection() const override;
  bool HasPixelModel() const override { return focal_px_ > 0.0 && elements_.size() == 1; }
  // False for a ray not in front of the pinhole (Z <= 0 in its frame).
  bool Project(const Ray& ray, Eigen::Vector2d* pixel) const override;
  std::vector<CameraParameter> Parameters() const override;

  const std::vector<PinholeElement>& elements() const { return elements_; }

 private:
  bool Sees(const PinholeElement& e, const Eigen::Vector3d& point) const;

  CameraClass camera_class_;
  std::vector<PinholeElement> elements_;
  double focal_px_;
};

// Orthographic (telecentric) camera: rays along +e3 from the image plane z = image_plane_z, which
// lies behind the whole scene, so every point with z >= image_plane_z + kWorldMinClearance is seen.
class OrthographicCamera : public WorldCamera {
 public:
  explicit OrthographicCamera(double image_plane_z) : image_plane_z_(image_plane_z) {}

  std::optional<CameraClass> camera_class() const override { return CameraClass::kCentralInfinite; }
  // Origin (x, y, image_plane_z), direction +e3; `reuse` and rng are not needed.
  bool RayThrough(const Eigen::Vector3d& point, const Ray* reuse, Random* rng, Ray* ray) const override;
  std::optional<Eigen::Vector3d> PreferredViewDirection() const override { return Eigen::Vector3d::UnitZ(); }
  std::vector<CameraParameter> Parameters() const override;

 private:
  double image_plane_z_;
};

// A camera of ncsfm::testing's synthetic scenes (testing/synthetic_scene.h), whose geometry is
// already in its class's canonical frame: axial-infinite, x-slit (two finite slits), pushbroom
// (finite + infinite slit), random rays (a fresh origin per ray). `exact_w` is the x-slit W in the
// conventions of WorldCamera::xslit_w, as the family defines it (the perpendicular pushbroom has
// exactly W = 0, while SyntheticCamera::W() computes -cot(pi/2) = -6e-17). Rays whose origin is
// farther than max_origin_distance from the camera frame's origin are refused: the slits of a
// real camera are finite, and an x-slit ray almost parallel to a slit would otherwise start
// kilometres away (and turn the noise model's displacement, proportional to the range, into
// metres).
class SyntheticCameraAdapter : public WorldCamera {
 public:
  SyntheticCameraAdapter(const SyntheticCamera& camera, double exact_w, double max_origin_distance)
      : camera_(camera), exact_w_(exact_w), max_origin_distance_(max_origin_distance) {}

  std::optional<CameraClass> camera_class() const override { return camera_.camera_class; }
  // SyntheticCamera::RayThrough (which keeps points 0.3 m from the slits, the axis and the origin),
  // within max_origin_distance.
  bool RayThrough(const Eigen::Vector3d& point, const Ray* reuse, Random* rng, Ray* ray) const override;
  double xslit_w() const override { return exact_w_; }
  double xslit_y() const override { return camera_.Y(); }
  std::vector<CameraParameter> Parameters() const override;

  const SyntheticCamera& camera() const { return camera_; }

 private:
  std::vector<CameraParameter> ClassParameters() const;

  SyntheticCamera camera_;
  double exact_w_;
  double max_origin_distance_;
};

}  // namespace ncsfm

#endif  // NCSFM_DATA_GEN_WORLD_CAMERA_H_
