#ifndef NCSFM_POSE_AXIS_SHIFT_H_
#define NCSFM_POSE_AXIS_SHIFT_H_

#include <vector>

#include <Eigen/Core>

#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"

namespace ncsfm {

// Axial cameras whose axes coincide after the motion (MATH.md §5: a rotation about the common axis, possibly
// flipping it, plus a shift s along it) cannot observe s: corresponding rays stay coplanar with the axis for
// every s, so the epipolar constraint and the ray-to-ray gaps do not depend on it. Cheirality does. With the
// pose cam2_from_cam1 (X2 = R X1 + t) changed to t + s a (a: the axis direction in view 2's frame), the
// midpoint triangulation of a correspondence (geometry/triangulation.h) has both depths AFFINE in s, so the
// shifts that put its point in front of both rays form an open interval (possibly empty or unbounded). The
// shifts that put the most points in front are then an interval too, and any shift in it is as consistent
// with the data as the truth (which lies in it for noiseless data without outliers).

struct AxisShiftChoice {
  // Offset to add along the axis (t += shift * a): 0 if the current pose already lies in the best interval;
  // otherwise its midpoint, or, if it is unbounded on one side, its finite end moved inwards by the spread of
  // all the intervals' finite ends (a scale taken from the data; |end|, or 1, if that spread is zero).
  double shift = 0.0;
  // The best interval of offsets (relative to the current pose), lower < upper; +-infinity if unbounded.
  double lower = 0.0;
  double upper = 0.0;
  int num_in_front = 0;  // correspondences in front of both rays for offsets inside the interval
  int num_tested = 0;    // correspondences with depth (rays not parallel within parallel_tol)
};

// Computes the best interval over the correspondences (all of them if `subset` is null, else those indexed).
// Rays in the frames the pose refers to (view 1's and view 2's); `axis_in_view2` need not be unit (the shift
// is then in units of its length). Returns false (choice untouched) if the axis is zero or non-finite or no
// correspondence has depth. The ordering of equally good intervals is deterministic: the one containing the
// current pose, else the widest, else the lowest.
bool ChooseShiftAlongAxis(const Rigid3d& cam2_from_cam1, const Eigen::Vector3d& axis_in_view2,
                          const std::vector<Ray>& rays1, const std::vector<Ray>& rays2, const std::vector<int>* subset,
                          AxisShiftChoice* choice, double parallel_tol = 1e-9);

// True if cam2_from_cam1 maps view 1's axis onto view 2's axis within the tolerances, for CANONICAL axial
// frames (the axis is the z axis through the origin in both views, classify/canonical_frame.h): R e3 = ±e3 to
// within angle_tol radians and |(t1, t2)| <= offset_tol.
bool AxesCoincideCanonical(const Rigid3d& cam2_from_cam1, double angle_tol, double offset_tol);

}  // namespace ncsfm

#endif  // NCSFM_POSE_AXIS_SHIFT_H_
