// Timing of the linear essential-matrix solvers of the non-central family (EssentialNoncentral17pt,
// EssentialAxial16pt, EssentialAxialInfinite11pt, with and without pose extraction) against OpenGV's
// seventeenpt (Li et al.'s linear 17-point method) and ge (Kneip-Li eigensolver) on the same rays.
// Data: MakeSyntheticScene, 1 px noise at f = 800, R up to 40 deg, |t| in [0.5, 1.5].
//
//   ncsfm_bench_linear_solvers --benchmark_min_time=0.2
//
// The *_Qr / *_Normal variants force the null-space path (QR of the design matrix, or accumulated normal
// equations) at N to locate the switch-over (LinearEssentialOptions::min_correspondences_for_normal_equations).
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>
#include <opengv/relative_pose/NoncentralRelativeAdapter.hpp>
#include <opengv/relative_pose/methods.hpp>

#include "ncsfm/pose/linear_relative_pose.h"
#include "ncsfm/pose/pose_from_axial_essential.h"
#include "ncsfm/pose/pose_from_noncentral_essential.h"
#include "ncsfm/solvers/essential_axial_16pt.h"
#include "ncsfm/solvers/essential_axial_infinite_11pt.h"
#include "ncsfm/solvers/essential_noncentral_17pt.h"
#include "ncsfm/testing/synthetic_scene.h"

