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

// Canonical frames built from a class's defining geometry (MATH.md §6), in the camera's local frame.
// Each returns false (and leaves *frame untouched) if the geometry does not define that class:
// zero or non-finite directions, two slits that meet or are parallel, and so on.
// The free parts of the frame (rotation about an axis, shift along it) are fixed as documented.

// Centre c -> origin; R_c = I.
bool CanonicalFrameCentralFinite(const Eigen::Vector3d& centre, CanonicalFrame* frame);
// Common ray direction d -> +e3 (R_c's third row is d/|d|); t_c = 0.
bool CanonicalFrameCentralInfinite(const Eigen::Vector3d& direction, CanonicalFrame* frame);
// Finite axis -> z axis: z = d/|d|, x = any unit vector ⟂ z (d.unitOrthogonal()), t_c = -R_c p0.
bool CanonicalFrameAxialFinite(const PluckerLine& axis, CanonicalFrame* frame);
// Infinite axis (0, n), i.e. all rays ⟂ n: R_c's first row is n/|n|; t_c = 0.
bool CanonicalFrameAxialInfinite(const Eigen::Vector3d& n, CanonicalFrame* frame);
// Two finite slits A, B (skew): common perpendicular with feet pA, pB; z = dA, y = (pB - pA)/|pB - pA|,
// x = y x z, t_c = -R_c pA; Y = |pB - pA|, (X, 0, Z) = R_c dB, W = YZ/X. Fails if the slits meet, are
// parallel, or if X = 0 (W = YZ/X undefined: B's direction has no x component in that frame).
bool CanonicalFrameXSlit(const PluckerLine& slit_a, const PluckerLine& slit_b, CanonicalFrame* frame);
// Finite slit A plus infinite slit (0, n) (rays ⟂ n): z = dA, y = (n - (n.z) z)/|...| (any unit vector ⟂ z
// if n ∥ A, the perpendicular pushbroom, W = 0), x = y x z, t_c = -R_c p0(A); n_c = R_c n, W = -n_c2/n_c3.
// Fails if n ⟂ A (the slits meet: no x-slit). Only |W| is intrinsic (MATH.md §5: rotating the frame by
// pi about z flips W); the convention here is n_c = (0, n_c2 >= 0, n_c3 > 0), so W = -n_c2/n_c3 <= 0.
bool CanonicalFrameXSlitInfinite(const PluckerLine& slit_a, const Eigen::Vector3d& n, CanonicalFrame* frame);
// Non-central: identity.
CanonicalFrame CanonicalFrameNonCentral();

// X-slit-finite-infinite: the unit normal of the plane the ray directions are parallel to (the infinite slit
// (0, n)), in the canonical frame: n_c = (0, -W, 1) / sqrt(1 + W^2), from frame.w.
inline Eigen::Vector3d XSlitInfinitePlaneNormalCanonical(const CanonicalFrame& frame) {
  return Eigen::Vector3d(0.0, -frame.w, 1.0).normalized();
}

// The relative pose in the local frames from the one in the canonical frames (MATH.md §6):
//   local cam2_from_cam1 = C2^-1 * canonical cam2_from_cam1 * C1, with C_i = canonical_from_local of view i.
inline Rigid3d LocalPoseFromCanonical(const Rigid3d& canonical_cam2_from_cam1, const CanonicalFrame& view1,
                                      const CanonicalFrame& view2) {
  return view2.canonical_from_local.Inverse() * canonical_cam2_from_cam1 * view1.canonical_from_local;
}
inline Rigid3d CanonicalPoseFromLocal(const Rigid3d& local_cam2_from_cam1, const CanonicalFrame& view1,
                                      const CanonicalFrame& view2) {
  return view2.canonical_from_local * local_cam2_from_cam1 * view1.canonical_from_local.Inverse();
}

}  // namespace ncsfm

#endif  // NCSFM_CLASSIFY_CANONICAL_FRAME_H_
