#include "ncsfm/pose/pose_from_xslit_essential.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/SVD>
#include <gtest/gtest.h>
#include <opengv/relative_pose/NoncentralRelativeAdapter.hpp>
#include <opengv/relative_pose/methods.hpp>

#include "ncsfm/solvers/essential_xslit_13pt.h"
#include "ncsfm/solvers/essential_xslit_infinite_10pt.h"
#include "ncsfm/testing/sanitizers.h"
#include "ncsfm/testing/synthetic_scene.h"
#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
// Noiseless: best candidate against the ground truth.
constexpr double kNoiselessRotationToleranceDeg = 1e-8;
constexpr double kNoiselessRelativeTranslationTolerance = 1e-9;
constexpr double kNoiselessParameterTolerance = 1e-9;
// Below this normalised smallest singular value a pose counts as near-unobservable (W unknown, xfi).
constexpr double kMinObservability = 1e-3;
// MATH.md's noise model: 1e-3 rad RMS per ray = 1e-3 / sqrt(2) per axis.
const double kMathNoiseRad = 1e-3 / std::sqrt(2.0);

enum class Mode { kFiniteFiniteKnown, kFiniteFiniteFree, kFiniteInfiniteKnown, kFiniteInfiniteFree };

bool IsFiniteFinite(Mode mode) { return mode == Mode::kFiniteFiniteKnown || mode == Mode::kFiniteFiniteFree; }
bool IsFree(Mode mode) { return mode == Mode::kFiniteFiniteFree || mode == Mode::kFiniteInfiniteFree; }

Eigen::Matrix3d RotZPi() { return Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal(); }

// Noiseless scene options (noise is added with WithMathNoise).
SyntheticSceneOptions SceneOptions(Mode mode, int n, uint64_t seed, double max_rotation_rad) {
  SyntheticSceneOptions options;
  options.camera_class = IsFiniteFinite(mode) ? CameraClass::kXSlitFiniteFinite : CameraClass::kXSlitFiniteInfinite;
  options.num_correspondences = n;
  options.max_rotation_rad = max_rotation_rad;
  options.seed = seed;
  return options;
}

// Linear solver + pose extraction on a scene in canonical frames (the generator's default).
int Solve(Mode mode, const SyntheticScene& scene, std::vector<RelativePoseCandidate>* candidates) {
  candidates->clear();
  std::vector<ReducedEssential> solutions;
  const double w = scene.camera.W(), y = scene.camera.Y();
  if (IsFiniteFinite(mode)) {
    XSlitFiniteFiniteParameters p;
    p.w1 = p.w2 = w;
    p.y1 = p.y2 = y;
    if (EssentialXSlit13pt(scene.Lines1(), scene.Lines2(), IsFree(mode) ? nullptr : &p, &solutions) != 1) return 0;
  } else {
    XSlitFiniteInfiniteParameters p;
    p.w1 = p.w2 = w;
    if (EssentialXSlitInfinite10pt(scene.Lines1(), scene.Lines2(), IsFree(mode) ? nullptr : &p, &solutions) != 1) {
      return 0;
    }
  }
  PoseFromXSlitEssentialOptions options;
  options.estimate_parameters = IsFree(mode);
  Status status;
  const int num = PoseFromXSlitEssential(solutions[0], options, candidates, &status);
  EXPECT_TRUE(status.ok()) << status.ToString();
  return num;
}

// Ground truth in the frames the candidates refer to. With W unknown (finite-infinite) the frames are
// re-oriented so that W >= 0: P -> Rz^[W2<0] P Rz^[W1<0].
Rigid3d ExpectedPose(Mode mode, const SyntheticScene& scene) {
  Rigid3d pose = scene.canonical_cam2_from_cam1;
  if (mode == Mode::kFiniteInfiniteFree && scene.camera.W() < 0.0) {
    const Rigid3d flip(RotZPi(), Eigen::Vector3d::Zero());
    pose = flip * pose * flip;
  }
  return pose;
}

struct Errors {
  double rotation_deg = std::numeric_limits<double>::infinity();
  double translation = std::numeric_limits<double>::infinity();  // |t_est - t_true|
  double relative_translation = std::numeric_limits<double>::infinity();
  double parameters = std::numeric_limits<double>::infinity();  // max |W/Y error| (free modes)
};

