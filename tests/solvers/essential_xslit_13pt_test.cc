#include "ncsfm/solvers/essential_xslit_13pt.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "ncsfm/geometry/generalized_essential.h"
#include "ncsfm/testing/sanitizers.h"
#include "ncsfm/testing/synthetic_scene.h"

namespace ncsfm {
namespace {

constexpr double kExactTolerance = 1e-12;     // identities on exact data
constexpr double kNullVectorTolerance = 1e-9;  // |theta_hat -+ theta_true| on noiseless data
// Noisy data (1e-3 rad, N = 100): the null vector still stands out from the next singular vector.
constexpr double kMinNoisyGap = 2.0;

SyntheticScene XSlitScene(int num_correspondences, uint64_t seed, double noise_rad = 0.0) {
  SyntheticSceneOptions options;
  options.camera_class = CameraClass::kXSlitFiniteFinite;
  options.num_correspondences = num_correspondences;
  options.noise_rad = noise_rad;
  options.seed = seed;
  return MakeSyntheticScene(options);  // canonical frames: canonical_from_local = identity
}

XSlitFiniteFiniteParameters Parameters(const SyntheticCamera& camera) {
  XSlitFiniteFiniteParameters p;
  p.w1 = p.w2 = camera.W();
  p.y1 = p.y2 = camera.Y();
  return p;
}

// Distance between unit vectors up to sign.
double SignlessDistance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return std::min((a.normalized() - b.normalized()).norm(), (a.normalized() + b.normalized()).norm());
}

TEST(EssentialXSlit13pt, LiftAndMatrixMatchSturmsForm) {
  for (uint64_t seed = 0; seed < 20; ++seed) {
    const SyntheticScene scene = XSlitScene(30, seed);
    const XSlitFiniteFiniteParameters p = Parameters(scene.camera);
    const Rigid3d& pose = scene.cam2_from_cam1;
    const Eigen::Matrix4d e = XSlitFiniteFiniteEssentialFromPose(pose, p);
    // MATH.md §2 explicit form.
    const Eigen::Matrix3d& r = pose.rotation;
    const Eigen::Vector3d w1(p.w1, 0.0, -p.y1), w2(p.w2, 0.0, -p.y2);
    const Eigen::Matrix3d top_left = EssentialFromPose(pose) + r.col(0) * w1.transpose() + w2 * r.row(0);
    EXPECT_LT((e.topLeftCorner<3, 3>() - top_left).norm(), kExactTolerance);
    EXPECT_LT((e.block<3, 1>(0, 3) - r.col(1)).norm(), kExactTolerance);
    EXPECT_LT((e.block<1, 3>(3, 0) - r.row(1)).norm(), kExactTolerance);
    EXPECT_EQ(e(3, 3), 0.0);
    // ... and equals M(W2,Y2)^T E_n M(W1,Y1) (MATH.md §2).
    const Eigen::Matrix4d lifted = XSlitFiniteFiniteLift(p.w2, p.y2).transpose() *
                                   GeneralizedEssentialFromPose(pose) * XSlitFiniteFiniteLift(p.w1, p.y1);
    EXPECT_LT((e - lifted).norm(), kExactTolerance);
    for (size_t i = 0; i < scene.rays1.size(); ++i) {
      const PluckerLine l1 = scene.rays1[i].ToPlucker().Normalized(), l2 = scene.rays2[i].ToPlucker().Normalized();
      const Eigen::Vector4d r1 = XSlitFiniteFiniteReducedRay(l1), r2 = XSlitFiniteFiniteReducedRay(l2);
      EXPECT_LT((XSlitFiniteFiniteLift(p.w1, p.y1) * r1 - l1.coordinates()).norm(), kExactTolerance);
      EXPECT_LT(std::abs(r2.dot(e * r1)), kExactTolerance);
    }
    const XSlitFiniteFiniteUnknowns theta = XSlitFiniteFiniteUnknownsFromMatrix(e);
    EXPECT_LT((XSlitFiniteFiniteMatrixFromUnknowns(theta) - e).norm(), kExactTolerance);
  }
}

// With different parameters in the two views: view 2's M on the left, view 1's on the right.
TEST(EssentialXSlit13pt, MatrixIsTheLiftedGeneralizedEssential) {
  Random rng(2);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d translation = rng.NormalVector3();  // one draw per statement
    const Rigid3d pose(rng.UniformRotation(), translation);
    XSlitFiniteFiniteParameters p;
    p.w1 = rng.Normal();
    p.y1 = rng.Uniform(0.5, 1.5);
    p.w2 = rng.Normal();
    p.y2 = rng.Uniform(0.5, 1.5);
    const Eigen::Matrix4d lifted = XSlitFiniteFiniteLift(p.w2, p.y2).transpose() *
                                   GeneralizedEssentialFromPose(pose) * XSlitFiniteFiniteLift(p.w1, p.y1);
    EXPECT_LT((XSlitFiniteFiniteEssentialFromPose(pose, p) - lifted).norm(), kExactTolerance);
  }
}

