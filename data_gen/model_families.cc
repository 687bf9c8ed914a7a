#include "data_gen/model_families.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/SVD>
#include <glog/logging.h>

#include "data_gen/model_camera.h"
#include "ncsfm/camera/fisheye.h"
#include "ncsfm/camera/generic_grid.h"
#include "ncsfm/camera/glc.h"
#include "ncsfm/classify/canonical_frame.h"
#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace {

// GLC image: 640 x 480, f = 320 px per unit affine weight, generator 3 at the image centre.
constexpr int kGlcWidth = 640;
constexpr int kGlcHeight = 480;
constexpr double kGlcF = 320.0;
constexpr double kGlcMaxTilt = 0.1;
// Half-widths of the uv rectangle: the image's short half-side (0.75 h_v) sees directions up to
// tan = 0.75 * 0.93 = 0.7 (35 deg) along the least spread direction of J; 9 m along parallel directions.
constexpr double kGlcSpread = 0.93;
constexpr double kGlcParallelHalfWidth = 9.0;

// Generic grids: 640 x 640 image, 40 x 40 nodes.
constexpr int kGridImageSize = 640;
constexpr int kGridNodes = 40;

// The WorldCamera of a model built here (never null: the model is).
std::unique_ptr<WorldCamera> ModelCamera(std::unique_ptr<CameraModel> model, std::vector<CameraParameter> extra) {
  std::string error;
  std::unique_ptr<ModelWorldCamera> camera =
      ModelWorldCamera::Create(std::move(model), std::move(extra), std::nullopt, &error);
  CHECK(camera != nullptr) << error;
  return camera;
}

double RandomSign(Random* rng) { return rng->Uniform() < 0.5 ? -1.0 : 1.0; }

Eigen::Matrix2d Rotation2(double angle) {
  Eigen::Matrix2d r;
  r << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return r;
}

// The generator (s, t, u, v) of the ray from (u, v, 0) of the map (s, t) = (I + J)(u, v) + c.
Eigen::Vector4d Generator(const Eigen::Matrix2d& j, const Eigen::Vector2d& c, const Eigen::Vector2d& uv) {
  Eigen::Vector4d g;
  g << uv + j * uv + c, uv;
  return g;
}

}  // namespace

std::unique_ptr<WorldCamera> MakeGlcCamera(GlcType type, Random* rng) {
  CHECK(type != GlcType::kEpi) << "EPI GLCs have no Sturm class";
  Eigen::Matrix2d j = Eigen::Matrix2d::Zero();
  // One draw per statement (the order inside one expression is unspecified; c.y() first is the order the
  // data were first generated in).
  const double cy = rng->Uniform(-kGlcMaxTilt, kGlcMaxTilt);
  const double cx = rng->Uniform(-kGlcMaxTilt, kGlcMaxTilt);
  Eigen::Vector2d c(cx, cy);
  double hu = 0.0, hv = 0.0;
  const double angle = rng->Uniform(0.0, M_PI);
  const Eigen::Matrix2d r = Rotation2(angle);
  switch (type) {
    case GlcType::kPinhole: {
      const double mu = rng->Uniform(0.7, 1.5);
      j = mu * Eigen::Matrix2d::Identity();
      break;
    }
    case GlcType::kXSlit: {
      const double mu1 = rng->Uniform(0.6, 0.9), mu2 = rng->Uniform(1.3, 2.0);
      j = r * Eigen::Vector2d(mu1, mu2).asDiagonal() * r.transpose();
      break;
    }
    case GlcType::kPencil: {
      const double mu = rng->Uniform(0.8, 1.4), sign = RandomSign(rng), k = sign * rng->Uniform(0.3, 0.8);
      Eigen::Matrix2d jordan;
      jordan << mu, k, 0.0, mu;
      j = r * jordan * r.transpose();
      break;
    }
    case GlcType::kBilinear: {
      const double rho = rng->Uniform(0.8, 1.3), sign = RandomSign(rng), w = sign * rng->Uniform(0.3, 0.9);
      j = rho * Rotation2(w);
      break;
    }
    case GlcType::kPushbroom: {
      const double mu = rng->Uniform(0.7, 1.5);
      j(1, 1) = mu;
      const double sign = RandomSign(rng);
      c.x() = sign * rng->Uniform(0.3, 0.8);
      hu = kGlcParallelHalfWidth;
      hv = kGlcSpread / mu;
      break;
    }
    case GlcType::kTwistedOrthographic: {
      const double sign = RandomSign(rng);
      j(0, 1) = sign * rng->Uniform(0.08, 0.15);
      hu = hv = kGlcParallelHalfWidth;
      break;
    }
    case GlcType::kOrthographic:
      hu = hv = kGlcParallelHalfWidth;
      break;
    case GlcType::kEpi:
      break;
  }
  if (hu == 0.0) {
    // Types whose rays fan out in every direction: the least spread direction of J sees kGlcSpread.
    const double sigma_min = Eigen::JacobiSVD<Eigen::Matrix2d>(j).singularValues()(1);
    hu = hv = kGlcSpread / sigma_min;
  }
  GlcParams params;
  params.width = kGlcWidth;
  params.height = kGlcHeight;
  params.f = kGlcF;
  params.cx = 0.5 * (kGlcWidth - 1);
  params.cy = 0.5 * (kGlcHeight - 1);
  // Pixel (cx + f alpha, cy + f beta) sees alpha r1 + beta r2 + (1 - alpha - beta) r3, i.e. uv = (alpha h_u,
  // beta h_v): the map is affine, so the combination of generators is the generator of the combination.
  params.generators = {Generator(j, c, Eigen::Vector2d(hu, 0.0)), Generator(j, c, Eigen::Vector2d(0.0, hv)),
                       Generator(j, c, Eigen::Vector2d::Zero())};
  std::string error;
  std::unique_ptr<GlcModel> model = GlcModel::Create(params, GlcOptions(), &error);
  CHECK(model != nullptr) << GlcTypeName(type) << ": " << error;
  CHECK(model->glc_type() == type) << "drew a " << GlcTypeName(model->glc_type()) << " GLC for type "
                                   << GlcTypeName(type);
  Eigen::MatrixXd jm = j;
  std::vector<CameraParameter> extra = {{"glc_map_J", jm, CameraParameter::Shape::kRows},
                                        ListParameter("glc_map_c", c),
                                        ScalarParameter("glc_half_width_u", hu),
                                        ScalarParameter("glc_half_width_v", hv)};
  return ModelCamera(std::move(model), std::move(extra));
}

