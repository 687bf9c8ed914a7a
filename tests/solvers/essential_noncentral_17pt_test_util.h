// Test helpers shared by the tests of the non-central-family linear solvers (essential_noncentral_17pt,
// essential_axial_16pt, essential_axial_infinite_11pt) and their pose extraction. Test-only.
#ifndef NCSFM_TESTS_SOLVERS_ESSENTIAL_NONCENTRAL_17PT_TEST_UTIL_H_
#define NCSFM_TESTS_SOLVERS_ESSENTIAL_NONCENTRAL_17PT_TEST_UTIL_H_

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <opengv/relative_pose/NoncentralRelativeAdapter.hpp>
#include <opengv/relative_pose/methods.hpp>

#include "ncsfm/pose/pose_from_axial_essential.h"
#include "ncsfm/pose/pose_from_noncentral_essential.h"
#include "ncsfm/solvers/essential_axial_16pt.h"
#include "ncsfm/solvers/essential_axial_infinite_11pt.h"
#include "ncsfm/solvers/essential_noncentral_17pt.h"
#include "ncsfm/testing/synthetic_scene.h"

namespace ncsfm {
namespace test {

constexpr double kDeg = M_PI / 180.0;

// A motion of a view's canonical frame that keeps the canonical form of its class: for axial-finite a
// rotation about z and a shift along z; for axial-infinite a rotation about x and any translation; for
// non-central any rigid motion.
inline Rigid3d RandomCanonicalMotion(CameraClass c, Random* rng) {
  const double angle = rng->Uniform(-M_PI, M_PI);
  if (c == CameraClass::kAxialFinite) {
    return Rigid3d(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                   Eigen::Vector3d(0.0, 0.0, rng->Uniform(-2.0, 2.0)));
  }
  if (c == CameraClass::kAxialInfinite) {
    return Rigid3d(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix(), rng->NormalVector3(1.0));
  }
  return Rigid3d(rng->UniformRotation(), rng->NormalVector3(1.0));
}

// Two views' rays and the ground truth cam2_from_cam1 in the frames of those rays.
struct Problem {
  std::vector<Ray> rays1, rays2;
  std::vector<PluckerLine> lines1, lines2;
  Rigid3d truth;
};

// The rays of `scene` (canonical frames when options.random_local_frames is false), with view i's rays
// moved by g_i: truth = g2 * P * g1^-1.
inline Problem MoveViews(const SyntheticScene& scene, const Rigid3d& g1, const Rigid3d& g2) {
  Problem p;
  for (const Ray& r : scene.rays1) p.rays1.push_back(r.Transformed(g1));
  for (const Ray& r : scene.rays2) p.rays2.push_back(r.Transformed(g2));
  p.lines1 = ToPluckerLines(p.rays1);
  p.lines2 = ToPluckerLines(p.rays2);
  p.truth = g2 * scene.cam2_from_cam1 * g1.Inverse();
  return p;
}

// MakeSyntheticScene, then (move_frames) independent random canonical motions of the two views.
inline Problem MakeProblem(const SyntheticSceneOptions& options, bool move_frames) {
  const SyntheticScene scene = MakeSyntheticScene(options);
  Random rng(options.seed * 7919 + 17);
  const Rigid3d g1 = move_frames ? RandomCanonicalMotion(options.camera_class, &rng) : Rigid3d();
  const Rigid3d g2 = move_frames ? RandomCanonicalMotion(options.camera_class, &rng) : Rigid3d();
  return MoveViews(scene, g1, g2);
}

// A scene with a prescribed pose (canonical frames): points at depth 4-9, rays of `camera` through them.
inline Problem MakeProblemWithPose(const SyntheticCamera& camera, const Rigid3d& pose, int n, uint64_t seed) {
  Random rng(seed);
  Problem p;
  p.truth = pose;
  while (static_cast<int>(p.rays1.size()) < n) {
    const Eigen::Vector3d x1 = rng.UnitVector3() * rng.Uniform(4.0, 9.0);
    Ray r1, r2;
    if (!camera.RayThrough(x1, nullptr, &rng, &r1) || !camera.RayThrough(pose * x1, nullptr, &rng, &r2)) continue;
    p.rays1.push_back(r1);
    p.rays2.push_back(r2);
  }
  p.lines1 = ToPluckerLines(p.rays1);
  p.lines2 = ToPluckerLines(p.rays2);
  return p;
}

struct PoseError {
  double rotation_deg = 1e9;
  double translation_abs = 1e9;  // |t_est - t|
  double translation_rel = 1e9;  // |t_est - t| / |t|
};

inline PoseError Error(const Rigid3d& estimate, const Rigid3d& truth) {
  PoseError e;
  e.rotation_deg = RotationAngleBetween(estimate.rotation, truth.rotation) / kDeg;
  e.translation_abs = (estimate.translation - truth.translation).norm();
  e.translation_rel = e.translation_abs / truth.translation.norm();
  return e;
}

struct Outcome {
  int num_solutions = 0;
  LinearEssentialDiagnostics diagnostics;
  std::vector<ReducedEssential> solutions;
  std::vector<RelativePoseCandidate> candidates;
  PoseError best;  // of the candidate closest to the truth (the one cheirality is to pick)
  int best_index = -1;
};

// The class's solver, then its pose extraction (and, with refine, RefineCandidatesOnAlgebraicError).
inline Outcome Solve(CameraClass c, const Problem& p, const LinearEssentialOptions& solver_options = {},
                     bool refine = false) {
  Outcome o;
  LinearEssentialOptions options = solver_options;
  options.compute_normal_matrix = options.compute_normal_matrix || refine;
  if (c == CameraClass::kNonCentral) {
    o.num_solutions = EssentialNoncentral17pt(p.lines1, p.lines2, options, &o.solutions, &o.diagnostics);
    if (o.num_solutions > 0) PoseFromNoncentralEssential(o.solutions[0], &o.candidates);
  } else if (c == CameraClass::kAxialFinite) {
    o.num_solutions = EssentialAxial16pt(p.lines1, p.lines2, options, &o.solutions, &o.diagnostics);
    if (o.num_solutions > 0) PoseFromAxialEssential(o.solutions[0], &o.candidates);
  } else {
    o.num_solutions = EssentialAxialInfinite11pt(p.lines1, p.lines2, options, &o.solutions, &o.diagnostics);
    if (o.num_solutions > 0) PoseFromAxialInfiniteEssential(o.solutions[0], &o.candidates);
  }
  if (refine && o.num_solutions > 0) {
    RefineCandidatesOnAlgebraicError(o.solutions[0], o.diagnostics.normal_matrix, &o.candidates);
  }
  for (size_t i = 0; i < o.candidates.size(); ++i) {
    const PoseError e = Error(o.candidates[i].cam2_from_cam1, p.truth);
    if (e.rotation_deg + e.translation_rel < o.best.rotation_deg + o.best.translation_rel) {
      o.best = e;
      o.best_index = static_cast<int>(i);
    }
  }
  return o;
}

inline double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// OpenGV's linear 17-point method on the same rays: one OpenGV "camera" per ray (its origin, identity
// rotation), bearing = unit direction. OpenGV returns view 2 in view 1 (X1 = R' X2 + t'): converted.
inline Rigid3d OpenGVSeventeenPoint(const Problem& p) {
  opengv::bearingVectors_t b1, b2;
  std::vector<int> c1, c2;
  opengv::translations_t offsets;
  opengv::rotations_t rotations;
  for (size_t i = 0; i < p.rays1.size(); ++i) {
    b1.push_back(p.rays1[i].direction.normalized());
    b2.push_back(p.rays2[i].direction.normalized());
    c1.push_back(static_cast<int>(2 * i));
    c2.push_back(static_cast<int>(2 * i + 1));
    offsets.push_back(p.rays1[i].origin);
    offsets.push_back(p.rays2[i].origin);
    rotations.push_back(Eigen::Matrix3d::Identity());
    rotations.push_back(Eigen::Matrix3d::Identity());
  }
  opengv::relative_pose::NoncentralRelativeAdapter adapter(b1, b2, c1, c2, offsets, rotations);
  const opengv::transformation_t t = opengv::relative_pose::seventeenpt(adapter);
  return Rigid3d::FromOpenGV(t.leftCols<3>(), t.col(3));
}

}  // namespace test
}  // namespace ncsfm

#endif  // NCSFM_TESTS_SOLVERS_ESSENTIAL_NONCENTRAL_17PT_TEST_UTIL_H_
