#include "ncsfm/solvers/essential_axial_infinite_11pt.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "essential_noncentral_17pt_test_util.h"
#include "ncsfm/testing/sanitizers.h"
#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace {

using test::kDeg;

constexpr CameraClass kClass = CameraClass::kAxialInfinite;
constexpr int kMinimal = 11;
constexpr int kTrials = 200;
constexpr double kExactRotationDeg = 1e-8;
constexpr double kExactTranslationRel = 1e-9;
// MATH.md §4 table, ai at 1e-3 rad RMS (N = 100): medians 0.19 deg and |dt| 0.025.
constexpr double kMathRotationMedianDeg = 0.19;
constexpr double kMathTranslationMedian = 0.025;
// Measured medians at that noise (200 trials): 0.026 deg / 0.0032.
constexpr double kNoise1e3 = 1e-3 / M_SQRT2;

SyntheticSceneOptions Options(int n, double noise, double max_rotation_rad, uint64_t seed) {
  return test::SceneOptions(kClass, n, noise, max_rotation_rad, seed);
}

class AxialInfinite11ptExactTest : public ::testing::TestWithParam<int> {};

// Canonical frames moved by random rotations about e1 and arbitrary translations, rotations up to 180 deg.
TEST_P(AxialInfinite11ptExactTest, RecoversThePoseToRoundOff) {
  const int n = GetParam();
  double worst_rot = 0.0, worst_t = 0.0;
  for (int seed = 0; seed < testing_sanitizers::SanitizerTrials(kTrials); ++seed) {
    const test::Problem p = test::MakeProblem(Options(n, 0.0, M_PI, seed), /*move_frames=*/true);
    const test::Outcome o = test::Solve(kClass, p);
    ASSERT_EQ(o.num_solutions, 1) << "seed " << seed << ": " << o.diagnostics.status.ToString();
    ASSERT_EQ(o.candidates.size(), 2u);
    EXPECT_EQ(o.diagnostics.nullity, 1);
    EXPECT_LT(o.candidates[o.best_index].algebraic_residual, 1e-9);
    EXPECT_EQ(o.candidates[o.best_index].unobservable, kObservableAll);
    worst_rot = std::max(worst_rot, o.best.rotation_deg);
    worst_t = std::max(worst_t, o.best.translation_rel);
  }
  EXPECT_LT(worst_rot, kExactRotationDeg);
  EXPECT_LT(worst_t, kExactTranslationRel);
}

INSTANTIATE_TEST_SUITE_P(MinimalThreeAndHundredTimes, AxialInfinite11ptExactTest,
                         ::testing::Values(kMinimal, 3 * kMinimal, 100 * kMinimal));

TEST(AxialInfinite11pt, ReturnedMatrixIsTheScaledReducedEssential) {
  const test::Problem p = test::MakeProblem(Options(40, 0.0, M_PI, 3), true);
  std::vector<ReducedEssential> sols;
  ASSERT_EQ(EssentialAxialInfinite11pt(p.lines1, p.lines2, &sols), 1);
  const ReducedEssential& e = sols[0];
  EXPECT_EQ(e.camera_class, kClass);
  ASSERT_EQ(e.matrix.rows(), 5);
  ASSERT_EQ(e.unknowns.size(), 12);
  const Eigen::VectorXd truth = EssentialAxialInfiniteUnknowns(p.truth).normalized();
  EXPECT_LT(std::min((e.unknowns - truth).norm(), (e.unknowns + truth).norm()), 1e-10);
  EXPECT_LT((EssentialAxialInfiniteMatrixFromUnknowns(e.unknowns) - e.matrix).norm(), 1e-15);
  EXPECT_LT((EssentialAxialInfiniteUnknownsFromMatrix(e.matrix) - e.unknowns).norm(), 1e-15);
  // MATH.md §2: rank 4, right null vector (0, 0, R11, R12, R13) (here up to the unknown R11).
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(e.matrix);
  EXPECT_LT(svd.singularValues()(4), 1e-12 * svd.singularValues()(0));
  for (size_t i = 0; i < p.lines1.size(); ++i) {
    const Vector6d l1 = p.lines1[i].Normalized().coordinates(), l2 = p.lines2[i].Normalized().coordinates();
    EXPECT_LT(std::abs(l2.tail<5>().dot(e.matrix * l1.tail<5>())), 1e-12);
  }
}

