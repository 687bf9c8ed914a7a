#include "ncsfm/pose/pose_from_xslit_essential.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/QR>

#include "ncsfm/geometry/skew.h"
#include "ncsfm/solvers/essential_xslit_13pt.h"
#include "ncsfm/solvers/essential_xslit_infinite_10pt.h"
#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace {

// Small dynamic sizes with fixed upper bounds (no heap): theta (<= 14 entries), parameters (<= 4), linear
// coefficients (<= 8); the basis (<= 14 x 8) and the Jacobian (<= 14 x 5).
using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 14, 1>;
using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 14, 8>;

// ---------------------------------------------------------------------------------------------------
// The two models theta(e, r; p): linear in the blocks (e, r), affine in each parameter p_j.
//   finite-finite:   p = (W1, Y1, W2, Y2), 14 unknowns;
//   finite-infinite: p = (W1, W2), 11 unknowns.

using ThetaFunction = Vector (*)(const Eigen::Matrix3d& e, const Eigen::Matrix3d& r, const Vector& p);

Vector ThetaFiniteFinite(const Eigen::Matrix3d& e, const Eigen::Matrix3d& r, const Vector& p) {
  XSlitFiniteFiniteParameters params;
  params.w1 = p(0);
  params.y1 = p(1);
  params.w2 = p(2);
  params.y2 = p(3);
  return XSlitFiniteFiniteUnknownsFromMatrix(XSlitFiniteFiniteEssentialFromBlocks(e, r, params));
}

Vector ThetaFiniteInfinite(const Eigen::Matrix3d& e, const Eigen::Matrix3d& r, const Vector& p) {
  XSlitFiniteInfiniteParameters params;
  params.w1 = p(0);
  params.w2 = p(1);
  return XSlitFiniteInfiniteUnknownsFromBlocks(e, r, params);
}

struct Model {
  ThetaFunction theta;
  int num_parameters;
  // Whether theta(e, r; p) is jointly affine in p with no p-dependence of the e-block (finite-finite);
  // then lambda p enters the prediction linearly, like lambda and lambda t.
  bool parameters_enter_linearly;
};

// One hypothesis: theta_hat ~ lambda theta(-[t]x R, R; p).
struct State {
  double lambda = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Vector parameters;
};

double Residual(const Model& model, const Vector& theta_hat, const State& s) {
  return (s.lambda * model.theta(-Skew(s.translation) * s.rotation, s.rotation, s.parameters) - theta_hat).norm();
}

// Least squares y ~ B c on a basis of full column rank by modified Gram-Schmidt: B = Q R, the residual of y
// projected out one column at a time (Björck: backward stable, as Householder QR). Several times faster than
// Eigen's Householder QR at these sizes (11-14 x 4-8 with dynamic shape), which took most of the pose
// extraction's time. A basis that is numerically rank-deficient falls back to Householder QR.
class BasisQr {
 public:
  explicit BasisQr(const Matrix& b) : q_(b), r_(Matrix::Zero(b.cols(), b.cols())) {
    constexpr double kRankTolerance = 1e-12;
    double max_norm = 0.0;
    for (int k = 0; k < b.cols(); ++k) max_norm = std::max(max_norm, b.col(k).norm());
    for (int k = 0; k < q_.cols() && full_rank_; ++k) {
      const double norm = q_.col(k).norm();
      if (!(norm > kRankTolerance * max_norm)) {
        full_rank_ = false;
        break;
      }
      r_(k, k) = norm;
      q_.col(k) /= norm;
      for (int j = k + 1; j < q_.cols(); ++j) {
        r_(k, j) = q_.col(k).dot(q_.col(j));
        q_.col(j) -= r_(k, j) * q_.col(k);
      }
    }
    if (!full_rank_) {
      b_ = b;
      householder_ = b.householderQr();
    }
  }

  // The coefficients c of the best fit B c to y and the residual y - B c.
  Vector Solve(const Vector& y, Vector* residual) const {
    if (!full_rank_) {
      const Vector c = householder_.solve(y);
      *residual = y - b_ * c;
      return c;
    }
    Vector z(q_.cols());
    *residual = y;
    for (int k = 0; k < q_.cols(); ++k) {
      z(k) = q_.col(k).dot(*residual);
      *residual -= z(k) * q_.col(k);
    }
    return r_.topLeftCorner(q_.cols(), q_.cols()).triangularView<Eigen::Upper>().solve(z);
  }

