#include "ncsfm/solvers/essential_central_8pt.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <vector>

#include <Eigen/SVD>

#include <gtest/gtest.h>
#include <opengv/relative_pose/CentralRelativeAdapter.hpp>
#include <opengv/relative_pose/NoncentralRelativeAdapter.hpp>
#include <opengv/relative_pose/methods.hpp>

#include "ncsfm/geometry/generalized_essential.h"
#include "ncsfm/pose/pose_from_central_essential.h"
#include "ncsfm/testing/sanitizers.h"
#include "ncsfm/testing/synthetic_scene.h"
#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace {

constexpr double kDeg = M_PI / 180.0;
// Noise-free recovery (issue 3): rotation to 1e-8 deg, translation direction to 1e-9 rad.
constexpr double kNoiselessRotationTolDeg = 1e-8;
constexpr double kNoiselessDirectionTolRad = 1e-9;
constexpr double kNoiselessEssentialTol = 1e-10;  // |E_hat -+ E_true| (both unit Frobenius norm)
// MATH.md §4 accuracy table, central-finite, N = 100, 1e-3 rad RMS noise, R up to 40 deg: median errors.
constexpr double kMathMedianRotationDeg = 0.093;
constexpr double kMathMedianDirectionDeg = 0.54;
// Per-axis noise giving 1e-3 rad RMS per ray (MATH.md's noise model).
const double kMathNoiseRad = 1e-3 / std::sqrt(2.0);
// Median error ratio when the noise doubles (2 in the linear regime).
constexpr double kMinDoublingRatio = 1.6;
constexpr double kMaxDoublingRatio = 2.5;

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

SyntheticSceneOptions CentralOptions(int n, uint64_t seed) {
  SyntheticSceneOptions options;
  options.camera_class = CameraClass::kCentralFinite;
  options.num_correspondences = n;
  options.seed = seed;
  return options;
}

struct PoseErrors {
  double rotation_deg = std::numeric_limits<double>::infinity();
  double direction_rad = std::numeric_limits<double>::infinity();
};

// The candidate closest to the truth (rotation angle plus translation-direction angle); no cheirality.
PoseErrors BestCandidateErrors(const std::vector<RelativePoseCandidate>& candidates, const Rigid3d& truth) {
  PoseErrors best;
  double best_score = std::numeric_limits<double>::infinity();
  for (const RelativePoseCandidate& c : candidates) {
    const double r = RotationAngleBetween(c.cam2_from_cam1.rotation, truth.rotation);
    const double d = AngleBetweenVectors(c.cam2_from_cam1.translation, truth.translation);
    if (r + d < best_score) {
      best_score = r + d;
      best.rotation_deg = r / kDeg;
      best.direction_rad = d;
    }
  }
  return best;
}

// Solve + extract; false if the solver or the extraction failed.
bool SolveCentral(const std::vector<PluckerLine>& l1, const std::vector<PluckerLine>& l2, const Rigid3d& truth,
                  PoseErrors* errors, ReducedEssential* essential = nullptr) {
  std::vector<ReducedEssential> solutions;
  if (EssentialCentral8pt(l1, l2, &solutions) != 1) return false;
  std::vector<RelativePoseCandidate> candidates;
  if (PoseFromCentralFiniteEssential(solutions[0], &candidates) != 4) return false;
  *errors = BestCandidateErrors(candidates, truth);
  if (essential != nullptr) *essential = solutions[0];
  return true;
}

// Distance between two essential matrices up to scale and sign.
double EssentialDistance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::Matrix3d an = a / a.norm(), bn = b / b.norm();
  return std::min((an - bn).norm(), (an + bn).norm());
}

class Noiseless8ptTest : public ::testing::TestWithParam<int> {};

