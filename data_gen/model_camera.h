#ifndef NCSFM_DATA_GEN_MODEL_CAMERA_H_
#define NCSFM_DATA_GEN_MODEL_CAMERA_H_

// A WorldCamera backed by a camera model of ncsfm/camera (camera_model.h): a General Linear Camera, a
// generic per-pixel grid, any model with a projection. The data_gen families of those models are built
// in data_gen/model_families.h.
//
// Frames. The model works in its own LOCAL frame (a GLC's two-plane frame, a grid's calibration frame);
// the WorldCamera interface works in the CAMERA frame, which is the canonical frame of the model's class:
// X_cam = C X_model with C = model.canonical_frame().canonical_from_local (MATH.md §6). A point is seen if
// the model projects it (ProjectionStatus::kOk: in front, inside the image) and is then seen along the
// model's ray of that pixel, so every ray (noisy ones included) is a ray of the model and is exactly of
// the model's class. When random_local_frames is off, the rays are written in the model's frame
// (DefaultCanonicalFromLocal = C), so that the model's PixelToRay of a written pixel is the written ray
// and a camera file of the model (WorldCamera::Model) describes the data.

#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "data_gen/world_camera.h"
#include "ncsfm/camera/camera_model.h"

namespace ncsfm {

// Largest distance between a point and the model's ray of the point's pixel, relative to the point's
// distance from the ray's origin, for the point to count as seen along that ray. Closed-form
// projections (GLC) meet it to round-off; iterative ones (generic grid: 1e-10 in unit direction) too.
inline constexpr double kModelRayThroughTolerance = 1e-8;

class ModelWorldCamera : public WorldCamera {
 public:
  // `model` must be non-null; `parameters` are extra named values for the truth file (how the model was
  // made), written after the model's own.
  ModelWorldCamera(std::unique_ptr<CameraModel> model, std::vector<CameraParameter> parameters);

  CameraClass camera_class() const override { return frame_.camera_class; }
  // The model's ray of the point's pixel (camera frame); false unless the point projects (kOk), lies at
  // least kWorldMinClearance in front of the ray's origin and within kModelRayThroughTolerance of the
  // ray. The ray depends on the point only (`reuse` and rng are not needed).
  bool RayThrough(const Eigen::Vector3d& point, const Ray* reuse, Random* rng, Ray* ray) const override;
  // The direction of the ray of the image centre.
  std::optional<Eigen::Vector3d> PreferredViewDirection() const override;
  bool HasPixelModel() const override { return true; }
  // The pixel of a point on the ray (at kWorldMinClearance from its origin), in the model's image.
  bool Project(const Ray& ray, Eigen::Vector2d* pixel) const override;
  double xslit_w() const override { return frame_.w; }
  double xslit_y() const override { return frame_.y; }
  // The image size ("width", "height"), every model parameter by name (CameraModel::ParamNames), the
  // extra parameters, and "model_canonical_from_local_rotation" / "..._translation" (C).
  std::vector<CameraParameter> Parameters() const override;
  Rigid3d DefaultCanonicalFromLocal() const override { return frame_.canonical_from_local; }
  const CameraModel* Model() const override { return model_.get(); }

 private:
  std::unique_ptr<CameraModel> model_;
  std::vector<CameraParameter> parameters_;
  CanonicalFrame frame_;
  Rigid3d local_from_canonical_;
};

}  // namespace ncsfm

#endif  // NCSFM_DATA_GEN_MODEL_CAMERA_H_