  // v - B B^+ v.
  Vector ProjectOut(const Vector& v) const {
    Vector residual;
    Solve(v, &residual);
    return residual;
  }

 private:
  Matrix q_;
  Matrix r_;
  bool full_rank_ = true;
  Matrix b_;  // the basis and its Householder QR, kept for a rank-deficient basis only
  Eigen::HouseholderQR<Matrix> householder_;
};

// Variable projection. For a fixed rotation R (and fixed p where p is nonlinear) the prediction is linear:
//   lambda theta(-[t]x R, R; p) = B(R, p) c,   c = (lambda, lambda t [, lambda p]),
// with columns theta(0, R; p0), theta(-[e_k]x R, 0; p0) [, theta(0, R; e_j) - theta(0, R; 0)], p0 = p or 0.
// B is linear in R, so B(R [e_k]x, p) is its exact derivative along R exp(omega), and affine in each
// nonlinear p_j, so a unit difference is its derivative in p_j.
class Projection {
 public:
  Projection(const Model& model, const Vector& theta_hat, bool free_parameters)
      : model_(model),
        theta_hat_(theta_hat),
        linear_p_(free_parameters && model.parameters_enter_linearly),
        num_nonlinear_p_(free_parameters && !model.parameters_enter_linearly ? model.num_parameters : 0) {}

  int num_nonlinear() const { return 3 + num_nonlinear_p_; }
  int num_nonlinear_parameters() const { return num_nonlinear_p_; }

  Matrix Basis(const Eigen::Matrix3d& r, const Vector& p) const {
    const Eigen::Matrix3d zero = Eigen::Matrix3d::Zero();
    const Vector p0 = linear_p_ ? Vector::Zero(p.size()) : p;
    const int num_linear_p = linear_p_ ? model_.num_parameters : 0;
    Matrix b(theta_hat_.size(), 4 + num_linear_p);
    b.col(0) = model_.theta(zero, r, p0);
    for (int k = 0; k < 3; ++k) b.col(1 + k) = model_.theta(-Skew(Eigen::Vector3d::Unit(k)) * r, zero, p0);
    for (int j = 0; j < num_linear_p; ++j) {
      Vector pj = p0;
      pj(j) += 1.0;
      b.col(4 + j) = model_.theta(zero, r, pj) - b.col(0);
    }
    return b;
  }

  // The best linear coefficients and the residual theta_hat - B c at (R, p).
  Vector Solve(const Matrix& b, Vector* residual) const { return BasisQr(b).Solve(theta_hat_, residual); }

  // The full state from R, p and the linear coefficients.
  State ToState(const Eigen::Matrix3d& r, const Vector& p, const Vector& c) const {
    State s;
    s.rotation = r;
    s.lambda = c(0);
    s.translation = c.segment<3>(1) / c(0);
    s.parameters = linear_p_ ? Vector(c.tail(model_.num_parameters) / c(0)) : p;
    return s;
  }

  const Vector& theta_hat() const { return theta_hat_; }

 private:
  const Model& model_;
  const Vector& theta_hat_;
  const bool linear_p_;
  const int num_nonlinear_p_;
};

// The state with the best linear coefficients for R and p (no iteration).
State ProjectState(const Projection& projection, const Eigen::Matrix3d& r, const Vector& p) {
  Vector residual;
  const Vector c = projection.Solve(projection.Basis(r, p), &residual);
  return projection.ToState(r, p, c);
}