Errors CandidateErrors(Mode mode, const SyntheticScene& scene, const RelativePoseCandidate& c) {
  const Rigid3d truth = ExpectedPose(mode, scene);
  Errors e;
  e.rotation_deg = RotationAngleBetween(c.cam2_from_cam1.rotation, truth.rotation) * kRadToDeg;
  e.translation = (c.cam2_from_cam1.translation - truth.translation).norm();
  e.relative_translation = e.translation / truth.translation.norm();
  const double w = scene.camera.W(), y = scene.camera.Y();
  if (mode == Mode::kFiniteFiniteFree) {
    e.parameters = std::max({std::abs(c.w1 - w), std::abs(c.w2 - w), std::abs(c.y1 - y), std::abs(c.y2 - y)});
  } else if (mode == Mode::kFiniteInfiniteFree) {
    e.parameters = std::max(std::abs(c.w1 - std::abs(w)), std::abs(c.w2 - std::abs(w)));
  } else {
    e.parameters = 0.0;
  }
  return e;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// MATH.md §4's noise model: each scene point is displaced by N(0, (sigma |X|)^2) per axis (|X| its distance
// from the view's canonical origin) perpendicular to the clean ray, and the class ray is rebuilt through it;
// sigma = 1e-3 / sqrt(2) gives 1e-3 rad RMS. SyntheticSceneOptions::noise_rad scales the displacement by
// the distance from the ray's origin on the slit instead, which for two finite slits is often much larger
// (measured: 7.5e-3 rad RMS for noise_rad = 1e-3 / sqrt(2)), so it is not used for the comparisons here.
SyntheticScene WithMathNoise(const SyntheticScene& clean, double sigma, uint64_t seed) {
  Random rng(seed);
  SyntheticScene noisy = clean;
  noisy.rays1.clear();
  noisy.rays2.clear();
  noisy.points1.clear();
  noisy.is_outlier.clear();
  for (size_t i = 0; i < clean.rays1.size(); ++i) {
    const Eigen::Vector3d x[2] = {clean.points1[i], clean.canonical_cam2_from_cam1 * clean.points1[i]};
    const Ray* rays[2] = {&clean.rays1[i], &clean.rays2[i]};
    Ray out[2];
    bool ok = true;
    for (int v = 0; v < 2 && ok; ++v) {
      const Eigen::Vector3d d = rays[v]->direction.normalized();
      const Eigen::Vector3d a = d.unitOrthogonal(), b = d.cross(a);
      const double gb = rng.Normal(), ga = rng.Normal();  // one draw each
      const Eigen::Vector3d moved = x[v] + sigma * x[v].norm() * (ga * a + gb * b);
      ok = clean.camera.RayThrough(moved, rays[v], &rng, &out[v]);
    }
    if (!ok) continue;  // the displaced point came too close to a slit (rare)
    noisy.rays1.push_back(out[0]);
    noisy.rays2.push_back(out[1]);
    noisy.points1.push_back(clean.points1[i]);
    noisy.is_outlier.push_back(false);
  }
  return noisy;
}

// RMS angle between each noisy ray and the direction from its origin to the true point.
double RmsRayAngle(const SyntheticScene& scene) {
  double sum = 0.0;
  for (size_t i = 0; i < scene.rays1.size(); ++i) {
    const Ray& r = scene.rays1[i];
    sum += std::pow(AngleBetweenVectors(r.direction, scene.points1[i] - r.origin), 2);
  }
  return std::sqrt(sum / scene.rays1.size());
}

// Local observability of (lambda, R, t, W1, W2) from theta for finite-infinite with W unknown: the smallest
// singular value of d theta / d(lambda, omega, t, W1, W2) over the largest (finite differences).
double FiniteInfiniteObservability(const Rigid3d& pose, double w1, double w2) {
  auto theta = [](const Rigid3d& p, double a, double b) -> Eigen::VectorXd {
    XSlitFiniteInfiniteParameters params;
    params.w1 = a;
    params.w2 = b;
    return XSlitFiniteInfiniteUnknownsFromMatrix(XSlitFiniteInfiniteEssentialFromPose(p, params));
  };
  constexpr double h = 1e-7;
  const Eigen::VectorXd t0 = theta(pose, w1, w2);
  Eigen::MatrixXd jacobian(t0.size(), 9);
  jacobian.col(0) = t0;
  for (int k = 0; k < 3; ++k) {
    Rigid3d rotated = pose;
    rotated.rotation = pose.rotation * Eigen::AngleAxisd(h, Eigen::Vector3d::Unit(k)).toRotationMatrix();
    jacobian.col(1 + k) = (theta(rotated, w1, w2) - t0) / h;
    Rigid3d moved = pose;
    moved.translation(k) += h;
    jacobian.col(4 + k) = (theta(moved, w1, w2) - t0) / h;
  }
  jacobian.col(7) = (theta(pose, w1 + h, w2) - t0) / h;
  jacobian.col(8) = (theta(pose, w1, w2 + h) - t0) / h;
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(jacobian).singularValues();
  return sv(sv.size() - 1) / sv(0);
}

const char* ModeName(Mode mode) {
  switch (mode) {
    case Mode::kFiniteFiniteKnown: return "xff, W,Y known";
    case Mode::kFiniteFiniteFree: return "xff, W,Y free";
    case Mode::kFiniteInfiniteKnown: return "xfi, W known";
    case Mode::kFiniteInfiniteFree: return "xfi, W free";
  }
  return "";
}

int MinimalCount(Mode mode) { return IsFiniteFinite(mode) ? 13 : 10; }

class XSlitPoseTest : public ::testing::TestWithParam<Mode> {};

// Noiseless, rotations anywhere up to 180 degrees, N = minimal, 3x and 100x minimal: the top-ranked
// candidate is the truth to round-off.
TEST_P(XSlitPoseTest, NoiselessIsExact) {
  const Mode mode = GetParam();
  constexpr int kTrials = testing_sanitizers::SanitizerTrials(200);
  for (int multiple : {1, 3, 100}) {
    const int n = multiple * MinimalCount(mode);
    double worst_rotation = 0.0, worst_translation = 0.0, worst_parameters = 0.0;
    int num_top_ranked = 0, num_skipped = 0;
    for (int trial = 0; trial < kTrials; ++trial) {
      const SyntheticScene scene = MakeSyntheticScene(SceneOptions(mode, n, 7000 + 1000 * multiple + trial, M_PI));
      // With W unknown, finite-infinite is degenerate for rotations about e1 or e3 and ill-conditioned
      // near them (see UnknownWIsDegenerateForRotationsAboutE1AndE3): those poses are not required to be exact.
      if (mode == Mode::kFiniteInfiniteFree &&
          FiniteInfiniteObservability(scene.canonical_cam2_from_cam1, scene.camera.W(), scene.camera.W()) <
              kMinObservability) {
        ++num_skipped;
        continue;
      }
      std::vector<RelativePoseCandidate> candidates;
      ASSERT_GT(Solve(mode, scene, &candidates), 0);
      for (size_t i = 1; i < candidates.size(); ++i) {
        EXPECT_LE(candidates[i - 1].algebraic_residual, candidates[i].algebraic_residual);
      }
      // The best candidate against the truth.
      Errors best;
      size_t best_index = 0;
      for (size_t i = 0; i < candidates.size(); ++i) {
        const Errors e = CandidateErrors(mode, scene, candidates[i]);
        if (e.rotation_deg < best.rotation_deg) {
          best = e;
          best_index = i;
        }
      }
      num_top_ranked += best_index == 0;
      worst_rotation = std::max(worst_rotation, best.rotation_deg);
      worst_translation = std::max(worst_translation, best.relative_translation);
      worst_parameters = std::max(worst_parameters, best.parameters);
    }
    std::printf("[%s] N = %d: worst rotation %.3g deg, worst relative translation %.3g, worst W/Y %.3g, "
                "truth top-ranked %d/%d (%d near-unobservable poses skipped)\n",
                ModeName(mode), n, worst_rotation, worst_translation, worst_parameters, num_top_ranked,
                kTrials - num_skipped, num_skipped);
    EXPECT_LT(worst_rotation, kNoiselessRotationToleranceDeg) << "N = " << n;
    EXPECT_LT(worst_translation, kNoiselessRelativeTranslationTolerance) << "N = " << n;
    EXPECT_LT(worst_parameters, kNoiselessParameterTolerance) << "N = " << n;
    EXPECT_EQ(num_top_ranked, kTrials - num_skipped) << "N = " << n;
    EXPECT_LE(num_skipped, kTrials / 20) << "N = " << n;
  }
}

struct NoiseStatistics {
  double median_rotation_deg = 0.0;
  double median_translation = 0.0;
  double median_parameters = 0.0;
  double rms_ray_angle = 0.0;  // mean over scenes of the RMS angular ray noise (rad)
  int num_failed = 0;
};

// The top-ranked candidate (no cheirality) over `trials` scenes, N = 100, R up to 40 deg.
NoiseStatistics MeasureNoise(Mode mode, double noise_rad, int trials, uint64_t seed0) {
  std::vector<double> rotation, translation, parameters;
  NoiseStatistics stats;
  for (int trial = 0; trial < trials; ++trial) {
    const SyntheticScene scene = WithMathNoise(
        MakeSyntheticScene(SceneOptions(mode, 100, seed0 + trial, 40.0 / kRadToDeg)), noise_rad, seed0 + trial);
    stats.rms_ray_angle += RmsRayAngle(scene) / trials;
    std::vector<RelativePoseCandidate> candidates;
    if (Solve(mode, scene, &candidates) == 0) {
      ++stats.num_failed;
      continue;
    }
    const Errors e = CandidateErrors(mode, scene, candidates[0]);
    rotation.push_back(e.rotation_deg);
    translation.push_back(e.translation);
    parameters.push_back(e.parameters);
  }
  stats.median_rotation_deg = Median(rotation);
  stats.median_translation = Median(translation);
  stats.median_parameters = Median(parameters);
  return stats;
}

// MATH.md §4's table (median rotation deg / |dt|), at 1e-3 rad RMS, N = 100.
struct Reference {
  double rotation_deg;
  double translation;
};
Reference MathTable(Mode mode) {
  switch (mode) {
    case Mode::kFiniteFiniteKnown: return {0.27, 0.018};
    case Mode::kFiniteFiniteFree: return {0.14, 0.024};
    case Mode::kFiniteInfiniteKnown: return {0.15, 0.012};
    case Mode::kFiniteInfiniteFree: return {0.41, std::numeric_limits<double>::infinity()};  // rotation only
  }
  return {0.0, 0.0};
}

TEST_P(XSlitPoseTest, NoiseAccuracyIsNoWorseThanMathTable) {
  NCSFM_SKIP_STATISTICAL_TEST_UNDER_SANITIZERS();
  const Mode mode = GetParam();
  const NoiseStatistics s = MeasureNoise(mode, kMathNoiseRad, 200, 90000);
  std::printf("[%s] 1e-3 rad RMS (measured %.2e), N = 100, 200 trials: median rotation %.3f deg, |dt| %.4f, "
              "W/Y %.4f, failed %d\n",
              ModeName(mode), s.rms_ray_angle, s.median_rotation_deg, s.median_translation, s.median_parameters,
              s.num_failed);
  // The angle seen from each ray's own origin is not exactly the model's 1e-3 (measured 1.1e-3 for two
  // finite slits, 1.7e-3 for finite + infinite); this only guards the noise helper.
  EXPECT_GT(s.rms_ray_angle, 0.8e-3);
  EXPECT_LT(s.rms_ray_angle, 2.5e-3);
  EXPECT_EQ(s.num_failed, 0);
  EXPECT_LE(s.median_rotation_deg, MathTable(mode).rotation_deg);
  EXPECT_LE(s.median_translation, MathTable(mode).translation);
}

// Errors grow about linearly with the noise (each doubling of the noise: x1.4 to x2.8).
TEST_P(XSlitPoseTest, ErrorsGrowSmoothlyWithNoise) {
  NCSFM_SKIP_STATISTICAL_TEST_UNDER_SANITIZERS();
  const Mode mode = GetParam();
  double previous = 0.0;
  for (double scale : {0.25, 0.5, 1.0, 2.0}) {
    const NoiseStatistics s = MeasureNoise(mode, scale * kMathNoiseRad, 60, 40000);
    std::printf("[%s] noise x%.2f: median rotation %.4f deg, |dt| %.5f\n", ModeName(mode), scale,
                s.median_rotation_deg, s.median_translation);
    if (previous > 0.0) {
      EXPECT_GT(s.median_rotation_deg, 1.4 * previous) << "noise x" << scale;
      EXPECT_LT(s.median_rotation_deg, 2.8 * previous) << "noise x" << scale;
    }
    previous = s.median_rotation_deg;
  }
}

INSTANTIATE_TEST_SUITE_P(AllModes, XSlitPoseTest,
                         ::testing::Values(Mode::kFiniteFiniteKnown, Mode::kFiniteFiniteFree,
                                           Mode::kFiniteInfiniteKnown, Mode::kFiniteInfiniteFree),
                         [](const auto& info) {
                           switch (info.param) {
                             case Mode::kFiniteFiniteKnown: return std::string("FiniteFiniteKnown");
                             case Mode::kFiniteFiniteFree: return std::string("FiniteFiniteFree");
                             case Mode::kFiniteInfiniteKnown: return std::string("FiniteInfiniteKnown");
                             case Mode::kFiniteInfiniteFree: return std::string("FiniteInfiniteFree");
                           }
                           return std::string();
                         });

// ---------------------------------------------------------------------------------------------------

// Two different cameras of one class (W1 != W2, Y1 != Y2), noiseless, canonical frames.
struct TwoCameraData {
  std::vector<PluckerLine> rays1, rays2;
  SyntheticCamera cam1, cam2;
  Rigid3d cam2_from_cam1;
};

TwoCameraData MakeTwoCameraData(CameraClass camera_class, int n, Random* rng) {
  TwoCameraData d;
  d.cam1 = SyntheticCamera::Random(camera_class, rng);
  d.cam2 = SyntheticCamera::Random(camera_class, rng);
  const Eigen::Vector3d translation = rng->UnitVector3();  // one draw per statement
  d.cam2_from_cam1 = Rigid3d(rng->RotationWithAngle(rng->Uniform(0.3, 2.5)), translation);
  while (static_cast<int>(d.rays1.size()) < n) {
    const double depth = rng->Uniform(4.0, 9.0);
    const Eigen::Vector3d x1 = rng->UnitVector3() * depth;
    Ray ray1, ray2;
    if (!d.cam1.RayThrough(x1, nullptr, rng, &ray1) || !d.cam2.RayThrough(d.cam2_from_cam1 * x1, nullptr, rng, &ray2)) {
      continue;
    }
    d.rays1.push_back(ray1.ToPlucker());
    d.rays2.push_back(ray2.ToPlucker());
  }
  return d;
}

TEST(PoseFromXSlitEssential, DifferentCamerasInTheTwoViews) {
  Random rng(77);
  for (int trial = 0; trial < 40; ++trial) {
    // Finite-finite: W1, Y1, W2, Y2 known, then recovered.
    const TwoCameraData ff = MakeTwoCameraData(CameraClass::kXSlitFiniteFinite, 30, &rng);
    XSlitFiniteFiniteParameters p;
    p.w1 = ff.cam1.W();
    p.y1 = ff.cam1.Y();
    p.w2 = ff.cam2.W();
    p.y2 = ff.cam2.Y();
    std::vector<ReducedEssential> solutions;
    ASSERT_EQ(EssentialXSlit13pt(ff.rays1, ff.rays2, &p, &solutions), 1);
    for (bool free : {false, true}) {
      PoseFromXSlitEssentialOptions options;
      options.estimate_parameters = free;
      std::vector<RelativePoseCandidate> candidates;
      ASSERT_GT(PoseFromXSlitEssential(solutions[0], options, &candidates), 0);
      const RelativePoseCandidate& c = candidates[0];
      EXPECT_LT(RotationAngleBetween(c.cam2_from_cam1.rotation, ff.cam2_from_cam1.rotation) * kRadToDeg,
                kNoiselessRotationToleranceDeg);
      EXPECT_LT((c.cam2_from_cam1.translation - ff.cam2_from_cam1.translation).norm(),
                kNoiselessRelativeTranslationTolerance);
      EXPECT_NEAR(c.w1, p.w1, kNoiselessParameterTolerance);
      EXPECT_NEAR(c.y1, p.y1, kNoiselessParameterTolerance);
      EXPECT_NEAR(c.w2, p.w2, kNoiselessParameterTolerance);
      EXPECT_NEAR(c.y2, p.y2, kNoiselessParameterTolerance);
    }
    // Finite-infinite with W1, W2 known.
    const TwoCameraData fi = MakeTwoCameraData(CameraClass::kXSlitFiniteInfinite, 30, &rng);
    XSlitFiniteInfiniteParameters q;
    q.w1 = fi.cam1.W();
    q.w2 = fi.cam2.W();
    ASSERT_EQ(EssentialXSlitInfinite10pt(fi.rays1, fi.rays2, &q, &solutions), 1);
    std::vector<RelativePoseCandidate> candidates;
    ASSERT_GT(PoseFromXSlitEssential(solutions[0], PoseFromXSlitEssentialOptions(), &candidates), 0);
    EXPECT_LT(RotationAngleBetween(candidates[0].cam2_from_cam1.rotation, fi.cam2_from_cam1.rotation) * kRadToDeg,
              kNoiselessRotationToleranceDeg);
    EXPECT_LT((candidates[0].cam2_from_cam1.translation - fi.cam2_from_cam1.translation).norm(),
              kNoiselessRelativeTranslationTolerance);
  }
}

// Perpendicular pushbroom (theta = pi/2, W = 0): every ray maps to itself (reversed) under Rz(pi) in
// either view, so P, P Rz, Rz P and Rz P Rz explain the (unoriented) data equally well (MATH.md §5).
TEST(PoseFromXSlitEssential, PerpendicularPushbroomReturnsTheTwinsFlagged) {
  constexpr double kEqualResidual = 1e-12;
  SyntheticCamera camera;
  camera.camera_class = CameraClass::kXSlitFiniteInfinite;
  camera.pushbroom_theta = M_PI / 2;
  const Rigid3d flip(RotZPi(), Eigen::Vector3d::Zero());
  for (uint64_t seed = 0; seed < 20; ++seed) {
    SyntheticSceneOptions options;
    options.camera_class = CameraClass::kXSlitFiniteInfinite;
    options.num_correspondences = 40;
    options.seed = 300 + seed;
    const SyntheticScene scene = MakeSyntheticScene(options, camera);
    ASSERT_LT(std::abs(scene.camera.W()), 1e-15);
    for (bool free : {false, true}) {
      XSlitFiniteInfiniteParameters p;
      p.w1 = p.w2 = scene.camera.W();
      std::vector<ReducedEssential> solutions;
      ASSERT_EQ(EssentialXSlitInfinite10pt(scene.Lines1(), scene.Lines2(), free ? nullptr : &p, &solutions), 1);
      PoseFromXSlitEssentialOptions pose_options;
      pose_options.estimate_parameters = free;
      std::vector<RelativePoseCandidate> candidates;
      ASSERT_GE(PoseFromXSlitEssential(solutions[0], pose_options, &candidates), 4);
      const Rigid3d& truth = scene.canonical_cam2_from_cam1;
      const Rigid3d twins[4] = {truth, truth * flip, flip * truth, flip * truth * flip};
      for (const Rigid3d& twin : twins) {
        bool found = false;
        for (size_t i = 0; i < 4; ++i) {
          const RelativePoseCandidate& c = candidates[i];
          EXPECT_NEAR(c.algebraic_residual, candidates[0].algebraic_residual, kEqualResidual);
          EXPECT_TRUE(c.unobservable & kRotationTwofold);
          found |= RotationAngleBetween(c.cam2_from_cam1.rotation, twin.rotation) * kRadToDeg <
                       kNoiselessRotationToleranceDeg &&
                   (c.cam2_from_cam1.translation - twin.translation).norm() < kNoiselessRelativeTranslationTolerance;
        }
        EXPECT_TRUE(found) << "seed " << seed << (free ? " (W free)" : " (W known)");
      }
    }
  }
  // A generic pushbroom (W != 0) is not flagged.
  SyntheticSceneOptions options;
  options.camera_class = CameraClass::kXSlitFiniteInfinite;
  options.num_correspondences = 40;
  const SyntheticScene scene = MakeSyntheticScene(options);
  std::vector<RelativePoseCandidate> candidates;
  ASSERT_GT(Solve(Mode::kFiniteInfiniteKnown, scene, &candidates), 0);
  for (const RelativePoseCandidate& c : candidates) EXPECT_FALSE(c.unobservable & kRotationTwofold);
}

// Not in MATH.md §5 (which states 9/9 at generic poses): with W unknown, finite-infinite loses one
// dimension for rotations about e1 (the direction common to both slits' planes) and about e3 (the
// finite slit), whatever the angle, and is ill-conditioned for small rotations about axes in the x-z plane.
TEST(PoseFromXSlitEssential, UnknownWIsDegenerateForRotationsAboutE1AndE3) {
  Random rng(4);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d t = rng.UnitVector3();
    const double w1 = rng.Uniform(-2.0, 2.0), w2 = rng.Uniform(-2.0, 2.0), angle = rng.Uniform(0.2, 3.0);
    for (int axis : {0, 2}) {
      const Rigid3d pose(Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(axis)).toRotationMatrix(), t);
      EXPECT_LT(FiniteInfiniteObservability(pose, w1, w2), 1e-8) << "axis " << axis;
    }
    const Rigid3d about_y(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix(), t);
    EXPECT_GT(FiniteInfiniteObservability(about_y, w1, w2), kMinObservability);
  }
}

