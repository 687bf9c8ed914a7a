#ifndef NCSFM_TESTING_SYNTHETIC_SCENE_H_
#define NCSFM_TESTING_SYNTHETIC_SCENE_H_

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/classify/camera_class.h"
#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/util/random.h"

namespace ncsfm {

// The ray geometry of one camera of a Sturm class, in the class's canonical frame (MATH.md §6):
//   central-finite:        centre at the origin;
//   central-infinite:      all rays along +e3 (centre (0,0,1,0));
//   axial-finite:          rays meet the z axis (origins on it, |z| <= axis_half_length);
//   axial-infinite:        rays meet the line at infinity (0, e1), i.e. are ⟂ e1;
//   x-slit-finite-finite:  rays meet the z axis and the slit through (0, Y, 0) along (X, 0, Z); W = YZ/X;
//   x-slit-finite-infinite: rays meet the z axis and (0,0,0,0,cos theta,sin theta); W = -cot(theta);
//   non-central:           a rig of central cameras at rig_centres (or, if empty, a fresh origin per ray
//                          drawn in a ball of radius rig_radius).
struct SyntheticCamera {
  CameraClass camera_class = CameraClass::kNonCentral;
  double axis_half_length = 0.5;
  double xslit_y = 1.0;                                        // Y > 0
  Eigen::Vector3d second_slit_direction{1.0, 0.0, 1.0};        // (X, 0, Z), X != 0
  double pushbroom_theta = 1.0;                                // radians, in (0, pi)
  std::vector<Eigen::Vector3d> rig_centres;
  double rig_radius = 0.5;

  // x-slit parameters of MATH.md §2 (0 for other classes).
  double W() const;
  double Y() const { return camera_class == CameraClass::kXSlitFiniteFinite ? xslit_y : 0.0; }

  // A ray of this camera through `point` (canonical frame), with the origin where light reaches the
  // camera and direction point - origin. Free choices (rig camera, position on the axis) are drawn from
  // rng, unless `reuse` is given, in which case they are taken from that ray (used for noise).
  // Returns false if the point is too close to the camera's singular set (a slit, the centre).
  bool RayThrough(const Eigen::Vector3d& point, const Ray* reuse, Random* rng, Ray* ray) const;

  // A random camera of the class: random slit geometry / rig (4 cameras) / axis, as in MATH.md's checks.
  static SyntheticCamera Random(CameraClass camera_class, ncsfm::Random* rng);
};

struct SyntheticSceneOptions {
  CameraClass camera_class = CameraClass::kNonCentral;
  int num_correspondences = 100;
  // Noise: each view's ray is rebuilt through the scene point displaced perpendicular to the ray by
  // N(0, (sigma * range)^2) per axis, so rays stay exactly in their class; sigma is ~ the angular noise
  // in radians per axis (1 px at focal length f: sigma = 1 / f).
  double noise_rad = 0.0;
  double outlier_ratio = 0.0;             // fraction of view-2 rays replaced by rays through other points
  double min_rotation_rad = 0.0;          // rotation angle uniform in [min, max], about a uniform axis
  double max_rotation_rad = M_PI;
  double min_translation = 0.5;           // |t| uniform in [min, max]
  double max_translation = 1.5;
  bool pure_rotation = false;             // t = 0
  double min_depth = 4.0;                 // points at distance [min, max] from the canonical origin
  double max_depth = 9.0;
  bool planar_scene = false;              // all points on one plane (a calibration board)
  // Field of view: if < pi, points are drawn only within this angle of +e3 as seen from the canonical
  // origin of view 1 (uniform over the cone; planar scenes are filtered instead), and kept only if they are
  // within it in view 2 as well (a pinhole-like camera looking along +e3). pi (the default) = the whole
  // sphere, as before.
  double max_view_angle_rad = M_PI;
  bool random_local_frames = false;       // express the rays in a randomly moved local frame
  uint64_t seed = 0;
};

struct SyntheticScene {
  CameraClass camera_class = CameraClass::kNonCentral;
  SyntheticCamera camera;                 // both views are the same camera (moved)
  std::vector<Ray> rays1, rays2;          // in the local frames of view 1 and view 2
  std::vector<Eigen::Vector3d> points1;   // scene points in the local frame of view 1
  std::vector<bool> is_outlier;
  Rigid3d cam2_from_cam1;                 // ground truth, local frames: X2 = R X1 + t
  Rigid3d canonical_from_local;           // C: X_can = R_c X_loc + t_c (the same for both views)
  Rigid3d canonical_cam2_from_cam1;       // ground truth in the canonical frames

  std::vector<PluckerLine> Lines1() const;
  std::vector<PluckerLine> Lines2() const;
};

// A seeded, reproducible two-view scene of the given class. Same options, same scene, bit for bit.
SyntheticScene MakeSyntheticScene(const SyntheticSceneOptions& options);
// The same with a given camera (e.g. a W = 0 pushbroom or a rig with collinear centres).
SyntheticScene MakeSyntheticScene(const SyntheticSceneOptions& options, const SyntheticCamera& camera);

std::vector<PluckerLine> ToPluckerLines(const std::vector<Ray>& rays);

}  // namespace ncsfm

#endif  // NCSFM_TESTING_SYNTHETIC_SCENE_H_
