#ifndef NCSFM_DATA_GEN_MODEL_CAMERA_H_
#define NCSFM_DATA_GEN_MODEL_CAMERA_H_

// A WorldCamera backed by a camera model of ncsfm/camera (camera_model.h): a fisheye, a General Linear
// Camera, a generic per-pixel grid, a rig of models, any model with a projection. The data_gen families
// of those models are built in data_gen/families.cc and data_gen/model_families.h.
//
// Frames. The model works in its own LOCAL frame (a GLC's two-plane frame, a grid's calibration frame, a
// rig's frame); the WorldCamera interface works in the CAMERA frame, which is the canonical frame of the
// model's class: X_cam = C X_model with C = model.canonical_frame().canonical_from_local (MATH.md §6). A
// point is seen if the model projects it (ProjectionStatus::kOk: in front, inside the image) and is then
// seen along the model's ray of that pixel, so every ray (noisy ones included) is a ray of the model and
// is exactly of the model's class. When random_local_frames is off, the rays are written in the model's
// frame (DefaultCanonicalFromLocal = C), so that the model's PixelToRay of a written pixel is the
// written ray and a camera file of the model (WorldCamera::camera_model) describes the data.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "data_gen/world_camera.h"
#include "ncsfm/camera/camera_model.h"

namespace ncsfm {

// Largest distance between a point and the model's ray of the point's pixel, relative to the point's
// distance from the ray's origin, for the point to count as seen along that ray. Closed-form
// projections (GLC, pinhole) meet it to round-off; iterative ones (generic grid: 1e-10 in unit
// direction, fisheye) too.
inline constexpr double kModelRayThroughTolerance = 1e-8;

// True if the camera's ray `local` (from a pixel) sees the point p (same frame as the ray): p lies at least
// kWorldMinClearance along it and within kModelRayThroughTolerance of it. *ray is then `local` moved by
// out_from_local (and must be finite).
bool AcceptRayThrough(const Ray& local, const Eigen::Vector3d& p, const Rigid3d& out_from_local, Ray* ray);

class ModelWorldCamera : public WorldCamera {
 public:
  // nullptr (with *error) if `model` is null. `parameters` are extra named values for the truth file
  // (how the model was made), written after the model's own. `preferred_view_direction` (camera frame)
  // is what PreferredViewDirection returns; std::nullopt: the direction of the ray of the image centre.
  static std::unique_ptr<ModelWorldCamera> Create(std::shared_ptr<const CameraModel> model,
                                                  std::vector<CameraParameter> parameters,
                                                  std::optional<Eigen::Vector3d> preferred_view_direction,
                                                  std::string* error);

  std::optional<CameraClass> camera_class() const override { return frame_.camera_class; }
  // The model's ray of the point's pixel (camera frame); false unless the point projects (kOk, inside
  // the image), lies at least kWorldMinClearance in front of the ray's origin and within
  // kModelRayThroughTolerance of the ray. A rig (camera/rig.h) chooses uniformly (rng) among its
  // cameras that see the point, or with `reuse` takes the camera whose centre is nearest
  // reuse->origin; other models have no free choice (`reuse` and rng are not needed).
  bool RayThrough(const Eigen::Vector3d& point, const Ray* reuse, Random* rng, Ray* ray) const override;
  // The direction given to Create, else the direction of the ray of the image centre (camera frame).
  std::optional<Eigen::Vector3d> PreferredViewDirection() const override;
  bool HasPixelModel() const override { return true; }
  // The pixel whose ray is `ray` (camera frame; for a rig: in the camera whose centre is nearest the
  // ray's origin); false if the model's ray of that pixel differs from `ray` by more than round-off.
  bool Project(const Ray& ray, Eigen::Vector2d* pixel) const override;
  double xslit_w() const override { return frame_.w; }
  double xslit_y() const override { return frame_.y; }
  // The image size ("width", "height"), every model parameter by name (CameraModel::ParamNames), the
  // extra parameters, for a rig the camera centres ("centres", camera frame), and
  // "model_canonical_from_local_rotation" / "..._translation" (C).
  std::vector<CameraParameter> Parameters() const override;
  Rigid3d DefaultCanonicalFromLocal() const override { return frame_.canonical_from_local; }
  const CameraModel* camera_model() const override { return model_.get(); }

 private:
  ModelWorldCamera(std::shared_ptr<const CameraModel> model, std::vector<CameraParameter> parameters,
                   std::optional<Eigen::Vector3d> preferred_view_direction);
  // The pixel (model image coordinates) of `point_local` (model frame) as seen by rig camera
  // `rig_camera` (-1: the model is not a rig), if it projects inside that camera's image.
  bool PixelOf(const Eigen::Vector3d& point_local, int rig_camera, Eigen::Vector2d* pixel) const;
  // The rig camera whose centre is nearest `origin_local` (model frame; -1 if the model is not a rig).
  int NearestRigCamera(const Eigen::Vector3d& origin_local) const;

  std::shared_ptr<const CameraModel> model_;
  std::vector<CameraParameter> parameters_;
  std::optional<Eigen::Vector3d> preferred_view_direction_;
  CanonicalFrame frame_;
  Rigid3d local_from_canonical_;
  std::vector<Eigen::Vector3d> rig_centres_;  // model (rig) frame; empty if the model is not a rig
};

}  // namespace ncsfm

#endif  // NCSFM_DATA_GEN_MODEL_CAMERA_H_
