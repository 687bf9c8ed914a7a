#include "ncsfm/classify/classify_rays.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "ncsfm/classify/transversal_lines.h"
#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace {

using internal::PencilType;

// Spread below this fraction of the rays' distance from the origin is round-off: the rays meet in a point.
constexpr double kRoundoff = 1e-9;
// |a.b| / (|a| |b|) accepted as a line; the moment is then projected onto a.b = 0.
constexpr double kPluckerTolerance = 1e-6;
// |b| (of a line scaled to largest coordinate 1) up to which the Plücker constraint is not tested.
constexpr double kMinTestedMoment = 1e-290;
// |a| / |b| below this is not a ray but (numerically) a line at infinity.
constexpr double kMinDirectionRatio = 1e-12;
// Eigenvalues of the closest-point system below this fraction of N: all rays are parallel in that
// direction, so the point is free along it.
constexpr double kParallelEigenvalue = 1e-10;
// A singular value (RMS per ray) up to this multiple of the tolerance proposes a null direction. The fit
// decides in the end; the slack covers the unit-norm row weighting, which is not the fit's metric.
constexpr double kNullSpaceSlack = 3.0;
// Safety factor on the perturbation bound of the Klein form on a 2-D null space, and its round-off floor.
constexpr double kPencilSlack = 1.0;
constexpr double kPencilRoundoff = 1e-12;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string Format(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

// Rays with unit direction d and moment m = d x p (Sturm's convention).
struct UnitRays {
  std::vector<Eigen::Vector3d> d, m;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> scatter;  // of sum d d^T, eigenvalues ascending
  int size() const { return static_cast<int>(d.size()); }
};

// The point minimising sum_i dist(x, ray_i)^2 = sum_i |d_i x x - m_i|^2, from the normal equations
// (N I - sum d d^T) x = sum_i p_i with p_i = m_i x d_i. Their eigenvectors are those of the scatter;
// in directions along which all rays are parallel the point is free and taken from `fallback`.
Eigen::Vector3d ClosestPointToRays(const UnitRays& rays, const Eigen::Vector3d& fallback) {
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  for (int i = 0; i < rays.size(); ++i) rhs += rays.m[i].cross(rays.d[i]);
  const double n = rays.size();
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d e = rays.scatter.eigenvectors().col(j);
    const double lambda = n - rays.scatter.eigenvalues()(j);
    x += e * (lambda > kParallelEigenvalue * n ? e.dot(rhs) / lambda : e.dot(fallback));
  }
  return x;
}

double RmsDistanceToPoint(const UnitRays& rays, const Eigen::Vector3d& x) {
  double sum = 0.0;
  for (int i = 0; i < rays.size(); ++i) sum += (rays.d[i].cross(x) - rays.m[i]).squaredNorm();
  return std::sqrt(sum / rays.size());
}

// Sum over the rays of (L_i^T K X / |X_a|)^2: squared distance times squared sine of the angle to X.
double SumSquaredTransversalResiduals(const UnitRays& rays, const Vector6d& x) {
  const double norm_a = x.head<3>().norm();
  if (norm_a == 0.0) return kInf;
  double sum = 0.0;
  for (int i = 0; i < rays.size(); ++i) {
    const double p = rays.d[i].dot(x.tail<3>()) + rays.m[i].dot(x.head<3>());
    sum += p * p;
  }
  return sum / (norm_a * norm_a);
}

// The same for any line: the formula above for a finite line, and sum_i (d_i . n)^2 / |n|^2 (squared
// sines of the rays' angles from the plane perpendicular to n) for a line (~0, n) taken to be at infinity.
double SumSquaredLineResiduals(const UnitRays& rays, const Vector6d& x, bool at_infinity) {
  if (!at_infinity) return SumSquaredTransversalResiduals(rays, x);
  const Eigen::Vector3d n = x.tail<3>().normalized();
  double sum = 0.0;
  for (const Eigen::Vector3d& d : rays.d) sum += d.dot(n) * d.dot(n);
  return sum;
}