// The null vector equals the true theta up to scale and sign, for every N from the minimal 13 up, on
// both the SVD path and the normal-equations path (N > 2000).
TEST(EssentialXSlit13pt, NoiselessRecoversTheTrueMatrix) {
  for (int n : {13, 39, 1300, 2500}) {
    const int trials = testing_sanitizers::SanitizerTrials(n > 2000 ? 10 : 200);
    double worst = 0.0;
    for (int trial = 0; trial < trials; ++trial) {
      const SyntheticScene scene = XSlitScene(n, 1000 * n + trial);
      const XSlitFiniteFiniteParameters p = Parameters(scene.camera);
      std::vector<ReducedEssential> solutions;
      EssentialXSlit13ptDiagnostics diagnostics;
      ASSERT_EQ(EssentialXSlit13pt(scene.Lines1(), scene.Lines2(), &p, &solutions, &diagnostics), 1)
          << diagnostics.status.ToString();
      EXPECT_TRUE(diagnostics.status.ok());
      EXPECT_EQ(diagnostics.nullity, 1);
      EXPECT_LT(diagnostics.max_canonical_form_residual, kExactTolerance);
      const ReducedEssential& s = solutions[0];
      EXPECT_EQ(s.camera_class, CameraClass::kXSlitFiniteFinite);
      EXPECT_EQ(s.num_correspondences, n);
      EXPECT_EQ(s.w1, p.w1);
      EXPECT_EQ(s.y2, p.y2);
      EXPECT_NEAR(s.unknowns.norm(), 1.0, kExactTolerance);
      const XSlitFiniteFiniteUnknowns truth =
          XSlitFiniteFiniteUnknownsFromMatrix(XSlitFiniteFiniteEssentialFromPose(scene.cam2_from_cam1, p));
      worst = std::max(worst, SignlessDistance(s.unknowns, truth));
      EXPECT_LT((XSlitFiniteFiniteUnknownsFromMatrix(s.matrix) - s.unknowns).norm(), kExactTolerance);
    }
    EXPECT_LT(worst, kNullVectorTolerance) << "N = " << n;
  }
}

// W and Y are not needed for the matrix: the result is the same with and without them.
TEST(EssentialXSlit13pt, MatrixDoesNotDependOnParameters) {
  const SyntheticScene scene = XSlitScene(40, 7);
  const XSlitFiniteFiniteParameters p = Parameters(scene.camera);
  std::vector<ReducedEssential> with, without;
  ASSERT_EQ(EssentialXSlit13pt(scene.Lines1(), scene.Lines2(), &p, &with), 1);
  ASSERT_EQ(EssentialXSlit13pt(scene.Lines1(), scene.Lines2(), nullptr, &without), 1);
  EXPECT_LT((with[0].matrix - without[0].matrix).norm(), kExactTolerance);
  EXPECT_TRUE(std::isnan(without[0].w1) && std::isnan(without[0].y1) && std::isnan(without[0].w2) &&
              std::isnan(without[0].y2));
}