TEST(AxialInfinite11pt, OneBelowMinimalIsUnderdetermined) {
  const test::Problem p = test::MakeProblem(Options(kMinimal - 1, 0.0, M_PI, 1), true);
  std::vector<ReducedEssential> sols;
  LinearEssentialDiagnostics d;
  EXPECT_EQ(EssentialAxialInfinite11pt(p.lines1, p.lines2, LinearEssentialOptions(), &sols, &d), 0);
  EXPECT_EQ(d.status.code(), StatusCode::kUnderdetermined);
}

TEST(AxialInfinite11pt, NoiseAccuracyMatchesMathTableAndGrowsSmoothly) {
  test::ExpectMathTableAccuracyAndLinearGrowth(kClass, kNoise1e3, kTrials, kMathRotationMedianDeg,
                                              kMathTranslationMedian);
}

TEST(AxialInfinite11pt, PlanarScenesWorkButAreWorseConditioned) {
  test::ExpectPlanarScenesExactButWorseConditioned(kClass, kExactRotationDeg, kExactTranslationRel);
}

TEST(AxialInfinite11pt, OrthographicDataAreDegenerate) {
  // Central-infinite rays along e3 are perpendicular to e1: a special case of this class.
  for (int seed = 0; seed < 10; ++seed) {
    SyntheticSceneOptions o = Options(60, 0.0, M_PI, seed);
    o.camera_class = CameraClass::kCentralInfinite;
    const SyntheticScene scene = MakeSyntheticScene(o);
    std::vector<ReducedEssential> sols;
    LinearEssentialDiagnostics d;
    EXPECT_EQ(EssentialAxialInfinite11pt(scene.Lines1(), scene.Lines2(), LinearEssentialOptions(), &sols, &d), 0);
    EXPECT_EQ(d.status.code(), StatusCode::kDegenerate);
    EXPECT_GE(d.nullity, 2);
    EXPECT_LT(std::max(d.ray_space_rank1, d.ray_space_rank2), 5);
  }
}

Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

TEST(AxialInfinite11pt, SameInfiniteAxisFlagsTheLostComponents) {
  Random rng(9);
  const Eigen::Matrix3d rz_pi = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d ry_pi = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (int trial = 0; trial < 20; ++trial) {
    const SyntheticCamera cam = SyntheticCamera::Random(kClass, &rng);
    const bool flip = trial % 2 == 1;  // R e1 = -e1
    const Eigen::Matrix3d r = (flip ? rz_pi : Eigen::Matrix3d::Identity()) * Rx(rng.Uniform(-M_PI, M_PI));
    const double baseline = rng.Uniform(0.5, 1.5);  // one draw per statement
    const Rigid3d pose(r, rng.UnitVector3() * baseline);
    const test::Problem p = test::MakeProblemWithPose(cam, pose, 60, 200 + trial);
    const test::Outcome o = test::Solve(kClass, p);
    ASSERT_EQ(o.num_solutions, 1) << o.diagnostics.status.ToString();
    EXPECT_EQ(o.diagnostics.nullity, 2);
    EXPECT_EQ(o.diagnostics.special_pose, LinearEssentialDiagnostics::SpecialPose::kSameInfiniteAxis);
    ASSERT_EQ(o.candidates.size(), 2u);
    // Both sign branches fit exactly: the rotation angle about e1 is 0 or pi relative to the flip.
    const Eigen::Matrix3d base = flip ? rz_pi : Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d other = flip ? ry_pi : Rx(M_PI);
    int found_base = 0, found_other = 0;
    for (const RelativePoseCandidate& c : o.candidates) {
      EXPECT_EQ(c.unobservable, kRotationAboutInfiniteAxis | kTranslationTransverse);
      EXPECT_LT(c.algebraic_residual, 1e-9);
      found_base += RotationAngleBetween(c.cam2_from_cam1.rotation, base) < 1e-9;
      found_other += RotationAngleBetween(c.cam2_from_cam1.rotation, other) < 1e-9;
      // t1 is observable, t2 and t3 are set to 0.
      EXPECT_NEAR(c.cam2_from_cam1.translation.x(), pose.translation.x(), 1e-9);
      EXPECT_EQ(c.cam2_from_cam1.translation.y(), 0.0);
      EXPECT_EQ(c.cam2_from_cam1.translation.z(), 0.0);
    }
    EXPECT_EQ(found_base, 1);
    EXPECT_EQ(found_other, 1);
  }
}

}  // namespace
}  // namespace ncsfm
