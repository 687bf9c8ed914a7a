#ifndef NCSFM_TESTS_CAMERA_CAMERA_TEST_UTIL_H_
#define NCSFM_TESTS_CAMERA_CAMERA_TEST_UTIL_H_

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "ncsfm/camera/camera_model.h"
#include "ncsfm/classify/canonical_frame.h"

namespace ncsfm {
namespace testing_util {

// Reduced-form residual (MATH.md §2) of a local-frame ray in the canonical frame `f` (unit direction, so the
// residual is in length units), as in tests/classify/canonical_frame_test.cc.
inline double ReducedFormResidual(const CanonicalFrame& f, const Ray& local_ray) {
  const PluckerLine l = local_ray.ToPlucker().Transformed(f.canonical_from_local).Normalized();
  const Eigen::Vector3d& a = l.direction();
  const Eigen::Vector3d& b = l.moment();
  switch (f.camera_class) {
    case CameraClass::kCentralFinite: return b.norm();
    case CameraClass::kCentralInfinite: return a.head<2>().norm();
    case CameraClass::kAxialFinite: return std::abs(b.z());
    case CameraClass::kAxialInfinite: return std::abs(a.x());
    case CameraClass::kXSlitFiniteFinite: return std::abs(b.z()) + std::abs(b.x() - (f.w * a.x() - f.y * a.z()));
    case CameraClass::kXSlitFiniteInfinite: return std::abs(b.z()) + std::abs(a.z() - f.w * a.y());
    case CameraClass::kNonCentral: return 0.0;
  }
  return 1.0;
}

struct RoundTripStats {
  int num_rays = 0;             // pixels with a ray
  int num_projected = 0;        // points that projected (kOk)
  double max_pixel_error = 0.0; // |Project(point on ray(pixel)) - pixel|
  double max_class_residual = 0.0;
  double max_direction_norm_error = 0.0;  // | |d| - 1 |
};

// Pixels on an n x n lattice strictly inside the image (margin in pixels); for each, its ray, points at the
// given distances along the ray, and their projections.
inline RoundTripStats RoundTrip(const CameraModel& cam, int n, double margin, const std::vector<double>& distances) {
  RoundTripStats stats;
  const CanonicalFrame frame = cam.canonical_frame();
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector2d pixel(margin + (cam.width() - 1 - 2 * margin) * (j + 0.37) / n,
                                  margin + (cam.height() - 1 - 2 * margin) * (i + 0.61) / n);
      Ray ray;
      if (!cam.PixelToRay(pixel, &ray)) continue;
      ++stats.num_rays;
      stats.max_class_residual = std::max(stats.max_class_residual, ReducedFormResidual(frame, ray));
      stats.max_direction_norm_error = std::max(stats.max_direction_norm_error, std::abs(ray.direction.norm() - 1.0));
      for (double s : distances) {
        Eigen::Vector2d back;
        if (cam.Project(ray.origin + s * ray.direction, &back) != ProjectionStatus::kOk) continue;
        ++stats.num_projected;
        stats.max_pixel_error = std::max(stats.max_pixel_error, (back - pixel).norm());
      }
    }
  }
  return stats;
}

}  // namespace testing_util
}  // namespace ncsfm

#endif  // NCSFM_TESTS_CAMERA_CAMERA_TEST_UTIL_H_
