#include "ncsfm/solvers/generalized_relative_pose_6pt.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "ncsfm/util/dense_decompositions.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {


constexpr int kMinimal = 6;
// Two correspondences closer than this (normalised lines, both views) are the same ray pair.
constexpr double kDuplicateTol = 1e-12;
// A view is central if its rays pass through one point to within this (relative to the line scale).
constexpr double kCentralTol = 1e-10;
// A root is isolated if the smallest singular value of the column-equilibrated Jacobian of the full
// system exceeds this fraction of the largest (a curve of roots gives ~1e-16).
constexpr double kIsolatedRootTol = 1e-10;
// Two solutions are the same if their rotations differ by less than this (rad) and their translations by
// less than this times (1 + |t|).
constexpr double kDedupeTol = 1e-6;
// A descent that comes this close (rad) to a root found from an earlier start is stopped there.
constexpr double kSameBasinTol = 1e-5;
// Levenberg-Marquardt damping bounds (relative to diag(J^T J)) and the step size counted as converged.
constexpr double kInitialDamping = 1e-4;
constexpr double kMaxDamping = 1e8;
constexpr double kConvergedStep = 1e-13;
constexpr int kPolishIterations = 4;
// Newton converges quadratically: after an accepted polish step this small (relative to 1 + |t|) the next
// one would be below round-off, so the polish stops (it ran all kPolishIterations on roots that LM had
// already converged: 16% of a pushbroom RANSAC run under callgrind).
constexpr double kPolishConvergedStep = 1e-10;
// A caller's start rotation must satisfy |R^T R - I|_F <= this.
constexpr double kStartRotationTol = 1e-6;
// Start sets precomputed once (GeneralizedRelativePose6ptStarts is deterministic and prefix-stable).
constexpr int kCachedStartSets = 32;

struct Correspondences {
  std::vector<Eigen::Vector3d> a1, b1, a2, b2;
  int size() const { return static_cast<int>(a1.size()); }
};

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-300) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

// LDL^T of a symmetric 3 x 3 matrix without pivoting, written out: Eigen's LLT / LDLT of a Matrix3d run
// generic loops (together 14% of a pushbroom RANSAC run under callgrind). Compute returns false unless
// every pivot d_k (the squared diagonal of the Cholesky factor) exceeds min_pivot.
struct Ldlt3 {
  double d0, d1, d2, l10, l20, l21;
  bool Compute(const Eigen::Matrix3d& a, double min_pivot) {
    d0 = a(0, 0);
    if (!(d0 > min_pivot)) return false;
    l10 = a(1, 0) / d0;
    l20 = a(2, 0) / d0;
    d1 = a(1, 1) - l10 * a(1, 0);
    if (!(d1 > min_pivot)) return false;
    const double e21 = a(2, 1) - l20 * a(1, 0);
    l21 = e21 / d1;
    d2 = a(2, 2) - l20 * a(2, 0) - l21 * e21;
    return d2 > min_pivot;
  }
  Eigen::Vector3d Solve(const Eigen::Vector3d& b) const {
    const double y0 = b(0), y1 = b(1) - l10 * y0, y2 = b(2) - l20 * y0 - l21 * y1;
    const double x2 = y2 / d2, x1 = y1 / d1 - l21 * x2, x0 = y0 / d0 - l10 * x1 - l20 * x2;
    return Eigen::Vector3d(x0, x1, x2);
  }
};

// The correspondences as N x 3 blocks, one row per correspondence (N fixed at compile time for the minimal
// case: no heap allocation in the descent loop). Every per-correspondence quantity below is computed a column
// at a time over all rows (structure of arrays), which Eigen vectorises; the earlier column-per-correspondence
// layout went through a 3 x 3 by 3 x N product kernel and per-column cross products (together ~30% of a
// pushbroom RANSAC run under callgrind).
template <int Rows>
struct Columns {
  Eigen::Matrix<double, Rows, 3> a1, b1, a2, b2;
  explicit Columns(const Correspondences& d) : a1(d.size(), 3), b1(d.size(), 3), a2(d.size(), 3), b2(d.size(), 3) {
    for (int i = 0; i < d.size(); ++i) {
      a1.row(i) = d.a1[i].transpose();
      b1.row(i) = d.b1[i].transpose();
      a2.row(i) = d.a2[i].transpose();
      b2.row(i) = d.b2[i].transpose();
    }
  }
  int size() const { return static_cast<int>(a1.rows()); }
};

