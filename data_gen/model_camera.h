#ifndef NCSFM_DATA_GEN_MODEL_CAMERA_H_
#define NCSFM_DATA_GEN_MODEL_CAMERA_H_

// A WorldCamera backed by one of the camera module's pixel models (camera/camera_model.h), so that
// a synthetic world comes with a camera file (camera/camera_file.h) and pixel matches that the
// calibration tool turns back into exactly the written rays.
//
// Every ray is the model's ray of a pixel: RayThrough(point) projects the point (camera frame =
// the model's local frame) and returns PixelToRay of that pixel; Project(ray) gives the pixel back.
// The model's local frame must be the canonical frame of its class (data_gen/world_camera.h), which
// the constructor checks.

#include <memory>
#include <optional>
#include <vector>

#include "data_gen/world_camera.h"
#include "ncsfm/camera/camera_model.h"

namespace ncsfm {

class ModelWorldCamera : public WorldCamera {
 public:
  // nullptr (with *error) if the model's canonical_from_local is not the identity (within 1e-12) or
  // its class is not one WorldCamera supports with that frame.
  static std::unique_ptr<ModelWorldCamera> Create(std::shared_ptr<const CameraModel> model,
                                                  std::optional<Eigen::Vector3d> preferred_view_direction,
                                                  std::string* error);

  CameraClass camera_class() const override { return model_->camera_class(); }
  // The model's ray of the point's pixel, if the point projects inside the image (kOk), the ray is
  // defined there, the point lies on its half-line at >= kWorldMinClearance from its origin. A rig
  // (camera/rig.h) chooses uniformly among its cameras that see the point, or with `reuse` the
  // camera whose centre is nearest reuse->origin; other models have no free choice.
  bool RayThrough(const Eigen::Vector3d& point, const Ray* reuse, Random* rng, Ray* ray) const override;
  std::optional<Eigen::Vector3d> PreferredViewDirection() const override { return preferred_view_direction_; }
  bool HasPixelModel() const override { return true; }
  // The pixel whose ray is `ray` (for a rig: in the camera whose centre is the ray's origin); false if
  // the model's ray of that pixel differs from `ray` by more than round-off.
  bool Project(const Ray& ray, Eigen::Vector2d* pixel) const override;
  // The model's scalar parameters (CameraModel::ParamNames/Params), its image size and, for a rig,
  // the camera centres (rig frame).
  std::vector<CameraParameter> Parameters() const override;
  const CameraModel* camera_model() const override { return model_.get(); }

 private:
  ModelWorldCamera(std::shared_ptr<const CameraModel> model, std::optional<Eigen::Vector3d> preferred);
  // The pixel (model image coordinates) of `point` as seen by rig camera `rig_camera` (-1: not a rig).
  bool PixelOf(const Eigen::Vector3d& point, int rig_camera, Eigen::Vector2d* pixel) const;
  // The rig camera whose centre is nearest `origin` (-1 if the model is not a rig).
  int NearestRigCamera(const Eigen::Vector3d& origin) const;

  std::shared_ptr<const CameraModel> model_;
  std::optional<Eigen::Vector3d> preferred_view_direction_;
  std::vector<Eigen::Vector3d> rig_centres_;  // rig frame; empty if the model is not a rig
};

}  // namespace ncsfm

#endif  // NCSFM_DATA_GEN_MODEL_CAMERA_H_