// From a start 10 deg off the truth (noiseless data), PoseFromXSlitEssential with start_rotations returns the
// truth; without iterations, the start itself. `from_start` is left holding that start.
void ExpectRefinementFromGivenStart(const ReducedEssential& essential, const Rigid3d& truth, Random* rng,
                                    int trial, PoseFromXSlitEssentialOptions* from_start) {
  from_start->start_rotations = {
      Eigen::AngleAxisd(10.0 / kRadToDeg, rng->UnitVector3()).toRotationMatrix() * truth.rotation};
  std::vector<RelativePoseCandidate> candidates;
  ASSERT_GT(PoseFromXSlitEssential(essential, *from_start, &candidates), 0);
  EXPECT_LT(RotationAngleBetween(candidates[0].cam2_from_cam1.rotation, truth.rotation) * kRadToDeg,
            kNoiselessRotationToleranceDeg) << "trial " << trial;
  EXPECT_LT((candidates[0].cam2_from_cam1.translation - truth.translation).norm(),
            kNoiselessRelativeTranslationTolerance * truth.translation.norm()) << "trial " << trial;
  // Without iterations the candidate is the start itself (the usual starts would have found the truth).
  PoseFromXSlitEssentialOptions no_iterations = *from_start;
  no_iterations.max_iterations = 0;
  ASSERT_GT(PoseFromXSlitEssential(essential, no_iterations, &candidates), 0);
  EXPECT_LT(RotationAngleBetween(candidates[0].cam2_from_cam1.rotation, from_start->start_rotations[0]), 1e-12);
}

