#include "ncsfm/classify/transversal_lines.h"

#include <cmath>
#include <vector>

#include <Eigen/QR>
#include <gtest/gtest.h>

#include "ncsfm/util/dense_decompositions.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace internal {
namespace {

constexpr double kTol = 1e-12;

Vector6d RandomVector6(Random* rng) {
  Vector6d x;
  x << rng->NormalVector3(), rng->NormalVector3();
  return x;
}

// One draw per statement: the order inside one expression is unspecified (GCC and clang differ).
PluckerLine LineThroughRandomPoint(Random* rng) {
  const Eigen::Vector3d direction = rng->UnitVector3();
  return PluckerLine::FromPointAndDirection(rng->NormalVector3(), direction);
}

Vector6d RandomLine(Random* rng) { return LineThroughRandomPoint(rng).coordinates().normalized(); }

double Angle(const Vector6d& x, const Vector6d& y) {
  return std::acos(std::min(1.0, std::abs(x.normalized().dot(y.normalized()))));
}

// Distance of two lines up to their (signed) scale.
double LineDistance(const Vector6d& x, const Vector6d& y) {
  const Vector6d u = x.normalized(), v = y.normalized();
  return std::min((u - v).norm(), (u + v).norm());
}

// R factor of the K-product rows of rays: row_i . X = L_i^T K X.
Matrix6d DesignOf(const std::vector<PluckerLine>& rays) {
  Eigen::Matrix<double, Eigen::Dynamic, 6> rows(rays.size(), 6);
  for (size_t i = 0; i < rays.size(); ++i) {
    rows.row(i) << rays[i].moment().transpose(), rays[i].direction().transpose();
    rows.row(i).normalize();
  }
  const Eigen::HouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, 6>> qr(rows);
  return qr.matrixQR().topRows<6>().triangularView<Eigen::Upper>();
}

// Random rays through random points of `line` (finite).
std::vector<PluckerLine> RaysMeeting(const PluckerLine& line, int n, Random* rng) {
  std::vector<PluckerLine> rays;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d direction = rng->UnitVector3();
    rays.push_back(PluckerLine::FromPointAndDirection(line.PointAt(rng->Uniform(-2.0, 2.0)), direction));
  }
  return rays;
}

TEST(ProjectToKleinQuadric, GivesTheNearestLine) {
  Random rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    const Vector6d x = RandomVector6(&rng);
    const Vector6d y = ProjectToKleinQuadric(x);
    EXPECT_NEAR(y.norm(), 1.0, kTol);
    EXPECT_NEAR(KleinForm(y), 0.0, kTol);
    EXPECT_GT(x.dot(y), 0.0);
    // The quadric is a cone, so the nearest point is the one at the smallest angle: no nearby line is closer.
    for (int k = 0; k < 20; ++k) {
      const Vector6d z = ProjectToKleinQuadric(y + 0.05 * RandomVector6(&rng));
      EXPECT_GE(Angle(x, z), Angle(x, y) - kTol);
    }
    // Lines are kept (up to scale).
    const Vector6d line = RandomLine(&rng);
    EXPECT_LT((ProjectToKleinQuadric(3.0 * line) - line).norm(), kTol);
  }
  EXPECT_EQ(ProjectToKleinQuadric(Vector6d::Zero()), Vector6d::Zero());
  // a = b (u = a + b only): still projects onto a line.
  Vector6d equal;
  equal << 1.0, 2.0, 3.0, 1.0, 2.0, 3.0;
  EXPECT_NEAR(KleinForm(ProjectToKleinQuadric(equal)), 0.0, kTol);
}

TEST(RefineTransversal, RecoversTheLineAllRaysMeet) {
  Random rng(2);
  for (int trial = 0; trial < 100; ++trial) {
    const PluckerLine axis = LineThroughRandomPoint(&rng);
    const Matrix6d design = DesignOf(RaysMeeting(axis, 40, &rng));
    const Vector6d truth = axis.coordinates().normalized();
    const Vector6d start = truth + 0.05 * RandomVector6(&rng);
    const Vector6d refined = RefineTransversal(design, start);
    EXPECT_NEAR(refined.norm(), 1.0, kTol);
    EXPECT_NEAR(KleinForm(refined), 0.0, kTol);
    EXPECT_LT(LineDistance(refined, truth), 1e-10) << "trial " << trial;
    EXPECT_GT(refined.dot(start), 0.0);  // the sign of the start is kept
  }
}