// sum_i (d_i . n)^2 for the normal n of the plane closest to all directions (the smallest scatter
// eigenvector): squared sines of the rays' angles from that plane. Summed directly, not read off the
// eigenvalue, to keep full accuracy.
double SumSquaredInfiniteAxisResiduals(const UnitRays& rays) {
  const Eigen::Vector3d n = rays.scatter.eigenvectors().col(0);
  double sum = 0.0;
  for (const Eigen::Vector3d& d : rays.d) sum += d.dot(n) * d.dot(n);
  return sum;
}

// The common direction closest to all rays (the largest scatter eigenvector, oriented along the rays)
// and sum_i |d_i x direction|^2, the squared sines of the rays' angles from it.
double SumSquaredDirectionResiduals(const UnitRays& rays, Eigen::Vector3d* direction) {
  Eigen::Vector3d dir = rays.scatter.eigenvectors().col(2);
  double along = 0.0, sum = 0.0;
  for (const Eigen::Vector3d& d : rays.d) {
    along += d.dot(dir);
    sum += d.cross(dir).squaredNorm();
  }
  if (direction != nullptr) *direction = along < 0.0 ? Eigen::Vector3d(-dir) : dir;
  return sum;
}

// Everything the class hypotheses need, in the conditioned frame x_c = (x_local - centre) / scale.
class Classifier {
 public:
  Classifier(UnitRays rays, const Eigen::Vector3d& centre, double scale, const Matrix6d& r_factor,
             const Matrix6d& null_basis, double tolerance, RayClassification* result)
      : rays_(std::move(rays)),
        centre_(centre),
        scale_(scale),
        r_factor_(r_factor),
        null_basis_(null_basis),
        tolerance_(tolerance),
        pencil_tolerance_(PencilTolerance(result->singular_values)),
        result_(result) {}

  // Round-off and noise level of the Klein form on the 2-D null space: its basis is known up to an
  // angle of about sv1 / (sv2 - sv1) (Wedin's bound), and the form moves by at most twice that.
  static double PencilTolerance(const Vector6d& sv) {
    const double gap = sv(2) - sv(1);
    return gap > 0.0 ? kPencilSlack * 2.0 * sv(1) / gap + kPencilRoundoff : kInf;
  }
  double pencil_tolerance() const { return pencil_tolerance_; }

  Vector6d NullVector(int j) const { return null_basis_.col(j); }

  // Degenerate sets that have a null space of dimension >= 3. Returns OK if none applies.
  Status CheckDegenerate();
  bool TryCentral();
  bool TryXSlit(const Vector6d& line1, const Vector6d& line2);
  // Whether the rays meet both lines within tolerance (no refinement).
  bool MeetBoth(const Vector6d& line1, const Vector6d& line2) const;
  bool TryAxial(const Vector6d& x0, int null_space_dimension, const std::string& how);

 private:
  double RmsOver(double sum) const { return std::sqrt(sum / rays_.size()); }
  void Record(CameraClass c, double residual) {
    double& r = result_->class_residuals[static_cast<int>(c)];
    if (std::isnan(r) || residual < r) r = residual;
  }
  bool AtInfinity(const Vector6d& x) const { return x.head<3>().norm() <= tolerance_ * x.tail<3>().norm(); }
  // Geometry back in the local frame.
  Eigen::Vector3d LocalPoint(const Eigen::Vector3d& x) const { return scale_ * x + centre_; }
  PluckerLine LocalLine(const Vector6d& x) const {
    const Eigen::Vector3d a = x.head<3>();
    return PluckerLine(a, scale_ * x.tail<3>() + a.cross(centre_));
  }
  Eigen::Vector3d InfiniteAxisNormal() const { return rays_.scatter.eigenvectors().col(0); }
  bool Accept(const CanonicalFrame& frame, double residual, int null_space_dimension, const std::string& how) {
    result_->camera_class = frame.camera_class;
    result_->frame = frame;
    result_->fit_residual = residual;
    result_->null_space_dimension = null_space_dimension;
    result_->description = how + "; fit residual " + Format(residual);
    return true;
  }

