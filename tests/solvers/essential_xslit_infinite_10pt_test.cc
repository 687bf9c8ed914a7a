#include "ncsfm/solvers/essential_xslit_infinite_10pt.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "ncsfm/geometry/generalized_essential.h"
#include "ncsfm/geometry/skew.h"
#include "ncsfm/testing/sanitizers.h"
#include "ncsfm/testing/synthetic_scene.h"

namespace ncsfm {
namespace {

constexpr double kExactTolerance = 1e-12;     // identities on exact data
constexpr double kNullVectorTolerance = 1e-9;  // |theta_hat -+ theta_true| on noiseless data
// Noisy data (1e-3 rad, N = 100): the null vector still stands out from the next singular vector.
constexpr double kMinNoisyGap = 2.0;

SyntheticScene PushbroomScene(int num_correspondences, uint64_t seed, double noise_rad = 0.0) {
  SyntheticSceneOptions options;
  options.camera_class = CameraClass::kXSlitFiniteInfinite;
  options.num_correspondences = num_correspondences;
  options.noise_rad = noise_rad;
  options.seed = seed;
  return MakeSyntheticScene(options);  // canonical frames
}

XSlitFiniteInfiniteParameters Parameters(const SyntheticCamera& camera) {
  XSlitFiniteInfiniteParameters p;
  p.w1 = p.w2 = camera.W();
  return p;
}

double SignlessDistance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return std::min((a.normalized() - b.normalized()).norm(), (a.normalized() + b.normalized()).norm());
}

Eigen::Matrix3d RotZPi() { return Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal(); }

TEST(EssentialXSlitInfinite10pt, LiftAndMatrixMatchSturmsForm) {
  for (uint64_t seed = 0; seed < 20; ++seed) {
    const SyntheticScene scene = PushbroomScene(30, seed);
    const XSlitFiniteInfiniteParameters p = Parameters(scene.camera);
    const Rigid3d& pose = scene.cam2_from_cam1;
    const Eigen::Matrix4d e = XSlitFiniteInfiniteEssentialFromPose(pose, p);
    // MATH.md §2: [[U2^T E U1, U2^T R P^T], [P R U1, 0]].
    Eigen::Matrix<double, 3, 2> u1, u2;
    u1 << 1, 0, 0, 1, 0, p.w1;
    u2 << 1, 0, 0, 1, 0, p.w2;
    const Eigen::Matrix3d& r = pose.rotation;
    EXPECT_LT((e.topLeftCorner<2, 2>() - u2.transpose() * EssentialFromPose(pose) * u1).norm(), kExactTolerance);
    EXPECT_LT((e.topRightCorner<2, 2>() - u2.transpose() * r.leftCols<2>()).norm(), kExactTolerance);
    EXPECT_LT((e.bottomLeftCorner<2, 2>() - r.topRows<2>() * u1).norm(), kExactTolerance);
    EXPECT_EQ((e.bottomRightCorner<2, 2>().norm()), 0.0);
    // ... and equals M(W2)^T E_n M(W1) (MATH.md §2).
    const Eigen::Matrix4d lifted = XSlitFiniteInfiniteLift(p.w2).transpose() * GeneralizedEssentialFromPose(pose) *
                                   XSlitFiniteInfiniteLift(p.w1);
    EXPECT_LT((e - lifted).norm(), kExactTolerance);
    for (size_t i = 0; i < scene.rays1.size(); ++i) {
      const PluckerLine l1 = scene.rays1[i].ToPlucker().Normalized(), l2 = scene.rays2[i].ToPlucker().Normalized();
      const Eigen::Vector4d r1 = XSlitFiniteInfiniteReducedRay(l1), r2 = XSlitFiniteInfiniteReducedRay(l2);
      EXPECT_LT((XSlitFiniteInfiniteLift(p.w1) * r1 - l1.coordinates()).norm(), kExactTolerance);
      EXPECT_LT(std::abs(r2.dot(e * r1)), kExactTolerance);
    }
    const XSlitFiniteInfiniteUnknowns theta = XSlitFiniteInfiniteUnknownsFromMatrix(e);
    EXPECT_LT((XSlitFiniteInfiniteMatrixFromUnknowns(theta) - e).norm(), kExactTolerance);
  }
}

// The written-out unknowns of arbitrary blocks (not only e = -[t]x R, r = R: the pose extraction evaluates
// the basis columns (0, R) and (-[e_k]x R, 0)) equal those read off the assembled matrix.
TEST(EssentialXSlitInfinite10pt, UnknownsFromBlocksMatchTheAssembledMatrix) {
  Random rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::Matrix3d e, r;
    for (int k = 0; k < 9; ++k) e(k / 3, k % 3) = rng.Normal();
    for (int k = 0; k < 9; ++k) r(k / 3, k % 3) = rng.Normal();
    XSlitFiniteInfiniteParameters p;
    p.w1 = rng.Normal();
    p.w2 = trial % 5 == 0 ? 0.0 : rng.Normal();
    const XSlitFiniteInfiniteUnknowns direct = XSlitFiniteInfiniteUnknownsFromBlocks(e, r, p);
    const XSlitFiniteInfiniteUnknowns assembled =
        XSlitFiniteInfiniteUnknownsFromMatrix(XSlitFiniteInfiniteEssentialFromBlocks(e, r, p));
    EXPECT_LT((direct - assembled).norm(), 1e-14 * (1.0 + assembled.norm())) << "trial " << trial;
  }
}

