// Timing of ncsfm's two-view refinement (RefineRelativePose: gold standard with the deletion test, and the
// pose-only Sampson mode) against OpenGV's optimize_nonlinear on the same rays and from the same start.
// Data: a 4-camera rig (MakeSyntheticScene, non-central), 1 px noise at f = 800, R up to 40 deg, inliers only;
// the start is the truth moved by 1 deg and 2% of |t| (what a linear or minimal estimate gives).
//
//   ncsfm_bench_refine --benchmark_min_time=0.5
#include <vector>

#include <benchmark/benchmark.h>
#include <opengv/relative_pose/methods.hpp>

#include "bench/runner/opengv_adapter.h"
#include "ncsfm/refine/refine_relative_pose.h"
#include "ncsfm/testing/synthetic_scene.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

constexpr double kNoiseRad = 1.0 / 800.0;
constexpr int kNumScenes = 8;  // instances cycled through per benchmark
constexpr double kStartRotationRad = 1.0 * M_PI / 180.0;
constexpr double kStartTranslationFraction = 0.02;

struct Instance {
  std::vector<Ray> rays1, rays2;
  Rigid3d start;
};

const std::vector<Instance>& Instances(int n) {
  static std::vector<std::vector<Instance>> cache(2);
  std::vector<Instance>& out = cache[n == 100 ? 0 : 1];
  if (!out.empty()) return out;
  for (int s = 0; s < kNumScenes; ++s) {
    SyntheticSceneOptions options;
    options.camera_class = CameraClass::kNonCentral;
    options.num_correspondences = n;
    options.noise_rad = kNoiseRad;
    options.max_rotation_rad = 40.0 * M_PI / 180.0;
    options.seed = 2000 + s;
    const SyntheticScene scene = MakeSyntheticScene(options);
    Random rng(3000 + s);
    const Rigid3d& truth = scene.cam2_from_cam1;
    const Eigen::Vector3d direction = rng.UnitVector3();  // one draw per statement
    out.push_back({scene.rays1, scene.rays2,
                   Rigid3d(rng.RotationWithAngle(kStartRotationRad) * truth.rotation,
                           truth.translation + kStartTranslationFraction * truth.translation.norm() * direction)});
  }
  return out;
}

void RunNcsfm(benchmark::State& state, RefineMode mode, bool covariance, bool deletion_test = true) {
  const std::vector<Instance>& instances = Instances(static_cast<int>(state.range(0)));
  RefineOptions options;
  options.mode = mode;
  options.compute_covariance = covariance;
  if (!deletion_test) options.deletion_test_alpha = 0.0;
  size_t k = 0;
  double iterations = 0.0;
  for (auto _ : state) {
    const Instance& in = instances[k++ % instances.size()];
    RefineResult result;
    const Status s = RefineRelativePose(options, in.rays1, in.rays2, CameraClass::kNonCentral, in.start, &result);
    if (!s.ok()) state.SkipWithError(s.message().c_str());
    benchmark::DoNotOptimize(result.cam2_from_cam1);
    iterations += result.num_iterations;
  }
  state.counters["iterations"] = iterations / static_cast<double>(k);
}

void BM_NcsfmRefineGold(benchmark::State& state) { RunNcsfm(state, RefineMode::kGoldStandard, false); }
void BM_NcsfmRefineGoldNoDeletionTest(benchmark::State& state) {
  RunNcsfm(state, RefineMode::kGoldStandard, false, false);
}
void BM_NcsfmRefineGoldCovariance(benchmark::State& state) { RunNcsfm(state, RefineMode::kGoldStandard, true); }
void BM_NcsfmRefineSampson(benchmark::State& state) { RunNcsfm(state, RefineMode::kSampson, false); }

void BM_OpenGVOptimizeNonlinear(benchmark::State& state) {
  const std::vector<Instance>& instances = Instances(static_cast<int>(state.range(0)));
  size_t k = 0;
  for (auto _ : state) {
    const Instance& in = instances[k++ % instances.size()];
    state.PauseTiming();
    auto rays = std::make_unique<bench::internal::OpenGVRays>(in.rays1, in.rays2);
    rays->SetPose(in.start);
    state.ResumeTiming();
    benchmark::DoNotOptimize(opengv::relative_pose::optimize_nonlinear(rays->adapter()));
  }
}

BENCHMARK(BM_NcsfmRefineGold)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NcsfmRefineGoldNoDeletionTest)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NcsfmRefineGoldCovariance)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_NcsfmRefineSampson)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenGVOptimizeNonlinear)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ncsfm

BENCHMARK_MAIN();
