// Timing of the small-sample hypothesis solvers (issue 5) against OpenGV on the same rays, and of
// LO-MSAC at 50% outliers per camera class.
//   - GeneralizedRelativePose6pt (numerical, variable projection + LM) with its default start set and
//     with the RANSAC settings, against opengv::relative_pose::sixpt (Stewénius, algebraic) and ge
//     (Kneip-Li, local, started 3 deg from the truth), N = 6, 4-camera rigs.
//   - CentralRelativePose5pt (OpenGV's five-point solvers behind our conventions), N = 5.
//   - RANSAC per class: RelativePoseEstimator + LoMsac, N = 100, 50% outliers, 1 px, R up to 120 deg,
//     canonical frames, each of the kNumScenes problems once (fixed iteration count, so that runs compare
//     the same problems); counters: success (rotation < 1 deg and, where observable, |dt| < 10% |t|) and
//     samples drawn.
// Data: MakeSyntheticScene, 1 px noise at f = 800 (noiseless for the solver timings: the 6-point timing
// depends little on noise).
//
//   ncsfm_bench_minimal_solvers --benchmark_min_time=0.2
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>
#include <opengv/relative_pose/NoncentralRelativeAdapter.hpp>
#include <opengv/relative_pose/methods.hpp>

#include "ncsfm/ransac/ransac.h"
#include "ncsfm/ransac/relative_pose_estimator.h"
#include "ncsfm/solvers/central_relative_pose_5pt.h"
#include "ncsfm/solvers/generalized_relative_pose_6pt.h"
#include "ncsfm/testing/synthetic_scene.h"