// Levenberg-Marquardt on the projected residual over (omega [, nonlinear p]), R <- R exp([omega]x), with
// Kaufman's Jacobian -P_perp (dB c) and Nielsen's damping update. Stops when a step no longer lowers the
// cost by a relative kMinRelativeDecrease (a stalled start) or is negligible.
State Refine(const Projection& projection, const Eigen::Matrix3d& r0, const Vector& p0,
             int max_iterations) {
  constexpr double kInitialDamping = 1e-4;
  constexpr double kMaxDamping = 1e12;
  constexpr double kMinStep = 1e-15;
  constexpr double kMinRelativeDecrease = 1e-9;
  const int n = projection.num_nonlinear();
  const int num_p = projection.num_nonlinear_parameters();
  Eigen::Matrix3d r = r0;
  Vector p = p0;
  Matrix b = projection.Basis(r, p);
  Vector residual;
  Vector c = projection.Solve(b, &residual);
  double cost = residual.squaredNorm();
  double damping = kInitialDamping, growth = 2.0;
  for (int iteration = 0; iteration < max_iterations && cost > 0.0; ++iteration) {
    const BasisQr qr(b);
    auto project_out = [&](const Vector& v) -> Vector { return qr.ProjectOut(v); };
    Matrix jacobian(residual.size(), n);
    for (int k = 0; k < 3; ++k) {
      jacobian.col(k) = -project_out(projection.Basis(r * Skew(Eigen::Vector3d::Unit(k)), p) * c);
    }
    for (int j = 0; j < num_p; ++j) {
      Vector pj = p;
      pj(j) += 1.0;
      jacobian.col(3 + j) = -project_out((projection.Basis(r, pj) - b) * c);
    }
    const Matrix jtj = jacobian.transpose() * jacobian;
    const Vector jtr = jacobian.transpose() * residual;
    bool accepted = false, done = false;
    while (damping < kMaxDamping) {
      Matrix a = jtj;
      a.diagonal() += damping * (jtj.diagonal().array() + 1e-12).matrix();
      const Vector step = -a.ldlt().solve(jtr);
      if (!step.allFinite()) break;
      const Eigen::Vector3d omega = step.head<3>();
      Eigen::Matrix3d r_next = r;
      if (omega.norm() > 0.0) r_next = r * Eigen::AngleAxisd(omega.norm(), omega.normalized()).toRotationMatrix();
      Vector p_next = p;
      if (num_p > 0) p_next += step.tail(num_p);
      const Matrix b_next = projection.Basis(r_next, p_next);
      Vector residual_next;
      const Vector c_next = projection.Solve(b_next, &residual_next);
      const double cost_next = residual_next.squaredNorm();
      const double predicted = cost - (residual + jacobian * step).squaredNorm();
      if (cost_next < cost && predicted > 0.0) {
        const double rho = (cost - cost_next) / predicted;
        done = step.norm() <= kMinStep * (1.0 + p.norm()) || cost - cost_next <= kMinRelativeDecrease * cost;
        r = r_next;
        p = p_next;
        b = b_next;
        c = c_next;
        residual = residual_next;
        cost = cost_next;
        damping *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
        growth = 2.0;
        accepted = true;
        break;
      }
      damping *= growth;
      growth *= 2.0;
    }
    if (!accepted || done) break;
  }
  return projection.ToState(Eigen::Quaterniond(r).normalized().toRotationMatrix(), p, c);
}

// A rotation with R e_k = column (unit) and e_k^T R as close to `row` as a rotation about e_k allows:
// R = Q1 Rot_k(phi), Q1 the minimal rotation taking e_k to column, phi from the angles of Q1^T e_k and
// `row` in the plane (e_{k+1}, e_{k+2}) (MATH.md §4 xff with k = y; xfi with k = x). `ill_posed` is set
// when the row's or Q1^T e_k's part in that plane is short, so that phi is poorly determined.
Eigen::Matrix3d RotationFromColumnAndRow(int k, const Eigen::Vector3d& column, const Eigen::Vector3d& row,
                                         double phi_offset, bool* ill_posed) {
  constexpr double kShortPlanarPart = 0.3;
  const Eigen::Vector3d ek = Eigen::Vector3d::Unit(k);
  const Eigen::Matrix3d q1 = Eigen::Quaterniond::FromTwoVectors(ek, column).toRotationMatrix();
  const Eigen::Vector3d w = q1.transpose() * ek;
  const int i = (k + 1) % 3, j = (k + 2) % 3;
  const double phi = std::atan2(w(j), w(i)) - std::atan2(row(j), row(i)) + phi_offset;
  if (ill_posed) {
    *ill_posed = std::hypot(w(i), w(j)) < kShortPlanarPart || std::hypot(row(i), row(j)) < kShortPlanarPart;
  }
  return q1 * Eigen::AngleAxisd(phi, ek).toRotationMatrix();
}

