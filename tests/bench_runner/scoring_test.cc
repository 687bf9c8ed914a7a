#include "bench/runner/scoring.h"

#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "ncsfm/util/random.h"

namespace ncsfm {
namespace bench {
namespace {

constexpr double kTol = 1e-9;
constexpr double kDeg = M_PI / 180.0;

Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
Eigen::Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }

TEST(Scoring, RelativeErrorForMetricClasses) {
  Random rng(1);
  const Rigid3d truth(rng.RotationWithAngle(0.3), Eigen::Vector3d(1.0, 0.0, 0.0));
  const Rigid3d estimate(truth.rotation * Eigen::AngleAxisd(2.0 * kDeg, Eigen::Vector3d::UnitX()).toRotationMatrix(),
                         Eigen::Vector3d(1.0, 0.05, 0.0));
  double rot, trans;
  ComputePoseError(CameraClass::kNonCentral, truth, Rigid3d::Identity(), estimate, &rot, &trans);
  EXPECT_NEAR(rot, 2.0, kTol);
  EXPECT_NEAR(trans, 0.05, kTol);
  EXPECT_EQ(TranslationErrorKindFor(CameraClass::kAxialFinite), TranslationErrorKind::kRelative);
  EXPECT_EQ(TranslationErrorKindFor(CameraClass::kXSlitFiniteInfinite), TranslationErrorKind::kRelative);
}

// In a local frame whose origin is not the centre, the local t of a correctly estimated pose with another
// scale points elsewhere; the direction error is measured in the canonical frame, where it is zero.
TEST(Scoring, DirectionErrorForCentralFiniteIsMeasuredInTheCanonicalFrame) {
  Random rng(4);
  const Rigid3d canonical_from_local(rng.UniformRotation(), Eigen::Vector3d(0.3, -1.2, 0.7));
  const Rigid3d truth_can(rng.RotationWithAngle(0.4), Eigen::Vector3d(0.2, 0.5, 1.0));
  const Rigid3d scaled_can(truth_can.rotation, 3.0 * truth_can.translation);
  const Rigid3d local_from_canonical = canonical_from_local.Inverse();
  const Rigid3d truth = local_from_canonical * truth_can * canonical_from_local;
  const Rigid3d scaled = local_from_canonical * scaled_can * canonical_from_local;
  ASSERT_GT(AngleBetweenVectors(truth.translation, scaled.translation), 2.0 * kDeg);  // the local t differ
  double rot, trans;
  ComputePoseError(CameraClass::kCentralFinite, truth, canonical_from_local, scaled, &rot, &trans);
  EXPECT_NEAR(rot, 0.0, 1e-6);
  EXPECT_NEAR(trans, 0.0, 1e-6);
}

TEST(Scoring, DirectionErrorForCentralFiniteIgnoresScaleButNotSign) {
  const Rigid3d truth(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, 2.0));
  double rot, trans;
  ComputePoseError(CameraClass::kCentralFinite, truth, Rigid3d::Identity(),
                   Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, 0.1)), &rot, &trans);
  EXPECT_NEAR(trans, 0.0, kTol);
  ComputePoseError(CameraClass::kCentralFinite, truth, Rigid3d::Identity(),
                   Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 0.0, -1.0)), &rot, &trans);
  EXPECT_NEAR(trans, 180.0, kTol);
  ComputePoseError(CameraClass::kCentralFinite, truth, Rigid3d::Identity(),
                   Rigid3d(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.1, 0.0, 0.1)), &rot, &trans);
  EXPECT_NEAR(trans, 45.0, kTol);
}

