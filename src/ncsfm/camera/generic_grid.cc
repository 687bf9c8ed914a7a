#include "ncsfm/camera/generic_grid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>

#include "ncsfm/camera/param_check.h"

namespace ncsfm {

using Features = Eigen::Matrix<double, 8, 1>;  // canonical origin (3), unit direction (3), h_a, h_b

struct GenericGridModel::Data {
  int width = 0, height = 0;
  std::shared_ptr<const RayGrid> grid;
  CanonicalFrame frame;
  GenericGridOptions options;
  PluckerLine slit_b;              // x-slit: slit B in the canonical frame (unit direction)
  Eigen::Vector3d plane_normal;    // x-slit finite + infinite: unit normal of a3 = W a2, i.e. (0, -W, 1)/|.|
  std::vector<Features> features;  // per node, row-major
  Rigid3d local_from_canonical;    // frame.canonical_from_local.Inverse()
  // Project's coarse search: the nodes of rows and columns StridedIndices(rows, coarse_stride_r) x (cols,
  // coarse_stride_c), row-major, each as (origin, unit direction) in plain numbers (the scan is the hot loop of
  // Project; Eigen's small expressions there cost many calls where the compiler does not inline them).
  int coarse_stride_r = 1, coarse_stride_c = 1;
  std::vector<std::array<double, 6>> coarse_nodes;
  std::vector<std::pair<int, int>> coarse_index;  // (row, col) of coarse_nodes[k]
};

namespace {

constexpr double kParallelTolerance = 1e-6;  // |d x axis| below this: the ray meets the axis at infinity

std::string NodeName(int row, int col) {
  return "node (row " + std::to_string(row) + ", col " + std::to_string(col) + ")";
}

// Reduced-form residual (MATH.md §2) of a canonical-frame line with unit direction.
double ReducedFormResidual(const CanonicalFrame& f, const PluckerLine& l) {
  const Eigen::Vector3d& a = l.direction();
  const Eigen::Vector3d& b = l.moment();
  switch (f.camera_class) {
    case CameraClass::kCentralFinite: return b.norm();
    case CameraClass::kCentralInfinite: return a.head<2>().norm();
    case CameraClass::kAxialFinite: return std::abs(b.z());
    case CameraClass::kAxialInfinite: return std::abs(a.x());
    case CameraClass::kXSlitFiniteFinite: return std::abs(b.z()) + std::abs(b.x() - (f.w * a.x() - f.y * a.z()));
    case CameraClass::kXSlitFiniteInfinite: return std::abs(b.z()) + std::abs(a.z() - f.w * a.y());
    case CameraClass::kNonCentral: return 0.0;
  }
  return std::numeric_limits<double>::infinity();
}

// Height on the canonical z axis where the line (o, d) (unit d) meets it; false if (nearly) parallel and not on it.
bool HeightOnZAxis(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double on_axis_tolerance, double* h) {
  const Eigen::Vector2d dxy = d.head<2>();
  if (dxy.norm() <= kParallelTolerance) {
    if (o.head<2>().norm() > on_axis_tolerance) return false;
    *h = o.z();
    return true;
  }
  *h = o.z() - d.z() * o.head<2>().dot(dxy) / dxy.squaredNorm();
  return true;
}

// Catmull-Rom weights for nodes k-1, k, k+1, k+2 at fraction t.
Eigen::Vector4d CatmullRom(double t) {
  const double t2 = t * t, t3 = t2 * t;
  return Eigen::Vector4d(0.5 * (-t3 + 2 * t2 - t), 0.5 * (3 * t3 - 5 * t2 + 2), 0.5 * (-3 * t3 + 4 * t2 + t),
                         0.5 * (t3 - t2));
}

// 0, stride, 2 stride, ..., and n - 1.
std::vector<int> StridedIndices(int n, int stride) {
  std::vector<int> indices;
  for (int i = 0; i < n; i += stride) indices.push_back(i);
  if (indices.back() != n - 1) indices.push_back(n - 1);
  return indices;
}

// Project's search score of a node: the cosine of the angle between its direction u and point p - o, o its
// origin; -2 where undefined (p = o, or a zero direction). `u_norm` is |u|.
inline double Alignment(const double* o, const double* u, double u_norm, const double* p) {
  const double vx = p[0] - o[0], vy = p[1] - o[1], vz = p[2] - o[2];
  const double n = std::sqrt(vx * vx + vy * vy + vz * vz) * u_norm;
  return n > 0.0 ? (vx * u[0] + vy * u[1] + vz * u[2]) / n : -2.0;
}

}  // namespace

bool GenericGridOptions::IsValid(std::string* error) const {
  if (!(class_tolerance >= 0.0) || !std::isfinite(class_tolerance)) {
    return internal::Fail(error, "class_tolerance: must be a finite number >= 0");
  }
  if (max_projection_iterations < 1) return internal::Fail(error, "max_projection_iterations: must be >= 1");
  return true;
}

std::unique_ptr<GenericGridModel> GenericGridModel::CreateWithDetectedClass(int width, int height, RayGrid grid,
                                                                            const GenericGridOptions& options,
                                                                            const ClassifyOptions& classify,
                                                                            std::string* error) {
  RayClassification detected;
  if (grid.IsValid(nullptr) && ClassifyRays(grid.rays, classify, &detected).ok() &&
      detected.camera_class != CameraClass::kNonCentral) {
    std::unique_ptr<GenericGridModel> model = Create(width, height, grid, detected.frame, options, nullptr);
    if (model) return model;
  }
  return Create(width, height, std::move(grid), CanonicalFrameNonCentral(), options, error);
}

std::unique_ptr<GenericGridModel> GenericGridModel::Create(int width, int height, RayGrid grid,
                                                           const CanonicalFrame& declared,
                                                           const GenericGridOptions& options, std::string* error) {
  if (!internal::CheckImageSize(width, height, error) || !options.IsValid(error) || !grid.IsValid(error)) {
    return nullptr;
  }
  const auto fail = [error](const std::string& message) {
    internal::Fail(error, message);
    return std::unique_ptr<GenericGridModel>();
  };
  auto data = std::make_shared<Data>();
  data->width = width;
  data->height = height;
  data->frame = declared;
  data->options = options;
  const Rigid3d& c = declared.canonical_from_local;
  const CameraClass cls = declared.camera_class;
  if (cls == CameraClass::kXSlitFiniteFinite) data->slit_b = declared.second_axis.Transformed(c).Normalized();
  if (cls == CameraClass::kXSlitFiniteInfinite) data->plane_normal = Eigen::Vector3d(0.0, -declared.w, 1.0).normalized();

  double scale = c.translation.norm();
  for (const Ray& r : grid.rays) scale = std::max(scale, r.origin.norm());
  const double tolerance = options.class_tolerance * scale;

  data->features.resize(grid.rays.size());
  for (int i = 0; i < grid.num_rows; ++i) {
    for (int j = 0; j < grid.num_cols; ++j) {
      const Ray& local = grid.node(i, j);
      const Eigen::Vector3d o = c * local.origin;
      const Eigen::Vector3d d = (c.rotation * local.direction).normalized();
      const double residual = ReducedFormResidual(declared, PluckerLine::FromPointAndDirection(o, d));
      if (!(residual <= tolerance)) {
        return fail(NodeName(i, j) + ": ray does not belong to the declared class " + CameraClassName(cls) +
                    " (reduced-form residual " + std::to_string(residual) + " > tolerance " +
                    std::to_string(tolerance) + ")");
      }
      Features f = Features::Zero();
      f << o, d, 0.0, 0.0;
      if (cls == CameraClass::kAxialFinite || cls == CameraClass::kXSlitFiniteFinite ||
          cls == CameraClass::kXSlitFiniteInfinite) {
        if (!HeightOnZAxis(o, d, 1e-9 * scale, &f(6))) {
          return fail(NodeName(i, j) + ": ray is parallel to the axis (meets it at infinity) and cannot be "
                                       "interpolated in the declared class");
        }
      }
      if (cls == CameraClass::kXSlitFiniteFinite) {
        const PluckerLine& b = data->slit_b;
        if (d.cross(b.direction()).norm() <= kParallelTolerance) {
          return fail(NodeName(i, j) + ": ray is parallel to the second slit and cannot be interpolated");
        }
        Eigen::Vector3d on_b, on_ray;
        ClosestPointsBetweenLines(b, PluckerLine::FromPointAndDirection(o, d), &on_b, &on_ray);
        f(7) = (on_b - b.ClosestPointToOrigin()).dot(b.direction());
      }
      data->features[static_cast<size_t>(i) * grid.num_cols + j] = f;
    }
  }
  data->local_from_canonical = c.Inverse();
  // Project's coarse search grid: about 48 x 48 nodes.
  data->coarse_stride_r = std::max(1, grid.num_rows / 48);
  data->coarse_stride_c = std::max(1, grid.num_cols / 48);
  for (const int i : StridedIndices(grid.num_rows, data->coarse_stride_r)) {
    for (const int j : StridedIndices(grid.num_cols, data->coarse_stride_c)) {
      const Ray& r = grid.node(i, j);
      const double norm = r.direction.norm();
      const Eigen::Vector3d u = norm > 0.0 ? Eigen::Vector3d(r.direction / norm) : Eigen::Vector3d::Zero();
      data->coarse_nodes.push_back({r.origin.x(), r.origin.y(), r.origin.z(), u.x(), u.y(), u.z()});
      data->coarse_index.emplace_back(i, j);
    }
  }
  data->grid = std::make_shared<const RayGrid>(std::move(grid));
  return std::unique_ptr<GenericGridModel>(new GenericGridModel(data));
}

const RayGrid& GenericGridModel::grid() const { return *data_->grid; }
const GenericGridOptions& GenericGridModel::options() const { return data_->options; }
int GenericGridModel::width() const { return data_->width; }
int GenericGridModel::height() const { return data_->height; }
CameraClass GenericGridModel::camera_class() const { return data_->frame.camera_class; }
CanonicalFrame GenericGridModel::canonical_frame() const { return data_->frame; }

bool GenericGridModel::RayAtGrid(double gx, double gy, Ray* ray) const {
  Eigen::Vector3d origin, direction;
  if (!CanonicalRayAtGrid(gx, gy, &origin, &direction)) return false;
  const Rigid3d& local_from_canonical = data_->local_from_canonical;
  *ray = Ray(local_from_canonical * origin, local_from_canonical.rotation * direction);
  return true;
}

bool GenericGridModel::CanonicalRayAtGrid(double gx, double gy, Eigen::Vector3d* canonical_origin,
                                          Eigen::Vector3d* canonical_direction) const {
  const Data& data = *data_;
  const RayGrid& grid = *data.grid;
  const int cols = grid.num_cols, rows = grid.num_rows;
  if (!std::isfinite(gx) || !std::isfinite(gy)) return false;
  const int j = static_cast<int>(std::clamp(std::floor(gx), 0.0, cols - 2.0));
  const int i = static_cast<int>(std::clamp(std::floor(gy), 0.0, rows - 2.0));
  const Eigen::Vector4d wx = CatmullRom(gx - j), wy = CatmullRom(gy - i);
  // Node features with ghost nodes: quadratic extrapolation (linear on a 2-node axis).
  const auto column_value = [&](int r, int col) -> Features {
    const auto at = [&](int rr) { return data.features[static_cast<size_t>(rr) * cols + col]; };
    if (r < 0) return rows >= 3 ? Features(3 * at(0) - 3 * at(1) + at(2)) : Features(2 * at(0) - at(1));
    if (r >= rows) {
      return rows >= 3 ? Features(3 * at(rows - 1) - 3 * at(rows - 2) + at(rows - 3))
                       : Features(2 * at(rows - 1) - at(rows - 2));
    }
    return at(r);
  };
  const auto value = [&](int r, int col) -> Features {
    if (col < 0) {
      return cols >= 3 ? Features(3 * column_value(r, 0) - 3 * column_value(r, 1) + column_value(r, 2))
                       : Features(2 * column_value(r, 0) - column_value(r, 1));
    }
    if (col >= cols) {
      return cols >= 3 ? Features(3 * column_value(r, cols - 1) - 3 * column_value(r, cols - 2) +
                                  column_value(r, cols - 3))
                       : Features(2 * column_value(r, cols - 1) - column_value(r, cols - 2));
    }
    return column_value(r, col);
  };
  Features f = Features::Zero();
  for (int a = 0; a < 4; ++a) {
    Features row = Features::Zero();
    for (int b = 0; b < 4; ++b) row += wx(b) * value(i - 1 + a, j - 1 + b);
    f += wy(a) * row;
  }
  if (!f.allFinite()) return false;

  const Eigen::Vector3d o = f.head<3>();
  const Eigen::Vector3d d = f.segment<3>(3);
  Eigen::Vector3d point = o, direction = d;
  switch (data.frame.camera_class) {
    case CameraClass::kCentralFinite:
      point = Eigen::Vector3d::Zero(), direction = d;
      break;
    case CameraClass::kCentralInfinite:
      point = o, direction = Eigen::Vector3d(0.0, 0.0, d.z());
      break;
    case CameraClass::kAxialFinite:
      point = Eigen::Vector3d(0.0, 0.0, f(6)), direction = d;
      break;
    case CameraClass::kAxialInfinite:
      point = o, direction = Eigen::Vector3d(0.0, d.y(), d.z());
      break;
    case CameraClass::kXSlitFiniteFinite: {
      point = Eigen::Vector3d(0.0, 0.0, f(6));
      const Eigen::Vector3d on_b = data.slit_b.ClosestPointToOrigin() + f(7) * data.slit_b.direction();
      direction = on_b - point;
      if (direction.dot(d) < 0.0) direction = -direction;
      break;
    }
    case CameraClass::kXSlitFiniteInfinite:
      point = Eigen::Vector3d(0.0, 0.0, f(6));
      direction = d - d.dot(data.plane_normal) * data.plane_normal;
      break;
    case CameraClass::kNonCentral:
      point = o, direction = d;
      break;
  }
  const double norm = direction.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) return false;
  direction /= norm;
  *canonical_origin = point + (o - point).dot(direction) * direction;
  *canonical_direction = direction;
  return true;
}

