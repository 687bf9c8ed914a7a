#include "ncsfm/refine/manifolds.h"

#include <cmath>
#include <memory>

#include <ceres/manifold_test_utils.h>
#include <gtest/gtest.h>

#include "ncsfm/refine/cost_functions.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

constexpr double kInvariantTol = 1e-9;  // ceres manifold invariants (their Jacobians are Ridders estimates)
constexpr double kExactTol = 1e-12;

Eigen::VectorXd PoseVector(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) {
  const Eigen::Quaterniond q(r);
  Eigen::VectorXd x(kPoseBlockSize);
  x << q.x(), q.y(), q.z(), q.w(), t;
  return x;
}
Eigen::Matrix3d RotationOf(const Eigen::VectorXd& x) {
  return Eigen::Quaterniond(x(3), x(0), x(1), x(2)).normalized().toRotationMatrix();
}

TEST(PoseManifolds, SatisfyCeresInvariants) {
  Random rng(3);
  for (CameraClass c : kAllCameraClasses) {
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::Vector3d d1 = rng.UnitVector3(), d2 = rng.UnitVector3();
      const std::unique_ptr<ceres::Manifold> manifold = CreatePoseManifold(c, d1, d2);
      ASSERT_EQ(manifold->AmbientSize(), kPoseBlockSize);
      ASSERT_EQ(manifold->TangentSize(), PoseTangentSize(c));
      const Eigen::Vector3d translation = rng.NormalVector3();  // one draw per statement
      const Eigen::VectorXd x = PoseVector(rng.UniformRotation(), translation);
      Eigen::VectorXd delta(manifold->TangentSize());
      for (int i = 0; i < delta.size(); ++i) delta(i) = rng.Normal(0.0, 0.3);
      Eigen::VectorXd y(kPoseBlockSize);
      Eigen::VectorXd delta_y(manifold->TangentSize());
      for (int i = 0; i < delta_y.size(); ++i) delta_y(i) = rng.Normal(0.0, 0.3);
      ASSERT_TRUE(manifold->Plus(x.data(), delta_y.data(), y.data()));  // y on x's leaf (central-infinite)
      {
        using namespace ceres;  // NOLINT: the macro names ceres' matchers unqualified
        const ceres::Manifold& m = *manifold;
        EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(m, x, delta, y, kInvariantTol);
      }
    }
  }
}

// The orthographic parametrisation in canonical frames (d1 = d2 = e3): R = Rz(alpha) Ry(beta) Rz(gamma),
// t = Rz(alpha) (t_par, t_perp, t3). Plus moves alpha, gamma, t_perp by exactly the tangent and keeps the rest.
TEST(OrthographicPoseParametrization, MovesOnlyTheObservableComponents) {
  const Eigen::Vector3d e3 = Eigen::Vector3d::UnitZ();
  const std::unique_ptr<ceres::Manifold> manifold = CreatePoseManifold(CameraClass::kCentralInfinite, e3, e3);
  auto rz = [](double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); };
  auto ry = [](double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); };
  Random rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    const double alpha = rng.Uniform(-3.0, 3.0), beta = rng.Uniform(0.2, 2.9), gamma = rng.Uniform(-3.0, 3.0);
    const double t_par = rng.Normal(), t_perp = rng.Normal(), t3 = rng.Normal();
    const Eigen::VectorXd x =
        PoseVector(rz(alpha) * ry(beta) * rz(gamma), rz(alpha) * Eigen::Vector3d(t_par, t_perp, t3));
    // One draw each (the order inside one expression is unspecified: GCC and clang differ).
    const double d_t_perp = rng.Normal(), d_gamma = rng.Uniform(-0.5, 0.5), d_alpha = rng.Uniform(-0.5, 0.5);
    const Eigen::Vector3d delta(d_alpha, d_gamma, d_t_perp);
    Eigen::VectorXd y(kPoseBlockSize);
    ASSERT_TRUE(manifold->Plus(x.data(), delta.data(), y.data()));
    const Eigen::Matrix3d expected_r = rz(alpha + delta(0)) * ry(beta) * rz(gamma + delta(1));
    const Eigen::Vector3d expected_t = rz(alpha + delta(0)) * Eigen::Vector3d(t_par, t_perp + delta(2), t3);
    EXPECT_LT((RotationOf(y) - expected_r).norm(), kExactTol);
    EXPECT_LT((y.tail<3>() - expected_t).norm(), kExactTol);
    Eigen::Vector3d back;
    ASSERT_TRUE(manifold->Minus(y.data(), x.data(), back.data()));
    EXPECT_LT((back - delta).norm(), kExactTol);
  }
}

}  // namespace
}  // namespace ncsfm
