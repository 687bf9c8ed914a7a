#include "ncsfm/ransac/relative_pose_estimator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "ncsfm/pose/angular_error.h"
#include "ncsfm/ransac/ransac.h"
#include "ncsfm/testing/sanitizers.h"
#include "ncsfm/testing/synthetic_scene.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A scene of `camera_class` and the estimator on its rays in the canonical frames (as the robust pipeline
// builds it, with the class's known W, Y).
struct Problem {
  SyntheticScene scene;
  std::vector<Ray> rays1, rays2;  // canonical frames
  CanonicalFrame frame;
};

Problem MakeProblem(CameraClass camera_class, double noise_rad, double outlier_ratio, uint64_t seed) {
  SyntheticSceneOptions options;
  options.camera_class = camera_class;
  options.num_correspondences = 100;
  options.noise_rad = noise_rad;
  options.outlier_ratio = outlier_ratio;
  options.max_rotation_rad = 120.0 * kDeg;
  options.seed = seed;
  Problem p;
  p.scene = MakeSyntheticScene(options);
  p.frame.camera_class = camera_class;
  p.frame.w = p.scene.camera.W();
  p.frame.y = p.scene.camera.Y();
  for (size_t i = 0; i < p.scene.rays1.size(); ++i) {
    p.rays1.push_back(p.scene.rays1[i].Transformed(p.scene.canonical_from_local));
    p.rays2.push_back(p.scene.rays2[i].Transformed(p.scene.canonical_from_local));
  }
  return p;
}

RelativePoseEstimator MakeEstimator(const Problem& p) {
  return RelativePoseEstimator(p.frame.camera_class, LinearRelativePoseOptions(), p.frame, p.frame, p.rays1, p.rays2);
}

bool IsTruth(const Rigid3d& model, const Rigid3d& truth, double rotation_tol, double translation_tol) {
  return RotationAngleBetween(model.rotation, truth.rotation) < rotation_tol &&
         (model.translation - truth.translation).norm() < translation_tol * (1.0 + truth.translation.norm());
}

TEST(RelativePoseEstimator, MinimalSolverAndSampleSizePerClass) {
  EXPECT_EQ(DefaultMinimalSolver(CameraClass::kCentralFinite), MinimalSolver::kCentral5pt);
  EXPECT_EQ(DefaultMinimalSolver(CameraClass::kCentralInfinite), MinimalSolver::kLinear);
  for (CameraClass c : {CameraClass::kAxialFinite, CameraClass::kAxialInfinite, CameraClass::kXSlitFiniteFinite,
                        CameraClass::kXSlitFiniteInfinite, CameraClass::kNonCentral}) {
    EXPECT_EQ(DefaultMinimalSolver(c), MinimalSolver::kGeneralized6pt) << CameraClassName(c);
    EXPECT_EQ(MinimalSampleSize(c, MinimalSolver::kGeneralized6pt), 6) << CameraClassName(c);
    EXPECT_EQ(MinimalSampleSize(c, MinimalSolver::kLinear), MinimalCorrespondences(c)) << CameraClassName(c);
    // The five-point solver is for central-finite data only: anything else falls back to the linear solver.
    EXPECT_EQ(MinimalSampleSize(c, MinimalSolver::kCentral5pt), MinimalCorrespondences(c)) << CameraClassName(c);
  }
  EXPECT_EQ(MinimalSampleSize(CameraClass::kCentralFinite, MinimalSolver::kCentral5pt), 5);
  EXPECT_EQ(MinimalSampleSize(CameraClass::kCentralFinite, MinimalSolver::kGeneralized6pt), 8);
  EXPECT_EQ(MinimalSampleSize(CameraClass::kCentralInfinite, MinimalSolver::kGeneralized6pt), 4);
}