constexpr std::array<double, 3> kExtraPhiOffsets = {M_PI / 2, M_PI, -M_PI / 2};

// ---------------------------------------------------------------------------------------------------
// Finite-finite (MATH.md §4 xff).

// A starting point for the refinement: the rotation and the parameters that are not solved linearly.
struct Start {
  Eigen::Matrix3d rotation;
  Vector parameters;
};

std::vector<Start> StartsFiniteFinite(const Vector& theta_hat, const Vector& parameters) {
  const Eigen::Matrix4d e = XSlitFiniteFiniteMatrixFromUnknowns(theta_hat);
  const Eigen::Vector3d column = e.block<3, 1>(0, 3);  // lambda R(:,2)
  const Eigen::Vector3d row = e.block<1, 3>(3, 0).transpose();  // lambda R(2,:)
  const double lambda_abs = std::sqrt(0.5 * (column.squaredNorm() + row.squaredNorm()));
  std::vector<Start> starts;
  if (!(lambda_abs > 0.0)) return starts;
  for (double sign : {1.0, -1.0}) {
    const double lambda = sign * lambda_abs;
    bool ill_posed = false;
    for (int attempt = 0; attempt <= static_cast<int>(kExtraPhiOffsets.size()); ++attempt) {
      if (attempt > 0 && !ill_posed) break;
      const double offset = attempt == 0 ? 0.0 : kExtraPhiOffsets[attempt - 1];
      starts.push_back({RotationFromColumnAndRow(1, (column / lambda).normalized(), row / lambda, offset,
                                                 attempt == 0 ? &ill_posed : nullptr),
                        parameters});
    }
  }
  return starts;
}

// ---------------------------------------------------------------------------------------------------
// Finite-infinite (MATH.md §4 xfi). theta: 4 = lambda R11, 5 = lambda R12, 9 = lambda R21,
// 8 = lambda (R12 + W1 R13), 10 = lambda (R22 + W1 R23), 6 = lambda (R21 + W2 R31), 7 = lambda (R22 + W2 R32).

// W1, W2 by least squares from the entries that do not involve t, given lambda and R.
Vector FitPushbroomParameters(const Vector& theta_hat, double lambda, const Eigen::Matrix3d& r) {
  const Eigen::Vector2d a1(r(0, 2), r(1, 2)), b1(theta_hat(8) / lambda - r(0, 1), theta_hat(10) / lambda - r(1, 1));
  const Eigen::Vector2d a2(r(2, 0), r(2, 1)), b2(theta_hat(6) / lambda - r(1, 0), theta_hat(7) / lambda - r(1, 1));
  Vector w = Vector::Zero(2);
  if (a1.squaredNorm() > 0.0) w(0) = a1.dot(b1) / a1.squaredNorm();
  if (a2.squaredNorm() > 0.0) w(1) = a2.dot(b2) / a2.squaredNorm();
  return w;
}

// R from lambda R11, lambda R12, lambda R21 at a given lambda, with the signs of R13 and R31.
Eigen::Matrix3d RotationFromFirstRowAndColumn(const Vector& theta_hat, double lambda, double sign13,
                                              double sign31, bool* ill_posed) {
  const double r11 = theta_hat(4) / lambda, r12 = theta_hat(5) / lambda, r21 = theta_hat(9) / lambda;
  const Eigen::Vector3d row(r11, r12, sign13 * std::sqrt(std::max(0.0, 1.0 - r11 * r11 - r12 * r12)));
  const Eigen::Vector3d column(r11, r21, sign31 * std::sqrt(std::max(0.0, 1.0 - r11 * r11 - r21 * r21)));
  return RotationFromColumnAndRow(0, column.normalized(), row, 0.0, ill_posed);
}