// With different W in the two views: view 2's M on the left, view 1's on the right.
TEST(EssentialXSlitInfinite10pt, MatrixIsTheLiftedGeneralizedEssential) {
  Random rng(2);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d translation = rng.NormalVector3();  // one draw per statement
    const Rigid3d pose(rng.UniformRotation(), translation);
    XSlitFiniteInfiniteParameters p;
    p.w1 = rng.Normal();
    p.w2 = rng.Normal();
    const Eigen::Matrix4d lifted = XSlitFiniteInfiniteLift(p.w2).transpose() * GeneralizedEssentialFromPose(pose) *
                                   XSlitFiniteInfiniteLift(p.w1);
    EXPECT_LT((XSlitFiniteInfiniteEssentialFromPose(pose, p) - lifted).norm(), kExactTolerance);
  }
}

// MATH.md §5: rotating view i's frame by pi about the finite slit flips W_i and maps E -> -E, so the sign
// of W is not observable from E. (Checked here because pose extraction relies on it.)
TEST(EssentialXSlitInfinite10pt, FlippingAViewNegatesTheMatrix) {
  Random rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d translation = rng.NormalVector3();  // one draw per statement
    const Rigid3d pose(rng.UniformRotation(), translation);
    XSlitFiniteInfiniteParameters p;
    p.w1 = rng.Uniform(-2.0, 2.0);
    p.w2 = rng.Uniform(-2.0, 2.0);
    const Eigen::Matrix4d e = XSlitFiniteInfiniteEssentialFromPose(pose, p);
    XSlitFiniteInfiniteParameters flipped1 = p, flipped2 = p;
    flipped1.w1 = -p.w1;
    flipped2.w2 = -p.w2;
    const Rigid3d pose_flipped1(pose.rotation * RotZPi(), pose.translation);
    const Rigid3d pose_flipped2(RotZPi() * pose.rotation, RotZPi() * pose.translation);
    EXPECT_LT((XSlitFiniteInfiniteEssentialFromPose(pose_flipped1, flipped1) + e).norm(), kExactTolerance);
    EXPECT_LT((XSlitFiniteInfiniteEssentialFromPose(pose_flipped2, flipped2) + e).norm(), kExactTolerance);
  }
}

