#include "ncsfm/pose/pose_from_central_essential.h"

#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "ncsfm/geometry/generalized_essential.h"
#include "ncsfm/util/dense_decompositions.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

constexpr double kTol = 1e-12;

Rigid3d RandomPose(Random* rng) {
  // One draw per statement (the order inside one expression is unspecified: GCC and clang differ).
  const double baseline = rng->Uniform(0.5, 1.5);
  const Eigen::Vector3d translation = rng->UnitVector3() * baseline;
  return Rigid3d(rng->RotationWithAngle(rng->Uniform(0.0, M_PI)), translation);
}

ReducedEssential FiniteEssential(const Eigen::Matrix3d& e) {
  ReducedEssential r;
  r.camera_class = CameraClass::kCentralFinite;
  r.matrix = e;
  return r;
}

ReducedEssential InfiniteEssential(const Rigid3d& pose, double scale = 1.0) {
  ReducedEssential r;
  r.camera_class = CameraClass::kCentralInfinite;
  r.matrix = scale * GeneralizedEssentialFromPose(pose).block<3, 3>(2, 2);  // E_n rows/cols 3:5
  return r;
}

double AngleDifference(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * M_PI)); }

// ---- Central, finite centre.

TEST(PoseFromCentralFiniteEssential, FourCandidatesOneOfWhichIsTheTruth) {
  Random rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Rigid3d truth = RandomPose(&rng);
    const double scale = rng.Uniform() < 0.5 ? -3.0 : 0.2;  // scale and sign of E are free
    std::vector<RelativePoseCandidate> candidates;
    Status status;
    ASSERT_EQ(PoseFromCentralFiniteEssential(FiniteEssential(scale * EssentialFromPose(truth)), &candidates, &status),
              4);
    EXPECT_TRUE(status.ok());
    int matches = 0;
    for (const RelativePoseCandidate& c : candidates) {
      EXPECT_NEAR(c.cam2_from_cam1.translation.norm(), 1.0, kTol);
      EXPECT_NEAR(c.cam2_from_cam1.rotation.determinant(), 1.0, kTol);
      EXPECT_LT((c.cam2_from_cam1.rotation.transpose() * c.cam2_from_cam1.rotation -
                 Eigen::Matrix3d::Identity()).norm(), kTol);
      EXPECT_EQ(c.unobservable, kTranslationScale);
      EXPECT_EQ(c.num_tested, 0);
      // All four reproduce E up to sign: equal (zero) residuals.
      EXPECT_LT(c.algebraic_residual, 1e-14);
      const bool rotation_ok = RotationAngleBetween(c.cam2_from_cam1.rotation, truth.rotation) < 1e-12;
      const bool direction_ok = AngleBetweenVectors(c.cam2_from_cam1.translation, truth.translation) < 1e-12;
      matches += rotation_ok && direction_ok;
    }
    EXPECT_EQ(matches, 1) << "trial " << trial;
    // The two rotations form the twisted pair: R_b R_a^T is a half turn about t.
    const Eigen::Matrix3d& r_a = candidates[0].cam2_from_cam1.rotation;
    for (const RelativePoseCandidate& c : candidates) {
      const Eigen::AngleAxisd d(c.cam2_from_cam1.rotation * r_a.transpose());
      if (std::abs(d.angle()) < 1e-9) continue;
      EXPECT_NEAR(d.angle(), M_PI, 1e-9);
      EXPECT_NEAR(std::abs(d.axis().dot(truth.translation.normalized())), 1.0, 1e-9);
    }
  }
}

TEST(PoseFromCentralFiniteEssential, ResidualMeasuresDistanceFromTheManifoldAndCandidatesAreSorted) {
  Random rng(12);
  const Rigid3d truth = RandomPose(&rng);
  // An E off the essential manifold: unequal singular values.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(EssentialFromPose(truth), Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d e = svd.matrixU() * Eigen::Vector3d(1.0, 0.8, 0.05).asDiagonal() * svd.matrixV().transpose();
  std::vector<RelativePoseCandidate> candidates;
  ASSERT_EQ(PoseFromCentralFiniteEssential(FiniteEssential(e), &candidates), 4);
  for (size_t i = 0; i < candidates.size(); ++i) {
    EXPECT_GT(candidates[i].algebraic_residual, 0.05);
    if (i > 0) {
      EXPECT_LE(candidates[i - 1].algebraic_residual, candidates[i].algebraic_residual);
    }
  }
}

