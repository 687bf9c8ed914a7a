#ifndef NCSFM_GEOMETRY_SCENE_PLANE_H_
#define NCSFM_GEOMETRY_SCENE_PLANE_H_

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"

namespace ncsfm {

// A plane of the scene, in the frame of view 1: {X : normal . X = distance}, |normal| = 1. The planes the library
// estimates have distance >= 0 (the normal points away from the frame's origin; FitScenePlane,
// RefinePlanarRelativePose).
//
// Two views of points on one plane constrain the pose more than the generalised epipolar constraint does: the
// constraint only asks that each pair of rays meet, the plane also that they meet ON the plane, a second equation
// per correspondence. Where a plane fills the view that second equation is what separates the true pose from
// neighbouring ones whose rays also nearly meet (off the plane) and that absorb a few mismatches besides
// (twoview/estimate_relative_pose_refined.h, RefinedRelativePoseOptions::planar_scene).
struct ScenePlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double distance = 0.0;

  // |normal| = 1 to 1e-9 and everything finite.
  bool IsValid() const;
};

// The same plane in view 2's frame under cam2_from_cam1 (X2 = R X1 + t): normal R n, distance d + (R n) . t.
ScenePlane PlaneInView2(const ScenePlane& plane_in_view1, const Rigid3d& cam2_from_cam1);

// Where the ray meets the plane in front of its origin (origin + s direction, s > 0). False if the ray is
// parallel to the plane (|n . d| <= 1e-12 |d|), meets it behind or at its origin, or an input is not finite.
bool IntersectRayWithPlane(const Ray& ray, const ScenePlane& plane, Eigen::Vector3d* point);

// The point of the plane (view-1 frame) a correspondence sees under the pose cam2_from_cam1 (X2 = R X1 + t; ray1
// in view 1's frame, ray2 in view 2's): the midpoint of where ray 1 meets the plane and where ray 2 meets it (moved
// into frame 1) if both meet it in front of their origins, else the hit of the one that does. Returns how many of
// the two rays meet it (0: *point untouched).
int PlanarPoint(const Rigid3d& cam2_from_cam1, const ScenePlane& plane, const Ray& ray1, const Ray& ray2,
                Eigen::Vector3d* point);

// Angular error (radians) of one correspondence under the pose cam2_from_cam1 (X2 = R X1 + t; ray1 in view 1's
// frame, ray2 in view 2's) and a scene plane (view-1 frame), the planar counterpart of AngularError
// (pose/angular_error.h): the point is PlanarPoint's midpoint M; the error is the larger of the two angles between a
// ray's direction and the direction from its origin to M. pi if either ray does not meet the plane in front of its
// origin.
double PlanarAngularError(const Rigid3d& cam2_from_cam1, const ScenePlane& plane, const Ray& ray1, const Ray& ray2);

struct ScenePlaneFit {
  ScenePlane plane;
  // Over all correspondences: PlanarAngularError under the given pose and `plane` below max_error.
  std::vector<char> inlier_mask;
  int num_inliers = 0;
  // Among the correspondences of the given mask, how many are plane inliers.
  int num_supporting = 0;
};

// The plane that best explains the correspondences of `mask` under the pose cam2_from_cam1 (X2 = R X1 + t,
// local frames): each is triangulated (midpoint, view-1 frame; those behind a ray are skipped), planes through
// num_samples random triples of the points (seeded: the same inputs give the same plane) are scored by how many
// points lie within max_error of them as seen from their ray-1 origins (|n . X - d| < max_error |X - o1|: a dot
// product per point, 0.02 ms per call for 50 points, 0.14 ms for 500, measured in the robust pipeline), the best
// is fitted again by least squares to those points and kept. Then *fit receives the plane and its inliers by PlanarAngularError <
// max_error over ALL correspondences. Returns false (*fit untouched) if sizes differ, max_error is not
// positive, or fewer than 3 correspondences of the mask triangulate in front of both rays.
bool FitScenePlane(const Rigid3d& cam2_from_cam1, const std::vector<Ray>& rays1, const std::vector<Ray>& rays2,
                   const std::vector<char>& mask, double max_error, uint64_t seed, ScenePlaneFit* fit,
                   int num_samples = 64);

}  // namespace ncsfm

#endif  // NCSFM_GEOMETRY_SCENE_PLANE_H_
