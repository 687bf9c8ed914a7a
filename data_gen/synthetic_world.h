#ifndef NCSFM_DATA_GEN_SYNTHETIC_WORLD_H_
#define NCSFM_DATA_GEN_SYNTHETIC_WORLD_H_

// Two-view synthetic worlds of ncsfm_datagen: a camera of a named family (data_gen/families.h), a
// relative motion (generic or one of the degenerate motions of MATH.md §5), scene points, noise and
// outliers, all drawn from one seed. GenerateWorld is deterministic: the same WorldOptions give
// the same world bit for bit. The camera, the motion (with the local frame), the scene points,
// the noise and the outliers come from separate random streams derived from the seed: changing
// num_correspondences keeps the camera, the pose and the first rows; changing noise_rad or
// outlier_ratio keeps the camera, the pose, the scene points and the clean rays (except that a
// point whose noisy or outlier ray cannot be built after many draws is skipped).
//
// Frames and poses:
//  - camera frame = canonical frame of the family's class (data_gen/world_camera.h); the motion is
//    drawn there: canonical_cam2_from_cam1, X2_can = R X1_can + t;
//  - local frame = the frame the rays are written in, canonical_from_local = C (X_can = R_c X_loc +
//    t_c), the same for both views (unless random_local_frames: WorldCamera::DefaultCanonicalFromLocal,
//    the identity except for camera models, whose rays are written in the model's frame);
//  - cam2_from_cam1 = C^-1 * canonical_cam2_from_cam1 * C: the ground truth in the local frames,
//    X2 = R X1 + t (shared/RAYFILE.md), as written to the truth file.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "data_gen/families.h"
#include "data_gen/world_camera.h"
#include "data_gen/world_options.h"
#include "ncsfm/classify/camera_class.h"
#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/util/status.h"

namespace ncsfm {

struct SyntheticWorld {
  // The options as used: family parameters left at 0 are filled with the family's defaults.
  WorldOptions options;
  const WorldFamily* family = nullptr;
  // The family's Sturm class; std::nullopt for glc_epi (no class: the pose is not estimable).
  std::optional<CameraClass> camera_class;
  std::shared_ptr<const WorldCamera> camera;  // in the camera (canonical) frame

  Rigid3d canonical_cam2_from_cam1;  // X2_can = R X1_can + t
  Rigid3d canonical_from_local;      // X_can = R_c X_loc + t_c, both views
  Rigid3d cam2_from_cam1;            // local frames: X2 = R X1 + t (the ground truth)

  // Row i: rays1[i] <-> rays2[i], in the local frames of view 1 and view 2, as written to the file
  // (noise included; for an outlier rays2[i] sees another point).
  std::vector<Ray> rays1, rays2;
  // Noise-free rays through the true scene point of row i (view 2: also for outliers).
  std::vector<Ray> clean_rays1, clean_rays2;
  std::vector<Eigen::Vector3d> points1;  // true scene points, local frame of view 1
  std::vector<bool> is_outlier;

  // Pixels of rays1 / rays2 when the camera has a pixel model and the local frame is its default one
  // (not random_local_frames), empty otherwise: WorldCamera::Project of the written rays, so
  // the model's ray of pixels1[i] is rays1[i].
  std::vector<Eigen::Vector2d> pixels1, pixels2;

  // RMS over the inliers and both views of the angle between a written ray and the direction from
  // its origin to the true scene point (radians): the noise actually drawn.
  double rms_angular_noise_rad = 0.0;

  std::vector<int> InlierIndices() const;
  std::vector<int> OutlierIndices() const;
};

// Generates the world. Returns OK, or
//  - kInvalidArgument: options.IsValid fails (the message says why);
//  - kNoSolution: not enough points could be placed in view of both views (e.g. a narrow field of
//    view and a large rotation), with how many were placed; for glc_epi also when the two views' planes
//    of rays are parallel but distinct, or meet farther away than max_depth;
//  - kDegenerate: options.verify_class is set and ClassifyRays assigns the rays of a view another
//    class than the family's (e.g. too few rig cameras see a planar scene), or, for a family without
//    a class (glc_epi), does not report them as degenerate.
// Scene points of a camera with a RayPlane (glc_epi): if the motion keeps the plane (in_plane), points of
// the plane at distance [min_depth, max_depth] from the camera frame's origin (uniform direction in the
// plane, uniform distance); otherwise points of the line where the plane of view 1 meets that of view 2,
// at distance [min_depth, max_depth] (uniform along the line). Noise displaces them within the plane.
// *world is complete on success and reset to a default SyntheticWorld on failure. Never aborts.
Status GenerateWorld(const WorldOptions& options, SyntheticWorld* world);

// The pose components that two views of this class cannot observe under this motion, named after
// pose/relative_pose_candidate.h's UnobservableComponent flags in snake case: "translation_scale"
// (central-finite), "translation_direction" (central-finite, pure rotation: t = 0 and E = 0),
// "translation_along_axis" (axial, coincident axes), "rotation_about_infinite_axis" and
// "translation_transverse" (central-infinite always; axial-infinite with the same infinite axis),
// "rotation_twofold" (pushbroom with W = 0). Empty: everything observable (MATH.md §5).
std::vector<std::string> UnobservableComponents(CameraClass camera_class, WorldMotion motion, double xslit_w);

}  // namespace ncsfm

#endif  // NCSFM_DATA_GEN_SYNTHETIC_WORLD_H_
