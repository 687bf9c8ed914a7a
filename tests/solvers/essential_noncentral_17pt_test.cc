#include "ncsfm/solvers/essential_noncentral_17pt.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "essential_noncentral_17pt_test_util.h"
#include "ncsfm/geometry/generalized_essential.h"
#include "ncsfm/testing/sanitizers.h"

namespace ncsfm {
namespace {

using test::kDeg;

constexpr CameraClass kClass = CameraClass::kNonCentral;
constexpr int kMinimal = 17;
constexpr int kTrials = 200;
// Noiseless: the brief's bounds (measured maxima over 200 trials: 1.3e-11 deg / 4.8e-13 at 17,
// <1e-12 deg at 51 and 1700).
constexpr double kExactRotationDeg = 1e-8;
constexpr double kExactTranslationRel = 1e-9;
// MATH.md §4 table, n at 1e-3 rad RMS (N = 100): medians 0.069 deg and |dt| 0.0062.
constexpr double kMathRotationMedianDeg = 0.069;
constexpr double kMathTranslationMedian = 0.0062;
// Measured medians at that noise (200 trials): 0.0355 deg / 0.0029.
constexpr double kNoise1e3 = 1e-3 / M_SQRT2;  // per axis => 1e-3 rad RMS per ray

SyntheticSceneOptions Options(int n, double noise, double max_rotation_rad, uint64_t seed) {
  return test::SceneOptions(kClass, n, noise, max_rotation_rad, seed);
}

class Noncentral17ptExactTest : public ::testing::TestWithParam<int> {};

TEST_P(Noncentral17ptExactTest, RecoversThePoseToRoundOff) {
  const int n = GetParam();
  double worst_rot = 0.0, worst_t = 0.0;
  for (int seed = 0; seed < testing_sanitizers::SanitizerTrials(kTrials); ++seed) {
    const test::Problem p = test::MakeProblem(Options(n, 0.0, M_PI, seed), /*move_frames=*/true);
    const test::Outcome o = test::Solve(kClass, p);
    ASSERT_EQ(o.num_solutions, 1) << "seed " << seed << ": " << o.diagnostics.status.ToString();
    ASSERT_EQ(o.candidates.size(), 1u);
    EXPECT_EQ(o.diagnostics.nullity, 1) << "seed " << seed;
    EXPECT_EQ(o.candidates[0].unobservable, kObservableAll);
    EXPECT_LT(o.candidates[0].algebraic_residual, 1e-9) << "seed " << seed;
    worst_rot = std::max(worst_rot, o.best.rotation_deg);
    worst_t = std::max(worst_t, o.best.translation_rel);
  }
  EXPECT_LT(worst_rot, kExactRotationDeg);
  EXPECT_LT(worst_t, kExactTranslationRel);
}

INSTANTIATE_TEST_SUITE_P(MinimalThreeAndHundredTimes, Noncentral17ptExactTest,
                         ::testing::Values(kMinimal, 3 * kMinimal, 100 * kMinimal));

TEST(Noncentral17pt, ReturnedMatrixIsTheScaledGeneralizedEssential) {
  const test::Problem p = test::MakeProblem(Options(40, 0.0, M_PI, 3), true);
  std::vector<ReducedEssential> sols;
  ASSERT_EQ(EssentialNoncentral17pt(p.lines1, p.lines2, &sols), 1);
  const ReducedEssential& e = sols[0];
  EXPECT_EQ(e.camera_class, kClass);
  ASSERT_EQ(e.matrix.rows(), 6);
  EXPECT_EQ(e.unknowns.size(), 18);
  EXPECT_NEAR(e.unknowns.norm(), 1.0, 1e-12);
  EXPECT_EQ(e.num_correspondences, 40);
  EXPECT_LT(e.null_singular_value, 1e-12);
  EXPECT_GT(e.next_singular_value, 1e-4);
  const Eigen::VectorXd truth = EssentialNoncentralUnknowns(p.truth).normalized();
  EXPECT_LT(std::min((e.unknowns - truth).norm(), (e.unknowns + truth).norm()), 1e-10);
  EXPECT_LT((EssentialNoncentralMatrixFromUnknowns(e.unknowns) - e.matrix).norm(), 0.0 + 1e-15);
  EXPECT_LT((EssentialNoncentralUnknownsFromMatrix(e.matrix) - e.unknowns).norm(), 1e-15);
  for (size_t i = 0; i < p.lines1.size(); ++i) {
    const PluckerLine l1 = p.lines1[i].Normalized(), l2 = p.lines2[i].Normalized();
    EXPECT_LT(std::abs(l2.coordinates().dot(e.matrix * l1.coordinates())), 1e-12);
  }
}

TEST(Noncentral17pt, OneBelowMinimalIsUnderdetermined) {
  const test::Problem p = test::MakeProblem(Options(kMinimal - 1, 0.0, M_PI, 1), true);
  std::vector<ReducedEssential> sols(2);
  LinearEssentialDiagnostics d;
  EXPECT_EQ(EssentialNoncentral17pt(p.lines1, p.lines2, LinearEssentialOptions(), &sols, &d), 0);
  EXPECT_TRUE(sols.empty());
  EXPECT_EQ(d.status.code(), StatusCode::kUnderdetermined);
  EXPECT_EQ(d.nullity, -1);
  EXPECT_EQ(d.num_correspondences, kMinimal - 1);
}

TEST(Noncentral17pt, InvalidInputIsRejected) {
  const test::Problem p = test::MakeProblem(Options(30, 0.0, M_PI, 2), false);
  std::vector<ReducedEssential> sols;
  LinearEssentialDiagnostics d;
  std::vector<PluckerLine> shorter(p.lines2.begin(), p.lines2.end() - 1);
  EXPECT_EQ(EssentialNoncentral17pt(p.lines1, shorter, LinearEssentialOptions(), &sols, &d), 0);
  EXPECT_EQ(d.status.code(), StatusCode::kInvalidArgument);
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    std::vector<PluckerLine> l1 = p.lines1;
    l1[7] = PluckerLine(Eigen::Vector3d(1.0, bad, 0.0), Eigen::Vector3d(0.0, 0.0, 1.0));
    EXPECT_EQ(EssentialNoncentral17pt(l1, p.lines2, LinearEssentialOptions(), &sols, &d), 0);
    EXPECT_EQ(d.status.code(), StatusCode::kInvalidArgument);
    EXPECT_NE(d.status.message().find("ray 7"), std::string::npos) << d.status.message();
  }
  std::vector<PluckerLine> l2 = p.lines2;
  l2[3] = PluckerLine::AtInfinity(Eigen::Vector3d::UnitX());
  EXPECT_EQ(EssentialNoncentral17pt(p.lines1, l2, LinearEssentialOptions(), &sols, &d), 0);
  EXPECT_EQ(d.status.code(), StatusCode::kInvalidArgument);
  LinearEssentialOptions bad_options;
  bad_options.svd_nullity_tolerance = 0.0;
  std::string error;
  EXPECT_FALSE(bad_options.IsValid(&error));
  EXPECT_EQ(EssentialNoncentral17pt(p.lines1, p.lines2, bad_options, &sols, &d), 0);
  EXPECT_EQ(d.status.code(), StatusCode::kInvalidArgument);
}

TEST(Noncentral17pt, NoiseAccuracyMatchesMathTableAndGrowsSmoothly) {
  test::ExpectMathTableAccuracyAndLinearGrowth(kClass, kNoise1e3, kTrials, kMathRotationMedianDeg,
                                              kMathTranslationMedian);
}

TEST(Noncentral17pt, PlanarScenesWorkButAreWorseConditioned) {
  test::ExpectPlanarScenesExactButWorseConditioned(kClass, kExactRotationDeg, kExactTranslationRel);
}

// MATH.md §3: nullity of the 6x6 system on data of each special class (canonical and moved frames).
struct SubclassCase {
  CameraClass data_class;
  int nullity;
};

class Noncentral17ptSubclassTest : public ::testing::TestWithParam<SubclassCase> {};

TEST_P(Noncentral17ptSubclassTest, ReportsTheDegeneracyWithTheTableNullity) {
  for (int seed = 0; seed < 10; ++seed) {
    for (bool moved : {false, true}) {
      SyntheticSceneOptions o = Options(60, 0.0, M_PI, seed);
      o.camera_class = GetParam().data_class;
      o.random_local_frames = moved;
      const SyntheticScene scene = MakeSyntheticScene(o);
      std::vector<ReducedEssential> sols;
      LinearEssentialDiagnostics d;
      for (int path : {0, 1}) {
        LinearEssentialOptions options;
        options.min_correspondences_for_normal_equations = path == 0 ? 1000 : 1;
        EXPECT_EQ(EssentialNoncentral17pt(scene.Lines1(), scene.Lines2(), options, &sols, &d), 0);
        EXPECT_EQ(d.status.code(), StatusCode::kDegenerate);
        EXPECT_EQ(d.nullity, GetParam().nullity) << CameraClassName(o.camera_class) << " seed " << seed;
        EXPECT_EQ(d.singular_values.size(), 18);  // the full decomposition ran
      }
      // With noise the true solution leaves the null space but the structural part stays: still refused
      // (by the nullity or, for axial data, the ray-space rank).
      o.noise_rad = 1e-3;
      const SyntheticScene noisy = MakeSyntheticScene(o);
      EXPECT_EQ(EssentialNoncentral17pt(noisy.Lines1(), noisy.Lines2(), LinearEssentialOptions(), &sols, &d), 0);
      EXPECT_EQ(d.status.code(), StatusCode::kDegenerate) << CameraClassName(o.camera_class);
      EXPECT_TRUE(d.nullity >= 2 || std::min(d.ray_space_rank1, d.ray_space_rank2) < 6);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(MathTable, Noncentral17ptSubclassTest,
                         ::testing::Values(SubclassCase{CameraClass::kAxialFinite, 2},
                                           SubclassCase{CameraClass::kAxialInfinite, 7},
                                           SubclassCase{CameraClass::kXSlitFiniteFinite, 5},
                                           SubclassCase{CameraClass::kXSlitFiniteInfinite, 8},
                                           SubclassCase{CameraClass::kCentralFinite, 10},
                                           SubclassCase{CameraClass::kCentralInfinite, 14}));

TEST(Noncentral17pt, NoisyAxialDataAreCaughtByTheRaySpaceRank) {
  SyntheticSceneOptions o = Options(100, 1e-3, 40 * kDeg, 4);
  o.camera_class = CameraClass::kAxialFinite;
  o.random_local_frames = true;
  const SyntheticScene scene = MakeSyntheticScene(o);
  std::vector<ReducedEssential> sols;
  LinearEssentialDiagnostics d;
  EXPECT_EQ(EssentialNoncentral17pt(scene.Lines1(), scene.Lines2(), LinearEssentialOptions(), &sols, &d), 0);
  EXPECT_EQ(d.nullity, 1);  // only the structural null vector: by itself this would look like a solution
  EXPECT_EQ(d.ray_space_rank1, 5);
  EXPECT_EQ(d.ray_space_rank2, 5);
  EXPECT_EQ(d.status.code(), StatusCode::kDegenerate);
  EXPECT_NE(d.status.message().find("span only 5 of the 6"), std::string::npos) << d.status.message();
}

TEST(Noncentral17pt, QrAndNormalEquationPathsAgree) {
  for (int seed = 0; seed < 20; ++seed) {
    for (double noise : {0.0, 1e-3}) {
      const test::Problem p = test::MakeProblem(Options(80, noise, M_PI, 300 + seed), true);
      LinearEssentialOptions qr, normal, full;
      qr.min_correspondences_for_normal_equations = 1000;
      normal.min_correspondences_for_normal_equations = 1;
      full.full_spectrum = true;
      std::vector<ReducedEssential> a, b, c;
      LinearEssentialDiagnostics da, db, dc;
      ASSERT_EQ(EssentialNoncentral17pt(p.lines1, p.lines2, qr, &a, &da), 1);
      ASSERT_EQ(EssentialNoncentral17pt(p.lines1, p.lines2, normal, &b, &db), 1);
      ASSERT_EQ(EssentialNoncentral17pt(p.lines1, p.lines2, full, &c, &dc), 1);
      EXPECT_FALSE(da.used_normal_equations);
      EXPECT_TRUE(db.used_normal_equations);
      EXPECT_EQ(da.singular_values.size(), 2);
      EXPECT_EQ(dc.singular_values.size(), 18);
      // Same null vector (sign fixed by the solver); noisy: the least-squares vector of both.
      EXPECT_LT((a[0].unknowns - b[0].unknowns).norm(), noise > 0 ? 1e-10 : 1e-11);
      EXPECT_LT((a[0].unknowns - c[0].unknowns).norm(), 1e-11);
      // The fast singular values match the full decomposition's: sigma_1 to the power-iteration estimate
      // of the largest value they are normalised by, sigma_2 (a Rayleigh quotient, an upper bound) within
      // a few %.
      EXPECT_NEAR(a[0].next_singular_value, c[0].next_singular_value, 0.05 * c[0].next_singular_value);
      EXPECT_GE(a[0].next_singular_value, 0.99 * c[0].next_singular_value);
      if (noise > 0) {
        EXPECT_NEAR(a[0].null_singular_value, c[0].null_singular_value, 0.02 * c[0].null_singular_value);
      }
    }
  }
}

TEST(Noncentral17pt, ConditioningMakesFarFramesHarmless) {
  // The same rigs expressed in frames 200 units from the rig: the moments b are then ~200x the directions.
  // Conditioned, the solver sees (nearly) the same system as for the near frame; unconditioned, the ray
  // matrices become ill-conditioned (smallest singular value ~200^-2 smaller), enough for the ray-space
  // test to refuse some of them (measured: 12 of 50).
  std::vector<double> near_errors, far_errors;
  int raw_refused = 0;
  for (int seed = 0; seed < 50; ++seed) {
    const SyntheticScene scene = MakeSyntheticScene(Options(100, kNoise1e3, 40 * kDeg, 700 + seed));
    const Rigid3d far(Eigen::Matrix3d::Identity(), Eigen::Vector3d(200.0, -150.0, 100.0));
    const test::Problem near_problem = test::MoveViews(scene, Rigid3d(), Rigid3d());
    const test::Problem far_problem = test::MoveViews(scene, far, far);
    LinearEssentialOptions raw;
    raw.condition_data = false;
    const test::Outcome a = test::Solve(kClass, near_problem), b = test::Solve(kClass, far_problem);
    const test::Outcome c = test::Solve(kClass, far_problem, raw);
    ASSERT_EQ(a.num_solutions, 1);
    ASSERT_EQ(b.num_solutions, 1);
    EXPECT_NEAR(b.diagnostics.ray_space_singular_value1, a.diagnostics.ray_space_singular_value1,
                0.5 * a.diagnostics.ray_space_singular_value1);
    EXPECT_LT(c.diagnostics.ray_space_singular_value1, 1e-3 * a.diagnostics.ray_space_singular_value1);
    raw_refused += c.num_solutions == 0;
    near_errors.push_back(a.best.rotation_deg);
    far_errors.push_back(b.best.rotation_deg);
  }
  EXPECT_NEAR(test::Median(far_errors), test::Median(near_errors), 0.05 * test::Median(near_errors));
  EXPECT_GT(raw_refused, 0);
}

TEST(Noncentral17pt, AgainstOpenGVSeventeenPoint) {
  // First the pose conversion, on exact data.
  {
    const test::Problem p = test::MakeProblem(Options(100, 0.0, 40 * kDeg, 11), false);
    const test::PoseError e = test::Error(test::OpenGVSeventeenPoint(p), p.truth);
    EXPECT_LT(e.rotation_deg, 1e-6);
    EXPECT_LT(e.translation_rel, 1e-6);
  }
  // 4-camera rigs, N = 100, 1 px at f = 800: the linear estimate (MATH.md recipe) and the same refined on
  // the algebraic error of the linear system (RefineCandidatesOnAlgebraicError).
  std::vector<double> ours_r, ours_t, refined_r, refined_t, gv_r, gv_t;
  for (int seed = 0; seed < kTrials; ++seed) {
    const test::Problem p = test::MakeProblem(Options(100, 1.0 / 800.0, 40 * kDeg, 2000 + seed), false);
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
  EXPECT_LE(test::Median(ours_r), test::Median(gv_r));
  EXPECT_LE(test::Median(ours_t), test::Median(gv_t));
  EXPECT_LE(test::Median(refined_r), test::Median(gv_r));
  EXPECT_LE(test::Median(refined_t), test::Median(gv_t));
  std::printf("non-central, N=100, 1px@800, 200 trials, medians: rotation 17pt %.4f, refined %.4f, OpenGV %.4f deg; "
              "|dt| %.5f, %.5f, %.5f\n",
              test::Median(ours_r), test::Median(refined_r), test::Median(gv_r), test::Median(ours_t),
              test::Median(refined_t), test::Median(gv_t));
}

TEST(Noncentral17pt, AlgebraicRefinementKeepsExactSolutionsExact) {
  for (int seed = 0; seed < 20; ++seed) {
    const test::Problem p = test::MakeProblem(Options(60, 0.0, M_PI, 40 + seed), true);
    const test::Outcome o = test::Solve(kClass, p, LinearEssentialOptions(), /*refine=*/true);
    ASSERT_EQ(o.num_solutions, 1);
    EXPECT_EQ(o.diagnostics.normal_matrix.rows(), 18);
    // theta(truth) is the cost's zero.
    const Eigen::VectorXd theta = EssentialNoncentralUnknowns(p.truth).normalized();
    EXPECT_LT(theta.dot(o.diagnostics.normal_matrix * theta), 1e-14 * o.diagnostics.normal_matrix.trace());
    EXPECT_LT(o.best.rotation_deg, kExactRotationDeg);
    EXPECT_LT(o.best.translation_rel, kExactTranslationRel);
  }
}

}  // namespace
}  // namespace ncsfm
