#ifndef NCSFM_DATA_GEN_WORLD_OPTIONS_H_
#define NCSFM_DATA_GEN_WORLD_OPTIONS_H_

#include <cstdint>
#include <optional>
#include <string>

namespace ncsfm {

// The relative motion of the two views, defined in the camera frame (= the canonical frame of the
// family's class, data_gen/world_camera.h), as X2 = R X1 + t there. The pose written to files is in
// the local frames (the same as the camera frame unless random_local_frames).
enum class WorldMotion {
  // R: angle uniform in [min_rotation_deg, max_rotation_deg] about a uniform axis; t: uniform
  // direction, |t| uniform in [min_translation, max_translation].
  kGeneric,
  // Axial (finite axis) only: rotation about the axis (the z axis), angle as above with a random
  // sign, plus a shift along it, |t| as above with a random sign. The axes of the two views coincide:
  // the shift along the axis is unobservable (MATH.md §5).
  kCoincidentAxes,
  // Axial-infinite only: rotation about e1 (the normal of the planes the rays are parallel to), so
  // that R e1 = e1 and both views have the same infinite axis, plus a generic t. Only t1 is
  // observable: the rotation about e1 and t2, t3 are lost (MATH.md §5). With max_rotation_deg = 0
  // this is a pure translation.
  kSameInfiniteAxis,
  // t = 0: a rotation about the camera frame's origin (a central camera's centre), R as kGeneric.
  // Central-finite cameras then have E = 0 (MATH.md §5).
  kPureRotation,
  // R = I, t as kGeneric. For axial-infinite cameras this keeps the infinite axis (like
  // kSameInfiniteAxis); for an axial camera the axes are parallel, which is not degenerate.
  // Not for glc_epi (it moves the rays' plane off itself: no point is seen by both views).
  kPureTranslation,
  // glc_epi only (a camera whose rays lie in one plane, WorldCamera::RayPlane): rotation about the
  // plane's normal, angle as kGeneric with a random sign, plus a translation in the plane, uniform
  // direction, |t| as kGeneric. This is Bolles & Baker's epipolar-plane motion: both views keep the
  // plane, so every point of it in view is seen twice (under the other motions only the points of the
  // line where the two views' planes meet are).
  kInPlane,
};

// "generic", "coincident_axes", "same_infinite_axis", "pure_rotation", "pure_translation", "in_plane".
const char* WorldMotionName(WorldMotion motion);
std::optional<WorldMotion> WorldMotionFromName(const std::string& name);

// Everything that determines a synthetic world. The same options (seed included) give the same
// world and the same output files, byte for byte (on the same platform and build).
struct WorldOptions {
  std::string family;                 // a name of data_gen/families.h
  WorldMotion motion = WorldMotion::kGeneric;
  int num_correspondences = 200;
  // Angular noise: each view's ray is rebuilt through the scene point displaced perpendicular to
  // the ray by N(0, (noise_rad * range)^2) per axis (range = distance from the ray's origin), so the
  // ray stays exactly in its class and deviates by about noise_rad per axis (noise_rad * sqrt(2) RMS
  // in angle). Pixel noise of p px at a focal length of f px: noise_rad = p / f.
  double noise_rad = 0.0;
  // Fraction of correspondences (rounded to the nearest count) whose view-2 ray is replaced by a
  // ray of the camera through another scene point, at least kMinOutlierAngleRad away from the
  // true one as seen from the ray's origin.
  // For glc_epi (rays in one plane) the displacement is within the plane, along one axis only.
  double outlier_ratio = 0.0;
  double min_rotation_deg = 0.0;
  double max_rotation_deg = 30.0;
  double min_translation = 0.5;  // m
  double max_translation = 1.5;
  // Scene points at distance [min_depth, max_depth] from the camera frame's origin (uniform over the
  // spherical shell, kept if both views see them), or on a plane (planar_scene).
  double min_depth = 4.0;
  double max_depth = 9.0;
  // All points on one plane at distance (min_depth + max_depth) / 2, a square patch 1.2 times that
  // distance wide, facing the camera's preferred view direction (tilted by up to 0.3 rad) or a
  // uniform direction for omnidirectional cameras.
  bool planar_scene = false;
  // Express the rays in a random local frame (the same for both views): canonical_from_local is a
  // uniform rotation with a N(0, 1) translation. Otherwise they are in the camera frame, or for the
  // families built on a camera model (GLC, generic grid) in the model's own frame
  // (WorldCamera::DefaultCanonicalFromLocal).
  bool random_local_frames = false;
  // Family parameters: 0 = the family's default (data_gen/families.h). Cameras of a rig or stereo
  // bar; half-angle (degrees) of the field of view of each pinhole.
  int num_cameras = 0;
  double max_view_angle_deg = 0.0;
  // Focal length (px) of the pixel model, for families that have one (pixel-match files).
  double focal_px = 800.0;
  // Check the generated rays of both views with ClassifyRays (tolerance kVerifyClassTolerance) and
  // fail if they are not of the family's class (for example a rig of which only two cameras see a
  // planar scene gives axial rays). Skipped for fewer than 8 correspondences.
  bool verify_class = true;
  uint64_t seed = 0;

  // Ranges, family name, motion/family compatibility, family parameters.
  bool IsValid(std::string* error) const;
};

// Minimal angle (rad) between an outlier's view-2 ray and the direction from its origin to the
// true scene point.
inline constexpr double kMinOutlierAngleRad = 0.05;
// ClassifyRays tolerance of WorldOptions::verify_class: the rays are exact members of their class
// (noise included), so only round-off has to be accepted.
inline constexpr double kVerifyClassTolerance = 1e-6;

}  // namespace ncsfm

#endif  // NCSFM_DATA_GEN_WORLD_OPTIONS_H_