std::vector<Start> StartsFiniteInfinite(const Projection& projection, const Vector& parameters,
                                        bool free_parameters) {
  // W unknown: 2 sign branches, scanned finely with several minima each (its valleys are narrower);
  // W known: 8 branches. (Tuned on 4000 noiseless scenes per mode, including W = 0.)
  const int num_samples = free_parameters ? 128 : 64;
  const int minima_per_branch = free_parameters ? 4 : 2;
  constexpr int kPhiSteps = 8;
  constexpr double kMinDirectW = 0.05;  // MATH.md §4: divide by W only when it is not small
  const Vector& theta_hat = projection.theta_hat();
  std::vector<Start> starts;

  // |lambda| >= m: row 1 and column 1 of R are unit. |lambda| <= u: ||P R U1||_F >= 1 for orthonormal
  // rows R(1:2,:) and U1 = [e1, e2 + W1 e3] (and likewise for U2^T R P^T).
  const double m = std::max(std::hypot(theta_hat(4), theta_hat(5)), std::hypot(theta_hat(4), theta_hat(9)));
  const double norm_b21 = std::sqrt(theta_hat(4) * theta_hat(4) + theta_hat(8) * theta_hat(8) +
                                    theta_hat(9) * theta_hat(9) + theta_hat(10) * theta_hat(10));
  const double norm_b12 = std::sqrt(theta_hat(4) * theta_hat(4) + theta_hat(5) * theta_hat(5) +
                                    theta_hat(6) * theta_hat(6) + theta_hat(7) * theta_hat(7));
  const double u = std::max(std::min(norm_b21, norm_b12), m);
  if (!(u > 0.0)) return starts;
  // lambda = m / sin(beta), beta in [asin(m / u), pi / 2]: dense near |lambda| = m, where R13 or R31
  // change fastest. If m vanishes (R11 = R12 = R21 = 0), scan lambda linearly up to u instead.
  const bool by_angle = m > 1e-12 * u;
  const double beta_min = by_angle ? std::asin(std::min(1.0, m / u)) : 0.0;

  // With W unknown, (lambda, s13, s31) ~ (-lambda, s13, -s31) ~ (-lambda, -s13, s31) (flips of W1, W2,
  // MATH.md §5), so lambda > 0 and s13 = +1 cover every orbit.
  std::vector<std::array<double, 3>> branches;
  for (double ls : {1.0, -1.0}) {
    for (double s13 : {1.0, -1.0}) {
      for (double s31 : {1.0, -1.0}) {
        if (free_parameters && (ls < 0 || s13 < 0)) continue;
        branches.push_back({ls, s13, s31});
      }
    }
  }
  for (const auto& branch : branches) {
    std::vector<Start> samples;
    std::vector<double> cost;
    for (int k = 0; k < num_samples; ++k) {
      const double f = (k + 0.5) / num_samples;
      const double lambda =
          branch[0] * (by_angle ? m / std::sin(beta_min + f * (M_PI / 2 - beta_min)) : f * u);
      bool ill_posed = false;
      const Eigen::Matrix3d r0 = RotationFromFirstRowAndColumn(theta_hat, lambda, branch[1], branch[2], &ill_posed);
      // R11 ~ +-1 leaves the angle about e1 to the other entries: try it in steps of pi/4.
      Start best{r0, parameters};
      double best_cost = std::numeric_limits<double>::infinity();
      for (int step = 0; step < (ill_posed ? kPhiSteps : 1); ++step) {
        const Eigen::Matrix3d r =
            r0 * Eigen::AngleAxisd(step * 2.0 * M_PI / kPhiSteps, Eigen::Vector3d::UnitX()).toRotationMatrix();
        const Vector p = free_parameters ? FitPushbroomParameters(theta_hat, lambda, r) : parameters;
        Vector residual;
        projection.Solve(projection.Basis(r, p), &residual);
        if (residual.norm() < best_cost) {
          best_cost = residual.norm();
          best = {r, p};
        }
      }
      samples.push_back(best);
      cost.push_back(best_cost);
    }
    // The best local minima of the scan.
    std::vector<int> minima;
    for (int k = 0; k < num_samples; ++k) {
      const bool left = k == 0 || cost[k] <= cost[k - 1];
      const bool right = k == num_samples - 1 || cost[k] <= cost[k + 1];
      if (left && right && std::isfinite(cost[k])) minima.push_back(k);
    }
    std::sort(minima.begin(), minima.end(), [&](int a, int b) { return cost[a] < cost[b]; });
    for (int i = 0; i < std::min<int>(minima_per_branch, minima.size()); ++i) starts.push_back(samples[minima[i]]);
  }

  // MATH.md's direct start: row 1 and column 1 of lambda R, when both W are known and not small.
  if (!free_parameters && std::abs(parameters(0)) > kMinDirectW && std::abs(parameters(1)) > kMinDirectW) {
    const Eigen::Vector3d row(theta_hat(4), theta_hat(5), (theta_hat(8) - theta_hat(5)) / parameters(0));
    const Eigen::Vector3d column(theta_hat(4), theta_hat(9), (theta_hat(6) - theta_hat(9)) / parameters(1));
    const double lambda_abs = 0.5 * (row.norm() + column.norm());
    for (double sign : {1.0, -1.0}) {
      const double lambda = sign * lambda_abs;
      starts.push_back(
          {RotationFromColumnAndRow(0, (column / lambda).normalized(), row / lambda, 0.0, nullptr), parameters});
    }
  }
  return starts;
}

