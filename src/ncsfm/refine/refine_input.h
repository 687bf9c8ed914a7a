#ifndef NCSFM_REFINE_REFINE_INPUT_H_
#define NCSFM_REFINE_REFINE_INPUT_H_

// Input checks and solver settings shared by the refinements of this module (refine_relative_pose.h, refine_planar_relative_pose.h).

#include <vector>

#include <ceres/solver.h>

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

// The checks every refinement makes of its data: rays1 and rays2 of the same size, ValidateRefineRays on each
// ("ray of view 1", "ray of view 2"), ValidateInitialPose.
Status ValidateRefineData(const std::vector<Ray>& rays1, const std::vector<Ray>& rays2,
                          const Rigid3d& initial_cam2_from_cam1);

// Ceres' iteration limit, convergence tolerances and threads from a refinement's options (RefineOptions,
// PlanarRefineOptions: the fields of the same names), silent.
template <typename Options>
ceres::Solver::Options BasicSolverOptions(const Options& options) {
  ceres::Solver::Options solver_options;
  solver_options.max_num_iterations = options.max_num_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.num_threads = options.num_threads;
  solver_options.logging_type = ceres::SILENT;
  return solver_options;
}

}  // namespace internal
}  // namespace ncsfm

#endif  // NCSFM_REFINE_REFINE_INPUT_H_
