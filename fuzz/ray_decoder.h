#ifndef NCSFM_FUZZ_RAY_DECODER_H_
#define NCSFM_FUZZ_RAY_DECODER_H_

// Decodes fuzz bytes into ray sets that reach every branch of the class detector and the two-view
// solver: rays of each Sturm class (and of the degenerate configurations between them) built from
// decoded geometry, mixed with duplicated, re-parameterised, perturbed and free rays. All numbers come
// from FuzzedDataReader, so the geometry itself may be huge, tiny, subnormal or (rarely) NaN / inf.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "fuzz_support.h"
#include "ncsfm/geometry/plucker_line.h"

namespace ncsfm {
namespace fuzzing {

// The configuration a camera's rays are built in (local frame). p, u: a point and a direction
// (the centre, the common direction, the axis or first slit); q, v: the second slit (q, v), the normal n = v
// of an infinite axis or slit, or the second spanning direction of a plane.
enum class RayStructure {
  kFree,               // no structure (non-central)
  kThroughPoint,       // all rays through p (central, finite centre)
  kParallel,           // all rays along u (central, centre at infinity)
  kMeetLine,           // all rays meet the line (p, u) (axial, finite axis)
  kPerpendicular,      // all rays perpendicular to v (axial, axis at infinity)
  kMeetTwoLines,       // all rays meet (p, u) and (q, v) (x-slit, two finite slits)
  kMeetLineAndInfinite,  // all rays meet (p, u) and are perpendicular to v (pushbroom)
  kInPlane,            // all rays in the plane through p spanned by u and v (degenerate, EPI-like)
  kOneLine,            // every ray is the line (p, u) (degenerate)
};
inline constexpr int kNumRayStructures = 9;

struct CameraGeometry {
  RayStructure structure = RayStructure::kFree;
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), u = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d q = Eigen::Vector3d::UnitX(), v = Eigen::Vector3d::UnitY();
};

// One structure byte, then p, u, q, v.
CameraGeometry DecodeGeometry(FuzzedDataReader* in);

// A ray of the camera `geometry` that passes through the point x (up to the structure's own
// degeneracies): origin and direction follow the structure, the origin's distance from x along the ray
// is decoded. For kFree the origin is decoded and the direction points at x; for kInPlane, x is first
// projected onto the plane.
Ray RayThrough(const CameraGeometry& geometry, const Eigen::Vector3d& x, FuzzedDataReader* in);

// Decodes rays until the input is exhausted or max_rays are made. Per ray, one op byte:
// 0: duplicate an earlier ray; 1: the same line as an earlier ray with the origin moved along it and the
// direction rescaled; 2: an earlier ray perturbed by a decoded amount; 3: a free ray (an outlier);
// otherwise RayThrough(geometry, decoded point).
std::vector<Ray> DecodeRays(const CameraGeometry& geometry, std::size_t max_rays, FuzzedDataReader* in);

}  // namespace fuzzing
}  // namespace ncsfm

#endif  // NCSFM_FUZZ_RAY_DECODER_H_