// Rotation of a view's frame by pi about its finite slit (z): W_i -> -W_i, reduced rays -> -rays,
// E -> -E (MATH.md §5). view = 1: P -> P Rz; view = 2: P -> Rz P.
State FlipView(const State& s, int view) {
  const Eigen::Matrix3d rz = Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();
  State f = s;
  f.lambda = -s.lambda;
  if (view == 1) {
    f.rotation = s.rotation * rz;
    f.parameters(0) = -s.parameters(0);
  } else {
    f.rotation = rz * s.rotation;
    f.translation = rz * s.translation;
    f.parameters(1) = -s.parameters(1);
  }
  return f;
}

// ---------------------------------------------------------------------------------------------------

bool SameCandidate(const State& a, const State& b) {
  constexpr double kTolerance = 1e-6;
  return RotationAngleBetween(a.rotation, b.rotation) < kTolerance &&
         (a.translation - b.translation).norm() <= kTolerance * (1.0 + a.translation.norm()) &&
         (a.parameters - b.parameters).norm() <= kTolerance * (1.0 + a.parameters.norm());
}

// Reports a failure and returns the candidate count 0.
int Fail(Status* status, StatusCode code, const std::string& message) {
  if (status) *status = Status(code, "PoseFromXSlitEssential: " + message);
  return 0;
}

}  // namespace

