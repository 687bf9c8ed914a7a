#ifndef NCSFM_POSE_ANGULAR_ERROR_H_
#define NCSFM_POSE_ANGULAR_ERROR_H_

#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"

namespace ncsfm {

// Angular error (radians) of one correspondence under the pose cam2_from_cam1 (X2 = R X1 + t), with
// ray1 in view 1's frame and ray2 in view 2's. The point is triangulated (midpoint of the common
// perpendicular, in frame 2); the error is the larger of the two angles between a ray's direction and
// the direction from its origin to the point, i.e. angular errors measured from each ray's origin.
// A point behind either ray (depth <= 0) gives pi. Rays without depth (parallel after the motion) give
// the angle between ray 2's direction and ray 1's direction moved into frame 2.
double AngularError(const Rigid3d& cam2_from_cam1, const Ray& ray1, const Ray& ray2);

// Without cheirality: the distance between the two rays' lines (ray 1 moved into frame 2) divided by
// the larger |depth| of the closest points, i.e. the angle under which the gap is seen. For poses whose
// depth is not observable (orthographic cameras). Parallel rays: as AngularError.
double UnsignedAngularGap(const Rigid3d& cam2_from_cam1, const Ray& ray1, const Ray& ray2);

}  // namespace ncsfm

#endif  // NCSFM_POSE_ANGULAR_ERROR_H_