namespace ncsfm {
namespace {

constexpr double kNoiseRad = 1.0 / 800.0;  // 1 px at f = 800
constexpr int kNumScenes = 16;              // instances cycled through per benchmark

struct Instance {
  std::vector<PluckerLine> lines1, lines2;
  // OpenGV's view of the same rays: one "camera" per ray (its origin), identity camera rotations.
  opengv::bearingVectors_t bearings1, bearings2;
  std::vector<int> cams1, cams2;
  opengv::translations_t offsets;
  opengv::rotations_t rotations;
  Eigen::Matrix3d r12_init;  // for ge: the true OpenGV rotation perturbed by a few degrees
};

std::vector<Instance> MakeInstances(CameraClass camera_class, int n) {
  std::vector<Instance> out(kNumScenes);
  for (int s = 0; s < kNumScenes; ++s) {
    SyntheticSceneOptions options;
    options.camera_class = camera_class;
    options.num_correspondences = n;
    options.noise_rad = kNoiseRad;
    options.max_rotation_rad = 40.0 * M_PI / 180.0;
    options.seed = 1000 + s;
    const SyntheticScene scene = MakeSyntheticScene(options);
    Instance& in = out[s];
    in.lines1 = scene.Lines1();
    in.lines2 = scene.Lines2();
    for (int i = 0; i < n; ++i) {
      in.bearings1.push_back(scene.rays1[i].direction.normalized());
      in.bearings2.push_back(scene.rays2[i].direction.normalized());
      in.cams1.push_back(2 * i);
      in.cams2.push_back(2 * i + 1);
      in.offsets.push_back(scene.rays1[i].origin);
      in.offsets.push_back(scene.rays2[i].origin);
      in.rotations.push_back(Eigen::Matrix3d::Identity());
      in.rotations.push_back(Eigen::Matrix3d::Identity());
    }
    Random rng(options.seed);
    in.r12_init = scene.cam2_from_cam1.ToOpenGV().rotation * rng.RotationWithAngle(3.0 * M_PI / 180.0);
  }
  return out;
}

using Solver = int (*)(const std::vector<PluckerLine>&, const std::vector<PluckerLine>&,
                       const LinearEssentialOptions&, std::vector<ReducedEssential>*, LinearEssentialDiagnostics*);

CameraClass ClassOf(Solver solver) {
  if (solver == static_cast<Solver>(&EssentialAxial16pt)) return CameraClass::kAxialFinite;
  if (solver == static_cast<Solver>(&EssentialAxialInfinite11pt)) return CameraClass::kAxialInfinite;
  return CameraClass::kNonCentral;
}

// path: 0 = default switch-over, 1 = force the design-matrix (QR) path, 2 = force normal equations. with_pose: add pose/.
void RunOurs(benchmark::State& state, Solver solver, int path, bool with_pose) {
  const CameraClass camera_class = ClassOf(solver);
  const int n = static_cast<int>(state.range(0));
  const std::vector<Instance> instances = MakeInstances(camera_class, n);
  LinearEssentialOptions options;
  if (path == 1) options.min_correspondences_for_normal_equations = n + 1;
  if (path == 2) options.min_correspondences_for_normal_equations = 1;
  std::vector<ReducedEssential> solutions;
  std::vector<RelativePoseCandidate> candidates;
  int64_t k = 0, found = 0;
  for (auto _ : state) {
    const Instance& in = instances[k++ % kNumScenes];
    const int num = solver(in.lines1, in.lines2, options, &solutions, nullptr);
    if (num > 0 && with_pose) {
      if (camera_class == CameraClass::kNonCentral) PoseFromNoncentralEssential(solutions[0], &candidates);
      if (camera_class == CameraClass::kAxialFinite) PoseFromAxialEssential(solutions[0], &candidates);
      if (camera_class == CameraClass::kAxialInfinite) PoseFromAxialInfiniteEssential(solutions[0], &candidates);
    }
    found += num;
    benchmark::DoNotOptimize(solutions.data());
    benchmark::DoNotOptimize(candidates.data());
  }
  state.counters["solutions"] = benchmark::Counter(static_cast<double>(found) / static_cast<double>(k));
}

void BM_Noncentral17pt(benchmark::State& s) { RunOurs(s, &EssentialNoncentral17pt, 0, false); }
void BM_Noncentral17ptWithPose(benchmark::State& s) { RunOurs(s, &EssentialNoncentral17pt, 0, true); }
void BM_Noncentral17pt_Qr(benchmark::State& s) { RunOurs(s, &EssentialNoncentral17pt, 1, false); }
void BM_Noncentral17pt_Normal(benchmark::State& s) { RunOurs(s, &EssentialNoncentral17pt, 2, false); }
void BM_Axial16pt(benchmark::State& s) { RunOurs(s, &EssentialAxial16pt, 0, false); }
void BM_Axial16ptWithPose(benchmark::State& s) { RunOurs(s, &EssentialAxial16pt, 0, true); }
void BM_Axial16pt_Qr(benchmark::State& s) { RunOurs(s, &EssentialAxial16pt, 1, false); }
void BM_Axial16pt_Normal(benchmark::State& s) { RunOurs(s, &EssentialAxial16pt, 2, false); }
void BM_AxialInfinite11pt(benchmark::State& s) { RunOurs(s, &EssentialAxialInfinite11pt, 0, false); }
void BM_AxialInfinite11ptWithPose(benchmark::State& s) { RunOurs(s, &EssentialAxialInfinite11pt, 0, true); }
void BM_AxialInfinite11pt_Qr(benchmark::State& s) { RunOurs(s, &EssentialAxialInfinite11pt, 1, false); }
void BM_AxialInfinite11pt_Normal(benchmark::State& s) { RunOurs(s, &EssentialAxialInfinite11pt, 2, false); }

// OpenGV on the non-central (4-camera rig) data of the same seeds. The adapter is built inside the loop
// (it only stores references), as a caller would for each new set of correspondences.
void BM_OpenGV_seventeenpt(benchmark::State& state) {
  const std::vector<Instance> instances = MakeInstances(CameraClass::kNonCentral, static_cast<int>(state.range(0)));
  int64_t k = 0;
  for (auto _ : state) {
    const Instance& in = instances[k++ % kNumScenes];
    opengv::relative_pose::NoncentralRelativeAdapter adapter(in.bearings1, in.bearings2, in.cams1, in.cams2,
                                                             in.offsets, in.rotations);
    opengv::transformation_t tr = opengv::relative_pose::seventeenpt(adapter);
    benchmark::DoNotOptimize(tr.data());
  }
}

void BM_OpenGV_ge(benchmark::State& state) {
  const std::vector<Instance> instances = MakeInstances(CameraClass::kNonCentral, static_cast<int>(state.range(0)));
  int64_t k = 0;
  for (auto _ : state) {
    const Instance& in = instances[k++ % kNumScenes];
    opengv::relative_pose::NoncentralRelativeAdapter adapter(in.bearings1, in.bearings2, in.cams1, in.cams2,
                                                             in.offsets, in.rotations, in.r12_init);
    opengv::rotation_t r = opengv::relative_pose::ge(adapter);
    benchmark::DoNotOptimize(r.data());
  }
}

BENCHMARK(BM_Noncentral17pt)->Arg(17)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Noncentral17ptWithPose)->Arg(17)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OpenGV_seventeenpt)->Arg(17)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OpenGV_ge)->Arg(17)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Axial16pt)->Arg(16)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Axial16ptWithPose)->Arg(16)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AxialInfinite11pt)->Arg(11)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AxialInfinite11ptWithPose)->Arg(11)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
// Switch-over study.
BENCHMARK(BM_Noncentral17pt_Qr)->Arg(17)->Arg(32)->Arg(64)->Arg(100)->Arg(200)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Noncentral17pt_Normal)->Arg(17)->Arg(32)->Arg(64)->Arg(100)->Arg(200)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Axial16pt_Qr)->Arg(16)->Arg(32)->Arg(64)->Arg(100)->Arg(200)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Axial16pt_Normal)->Arg(16)->Arg(32)->Arg(64)->Arg(100)->Arg(200)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AxialInfinite11pt_Qr)->Arg(11)->Arg(32)->Arg(64)->Arg(100)->Arg(200)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_AxialInfinite11pt_Normal)->Arg(11)->Arg(32)->Arg(64)->Arg(100)->Arg(200)->Unit(benchmark::kMicrosecond);

}  // namespace