  UnitRays rays_;  // conditioned
  Eigen::Vector3d centre_;
  double scale_;
  Matrix6d r_factor_;
  Matrix6d null_basis_;  // right singular vectors, ascending singular values
  double tolerance_;
  double pencil_tolerance_;
  RayClassification* result_;
};

Status Classifier::CheckDegenerate() {
  const int n = rays_.size();
  const double point = RmsDistanceToPoint(rays_, ClosestPointToRays(rays_, Eigen::Vector3d::Zero()));
  const double parallel = RmsOver(SumSquaredDirectionResiduals(rays_, nullptr));
  if (point <= tolerance_ && parallel <= tolerance_) {
    return Status(StatusCode::kDegenerate,
                  "all " + std::to_string(n) +
                      " rays are one line (within tolerance): every line meeting it meets them all (5-D null "
                      "space), so they define no centre, axis or slit");
  }
  // Plane n.x = e closest to all rays: each ray contributes its direction's and its closest point's
  // offsets from the plane.
  std::vector<Eigen::Vector3d> p(n);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) mean += (p[i] = rays_.m[i].cross(rays_.d[i]));
  mean /= n;
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) scatter += rays_.d[i] * rays_.d[i].transpose() + (p[i] - mean) * (p[i] - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> plane(scatter, Eigen::EigenvaluesOnly);
  const double coplanar = RmsOver(std::max(0.0, plane.eigenvalues()(0)));
  if (coplanar > tolerance_) return Status::Ok();
  std::string message = "all rays lie in one plane (within tolerance, RMS " + Format(coplanar) + ")";
  if (point <= tolerance_) {
    message += " and pass through one point, a planar pencil: the lines through the point and the lines in "
               "the plane meet them all (4-D null space)";
  } else if (parallel <= tolerance_) {
    message += " and are parallel: the lines in the plane and the lines along their direction meet them all "
               "(4-D null space)";
  } else {
    message += ", an EPI-like set: every line of that plane meets all of them (a 3-D null space, like a "
               "central camera's lines through its centre), so there is no centre, axis or slit to fit";
  }
  return Status(StatusCode::kDegenerate, message);
}

bool Classifier::TryCentral() {
  const Eigen::Vector3d point = ClosestPointToRays(rays_, Eigen::Vector3d::Zero());
  const double finite = RmsDistanceToPoint(rays_, point);
  Eigen::Vector3d direction;
  const double infinite = RmsOver(SumSquaredDirectionResiduals(rays_, &direction));
  Record(CameraClass::kCentralFinite, finite);
  Record(CameraClass::kCentralInfinite, infinite);
  CanonicalFrame frame;
  if (finite <= tolerance_ && finite <= infinite && CanonicalFrameCentralFinite(LocalPoint(point), &frame)) {
    return Accept(frame, finite, 3, "3-D null space: the rays pass through one point");
  }
  if (infinite <= tolerance_ && CanonicalFrameCentralInfinite(direction, &frame)) {
    return Accept(frame, infinite, 3, "3-D null space: the rays are parallel (centre at infinity)");
  }
  return false;
}

