#include "ncsfm/pose/linear_relative_pose.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "ncsfm/testing/synthetic_scene.h"

namespace ncsfm {
namespace {

constexpr CameraClass kClasses[] = {CameraClass::kNonCentral,        CameraClass::kAxialFinite,
                                    CameraClass::kAxialInfinite,     CameraClass::kXSlitFiniteFinite,
                                    CameraClass::kXSlitFiniteInfinite, CameraClass::kCentralFinite,
                                    CameraClass::kCentralInfinite};

// A noiseless scene of `camera_class` in its canonical frames (the generator's default) and those frames.
SyntheticScene Scene(CameraClass camera_class, int n, uint64_t seed, CanonicalFrame* frame) {
  SyntheticSceneOptions options;
  options.camera_class = camera_class;
  options.num_correspondences = n;
  options.seed = seed;
  const SyntheticScene scene = MakeSyntheticScene(options);
  *frame = CanonicalFrame();
  frame->camera_class = camera_class;
  frame->w = scene.camera.W();
  frame->y = scene.camera.Y();
  return scene;
}

// The essential-only step gives the matrix that the full estimate extracts its poses from, and one of those
// poses is the truth (rotation: central-infinite observes only part of it, MATH.md §5).
TEST(LinearRelativePose, EssentialAloneIsTheFullEstimatesMatrix) {
  for (CameraClass c : kClasses) {
    for (uint64_t seed = 0; seed < 5; ++seed) {
      CanonicalFrame frame;
      const SyntheticScene scene = Scene(c, 3 * MinimalCorrespondences(c), 40 + seed, &frame);
      ReducedEssential alone, full;
      std::vector<RelativePoseCandidate> candidates;
      ASSERT_TRUE(LinearEssentialInCanonicalFrames(c, LinearRelativePoseOptions(), scene.Lines1(), scene.Lines2(),
                                                   frame, frame, &alone)
                      .ok())
          << CameraClassName(c);
      ASSERT_TRUE(LinearRelativePoseInCanonicalFrames(c, LinearRelativePoseOptions(), scene.Lines1(), scene.Lines2(),
                                                      frame, frame, &full, &candidates)
                      .ok())
          << CameraClassName(c);
      EXPECT_EQ(alone.camera_class, c);
      ASSERT_EQ(alone.matrix.rows(), full.matrix.rows());
      ASSERT_EQ(alone.matrix.cols(), full.matrix.cols());
      EXPECT_LT((alone.matrix - full.matrix).norm(), 1e-12 * full.matrix.norm()) << CameraClassName(c);
      if (c == CameraClass::kCentralInfinite) continue;
      double best = INFINITY;
      for (const RelativePoseCandidate& k : candidates) {
        best = std::min(best, RotationAngleBetween(k.cam2_from_cam1.rotation, scene.canonical_cam2_from_cam1.rotation));
      }
      EXPECT_LT(best, 1e-8) << CameraClassName(c) << " seed " << seed;
    }
  }
}

// Both report the solver's failures the same way: too few correspondences, a degenerate system.
TEST(LinearRelativePose, EssentialAloneReportsTheSolversFailures) {
  for (CameraClass c : kClasses) {
    CanonicalFrame frame;
    const SyntheticScene scene = Scene(c, MinimalCorrespondences(c) - 1, 7, &frame);
    ReducedEssential essential;
    std::vector<RelativePoseCandidate> candidates;
    const Status alone = LinearEssentialInCanonicalFrames(c, LinearRelativePoseOptions(), scene.Lines1(),
                                                          scene.Lines2(), frame, frame, &essential);
    const Status full = LinearRelativePoseInCanonicalFrames(c, LinearRelativePoseOptions(), scene.Lines1(),
                                                            scene.Lines2(), frame, frame, &essential, &candidates);
    EXPECT_EQ(alone.code(), StatusCode::kUnderdetermined) << CameraClassName(c) << ": " << alone.ToString();
    EXPECT_EQ(full.code(), alone.code()) << CameraClassName(c);
    EXPECT_TRUE(candidates.empty());
  }
  // Central data fed to the non-central 6x6 system (MATH.md §3: its null space grows).
  SyntheticSceneOptions options;
  options.camera_class = CameraClass::kCentralFinite;
  options.num_correspondences = 60;
  const SyntheticScene central = MakeSyntheticScene(options);
  CanonicalFrame frame;
  frame.camera_class = CameraClass::kNonCentral;
  ReducedEssential essential;
  std::vector<RelativePoseCandidate> candidates;
  const Status alone = LinearEssentialInCanonicalFrames(CameraClass::kNonCentral, LinearRelativePoseOptions(),
                                                        central.Lines1(), central.Lines2(), frame, frame, &essential);
  const Status full =
      LinearRelativePoseInCanonicalFrames(CameraClass::kNonCentral, LinearRelativePoseOptions(), central.Lines1(),
                                          central.Lines2(), frame, frame, &essential, &candidates);
  EXPECT_EQ(alone.code(), StatusCode::kDegenerate) << alone.ToString();
  EXPECT_EQ(full.code(), alone.code()) << full.ToString();
}

}  // namespace
}  // namespace ncsfm