namespace ncsfm {
namespace {

constexpr double kNoiseRad = 1.0 / 800.0;  // 1 px at f = 800
constexpr int kNumScenes = 16;              // instances cycled through per benchmark
constexpr double kDeg = M_PI / 180.0;
// "Found": a returned rotation within this (rad) of the truth on noiseless data (OpenGV's sixpt is
// accurate to ~1e-6 only, so a machine-precision threshold would undercount it).
constexpr double kFoundTol = 1e-3;

struct Instance {
  SyntheticScene scene;
  std::vector<PluckerLine> lines1, lines2;
  // OpenGV's view of the same rays: one "camera" per ray (its origin), identity camera rotations.
  opengv::bearingVectors_t bearings1, bearings2;
  std::vector<int> cams1, cams2;
  opengv::translations_t offsets;
  opengv::rotations_t rotations;
  Eigen::Matrix3d r12_init;  // for ge: the true OpenGV rotation perturbed by 3 degrees
};

std::vector<Instance> MakeInstances(CameraClass camera_class, int n, double noise) {
  std::vector<Instance> out(kNumScenes);
  for (int s = 0; s < kNumScenes; ++s) {
    SyntheticSceneOptions options;
    options.camera_class = camera_class;
    options.num_correspondences = n;
    options.noise_rad = noise;
    options.max_rotation_rad = 120.0 * kDeg;
    options.seed = 3000 + s;
    Instance& in = out[s];
    in.scene = MakeSyntheticScene(options);
    in.lines1 = in.scene.Lines1();
    in.lines2 = in.scene.Lines2();
    for (int i = 0; i < n; ++i) {
      in.bearings1.push_back(in.scene.rays1[i].direction.normalized());
      in.bearings2.push_back(in.scene.rays2[i].direction.normalized());
      in.cams1.push_back(2 * i);
      in.cams2.push_back(2 * i + 1);
      in.offsets.push_back(in.scene.rays1[i].origin);
      in.offsets.push_back(in.scene.rays2[i].origin);
      in.rotations.push_back(Eigen::Matrix3d::Identity());
      in.rotations.push_back(Eigen::Matrix3d::Identity());
    }
    Random rng(options.seed);
    in.r12_init = in.scene.cam2_from_cam1.ToOpenGV().rotation * rng.RotationWithAngle(3.0 * kDeg);
  }
  return out;
}

// Counter found: fraction of instances whose true rotation is within kFoundTol of a returned one.
void Run6pt(benchmark::State& state, const GeneralizedRelativePose6ptOptions& options) {
  const std::vector<Instance> instances = MakeInstances(CameraClass::kNonCentral, 6, 0.0);
  std::vector<Rigid3d> solutions;
  int64_t k = 0, found = 0, num = 0;
  for (auto _ : state) {
    const Instance& in = instances[k++ % kNumScenes];
    GeneralizedRelativePose6pt(options, in.lines1, in.lines2, &solutions);
    num += static_cast<int64_t>(solutions.size());
    for (const Rigid3d& s : solutions) {
      if (RotationAngleBetween(s.rotation, in.scene.cam2_from_cam1.rotation) < kFoundTol) {
        ++found;
        break;
      }
    }
    benchmark::DoNotOptimize(solutions.data());
  }
  state.counters["found"] = static_cast<double>(found) / static_cast<double>(k);
  state.counters["solutions"] = static_cast<double>(num) / static_cast<double>(k);
}

void BM_Generalized6pt_Default(benchmark::State& state) { Run6pt(state, GeneralizedRelativePose6ptOptions()); }

// RANSAC's settings for a minimal sample of a class with a direction-aligning start
// (ransac/relative_pose_estimator.cc, SixPointOptions).
void BM_Generalized6pt_RansacStart(benchmark::State& state) {
  GeneralizedRelativePose6ptOptions options;
  options.num_start_sets = 0;
  options.max_iterations = 10;
  Run6pt(state, options);
}

void BM_OpenGV_sixpt(benchmark::State& state) {
  const std::vector<Instance> instances = MakeInstances(CameraClass::kNonCentral, 6, 0.0);
  int64_t k = 0, found = 0;
  for (auto _ : state) {
    const Instance& in = instances[k++ % kNumScenes];
    opengv::relative_pose::NoncentralRelativeAdapter adapter(in.bearings1, in.bearings2, in.cams1, in.cams2,
                                                             in.offsets, in.rotations);
    const opengv::rotations_t rotations = opengv::relative_pose::sixpt(adapter);
    for (const Eigen::Matrix3d& r12 : rotations) {
      if (RotationAngleBetween(r12.transpose(), in.scene.cam2_from_cam1.rotation) < kFoundTol) {
        ++found;
        break;
      }
    }
    benchmark::DoNotOptimize(rotations.data());
  }
  state.counters["found"] = static_cast<double>(found) / static_cast<double>(k);
}

void BM_OpenGV_ge(benchmark::State& state) {
  const std::vector<Instance> instances = MakeInstances(CameraClass::kNonCentral, 6, 0.0);
  int64_t k = 0, found = 0;
  for (auto _ : state) {
    const Instance& in = instances[k++ % kNumScenes];
    opengv::relative_pose::NoncentralRelativeAdapter adapter(in.bearings1, in.bearings2, in.cams1, in.cams2,
                                                             in.offsets, in.rotations, in.r12_init);
    const opengv::rotation_t r12 = opengv::relative_pose::ge(adapter);
    found += RotationAngleBetween(r12.transpose(), in.scene.cam2_from_cam1.rotation) < kFoundTol;
    benchmark::DoNotOptimize(r12.data());
  }
  state.counters["found"] = static_cast<double>(found) / static_cast<double>(k);
}

void BM_Central5pt(benchmark::State& state, FivePointMethod method) {
  const std::vector<Instance> instances = MakeInstances(CameraClass::kCentralFinite, 5, 0.0);
  CentralRelativePose5ptOptions options;
  options.method = method;
  std::vector<Rigid3d> poses;
  int64_t k = 0;
  for (auto _ : state) {
    const Instance& in = instances[k++ % kNumScenes];
    CentralRelativePose5pt(options, in.lines1, in.lines2, &poses);
    benchmark::DoNotOptimize(poses.data());
  }
}

void BM_Ransac50(benchmark::State& state, CameraClass camera_class) {
  std::vector<SyntheticScene> scenes;
  for (int s = 0; s < kNumScenes; ++s) {
    SyntheticSceneOptions options;
    options.camera_class = camera_class;
    options.num_correspondences = 100;
    options.noise_rad = kNoiseRad;
    options.outlier_ratio = 0.5;
    options.max_rotation_rad = 120.0 * kDeg;
    options.seed = 4000 + s;
    scenes.push_back(MakeSyntheticScene(options));
  }
  int64_t k = 0, successes = 0, samples = 0;
  for (auto _ : state) {
    const SyntheticScene& sc = scenes[k % kNumScenes];
    state.PauseTiming();
    CanonicalFrame frame;
    frame.camera_class = camera_class;
    frame.w = sc.camera.W();
    frame.y = sc.camera.Y();
    std::vector<Ray> c1, c2;
    for (size_t i = 0; i < sc.rays1.size(); ++i) {
      c1.push_back(sc.rays1[i].Transformed(sc.canonical_from_local));
      c2.push_back(sc.rays2[i].Transformed(sc.canonical_from_local));
    }
    const RelativePoseEstimator estimator(camera_class, LinearRelativePoseOptions(), frame, frame, c1, c2);
    RansacOptions ransac;
    ransac.max_error = 0.25 * kDeg;
    ransac.random_seed = static_cast<uint64_t>(k);
    ransac.max_iterations = 20000;
    state.ResumeTiming();
    const RansacReport<Rigid3d> report = LoMsac<RelativePoseEstimator>(ransac, estimator).Estimate();
    state.PauseTiming();
    const Rigid3d& truth = sc.canonical_cam2_from_cam1;
    bool good = report.success;
    if (good && camera_class != CameraClass::kCentralInfinite) {
      good = RotationAngleBetween(report.model.rotation, truth.rotation) < kDeg;
    }
    if (good && IsScaleObservable(camera_class)) {
      good = (report.model.translation - truth.translation).norm() < 0.1 * truth.translation.norm();
    }
    successes += good;
    samples += report.num_trials;
    ++k;
    state.ResumeTiming();
  }
  state.counters["success"] = static_cast<double>(successes) / static_cast<double>(k);
  state.counters["samples"] = static_cast<double>(samples) / static_cast<double>(k);
}

BENCHMARK(BM_Generalized6pt_Default)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Generalized6pt_RansacStart)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OpenGV_sixpt)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OpenGV_ge)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Central5pt, stewenius, FivePointMethod::kStewenius)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Central5pt, nister, FivePointMethod::kNister)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Ransac50, central_finite, CameraClass::kCentralFinite)->Iterations(kNumScenes)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Ransac50, central_infinite, CameraClass::kCentralInfinite)->Iterations(kNumScenes)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Ransac50, axial_finite, CameraClass::kAxialFinite)->Iterations(kNumScenes)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Ransac50, axial_infinite, CameraClass::kAxialInfinite)->Iterations(kNumScenes)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Ransac50, xslit, CameraClass::kXSlitFiniteFinite)->Iterations(kNumScenes)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Ransac50, xslit_infinite, CameraClass::kXSlitFiniteInfinite)->Iterations(kNumScenes)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Ransac50, non_central, CameraClass::kNonCentral)->Iterations(kNumScenes)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ncsfm

BENCHMARK_MAIN();
