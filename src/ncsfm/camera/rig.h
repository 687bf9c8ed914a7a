#ifndef NCSFM_CAMERA_RIG_H_
#define NCSFM_CAMERA_RIG_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/camera/camera_model.h"
#include "ncsfm/geometry/rigid3.h"

namespace ncsfm {

// Tolerances of the rig's class (all relative, dimensionless):
//   finite centres coincide   if max_i |c_i - mean| <= relative_tolerance * max_i |c_i|
//                             (the round-off scale of centres computed as -R^T t);
//   finite centres collinear  if every centre is within relative_tolerance * D of the line through the two
//                             centres furthest apart (D their distance);
//   infinite centres (orthographic cameras' directions d_i, unit) coincide if |d_i x d_0| <= relative_tolerance,
//                             and span one line at infinity if |d_i . n| <= relative_tolerance with n the unit
//                             normal of the two most different directions;
//   a line of finite centres contains the infinite centre d if |u x d| <= relative_tolerance (u its unit direction).
struct RigClassOptions {
  double relative_tolerance = 1e-9;
  bool IsValid(std::string* error) const;
};

// The Sturm class of the union of the rays of central cameras, from their centres: finite centres c_i
// (pinhole, fisheye) and centres at infinity d_i (orthographic cameras: every ray along d_i). The lines
// meeting every ray are the lines through every centre, so:
//   one centre (finite / at infinity)                     -> central finite / central infinite;
//   all finite centres on one line, any infinite centres  -> axial finite (the line through them; with a
//     the line's point at infinity                           single finite centre, the line along d);
//   only infinite centres, spanning one line at infinity   -> axial infinite (rays ⟂ n);
//   otherwise                                              -> non-central (identity frame).
// Returns the canonical frame of that class (MATH.md §6), built from the centres with the
// CanonicalFrame* constructors. Requires at least one centre.
CanonicalFrame CanonicalFrameOfCentres(const std::vector<Eigen::Vector3d>& finite_centres,
                                       const std::vector<Eigen::Vector3d>& infinite_directions,
                                       const RigClassOptions& options);

// A multi-camera rig: N central cameras (pinhole, fisheye, orthographic, ...) rigidly mounted, with
// extrinsics cam_from_rig[i]: X_cam_i = R_i X_rig + t_i. The rig's local frame is the rig frame, and every
// ray is returned in it.
//
// Pixels: the clean API addresses a camera explicitly, PixelToRay(camera, pixel) / Project(camera, point).
// So that a rig is also a CameraModel (one "image" per rig, as pixel matches of stitched frames give), its
// image is the cameras' images stacked vertically in order: camera i occupies rows
// [row_offset(i) - 0.5, row_offset(i) + height_i - 0.5) with row_offset(i) = sum_{j<i} height_j, and columns
// [-0.5, width_i - 0.5]. RigPixel / CameraPixel convert. width() is the largest camera width, height() the sum.
// The class comes from the centres' geometry (CanonicalFrameOfCentres) and is computed once, at Create.
// Params() is the concatenation of the cameras' Params() (names prefixed "camera<i>."); the extrinsics are
// accessed through cam_from_rig.
class RigModel : public CameraModel {
 public:
  // Fails (nullptr, *error) if there are no cameras, the counts differ, a camera is null or not central, or
  // an extrinsic rotation is not a rotation (|R^T R - I| > 1e-9, det < 0) or is not finite.
  static std::unique_ptr<RigModel> Create(std::vector<std::unique_ptr<CameraModel>> cameras,
                                          const std::vector<Rigid3d>& cams_from_rig, const RigClassOptions& options,
                                          std::string* error);

  int num_cameras() const { return static_cast<int>(cameras_.size()); }
  const CameraModel& camera(int i) const { return *cameras_.at(i); }
  const Rigid3d& cam_from_rig(int i) const { return cams_from_rig_.at(i); }
  const RigClassOptions& options() const { return options_; }
  int row_offset(int i) const { return row_offsets_.at(i); }

  // Camera i's pixel -> rig image pixel (adds the row offset).
  Eigen::Vector2d RigPixel(int camera, const Eigen::Vector2d& camera_pixel) const;
  // Rig image pixel -> (camera, that camera's pixel); false if the pixel is in no camera's image.
  bool CameraPixel(const Eigen::Vector2d& rig_pixel, int* camera, Eigen::Vector2d* camera_pixel) const;

  // Camera `camera`'s ray for its pixel, in the rig frame. False for a bad index or no ray.
  bool PixelToRay(int camera, const Eigen::Vector2d& camera_pixel, Ray* ray) const;
  // Projection of a rig-frame point into camera `camera` (its own pixel coordinates).
  ProjectionStatus Project(int camera, const Eigen::Vector3d& point_in_rig, Eigen::Vector2d* camera_pixel) const;

  std::string model_name() const override { return "rig"; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  // Rig image pixel -> ray in the rig frame.
  bool PixelToRay(const Eigen::Vector2d& rig_pixel, Ray* ray) const override;
  // The rig image pixel of the lowest-index camera that sees the point inside its image (kOk). Otherwise
  // kNotConverged if some camera did not converge, else kOutsideImage if some camera had it in front of
  // it, else kBehind or kNotSupported; *pixel is written only for kOk.
  ProjectionStatus Project(const Eigen::Vector3d& point_in_rig, Eigen::Vector2d* rig_pixel) const override;
  CameraClass camera_class() const override { return frame_.camera_class; }
  CanonicalFrame canonical_frame() const override { return frame_; }
  std::vector<std::string> ParamNames() const override;
  std::vector<double> Params() const override;
  bool SetParams(const std::vector<double>& params, std::string* error) override;
  std::unique_ptr<CameraModel> Clone() const override;

 private:
  RigModel() = default;

  std::vector<std::unique_ptr<CameraModel>> cameras_;
  std::vector<Rigid3d> cams_from_rig_;
  std::vector<Rigid3d> rig_from_cams_;
  std::vector<int> row_offsets_;
  RigClassOptions options_;
  CanonicalFrame frame_;
  int width_ = 0;
  int height_ = 0;
};

}  // namespace ncsfm

#endif  // NCSFM_CAMERA_RIG_H_