TEST(PoseFromCentralFiniteEssential, RejectsBadInput) {
  std::vector<RelativePoseCandidate> candidates(2);
  Status status;
  EXPECT_EQ(PoseFromCentralFiniteEssential(FiniteEssential(Eigen::Matrix3d::Zero()), &candidates, &status), 0);
  EXPECT_TRUE(candidates.empty());
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  Eigen::Matrix3d nan_e = Eigen::Matrix3d::Identity();
  nan_e(1, 2) = std::nan("");
  EXPECT_EQ(PoseFromCentralFiniteEssential(FiniteEssential(nan_e), &candidates, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  ReducedEssential wrong_size = FiniteEssential(Eigen::Matrix3d::Identity());
  wrong_size.matrix = Eigen::MatrixXd::Identity(5, 5);
  EXPECT_EQ(PoseFromCentralFiniteEssential(wrong_size, &candidates, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  ReducedEssential wrong_class = FiniteEssential(Eigen::Matrix3d::Identity());
  wrong_class.camera_class = CameraClass::kAxialFinite;
  EXPECT_EQ(PoseFromCentralFiniteEssential(wrong_class, &candidates, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(PoseFromCentralEssential(wrong_class, &candidates, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
}

// ---- Central, infinite centre.

TEST(CentralInfiniteObservables, RoundTripThroughTheRepresentativePose) {
  Random rng(13);
  for (int trial = 0; trial < 100; ++trial) {
    CentralInfiniteObservables o;
    o.alpha = rng.Uniform(-M_PI, M_PI);
    o.gamma = rng.Uniform(-M_PI, M_PI);
    o.t_perp = rng.Uniform(-2.0, 2.0);
    for (bool positive : {true, false}) {
      const Rigid3d pose = CentralInfiniteRepresentativePose(o, positive);
      EXPECT_NEAR(pose.rotation.determinant(), 1.0, kTol);
      EXPECT_NEAR(pose.rotation(2, 2), 0.0, kTol);  // beta = ±pi/2
      EXPECT_NEAR(pose.translation.z(), 0.0, kTol);
      EXPECT_NEAR(pose.translation.x() * std::cos(o.alpha) + pose.translation.y() * std::sin(o.alpha), 0.0, kTol);
      CentralInfiniteObservables back;
      ASSERT_TRUE(CentralInfiniteObservablesFromPose(pose, &back));
      const double flip = positive ? 0.0 : M_PI;  // beta = -pi/2 reads back as the mirror triple
      EXPECT_LT(AngleDifference(back.alpha, o.alpha + flip), kTol);
      EXPECT_LT(AngleDifference(back.gamma, o.gamma + flip), kTol);
      EXPECT_NEAR(back.t_perp, positive ? o.t_perp : -o.t_perp, kTol);
    }
  }
  CentralInfiniteObservables untouched;
  untouched.alpha = 7.0;
  EXPECT_FALSE(CentralInfiniteObservablesFromPose(
      Rigid3d(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d::Ones()),
      &untouched));
  EXPECT_EQ(untouched.alpha, 7.0);
}

// MATH.md §5: beta, t3 and t_par are not observable. Every member of the documented family has the same
// E_ci up to scale and sign, and so do both returned representatives.
TEST(PoseFromCentralInfiniteEssential, TheUnobservableFamilyHasOneEssentialMatrix) {
  Random rng(14);
  for (int trial = 0; trial < 50; ++trial) {
    const Rigid3d truth = RandomPose(&rng);
    CentralInfiniteObservables o;
    ASSERT_TRUE(CentralInfiniteObservablesFromPose(truth, &o));
    const Eigen::Matrix3d e_true = InfiniteEssential(truth).matrix;
    for (int k = 0; k < 5; ++k) {
      const double beta = rng.Uniform(-M_PI, M_PI);
      const Eigen::Matrix3d r = (Eigen::AngleAxisd(o.alpha, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(beta, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(o.gamma, Eigen::Vector3d::UnitZ())).toRotationMatrix();
      const double t_z = rng.Normal(), t_par = rng.Normal();  // one draw each
      const Eigen::Vector3d t = o.t_perp * Eigen::Vector3d(-std::sin(o.alpha), std::cos(o.alpha), 0.0) +
                                t_par * Eigen::Vector3d(std::cos(o.alpha), std::sin(o.alpha), 0.0) +
                                t_z * Eigen::Vector3d::UnitZ();
      const Eigen::Matrix3d e = InfiniteEssential(Rigid3d(r, t)).matrix;
      // e = sin(beta) / sin(beta_true) e_true.
      const double ratio = std::sin(beta) / Eigen::Vector2d(truth.rotation(0, 2), truth.rotation(1, 2)).norm();
      EXPECT_LT((e - ratio * e_true).norm(), 1e-12);
    }
  }
}

TEST(PoseFromCentralInfiniteEssential, TwoBranchesMatchingTheObservables) {
  Random rng(15);
  for (int trial = 0; trial < 200; ++trial) {
    const Rigid3d truth = RandomPose(&rng);
    CentralInfiniteObservables expected;
    ASSERT_TRUE(CentralInfiniteObservablesFromPose(truth, &expected));
    const double scale = rng.Uniform() < 0.5 ? -2.0 : 0.7;
    std::vector<RelativePoseCandidate> candidates;
    Status status;
    ASSERT_EQ(PoseFromCentralInfiniteEssential(InfiniteEssential(truth, scale), &candidates, &status), 2);
    EXPECT_TRUE(status.ok());
    int direct = 0, mirrored = 0;
    for (const RelativePoseCandidate& c : candidates) {
      EXPECT_EQ(c.unobservable, kRotationAboutInfiniteAxis | kTranslationTransverse);
      EXPECT_LT(c.algebraic_residual, 1e-14);
      EXPECT_NEAR(c.cam2_from_cam1.rotation(2, 2), 0.0, kTol);  // beta = ±pi/2
      EXPECT_NEAR(c.cam2_from_cam1.translation.z(), 0.0, kTol);
      CentralInfiniteObservables got;
      ASSERT_TRUE(CentralInfiniteObservablesFromPose(c.cam2_from_cam1, &got));
      if (AngleDifference(got.alpha, expected.alpha) < 1e-10 && AngleDifference(got.gamma, expected.gamma) < 1e-10 &&
          std::abs(got.t_perp - expected.t_perp) < 1e-10) {
        ++direct;
      }
      if (AngleDifference(got.alpha, expected.alpha + M_PI) < 1e-10 &&
          AngleDifference(got.gamma, expected.gamma + M_PI) < 1e-10 &&
          std::abs(got.t_perp + expected.t_perp) < 1e-10) {
        ++mirrored;
      }
    }
    EXPECT_EQ(direct, 1) << "trial " << trial;
    EXPECT_EQ(mirrored, 1) << "trial " << trial;
    // Both branches have the same translation (t_perp flips with alpha).
    EXPECT_LT((candidates[0].cam2_from_cam1.translation - candidates[1].cam2_from_cam1.translation).norm(), kTol);
  }
}

TEST(PoseFromCentralInfiniteEssential, ResidualReflectsTheScaleMismatch) {
  Random rng(16);
  const Rigid3d truth = RandomPose(&rng);
  ReducedEssential e = InfiniteEssential(truth);
  e.matrix.block<1, 2>(0, 1) *= 1.2;  // |(E12, E13)| != |(E21, E31)|
  std::vector<RelativePoseCandidate> candidates;
  ASSERT_EQ(PoseFromCentralInfiniteEssential(e, &candidates), 2);
  EXPECT_GT(candidates[0].algebraic_residual, 0.01);
  EXPECT_NEAR(candidates[0].algebraic_residual, candidates[1].algebraic_residual, 1e-14);
}

TEST(PoseFromCentralInfiniteEssential, BetaZeroIsDegenerateAndBadInputIsRejected) {
  std::vector<RelativePoseCandidate> candidates(1);
  Status status;
  // beta = 0 (R = Rz(phi)) zeroes the rotation entries of E_ci (and E11 with them); E11 alone is rejected too.
  ReducedEssential e;
  e.camera_class = CameraClass::kCentralInfinite;
  e.matrix = Eigen::Matrix3d::Zero();
  e.matrix(0, 0) = 1.0;
  EXPECT_EQ(PoseFromCentralInfiniteEssential(e, &candidates, &status), 0);
  EXPECT_TRUE(candidates.empty());
  EXPECT_EQ(status.code(), StatusCode::kDegenerate);
  e.matrix.setZero();
  EXPECT_EQ(PoseFromCentralInfiniteEssential(e, &candidates, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  e.matrix(1, 1) = 1.0;  // only the (structurally zero) lower-right block is set
  EXPECT_EQ(PoseFromCentralInfiniteEssential(e, &candidates, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
  ReducedEssential finite = FiniteEssential(Eigen::Matrix3d::Identity());
  EXPECT_EQ(PoseFromCentralInfiniteEssential(finite, &candidates, &status), 0);
  EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
}

TEST(PoseFromCentralEssential, DispatchesOnTheClass) {
  Random rng(17);
  const Rigid3d truth = RandomPose(&rng);
  std::vector<RelativePoseCandidate> candidates;
  EXPECT_EQ(PoseFromCentralEssential(FiniteEssential(EssentialFromPose(truth)), &candidates), 4);
  EXPECT_EQ(PoseFromCentralEssential(InfiniteEssential(truth), &candidates), 2);
}

}  // namespace
}  // namespace ncsfm
