#ifndef NCSFM_CAMERA_GENERIC_GRID_H_
#define NCSFM_CAMERA_GENERIC_GRID_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/camera/camera_model.h"
#include "ncsfm/camera/ray_grid.h"
#include "ncsfm/classify/classify_rays.h"

namespace ncsfm {

struct GenericGridOptions {
  // The declared class must fit the node rays: each node ray's reduced-form residual (MATH.md §2, unit
  // direction, in the declared canonical frame; length units) must be <= class_tolerance * scale, where scale
  // is the largest magnitude among the node origins and the canonical frame's translation.
  double class_tolerance = 1e-6;
  int max_projection_iterations = 50;
  bool IsValid(std::string* error) const;
};

// A generic camera: a grid of calibrated rays (RayGrid), interpolated between the nodes.
//
// Interpolation: bicubic Catmull-Rom (C1, reproduces quadratics, error O(h^3) in the node spacing h), tensor
// product over the grid, with ghost nodes beyond the border extrapolated quadratically (linearly on a 2-node
// axis) so the accuracy holds up to the border. Pixels outside the node rectangle
// [x0, x0 + (num_cols - 1) dx] x [y0, y0 + (num_rows - 1) dy] have no ray.
//
// What is interpolated is NOT raw Plücker coordinates but, in the declared class's canonical frame, the
// class's own coordinates of each node ray, so that every interpolated ray belongs to the class exactly:
//   central finite:     direction (the line passes through the centre);
//   central infinite:   origin, with the direction fixed to ±e3;
//   axial finite:       where the ray meets the axis (height h on the z axis) and its direction;
//   axial infinite:     origin and direction, with the direction's e1 component dropped;
//   x-slit (2 finite):  where the ray meets each slit (the line through the two points);
//   x-slit (fin + inf): where it meets the finite slit and its direction, projected onto a3 = W a2;
//   non-central:        origin and direction.
// The origins are interpolated too and the returned origin is the interpolated origin projected onto the
// interpolated line (so it stays where the light reaches the camera, e.g. on a mirror). Node rays parallel to
// an axis or slit (meeting it at infinity) cannot be represented this way and are rejected by Create.
//
// Class: declared (a CanonicalFrame built with the CanonicalFrame* constructors, e.g. from a camera file) and
// checked against the node rays at Create; CanonicalFrameNonCentral() declares nothing (always valid).
// Project is iterative: the best node ray (coarse search) then damped Gauss-Newton on the pixel, minimising
// |unit(X - o(p)) - d(p)|. If that does not reach 1e-10: kBehind if the point is behind the best ray found,
// else kOutsideImage if the optimum is on the node rectangle's border, else kNotConverged.
// There are no scalar parameters (Params() is empty).
class GenericGridModel : public CameraModel {
 public:
  static std::unique_ptr<GenericGridModel> Create(int width, int height, RayGrid grid, const CanonicalFrame& declared,
                                                  const GenericGridOptions& options, std::string* error);
  // For grids that declare no class: the class and its frame are computed once from the node rays
  // (ClassifyRays with `classify`). If the detected class's geometry does not pass Create's check at
  // options.class_tolerance, or the node rays are degenerate for the detector, the grid is non-central.
  static std::unique_ptr<GenericGridModel> CreateWithDetectedClass(int width, int height, RayGrid grid,
                                                                   const GenericGridOptions& options,
                                                                   const ClassifyOptions& classify, std::string* error);

  const RayGrid& grid() const;
  const GenericGridOptions& options() const;

  std::string model_name() const override { return "generic_grid"; }
  int width() const override;
  int height() const override;
  bool PixelToRay(const Eigen::Vector2d& pixel, Ray* ray) const override;
  ProjectionStatus Project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const override;
  CameraClass camera_class() const override;
  CanonicalFrame canonical_frame() const override;
  std::vector<std::string> ParamNames() const override { return {}; }
  std::vector<double> Params() const override { return {}; }
  bool SetParams(const std::vector<double>& params, std::string* error) override;
  std::unique_ptr<CameraModel> Clone() const override;

 private:
  struct Data;
  explicit GenericGridModel(std::shared_ptr<const Data> data) : data_(std::move(data)) {}
  // The interpolated ray at continuous grid coordinates (g = (pixel - origin) / spacing), no domain check.
  bool RayAtGrid(double gx, double gy, Ray* ray) const;
  // The same ray in the canonical frame of the class: origin and unit direction.
  bool CanonicalRayAtGrid(double gx, double gy, Eigen::Vector3d* origin, Eigen::Vector3d* direction) const;

  std::shared_ptr<const Data> data_;  // immutable, shared by clones
};

}  // namespace ncsfm

#endif  // NCSFM_CAMERA_GENERIC_GRID_H_