TEST(RefineTransversal, NeverIncreasesTheCost) {
  Random rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<PluckerLine> rays;
    for (int i = 0; i < 30; ++i) rays.push_back(LineThroughRandomPoint(&rng));
    const Matrix6d design = DesignOf(rays);
    const Vector6d start = RandomLine(&rng);
    const Vector6d refined = RefineTransversal(design, start);
    EXPECT_LE((design * refined).norm(), (design * start).norm() + kTol);
    EXPECT_NEAR(KleinForm(refined), 0.0, kTol);
  }
}

// An orthonormal basis of the span of x and y.
void Orthonormalise(const Vector6d& x, const Vector6d& y, Vector6d* e1, Vector6d* e2) {
  *e1 = x.normalized();
  *e2 = (y - e1->dot(y) * *e1).normalized();
}

TEST(AnalysePencil, FindsBothLinesOfTwoSkewLines) {
  Random rng(4);
  for (int trial = 0; trial < 100; ++trial) {
    const Vector6d a = RandomLine(&rng), b = RandomLine(&rng);
    Vector6d e1, e2;
    Orthonormalise(a, b, &e1, &e2);
    const PencilLines pencil = AnalysePencil(e1, e2, 1e-9);
    ASSERT_EQ(pencil.type, PencilType::kTwoLines);
    EXPECT_LT(pencil.eigenvalues(0), 0.0);
    EXPECT_GT(pencil.eigenvalues(1), 0.0);
    const double direct = LineDistance(pencil.line1, a) + LineDistance(pencil.line2, b);
    const double swapped = LineDistance(pencil.line1, b) + LineDistance(pencil.line2, a);
    EXPECT_LT(std::min(direct, swapped), 1e-10);
  }
}

TEST(AnalysePencil, ClassifiesTheOtherPencils) {
  Random rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    const Vector6d line = RandomLine(&rng);
    // Two lines through one point: every member is a line.
    const Eigen::Vector3d p = rng.NormalVector3();
    const Vector6d l1 = PluckerLine::FromPointAndDirection(p, rng.UnitVector3()).coordinates();
    const Vector6d l2 = PluckerLine::FromPointAndDirection(p, rng.UnitVector3()).coordinates();
    Vector6d e1, e2;
    Orthonormalise(l1, l2, &e1, &e2);
    EXPECT_EQ(AnalysePencil(e1, e2, 1e-9).type, PencilType::kAllLines);
    // A line and a non-line it is K-orthogonal to: the line is a double root.
    Vector6d other = RandomVector6(&rng);
    const Vector6d k_line = (Vector6d() << line.tail<3>(), line.head<3>()).finished();  // K * line
    other -= other.dot(line) * line;                                                  // orthogonal to the line
    other -= other.dot(k_line) / k_line.squaredNorm() * k_line;                         // line^T K other = 0
    Orthonormalise(line, other, &e1, &e2);
    const PencilLines tangent = AnalysePencil(e1, e2, 1e-9);
    EXPECT_EQ(tangent.type, PencilType::kDoubleLine);
    EXPECT_LT(LineDistance(tangent.line1, line), 1e-10);
    // Two vectors with a positive definite Klein form: no real line.
    Vector6d plus1, plus2;
    plus1 << 1, 0, 0, 1, 0, 0;
    plus2 << 0, 1, 0, 0, 1, 0.5;
    Orthonormalise(plus1, plus2, &e1, &e2);
    EXPECT_EQ(AnalysePencil(e1, e2, 1e-9).type, PencilType::kComplexPair);
  }
}

}  // namespace
}  // namespace internal
}  // namespace ncsfm