bool GenericGridModel::PixelToRay(const Eigen::Vector2d& pixel, Ray* ray) const {
  if (!pixel.allFinite()) return false;
  const RayGrid& grid = *data_->grid;
  const double gx = (pixel.x() - grid.x0) / grid.dx, gy = (pixel.y() - grid.y0) / grid.dy;
  constexpr double kSlack = 1e-9;
  if (gx < -kSlack || gy < -kSlack || gx > grid.num_cols - 1 + kSlack || gy > grid.num_rows - 1 + kSlack) {
    return false;
  }
  return RayAtGrid(gx, gy, ray);
}

ProjectionStatus GenericGridModel::Project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const {
  if (!point.allFinite()) return ProjectionStatus::kNotSupported;
  const RayGrid& grid = *data_->grid;
  const int rows = grid.num_rows, cols = grid.num_cols;
  // Coarse search over a strided subset of the nodes, then a full-resolution search around the best one.
  const Data& data = *data_;
  const double* p = point.data();
  int best_i = 0, best_j = 0;
  double best = -std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < data.coarse_nodes.size(); ++k) {
    const double* node = data.coarse_nodes[k].data();
    const double u_norm = node[3] != 0.0 || node[4] != 0.0 || node[5] != 0.0 ? 1.0 : 0.0;
    const double a = Alignment(node, node + 3, u_norm, p);
    if (a > best) best = a, best_i = data.coarse_index[k].first, best_j = data.coarse_index[k].second;
  }
  const int stride_r = data.coarse_stride_r, stride_c = data.coarse_stride_c;
  const int ci = best_i, cj = best_j;
  for (int i = std::max(0, ci - stride_r); i <= std::min(rows - 1, ci + stride_r); ++i) {
    for (int j = std::max(0, cj - stride_c); j <= std::min(cols - 1, cj + stride_c); ++j) {
      const Ray& r = grid.node(i, j);
      const double* u = r.direction.data();
      const double a = Alignment(r.origin.data(), u, std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]), p);
      if (a > best) best = a, best_i = i, best_j = j;
    }
  }
  if (!(best > -2.0)) return ProjectionStatus::kNotSupported;  // the point coincides with every origin seen

  // Damped Gauss-Newton in grid coordinates on e(g) = unit(X - o(g)) - d(g), in the canonical frame (where the
  // grid's rays are interpolated; |e| and the steps do not depend on the frame).
  const Eigen::Vector3d canonical_point = data.frame.canonical_from_local * point;
  const auto residual = [&](const Eigen::Vector2d& g, Eigen::Vector3d* e) {
    Eigen::Vector3d o, d;
    if (!CanonicalRayAtGrid(g.x(), g.y(), &o, &d)) return false;
    const Eigen::Vector3d v = canonical_point - o;
    const double n = v.norm();
    if (!(n > 0.0)) return false;
    *e = v / n - d;
    return true;
  };
  const Eigen::Vector2d lo(0.0, 0.0), hi(cols - 1, rows - 1);
  Eigen::Vector2d g(best_j, best_i);
  Eigen::Vector3d e;
  if (!residual(g, &e)) return ProjectionStatus::kNotConverged;
  double damping = 1e-6;
  constexpr double kStep = 1e-5;  // grid units, for central differences
  for (int it = 0; it < data_->options.max_projection_iterations && e.norm() > 1e-15; ++it) {
    Eigen::Matrix<double, 3, 2> jacobian;
    bool ok = true;
    for (int k = 0; k < 2 && ok; ++k) {
      Eigen::Vector2d plus = g, minus = g;
      plus(k) += kStep;
      minus(k) -= kStep;
      Eigen::Vector3d ep, em;
      ok = residual(plus, &ep) && residual(minus, &em);
      jacobian.col(k) = (ep - em) / (2 * kStep);
    }
    if (!ok) return ProjectionStatus::kNotConverged;
    const Eigen::Matrix2d jtj = jacobian.transpose() * jacobian;
    const Eigen::Vector2d jte = jacobian.transpose() * e;
    bool improved = false;
    Eigen::Vector2d step = Eigen::Vector2d::Zero();
    for (int attempt = 0; attempt < 20 && !improved; ++attempt) {
      Eigen::Matrix2d a = jtj;
      a.diagonal() += damping * (jtj.diagonal() + Eigen::Vector2d::Constant(1e-12));
      step = -a.ldlt().solve(jte);
      const Eigen::Vector2d next = g + step;
      const Eigen::Vector2d clamped = next.cwiseMax(lo).cwiseMin(hi);
      Eigen::Vector3d en;
      if (step.allFinite() && residual(clamped, &en) && en.norm() < e.norm()) {
        step = clamped - g;
        g = clamped;
        e = en;
        damping = std::max(damping * 0.1, 1e-12);
        improved = true;
      } else {
        damping *= 10.0;
      }
    }
    if (!improved || step.norm() < 1e-13) break;
  }
  if (!(e.norm() <= 1e-10)) {
    Eigen::Vector3d o, d;
    if (CanonicalRayAtGrid(g.x(), g.y(), &o, &d) && (canonical_point - o).dot(d) <= 0.0) {
      return ProjectionStatus::kBehind;
    }
    const bool on_border = g.x() <= lo.x() || g.y() <= lo.y() || g.x() >= hi.x() || g.y() >= hi.y();
    return on_border ? ProjectionStatus::kOutsideImage : ProjectionStatus::kNotConverged;
  }
  *pixel = Eigen::Vector2d(grid.x0 + g.x() * grid.dx, grid.y0 + g.y() * grid.dy);
  return IsInImage(*pixel) ? ProjectionStatus::kOk : ProjectionStatus::kOutsideImage;
}

bool GenericGridModel::SetParams(const std::vector<double>& params, std::string* error) {
  return internal::CheckParamCount(0, params.size(), error);
}

std::unique_ptr<CameraModel> GenericGridModel::Clone() const {
  return std::unique_ptr<CameraModel>(new GenericGridModel(data_));
}

}  // namespace ncsfm
