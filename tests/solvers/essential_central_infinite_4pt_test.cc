#include "ncsfm/solvers/essential_central_infinite_4pt.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "ncsfm/geometry/generalized_essential.h"
#include "ncsfm/pose/pose_from_central_essential.h"
#include "ncsfm/testing/synthetic_scene.h"

namespace ncsfm {
namespace {

constexpr double kDeg = M_PI / 180.0;
// Noise-free recovery (issue 3): alpha and gamma to 1e-8 deg, t_perp to 1e-9 |t|.
constexpr double kNoiselessAngleTolDeg = 1e-8;
constexpr double kNoiselessTPerpRelTol = 1e-9;
constexpr double kNoiselessEssentialTol = 1e-10;
// MATH.md §4 accuracy table, central-infinite, N = 100, 1e-3 rad RMS noise, R up to 40 deg: medians.
constexpr double kMathMedianAngleDeg = 0.19;  // max(d alpha, d gamma)
constexpr double kMathMedianTPerp = 0.0038;
const double kMathNoiseRad = 1e-3 / std::sqrt(2.0);
// Median error ratio when the noise doubles (2 in the linear regime).
constexpr double kMinDoublingRatio = 1.6;
constexpr double kMaxDoublingRatio = 2.5;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double AngleDifference(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * M_PI)); }

SyntheticSceneOptions OrthographicOptions(int n, uint64_t seed) {
  SyntheticSceneOptions options;
  options.camera_class = CameraClass::kCentralInfinite;
  options.num_correspondences = n;
  options.seed = seed;
  return options;
}

// E_ci of a pose: E_n rows/cols 3:5 (1-based), as in MATH.md §2.
Eigen::Matrix3d CentralInfiniteEssential(const Rigid3d& pose) {
  return GeneralizedEssentialFromPose(pose).block<3, 3>(2, 2);
}

double EssentialDistance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::Matrix3d an = a / a.norm(), bn = b / b.norm();
  return std::min((an - bn).norm(), (an + bn).norm());
}

struct ObservableErrors {
  double angle_deg = std::numeric_limits<double>::infinity();  // max(d alpha, d gamma)
  double t_perp = std::numeric_limits<double>::infinity();     // |d t_perp|
};

// Errors of the candidate closest to the truth in (alpha, gamma, t_perp).
ObservableErrors BestCandidateErrors(const std::vector<RelativePoseCandidate>& candidates, const Rigid3d& truth) {
  CentralInfiniteObservables expected;
  ObservableErrors best;
  if (!CentralInfiniteObservablesFromPose(truth, &expected)) return best;
  double best_score = std::numeric_limits<double>::infinity();
  for (const RelativePoseCandidate& c : candidates) {
    CentralInfiniteObservables got;
    if (!CentralInfiniteObservablesFromPose(c.cam2_from_cam1, &got)) continue;
    ObservableErrors e;
    e.angle_deg =
        std::max(AngleDifference(got.alpha, expected.alpha), AngleDifference(got.gamma, expected.gamma)) / kDeg;
    e.t_perp = std::abs(got.t_perp - expected.t_perp);
    if (e.angle_deg * kDeg + e.t_perp < best_score) {
      best_score = e.angle_deg * kDeg + e.t_perp;
      best = e;
    }
  }
  return best;
}

bool SolveOrthographic(const std::vector<PluckerLine>& l1, const std::vector<PluckerLine>& l2, const Rigid3d& truth,
                       ObservableErrors* errors, ReducedEssential* essential = nullptr) {
  std::vector<ReducedEssential> solutions;
  if (EssentialCentralInfinite4pt(l1, l2, &solutions) != 1) return false;
  std::vector<RelativePoseCandidate> candidates;
  if (PoseFromCentralInfiniteEssential(solutions[0], &candidates) != 2) return false;
  *errors = BestCandidateErrors(candidates, truth);
  if (essential != nullptr) *essential = solutions[0];
  return true;
}

class Noiseless4ptTest : public ::testing::TestWithParam<int> {};