bool PoseFromXSlitEssentialOptions::IsValid(std::string* error) const {
  for (size_t k = 0; k < start_rotations.size(); ++k) {
    const Eigen::Matrix3d& r = start_rotations[k];
    if (!r.allFinite() || !((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() <= 1e-6) ||
        !(r.determinant() > 0.0)) {
      if (error) *error = "start_rotations[" + std::to_string(k) + "] is not a rotation matrix";
      return false;
    }
  }
  if (max_iterations < 0) {
    if (error) *error = "max_iterations must be >= 0, got " + std::to_string(max_iterations);
    return false;
  }
  if (!(pushbroom_tolerance >= 0.0)) {
    if (error) *error = "pushbroom_tolerance must be >= 0";
    return false;
  }
  return true;
}

int PoseFromXSlitEssential(const ReducedEssential& essential, const PoseFromXSlitEssentialOptions& options,
                           std::vector<RelativePoseCandidate>* candidates, Status* status) {
  candidates->clear();
  if (status) *status = Status::Ok();
  std::string error;
  if (!options.IsValid(&error)) return Fail(status, StatusCode::kInvalidArgument, "invalid options: " + error);
  const bool finite_finite = essential.camera_class == CameraClass::kXSlitFiniteFinite;
  if (!finite_finite && essential.camera_class != CameraClass::kXSlitFiniteInfinite) {
    return Fail(status, StatusCode::kInvalidArgument,
                std::string("not an x-slit essential matrix: ") + CameraClassName(essential.camera_class));
  }
  if (essential.matrix.rows() != 4 || essential.matrix.cols() != 4 || !essential.matrix.allFinite()) {
    return Fail(status, StatusCode::kInvalidArgument, "the matrix must be 4x4 and finite");
  }
  const bool free_parameters = options.estimate_parameters;
  const Model model = finite_finite ? Model{&ThetaFiniteFinite, 4, true} : Model{&ThetaFiniteInfinite, 2, false};
  Vector parameters = Vector::Zero(model.num_parameters);
  if (!free_parameters) {
    if (finite_finite) {
      parameters << essential.w1, essential.y1, essential.w2, essential.y2;
    } else {
      parameters << essential.w1, essential.w2;
    }
    if (!parameters.allFinite()) {
      return Fail(status, StatusCode::kInvalidArgument,
                  "calibrated W (Y) requested but the essential matrix holds none (estimate_parameters?)");
    }
  }
  const Eigen::Matrix4d e = essential.matrix;
  Vector theta_hat = finite_finite ? Vector(XSlitFiniteFiniteUnknownsFromMatrix(e))
                                   : Vector(XSlitFiniteInfiniteUnknownsFromMatrix(e));
  if (!(theta_hat.norm() > 0.0)) return Fail(status, StatusCode::kInvalidArgument, "the matrix is zero");
  theta_hat.normalize();

  const Projection projection(model, theta_hat, free_parameters);
  std::vector<State> states;
  if (finite_finite) {
    std::vector<Start> starts;
    if (!options.start_rotations.empty()) {
      for (const Eigen::Matrix3d& r : options.start_rotations) starts.push_back({r, parameters});
    } else {
      starts = StartsFiniteFinite(theta_hat, parameters);
    }
    for (const Start& start : starts) {
      states.push_back(options.refine ? Refine(projection, start.rotation, start.parameters, options.max_iterations)
                                      : ProjectState(projection, start.rotation, start.parameters));
    }
  } else {
    std::vector<Start> starts;
    if (!free_parameters && !options.start_rotations.empty()) {
      for (const Eigen::Matrix3d& r : options.start_rotations) starts.push_back({r, parameters});
    } else {
      starts = StartsFiniteInfinite(projection, parameters, free_parameters);
    }
    for (const Start& start : starts) {
      State s = Refine(projection, start.rotation, start.parameters, options.max_iterations);
      // Convention for unknown W: W_i >= 0 (the sign is not observable).
      if (free_parameters && s.parameters(0) < 0.0) s = FlipView(s, 1);
      if (free_parameters && s.parameters(1) < 0.0) s = FlipView(s, 2);
      states.push_back(s);
    }
    // Perpendicular pushbroom: the exact twins (keeping W_i = 0 as given or recovered).
    const size_t num_found = states.size();
    for (size_t i = 0; i < num_found; ++i) {
      const bool zero1 = std::abs(states[i].parameters(0)) <= options.pushbroom_tolerance;
      const bool zero2 = std::abs(states[i].parameters(1)) <= options.pushbroom_tolerance;
      std::vector<State> twins;
      if (zero1) twins.push_back(FlipView(states[i], 1));
      if (zero2) twins.push_back(FlipView(states[i], 2));
      if (zero1 && zero2) twins.push_back(FlipView(FlipView(states[i], 1), 2));
      for (State& twin : twins) {
        twin.parameters = states[i].parameters;
        states.push_back(twin);
      }
    }
  }
  if (states.empty()) return Fail(status, StatusCode::kNoSolution, "the rotation blocks of the matrix vanish");

  // Distinct candidates, best first.
  std::vector<std::pair<double, State>> scored;
  for (const State& s : states) {
    if (!s.rotation.allFinite() || !s.translation.allFinite() || !s.parameters.allFinite()) continue;
    scored.emplace_back(Residual(model, theta_hat, s), s);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t i = 0; i < scored.size(); ++i) {
    const State& s = scored[i].second;
    bool duplicate = false;
    for (size_t j = 0; j < i && !duplicate; ++j) duplicate = SameCandidate(scored[j].second, s);
    if (duplicate) continue;
    RelativePoseCandidate c;
    c.cam2_from_cam1 = Rigid3d(s.rotation, s.translation);
    c.algebraic_residual = scored[i].first;
    if (finite_finite) {
      c.w1 = s.parameters(0);
      c.y1 = s.parameters(1);
      c.w2 = s.parameters(2);
      c.y2 = s.parameters(3);
    } else {
      c.w1 = s.parameters(0);
      c.w2 = s.parameters(1);
      if (std::abs(c.w1) <= options.pushbroom_tolerance || std::abs(c.w2) <= options.pushbroom_tolerance) {
        c.unobservable |= kRotationTwofold;
      }
    }
    candidates->push_back(c);
  }
  if (candidates->empty()) return Fail(status, StatusCode::kNoSolution, "no finite candidate");
  return static_cast<int>(candidates->size());
}

}  // namespace ncsfm