TEST_P(Noiseless8ptTest, RecoversThePoseInEveryTrial) {
  const int n = GetParam();
  double worst_rotation = 0.0, worst_direction = 0.0, worst_essential = 0.0;
  for (uint64_t seed = 0; seed < static_cast<uint64_t>(testing_sanitizers::SanitizerTrials(200)); ++seed) {
    const SyntheticScene scene = MakeSyntheticScene(CentralOptions(n, seed));  // R uniform up to 180 deg
    PoseErrors errors;
    ReducedEssential essential;
    ASSERT_TRUE(SolveCentral(scene.Lines1(), scene.Lines2(), scene.canonical_cam2_from_cam1, &errors, &essential))
        << "seed " << seed;
    EXPECT_EQ(essential.camera_class, CameraClass::kCentralFinite);
    EXPECT_EQ(essential.num_correspondences, n);
    EXPECT_NEAR(essential.unknowns.norm(), 1.0, 1e-12);
    const double e_err = EssentialDistance(essential.matrix, EssentialFromPose(scene.canonical_cam2_from_cam1));
    EXPECT_LT(e_err, kNoiselessEssentialTol) << "seed " << seed;
    EXPECT_LT(errors.rotation_deg, kNoiselessRotationTolDeg) << "seed " << seed;
    EXPECT_LT(errors.direction_rad, kNoiselessDirectionTolRad) << "seed " << seed;
    worst_rotation = std::max(worst_rotation, errors.rotation_deg);
    worst_direction = std::max(worst_direction, errors.direction_rad);
    worst_essential = std::max(worst_essential, e_err);
  }
  std::cout << "[8pt noiseless N=" << n << "] worst over 200: rotation " << worst_rotation << " deg, direction "
            << worst_direction << " rad, |dE| " << worst_essential << "\n";
}

INSTANTIATE_TEST_SUITE_P(MinimalThreeAndHundredTimes, Noiseless8ptTest, ::testing::Values(8, 24, 800));

TEST(EssentialCentral8pt, EssentialSatisfiesTheEpipolarConstraintAndIsOnTheManifold) {
  const SyntheticScene scene = MakeSyntheticScene(CentralOptions(30, 5));
  std::vector<ReducedEssential> solutions;
  ASSERT_EQ(EssentialCentral8pt(scene.Lines1(), scene.Lines2(), &solutions), 1);
  const Eigen::Matrix3d& e = solutions[0].matrix;
  for (size_t i = 0; i < scene.rays1.size(); ++i) {
    EXPECT_LT(std::abs(scene.rays2[i].direction.normalized().dot(e * scene.rays1[i].direction.normalized())), 1e-13);
  }
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(e).singularValues();
  EXPECT_NEAR(sv(0), sv(1), 1e-14);
  EXPECT_LT(sv(2), 1e-14);
  EXPECT_LT(solutions[0].null_singular_value, 1e-12);
  EXPECT_GT(solutions[0].next_singular_value, 1e-6);
  for (int k = 0; k < 9; ++k) EXPECT_EQ(solutions[0].unknowns(k), e(k / 3, k % 3));
}

TEST(EssentialCentral8pt, DirectionScaleAndOrientationDoNotMatter) {
  const SyntheticScene scene = MakeSyntheticScene(CentralOptions(20, 9));
  std::vector<PluckerLine> l1 = scene.Lines1(), l2 = scene.Lines2();
  std::vector<ReducedEssential> reference, changed;
  ASSERT_EQ(EssentialCentral8pt(l1, l2, &reference), 1);
  for (size_t i = 0; i < l1.size(); ++i) {
    const double s1 = (i % 3 == 0 ? -1.0 : 1.0) * (0.1 + static_cast<double>(i));
    const double s2 = (i % 2 == 0 ? -2.5 : 0.3);
    l1[i] = PluckerLine(s1 * l1[i].direction(), s1 * l1[i].moment());
    l2[i] = PluckerLine(s2 * l2[i].direction(), s2 * l2[i].moment());
  }
  ASSERT_EQ(EssentialCentral8pt(l1, l2, &changed), 1);
  EXPECT_LT(EssentialDistance(reference[0].matrix, changed[0].matrix), 1e-12);
}