template <int Rows>
using RowBlock = Eigen::Matrix<double, Rows, 3>;
template <int Rows>
using RowVector = Eigen::Matrix<double, Rows, 1>;

// Rows of x times R^T, i.e. row i = (R x_i)^T, as three column combinations.
template <int Rows>
void RotateRows(const Eigen::Matrix3d& r, const RowBlock<Rows>& x, RowBlock<Rows>* out) {
  out->resize(x.rows(), 3);
  for (int k = 0; k < 3; ++k) out->col(k) = x.col(0) * r(k, 0) + x.col(1) * r(k, 1) + x.col(2) * r(k, 2);
}

// Row-wise cross products x_i x y_i.
template <int Rows>
void CrossRows(const RowBlock<Rows>& x, const RowBlock<Rows>& y, RowBlock<Rows>* out) {
  out->resize(x.rows(), 3);
  out->col(0) = x.col(1).cwiseProduct(y.col(2)) - x.col(2).cwiseProduct(y.col(1));
  out->col(1) = x.col(2).cwiseProduct(y.col(0)) - x.col(0).cwiseProduct(y.col(2));
  out->col(2) = x.col(0).cwiseProduct(y.col(1)) - x.col(1).cwiseProduct(y.col(0));
}

// X^T Y for N x 3 blocks, by column dot products.
template <int Rows>
Eigen::Matrix3d InnerProducts(const RowBlock<Rows>& x, const RowBlock<Rows>& y) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m(i, j) = x.col(i).dot(y.col(j));
  }
  return m;
}

// Symmetric X^T X.
template <int Rows>
Eigen::Matrix3d Gram(const RowBlock<Rows>& x) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) m(i, j) = m(j, i) = x.col(i).dot(x.col(j));
  }
  return m;
}

// The variable-projection state at one rotation: t(R) is the least-squares solution of A t + c = 0.
// Project evaluates t, rho and the cost; ProjectJacobian adds J, J^T J and J^T rho (needed only at accepted
// points: rejected LM steps skip it).
template <int Rows>
struct Projected {
  Eigen::Vector3d t;
  RowVector<Rows> rho;   // A t + c
  RowBlock<Rows> J;      // Kaufman's Jacobian of rho w.r.t. w: (I - A A^+) G
  Eigen::Matrix3d JtJ;
  Eigen::Vector3d Jtrho;
  RowBlock<Rows> U, V;   // rows (R a1)^T, (R b1)^T
  RowBlock<Rows> A;      // rows (a2 x R a1)^T = -(R a1 x a2)^T
  Eigen::Matrix3d AtA_inv;
  double cost = std::numeric_limits<double>::infinity();
  bool ok = false;
};

// Row-wise c_i = a2_i . v_i + b2_i . u_i.
template <int Rows>
RowVector<Rows> ConstantTerms(const Columns<Rows>& d, const RowBlock<Rows>& u, const RowBlock<Rows>& v) {
  return d.a2.col(0).cwiseProduct(v.col(0)) + d.a2.col(1).cwiseProduct(v.col(1)) +
         d.a2.col(2).cwiseProduct(v.col(2)) + d.b2.col(0).cwiseProduct(u.col(0)) +
         d.b2.col(1).cwiseProduct(u.col(1)) + d.b2.col(2).cwiseProduct(u.col(2));
}

// Row-wise g_i = (a2_i . u_i) t - (t . u_i) a2_i + v_i x a2_i + u_i x b2_i: d rho_i / d w at fixed t.
template <int Rows>
void TranslationFixedJacobian(const Columns<Rows>& d, const RowBlock<Rows>& u, const RowBlock<Rows>& v,
                              const Eigen::Vector3d& t, RowBlock<Rows>* g) {
  const RowVector<Rows> wu = d.a2.col(0).cwiseProduct(u.col(0)) + d.a2.col(1).cwiseProduct(u.col(1)) +
                             d.a2.col(2).cwiseProduct(u.col(2));
  const RowVector<Rows> tu = u.col(0) * t(0) + u.col(1) * t(1) + u.col(2) * t(2);
  RowBlock<Rows> va2, ub2;
  CrossRows(v, d.a2, &va2);
  CrossRows(u, d.b2, &ub2);
  g->resize(u.rows(), 3);
  for (int k = 0; k < 3; ++k) g->col(k) = wu * t(k) - tu.cwiseProduct(d.a2.col(k)) + va2.col(k) + ub2.col(k);
}