TEST_P(Noiseless4ptTest, RecoversTheObservablesInEveryTrial) {
  const int n = GetParam();
  double worst_angle = 0.0, worst_t = 0.0, worst_e = 0.0;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    const SyntheticScene scene = MakeSyntheticScene(OrthographicOptions(n, seed));  // R uniform up to 180 deg
    const Rigid3d& truth = scene.canonical_cam2_from_cam1;
    ObservableErrors errors;
    ReducedEssential essential;
    ASSERT_TRUE(SolveOrthographic(scene.Lines1(), scene.Lines2(), truth, &errors, &essential)) << "seed " << seed;
    EXPECT_EQ(essential.camera_class, CameraClass::kCentralInfinite);
    EXPECT_EQ(essential.num_correspondences, n);
    EXPECT_TRUE((essential.matrix.bottomRightCorner<2, 2>().array() == 0.0).all());
    const double e_err = EssentialDistance(essential.matrix, CentralInfiniteEssential(truth));
    const double t_rel = errors.t_perp / truth.translation.norm();
    EXPECT_LT(e_err, kNoiselessEssentialTol) << "seed " << seed;
    EXPECT_LT(errors.angle_deg, kNoiselessAngleTolDeg) << "seed " << seed;
    EXPECT_LT(t_rel, kNoiselessTPerpRelTol) << "seed " << seed;
    worst_angle = std::max(worst_angle, errors.angle_deg);
    worst_t = std::max(worst_t, t_rel);
    worst_e = std::max(worst_e, e_err);
  }
  std::cout << "[4pt noiseless N=" << n << "] worst over 200: max(d alpha, d gamma) " << worst_angle
            << " deg, |d t_perp| / |t| " << worst_t << ", |dE| " << worst_e << "\n";
}

INSTANTIATE_TEST_SUITE_P(MinimalThreeAndHundredTimes, Noiseless4ptTest, ::testing::Values(4, 12, 400));

TEST(EssentialCentralInfinite4pt, UnknownsAreTheFreeEntries) {
  const SyntheticScene scene = MakeSyntheticScene(OrthographicOptions(10, 3));
  std::vector<ReducedEssential> solutions;
  ASSERT_EQ(EssentialCentralInfinite4pt(scene.Lines1(), scene.Lines2(), &solutions), 1);
  const ReducedEssential& e = solutions[0];
  ASSERT_EQ(e.unknowns.size(), 5);
  EXPECT_NEAR(e.unknowns.norm(), 1.0, 1e-14);
  EXPECT_EQ(e.unknowns(0), e.matrix(0, 0));
  EXPECT_EQ(e.unknowns(1), e.matrix(0, 1));
  EXPECT_EQ(e.unknowns(2), e.matrix(0, 2));
  EXPECT_EQ(e.unknowns(3), e.matrix(1, 0));
  EXPECT_EQ(e.unknowns(4), e.matrix(2, 0));
  EXPECT_LT(e.null_singular_value, 1e-12);
  EXPECT_GT(e.next_singular_value, 1e-6);
  // MATH.md §2: right null vector (0, R32, -R31), left null vector (0, R23, -R13).
  const Eigen::Matrix3d& r = scene.canonical_cam2_from_cam1.rotation;
  EXPECT_LT((e.matrix * Eigen::Vector3d(0.0, r(2, 1), -r(2, 0))).norm(), 1e-12);
  EXPECT_LT((Eigen::RowVector3d(0.0, r(1, 2), -r(0, 2)) * e.matrix).norm(), 1e-12);
  // The constraint holds on every (reduced) pair.
  for (size_t i = 0; i < scene.rays1.size(); ++i) {
    const PluckerLine l1 = scene.rays1[i].ToPlucker(), l2 = scene.rays2[i].ToPlucker();
    const Eigen::Vector3d r1(l1.direction().z(), l1.moment().x(), l1.moment().y());
    const Eigen::Vector3d r2(l2.direction().z(), l2.moment().x(), l2.moment().y());
    EXPECT_LT(std::abs(r2.dot(e.matrix * r1)), 1e-12);
  }
}