// Different cameras in the two views (W1 != W2, Y1 != Y2): view 2's rays are rebuilt for another slit B.
TEST(EssentialXSlit13pt, DifferentCamerasInTheTwoViews) {
  Random rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const SyntheticCamera cam1 = SyntheticCamera::Random(CameraClass::kXSlitFiniteFinite, &rng);
    const SyntheticCamera cam2 = SyntheticCamera::Random(CameraClass::kXSlitFiniteFinite, &rng);
    const Eigen::Vector3d translation = rng.UnitVector3();  // one draw per statement
    const Rigid3d pose(rng.UniformRotation(), translation);
    std::vector<PluckerLine> rays1, rays2;
    while (rays1.size() < 20) {
      const double depth = rng.Uniform(4.0, 9.0);
      const Eigen::Vector3d x1 = rng.UnitVector3() * depth;
      Ray ray1, ray2;
      if (!cam1.RayThrough(x1, nullptr, &rng, &ray1) || !cam2.RayThrough(pose * x1, nullptr, &rng, &ray2)) continue;
      rays1.push_back(ray1.ToPlucker());
      rays2.push_back(ray2.ToPlucker());
    }
    XSlitFiniteFiniteParameters p;
    p.w1 = cam1.W();
    p.y1 = cam1.Y();
    p.w2 = cam2.W();
    p.y2 = cam2.Y();
    std::vector<ReducedEssential> solutions;
    ASSERT_EQ(EssentialXSlit13pt(rays1, rays2, &p, &solutions), 1);
    const XSlitFiniteFiniteUnknowns truth =
        XSlitFiniteFiniteUnknownsFromMatrix(XSlitFiniteFiniteEssentialFromPose(pose, p));
    EXPECT_LT(SignlessDistance(solutions[0].unknowns, truth), kNullVectorTolerance);
  }
}

// Conditioning is undone: scaling the world by k scales b2 by k, and the returned matrix follows
// E -> D^-1 E D^-1 with D = diag(1, 1, 1, k), exactly as the scaled pose and W, Y predict.
TEST(EssentialXSlit13pt, ResultIsInTheCallersUnits) {
  const SyntheticScene scene = XSlitScene(30, 11);
  const XSlitFiniteFiniteParameters p = Parameters(scene.camera);
  constexpr double k = 1000.0;  // e.g. metres -> millimetres
  std::vector<PluckerLine> scaled1, scaled2;
  for (const PluckerLine& l : scene.Lines1()) scaled1.emplace_back(l.direction(), k * l.moment());
  for (const PluckerLine& l : scene.Lines2()) scaled2.emplace_back(l.direction(), k * l.moment());
  XSlitFiniteFiniteParameters scaled_p = p;
  scaled_p.w1 *= k;
  scaled_p.y1 *= k;
  scaled_p.w2 *= k;
  scaled_p.y2 *= k;
  std::vector<ReducedEssential> solutions;
  EssentialXSlit13ptDiagnostics unscaled, diagnostics;
  ASSERT_EQ(EssentialXSlit13pt(scene.Lines1(), scene.Lines2(), &p, &solutions, &unscaled), 1);
  ASSERT_EQ(EssentialXSlit13pt(scaled1, scaled2, &scaled_p, &solutions, &diagnostics), 1);
  EXPECT_LT(diagnostics.max_canonical_form_residual, kExactTolerance * k);
  // The conditioned system is the same one.
  EXPECT_NEAR(diagnostics.conditioning_scale * k, unscaled.conditioning_scale, 1e-12 * unscaled.conditioning_scale);
  const Rigid3d scaled_pose(scene.cam2_from_cam1.rotation, k * scene.cam2_from_cam1.translation);
  const XSlitFiniteFiniteUnknowns truth =
      XSlitFiniteFiniteUnknownsFromMatrix(XSlitFiniteFiniteEssentialFromPose(scaled_pose, scaled_p));
  EXPECT_LT(SignlessDistance(solutions[0].unknowns, truth), kNullVectorTolerance);
}