template <int Rows>
void Project(const Columns<Rows>& d, const Eigen::Matrix3d& R, Projected<Rows>* p) {
  p->ok = false;
  RotateRows(R, d.a1, &p->U);
  RotateRows(R, d.b1, &p->V);
  CrossRows(d.a2, p->U, &p->A);
  const RowVector<Rows> c = ConstantTerms(d, p->U, p->V);
  const Eigen::Matrix3d AtA = Gram(p->A);
  const Eigen::Vector3d Atc(p->A.col(0).dot(c), p->A.col(1).dot(c), p->A.col(2).dot(c));
  // Cholesky without pivoting as the rank check (A^T A is symmetric positive semi-definite): t(R) does not
  // exist if a pivot is not clearly positive. Then the closed-form 3 x 3 inverse (Eigen's solve with a
  // matrix right-hand side goes through its generic blocked triangular solver, ~10% of a RANSAC run).
  Ldlt3 ldlt;
  if (!ldlt.Compute(AtA, 1e-14 * std::max(1.0, AtA.trace()))) return;
  p->AtA_inv = AtA.inverse();
  p->t = -(p->AtA_inv * Atc);
  p->rho = c + p->A.col(0) * p->t(0) + p->A.col(1) * p->t(1) + p->A.col(2) * p->t(2);
  p->cost = p->rho.squaredNorm();
  p->ok = std::isfinite(p->cost) && p->t.allFinite() && p->AtA_inv.allFinite();
}

template <int Rows>
void ProjectJacobian(const Columns<Rows>& d, Projected<Rows>* p) {
  RowBlock<Rows> G;
  TranslationFixedJacobian(d, p->U, p->V, p->t, &G);
  const Eigen::Matrix3d M = p->AtA_inv * InnerProducts(p->A, G);  // J = G - A M
  p->J.resize(G.rows(), 3);
  for (int k = 0; k < 3; ++k) {
    p->J.col(k) = G.col(k) - p->A.col(0) * M(0, k) - p->A.col(1) * M(1, k) - p->A.col(2) * M(2, k);
  }
  p->JtJ = Gram(p->J);
  p->Jtrho = Eigen::Vector3d(p->J.col(0).dot(p->rho), p->J.col(1).dot(p->rho), p->J.col(2).dot(p->rho));
}

struct Descent {
  Eigen::Matrix3d R;
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  bool ok = false;         // t(R) exists at the end point
  bool converged = false;  // step or gradient vanished (not: ran out of iterations / damping)
  bool stopped_at_known_root = false;
};

template <int Rows>
Descent LevenbergMarquardt(const Columns<Rows>& d, const Eigen::Matrix3d& start, int max_iterations,
                           const std::vector<Rigid3d>& known) {
  Descent out;
  out.R = start;
  Projected<Rows> p, q;
  Project(d, out.R, &p);
  if (!p.ok) return out;
  ProjectJacobian(d, &p);
  auto finish = [&](bool converged) {
    out.t = p.t;
    out.ok = true;
    out.converged = converged;
    return out;
  };
  double mu = kInitialDamping;
  for (int it = 0; it < max_iterations; ++it) {
    const Eigen::Matrix3d& H = p.JtJ;
    const Eigen::Vector3d& g = p.Jtrho;
    if (p.cost == 0.0 || g.norm() <= 1e-15 * std::sqrt(H.trace() * p.cost)) return finish(true);
    bool accepted = false;
    Eigen::Vector3d step;
    while (mu <= kMaxDamping) {
      Eigen::Matrix3d damped = H;
      damped.diagonal() += mu * (H.diagonal().array() + 1e-12 * H.trace()).matrix();
      // damped is positive definite unless H = 0 (then no pivot is positive and Eigen's LDLT decides).
      Ldlt3 ldlt;
      step = ldlt.Compute(damped, 0.0) ? ldlt.Solve(-g) : Eigen::Vector3d(damped.ldlt().solve(-g));
      const Eigen::Matrix3d R_new = ExpSO3(step) * out.R;
      Project(d, R_new, &q);
      if (q.ok && q.cost < p.cost) {
        out.R = R_new;
        std::swap(p, q);
        ProjectJacobian(d, &p);
        mu = std::max(mu * 0.1, 1e-12);
        accepted = true;
        break;
      }
      mu *= 10.0;
    }
    // No descent direction left: a (local) minimum to machine precision.
    if (!accepted || step.norm() < kConvergedStep) return finish(true);
    for (const Rigid3d& root : known) {
      // |R_a - R_b|_F^2 = 4 (1 - cos angle) ~ 2 angle^2: cheaper than the angle itself.
      if (6.0 - 2.0 * (root.rotation.transpose() * out.R).trace() < 2.0 * kSameBasinTol * kSameBasinTol) {
        out.stopped_at_known_root = true;
        return out;
      }
    }
  }
  return finish(false);
}