// The conditioning (shift and scale in x, y) must be undone exactly: moving the canonical frames by
// shifts in x, y, or flipping / rescaling ray directions, gives the E_ci of the moved pose.
TEST(EssentialCentralInfinite4pt, FrameShiftsAndRayOrientationAreHandled) {
  const SyntheticScene scene = MakeSyntheticScene(OrthographicOptions(15, 4));
  const Rigid3d shift1(Eigen::Matrix3d::Identity(), Eigen::Vector3d(30.0, -12.0, 5.0));
  const Rigid3d shift2(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                       Eigen::Vector3d(-4.0, 100.0, 0.0));
  std::vector<PluckerLine> l1, l2;
  for (size_t i = 0; i < scene.rays1.size(); ++i) {
    const double s1 = i % 2 ? -3.0 : 0.5, s2 = i % 3 ? 2.0 : -0.1;
    const PluckerLine a = scene.rays1[i].ToPlucker().Transformed(shift1);
    const PluckerLine b = scene.rays2[i].ToPlucker().Transformed(shift2);
    l1.push_back(PluckerLine(s1 * a.direction(), s1 * a.moment()));
    l2.push_back(PluckerLine(s2 * b.direction(), s2 * b.moment()));
  }
  const Rigid3d moved = shift2 * scene.canonical_cam2_from_cam1 * shift1.Inverse();
  std::vector<ReducedEssential> solutions;
  ASSERT_EQ(EssentialCentralInfinite4pt(l1, l2, &solutions), 1);
  EXPECT_LT(EssentialDistance(solutions[0].matrix, CentralInfiniteEssential(moved)), 1e-10);
}

TEST(EssentialCentralInfinite4pt, OneBelowMinimalIsUnderdetermined) {
  const SyntheticScene scene = MakeSyntheticScene(OrthographicOptions(3, 1));
  std::vector<ReducedEssential> solutions(2);
  Status status;
  EXPECT_EQ(EssentialCentralInfinite4pt(scene.Lines1(), scene.Lines2(), &solutions, &status), 0);
  EXPECT_TRUE(solutions.empty());
  EXPECT_EQ(status.code(), StatusCode::kUnderdetermined);
}

// beta = 0: R = Rz(phi), including pure translation (phi = 0). The images differ by a 2D rigid motion.
TEST(EssentialCentralInfinite4pt, RotationAboutTheViewingDirectionIsDegenerate) {
  for (uint64_t seed = 0; seed < 10; ++seed) {
    for (double phi : {0.0, 0.4, 2.5}) {
      SyntheticSceneOptions options = OrthographicOptions(seed % 2 ? 4 : 40, seed);
      options.max_rotation_rad = 0.0;  // R = I
      const SyntheticScene scene = MakeSyntheticScene(options);
      const Rigid3d spin(Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d::Zero());
      std::vector<PluckerLine> l2;
      for (const Ray& r : scene.rays2) l2.push_back(r.ToPlucker().Transformed(spin));
      std::vector<ReducedEssential> solutions;
      Status status;
      EXPECT_EQ(EssentialCentralInfinite4pt(scene.Lines1(), l2, &solutions, &status), 0);
      EXPECT_EQ(status.code(), StatusCode::kDegenerate);
      EXPECT_EQ(status.message().rfind("rotation about the viewing direction only", 0), 0u) << status.message();
    }
  }
}

