#ifndef NCSFM_TESTS_TWOVIEW_DEGENERATE_SCENES_H_
#define NCSFM_TESTS_TWOVIEW_DEGENERATE_SCENES_H_

// The degenerate two-view scenes of issue 8's catalogue, shared by the API test
// (tests/twoview/degenerate_catalogue_test.cc) and the CLI test (tests/apps/ncsfm_calibrate_degenerate_test.cc).
// Noiseless, seeded. Pose convention: truth is cam2_from_cam1, X2 = R X1 + t, in the rays' local frames.

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "ncsfm/classify/camera_class.h"
#include "ncsfm/geometry/plucker_line.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/testing/synthetic_scene.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace testing_util {

struct DegenerateScene {
  std::string name;
  std::vector<Ray> rays1, rays2;
  Rigid3d truth;             // cam2_from_cam1 in the local frames
  double scene_depth = 1.0;  // mean distance of the scene points from the view-1 origin (scale for t = 0)
};

inline DegenerateScene FromSyntheticScene(const std::string& name, const SyntheticScene& scene) {
  DegenerateScene d;
  d.name = name;
  d.rays1 = scene.rays1;
  d.rays2 = scene.rays2;
  d.truth = scene.cam2_from_cam1;
  double depth = 0.0;
  for (const Eigen::Vector3d& p : scene.points1) depth += p.norm() / scene.points1.size();
  d.scene_depth = depth;
  return d;
}

// One line in each view, repeated n times: nothing is determined.
inline DegenerateScene IdenticalRaysScene(int n) {
  DegenerateScene d;
  d.name = "all rays identical";
  d.rays1.assign(n, Ray(Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(0.2, 0.1, 1.0).normalized()));
  d.rays2.assign(n, Ray(Eigen::Vector3d(-0.4, 0.0, 0.1), Eigen::Vector3d(-0.1, 0.3, 1.0).normalized()));
  return d;
}

// A central camera (all rays through one point) in random local frames.
inline DegenerateScene ThroughOnePointScene(int num_correspondences, int seed) {
  SyntheticSceneOptions o;
  o.camera_class = CameraClass::kCentralFinite;
  o.num_correspondences = num_correspondences;
  o.random_local_frames = true;
  o.seed = 100 + seed;
  return FromSyntheticScene("through one point, seed " + std::to_string(seed), MakeSyntheticScene(o));
}

// An epipolar-plane image: every ray of both views lies in the plane z = 0 and the motion keeps that
// plane. Any two coplanar lines meet, so every pair satisfies the epipolar constraint under any motion
// that maps the plane to itself: the pose is not determined. `central`: all origins at 0.
inline DegenerateScene CoplanarRaysScene(bool central, int num_correspondences, int seed) {
  Random rng(7 + seed);
  DegenerateScene d;
  d.name = std::string("coplanar rays (EPI), ") + (central ? "central" : "non-central");
  d.truth = Rigid3d(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                    Eigen::Vector3d(0.7, -0.3, 0.0));
  d.scene_depth = 6.5;
  // One draw per statement: the order of draws inside one expression is unspecified (GCC and clang differ).
  auto uniform_xy = [&rng](double lo_x, double hi_x, double lo_y, double hi_y) {
    const double x = rng.Uniform(lo_x, hi_x);
    const double y = rng.Uniform(lo_y, hi_y);
    return Eigen::Vector3d(x, y, 0.0);
  };
  auto origin = [&uniform_xy, central]() {
    return central ? Eigen::Vector3d::Zero() : uniform_xy(-0.5, 0.5, -0.5, 0.5);
  };
  for (int i = 0; i < num_correspondences; ++i) {
    const Eigen::Vector3d point = uniform_xy(-3.0, 3.0, 4.0, 9.0);
    const Eigen::Vector3d o1 = origin();
    const Eigen::Vector3d o2 = origin();
    d.rays1.emplace_back(o1, (point - o1).normalized());
    d.rays2.emplace_back(o2, (d.truth * point - o2).normalized());
  }
  return d;
}

// t = 0 about the origin of the class's canonical frame (the centre of a central camera), which is the
// local frame here.
inline DegenerateScene PureRotationScene(CameraClass camera_class, int num_correspondences, int seed) {
  SyntheticSceneOptions o;
  o.camera_class = camera_class;
  o.num_correspondences = num_correspondences;
  o.pure_rotation = true;
  o.min_rotation_rad = 0.2;
  o.max_rotation_rad = 1.0;
  o.seed = 200 + seed;
  return FromSyntheticScene(std::string("pure rotation, ") + CameraClassName(camera_class) + ", seed " +
                                std::to_string(seed),
                            MakeSyntheticScene(o));
}

// An axial camera moved about and along its own axis (the z axis of both local frames): the views' axes
// coincide, and the shift along the axis is not observable.
inline DegenerateScene CoincidentAxesScene(int num_correspondences, int seed) {
  Random rng(300 + seed);
  const SyntheticCamera camera = SyntheticCamera::Random(CameraClass::kAxialFinite, &rng);
  DegenerateScene d;
  d.name = "coincident axes, seed " + std::to_string(seed);
  const double angle = rng.Uniform(0.3, 2.5);
  const double shift = rng.Uniform(0.3, 1.0);
  d.truth = Rigid3d(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                    Eigen::Vector3d(0.0, 0.0, shift));
  d.scene_depth = 6.5;
  while (static_cast<int>(d.rays1.size()) < num_correspondences) {
    const Eigen::Vector3d direction = rng.UnitVector3();
    const Eigen::Vector3d point = direction * rng.Uniform(4.0, 9.0);
    Ray r1, r2;
    if (!camera.RayThrough(point, nullptr, &rng, &r1) || !camera.RayThrough(d.truth * point, nullptr, &rng, &r2)) {
      continue;
    }
    d.rays1.push_back(r1);
    d.rays2.push_back(r2);
  }
  return d;
}

// The first n correspondences of a scene of the class.
inline DegenerateScene FewCorrespondencesScene(CameraClass camera_class, int n) {
  SyntheticSceneOptions o;
  o.camera_class = camera_class;
  o.num_correspondences = std::max(n, 1);
  o.seed = 400;
  DegenerateScene d = FromSyntheticScene(std::string(CameraClassName(camera_class)) + ", n = " + std::to_string(n),
                                         MakeSyntheticScene(o));
  d.rays1.resize(n);
  d.rays2.resize(n);
  return d;
}

// A well-posed scene of the class in random local frames with every length (ray origins, points,
// translation) multiplied by `scale`.
inline DegenerateScene ScaledScene(CameraClass camera_class, double scale, int num_correspondences) {
  SyntheticSceneOptions o;
  o.camera_class = camera_class;
  o.num_correspondences = num_correspondences;
  o.random_local_frames = true;
  o.seed = 500;
  SyntheticScene scene = MakeSyntheticScene(o);
  for (Ray& r : scene.rays1) r.origin *= scale;
  for (Ray& r : scene.rays2) r.origin *= scale;
  for (Eigen::Vector3d& p : scene.points1) p *= scale;
  scene.cam2_from_cam1.translation *= scale;
  char tag[32];
  std::snprintf(tag, sizeof(tag), "%g", scale);
  return FromSyntheticScene(std::string("scale ") + tag + ", " + CameraClassName(camera_class), scene);
}

}  // namespace testing_util
}  // namespace ncsfm

#endif  // NCSFM_TESTS_TWOVIEW_DEGENERATE_SCENES_H_