// Full residual and Jacobian in (w, t) (fixed sizes in the minimal case: no heap allocation).
template <int Rows>
void FullSystem(const Columns<Rows>& d, const Rigid3d& pose, Eigen::Matrix<double, Rows, 1>* r,
                Eigen::Matrix<double, Rows, 6>* J) {
  const Eigen::Vector3d& t = pose.translation;
  RowBlock<Rows> U, V, A, G;
  RotateRows(pose.rotation, d.a1, &U);
  RotateRows(pose.rotation, d.b1, &V);
  CrossRows(d.a2, U, &A);  // -(R a1 x a2)
  TranslationFixedJacobian(d, U, V, t, &G);
  *r = ConstantTerms(d, U, V) + A.col(0) * t(0) + A.col(1) * t(1) + A.col(2) * t(2);
  J->resize(d.size(), 6);
  J->template leftCols<3>() = G;
  J->template rightCols<3>() = A;
}

// Gauss-Newton on (w, t) (Newton for N = 6). Returns false if it produced non-finite values; *r and *J
// are the full system at the returned pose.
template <int Rows>
bool Polish(const Columns<Rows>& d, Rigid3d* pose, Eigen::Matrix<double, Rows, 1>* r,
            Eigen::Matrix<double, Rows, 6>* J) {
  Eigen::Matrix<double, Rows, 1> r_next;
  Eigen::Matrix<double, Rows, 6> J_next;
  FullSystem(d, *pose, r, J);
  for (int it = 0; it < kPolishIterations; ++it) {
    // Square (N = 6): LU with partial pivoting, a third of a column-pivoted QR's cost; a step that does not
    // lower |r| (near a singular root) is refused below. N > 6: least squares by QR.
    Eigen::Matrix<double, 6, 1> step;
    if constexpr (Rows == kMinimal) {
      step = J->partialPivLu().solve(-*r);
    } else {
      step = J->colPivHouseholderQr().solve(-*r);
    }
    if (!step.allFinite()) return false;
    Rigid3d next(ExpSO3(step.head<3>()) * pose->rotation, pose->translation + step.tail<3>());
    FullSystem(d, next, &r_next, &J_next);
    if (!(r_next.squaredNorm() <= r->squaredNorm())) break;
    *pose = next;
    std::swap(*r, r_next);
    std::swap(*J, J_next);
    if (step.norm() < kPolishConvergedStep * (1.0 + pose->translation.norm())) break;
  }
  return pose->rotation.allFinite() && pose->translation.allFinite();
}