// Finite-infinite with W known, refined from the caller's rotations instead of the scan (RANSAC's local
// optimisation starts from its current model): from 10 deg off the truth, the truth (noiseless); under
// MATH.md's noise, from the truth, the scan's best candidate; a start that is not a rotation is rejected.
TEST(PoseFromXSlitEssential, FiniteInfiniteRefinesFromGivenStartRotations) {
  Random rng(31);
  int same_as_scan = 0;
  constexpr int kTrials = 40;
  for (int trial = 0; trial < kTrials; ++trial) {
    const SyntheticScene clean = MakeSyntheticScene(SceneOptions(Mode::kFiniteInfiniteKnown, 100, 5100 + trial, M_PI));
    const Rigid3d& truth = clean.canonical_cam2_from_cam1;
    XSlitFiniteInfiniteParameters p;
    p.w1 = p.w2 = clean.camera.W();
    std::vector<ReducedEssential> solutions;
    ASSERT_EQ(EssentialXSlitInfinite10pt(clean.Lines1(), clean.Lines2(), &p, &solutions), 1);
    PoseFromXSlitEssentialOptions from_start;
    ExpectRefinementFromGivenStart(solutions[0], truth, &rng, trial, &from_start);

    const SyntheticScene noisy = WithMathNoise(clean, kMathNoiseRad, 6100 + trial);
    ASSERT_EQ(EssentialXSlitInfinite10pt(noisy.Lines1(), noisy.Lines2(), &p, &solutions), 1);
    std::vector<RelativePoseCandidate> scanned, candidates;
    ASSERT_GT(PoseFromXSlitEssential(solutions[0], PoseFromXSlitEssentialOptions(), &scanned), 0);
    from_start.start_rotations = {truth.rotation};
    ASSERT_GT(PoseFromXSlitEssential(solutions[0], from_start, &candidates), 0);
    same_as_scan += RotationAngleBetween(candidates[0].cam2_from_cam1.rotation, scanned[0].cam2_from_cam1.rotation) <
                        1e-8 &&
                    std::abs(candidates[0].algebraic_residual - scanned[0].algebraic_residual) <=
                        1e-9 * scanned[0].algebraic_residual;
  }
  std::printf("from the truth under noise: the scan's best candidate in %d of %d scenes\n", same_as_scan, kTrials);
  EXPECT_GE(same_as_scan, kTrials - 2);

  PoseFromXSlitEssentialOptions invalid;
  invalid.start_rotations = {Eigen::Matrix3d::Identity(), 2.0 * Eigen::Matrix3d::Identity()};
  std::string error;
  EXPECT_FALSE(invalid.IsValid(&error));
  EXPECT_NE(error.find("start_rotations[1]"), std::string::npos) << error;
  invalid.start_rotations = {-Eigen::Matrix3d::Identity()};  // det -1
  EXPECT_FALSE(invalid.IsValid(&error));
}