// Central-infinite: beta, t3 and t_par are not observable (MATH.md §5), in the canonical frame.
TEST(Scoring, OrthographicScoresOnlyObservableComponents) {
  Random rng(2);
  const Eigen::Vector3d c_translation = rng.NormalVector3(1.0);  // one draw per statement
  const Rigid3d c(rng.UniformRotation(), c_translation);  // canonical_from_local
  const double alpha = 0.4, beta = 0.7, gamma = -1.1;
  const Eigen::Vector3d t_can(0.3, -0.8, 0.5);
  const Rigid3d truth_can(Rz(alpha) * Ry(beta) * Rz(gamma), t_can);
  const Rigid3d truth = c.Inverse() * truth_can * c;
  auto error = [&](const Rigid3d& estimate_can, double* rot, double* trans) {
    ComputePoseError(CameraClass::kCentralInfinite, truth, c, c.Inverse() * estimate_can * c, rot, trans);
  };
  double rot, trans;
  // Another beta, another t3, another t_par = t1 cos(alpha) + t2 sin(alpha): no error.
  const Eigen::Vector3d t_par_dir(std::cos(alpha), std::sin(alpha), 0.0);
  error(Rigid3d(Rz(alpha) * Ry(beta + 0.5) * Rz(gamma), t_can + 0.7 * t_par_dir + Eigen::Vector3d(0, 0, 2.0)), &rot,
        &trans);
  EXPECT_NEAR(rot, 0.0, 1e-7);
  EXPECT_NEAR(trans, 0.0, kTol);
  // The equivalent parametrisation (alpha + pi, -beta, gamma + pi) is the same rotation: no error either.
  error(Rigid3d(Rz(alpha + M_PI) * Ry(-beta) * Rz(gamma + M_PI), t_can), &rot, &trans);
  EXPECT_NEAR(rot, 0.0, 1e-7);
  EXPECT_NEAR(trans, 0.0, kTol);
  // A change of alpha and of t_perp is measured.
  const Eigen::Vector3d t_perp_dir(-std::sin(alpha), std::cos(alpha), 0.0);
  error(Rigid3d(Rz(alpha + 0.5 * kDeg) * Ry(beta) * Rz(gamma), t_can + 0.1 * t_perp_dir), &rot, &trans);
  EXPECT_NEAR(rot, 0.5, 1e-6);
  // t_perp of the estimate is measured with the estimate's alpha.
  const double t_perp_est = (t_can + 0.1 * t_perp_dir).dot(Eigen::Vector3d(-std::sin(alpha + 0.5 * kDeg),
                                                                          std::cos(alpha + 0.5 * kDeg), 0.0));
  EXPECT_NEAR(trans, std::abs(t_perp_est - t_can.dot(t_perp_dir)) / t_can.norm(), kTol);
}

TEST(Scoring, BestCandidateAndThresholds) {
  const Rigid3d truth(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.0, 0.0, 0.0));
  const SuccessThresholds thresholds;  // 1 deg, 5 deg, 10 %
  const Rigid3d far(Rz(30 * kDeg), Eigen::Vector3d(1.0, 0.0, 0.0));
  const Rigid3d near(Rz(0.5 * kDeg), Eigen::Vector3d(1.0, 0.02, 0.0));
  const Rigid3d wrong_t(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.0, 0.2, 0.0));
  PoseError e = ScoreCandidates(CameraClass::kNonCentral, truth, Rigid3d::Identity(), {far, near, wrong_t}, thresholds);
  EXPECT_EQ(e.candidate, 1);
  EXPECT_TRUE(e.success);
  EXPECT_NEAR(e.rotation_deg, 0.5, 1e-9);
  EXPECT_NEAR(e.translation, 0.02, 1e-12);
  // Rotation perfect but translation 20 % off: failure.
  e = ScoreCandidates(CameraClass::kNonCentral, truth, Rigid3d::Identity(), {wrong_t}, thresholds);
  EXPECT_FALSE(e.success);
  // No candidate, or only a non-finite one: infinite errors, failure.
  e = ScoreCandidates(CameraClass::kNonCentral, truth, Rigid3d::Identity(), {}, thresholds);
  EXPECT_FALSE(e.success);
  EXPECT_EQ(e.candidate, -1);
  EXPECT_TRUE(std::isinf(e.rotation_deg) && std::isinf(e.translation));
  Rigid3d nan_pose = near;
  nan_pose.translation.x() = std::numeric_limits<double>::quiet_NaN();
  e = ScoreCandidates(CameraClass::kNonCentral, truth, Rigid3d::Identity(), {nan_pose}, thresholds);
  EXPECT_FALSE(e.success);
  EXPECT_TRUE(std::isinf(e.rotation_deg));
}

}  // namespace
}  // namespace bench
}  // namespace ncsfm