// The isolation test: s_min / s_max of the column-equilibrated Jacobian > kIsolatedRootTol. A 6 x 6 Jacobi
// SVD per returned root was 21% of a pushbroom RANSAC run (callgrind), so the ratio q = |r_66| / |r_11| of a
// column-pivoted QR decides first. With pivoting, s_min <= |r_66|, s_max >= |r_11| (so the ratio <= q), and
// s_max <= sqrt(6) |r_11|, s_min >= 3 |r_66| / sqrt(4^6 + 6 * 6 - 1) (Higham, Accuracy and Stability of
// Numerical Algorithms, 2002, Thm. 19.13 / Faddeev, Kublanovskaya, Faddeeva 1968), so the ratio >= q / 52.5.
// Only a q within that factor of the tolerance needs the SVD.
// J: the full system's Jacobian at the root (FullSystem).
template <int Rows>
bool IsIsolated(Eigen::Matrix<double, Rows, 6> J) {
  for (int k = 0; k < 6; ++k) {
    const double n = J.col(k).norm();
    if (!(n > 0.0)) return false;
    J.col(k) /= n;
  }
  const Eigen::ColPivHouseholderQR<Eigen::Matrix<double, Rows, 6>> qr(J);
  const double r_first = std::abs(qr.matrixQR()(0, 0)), r_last = std::abs(qr.matrixQR()(5, 5));
  if (!(r_last > kIsolatedRootTol * r_first)) return false;
  constexpr double kQrBoundFactor = 52.5;  // >= sqrt(6) * sqrt(4^6 + 35) / 3 = 52.48
  if (r_last > kQrBoundFactor * kIsolatedRootTol * r_first) return true;
  const Eigen::JacobiSVD<Eigen::Matrix<double, Rows, 6>> svd(J);
  const Eigen::Matrix<double, 6, 1> s = svd.singularValues();
  return s(5) > kIsolatedRootTol * s(0);
}

// True if all lines pass through one finite point (least squares on b = a x c), or are all parallel.
bool IsCentral(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  double scale = 1.0;
  for (size_t i = 0; i < a.size(); ++i) {
    N += Eigen::Matrix3d::Identity() - a[i] * a[i].transpose();  // [a]x^T [a]x for |a| = 1
    rhs += a[i].cross(b[i]) * -1.0;                               // [a]x^T b = -a x b
    scale = std::max(scale, b[i].norm());
  }
  // All parallel iff lambda_min(N) < 1e-12 n. N is positive semi-definite, so lambda_min >= det / (lambda_mid
  // lambda_max) >= 4 det / trace^2: the eigen-decomposition (5% of a rig RANSAC run under callgrind, two per
  // minimal sample) is needed only when that bound does not decide.
  const double parallel_tol = 1e-12 * static_cast<double>(a.size());
  const double trace = N.trace();
  if (!(4.0 * N.determinant() >= parallel_tol * trace * trace)) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(N);
    if (eig.eigenvalues()(0) < parallel_tol) return true;  // all parallel
  }
  const Eigen::Vector3d centre = N.ldlt().solve(rhs);
  for (size_t i = 0; i < a.size(); ++i) {
    if ((a[i].cross(centre) - b[i]).norm() > kCentralTol * (scale + centre.norm())) return false;
  }
  return true;
}

bool HasDuplicate(const Correspondences& d) {
  auto same = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& a2,
                 const Eigen::Vector3d& b2) {
    const double s = 1.0 + b.norm();
    return (a - a2).norm() <= kDuplicateTol * s && (b - b2).norm() <= kDuplicateTol * s;
  };
  for (int i = 0; i < d.size(); ++i) {
    for (int j = i + 1; j < d.size(); ++j) {
      if (same(d.a1[i], d.b1[i], d.a1[j], d.b1[j]) && same(d.a2[i], d.b2[i], d.a2[j], d.b2[j])) return true;
    }
  }
  return false;
}

struct Found {
  Rigid3d pose;
  double cost;
};

