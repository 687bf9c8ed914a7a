#ifndef NCSFM_DATA_GEN_SPHERICAL_MIRROR_H_
#define NCSFM_DATA_GEN_SPHERICAL_MIRROR_H_

// Catadioptric cameras made of a pinhole ("eye") and convex spherical mirrors, with exact reflection.
//
// Geometry. Light from a scene point X is reflected at a mirror point M into the eye C. The law of
// reflection puts the incoming direction, the normal n = (M - S)/r (S the sphere's centre) and the
// outgoing direction in one plane, which contains C, M and S: the plane through the line CS (the
// mirror's AXIS) and X. So every reflected ray lies in a plane through the axis and therefore meets
// it (or is parallel to it): one pinhole and one sphere make an AXIAL camera (Sturm class
// axial-finite), wherever the pinhole is. Any mirror with rotational symmetry about an axis through
// the pinhole is axial for the same reason, so a single sphere cannot give a non-central camera.
// Two spheres seen by one pinhole have two different axes, both through C; a line meeting all rays
// would have to meet every ray of each mirror, and the only line meeting all the rays of one mirror
// is its axis, so no line meets them all: the camera is genuinely NON-CENTRAL (catadioptric stereo
// with two spherical mirrors).
//
// Finding M for a given X is Alhazen's problem. In the plane of the axis and X, with coordinates
// (rho, zeta) centred on S, zeta from C towards S, the eye at (0, -d) and X at (rho_X > 0, zeta_X),
// the mirror points visible from the eye are M(phi) = r (sin phi, -cos phi) for |phi| < acos(r / d)
// (phi = 0 faces the eye). For a convex mirror the reflected rays from phi >= 0 fan out without
// crossing in front of the mirror, so X (on the rho > 0 side) is reflected at most once there. The
// reflected direction w(phi) = 2 (u . n) n - u, u = (C - M)/|C - M|, is parallel to X - M where
// g(phi) = w x (X - M) (2-D cross product) vanishes with w . (X - M) > 0; g is bracketed on a grid over
// [0, acos(r/d)] and each sign change bisected to machine precision.

#include <vector>

#include <Eigen/Core>

#include "data_gen/world_camera.h"

namespace ncsfm {

struct SphereMirror {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.25;
};

// Every point M of `mirror` visible from `eye` at which light from `point` is reflected into `eye`
// (law of reflection, front of the mirror, outgoing light towards the point), in increasing angle
// from the mirror point nearest the eye. Returns how many were found (0 or 1 for valid geometry; the
// vector is cleared first). Returns 0 if the eye or the point is inside the mirror (or on it), if the
// point lies on the axis (within 1e-9 of its distance from the centre: no plane of reflection; such
// points sit in the mirror's shadow or behind the eye), or if the point is in the shadow.
int ReflectionPoints(const Eigen::Vector3d& eye, const SphereMirror& mirror, const Eigen::Vector3d& point,
                     std::vector<Eigen::Vector3d>* mirror_points);

// The forward model: the pinhole ray eye + s * direction (s > 0) reflected off the mirror. On
// success *reflected has origin = the reflection point and direction = the unit reflected direction.
// Returns false if the ray misses the mirror or the eye is inside it.
bool ReflectEyeRay(const Eigen::Vector3d& eye, const Eigen::Vector3d& direction, const SphereMirror& mirror,
                   Ray* reflected);

// An eye and one or more spherical mirrors (camera frame = the canonical frame of the class: with one
// mirror, put the axis on the z axis). A point is seen through a mirror if it has a reflection
// point there, is at least kWorldMinClearance from it, and neither leg of the light path (point to
// mirror, mirror to eye) passes through another mirror or within body_radius of the eye (the camera
// body hides the region behind it). Mirrors must not intersect each other or contain the eye.
// preferred_view_direction: where a planar target is best placed (WorldCamera), e.g. sideways from
// the axis, away from the mirrors' shadows.
class SphericalMirrorCamera : public WorldCamera {
 public:
  SphericalMirrorCamera(CameraClass camera_class, const Eigen::Vector3d& eye, std::vector<SphereMirror> mirrors,
                        double body_radius, const Eigen::Vector3d& preferred_view_direction);

  std::optional<CameraClass> camera_class() const override { return camera_class_; }
  // The ray (origin = reflection point, direction towards the point) through one of the mirrors that
  // see the point, drawn uniformly among them; with `reuse`, through the mirror whose surface is
  // nearest reuse->origin.
  bool RayThrough(const Eigen::Vector3d& point, const Ray* reuse, Random* rng, Ray* ray) const override;
  std::optional<Eigen::Vector3d> PreferredViewDirection() const override { return preferred_view_direction_; }
  std::vector<CameraParameter> Parameters() const override;

  const Eigen::Vector3d& eye() const { return eye_; }
  const std::vector<SphereMirror>& mirrors() const { return mirrors_; }

 private:
  // The reflection point of `point` in mirror k if the light path is unoccluded.
  bool SeenThrough(int k, const Eigen::Vector3d& point, Eigen::Vector3d* mirror_point) const;

  CameraClass camera_class_;
  Eigen::Vector3d eye_;
  std::vector<SphereMirror> mirrors_;
  double body_radius_;
  Eigen::Vector3d preferred_view_direction_;
};

}  // namespace ncsfm

#endif  // NCSFM_DATA_GEN_SPHERICAL_MIRROR_H_
