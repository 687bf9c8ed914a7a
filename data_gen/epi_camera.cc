#include "data_gen/epi_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <glog/logging.h>

#include "data_gen/model_camera.h"
#include "ncsfm/camera/camera_file.h"
#include "ncsfm/camera/glc_classify.h"
#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace {

using Shape = CameraParameter::Shape;

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr double kF = 320.0;
constexpr double kMaxTilt = 0.1;
constexpr double kMinHalfWidthU = 0.3, kMaxHalfWidthU = 0.6;  // m
constexpr double kDirectionSpreadV = 2.3;                     // 0.75 * 2.3 = tan(60 deg)
// A point counts as in the plane if |y| <= this * (1 + |point|) (camera frame).
constexpr double kPlaneTolerance = 1e-9;
// Project: the ray's 2PP coordinates must be an affine combination of the generators to this, relative.
constexpr double kAffineTolerance = 1e-9;

}  // namespace

std::unique_ptr<EpiGlcCamera> EpiGlcCamera::Draw(ncsfm::Random* rng) {
  std::unique_ptr<EpiGlcCamera> camera(new EpiGlcCamera());
  const double theta = rng->Uniform(0.0, M_PI);
  const double c1 = rng->Uniform(-kMaxTilt, kMaxTilt);
  const double c2 = rng->Uniform(-kMaxTilt, kMaxTilt);
  const double hu = rng->Uniform(kMinHalfWidthU, kMaxHalfWidthU);
  const Eigen::Vector2d e(std::cos(theta), std::sin(theta));
  const Eigen::Vector2d c(c1, c2);
  camera->line_direction_ = e;
  camera->tilt_ = c;
  camera->half_width_u_ = hu;
  camera->direction_spread_v_ = kDirectionSpreadV;

  GlcParams& p = camera->params_;
  p.width = kWidth;
  p.height = kHeight;
  p.f = kF;
  p.cx = 0.5 * (kWidth - 1);
  p.cy = 0.5 * (kHeight - 1);
  p.generators[0] << c + hu * e, hu * e;
  p.generators[1] << c + kDirectionSpreadV * e, 0.0, 0.0;
  p.generators[2] << c, 0.0, 0.0;
  std::string error;
  CHECK(p.IsValid(&error)) << error;
  GlcClassification classification;
  CHECK(ClassifyGlc(p.generators, GlcOptions(), &classification, &error)) << error;
  CHECK(classification.type == GlcType::kEpi) << "drew a " << GlcTypeName(classification.type) << " GLC";

  // Camera frame: z along the centre ray, x = e made perpendicular to z, y = z x x (the plane's normal).
  const Eigen::Vector3d z = Eigen::Vector3d(c.x(), c.y(), 1.0).normalized();
  const Eigen::Vector3d e3(e.x(), e.y(), 0.0);
  const Eigen::Vector3d x = (e3 - e3.dot(z) * z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r.row(0) = x.transpose();
  r.row(1) = y.transpose();
  r.row(2) = z.transpose();
  camera->camera_from_local_ = Rigid3d(r, Eigen::Vector3d::Zero());
  camera->local_from_camera_ = camera->camera_from_local_.Inverse();
  return camera;
}

Ray EpiGlcCamera::LocalRayOfPixel(const Eigen::Vector2d& pixel) const {
  return GlcRayAt(params_.generators, (pixel.x() - params_.cx) / params_.f, (pixel.y() - params_.cy) / params_.f);
}

bool EpiGlcCamera::InImage(const Eigen::Vector2d& pixel) const {
  return pixel.allFinite() && pixel.x() >= -0.5 && pixel.x() <= params_.width - 0.5 && pixel.y() >= -0.5 &&
         pixel.y() <= params_.height - 0.5;
}

bool EpiGlcCamera::RayThrough(const Eigen::Vector3d& point, const Ray* reuse, ncsfm::Random* rng, Ray* ray) const {
  if (!point.allFinite()) return false;
  if (!(std::abs(point.y()) <= kPlaneTolerance * (1.0 + point.norm()))) return false;
  const Eigen::Vector3d p = local_from_camera_ * point;
  if (!(p.z() > 0.0)) return false;
  // The generators' points at the point's depth: P_i = z st_i + (1 - z) uv_i. The weights (alpha, beta) of
  // the rays through p solve [P1 - P3, P2 - P3] w = p_xy - P3, a rank-1 system (the P_i are collinear):
  // a line of solutions w0 + lambda n.
  const GlcGenerators& g = params_.generators;
  const auto at_depth = [&p](const Eigen::Vector4d& r) -> Eigen::Vector2d {
    return p.z() * r.head<2>() + (1.0 - p.z()) * r.tail<2>();
  };
  const Eigen::Vector2d p3 = at_depth(g[2]);
  Eigen::Matrix2d m;
  m << at_depth(g[0]) - p3, at_depth(g[1]) - p3;
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const double sigma = svd.singularValues()(0);
  if (!(sigma > 0.0)) return false;
  const Eigen::Vector2d rhs = p.head<2>() - p3;
  const Eigen::Vector2d w0 = svd.matrixV().col(0) * (svd.matrixU().col(0).dot(rhs) / sigma);
  const Eigen::Vector2d n = svd.matrixV().col(1);
  // Pixels pixel0 + lambda f n; the part of that line inside the image.
  const Eigen::Vector2d centre(params_.cx, params_.cy);
  const Eigen::Vector2d pixel0 = centre + params_.f * w0;
  const Eigen::Vector2d step = params_.f * n;
  const Eigen::Vector2d lo(-0.5, -0.5), hi(params_.width - 0.5, params_.height - 0.5);
  double lambda_lo = -std::numeric_limits<double>::infinity(), lambda_hi = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 2; ++k) {
    if (std::abs(step(k)) > 1e-12) {
      const double a = (lo(k) - pixel0(k)) / step(k), b = (hi(k) - pixel0(k)) / step(k);
      lambda_lo = std::max(lambda_lo, std::min(a, b));
      lambda_hi = std::min(lambda_hi, std::max(a, b));
    } else if (pixel0(k) < lo(k) || pixel0(k) > hi(k)) {
      return false;
    }
  }
  if (!(lambda_lo <= lambda_hi) || !std::isfinite(lambda_lo) || !std::isfinite(lambda_hi)) return false;
  double lambda = 0.0;
  Eigen::Vector2d reuse_pixel;
  if (reuse != nullptr && Project(*reuse, &reuse_pixel)) {
    lambda = std::clamp(step.dot(reuse_pixel - pixel0) / step.squaredNorm(), lambda_lo, lambda_hi);
  } else {
    lambda = rng->Uniform(lambda_lo, lambda_hi);
  }
  const Eigen::Vector2d pixel = pixel0 + lambda * step;
  if (!InImage(pixel)) return false;
  return AcceptRayThrough(LocalRayOfPixel(pixel), p, camera_from_local_, ray);
}

