#include "ncsfm/geometry/generalized_essential.h"

#include <gtest/gtest.h>

#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

// E_n = K T6(R, t), and L2^T E_n L1 = 0 for the images of one point in two generalised views.
TEST(GeneralizedEssential, VanishesOnCorrespondingRays) {
  Random rng(20);
  for (int trial = 0; trial < 200; ++trial) {
    // One draw per statement: the order inside one expression is unspecified (GCC and clang differ).
    const Eigen::Vector3d translation = rng.NormalVector3();
    const Rigid3d cam2_from_cam1(rng.UniformRotation(), translation);
    const Matrix6d e_n = GeneralizedEssentialFromPose(cam2_from_cam1);
    EXPECT_LT((e_n - PluckerK() * LineTransformMatrix(cam2_from_cam1)).norm(), 1e-12);
    const Eigen::Vector3d x1 = rng.NormalVector3(5.0);
    const PluckerLine l1 = PluckerLine::FromTwoPoints(rng.NormalVector3(), x1);
    const PluckerLine l2 = PluckerLine::FromTwoPoints(rng.NormalVector3(), cam2_from_cam1 * x1);
    const double scale = l1.coordinates().norm() * l2.coordinates().norm() * e_n.norm();
    EXPECT_LT(std::abs(GeneralizedEpipolarResidual(e_n, l1, l2)), 1e-12 * scale);
    // A ray that misses the point does not satisfy the constraint.
    const Eigen::Vector3d miss = rng.UnitVector3();
    const PluckerLine off = PluckerLine::FromTwoPoints(rng.NormalVector3(), cam2_from_cam1 * x1 + miss);
    EXPECT_GT(std::abs(GeneralizedEpipolarResidual(e_n, l1, off)), 1e-6 * scale);
  }
}

}  // namespace
}  // namespace ncsfm