// Descends from every start, polishes, checks, deduplicates; appends to *found.
template <int Rows>
void SolveFromStarts(const Columns<Rows>& columns, const GeneralizedRelativePose6ptOptions& options,
                     const std::vector<Eigen::Matrix3d>& starts, std::vector<Found>* found, int* non_isolated) {
  const int n = columns.size();
  std::vector<Rigid3d> known;
  for (const Eigen::Matrix3d& start : starts) {
    const Descent descent = LevenbergMarquardt(columns, start, options.max_iterations, known);
    if (descent.stopped_at_known_root || !descent.ok) continue;
    if (n > kMinimal && !descent.converged) continue;
    Rigid3d pose(descent.R, descent.t);
    Eigen::Matrix<double, Rows, 1> r;
    Eigen::Matrix<double, Rows, 6> J;
    if (!Polish(columns, &pose, &r, &J)) continue;
    if (n == kMinimal && !(r.template lpNorm<Eigen::Infinity>() <= options.root_tolerance * (1.0 + pose.translation.norm()))) {
      continue;
    }
    bool duplicate = false;
    for (const Rigid3d& k : known) {
      if (RotationAngleBetween(k.rotation, pose.rotation) < kDedupeTol &&
          (k.translation - pose.translation).norm() < kDedupeTol * (1.0 + pose.translation.norm())) {
        duplicate = true;
        break;
      }
    }
    if (duplicate) continue;
    known.push_back(pose);
    if (!IsIsolated(J)) {
      ++*non_isolated;
      continue;
    }
    found->push_back({pose, r.squaredNorm()});
  }
}

}  // namespace

bool GeneralizedRelativePose6ptOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (num_start_sets < 0) return fail("num_start_sets must be >= 0");
  if (!direction_aligning_start && num_start_sets == 0) {
    return fail("num_start_sets must be >= 1 without the direction-aligning start");
  }
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(root_tolerance > 0.0) || !std::isfinite(root_tolerance)) return fail("root_tolerance must be > 0 and finite");
  return true;
}

namespace internal {

std::vector<Eigen::Matrix3d> GeneralizedRelativePose6ptStarts(int num_start_sets) {
  // The octahedral group: signed permutation matrices with determinant +1.
  std::vector<Eigen::Matrix3d> group;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms) {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
      for (int r = 0; r < 3; ++r) m(r, p[r]) = (signs >> r) & 1 ? -1.0 : 1.0;
      if (m.determinant() > 0.0) group.push_back(m);
    }
  }
  // Offsets of the further sets: first rotations near the group's deepest holes (60 deg about a
  // 3-fold axis, 45 deg about a 4-fold axis, 45 deg about a 2-fold axis), then fixed pseudo-random ones.
  std::vector<Eigen::Matrix3d> offsets = {
      Eigen::Matrix3d::Identity(),
      Eigen::AngleAxisd(M_PI / 3.0, Eigen::Vector3d(1, 1, 1).normalized()).toRotationMatrix(),
      Eigen::AngleAxisd(M_PI / 4.0, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
      Eigen::AngleAxisd(M_PI / 4.0, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix()};
  Random rng(6);
  while (static_cast<int>(offsets.size()) < num_start_sets) offsets.push_back(rng.UniformRotation());
  std::vector<Eigen::Matrix3d> starts;
  starts.reserve(24 * std::max(0, num_start_sets));
  for (int k = 0; k < num_start_sets; ++k) {
    for (const Eigen::Matrix3d& g : group) starts.push_back(g * offsets[k]);
  }
  return starts;
}

}  // namespace internal

namespace {

// The solver proper (options already checked): validates the lines, descends from `starts`.
Status SolveValidated(const GeneralizedRelativePose6ptOptions& options, const std::vector<PluckerLine>& lines1,
                      const std::vector<PluckerLine>& lines2, const std::vector<Eigen::Matrix3d>& starts,
                      std::vector<Rigid3d>* solutions) {
  if (lines1.size() != lines2.size()) {
    return Status(StatusCode::kInvalidArgument, "lines1 and lines2 differ in size");
  }
  const int n = static_cast<int>(lines1.size());
  if (n < kMinimal) {
    return Status(StatusCode::kUnderdetermined, std::to_string(n) + " correspondences; the 6-point solver needs 6");
  }
  Correspondences d;
  for (const std::vector<PluckerLine>* lines : {&lines1, &lines2}) {
    for (const PluckerLine& l : *lines) {
      if (!l.direction().allFinite() || !l.moment().allFinite()) {
        return Status(StatusCode::kInvalidArgument, "non-finite line coordinate");
      }
      if (!(l.direction().norm() > 0.0)) return Status(StatusCode::kInvalidArgument, "line at infinity (a = 0)");
    }
  }
  for (int i = 0; i < n; ++i) {
    const PluckerLine l1 = lines1[i].Normalized(), l2 = lines2[i].Normalized();
    d.a1.push_back(l1.direction());
    d.b1.push_back(l1.moment());
    d.a2.push_back(l2.direction());
    d.b2.push_back(l2.moment());
  }
  if (HasDuplicate(d)) return Status(StatusCode::kDegenerate, "two correspondences are the same ray pair");
  if (IsCentral(d.a1, d.b1) || IsCentral(d.a2, d.b2)) {
    return Status(StatusCode::kDegenerate,
                  "all rays of a view pass through one point (central data): the scale of t is not observable");
  }

  std::vector<Found> found;
  int non_isolated = 0;
  if (n == kMinimal) {
    SolveFromStarts(Columns<kMinimal>(d), options, starts, &found, &non_isolated);
  } else {
    SolveFromStarts(Columns<Eigen::Dynamic>(d), options, starts, &found, &non_isolated);
  }
  std::stable_sort(found.begin(), found.end(), [](const Found& x, const Found& y) { return x.cost < y.cost; });
  for (const Found& f : found) solutions->push_back(f.pose);
  if (!solutions->empty()) return Status::Ok();
  if (non_isolated > 0) {
    return Status(StatusCode::kDegenerate, "only non-isolated roots (a continuum of poses fits the data)");
  }
  return Status(StatusCode::kNoSolution, "no start rotation converged to a root");
}

}  // namespace