TEST(EssentialCentralInfinite4pt, RejectsInvalidInput) {
  const SyntheticScene scene = MakeSyntheticScene(OrthographicOptions(8, 2));
  const std::vector<PluckerLine> l1 = scene.Lines1(), l2 = scene.Lines2();
  std::vector<ReducedEssential> solutions;
  Status status;
  const std::vector<PluckerLine> shorter(l2.begin(), l2.end() - 1);
  EXPECT_EQ(EssentialCentralInfinite4pt(l1, shorter, &solutions, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  std::vector<PluckerLine> bad = l1;
  bad[2] = PluckerLine(Eigen::Vector3d(0.0, 0.0, 1.0), Eigen::Vector3d(std::nan(""), 0.0, 0.0));
  EXPECT_EQ(EssentialCentralInfinite4pt(bad, l2, &solutions, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  bad[2] = PluckerLine(Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(EssentialCentralInfinite4pt(bad, l2, &solutions, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  // A ray that is not along ±e3: the input is not in the canonical frame.
  bad[2] = PluckerLine::FromPointAndDirection(Eigen::Vector3d(1.0, 2.0, 0.0), Eigen::Vector3d(0.01, 0.0, 1.0));
  EXPECT_EQ(EssentialCentralInfinite4pt(l1, bad, &solutions, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("canonical frame"), std::string::npos) << status.message();
}

double Percentile90(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(0.9 * static_cast<double>(v.size() - 1))];
}

struct NoisyStats {
  double angle_median = std::numeric_limits<double>::infinity(), angle_p90 = 0.0;  // deg
  double t_perp_median = std::numeric_limits<double>::infinity(), t_perp_p90 = 0.0;
  int failures = 0;
};

NoisyStats RunNoisy(double noise_rad, int trials, const SyntheticSceneOptions& base) {
  std::vector<double> angles, ts;
  NoisyStats stats;
  for (int trial = 0; trial < trials; ++trial) {
    SyntheticSceneOptions options = base;
    options.noise_rad = noise_rad;
    options.seed = 2000 + trial;
    const SyntheticScene scene = MakeSyntheticScene(options);
    ObservableErrors errors;
    if (!SolveOrthographic(scene.Lines1(), scene.Lines2(), scene.canonical_cam2_from_cam1, &errors)) {
      ++stats.failures;
      continue;
    }
    angles.push_back(errors.angle_deg);
    ts.push_back(errors.t_perp);
  }
  if (!angles.empty()) {
    stats.angle_median = Median(angles);
    stats.angle_p90 = Percentile90(angles);
    stats.t_perp_median = Median(ts);
    stats.t_perp_p90 = Percentile90(ts);
  }
  return stats;
}

TEST(EssentialCentralInfinite4pt, NoisyAccuracyMatchesMathTableAndGrowsSmoothly) {
  SyntheticSceneOptions base = OrthographicOptions(100, 0);
  base.max_rotation_rad = 40.0 * kDeg;
  const NoisyStats at_math = RunNoisy(kMathNoiseRad, 200, base);
  std::cout << "[4pt noise 1e-3 rad RMS, N=100, 200 trials] max(d alpha, d gamma) median / p90 "
            << at_math.angle_median << " / " << at_math.angle_p90 << " deg, |d t_perp| " << at_math.t_perp_median
            << " / " << at_math.t_perp_p90 << "\n";
  EXPECT_EQ(at_math.failures, 0);
  EXPECT_LE(at_math.angle_median, kMathMedianAngleDeg);
  EXPECT_LE(at_math.t_perp_median, kMathMedianTPerp);

  // Linear regime: doubling the noise about doubles the median errors.
  NoisyStats previous;
  for (double scale : {0.125, 0.25, 0.5, 1.0, 2.0, 4.0}) {
    const NoisyStats stats = RunNoisy(scale * kMathNoiseRad, 100, base);
    std::cout << "[4pt noise x" << scale << "] median max(d alpha, d gamma) " << stats.angle_median
              << " deg, |d t_perp| " << stats.t_perp_median << "\n";
    EXPECT_EQ(stats.failures, 0);
    if (scale > 0.125) {
      EXPECT_GT(stats.angle_median / previous.angle_median, kMinDoublingRatio);
      EXPECT_LT(stats.angle_median / previous.angle_median, kMaxDoublingRatio);
      EXPECT_GT(stats.t_perp_median / previous.t_perp_median, kMinDoublingRatio);
      EXPECT_LT(stats.t_perp_median / previous.t_perp_median, kMaxDoublingRatio);
    }
    previous = stats;
  }
}

}  // namespace
}  // namespace ncsfm