bool Classifier::TryXSlit(const Vector6d& line1, const Vector6d& line2) {
  Vector6d slits[2] = {line1, line2};
  bool infinite[2];
  double sum = 0.0;
  for (int k = 0; k < 2; ++k) {
    infinite[k] = AtInfinity(slits[k]);
    if (infinite[k]) {
      slits[k] << Eigen::Vector3d::Zero(), InfiniteAxisNormal();
      sum += SumSquaredInfiniteAxisResiduals(rays_);
    } else {
      slits[k] = internal::RefineTransversal(r_factor_, slits[k]);
      sum += SumSquaredTransversalResiduals(rays_, slits[k]);
    }
  }
  if (infinite[0] && infinite[1]) return false;  // two lines at infinity meet: not an x-slit
  const double residual = std::sqrt(sum / (2.0 * rays_.size()));
  const CameraClass c = infinite[0] || infinite[1] ? CameraClass::kXSlitFiniteInfinite : CameraClass::kXSlitFiniteFinite;
  Record(c, residual);
  // The refined slits must stay apart: both may have converged to the same transversal.
  const double skew = std::abs(internal::KleinProduct(slits[0].normalized(), slits[1].normalized()));
  if (residual > tolerance_ || skew <= pencil_tolerance_) return false;
  CanonicalFrame frame;
  if (c == CameraClass::kXSlitFiniteFinite) {
    if (!CanonicalFrameXSlit(LocalLine(slits[0]), LocalLine(slits[1]), &frame)) return false;
    return Accept(frame, residual, 2, "2-D null space meeting the Klein quadric in two finite lines (the slits)");
  }
  const int fin = infinite[0] ? 1 : 0;
  if (!CanonicalFrameXSlitInfinite(LocalLine(slits[fin]), InfiniteAxisNormal(), &frame)) return false;
  return Accept(frame, residual, 2, "2-D null space meeting the Klein quadric in a finite line and a line at infinity");
}

bool Classifier::MeetBoth(const Vector6d& line1, const Vector6d& line2) const {
  const double sum = SumSquaredLineResiduals(rays_, line1, AtInfinity(line1)) +
                     SumSquaredLineResiduals(rays_, line2, AtInfinity(line2));
  return RmsOver(0.5 * sum) <= tolerance_;
}

bool Classifier::TryAxial(const Vector6d& x0, int null_space_dimension, const std::string& how) {
  const Vector6d axis = internal::RefineTransversal(r_factor_, x0);
  const double finite = RmsOver(SumSquaredTransversalResiduals(rays_, axis));
  const double infinite = RmsOver(SumSquaredInfiniteAxisResiduals(rays_));
  Record(CameraClass::kAxialFinite, finite);
  Record(CameraClass::kAxialInfinite, infinite);
  CanonicalFrame frame;
  auto try_finite = [&]() {
    return finite <= tolerance_ && CanonicalFrameAxialFinite(LocalLine(axis), &frame) &&
           Accept(frame, finite, null_space_dimension, how + ": the rays meet one finite line");
  };
  auto try_infinite = [&]() {
    return infinite <= tolerance_ && CanonicalFrameAxialInfinite(InfiniteAxisNormal(), &frame) &&
           Accept(frame, infinite, null_space_dimension, how + ": the rays meet one line at infinity");
  };
  if (AtInfinity(axis)) return try_infinite() || try_finite();
  return try_finite() || try_infinite();
}

Status Fail(const Status& status, RayClassification* result) {
  const int num_rays = result->num_rays;
  const Vector6d sv = result->singular_values;
  const int null_dim = result->null_space_dimension;
  *result = RayClassification();
  result->num_rays = num_rays;
  result->singular_values = sv;
  result->null_space_dimension = null_dim;
  result->description = status.message();
  return status;
}

}  // namespace

bool ClassifyOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!(std::isfinite(tolerance) && tolerance > 0.0 && tolerance < 1.0)) {
    return fail("tolerance must be in (0, 1), got " + Format(tolerance));
  }
  if (!(std::isfinite(length_scale) && length_scale >= 0.0)) {
    return fail("length_scale must be finite and >= 0 (0: the data's spread), got " + Format(length_scale));
  }
  if (min_num_rays < 6) return fail("min_num_rays must be at least 6, got " + std::to_string(min_num_rays));
  return true;
}

RayClassification::RayClassification() { class_residuals.fill(kNaN); }