// Every class through the same path as the two-view entry point: the class's linear solver plus pose
// extraction (pose/linear_relative_pose.h), on canonical-frame data of that class, 1 px noise.
struct ClassInstance {
  std::vector<PluckerLine> lines1, lines2;
  CanonicalFrame frame;
};

std::vector<ClassInstance> MakeClassInstances(CameraClass camera_class, int n) {
  std::vector<ClassInstance> out(kNumScenes);
  for (int s = 0; s < kNumScenes; ++s) {
    SyntheticSceneOptions options;
    options.camera_class = camera_class;
    options.num_correspondences = n;
    options.noise_rad = kNoiseRad;
    options.max_rotation_rad = 40.0 * M_PI / 180.0;
    options.seed = 2000 + s;
    const SyntheticScene scene = MakeSyntheticScene(options);
    out[s].lines1 = scene.Lines1();
    out[s].lines2 = scene.Lines2();
    out[s].frame.camera_class = camera_class;
    out[s].frame.w = scene.camera.W();
    out[s].frame.y = scene.camera.Y();
  }
  return out;
}

void BM_LinearWithPose(benchmark::State& state, CameraClass camera_class) {
  const int n = state.range(0) == 0 ? MinimalCorrespondences(camera_class) : static_cast<int>(state.range(0));
  const std::vector<ClassInstance> instances = MakeClassInstances(camera_class, n);
  int64_t k = 0, failures = 0;
  ReducedEssential essential;
  std::vector<RelativePoseCandidate> candidates;
  for (auto _ : state) {
    const ClassInstance& in = instances[k++ % kNumScenes];
    const Status st = LinearRelativePoseInCanonicalFrames(camera_class, LinearRelativePoseOptions(), in.lines1,
                                                          in.lines2, in.frame, in.frame, &essential, &candidates);
    failures += !st.ok();
    benchmark::DoNotOptimize(candidates.data());
  }
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["N"] = n;
}
// Arg 0 = the class's minimal count.
BENCHMARK_CAPTURE(BM_LinearWithPose, xslit_13pt, CameraClass::kXSlitFiniteFinite)
    ->Arg(0)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LinearWithPose, xslit_infinite_10pt, CameraClass::kXSlitFiniteInfinite)
    ->Arg(0)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LinearWithPose, central_8pt, CameraClass::kCentralFinite)
    ->Arg(0)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_LinearWithPose, central_infinite_4pt, CameraClass::kCentralInfinite)
    ->Arg(0)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace ncsfm

BENCHMARK_MAIN();