TEST(EssentialXSlitInfinite10pt, NoiselessRecoversTheTrueMatrix) {
  for (int n : {10, 30, 1000, 2500}) {
    const int trials = testing_sanitizers::SanitizerTrials(n > 2000 ? 10 : 200);
    double worst = 0.0;
    for (int trial = 0; trial < trials; ++trial) {
      const SyntheticScene scene = PushbroomScene(n, 1000 * n + trial);
      const XSlitFiniteInfiniteParameters p = Parameters(scene.camera);
      std::vector<ReducedEssential> solutions;
      EssentialXSlitInfinite10ptDiagnostics diagnostics;
      ASSERT_EQ(EssentialXSlitInfinite10pt(scene.Lines1(), scene.Lines2(), &p, &solutions, &diagnostics), 1)
          << diagnostics.status.ToString();
      EXPECT_EQ(diagnostics.nullity, 1);
      EXPECT_LT(diagnostics.max_canonical_form_residual, kExactTolerance);
      const ReducedEssential& s = solutions[0];
      EXPECT_EQ(s.camera_class, CameraClass::kXSlitFiniteInfinite);
      EXPECT_EQ(s.w1, p.w1);
      EXPECT_EQ(s.w2, p.w2);
      const XSlitFiniteInfiniteUnknowns truth =
          XSlitFiniteInfiniteUnknownsFromMatrix(XSlitFiniteInfiniteEssentialFromPose(scene.cam2_from_cam1, p));
      worst = std::max(worst, SignlessDistance(s.unknowns, truth));
    }
    EXPECT_LT(worst, kNullVectorTolerance) << "N = " << n;
  }
}

// Different W in the two views, and canonical frames shifted along z (the solver's own conditioning
// shifts them back to the centre).
TEST(EssentialXSlitInfinite10pt, DifferentCamerasAndOffCentreFrames) {
  Random rng(8);
  for (int trial = 0; trial < 50; ++trial) {
    const SyntheticCamera cam1 = SyntheticCamera::Random(CameraClass::kXSlitFiniteInfinite, &rng);
    const SyntheticCamera cam2 = SyntheticCamera::Random(CameraClass::kXSlitFiniteInfinite, &rng);
    const Eigen::Vector3d translation = rng.UnitVector3();  // one draw per statement
    const Rigid3d pose(rng.UniformRotation(), translation);
    // Frames moved along the slit by 10 to 20 units: X_i' = X_i + d_i e3.
    auto offset = [&rng]() {
      const double magnitude = rng.Uniform(10.0, 20.0);
      return magnitude * (rng.Uniform() < 0.5 ? -1.0 : 1.0);
    };
    const double d1 = offset(), d2 = offset();
    const Rigid3d shift1(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, d1));
    const Rigid3d shift2(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, d2));
    std::vector<PluckerLine> rays1, rays2;
    while (rays1.size() < 20) {
      const double depth = rng.Uniform(4.0, 9.0);
      const Eigen::Vector3d x1 = rng.UnitVector3() * depth;
      Ray ray1, ray2;
      if (!cam1.RayThrough(x1, nullptr, &rng, &ray1) || !cam2.RayThrough(pose * x1, nullptr, &rng, &ray2)) continue;
      rays1.push_back(ray1.ToPlucker().Transformed(shift1));
      rays2.push_back(ray2.ToPlucker().Transformed(shift2));
    }
    XSlitFiniteInfiniteParameters p;
    p.w1 = cam1.W();
    p.w2 = cam2.W();
    std::vector<ReducedEssential> solutions;
    EssentialXSlitInfinite10ptDiagnostics diagnostics;
    ASSERT_EQ(EssentialXSlitInfinite10pt(rays1, rays2, &p, &solutions, &diagnostics), 1);
    // The centring shift undoes the offset, up to the mean height of the slit crossings (a few units).
    EXPECT_LT(std::abs(diagnostics.shift1 + d1), 0.5 * std::abs(d1));
    EXPECT_LT(std::abs(diagnostics.shift2 + d2), 0.5 * std::abs(d2));
    const Rigid3d shifted_pose = shift2 * pose * shift1.Inverse();
    const XSlitFiniteInfiniteUnknowns truth =
        XSlitFiniteInfiniteUnknownsFromMatrix(XSlitFiniteInfiniteEssentialFromPose(shifted_pose, p));
    EXPECT_LT(SignlessDistance(solutions[0].unknowns, truth), kNullVectorTolerance);
  }
}

