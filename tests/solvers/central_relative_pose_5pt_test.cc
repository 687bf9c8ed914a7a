#include "ncsfm/solvers/central_relative_pose_5pt.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "ncsfm/pose/pose_from_central_essential.h"
#include "ncsfm/solvers/essential_central_8pt.h"
#include "ncsfm/testing/synthetic_scene.h"

namespace ncsfm {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
// Noiseless: the closest candidate matches the truth to these (rad).
constexpr double kNoiselessRotationTol = 1e-9;
constexpr double kNoiselessDirectionTol = 1e-9;

SyntheticScene CentralScene(int n, double noise, uint64_t seed) {
  SyntheticSceneOptions o;
  o.camera_class = CameraClass::kCentralFinite;
  o.num_correspondences = n;
  o.noise_rad = noise;
  o.max_rotation_rad = M_PI;
  o.seed = seed;
  return MakeSyntheticScene(o);  // canonical = local (centre at the origin)
}

struct Err {
  double rotation = std::numeric_limits<double>::infinity();   // rad
  double direction = std::numeric_limits<double>::infinity();  // rad
};

Err Closest(const std::vector<Rigid3d>& poses, const Rigid3d& truth) {
  Err best;
  for (const Rigid3d& p : poses) {
    const Err e{RotationAngleBetween(p.rotation, truth.rotation), AngleBetweenVectors(p.translation, truth.translation)};
    if (e.rotation + e.direction < best.rotation + best.direction) best = e;
  }
  return best;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double Max(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

TEST(CentralRelativePose5pt, NoiselessIsExactWithBothMethods) {
  for (FivePointMethod method : {FivePointMethod::kNister, FivePointMethod::kStewenius}) {
    CentralRelativePose5ptOptions options;
    options.method = method;
    std::vector<double> rot, dir;
    int candidates = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const SyntheticScene scene = CentralScene(5, 0.0, 10 + trial);
      std::vector<Rigid3d> poses;
      ASSERT_TRUE(CentralRelativePose5pt(options, scene.Lines1(), scene.Lines2(), &poses).ok());
      EXPECT_EQ(poses.size() % 4, 0u);
      candidates += static_cast<int>(poses.size());
      for (const Rigid3d& p : poses) EXPECT_NEAR(p.translation.norm(), 1.0, 1e-12);
      const Err e = Closest(poses, scene.cam2_from_cam1);
      rot.push_back(e.rotation);
      dir.push_back(e.direction);
    }
    std::cout << "[5pt] " << (method == FivePointMethod::kNister ? "nister" : "stewenius")
              << " noiseless: rotation error median " << Median(rot) << " max " << Max(rot)
              << " rad; direction median " << Median(dir) << " max " << Max(dir) << " rad; mean candidates "
              << candidates / 200.0 << "\n";
    // The median is at round-off; a few samples near a degenerate configuration are less accurate.
    EXPECT_LT(Median(rot), kNoiselessRotationTol);
    EXPECT_LT(Median(dir), kNoiselessDirectionTol);
    if (method == FivePointMethod::kStewenius) {
      EXPECT_LT(Max(rot), 1e-6);
    }
  }
}

// 5 points vs the 8-point method on 8, at the same noise: the minimal solver's error grows linearly.
TEST(CentralRelativePose5pt, NoiseGrowthAndComparisonWith8pt) {
  const CentralRelativePose5ptOptions options;
  std::vector<double> medians;
  for (double noise : {1e-4, 1e-3}) {
    std::vector<double> rot5, rot8;
    for (int trial = 0; trial < 100; ++trial) {
      const SyntheticScene scene = CentralScene(8, noise, 300 + trial);
      std::vector<PluckerLine> l1 = scene.Lines1(), l2 = scene.Lines2();
      std::vector<Rigid3d> poses;
      CentralRelativePose5pt(options, std::vector<PluckerLine>(l1.begin(), l1.begin() + 5),
                             std::vector<PluckerLine>(l2.begin(), l2.begin() + 5), &poses);
      rot5.push_back(Closest(poses, scene.cam2_from_cam1).rotation * kRadToDeg);
      std::vector<ReducedEssential> essentials;
      std::vector<RelativePoseCandidate> candidates;
      std::vector<Rigid3d> poses8;
      if (EssentialCentral8pt(l1, l2, &essentials) > 0 && PoseFromCentralFiniteEssential(essentials[0], &candidates) > 0) {
        for (const RelativePoseCandidate& c : candidates) poses8.push_back(c.cam2_from_cam1);
      }
      rot8.push_back(Closest(poses8, scene.cam2_from_cam1).rotation * kRadToDeg);
    }
    std::cout << "[5pt] noise " << noise << " rad: median rotation error 5pt (N = 5) " << Median(rot5)
              << " deg, 8pt (N = 8) " << Median(rot8) << " deg\n";
    medians.push_back(Median(rot5));
    // Minimal samples are noisier than 8-point fits on more data, but of the same order.
    EXPECT_LT(Median(rot5), 5.0 * Median(rot8));
  }
  EXPECT_GT(medians[1], 4.0 * medians[0]);
  EXPECT_LT(medians[1], 25.0 * medians[0]);
}

TEST(CentralRelativePose5pt, MoreThanFiveRanksByResidual) {
  const SyntheticScene scene = CentralScene(20, 0.0, 7);
  std::vector<Rigid3d> poses;
  ASSERT_TRUE(CentralRelativePose5pt(CentralRelativePose5ptOptions(), scene.Lines1(), scene.Lines2(), &poses).ok());
  // The first four candidates are the true essential matrix's decompositions.
  const Err e = Closest(std::vector<Rigid3d>(poses.begin(), poses.begin() + 4), scene.cam2_from_cam1);
  EXPECT_LT(e.rotation, kNoiselessRotationTol);
  EXPECT_LT(e.direction, kNoiselessDirectionTol);
}

TEST(CentralRelativePose5pt, DegenerateAndBadInput) {
  const SyntheticScene scene = CentralScene(5, 0.0, 8);
  std::vector<PluckerLine> l1 = scene.Lines1(), l2 = scene.Lines2();
  const CentralRelativePose5ptOptions options;
  std::vector<Rigid3d> poses(2);
  std::vector<PluckerLine> d1 = l1, d2 = l2;
  d1[4] = d1[1];
  d2[4] = d2[1];
  EXPECT_EQ(CentralRelativePose5pt(options, d1, d2, &poses).code(), StatusCode::kDegenerate);
  EXPECT_TRUE(poses.empty());
  std::vector<PluckerLine> four1(l1.begin(), l1.begin() + 4), four2(l2.begin(), l2.begin() + 4);
  EXPECT_EQ(CentralRelativePose5pt(options, four1, four2, &poses).code(), StatusCode::kUnderdetermined);
  EXPECT_EQ(CentralRelativePose5pt(options, l1, four2, &poses).code(), StatusCode::kInvalidArgument);
  d1 = l1;
  d1[0] = PluckerLine(Eigen::Vector3d(0, std::nan(""), 1), Eigen::Vector3d::Zero());
  EXPECT_EQ(CentralRelativePose5pt(options, d1, l2, &poses).code(), StatusCode::kInvalidArgument);
  d1[0] = PluckerLine(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_EQ(CentralRelativePose5pt(options, d1, l2, &poses).code(), StatusCode::kInvalidArgument);
  // Pure rotation (t = 0): the five-point solvers are not guaranteed to fail, but nothing non-finite
  // may come back.
  SyntheticSceneOptions o;
  o.camera_class = CameraClass::kCentralFinite;
  o.num_correspondences = 5;
  o.pure_rotation = true;
  o.seed = 9;
  const SyntheticScene rot = MakeSyntheticScene(o);
  CentralRelativePose5pt(options, rot.Lines1(), rot.Lines2(), &poses);
  for (const Rigid3d& p : poses) {
    EXPECT_TRUE(p.rotation.allFinite());
    EXPECT_TRUE(p.translation.allFinite());
  }
}

}  // namespace
}  // namespace ncsfm
