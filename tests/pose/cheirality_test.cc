#include "ncsfm/pose/cheirality.h"

#include <gtest/gtest.h>

#include "ncsfm/testing/synthetic_scene.h"

namespace ncsfm {
namespace {

// The true pose has every point in front; the "twisted" pose (the rotation by pi about the baseline,
// the classic wrong branch of the central case) and the pose with t negated do not.
TEST(Cheirality, TruePoseWinsOverWrongBranches) {
  for (int seed = 0; seed < 50; ++seed) {
    SyntheticSceneOptions options;
    options.camera_class = CameraClass::kCentralFinite;
    options.num_correspondences = 50;
    options.seed = seed;
    const SyntheticScene scene = MakeSyntheticScene(options);
    const Rigid3d& truth = scene.cam2_from_cam1;
    const Eigen::Vector3d b = truth.translation.normalized();
    const Eigen::Matrix3d twist = Eigen::AngleAxisd(M_PI, b).toRotationMatrix();
    std::vector<RelativePoseCandidate> candidates(4);
    candidates[0].cam2_from_cam1 = Rigid3d(truth.rotation, -truth.translation);
    candidates[1].cam2_from_cam1 = Rigid3d(twist * truth.rotation, truth.translation);
    candidates[2].cam2_from_cam1 = Rigid3d(twist * truth.rotation, -truth.translation);
    candidates[3].cam2_from_cam1 = truth;
    EvaluateCheirality(scene.rays1, scene.rays2, CheiralityOptions(), &candidates);
    EXPECT_EQ(candidates[3].num_in_front, 50);
    EXPECT_EQ(candidates[3].num_tested, 50);
    ASSERT_EQ(RankCandidates(CandidateRankingOptions(), &candidates), 4);
    EXPECT_LT((candidates[0].cam2_from_cam1.rotation - truth.rotation).norm(), 1e-12);
    EXPECT_LT((candidates[0].cam2_from_cam1.translation - truth.translation).norm(), 1e-12);
    EXPECT_LT(candidates[1].num_in_front, 50);
  }
}

TEST(Cheirality, ResidualGateDropsBranchesThatDoNotFit) {
  std::vector<RelativePoseCandidate> candidates(3);
  candidates[0].algebraic_residual = 0.5;
  candidates[0].num_in_front = 10;
  candidates[0].num_tested = 10;
  candidates[1].algebraic_residual = 1e-6;
  candidates[1].num_in_front = 9;
  candidates[1].num_tested = 10;
  candidates[2].algebraic_residual = 2e-6;
  candidates[2].num_in_front = 2;
  candidates[2].num_tested = 10;
  ASSERT_EQ(RankCandidates(CandidateRankingOptions(), &candidates), 2);
  EXPECT_EQ(candidates[0].num_in_front, 9);
  EXPECT_EQ(candidates[1].num_in_front, 2);
}

TEST(Cheirality, SubsamplesLargeInputs) {
  SyntheticSceneOptions options;
  options.num_correspondences = 1000;
  const SyntheticScene scene = MakeSyntheticScene(options);
  std::vector<RelativePoseCandidate> candidates(1);
  candidates[0].cam2_from_cam1 = scene.cam2_from_cam1;
  CheiralityOptions cheirality;
  cheirality.max_tested = 100;
  EvaluateCheirality(scene.rays1, scene.rays2, cheirality, &candidates);
  EXPECT_EQ(candidates[0].num_tested, 100);
  EXPECT_EQ(candidates[0].num_in_front, 100);
}

}  // namespace
}  // namespace ncsfm