bool EpiGlcCamera::Project(const Ray& ray, Eigen::Vector2d* pixel) const {
  if (!ray.origin.allFinite() || !ray.direction.allFinite() || !(ray.direction.norm() > 0.0)) return false;
  const Ray local = ray.Transformed(local_from_camera_);
  if (!(local.direction.z() > 0.0)) return false;
  Eigen::Vector4d stuv;
  if (!GlcRayCoordinates(local, &stuv)) return false;
  const GlcGenerators& g = params_.generators;
  Eigen::Matrix<double, 4, 2> a;
  a << g[0] - g[2], g[1] - g[2];
  const Eigen::Vector4d rhs = stuv - g[2];
  const Eigen::Vector2d w = a.colPivHouseholderQr().solve(rhs);
  if (!((a * w - rhs).norm() <= kAffineTolerance * (1.0 + stuv.norm()))) return false;
  const Eigen::Vector2d p(params_.cx + params_.f * w.x(), params_.cy + params_.f * w.y());
  if (!InImage(p)) return false;
  *pixel = p;
  return true;
}

std::vector<CameraParameter> EpiGlcCamera::Parameters() const {
  std::vector<CameraParameter> out = {ScalarParameter("width", params_.width), ScalarParameter("height", params_.height),
                                      ScalarParameter("f", params_.f), ScalarParameter("cx", params_.cx),
                                      ScalarParameter("cy", params_.cy)};
  for (int i = 0; i < 3; ++i) {
    const char* names[] = {"s", "t", "u", "v"};
    for (int k = 0; k < 4; ++k) {
      out.push_back(ScalarParameter(names[k] + std::to_string(i + 1), params_.generators[i](k)));
    }
  }
  out.push_back(ListParameter("glc_line_direction_e", line_direction_));
  out.push_back(ListParameter("glc_tilt_c", tilt_));
  out.push_back(ScalarParameter("glc_half_width_u", half_width_u_));
  out.push_back(ScalarParameter("glc_direction_spread_v", direction_spread_v_));
  out.push_back({"model_camera_from_local_rotation", camera_from_local_.rotation, Shape::kRows});
  out.push_back(ListParameter("model_camera_from_local_translation", camera_from_local_.translation));
  return out;
}

std::optional<std::string> EpiGlcCamera::CameraFileJson() const {
  std::string json, error;
  if (!GlcCameraJson(params_, GlcOptions(), &json, &error)) return std::nullopt;
  return json;
}

}  // namespace ncsfm