// Finite-finite from a given rotation instead of the closed form's starts: noiseless, from 10 deg off, the
// truth; without iterations, the start itself.
TEST(PoseFromXSlitEssential, FiniteFiniteRefinesFromGivenStartRotations) {
  Random rng(32);
  for (int trial = 0; trial < 40; ++trial) {
    const SyntheticScene scene = MakeSyntheticScene(SceneOptions(Mode::kFiniteFiniteKnown, 60, 5200 + trial, M_PI));
    const Rigid3d& truth = scene.canonical_cam2_from_cam1;
    XSlitFiniteFiniteParameters p;
    p.w1 = p.w2 = scene.camera.W();
    p.y1 = p.y2 = scene.camera.Y();
    std::vector<ReducedEssential> solutions;
    ASSERT_EQ(EssentialXSlit13pt(scene.Lines1(), scene.Lines2(), &p, &solutions), 1);
    PoseFromXSlitEssentialOptions from_start;
    ExpectRefinementFromGivenStart(solutions[0], truth, &rng, trial, &from_start);
  }
}

TEST(PoseFromXSlitEssential, InvalidInputIsRejected) {
  const SyntheticScene scene = MakeSyntheticScene(SceneOptions(Mode::kFiniteFiniteKnown, 30, 1, M_PI));
  std::vector<ReducedEssential> solutions;
  ASSERT_EQ(EssentialXSlit13pt(scene.Lines1(), scene.Lines2(), nullptr, &solutions), 1);
  std::vector<RelativePoseCandidate> candidates(3);
  Status status;
  // W, Y requested as calibrated but the solver had none.
  EXPECT_EQ(PoseFromXSlitEssential(solutions[0], PoseFromXSlitEssentialOptions(), &candidates, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(candidates.empty());
  ReducedEssential bad = solutions[0];
  bad.camera_class = CameraClass::kAxialFinite;
  PoseFromXSlitEssentialOptions free_options;
  free_options.estimate_parameters = true;
  EXPECT_EQ(PoseFromXSlitEssential(bad, free_options, &candidates, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  bad = solutions[0];
  bad.matrix(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(PoseFromXSlitEssential(bad, free_options, &candidates, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  bad.matrix = Eigen::Matrix3d::Identity();  // wrong size
  EXPECT_EQ(PoseFromXSlitEssential(bad, free_options, &candidates, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  bad = solutions[0];
  bad.matrix.setZero();
  EXPECT_EQ(PoseFromXSlitEssential(bad, free_options, &candidates, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  PoseFromXSlitEssentialOptions invalid = free_options;
  invalid.max_iterations = -1;
  std::string error;
  EXPECT_FALSE(invalid.IsValid(&error));
  EXPECT_FALSE(error.empty());
  EXPECT_EQ(PoseFromXSlitEssential(solutions[0], invalid, &candidates, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  // The valid call works.
  EXPECT_GT(PoseFromXSlitEssential(solutions[0], free_options, &candidates, &status), 0);
  EXPECT_TRUE(status.ok());
}

// OpenGV's 17-point solver (the general non-central one) on x-slit rays: the 6x6 system has a null space
// of dimension 5 (two finite slits) or 8 (finite + infinite) there (MATH.md §3), so it fails, while the
// x-slit solvers succeed. Rays from the generator, 1/800 rad RMS noise (MATH.md's model), N = 100.
TEST(PoseFromXSlitEssential, SucceedsWhereOpenGvSeventeenPointFails) {
  NCSFM_SKIP_STATISTICAL_TEST_UNDER_SANITIZERS();
  constexpr int kTrials = 100;
  constexpr double kFailureDeg = 5.0;
  const double sigma = (1.0 / 800.0) / std::sqrt(2.0);
  for (Mode mode : {Mode::kFiniteFiniteKnown, Mode::kFiniteInfiniteKnown}) {
    int ours_ok = 0, opengv_failed = 0;
    for (int trial = 0; trial < kTrials; ++trial) {
      const SyntheticScene scene = WithMathNoise(
          MakeSyntheticScene(SceneOptions(mode, 100, 5000 + trial, 40.0 / kRadToDeg)), sigma, 5000 + trial);
      const Rigid3d& truth = scene.canonical_cam2_from_cam1;
      std::vector<RelativePoseCandidate> candidates;
      if (Solve(mode, scene, &candidates) > 0 &&
          RotationAngleBetween(candidates[0].cam2_from_cam1.rotation, truth.rotation) * kRadToDeg < kFailureDeg) {
        ++ours_ok;
      }
      // OpenGV: unit bearings, one "camera" per ray at the ray's origin, identity camera rotations.
      opengv::bearingVectors_t bearings1, bearings2;
      opengv::translations_t offsets;
      opengv::rotations_t rotations;
      std::vector<int> cams1, cams2;
      for (size_t i = 0; i < scene.rays1.size(); ++i) {
        bearings1.push_back(scene.rays1[i].direction.normalized());
        bearings2.push_back(scene.rays2[i].direction.normalized());
        cams1.push_back(static_cast<int>(offsets.size()));
        offsets.push_back(scene.rays1[i].origin);
        cams2.push_back(static_cast<int>(offsets.size()));
        offsets.push_back(scene.rays2[i].origin);
      }
      rotations.assign(offsets.size(), Eigen::Matrix3d::Identity());
      const opengv::relative_pose::NoncentralRelativeAdapter adapter(bearings1, bearings2, cams1, cams2, offsets,
                                                                      rotations);
      const opengv::transformation_t t12 = opengv::relative_pose::seventeenpt(adapter);
      const Rigid3d opengv_pose = Rigid3d::FromOpenGV(t12.leftCols<3>(), t12.col(3));
      const bool finite = t12.allFinite() && opengv_pose.rotation.allFinite();
      if (!finite || RotationAngleBetween(opengv_pose.rotation, truth.rotation) * kRadToDeg > kFailureDeg) {
        ++opengv_failed;
      }
    }
    std::printf("[%s] vs OpenGV seventeenpt, %d trials: ours within %.0f deg %d, OpenGV failed %d\n",
                ModeName(mode), kTrials, kFailureDeg, ours_ok, opengv_failed);
    EXPECT_GE(ours_ok, 99 * kTrials / 100);
    EXPECT_GT(opengv_failed, kTrials / 2);
  }
}

}  // namespace
}  // namespace ncsfm
