#ifndef NCSFM_CLASSIFY_CANONICAL_FRAME_H_
#define NCSFM_CLASSIFY_CANONICAL_FRAME_H_

#include <Eigen/Core>

#include "ncsfm/classify/camera_class.h"
#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"

namespace ncsfm {

// A camera's class together with the canonical local frame that class allows (MATH.md §6) and the
// geometry that defines it, all in the camera's local frame.
//
// canonical_from_local is C: X_can = R_c X_loc + t_c, and rays move as L_can = T6(C) L_loc. In the
// canonical frame the rays take the reduced forms of MATH.md §2:
//   central-finite:         centre at the origin (b = 0);
//   central-infinite:       centre (0,0,1,0): all rays along ±e3 (a1 = a2 = 0);
//   axial-finite:           axis = z axis (b3 = 0);
//   axial-infinite:         axis = (0,0,0,1,0,0): rays ⟂ e1 (a1 = 0);
//   x-slit-finite-finite:   slit A = z axis, slit B through (0, Y, 0) along (X, 0, Z), W = YZ/X
//                           (b3 = 0, b1 = W a1 - Y a3);
//   x-slit-finite-infinite: slit A = z axis, infinite slit (0,0,0,0,cos th, sin th), W = -cot th
//                           (b3 = 0, a3 = W a2);
//   non-central:            any frame (identity unless stated).
struct CanonicalFrame {
  CameraClass camera_class = CameraClass::kNonCentral;
  Rigid3d canonical_from_local;
  // x-slit parameters in the canonical frame (0 for other classes). Y > 0. The sign of W is intrinsic for
  // two finite slits; for finite + infinite it depends on the orientation chosen for the infinite slit.
  double w = 0.0;
  double y = 0.0;
  // Defining geometry in the local frame, where the class has it:
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();     // central-finite: the centre
  Eigen::Vector3d direction = Eigen::Vector3d::Zero();  // central-infinite: common ray direction (unit)
  PluckerLine axis;          // axial: the axis (a = 0 for an infinite axis); x-slit: the finite slit A
  PluckerLine second_axis;   // x-slit: slit B, or the infinite slit (0, n)
};

}  // namespace ncsfm

#endif  // NCSFM_CLASSIFY_CANONICAL_FRAME_H_
