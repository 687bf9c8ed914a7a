// Test helpers shared by the tests of the non-central-family linear solvers (essential_noncentral_17pt,
// essential_axial_16pt, essential_axial_infinite_11pt) and their pose extraction. Test-only.
#ifndef NCSFM_TESTS_SOLVERS_ESSENTIAL_NONCENTRAL_17PT_TEST_UTIL_H_
#define NCSFM_TESTS_SOLVERS_ESSENTIAL_NONCENTRAL_17PT_TEST_UTIL_H_

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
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
  // One draw per statement: the order inside one expression is unspecified (GCC and clang differ).
  const Eigen::Vector3d translation = rng->NormalVector3(1.0);
  return Rigid3d(rng->UniformRotation(), translation);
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
    const double depth = rng.Uniform(4.0, 9.0);
    const Eigen::Vector3d x1 = rng.UnitVector3() * depth;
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

// Scene options of the tests: `n` correspondences of class c, per-axis noise (radians), rotations up to
// max_rotation_rad.
inline SyntheticSceneOptions SceneOptions(CameraClass c, int n, double noise, double max_rotation_rad,
                                          uint64_t seed) {
  SyntheticSceneOptions o;
  o.camera_class = c;
  o.num_correspondences = n;
  o.noise_rad = noise;
  o.max_rotation_rad = max_rotation_rad;
  o.seed = seed;
  return o;
}

// Median rotation (deg) and |dt| errors of class c's solver over `trials` scenes at N = 100, R up to
// 40 deg, moved canonical frames, for a per-axis noise level.
inline void NoisyMedians(CameraClass c, double noise, int trials, double* rot_deg, double* dt) {
  std::vector<double> r, t;
  for (int seed = 0; seed < trials; ++seed) {
    const Problem p = MakeProblem(SceneOptions(c, 100, noise, 40 * kDeg, 1000 + seed), true);
    const Outcome o = Solve(c, p);
    ASSERT_EQ(o.num_solutions, 1) << o.diagnostics.status.ToString();
    r.push_back(o.best.rotation_deg);
    t.push_back(o.best.translation_abs);
  }
  *rot_deg = Median(r);
  *dt = Median(t);
}

// The noise test of a linear estimator: at `noise_1e3` (1e-3 rad RMS per ray) the medians stay within
// MATH.md §4's bounds, and the error scales with the noise (factor 3 between levels, within 2..4.5).
inline void ExpectMathTableAccuracyAndLinearGrowth(CameraClass c, double noise_1e3, int trials,
                                                   double max_rotation_median_deg, double max_translation_median) {
  double r1, t1, r2, t2, r3, t3;
  NoisyMedians(c, 0.3 * noise_1e3, trials, &r1, &t1);
  NoisyMedians(c, noise_1e3, trials, &r2, &t2);
  NoisyMedians(c, 3.0 * noise_1e3, trials, &r3, &t3);
  EXPECT_LE(r2, max_rotation_median_deg);
  EXPECT_LE(t2, max_translation_median);
  EXPECT_GT(r2 / r1, 2.0);
  EXPECT_LT(r2 / r1, 4.5);
  EXPECT_GT(r3 / r2, 2.0);
  EXPECT_LT(r3 / r2, 4.5);
  EXPECT_GT(t2 / t1, 2.0);
  EXPECT_LT(t3 / t2, 4.5);
}

// Planar scenes (50 seeds, N = 60, noiseless): still exact, but the null vector stands out less than on
// general scenes (MATH.md §5: about 10x worse conditioning).
inline void ExpectPlanarScenesExactButWorseConditioned(CameraClass c, double exact_rotation_deg,
                                                       double exact_translation_rel) {
  std::vector<double> next_planar, next_general;
  for (int seed = 0; seed < 50; ++seed) {
    SyntheticSceneOptions o = SceneOptions(c, 60, 0.0, M_PI, 500 + seed);
    const Outcome general = Solve(c, MakeProblem(o, true));
    o.planar_scene = true;
    const Outcome planar = Solve(c, MakeProblem(o, true));
    ASSERT_EQ(planar.num_solutions, 1) << planar.diagnostics.status.ToString();
    ASSERT_EQ(general.num_solutions, 1) << general.diagnostics.status.ToString();
    EXPECT_LT(planar.best.rotation_deg, exact_rotation_deg) << "seed " << seed;
    EXPECT_LT(planar.best.translation_rel, exact_translation_rel) << "seed " << seed;
    next_planar.push_back(planar.solutions[0].next_singular_value);
    next_general.push_back(general.solutions[0].next_singular_value);
  }
  EXPECT_LT(Median(next_planar), 0.5 * Median(next_general));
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