Status GeneralizedRelativePose6pt(const GeneralizedRelativePose6ptOptions& options,
                                  const std::vector<PluckerLine>& lines1, const std::vector<PluckerLine>& lines2,
                                  std::vector<Rigid3d>* solutions) {
  solutions->clear();
  std::string error;
  if (!options.IsValid(&error)) return Status(StatusCode::kInvalidArgument, "invalid options: " + error);
  std::vector<Eigen::Matrix3d> starts;
  if (options.direction_aligning_start && lines1.size() == lines2.size()) {
    // First start: the rotation that best aligns the ray directions (exact for distant points).
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < lines1.size(); ++i) {
      const double n1 = lines1[i].direction().norm(), n2 = lines2[i].direction().norm();
      if (n1 > 0.0 && n2 > 0.0) H += lines2[i].direction() * lines1[i].direction().transpose() / (n1 * n2);
    }
    if (H.allFinite() && H.norm() > 0.0) starts.push_back(ProjectToSO3(H));
  }
  // The fixed sets are prefix-stable (set k does not depend on how many follow): built once for up to
  // kCachedStartSets sets (regenerating them took ~3% of RANSAC time), fresh beyond that.
  static const std::vector<Eigen::Matrix3d> cached = internal::GeneralizedRelativePose6ptStarts(kCachedStartSets);
  if (options.num_start_sets <= kCachedStartSets) {
    starts.insert(starts.end(), cached.begin(), cached.begin() + 24 * options.num_start_sets);
  } else {
    for (const Eigen::Matrix3d& r : internal::GeneralizedRelativePose6ptStarts(options.num_start_sets)) {
      starts.push_back(r);
    }
  }
  return SolveValidated(options, lines1, lines2, starts, solutions);
}

Status GeneralizedRelativePose6ptFromStarts(const GeneralizedRelativePose6ptOptions& options,
                                            const std::vector<PluckerLine>& lines1,
                                            const std::vector<PluckerLine>& lines2,
                                            const std::vector<Eigen::Matrix3d>& starts,
                                            std::vector<Rigid3d>* solutions) {
  solutions->clear();
  // Only the descent's options apply here (the start-set fields are ignored).
  GeneralizedRelativePose6ptOptions descent = options;
  descent.num_start_sets = 1;
  std::string error;
  if (!descent.IsValid(&error)) return Status(StatusCode::kInvalidArgument, "invalid options: " + error);
  if (starts.empty()) return Status(StatusCode::kInvalidArgument, "no start rotation given");
  for (size_t k = 0; k < starts.size(); ++k) {
    const Eigen::Matrix3d& r = starts[k];
    if (!r.allFinite() || !((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() <= kStartRotationTol) ||
        !(r.determinant() > 0.0)) {
      return Status(StatusCode::kInvalidArgument, "start " + std::to_string(k) + " is not a rotation matrix");
    }
  }
  return SolveValidated(descent, lines1, lines2, starts, solutions);
}

}  // namespace ncsfm