TEST(EssentialCentral8pt, OneBelowMinimalIsUnderdetermined) {
  const SyntheticScene scene = MakeSyntheticScene(CentralOptions(7, 1));
  std::vector<ReducedEssential> solutions(3);
  Status status;
  EXPECT_EQ(EssentialCentral8pt(scene.Lines1(), scene.Lines2(), &solutions, &status), 0);
  EXPECT_TRUE(solutions.empty());
  EXPECT_EQ(status.code(), StatusCode::kUnderdetermined);
  EXPECT_EQ(EssentialCentral8pt({}, {}, &solutions, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kUnderdetermined);
}

TEST(EssentialCentral8pt, PureRotationIsReportedAsNoTranslation) {
  for (int n : {8, 9, 100}) {
    for (uint64_t seed = 0; seed < 20; ++seed) {
      SyntheticSceneOptions options = CentralOptions(n, seed);
      options.pure_rotation = true;
      const SyntheticScene scene = MakeSyntheticScene(options);
      std::vector<ReducedEssential> solutions;
      Status status;
      EXPECT_EQ(EssentialCentral8pt(scene.Lines1(), scene.Lines2(), &solutions, &status), 0) << "seed " << seed;
      EXPECT_EQ(status.code(), StatusCode::kDegenerate);
      EXPECT_EQ(status.message().rfind("no translation", 0), 0u) << status.message();
    }
  }
}

// With noise, a pure rotation is not flagged (the null space is 1-D to the tolerance), but it shows as a
// small gap between the two smallest singular values, and the rotation is still recovered (header).
TEST(EssentialCentral8pt, NoisyPureRotationShowsASmallGapAndKeepsTheRotation) {
  double worst_gap = 0.0, worst_rotation_deg = 0.0, smallest_generic_gap = std::numeric_limits<double>::infinity();
  for (uint64_t seed = 0; seed < 20; ++seed) {
    for (bool pure : {true, false}) {
      SyntheticSceneOptions options = CentralOptions(100, seed);
      options.pure_rotation = pure;
      options.noise_rad = kMathNoiseRad;
      options.max_rotation_rad = 40.0 * kDeg;
      const SyntheticScene scene = MakeSyntheticScene(options);
      std::vector<ReducedEssential> solutions;
      ASSERT_EQ(EssentialCentral8pt(scene.Lines1(), scene.Lines2(), &solutions), 1);
      const double gap = solutions[0].next_singular_value / solutions[0].null_singular_value;
      if (!pure) {
        smallest_generic_gap = std::min(smallest_generic_gap, gap);
        continue;
      }
      worst_gap = std::max(worst_gap, gap);
      std::vector<RelativePoseCandidate> candidates;
      ASSERT_EQ(PoseFromCentralFiniteEssential(solutions[0], &candidates), 4);
      double best = std::numeric_limits<double>::infinity();
      for (const RelativePoseCandidate& c : candidates) {
        best = std::min(best, RotationAngleBetween(c.cam2_from_cam1.rotation, scene.canonical_cam2_from_cam1.rotation));
      }
      worst_rotation_deg = std::max(worst_rotation_deg, best / kDeg);
    }
  }
  std::cout << "[8pt noisy pure rotation] largest gap " << worst_gap << " (smallest with translation "
            << smallest_generic_gap << "), worst rotation error " << worst_rotation_deg << " deg\n";
  EXPECT_LT(worst_gap, 2.0);
  EXPECT_GT(smallest_generic_gap, 10.0);
  EXPECT_LT(worst_rotation_deg, 0.1);
}

TEST(EssentialCentral8pt, PlanarSceneIsDegenerateButNotPureRotation) {
  for (uint64_t seed = 0; seed < 10; ++seed) {
    SyntheticSceneOptions options = CentralOptions(50, seed);
    options.planar_scene = true;
    const SyntheticScene scene = MakeSyntheticScene(options);
    std::vector<ReducedEssential> solutions;
    Status status;
    EXPECT_EQ(EssentialCentral8pt(scene.Lines1(), scene.Lines2(), &solutions, &status), 0);
    EXPECT_EQ(status.code(), StatusCode::kDegenerate);
    EXPECT_EQ(status.message().find("no translation"), std::string::npos) << status.message();
  }
}

TEST(EssentialCentral8pt, RejectsInvalidInput) {
  const SyntheticScene scene = MakeSyntheticScene(CentralOptions(12, 2));
  std::vector<PluckerLine> l1 = scene.Lines1(), l2 = scene.Lines2();
  std::vector<ReducedEssential> solutions;
  Status status;
  std::vector<PluckerLine> shorter(l2.begin(), l2.end() - 1);
  EXPECT_EQ(EssentialCentral8pt(l1, shorter, &solutions, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);

  std::vector<PluckerLine> bad = l1;
  bad[3] = PluckerLine(Eigen::Vector3d(std::nan(""), 0.0, 1.0), Eigen::Vector3d::Zero());
  EXPECT_EQ(EssentialCentral8pt(bad, l2, &solutions, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  const double inf = std::numeric_limits<double>::infinity();
  bad[3] = PluckerLine(Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Vector3d(0.0, inf, 0.0));
  EXPECT_EQ(EssentialCentral8pt(bad, l2, &solutions, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  bad[3] = PluckerLine(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_EQ(EssentialCentral8pt(l1, bad, &solutions, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(status.message().find("zero direction"), std::string::npos);
  // A null status pointer is allowed.
  EXPECT_EQ(EssentialCentral8pt(l1, bad, &solutions), 0);
}

double Percentile90(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(0.9 * static_cast<double>(v.size() - 1))];
}

// Median and 90th-percentile errors over noisy scenes (rotation and translation direction, in degrees).
struct NoisyStats {
  double rotation_median = std::numeric_limits<double>::infinity(), rotation_p90 = 0.0;
  double direction_median = std::numeric_limits<double>::infinity(), direction_p90 = 0.0;
  int failures = 0;
};

NoisyStats RunNoisy(double noise_rad, int trials, const SyntheticSceneOptions& base) {
  std::vector<double> rot, dir;
  NoisyStats stats;
  for (int trial = 0; trial < trials; ++trial) {
    SyntheticSceneOptions options = base;
    options.noise_rad = noise_rad;
    options.seed = 1000 + trial;
    const SyntheticScene scene = MakeSyntheticScene(options);
    PoseErrors errors;
    if (!SolveCentral(scene.Lines1(), scene.Lines2(), scene.canonical_cam2_from_cam1, &errors)) {
      ++stats.failures;
      continue;
    }
    rot.push_back(errors.rotation_deg);
    dir.push_back(errors.direction_rad / kDeg);
  }
  if (!rot.empty()) {
    stats.rotation_median = Median(rot);
    stats.rotation_p90 = Percentile90(rot);
    stats.direction_median = Median(dir);
    stats.direction_p90 = Percentile90(dir);
  }
  return stats;
}

TEST(EssentialCentral8pt, NoisyAccuracyMatchesMathTableAndGrowsSmoothly) {
  SyntheticSceneOptions base = CentralOptions(100, 0);
  base.max_rotation_rad = 40.0 * kDeg;
  const NoisyStats at_math = RunNoisy(kMathNoiseRad, 200, base);
  std::cout << "[8pt noise 1e-3 rad RMS, N=100, 200 trials] rotation median / p90 " << at_math.rotation_median
            << " / " << at_math.rotation_p90 << " deg, t direction " << at_math.direction_median << " / "
            << at_math.direction_p90 << " deg\n";
  EXPECT_EQ(at_math.failures, 0);
  EXPECT_LE(at_math.rotation_median, kMathMedianRotationDeg);
  EXPECT_LE(at_math.direction_median, kMathMedianDirectionDeg);

  // Linear regime: doubling the noise about doubles the median errors.
  NoisyStats previous;
  for (double scale : {0.125, 0.25, 0.5, 1.0, 2.0, 4.0}) {
    const NoisyStats stats = RunNoisy(scale * kMathNoiseRad, 100, base);
    std::cout << "[8pt noise x" << scale << "] median rotation " << stats.rotation_median << " deg, t direction "
              << stats.direction_median << " deg\n";
    EXPECT_EQ(stats.failures, 0);
    if (scale > 0.125) {
      EXPECT_GT(stats.rotation_median / previous.rotation_median, kMinDoublingRatio);
      EXPECT_LT(stats.rotation_median / previous.rotation_median, kMaxDoublingRatio);
      EXPECT_GT(stats.direction_median / previous.direction_median, kMinDoublingRatio);
      EXPECT_LT(stats.direction_median / previous.direction_median, kMaxDoublingRatio);
    }
    previous = stats;
  }
}

// ---- OpenGV comparisons on central (pinhole-like) data.

// N = 100 rays of a pinhole-like camera (60 deg field of view), 1 px noise at f = 800, R up to 30 deg.
SyntheticSceneOptions PinholeOptions(uint64_t seed) {
  SyntheticSceneOptions options = CentralOptions(100, seed);
  options.noise_rad = 1.0 / 800.0;
  options.max_view_angle_rad = 30.0 * kDeg;
  options.max_rotation_rad = 30.0 * kDeg;
  return options;
}

// libopengv is built without AddressSanitizer. Under ASan, Eigen stops assuming that malloc aligns to 16
// bytes (Memory.h: EIGEN_GLIBC_MALLOC_ALREADY_ALIGNED requires !__SANITIZE_ADDRESS__), so the Eigen
// template code instantiated here (handmade_aligned_malloc) and the copy inside libopengv (std::free)
// disagree on how to free the same (weak, interposed) JacobiSVD storage: ASan aborts with a bad free.
// The sanitizer build defines EIGEN_MALLOC_ALREADY_ALIGNED=1 (top-level CMakeLists.txt), which removes the
// mismatch; the skip remains for sanitized builds made without it.
#if defined(__SANITIZE_ADDRESS__) && !EIGEN_MALLOC_ALREADY_ALIGNED
#define NCSFM_SKIP_OPENGV_UNDER_ASAN() GTEST_SKIP() << "libopengv and Eigen under ASan disagree on aligned malloc"
#else
#define NCSFM_SKIP_OPENGV_UNDER_ASAN() static_cast<void>(0)
#endif

opengv::bearingVectors_t Bearings(const std::vector<Ray>& rays) {
  opengv::bearingVectors_t out;
  for (const Ray& r : rays) out.push_back(r.direction.normalized());
  return out;
}

// OpenGV's generalised 17-point solver (Li et al.) fed with central data: one camera per ray, its offset
// = the ray origin (the camera centre), no rotation. The rays are given in a local frame whose origin is
// NOT the centre (a camera mounted off the body origin); all rays still meet at the centre, so the 6x6
// system has nullity 10 (MATH.md §3) and the estimate is arbitrary. (With the centre at the origin the
// moments vanish, OpenGV's elimination of R reduces to the plain 8-point, and its choice between the twisted
// pair U W V^T / U W^T V^T, made by a translation fit that is then identically zero, is arbitrary: ~half fail.)
// Ours runs on the same rays moved to the canonical frame (centre at the origin): the rotation angle of
// cam2_from_cam1 is the same in both frames (R_local = R_c^T R_can R_c).
TEST(EssentialCentral8pt, OpenGVSeventeenPointFailsOnCentralDataWhereOursSucceeds) {
  NCSFM_SKIP_OPENGV_UNDER_ASAN();
  constexpr int kTrials = 200;
  constexpr double kFailureDeg = 5.0;
  int opengv_failures = 0, ours_success = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    SyntheticSceneOptions options = PinholeOptions(trial);
    options.random_local_frames = true;
    const SyntheticScene scene = MakeSyntheticScene(options);
    ASSERT_GT(scene.rays1[0].origin.norm(), 1e-3);  // the centre is off the local origin
    // The adapter keeps references to all of these.
    const opengv::bearingVectors_t b1 = Bearings(scene.rays1), b2 = Bearings(scene.rays2);
    std::vector<int> cams;
    opengv::translations_t offsets;
    opengv::rotations_t rotations;
    for (size_t i = 0; i < scene.rays1.size(); ++i) {
      // The origin of a ray is the same point (the centre) in both views' local frames.
      cams.push_back(static_cast<int>(i));
      offsets.push_back(scene.rays1[i].origin);
      rotations.push_back(Eigen::Matrix3d::Identity());
    }
    opengv::relative_pose::NoncentralRelativeAdapter adapter(b1, b2, cams, cams, offsets, rotations);
    const opengv::transformation_t t12 = opengv::relative_pose::seventeenpt(adapter);
    const Rigid3d theirs = Rigid3d::FromOpenGV(t12.leftCols<3>(), t12.col(3));
    const double their_error = RotationAngleBetween(theirs.rotation, scene.cam2_from_cam1.rotation) / kDeg;
    if (!(their_error <= kFailureDeg)) ++opengv_failures;  // NaN counts as a failure

    std::vector<PluckerLine> l1, l2;
    for (size_t i = 0; i < scene.rays1.size(); ++i) {
      l1.push_back(scene.rays1[i].Transformed(scene.canonical_from_local).ToPlucker());
      l2.push_back(scene.rays2[i].Transformed(scene.canonical_from_local).ToPlucker());
    }
    PoseErrors ours;
    if (SolveCentral(l1, l2, scene.canonical_cam2_from_cam1, &ours) && ours.rotation_deg <= kFailureDeg) {
      ++ours_success;
    }
  }
  std::cout << "[OpenGV seventeenpt on central data] failures (> 5 deg) " << opengv_failures << " / " << kTrials
            << "; ours succeeded " << ours_success << " / " << kTrials << "\n";
  EXPECT_GT(opengv_failures, kTrials / 2);
  EXPECT_GE(ours_success, 99 * kTrials / 100);
}

// opengv::relative_pose::eightpt returns E_gv with f1^T E_gv f2 = 0 (view-1 bearing on the LEFT), built
// from its (R12, t12) = cam1_from_cam2 as E_gv = [t12]x R12. With R12 = R^T, t12 = -R^T t:
// E_gv = -R^T [t]x = -(-[t]x R)^T = -E^T. So E_gv ∝ E^T, and E^T feeds our pose extraction.
TEST(EssentialCentral8pt, OpenGVEightPointConventionAndAccuracy) {
  NCSFM_SKIP_OPENGV_UNDER_ASAN();
  constexpr double kSameEstimatorSlack = 1.01;
  // Convention, noise-free.
  for (uint64_t seed = 0; seed < 20; ++seed) {
    const SyntheticScene scene = MakeSyntheticScene(CentralOptions(30, seed));
    const opengv::bearingVectors_t b1 = Bearings(scene.rays1), b2 = Bearings(scene.rays2);
    opengv::relative_pose::CentralRelativeAdapter adapter(b1, b2);  // keeps references
    const opengv::essential_t e_gv = opengv::relative_pose::eightpt(adapter);
    const Eigen::Matrix3d e = EssentialFromPose(scene.canonical_cam2_from_cam1);
    EXPECT_LT(EssentialDistance(e_gv, e.transpose()), 1e-9) << "seed " << seed;
    EXPECT_GT(EssentialDistance(e_gv, e), 1e-3) << "seed " << seed;  // not E itself
  }

  // Accuracy, pinhole-like and omnidirectional data.
  for (bool pinhole : {true, false}) {
    std::vector<double> ours_rot, ours_dir, theirs_rot, theirs_dir;
    for (int trial = 0; trial < 200; ++trial) {
      SyntheticSceneOptions options = PinholeOptions(trial);
      if (!pinhole) options.max_view_angle_rad = M_PI;
      const SyntheticScene scene = MakeSyntheticScene(options);
      const Rigid3d& truth = scene.canonical_cam2_from_cam1;
      PoseErrors ours;
      ASSERT_TRUE(SolveCentral(scene.Lines1(), scene.Lines2(), truth, &ours));
      ours_rot.push_back(ours.rotation_deg);
      ours_dir.push_back(ours.direction_rad / kDeg);

      const opengv::bearingVectors_t b1 = Bearings(scene.rays1), b2 = Bearings(scene.rays2);
      opengv::relative_pose::CentralRelativeAdapter adapter(b1, b2);
      ReducedEssential theirs_e;
      theirs_e.camera_class = CameraClass::kCentralFinite;
      theirs_e.matrix = opengv::relative_pose::eightpt(adapter).transpose();
      std::vector<RelativePoseCandidate> candidates;
      ASSERT_EQ(PoseFromCentralFiniteEssential(theirs_e, &candidates), 4);
      const PoseErrors theirs = BestCandidateErrors(candidates, truth);
      theirs_rot.push_back(theirs.rotation_deg);
      theirs_dir.push_back(theirs.direction_rad / kDeg);
    }
    const char* name = pinhole ? "pinhole 60 deg FOV" : "omnidirectional";
    std::cout << "[8pt vs OpenGV eightpt, " << name << ", noise 1/800] median rotation ours " << Median(ours_rot)
              << " deg vs OpenGV " << Median(theirs_rot) << " deg; t direction ours " << Median(ours_dir)
              << " deg vs OpenGV " << Median(theirs_dir) << " deg\n";
    if (pinhole) {
      // Narrow field of view: the whitening (Hartley) conditioning pays.
      EXPECT_LE(Median(ours_rot), Median(theirs_rot));
      EXPECT_LE(Median(ours_dir), Median(theirs_dir));
    } else {
      // Directions spread over the sphere: the whitening is ~ an isotropic scale, the estimators coincide.
      EXPECT_LE(Median(ours_rot), kSameEstimatorSlack * Median(theirs_rot));
      EXPECT_LE(Median(ours_dir), kSameEstimatorSlack * Median(theirs_dir));
    }
  }
}

}  // namespace
}  // namespace ncsfm
