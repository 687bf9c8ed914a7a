#include "ncsfm/camera/glc.h"

#include <cmath>

#include <Eigen/LU>

#include "ncsfm/camera/param_check.h"

namespace ncsfm {

bool GlcParams::IsValid(std::string* error) const {
  if (!internal::CheckImageSize(width, height, error) || !internal::CheckPositive("f", f, error) ||
      !internal::CheckFinite("cx", cx, error) || !internal::CheckFinite("cy", cy, error)) {
    return false;
  }
  for (int i = 0; i < 3; ++i) {
    if (!generators[i].allFinite()) {
      return internal::Fail(error, "generators[" + std::to_string(i) + "]: (s, t, u, v) must be finite");
    }
  }
  return true;
}

bool GlcModel::Init(const GlcParams& params, const GlcOptions& options, std::string* error) {
  if (!params.IsValid(error)) return false;
  GlcClassification classification;
  if (!ClassifyGlc(params.generators, options, &classification, error)) return false;
  if (classification.type == GlcType::kEpi) {
    return internal::Fail(error, "generators: the GLC is an EPI (all rays lie in one plane); it is degenerate "
                                 "and has no Sturm class");
  }
  CanonicalFrame frame;
  if (!GlcCanonicalFrame(params.generators, classification, &frame, error)) return false;
  params_ = params;
  options_ = options;
  classification_ = classification;
  frame_ = frame;
  return true;
}

std::unique_ptr<GlcModel> GlcModel::Create(const GlcParams& params, const GlcOptions& options, std::string* error) {
  std::unique_ptr<GlcModel> model(new GlcModel());
  if (!model->Init(params, options, error)) return nullptr;
  return model;
}

bool GlcModel::PixelToRay(const Eigen::Vector2d& pixel, Ray* ray) const {
  if (!pixel.allFinite()) return false;
  *ray = GlcRayAt(params_.generators, (pixel.x() - params_.cx) / params_.f, (pixel.y() - params_.cy) / params_.f);
  return true;
}

ProjectionStatus GlcModel::Project(const Eigen::Vector3d& point, Eigen::Vector2d* pixel) const {
  if (!point.allFinite()) return ProjectionStatus::kNotSupported;
  const double z = point.z();
  if (!(z > 0.0)) return ProjectionStatus::kBehind;
  const GlcGenerators& g = params_.generators;
  // Point of generator-combination (alpha, beta) on the plane of depth z: p3 + alpha (p1 - p3) + beta (p2 - p3).
  const auto at_depth = [z](const Eigen::Vector4d& r) -> Eigen::Vector2d {
    return z * r.head<2>() + (1.0 - z) * r.tail<2>();
  };
  const Eigen::Vector2d p1 = at_depth(g[0]), p2 = at_depth(g[1]), p3 = at_depth(g[2]);
  Eigen::Matrix2d m;
  m << p1 - p3, p2 - p3;
  const double det = m.determinant();
  if (!(std::abs(det) > 1e-13 * m.squaredNorm())) return ProjectionStatus::kNotSupported;
  const Eigen::Vector2d weights = m.inverse() * (point.head<2>() - p3);
  *pixel = Eigen::Vector2d(params_.cx + params_.f * weights.x(), params_.cy + params_.f * weights.y());
  return IsInImage(*pixel) ? ProjectionStatus::kOk : ProjectionStatus::kOutsideImage;
}

std::vector<std::string> GlcModel::ParamNames() const {
  std::vector<std::string> names = {"f", "cx", "cy"};
  for (int i = 1; i <= 3; ++i) {
    for (const char* c : {"s", "t", "u", "v"}) names.push_back(std::string(c) + std::to_string(i));
  }
  return names;
}

std::vector<double> GlcModel::Params() const {
  std::vector<double> values = {params_.f, params_.cx, params_.cy};
  for (const Eigen::Vector4d& r : params_.generators) values.insert(values.end(), r.data(), r.data() + 4);
  return values;
}

bool GlcModel::SetParams(const std::vector<double>& values, std::string* error) {
  if (!internal::CheckParamCount(15, values.size(), error)) return false;
  GlcParams p = params_;
  p.f = values[0], p.cx = values[1], p.cy = values[2];
  for (int i = 0; i < 3; ++i) p.generators[i] = Eigen::Vector4d(values.data() + 3 + 4 * i);
  return Init(p, options_, error);
}

std::unique_ptr<CameraModel> GlcModel::Clone() const { return std::unique_ptr<CameraModel>(new GlcModel(*this)); }

}  // namespace ncsfm