TEST(RelativePoseEstimator, ResidualVanishesAtTheTruthOnNoiselessInliers) {
  for (CameraClass c : {CameraClass::kAxialInfinite, CameraClass::kXSlitFiniteInfinite, CameraClass::kNonCentral}) {
    const Problem p = MakeProblem(c, 0.0, 0.3, 11);
    const RelativePoseEstimator estimator = MakeEstimator(p);
    int outliers_far = 0, num_outliers = 0;
    for (size_t i = 0; i < p.rays1.size(); ++i) {
      const double r = estimator.Residual(p.scene.canonical_cam2_from_cam1, static_cast<int>(i));
      if (p.scene.is_outlier[i]) {
        ++num_outliers;
        outliers_far += r > 1.0 * kDeg;
      } else {
        EXPECT_LT(r, 1e-9) << CameraClassName(c) << " correspondence " << i;
      }
    }
    EXPECT_GT(num_outliers, 0);
    EXPECT_GE(outliers_far, num_outliers * 9 / 10) << CameraClassName(c);
  }
}

TEST(RelativePoseEstimator, SampleDegeneracyPreChecks) {
  Problem p = MakeProblem(CameraClass::kNonCentral, 0.0, 0.0, 12);
  p.rays1[5] = p.rays1[2];
  p.rays2[5] = p.rays2[2];
  const RelativePoseEstimator estimator = MakeEstimator(p);
  EXPECT_TRUE(estimator.IsSampleDegenerate({0, 1, 2, 3, 4, 5}));   // the same ray pair twice
  EXPECT_FALSE(estimator.IsSampleDegenerate({0, 1, 2, 3, 4, 6}));
  // Six rays of view 1 from one origin (one camera of a rig): no metric scale in the sample.
  Problem q = MakeProblem(CameraClass::kNonCentral, 0.0, 0.0, 13);
  for (int i = 0; i < 6; ++i) q.rays1[i].origin = Eigen::Vector3d(0.1, -0.2, 0.3);
  EXPECT_TRUE(MakeEstimator(q).IsSampleDegenerate({0, 1, 2, 3, 4, 5}));
}

// A pushbroom pose in the coincident-planes valley (R n1 = n2, |t| large in the common plane) explains many
// pairs that cannot correspond; the estimator calls it degenerate, and not the truth, nor the same large
// baseline away from coincidence, nor anything without a threshold or for another class.
TEST(RelativePoseEstimator, CoincidentPlanesValleyPoseIsDegenerate) {
  const Problem p = MakeProblem(CameraClass::kXSlitFiniteInfinite, 0.0, 0.0, 21);
  RelativePoseEstimator estimator = MakeEstimator(p);
  const Rigid3d& truth = p.scene.canonical_cam2_from_cam1;
  const Eigen::Vector3d n = Eigen::Vector3d(0.0, -p.frame.w, 1.0).normalized();  // both views' plane normal
  // The rotation nearest the truth with R n = n, and baselines of 1e3 |t| along directions in that plane.
  const Eigen::Matrix3d rotation =
      Eigen::Quaterniond::FromTwoVectors(truth.rotation * n, n).toRotationMatrix() * truth.rotation;
  const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  const double kThreshold = 3.0 / 800.0;
  estimator.set_degeneracy_threshold(kThreshold);
  int flagged = 0;
  double best_fraction = 0.0;
  for (int k = 0; k < 8; ++k) {
    const double a = 2.0 * M_PI * k / 8.0;
    const Rigid3d valley(rotation, 1e3 * truth.translation.norm() * (std::cos(a) * u + std::sin(a) * v) +
                                       truth.translation.dot(n) * n);
    int explained = 0;
    const int n_rays = static_cast<int>(p.rays1.size());
    for (int i = 0; i < n_rays; ++i) explained += estimator.Residual(valley, i) < kThreshold;  // true pairs
    int shuffled = 0;
    for (int i = 0; i < n_rays; ++i) {
      shuffled += AngularError(valley, p.rays1[i], p.rays2[(i + 37) % n_rays]) < kThreshold;
    }
    best_fraction = std::max(best_fraction, static_cast<double>(shuffled) / n_rays);
    const bool degenerate = estimator.IsModelDegenerate(valley);
    flagged += degenerate;
    std::printf("[ estimator ] valley pose, baseline direction %d/8: %d / %d correspondences and %d shuffled pairs "
                "explained, degenerate %d\n", k, explained, n_rays, shuffled, degenerate);
    // The same baseline with the truth's rotation (11+ deg from coincidence) is not gated in.
    EXPECT_FALSE(estimator.IsModelDegenerate(Rigid3d(truth.rotation, valley.translation)));
  }
  EXPECT_GT(best_fraction, 0.1);
  EXPECT_EQ(flagged, 8);
  EXPECT_FALSE(estimator.IsModelDegenerate(truth));
  // No threshold, no check; other classes are never checked.
  RelativePoseEstimator unset = MakeEstimator(p);
  const Rigid3d valley(rotation, 1e3 * truth.translation.norm() * u + truth.translation.dot(n) * n);
  EXPECT_FALSE(unset.IsModelDegenerate(valley));
  const Problem rig = MakeProblem(CameraClass::kNonCentral, 0.0, 0.0, 21);
  RelativePoseEstimator rig_estimator = MakeEstimator(rig);
  rig_estimator.set_degeneracy_threshold(kThreshold);
  EXPECT_FALSE(rig_estimator.IsModelDegenerate(valley));
}

