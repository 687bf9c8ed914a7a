#ifndef NCSFM_REFINE_REFINE_INPUT_H_
#define NCSFM_REFINE_REFINE_INPUT_H_

// Input checks shared by the refinements of this module (refine_relative_pose.h, refine_planar_relative_pose.h).

#include <vector>

#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/util/status.h"

namespace ncsfm {
namespace internal {

// kInvalidArgument naming the first ray with a non-finite origin or direction or a zero direction, e.g. "ray of
// view 1 7 has a zero direction" for view = "ray of view 1"; Ok otherwise.
Status ValidateRefineRays(const std::vector<Ray>& rays, const char* view);

// kInvalidArgument if the pose is not finite or its rotation is not orthonormal (|R^T R - I|_F > 1e-6) with
// det +1; Ok otherwise.
Status ValidateInitialPose(const Rigid3d& initial_cam2_from_cam1);

}  // namespace internal
}  // namespace ncsfm

#endif  // NCSFM_REFINE_REFINE_INPUT_H_
