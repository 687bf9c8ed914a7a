#ifndef NCSFM_CLASSIFY_CLASSIFY_RAYS_H_
#define NCSFM_CLASSIFY_CLASSIFY_RAYS_H_

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/classify/camera_class.h"
#include "ncsfm/classify/canonical_frame.h"
#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/util/status.h"

namespace ncsfm {

struct ClassifyOptions {
  // Largest RMS residual of the rays against a class's fitted geometry for the class to be accepted.
  // Dimensionless, in the units of the conditioned data (the rays moved to their centre and divided by
  // the length scale below):
  //  - a finite centre: each ray's distance from it, in length-scale units;
  //  - a finite axis or slit: each ray's distance from it times the sine of their angle (the normalised
  //    intersection product L^T K X / (|a_L| |a_X|));
  //  - geometry at infinity (common direction, infinite axis or slit): the sine of each ray's angle from
  //    the direction, or from the plane perpendicular to the axis or slit.
  // A ray turned by theta rad about a point within one length scale of the centre moves by about theta
  // in all of these, so this is also an angular tolerance. The default suits noise up to ~1e-3 rad. It
  // accepts a 4-camera rig as axial if its centres are off one line by less than ~0.5% of its length
  // (the axial residual is ~1.7 x offset / length), and treats a bundle of rays narrower than ~tolerance
  // rad as parallel (or, if the rays also meet, as one line): lower it for narrow fields of view.
  double tolerance = 1e-2;
  // Length that distances are measured in (units of the rays). 0 (default): the data's own spread, the
  // RMS distance of the rays from the point closest to all of them. Then the result is invariant to
  // moving and scaling the data, and, since rays through one point have no length of their own, they
  // are central only if they meet to round-off (1e-9 of their distance from the origin); a rig of any
  // size is not central. Setting it to the scene's depth makes the tolerance the angle under which a
  // deviation from the class is seen from the scene, e.g. a lens whose entrance pupil moves by less
  // than tolerance * length_scale is classified as central.
  double length_scale = 0.0;
  // Fewer rays give kUnderdetermined. At least 6: six generic rays have no common transversal line,
  // so with fewer a non-central camera could not be told apart from an axial one.
  int min_num_rays = 8;

  bool IsValid(std::string* error) const;
};

// The camera class of a set of rays (Sturm 2005 §4, MATH.md §7) with its fitted geometry and canonical
// frame. Geometry is in the frame the rays are given in (the camera's local frame); the frame's
// canonical_from_local maps it to the canonical frame: X_can = R X_loc + t, L_can = T6 L_loc.
struct RayClassification {
  CameraClass camera_class = CameraClass::kNonCentral;
  // Canonical frame (MATH.md §6) built from the fitted geometry with the canonical_frame.h constructors;
  // it holds that geometry in the local frame:
  //   central-finite: frame.centre;  central-infinite: frame.direction (unit, along the rays);
  //   axial-finite: frame.axis;  axial-infinite: frame.axis = (0, n), rays perpendicular to n;
  //   x-slit-finite-finite: frame.axis and frame.second_axis (the two slits), frame.w, frame.y;
  //   x-slit-finite-infinite: frame.axis (finite slit), frame.second_axis = (0, n), frame.w (<= 0: only
  //   |W| is intrinsic, see canonical_frame.h);  non-central: identity frame.
  CanonicalFrame frame;
  // Dimension of the null space of the conditioned K-product system that the class was read from:
  // 3 central, 2 x-slit, 1 axial, 0 non-central. A linear congruence with a double transversal (the
  // pencil and twisted-orthographic GLCs, axial) and the bilinear GLC (non-central) also report 2.
  int null_space_dimension = 0;
  // Singular values of the conditioned K-product system (one unit row per ray, N x 6), ascending and
  // divided by sqrt(N): the j-th is the RMS over the rays of L_i^T K X_j for the j-th right singular
  // vector X_j (unit), directly comparable with options.tolerance. The lines meeting all rays lie in the
  // span of the X_j with small values; the gap to the next value shows how clear-cut the decision was.
  // Exact data give round-off there (~1e-16, up to 1e-9 for rays through one point).
  Vector6d singular_values = Vector6d::Zero();
  // RMS residual of the rays against the fitted geometry of camera_class, in options.tolerance's units
  // (x-slit: over both slits; non-central: 0).
  double fit_residual = 0.0;
  // The same for every class hypothesis that was fitted, indexed by static_cast<int>(CameraClass);
  // NaN for the classes that were not tried.
  std::array<double, 7> class_residuals;
  // Conditioning: the point closest to all rays (local frame) and the length scale used.
  Eigen::Vector3d data_centre = Eigen::Vector3d::Zero();
  double length_scale = 0.0;
  int num_rays = 0;
  // How the class was decided (which null space, which fit), or why the rays are degenerate.
  std::string description;

  RayClassification();
};

// Classifies rays given as Plücker lines (Sturm's convention, a = direction, b = a x p; they need not be
// normalised but must satisfy a.b = 0 to 1e-6 relative) in one camera frame.
//
// Method (MATH.md §7): the lines meeting all rays span the null space of the stacked K-products
// (each ray L_i gives L_i^T K X = 0). The data are conditioned first: moved so that the point closest
// to all rays is the origin, scaled by options.length_scale (or the rays' spread), and each ray's
// 6-vector normalised. The null space's dimension, read from the singular values with
// options.tolerance, proposes a class: 3 central (lines through one point, finite or at infinity),
// 2 x-slit (a pencil meeting the Klein quadric in two real lines; one double line: axial; a complex
// pair: the bilinear GLC, non-central), 1 axial (if that vector is a line, finite or at infinity),
// 0 non-central. The class's geometry is then fitted to the rays (centre by least squares over the
// ray-point distances, axes and slits refined on the Klein quadric, infinite ones from the directions)
// and accepted only if its RMS residual is within the tolerance; otherwise the next more general class
// is tried, down to non-central.
//
// Returns OK with *result filled, or:
//  - kInvalidArgument: invalid options; a ray with a non-finite coordinate, a zero (or, relative to its
//    moment, negligible) direction, or a broken Plücker constraint; the message names the ray's index;
//  - kUnderdetermined: fewer than options.min_num_rays rays;
//  - kDegenerate: all rays are (within tolerance) one line; are only two skew lines (a 4-D null space);
//    lie in one plane (an EPI-like set: every line of the plane meets all of them, a 3-D null space like
//    a central camera's but no centre), possibly also through one point or all parallel; or meet two
//    intersecting lines (each ray passes through their common point or lies in their common plane).
// On failure *result is reset, except num_rays and, when they were computed, singular_values and a
// description equal to the message.
Status ClassifyRays(const std::vector<PluckerLine>& rays, const ClassifyOptions& options,
                    RayClassification* result);
// The same for rays given by origin and direction (shared/RAYFILE.md); only the lines matter.
Status ClassifyRays(const std::vector<Ray>& rays, const ClassifyOptions& options, RayClassification* result);

}  // namespace ncsfm

#endif  // NCSFM_CLASSIFY_CLASSIFY_RAYS_H_