// The classes whose ray directions lie in planes (axial-infinite, x-slit-finite-infinite) descend from starts
// turned by a rotation drawn from the sample's indices: the same sample gives the same hypotheses, and a
// noiseless clean sample yields the true pose in a good share of the samples (the six-point problem has
// many real roots and each descent finds one; RANSAC draws more samples for the rest).
TEST(RelativePoseEstimator, PlanarDirectionClassesFindTheTruthFromSpreadStarts) {
  NCSFM_SKIP_STATISTICAL_TEST_UNDER_SANITIZERS();
  // Measured (2026-12-24, these 300 samples per class): the truth among the hypotheses of 66 (22%,
  // axial-infinite, 2 starts) and 102 (34%, x-slit-finite-infinite, 3 starts).
  const struct {
    CameraClass camera_class;
    double min_found_fraction;
  } cases[] = {{CameraClass::kAxialInfinite, 0.15}, {CameraClass::kXSlitFiniteInfinite, 0.25}};
  constexpr int kScenes = 10, kSamplesPerScene = 30;
  for (const auto& c : cases) {
    int found = 0, total = 0;
    for (int s = 0; s < kScenes; ++s) {
      const Problem p = MakeProblem(c.camera_class, 0.0, 0.0, 300 + s);
      const RelativePoseEstimator estimator = MakeEstimator(p);
      Random rng(40 + s);
      for (int k = 0; k < kSamplesPerScene; ++k) {
        std::vector<int> sample;
        while (sample.size() < 6) {
          const int i = static_cast<int>(rng.UniformInt(p.rays1.size()));
          if (std::find(sample.begin(), sample.end(), i) == sample.end()) sample.push_back(i);
        }
        std::vector<Rigid3d> models, again;
        estimator.EstimateMinimal(sample, &models);
        estimator.EstimateMinimal(sample, &again);
        ASSERT_EQ(models.size(), again.size());
        for (size_t m = 0; m < models.size(); ++m) {
          EXPECT_EQ(models[m].rotation, again[m].rotation);
          EXPECT_EQ(models[m].translation, again[m].translation);
        }
        ++total;
        for (const Rigid3d& m : models) {
          if (IsTruth(m, p.scene.canonical_cam2_from_cam1, 1e-6, 1e-6)) {
            ++found;
            break;
          }
        }
      }
    }
    std::printf("[ estimator ] %s: truth among the minimal hypotheses in %d / %d noiseless samples\n",
                CameraClassName(c.camera_class), found, total);
    EXPECT_GE(found, c.min_found_fraction * total) << CameraClassName(c.camera_class);
  }
}

