#ifndef NCSFM_GEOMETRY_GENERALIZED_ESSENTIAL_H_
#define NCSFM_GEOMETRY_GENERALIZED_ESSENTIAL_H_

#include <Eigen/Core>

#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"

namespace ncsfm {

// Sign and frame convention of every essential matrix in ncsfm (fixed here, once):
//   pose cam2_from_cam1: X2 = R X1 + t;  lines in Sturm's convention (b = a x p);
//   E = -[t]x R;  E_n = K T6(R, t) = [[E, R], [R, 0]];
//   constraint L2^T E_n L1 = 0 with L1 in the view-1 frame and L2 in the view-2 frame.
// Reduced matrices of the sub-classes are sub-blocks or products M2^T E_n M1 (MATH.md §2).

// E = -[t]x R.
Eigen::Matrix3d EssentialFromPose(const Rigid3d& cam2_from_cam1);
// The full 6x6 generalised essential matrix [[E, R], [R, 0]] of cam2_from_cam1.
Matrix6d GeneralizedEssentialFromPose(const Rigid3d& cam2_from_cam1);
// L2^T E_n L1.
inline double GeneralizedEpipolarResidual(const Matrix6d& e_n, const PluckerLine& l1, const PluckerLine& l2) {
  return l2.coordinates().dot(e_n * l1.coordinates());
}

}  // namespace ncsfm

#endif  // NCSFM_GEOMETRY_GENERALIZED_ESSENTIAL_H_
