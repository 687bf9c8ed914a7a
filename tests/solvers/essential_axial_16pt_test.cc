#include "ncsfm/solvers/essential_axial_16pt.h"
#include "ncsfm/testing/sanitizers.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "essential_noncentral_17pt_test_util.h"

namespace ncsfm {
namespace {

using test::kDeg;

constexpr CameraClass kClass = CameraClass::kAxialFinite;
constexpr int kMinimal = 16;
constexpr int kTrials = 200;
constexpr double kExactRotationDeg = 1e-8;
constexpr double kExactTranslationRel = 1e-9;
// MATH.md §4 table, af at 1e-3 rad RMS (N = 100): medians 0.14 deg and |dt| 0.019.
constexpr double kMathRotationMedianDeg = 0.14;
constexpr double kMathTranslationMedian = 0.019;
// Measured medians at that noise (200 trials): 0.067 deg / 0.0032.
constexpr double kNoise1e3 = 1e-3 / M_SQRT2;

SyntheticSceneOptions Options(int n, double noise, double max_rotation_rad, uint64_t seed) {
  return test::SceneOptions(kClass, n, noise, max_rotation_rad, seed);
}

class Axial16ptExactTest : public ::testing::TestWithParam<int> {};

// Canonical frames moved by random rotations about / shifts along the axis, rotations up to 180 deg.
TEST_P(Axial16ptExactTest, RecoversThePoseToRoundOff) {
  const int n = GetParam();
  double worst_rot = 0.0, worst_t = 0.0;
  for (int seed = 0; seed < testing_sanitizers::SanitizerTrials(kTrials); ++seed) {
    const test::Problem p = test::MakeProblem(Options(n, 0.0, M_PI, seed), /*move_frames=*/true);
    const test::Outcome o = test::Solve(kClass, p);
    ASSERT_EQ(o.num_solutions, 1) << "seed " << seed << ": " << o.diagnostics.status.ToString();
    ASSERT_EQ(o.candidates.size(), 2u);  // both signs
    EXPECT_EQ(o.diagnostics.nullity, 1);
    EXPECT_EQ(o.diagnostics.special_pose, LinearEssentialDiagnostics::SpecialPose::kNone);
    EXPECT_LT(o.candidates[o.best_index].algebraic_residual, 1e-9);
    EXPECT_LE(o.candidates[0].algebraic_residual, o.candidates[1].algebraic_residual);
    EXPECT_EQ(o.candidates[o.best_index].unobservable, kObservableAll);
    worst_rot = std::max(worst_rot, o.best.rotation_deg);
    worst_t = std::max(worst_t, o.best.translation_rel);
  }
  EXPECT_LT(worst_rot, kExactRotationDeg);
  EXPECT_LT(worst_t, kExactTranslationRel);
}

INSTANTIATE_TEST_SUITE_P(MinimalThreeAndHundredTimes, Axial16ptExactTest,
                         ::testing::Values(kMinimal, 3 * kMinimal, 100 * kMinimal));

TEST(Axial16pt, ReturnedMatrixIsTheScaledReducedEssential) {
  const test::Problem p = test::MakeProblem(Options(40, 0.0, M_PI, 3), true);
  std::vector<ReducedEssential> sols;
  ASSERT_EQ(EssentialAxial16pt(p.lines1, p.lines2, &sols), 1);
  const ReducedEssential& e = sols[0];
  EXPECT_EQ(e.camera_class, kClass);
  ASSERT_EQ(e.matrix.rows(), 5);
  ASSERT_EQ(e.unknowns.size(), 17);
  const Eigen::VectorXd truth = EssentialAxialUnknowns(p.truth).normalized();
  EXPECT_LT(std::min((e.unknowns - truth).norm(), (e.unknowns + truth).norm()), 1e-10);
  EXPECT_LT((EssentialAxialMatrixFromUnknowns(e.unknowns) - e.matrix).norm(), 1e-15);
  EXPECT_LT((EssentialAxialUnknownsFromMatrix(e.matrix) - e.unknowns).norm(), 1e-15);
  for (size_t i = 0; i < p.lines1.size(); ++i) {
    const Vector6d l1 = p.lines1[i].Normalized().coordinates(), l2 = p.lines2[i].Normalized().coordinates();
    EXPECT_LT(std::abs(l2.head<5>().dot(e.matrix * l1.head<5>())), 1e-12);
  }
}

TEST(Axial16pt, OneBelowMinimalIsUnderdetermined) {
  const test::Problem p = test::MakeProblem(Options(kMinimal - 1, 0.0, M_PI, 1), true);
  std::vector<ReducedEssential> sols;
  LinearEssentialDiagnostics d;
  EXPECT_EQ(EssentialAxial16pt(p.lines1, p.lines2, LinearEssentialOptions(), &sols, &d), 0);
  EXPECT_EQ(d.status.code(), StatusCode::kUnderdetermined);
  EXPECT_EQ(d.num_unknowns, 17);
}

TEST(Axial16pt, NoiseAccuracyMatchesMathTableAndGrowsSmoothly) {
  test::ExpectMathTableAccuracyAndLinearGrowth(kClass, kNoise1e3, kTrials, kMathRotationMedianDeg,
                                              kMathTranslationMedian);
}

TEST(Axial16pt, PlanarScenesWorkButAreWorseConditioned) {
  test::ExpectPlanarScenesExactButWorseConditioned(kClass, kExactRotationDeg, kExactTranslationRel);
}

struct SubclassCase {
  CameraClass data_class;
  int nullity;  // MATH.md §3: the E_af system on x-slit ff, x-slit fi, central data
};

class Axial16ptSubclassTest : public ::testing::TestWithParam<SubclassCase> {};

TEST_P(Axial16ptSubclassTest, ReportsTheDegeneracy) {
  for (int seed = 0; seed < 10; ++seed) {
    SyntheticSceneOptions o = Options(60, 0.0, M_PI, seed);
    o.camera_class = GetParam().data_class;  // canonical frames: the finite axis / centre on the z axis
    const SyntheticScene scene = MakeSyntheticScene(o);
    std::vector<ReducedEssential> sols;
    LinearEssentialDiagnostics d;
    EXPECT_EQ(EssentialAxial16pt(scene.Lines1(), scene.Lines2(), LinearEssentialOptions(), &sols, &d), 0);
    EXPECT_EQ(d.status.code(), StatusCode::kDegenerate);
    EXPECT_EQ(d.nullity, GetParam().nullity) << CameraClassName(o.camera_class) << " seed " << seed;
    EXPECT_EQ(d.special_pose, LinearEssentialDiagnostics::SpecialPose::kNone);
  }
}

INSTANTIATE_TEST_SUITE_P(MathTable, Axial16ptSubclassTest,
                         ::testing::Values(SubclassCase{CameraClass::kXSlitFiniteFinite, 4},
                                           SubclassCase{CameraClass::kXSlitFiniteInfinite, 7},
                                           SubclassCase{CameraClass::kCentralFinite, 9}));

Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

TEST(Axial16pt, CoincidentAxesFlagTheTranslationAlongTheAxis) {
  Random rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const SyntheticCamera cam = SyntheticCamera::Random(kClass, &rng);
    // Rotation about the axis (half of the trials also flipping it) plus a shift along it.
    Eigen::Matrix3d r = Rz(rng.Uniform(-M_PI, M_PI));
    if (trial % 2 == 1) r = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix() * r;
    const Rigid3d pose(r, Eigen::Vector3d(0.0, 0.0, rng.Uniform(-1.0, 1.0)));
    const test::Problem p = test::MakeProblemWithPose(cam, pose, 60, 100 + trial);
    const test::Outcome o = test::Solve(kClass, p);
    ASSERT_EQ(o.num_solutions, 1) << o.diagnostics.status.ToString();
    EXPECT_EQ(o.diagnostics.nullity, 2);
    EXPECT_EQ(o.diagnostics.special_pose, LinearEssentialDiagnostics::SpecialPose::kCoincidentAxes);
    EXPECT_LT(o.solutions[0].next_singular_value, 1e-9);
    ASSERT_GE(o.best_index, 0);
    const RelativePoseCandidate& c = o.candidates[o.best_index];
    EXPECT_EQ(c.unobservable, kTranslationAlongAxis);
    EXPECT_LT(RotationAngleBetween(c.cam2_from_cam1.rotation, pose.rotation) / kDeg, kExactRotationDeg);
    // The observable part (t1, t2 = 0) is right; the shift along the axis is set to 0.
    EXPECT_LT(c.cam2_from_cam1.translation.norm(), 1e-9);
    EXPECT_LT(c.algebraic_residual, 1e-9);
  }
  // Parallel (not coincident) axes are a regular pose: nullity 1, nothing flagged.
  const SyntheticCamera cam = SyntheticCamera::Random(kClass, &rng);
  const Rigid3d parallel(Rz(0.7), Eigen::Vector3d(0.6, -0.3, 0.4));
  const test::Outcome o = test::Solve(kClass, test::MakeProblemWithPose(cam, parallel, 60, 7));
  ASSERT_EQ(o.num_solutions, 1);
  EXPECT_EQ(o.diagnostics.nullity, 1);
  EXPECT_EQ(o.candidates[o.best_index].unobservable, kObservableAll);
  EXPECT_LT(o.best.translation_rel, kExactTranslationRel);
}

TEST(Axial16pt, AgainstOpenGVSeventeenPointOnAxialData) {
  // OpenGV's 17-point method has no axial model, but it eliminates the R block by a pseudo-inverse,
  // reads R off E and refits t with R fixed, which copes with the axial rank deficiency. The MATH.md af
  // recipe reads R off the partial R blocks, whose coefficients (the moments b) are small for rays
  // meeting a short axis: its rotation is ~2.5x worse. Refined on the algebraic error of the same linear
  // system, it is better than OpenGV's.
  std::vector<double> ours_r, ours_t, refined_r, refined_t, gv_r, gv_t;
  for (int seed = 0; seed < kTrials; ++seed) {
    const test::Problem p = test::MakeProblem(Options(100, 1.0 / 800.0, 40 * kDeg, 3000 + seed), false);
    const test::Outcome o = test::Solve(kClass, p);
    const test::Outcome refined = test::Solve(kClass, p, LinearEssentialOptions(), /*refine=*/true);
    ASSERT_EQ(o.num_solutions, 1);
    const test::PoseError g = test::Error(test::OpenGVSeventeenPoint(p), p.truth);
    ours_r.push_back(o.best.rotation_deg);
    ours_t.push_back(o.best.translation_abs);
    refined_r.push_back(refined.best.rotation_deg);
    refined_t.push_back(refined.best.translation_abs);
    gv_r.push_back(g.rotation_deg);
    gv_t.push_back(g.translation_abs);
  }
  EXPECT_LE(test::Median(refined_r), test::Median(gv_r));
  EXPECT_LE(test::Median(refined_t), test::Median(gv_t));
  EXPECT_LE(test::Median(ours_r), 3.0 * test::Median(gv_r));  // measured 2.6x
  std::printf("axial, N=100, 1px@800, 200 trials, medians: rotation 16pt %.4f, refined %.4f, OpenGV 17pt %.4f deg; "
              "|dt| %.5f, %.5f, %.5f\n",
              test::Median(ours_r), test::Median(refined_r), test::Median(gv_r), test::Median(ours_t),
              test::Median(refined_t), test::Median(gv_t));
}

}  // namespace
}  // namespace ncsfm