std::unique_ptr<WorldCamera> MakeGridCamera(GridCameraKind kind, Random* rng) {
  const double half_fov = rng->Uniform(80.0, 100.0) * M_PI / 180.0;
  FisheyeParams fp;
  fp.width = fp.height = kGridImageSize;
  fp.cx = fp.cy = 0.5 * (kGridImageSize - 1);
  fp.k1 = rng->Uniform(0.0, 0.02);
  // theta_d at the half-width: theta (1 + k1 theta^2).
  fp.fx = fp.fy = 0.5 * kGridImageSize / (half_fov * (1.0 + fp.k1 * half_fov * half_fov));
  std::string error;
  const std::unique_ptr<FisheyeModel> fisheye = FisheyeModel::Create(fp, &error);
  CHECK(fisheye != nullptr) << error;
  const double pupil_shift = rng->Uniform(0.05, 0.15);      // axial and non-central
  const double tangential_shift = rng->Uniform(0.05, 0.1);  // non-central

  RayGrid grid;
  grid.num_cols = grid.num_rows = kGridNodes;
  grid.x0 = grid.y0 = 0.0;
  grid.dx = grid.dy = (kGridImageSize - 1.0) / (kGridNodes - 1);
  grid.rays.reserve(kGridNodes * kGridNodes);
  for (int i = 0; i < kGridNodes; ++i) {
    for (int k = 0; k < kGridNodes; ++k) {
      Ray ray;
      CHECK(fisheye->PixelToRay(grid.NodePixel(i, k), &ray)) << "fisheye node " << i << ", " << k;
      const Eigen::Vector3d d = ray.direction.normalized();
      const double theta = std::acos(std::clamp(d.z(), -1.0, 1.0));
      const double phi = std::atan2(d.y(), d.x());
      Eigen::Vector3d origin = Eigen::Vector3d::Zero();
      if (kind != GridCameraKind::kFisheye) origin.z() = -pupil_shift * theta * theta;
      if (kind == GridCameraKind::kNonCentral) {
        origin.head<2>() = tangential_shift * theta * theta * Eigen::Vector2d(std::sin(phi), -std::cos(phi));
      }
      grid.rays.emplace_back(origin, d);
    }
  }
  CanonicalFrame declared;
  switch (kind) {
    case GridCameraKind::kFisheye:
      CHECK(CanonicalFrameCentralFinite(Eigen::Vector3d::Zero(), &declared));
      break;
    case GridCameraKind::kAxial:
      CHECK(CanonicalFrameAxialFinite(
          PluckerLine::FromPointAndDirection(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()), &declared));
      break;
    case GridCameraKind::kNonCentral:
      declared = CanonicalFrameNonCentral();
      break;
  }
  std::unique_ptr<GenericGridModel> model =
      GenericGridModel::Create(kGridImageSize, kGridImageSize, std::move(grid), declared, GenericGridOptions(), &error);
  CHECK(model != nullptr) << error;
  std::vector<CameraParameter> extra = {ScalarParameter("grid_nodes_per_axis", kGridNodes),
                                        ScalarParameter("fisheye_f_px", fp.fx),
                                        ScalarParameter("fisheye_k1", fp.k1),
                                        ScalarParameter("fisheye_half_fov_deg", half_fov * 180.0 / M_PI)};
  if (kind != GridCameraKind::kFisheye) extra.push_back(ScalarParameter("pupil_shift_m", pupil_shift));
  if (kind == GridCameraKind::kNonCentral) extra.push_back(ScalarParameter("tangential_shift_m", tangential_shift));
  return ModelCamera(std::move(model), std::move(extra));
}

}  // namespace ncsfm