TEST(EssentialXSlitInfinite10pt, OneBelowMinimalIsUnderdetermined) {
  const SyntheticScene scene = PushbroomScene(9, 3);
  std::vector<ReducedEssential> solutions(1);
  EssentialXSlitInfinite10ptDiagnostics diagnostics;
  EXPECT_EQ(EssentialXSlitInfinite10pt(scene.Lines1(), scene.Lines2(), nullptr, &solutions, &diagnostics), 0);
  EXPECT_TRUE(solutions.empty());
  EXPECT_EQ(diagnostics.status.code(), StatusCode::kUnderdetermined);
}

TEST(EssentialXSlitInfinite10pt, MoreSpecificClassIsDegenerate) {
  for (CameraClass c : {CameraClass::kCentralFinite, CameraClass::kCentralInfinite}) {
    for (uint64_t seed = 0; seed < 5; ++seed) {
      SyntheticSceneOptions options;
      options.camera_class = c;
      options.num_correspondences = 60;
      options.seed = seed;
      const SyntheticScene scene = MakeSyntheticScene(options);
      std::vector<ReducedEssential> solutions;
      EssentialXSlitInfinite10ptDiagnostics diagnostics;
      EXPECT_EQ(EssentialXSlitInfinite10pt(scene.Lines1(), scene.Lines2(), nullptr, &solutions, &diagnostics), 0);
      EXPECT_EQ(diagnostics.status.code(), StatusCode::kDegenerate) << CameraClassName(c);
      EXPECT_GT(diagnostics.nullity, 1);
    }
  }
}

TEST(EssentialXSlitInfinite10pt, InvalidInputIsRejected) {
  const SyntheticScene scene = PushbroomScene(20, 4);
  std::vector<ReducedEssential> solutions;
  EssentialXSlitInfinite10ptDiagnostics diagnostics;
  std::vector<PluckerLine> rays1 = scene.Lines1(), rays2 = scene.Lines2();
  rays1.pop_back();
  EXPECT_EQ(EssentialXSlitInfinite10pt(rays1, rays2, nullptr, &solutions, &diagnostics), 0);
  EXPECT_EQ(diagnostics.status.code(), StatusCode::kInvalidArgument);
  rays1 = scene.Lines1();
  rays2[0] = PluckerLine(Eigen::Vector3d(1.0, 0.0, 0.0),
                         Eigen::Vector3d(0.0, std::numeric_limits<double>::infinity(), 0.0));
  EXPECT_EQ(EssentialXSlitInfinite10pt(rays1, rays2, nullptr, &solutions, &diagnostics), 0);
  EXPECT_EQ(diagnostics.status.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(solutions.empty());
}

TEST(EssentialXSlitInfinite10pt, NoisyDataGiveANearbyMatrix) {
  for (uint64_t seed = 0; seed < 20; ++seed) {
    const SyntheticScene scene = PushbroomScene(100, 500 + seed, 1e-3 / std::sqrt(2.0));
    const XSlitFiniteInfiniteParameters p = Parameters(scene.camera);
    std::vector<ReducedEssential> solutions;
    ASSERT_EQ(EssentialXSlitInfinite10pt(scene.Lines1(), scene.Lines2(), &p, &solutions), 1);
    EXPECT_GT(solutions[0].next_singular_value, kMinNoisyGap * solutions[0].null_singular_value);
    const XSlitFiniteInfiniteUnknowns truth =
        XSlitFiniteInfiniteUnknownsFromMatrix(XSlitFiniteInfiniteEssentialFromPose(scene.cam2_from_cam1, p));
    EXPECT_LT(SignlessDistance(solutions[0].unknowns, truth), 0.1);
  }
}

}  // namespace
}  // namespace ncsfm