Status ClassifyRays(const std::vector<PluckerLine>& rays, const ClassifyOptions& options,
                    RayClassification* result) {
  *result = RayClassification();
  const int n = static_cast<int>(rays.size());
  result->num_rays = n;
  std::string error;
  if (!options.IsValid(&error)) return Fail(Status(StatusCode::kInvalidArgument, "invalid ClassifyOptions: " + error), result);

  // Validate, normalise directions and enforce a.b = 0 exactly.
  UnitRays unit;
  unit.d.resize(n);
  unit.m.resize(n);
  for (int i = 0; i < n; ++i) {
    auto invalid = [&](const std::string& what) {
      return Fail(Status(StatusCode::kInvalidArgument, "ray " + std::to_string(i) + " " + what), result);
    };
    if (!rays[i].direction().allFinite() || !rays[i].moment().allFinite()) {
      return invalid("has a non-finite coordinate");
    }
    // (s a, s b) is the same line for any s > 0: divide by the largest coordinate first, so that the norms
    // below neither overflow (|a| ~ 1e160) nor underflow (|a| ~ 1e-160) for lines of any scale.
    // (Dividing, not multiplying by 1 / largest, which overflows for a subnormal largest.)
    const double largest = rays[i].coordinates().cwiseAbs().maxCoeff();
    const double divisor = largest > 0.0 ? largest : 1.0;
    const Eigen::Vector3d a = rays[i].direction() / divisor;
    const Eigen::Vector3d b = rays[i].moment() / divisor;
    const double na = a.norm(), nb = b.norm();
    if (na == 0.0 || na < kMinDirectionRatio * nb) return invalid("has a zero direction");
    // A moment this small (the largest coordinate being 1) is subnormal or nearly: it has too few bits for
    // a relative test, and the line passes through the origin to round-off. The projection below makes
    // a.b = 0 either way.
    if (nb > kMinTestedMoment && std::abs(a.dot(b)) > kPluckerTolerance * na * nb) {
      return invalid("violates the Plücker constraint a.b = 0 (|a.b| / (|a||b|) = " +
                     Format(std::abs(a.dot(b)) / (na * nb)) + ")");
    }
    unit.d[i] = a / na;
    unit.m[i] = b / na - unit.d[i] * unit.d[i].dot(b / na);
  }
  if (n < options.min_num_rays) {
    return Fail(Status(StatusCode::kUnderdetermined, "too few rays: " + std::to_string(n) + " given, at least " +
                                                         std::to_string(options.min_num_rays) + " needed"),
                result);
  }

  // Conditioning: the point closest to all rays becomes the origin (in directions along which all rays
  // are parallel, the centroid of their points closest to the origin), and lengths are divided by the
  // spread of the rays about it, or by options.length_scale.
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  Eigen::Vector3d mean_point = Eigen::Vector3d::Zero();
  double magnitude = 0.0;
  for (int i = 0; i < n; ++i) {
    scatter += unit.d[i] * unit.d[i].transpose();
    const Eigen::Vector3d p = unit.m[i].cross(unit.d[i]);
    mean_point += p / n;
    magnitude = std::max(magnitude, p.norm());
  }
  unit.scatter.compute(scatter);
  const Eigen::Vector3d centre = ClosestPointToRays(unit, mean_point);
  const double spread = RmsDistanceToPoint(unit, centre);
  magnitude = std::max(magnitude, centre.norm());
  double scale = options.length_scale;
  if (scale == 0.0) scale = spread > kRoundoff * magnitude ? spread : (magnitude > 0.0 ? magnitude : 1.0);
  result->data_centre = centre;
  result->length_scale = scale;

  Eigen::Matrix<double, Eigen::Dynamic, 6> rows(n, 6);
  for (int i = 0; i < n; ++i) {
    unit.m[i] = (unit.m[i] - unit.d[i].cross(centre)) / scale;  // moment about the centre, scaled
    rows.row(i) << unit.m[i].transpose(), unit.d[i].transpose();
    rows.row(i).normalize();
  }
  // The R factor has the rows' Gram matrix; its SVD gives the system's singular values and vectors.
  const Eigen::HouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, 6>> qr(rows);
  const Matrix6d r_factor = qr.matrixQR().topRows<6>().triangularView<Eigen::Upper>();
  const Eigen::JacobiSVD<Matrix6d> svd(r_factor, Eigen::ComputeFullV);
  Matrix6d null_basis;
  for (int j = 0; j < 6; ++j) {
    result->singular_values(j) = svd.singularValues()(5 - j) / std::sqrt(static_cast<double>(n));
    null_basis.col(j) = svd.matrixV().col(5 - j);
  }
  int k_sv = 0;
  while (k_sv < 6 && result->singular_values(k_sv) <= kNullSpaceSlack * options.tolerance) ++k_sv;
  result->null_space_dimension = k_sv;

  Classifier classifier(std::move(unit), centre, scale, r_factor, null_basis, options.tolerance, result);
  if (k_sv >= 3) {
    const Status degenerate = classifier.CheckDegenerate();
    if (!degenerate.ok()) return Fail(degenerate, result);
    if (classifier.TryCentral()) return Status::Ok();
    if (k_sv >= 4) {
      // The rays span only a 2-D space of line coordinates, and a 2-D span holds exactly two lines unless
      // it is a planar pencil (coplanar, caught above): the rays are two skew lines, or narrow bundles about
      // them. Any pair of lines meeting both fits them, so an axis or slits picked from the null space
      // would be arbitrary.
      return Fail(Status(StatusCode::kDegenerate,
                         "the rays are (within tolerance) only two skew lines: every line meeting both meets them "
                         "all (4-D null space), so they define no centre, axis or slit"),
                  result);
    }
  }
  bool complex_pair = false;
  if (k_sv >= 2) {
    const internal::PencilLines pencil =
        internal::AnalysePencil(classifier.NullVector(0), classifier.NullVector(1), classifier.pencil_tolerance());
    switch (pencil.type) {
      case PencilType::kAllLines:
        if (classifier.MeetBoth(pencil.line1, pencil.line2)) {
          return Fail(Status(StatusCode::kDegenerate,
                             "the rays meet two intersecting lines (within tolerance): each passes through their "
                             "common point or lies in their common plane, so every line of that planar pencil "
                             "meets all rays and no pair of slits is defined"),
                      result);
        }
        break;
      case PencilType::kTwoLines:
        if (classifier.TryXSlit(pencil.line1, pencil.line2)) return Status::Ok();
        break;
      case PencilType::kDoubleLine:
        if (classifier.TryAxial(pencil.line1, 2, "2-D null space tangent to the Klein quadric (double transversal)")) {
          return Status::Ok();
        }
        break;
      case PencilType::kComplexPair:
        complex_pair = true;
        break;
    }
  }
  if (k_sv >= 1 && classifier.TryAxial(classifier.NullVector(0), 1, "null vector on the Klein quadric")) {
    return Status::Ok();
  }
  result->camera_class = CameraClass::kNonCentral;
  result->frame = CanonicalFrameNonCentral();
  result->fit_residual = 0.0;
  result->null_space_dimension = complex_pair ? 2 : 0;
  result->description =
      complex_pair ? "2-D null space meeting the Klein quadric in a complex-conjugate pair: no real line meets "
                     "all rays (a bilinear GLC), non-central"
                   : "no line meets all rays within tolerance: non-central";
  return Status::Ok();
}

Status ClassifyRays(const std::vector<Ray>& rays, const ClassifyOptions& options, RayClassification* result) {
  std::vector<PluckerLine> lines;
  lines.reserve(rays.size());
  for (const Ray& ray : rays) lines.push_back(ray.ToPlucker());
  return ClassifyRays(lines, options, result);
}

}  // namespace ncsfm