TEST(EssentialXSlit13pt, OneBelowMinimalIsUnderdetermined) {
  const SyntheticScene scene = XSlitScene(12, 3);
  std::vector<ReducedEssential> solutions(1);
  EssentialXSlit13ptDiagnostics diagnostics;
  EXPECT_EQ(EssentialXSlit13pt(scene.Lines1(), scene.Lines2(), nullptr, &solutions, &diagnostics), 0);
  EXPECT_TRUE(solutions.empty());
  EXPECT_EQ(diagnostics.status.code(), StatusCode::kUnderdetermined);
  EXPECT_FALSE(diagnostics.status.message().empty());
}

// Data of a more specific class leave a null space of dimension > 1.
TEST(EssentialXSlit13pt, MoreSpecificClassIsDegenerate) {
  for (CameraClass c : {CameraClass::kCentralFinite, CameraClass::kCentralInfinite}) {
    for (uint64_t seed = 0; seed < 5; ++seed) {
      SyntheticSceneOptions options;
      options.camera_class = c;
      options.num_correspondences = 60;
      options.seed = seed;
      const SyntheticScene scene = MakeSyntheticScene(options);
      std::vector<ReducedEssential> solutions;
      EssentialXSlit13ptDiagnostics diagnostics;
      EXPECT_EQ(EssentialXSlit13pt(scene.Lines1(), scene.Lines2(), nullptr, &solutions, &diagnostics), 0);
      EXPECT_EQ(diagnostics.status.code(), StatusCode::kDegenerate) << CameraClassName(c);
      EXPECT_GT(diagnostics.nullity, 1);
    }
  }
}

TEST(EssentialXSlit13pt, InvalidInputIsRejected) {
  const SyntheticScene scene = XSlitScene(20, 4);
  std::vector<ReducedEssential> solutions;
  EssentialXSlit13ptDiagnostics diagnostics;
  std::vector<PluckerLine> rays1 = scene.Lines1(), rays2 = scene.Lines2();
  rays2.pop_back();
  EXPECT_EQ(EssentialXSlit13pt(rays1, rays2, nullptr, &solutions, &diagnostics), 0);
  EXPECT_EQ(diagnostics.status.code(), StatusCode::kInvalidArgument);

  rays2 = scene.Lines2();
  rays1[5] = PluckerLine(Eigen::Vector3d(std::numeric_limits<double>::quiet_NaN(), 0.0, 1.0), Eigen::Vector3d::Zero());
  EXPECT_EQ(EssentialXSlit13pt(rays1, rays2, nullptr, &solutions, &diagnostics), 0);
  EXPECT_EQ(diagnostics.status.code(), StatusCode::kInvalidArgument);

  rays1 = scene.Lines1();
  rays2[3] = PluckerLine(Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 0.0, 0.0));  // a line at infinity
  EXPECT_EQ(EssentialXSlit13pt(rays1, rays2, nullptr, &solutions, &diagnostics), 0);
  EXPECT_EQ(diagnostics.status.code(), StatusCode::kInvalidArgument);
  EXPECT_TRUE(solutions.empty());
}

// With noise the fit is no longer exact but stays close to the truth; the gap flags well-posed data.
TEST(EssentialXSlit13pt, NoisyDataGiveANearbyMatrix) {
  for (uint64_t seed = 0; seed < 20; ++seed) {
    const SyntheticScene scene = XSlitScene(100, 500 + seed, 1e-3 / std::sqrt(2.0));
    const XSlitFiniteFiniteParameters p = Parameters(scene.camera);
    std::vector<ReducedEssential> solutions;
    ASSERT_EQ(EssentialXSlit13pt(scene.Lines1(), scene.Lines2(), &p, &solutions), 1);
    EXPECT_GT(solutions[0].null_singular_value, 0.0);
    EXPECT_GT(solutions[0].next_singular_value, kMinNoisyGap * solutions[0].null_singular_value);
    const XSlitFiniteFiniteUnknowns truth =
        XSlitFiniteFiniteUnknownsFromMatrix(XSlitFiniteFiniteEssentialFromPose(scene.cam2_from_cam1, p));
    EXPECT_LT(SignlessDistance(solutions[0].unknowns, truth), 0.1);
  }
}

}  // namespace
}  // namespace ncsfm