// Local optimisation on an x-slit's inliers extracts the pose of the linear fit by refining from the current
// model (not from the extraction's multi-start scan or closed form): from a model 5 deg off, a pose at noise
// level (pushbroom, 1 px) or the truth (two finite slits, noiseless: the generator's noise is several times
// larger there, synthetic_scene.h).
TEST(RelativePoseEstimator, XSlitLocalOptimisationStartsFromTheCurrentModel) {
  Random rng(8);
  for (int k = 0; k < 20; ++k) {
    const CameraClass c = k < 10 ? CameraClass::kXSlitFiniteInfinite : CameraClass::kXSlitFiniteFinite;
    const uint64_t seed = static_cast<uint64_t>(k);
    const bool pushbroom = c == CameraClass::kXSlitFiniteInfinite;
    const Problem p = MakeProblem(c, pushbroom ? 1.0 / 800.0 : 0.0, 0.0, 700 + seed);
    const RelativePoseEstimator estimator = MakeEstimator(p);
    const Rigid3d& truth = p.scene.canonical_cam2_from_cam1;
    Rigid3d current = truth;
    current.rotation = Eigen::AngleAxisd(5.0 * kDeg, rng.UnitVector3()).toRotationMatrix() * truth.rotation;
    current.translation *= 1.2;
    std::vector<int> all(p.rays1.size());
    for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
    std::vector<Rigid3d> models;
    ASSERT_GT(estimator.EstimateNonMinimal(all, current, &models), 0) << "seed " << seed;
    bool found = false;
    for (const Rigid3d& m : models) {
      found = found || (pushbroom ? IsTruth(m, truth, 0.5 * kDeg, 0.05) : IsTruth(m, truth, 1e-8, 1e-8));
    }
    EXPECT_TRUE(found) << CameraClassName(c) << " seed " << seed;
  }
}

// Below the linear minimal count (x-slit 13, non-central 17) local optimisation runs the six-point least
// squares from the current model: noiseless inliers and a model 3 deg off give back the truth.
TEST(RelativePoseEstimator, LocalOptimisationBelowTheLinearMinimumStartsFromTheCurrentModel) {
  Random rng(9);
  for (CameraClass c : {CameraClass::kXSlitFiniteFinite, CameraClass::kNonCentral, CameraClass::kAxialFinite}) {
    for (uint64_t seed = 0; seed < 5; ++seed) {
      const Problem p = MakeProblem(c, 0.0, 0.0, 800 + seed);
      const RelativePoseEstimator estimator = MakeEstimator(p);
      const Rigid3d& truth = p.scene.canonical_cam2_from_cam1;
      Rigid3d current = truth;
      current.rotation = Eigen::AngleAxisd(3.0 * kDeg, rng.UnitVector3()).toRotationMatrix() * truth.rotation;
      const std::vector<int> inliers = {0, 3, 7, 11, 19, 23, 31, 42, 57, 64};  // 10: below every linear minimum
      std::vector<Rigid3d> models;
      ASSERT_GT(estimator.EstimateNonMinimal(inliers, current, &models), 0) << CameraClassName(c) << " seed " << seed;
      bool found = false;
      for (const Rigid3d& m : models) found = found || IsTruth(m, truth, 1e-6, 1e-6);
      EXPECT_TRUE(found) << CameraClassName(c) << " seed " << seed;
    }
  }
}

// End to end on those classes: LO-MSAC with this estimator at 50% outliers and 1 px.
TEST(RelativePoseEstimator, LoMsacRecoversThePoseAtHalfOutliers) {
  NCSFM_SKIP_STATISTICAL_TEST_UNDER_SANITIZERS();
  for (CameraClass c : {CameraClass::kAxialInfinite, CameraClass::kXSlitFiniteInfinite}) {
    int successes = 0;
    constexpr int kTrials = 8;
    for (int s = 0; s < kTrials; ++s) {
      const Problem p = MakeProblem(c, 1.0 / 800.0, 0.5, 500 + s);
      const RelativePoseEstimator estimator = MakeEstimator(p);
      RansacOptions ransac;
      ransac.max_error = 0.25 * kDeg;
      ransac.random_seed = static_cast<uint64_t>(s);
      const RansacReport<Rigid3d> report = LoMsac<RelativePoseEstimator>(ransac, estimator).Estimate();
      successes += report.success && IsTruth(report.model, p.scene.canonical_cam2_from_cam1, 1.0 * kDeg, 0.1);
    }
    EXPECT_EQ(successes, kTrials) << CameraClassName(c);
  }
}

}  // namespace
}  // namespace ncsfm
