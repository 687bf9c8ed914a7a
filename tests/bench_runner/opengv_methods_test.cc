#include "bench/runner/opengv_methods.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>
#include <opengv/relative_pose/methods.hpp>
#include <opengv/sac_problems/relative_pose/NoncentralRelativePoseSacProblem.hpp>

#include "bench/runner/families.h"
#include "bench/runner/method_registry.h"
#include "bench/runner/opengv_adapter.h"
#include "bench/runner/scoring.h"
#include "bench/runner/statistics.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace bench {
namespace {

using opengv::sac_problems::relative_pose::NoncentralRelativePoseSacProblem;

Trial MakeTestTrial(Family family, int n, double noise_px, double outliers, uint64_t seed) {
  SceneParameters p;
  p.num_correspondences = n;
  p.noise_px = noise_px;
  p.outlier_ratio = outliers;
  Trial trial;
  std::string error;
  EXPECT_TRUE(MakeTrial(family, p, seed, &trial, &error)) << error;
  trial.problem.options.seed = seed;
  trial.problem.options.inlier_threshold_rad = 3e-3;
  return trial;
}

std::shared_ptr<const Method> Get(const std::string& name) {
  std::vector<std::shared_ptr<const Method>> methods;
  std::string error;
  EXPECT_TRUE(SelectMethods({name}, &methods, &error)) << error;
  return methods.empty() ? nullptr : methods[0];
}

opengv::transformation_t ToTransformation(const Rigid3d& opengv_pose) {
  opengv::transformation_t t;
  t << opengv_pose.rotation, opengv_pose.translation;
  return t;
}

// OpenGV's own reprojection score vanishes at the true pose in OpenGV's convention (the inverse of
// cam2_from_cam1) and not at the un-inverted pose: the adapter and the convention are right.
TEST(OpenGVAdapter, TruePoseHasZeroOpenGVResidual) {
  const Trial trial = MakeTestTrial(Family::kRig, 50, 0.0, 0.0, 3);
  internal::OpenGVRays rays(trial.problem.rays1, trial.problem.rays2);
  NoncentralRelativePoseSacProblem sac(rays.adapter(), NoncentralRelativePoseSacProblem::SEVENTEENPT, false, false);
  std::vector<int> all(50);
  for (int i = 0; i < 50; ++i) all[i] = i;
  std::vector<double> right, wrong;
  sac.getSelectedDistancesToModel(ToTransformation(trial.cam2_from_cam1.ToOpenGV()), all, right);
  sac.getSelectedDistancesToModel(ToTransformation(trial.cam2_from_cam1), all, wrong);
  ASSERT_EQ(right.size(), 50u);
  for (double d : right) EXPECT_LT(d, 1e-12);
  EXPECT_GT(Median(wrong), 1e-4);

  Rigid3d back;
  ASSERT_TRUE(internal::PoseFromOpenGV(ToTransformation(trial.cam2_from_cam1.ToOpenGV()), &back));
  EXPECT_LT((back.ToMatrix() - trial.cam2_from_cam1.ToMatrix()).norm(), 1e-12);
}

TEST(OpenGVAdapter, TranslationGivenRotationIsExactOnNoiselessData) {
  const Trial trial = MakeTestTrial(Family::kRandomRays, 40, 0.0, 0.0, 4);
  const Rigid3d opengv_pose = trial.cam2_from_cam1.ToOpenGV();
  Eigen::Vector3d t12;
  ASSERT_TRUE(internal::TranslationGivenRotation(trial.problem.rays1, trial.problem.rays2, opengv_pose.rotation, &t12));
  EXPECT_LT((t12 - opengv_pose.translation).norm(), 1e-10);
  // Central data (one centre o): the constraint is satisfied exactly by a zero baseline, R12 o + t12 = o. Without
  // noise the true t12 is a second solution, so the normal equations are singular (false); with noise the
  // least-squares answer is the zero baseline.
  const Trial central = MakeTestTrial(Family::kPinhole, 40, 0.0, 0.0, 4);
  EXPECT_FALSE(internal::TranslationGivenRotation(central.problem.rays1, central.problem.rays2,
                                                  central.cam2_from_cam1.ToOpenGV().rotation, &t12));
  const Trial noisy = MakeTestTrial(Family::kPinhole, 40, 1.0, 0.0, 4);
  ASSERT_TRUE(internal::TranslationGivenRotation(noisy.problem.rays1, noisy.problem.rays2,
                                                 noisy.cam2_from_cam1.ToOpenGV().rotation, &t12));
  const Eigen::Vector3d centre = noisy.problem.rays1[0].origin;
  EXPECT_LT((noisy.cam2_from_cam1.ToOpenGV().rotation * centre + t12 - centre).norm(), 1e-9);
}

// The generalised eigensolver of this OpenGV version starts from its own (Arun) rotation: the adapter's R12 does
// not change the result (opengv_methods.h relies on this).
TEST(OpenGVAdapter, GeIgnoresTheAdapterRotation) {
  const Trial trial = MakeTestTrial(Family::kRig, 60, 1.0, 0.0, 5);
  internal::OpenGVRays rays(trial.problem.rays1, trial.problem.rays2);
  Random rng(9);
  opengv::geOutput_t first, second;
  rays.SetPose(Rigid3d::Identity());
  std::srand(1);
  opengv::relative_pose::ge(rays.adapter(), first);
  const Eigen::Vector3d translation = rng.NormalVector3(1.0);  // one draw per statement
  rays.SetPose(Rigid3d(rng.UniformRotation(), translation));
  std::srand(1);
  opengv::relative_pose::ge(rays.adapter(), second);
  EXPECT_EQ(first.rotation, second.rotation);
}

struct Expectation {
  double max_rotation_deg;
  double max_translation_rel;
};

// Noiseless recovery on a 4-camera rig (all methods) and on a stereo bar (the methods for which axial data is
// not degenerate: the 17-point system has a 2-D null space there, MATH.md §3).
TEST(OpenGVMethods, RecoverThePoseOnNoiselessData) {
  const std::map<std::string, Expectation> rig = {
      {"opengv_17pt", {1e-8, 1e-9}},           {"opengv_6pt", {1e-2, 1e-3}},
      {"opengv_ge", {1e-2, 1e-3}},             {"opengv_nonlinear", {1e-5, 1e-6}},
      {"opengv_ransac_17pt", {1e-8, 1e-9}},    {"opengv_ransac_6pt", {1e-2, 1e-3}},
      {"opengv_ransac_ge", {1e-2, 1e-3}},      {"opengv_ransac_17pt_nl", {1e-5, 1e-6}},
      {"opengv_ransac_6pt_nl", {1e-2, 1e-3}},  {"opengv_ransac_ge_nl", {1e-2, 1e-3}}};
  const std::map<std::string, Expectation> stereo_bar = {{"opengv_6pt", {1e-2, 1e-3}},
                                                         {"opengv_ge", {1e-2, 1e-3}},
                                                         {"opengv_ransac_ge", {1e-2, 1e-3}},
                                                         {"opengv_ransac_ge_nl", {1e-2, 1e-3}}};
  size_t num_opengv = 0;
  for (const std::string& name : AllMethodNames()) num_opengv += name.rfind("opengv_", 0) == 0;
  ASSERT_EQ(num_opengv, rig.size());
  for (const auto& [family, expectations] : {std::make_pair(Family::kRig, rig), std::make_pair(Family::kStereoBar, stereo_bar)}) {
    Trial trial = MakeTestTrial(family, 60, 0.0, 0.0, 21);
    // Noiseless data: a tight threshold, so that RANSAC keeps only accurate models.
    trial.problem.options.inlier_threshold_rad = 5e-5;
    for (const auto& [name, expected] : expectations) {
      SCOPED_TRACE(std::string(FamilyName(family)) + " " + name);
      const auto method = Get(name);
      ASSERT_NE(method, nullptr);
      EXPECT_EQ(method->name(), name);
      MethodOutput output;
      ASSERT_TRUE(method->Solve(trial.problem, &output)) << output.message;
      ASSERT_FALSE(output.cam2_from_cam1.empty());
      const PoseError e = ScoreCandidates(trial.problem.camera_class, trial.cam2_from_cam1,
                                          trial.canonical_from_local, output.cam2_from_cam1, SuccessThresholds());
      EXPECT_LT(e.rotation_deg, expected.max_rotation_deg);
      EXPECT_LT(e.translation, expected.max_translation_rel);
    }
  }
}

TEST(OpenGVMethods, RansacIsDeterministicPerSeedAndRejectsOutliers) {
  // 15 % outliers: a clean 17-point sample has probability 0.85^17 = 6 %, well within the iteration cap.
  const Trial trial = MakeTestTrial(Family::kRig, 80, 0.5, 0.15, 31);
  for (const std::string name : {"opengv_ransac_17pt", "opengv_ransac_ge"}) {
    SCOPED_TRACE(name);
    const auto method = Get(name);
    MethodOutput a, b;
    ASSERT_TRUE(method->Solve(trial.problem, &a)) << a.message;
    ASSERT_TRUE(method->Solve(trial.problem, &b)) << b.message;
    EXPECT_EQ(a.cam2_from_cam1[0].ToMatrix(), b.cam2_from_cam1[0].ToMatrix());
    EXPECT_EQ(a.num_iterations, b.num_iterations);
    EXPECT_EQ(a.num_inliers, b.num_inliers);
    EXPECT_GT(a.num_iterations, 0);
    // 68 inliers; a few may fall outside 3 mrad, and a few outliers may fall inside it by chance.
    EXPECT_GE(a.num_inliers, 60);
    EXPECT_LE(a.num_inliers, 74);
    const PoseError e = ScoreCandidates(trial.problem.camera_class, trial.cam2_from_cam1, trial.canonical_from_local,
                                        a.cam2_from_cam1, SuccessThresholds());
    EXPECT_TRUE(e.success) << e.rotation_deg << " deg, " << e.translation;
  }
}

TEST(OpenGVMethods, RansacStopsAtTheCpuTimeLimit) {
  // Central data is degenerate for the 6-point solver: RANSAC would run to its iteration cap.
  Trial trial = MakeTestTrial(Family::kPinhole, 100, 0.5, 0.0, 41);
  trial.problem.options.ransac_max_iterations = 100000;
  trial.problem.options.cpu_time_limit_us = 20000.0;
  // The limit is on CPU time, checked between samples; wall time is not asserted (unit tests do not time
  // things: the machine may be loaded). Without the limit this call would run for minutes.
  MethodOutput output;
  EXPECT_FALSE(Get("opengv_ransac_6pt")->Solve(trial.problem, &output));
  EXPECT_TRUE(output.timed_out);
  EXPECT_TRUE(output.cam2_from_cam1.empty());
  EXPECT_LT(output.num_iterations, 100000);
}

TEST(OpenGVMethods, TooFewCorrespondencesFail) {
  const Trial trial = MakeTestTrial(Family::kRig, 12, 0.0, 0.0, 51);
  for (const std::string name : {"opengv_17pt", "opengv_nonlinear", "opengv_ransac_17pt"}) {
    MethodOutput output;
    EXPECT_FALSE(Get(name)->Solve(trial.problem, &output)) << name;
    EXPECT_EQ(output.message, "too few correspondences");
  }
  MethodOutput output;
  EXPECT_TRUE(Get("opengv_ge")->Solve(trial.problem, &output)) << output.message;
}

}  // namespace
}  // namespace bench
}  // namespace ncsfm
