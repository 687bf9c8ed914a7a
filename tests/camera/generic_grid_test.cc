#include "ncsfm/camera/generic_grid.h"

#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "camera_test_util.h"
#include "ncsfm/camera/catadioptric_sphere.h"
#include "ncsfm/camera/fisheye.h"
#include "ncsfm/camera/glc.h"
#include "ncsfm/camera/orthographic.h"
#include "ncsfm/camera/pinhole.h"
#include "ncsfm/camera/pushbroom.h"
#include "ncsfm/camera/xslit.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

constexpr double kIterativePixelTol = 1e-6;
constexpr double kClassTol = 1e-9;

// A grid over the whole image [0, size - 1]^2 of a square camera, sampled from `cam`, node spacing `spacing`.
RayGrid SampleGrid(const CameraModel& cam, double spacing) {
  RayGrid g;
  g.num_cols = static_cast<int>(std::round((cam.width() - 1) / spacing)) + 1;
  g.num_rows = static_cast<int>(std::round((cam.height() - 1) / spacing)) + 1;
  g.x0 = g.y0 = 0.0;
  g.dx = (cam.width() - 1.0) / (g.num_cols - 1);
  g.dy = (cam.height() - 1.0) / (g.num_rows - 1);
  for (int i = 0; i < g.num_rows; ++i) {
    for (int j = 0; j < g.num_cols; ++j) {
      Ray r;
      EXPECT_TRUE(cam.PixelToRay(g.NodePixel(i, j), &r)) << i << " " << j;
      g.rays.push_back(r);
    }
  }
  return g;
}

std::unique_ptr<GenericGridModel> GridModel(const CameraModel& cam, double spacing) {
  std::string error;
  auto model = GenericGridModel::Create(cam.width(), cam.height(), SampleGrid(cam, spacing), cam.canonical_frame(),
                                        GenericGridOptions(), &error);
  EXPECT_TRUE(model) << error;
  return model;
}

struct Accuracy {
  double max_angle_rad = 0.0;      // between interpolated and true directions
  double max_line_distance = 0.0;  // of the true ray's point at distance 5 from the interpolated line
  double max_class_residual = 0.0;
};

Accuracy Measure(const CameraModel& truth, const GenericGridModel& grid, int samples, uint64_t seed) {
  Random rng(seed);
  Accuracy a;
  const CanonicalFrame frame = grid.canonical_frame();
  for (int k = 0; k < samples; ++k) {
    const double y = rng.Uniform(0, truth.height() - 1);  // one draw per statement
    const Eigen::Vector2d pixel(rng.Uniform(0, truth.width() - 1), y);
    Ray t, r;
    EXPECT_TRUE(truth.PixelToRay(pixel, &t));
    EXPECT_TRUE(grid.PixelToRay(pixel, &r));
    a.max_angle_rad = std::max(a.max_angle_rad, std::acos(std::min(1.0, t.direction.dot(r.direction))));
    a.max_line_distance = std::max(a.max_line_distance, r.ToPlucker().DistanceToPoint(t.origin + 5.0 * t.direction));
    a.max_class_residual = std::max(a.max_class_residual, testing_util::ReducedFormResidual(frame, r));
  }
  return a;
}

std::unique_ptr<CameraModel> Fisheye() {
  FisheyeParams p;
  p.width = p.height = 257;
  p.fx = p.fy = 75, p.cx = p.cy = 128;
  p.k1 = 0.02, p.k2 = -0.004, p.k3 = 0.0005;
  std::string error;
  return FisheyeModel::Create(p, &error);
}

// The whole image sees the mirror; the camera's own reflection (the ray along the axis) is outside the image.
std::unique_ptr<CameraModel> Catadioptric() {
  CatadioptricSphereParams p;
  p.camera.width = p.camera.height = 257;
  p.camera.fx = p.camera.fy = 800, p.camera.cx = p.camera.cy = 128;
  p.sphere_centre = Eigen::Vector3d(0.6, -0.4, 3.0);
  p.sphere_radius = 1.5;
  std::string error;
  return CatadioptricSphereModel::Create(p, &error);
}

// Measured (2000 random pixels, 257x257 images) maximal angle between interpolated and true rays:
//   fisheye (f = 75 px, theta up to ~135 deg)  spacing 32 / 16 / 8 px: 7.1e-3 / 9.1e-4 / 1.1e-4 rad
//   catadioptric sphere (off-axis ball)        spacing 32 / 16 / 8 px: 1.4e-3 / 3.1e-4 / 4.9e-5 rad
// i.e. the O(h^3) of Catmull-Rom (ratios 7.8 and 8.6 per halving for the fisheye, 4.6 and 6.3 for the mirror,
// approaching 8). Asserted with ~40% margin, plus a ratio of at least 4 per halving.
struct AccuracyCase {
  const char* name;
  std::unique_ptr<CameraModel> (*make)();
  double bound_rad[3];  // spacing 32, 16, 8
};

TEST(GenericGrid, AccuracyVersusSpacing) {
  const AccuracyCase cases[] = {{"fisheye", &Fisheye, {1e-2, 1.3e-3, 1.5e-4}},
                                {"catadioptric", &Catadioptric, {2e-3, 4.3e-4, 7e-5}}};
  for (const AccuracyCase& c : cases) {
    const std::unique_ptr<CameraModel> truth = c.make();
    double previous = 0.0;
    int k = 0;
    for (double spacing : {32.0, 16.0, 8.0}) {
      const auto grid = GridModel(*truth, spacing);
      ASSERT_TRUE(grid);
      EXPECT_EQ(grid->camera_class(), truth->camera_class());
      const Accuracy a = Measure(*truth, *grid, 2000, 9);
      EXPECT_LT(a.max_angle_rad, c.bound_rad[k]) << c.name << " spacing " << spacing;
      EXPECT_LT(a.max_line_distance, 5.0 * c.bound_rad[k]) << c.name << " spacing " << spacing;
      EXPECT_LT(a.max_class_residual, kClassTol) << c.name;
      if (k > 0) {
        EXPECT_GT(previous / a.max_angle_rad, 4.0) << c.name << " spacing " << spacing;
      }
      previous = a.max_angle_rad;
      ++k;
    }
  }
}

TEST(GenericGrid, NodesAreReproducedExactly) {
  const auto truth = Catadioptric();
  const auto grid = GridModel(*truth, 16.0);
  for (int i : {0, 3, grid->grid().num_rows - 1}) {
    for (int j : {0, 5, grid->grid().num_cols - 1}) {
      Ray t, r;
      ASSERT_TRUE(truth->PixelToRay(grid->grid().NodePixel(i, j), &t));
      ASSERT_TRUE(grid->PixelToRay(grid->grid().NodePixel(i, j), &r));
      EXPECT_LT((t.direction - r.direction).norm(), 1e-12);
      EXPECT_LT((t.origin - r.origin).norm(), 1e-12);
    }
  }
}

// Grids sampled from a model of every class keep their rays in the class exactly (class-aware interpolation).
std::vector<std::unique_ptr<CameraModel>> OneModelPerClass() {
  std::string error;
  std::vector<std::unique_ptr<CameraModel>> models;
  PinholeParams ph;
  ph.width = ph.height = 101, ph.fx = ph.fy = 90, ph.cx = ph.cy = 50, ph.k1 = -0.2;
  models.push_back(PinholeModel::Create(ph, &error));
  OrthographicParams o;
  o.width = o.height = 101, o.fx = o.fy = 40, o.cx = o.cy = 50;
  models.push_back(OrthographicModel::Create(o, &error));
  models.push_back(Catadioptric());
  XSlitParams x;
  x.width = x.height = 101, x.fx = x.fy = 300, x.cx = x.cy = 50;
  x.slit_a_depth = 0.2, x.slit_a_angle = 0.3, x.slit_b_depth = 0.5, x.slit_b_angle = 1.6;
  models.push_back(XSlitModel::Create(x, &error));
  PushbroomParams pb;
  pb.width = pb.height = 101, pb.fx = 120, pb.cx = 50, pb.fy = 30, pb.cy = 50, pb.tilt = 0.5;
  models.push_back(PushbroomModel::Create(pb, &error));
  // GLC twisted orthographic (axial infinite) and bilinear (non-central): (s, t) = M (u, v) + c.
  for (const Eigen::Matrix2d& m : {(Eigen::Matrix2d() << 1.0, 0.8, 0.0, 1.0).finished(),
                                   (Eigen::Matrix2d() << 0.5, -1.2, 1.2, 0.5).finished()}) {
    GlcParams g;
    g.width = g.height = 101, g.f = 60, g.cx = g.cy = 30;
    const Eigen::Vector2d uv[3] = {Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(1.3, -0.1), Eigen::Vector2d(0.4, 1.1)};
    for (int i = 0; i < 3; ++i) g.generators[i] << m * uv[i] + Eigen::Vector2d(0.2, -0.3), uv[i];
    models.push_back(GlcModel::Create(g, GlcOptions(), &error));
  }
  return models;
}

TEST(GenericGrid, EveryClassStaysInClassAndRoundTrips) {
  std::set<CameraClass> classes;
  for (const auto& truth : OneModelPerClass()) {
    ASSERT_TRUE(truth);
    classes.insert(truth->camera_class());
    const auto grid = GridModel(*truth, 10.0);
    ASSERT_TRUE(grid) << truth->model_name();
    const auto stats = testing_util::RoundTrip(*grid, 12, 0.0, {0.7, 3.0, 20.0});
    EXPECT_EQ(stats.num_rays, 144) << truth->model_name();
    EXPECT_GT(stats.num_projected, 400) << truth->model_name();
    EXPECT_LT(stats.max_pixel_error, kIterativePixelTol) << truth->model_name();
    EXPECT_LT(stats.max_class_residual, kClassTol) << truth->model_name() << " " << CameraClassName(truth->camera_class());
  }
  EXPECT_EQ(classes.size(), 7u);
}

// A grid that declares no class gets the one its node rays show (computed once at creation).
TEST(GenericGrid, UndeclaredClassIsComputedFromTheNodeRays) {
  for (const auto& truth : OneModelPerClass()) {
    ASSERT_TRUE(truth);
    std::string error;
    const auto grid = GenericGridModel::CreateWithDetectedClass(truth->width(), truth->height(),
                                                                SampleGrid(*truth, 10.0), GenericGridOptions(),
                                                                ClassifyOptions(), &error);
    ASSERT_TRUE(grid) << truth->model_name() << ": " << error;
    EXPECT_EQ(grid->camera_class(), truth->camera_class())
        << truth->model_name() << ": detected " << CameraClassName(grid->camera_class());
  }
}

TEST(GenericGrid, DeclaredClassMustFitTheRays) {
  const auto truth = Catadioptric();
  std::string error;
  CanonicalFrame central;
  ASSERT_TRUE(CanonicalFrameCentralFinite(Eigen::Vector3d::Zero(), &central));
  EXPECT_FALSE(GenericGridModel::Create(257, 257, SampleGrid(*truth, 32), central, GenericGridOptions(), &error));
  EXPECT_NE(error.find("node (row 0, col 0): ray does not belong to the declared class central-finite"),
            std::string::npos) << error;
  // No declaration: non-central, always accepted.
  auto any = GenericGridModel::Create(257, 257, SampleGrid(*truth, 32), CanonicalFrameNonCentral(),
                                      GenericGridOptions(), &error);
  ASSERT_TRUE(any) << error;
  EXPECT_EQ(any->camera_class(), CameraClass::kNonCentral);
}

TEST(GenericGrid, RejectsRaysParallelToTheAxis) {
  RayGrid g;
  g.num_cols = g.num_rows = 2;
  for (int k = 0; k < 4; ++k) g.rays.emplace_back(Eigen::Vector3d(1.0, k, 0.0), Eigen::Vector3d(-1.0, 0.0, 0.3 * k));
  g.rays[3] = Ray(Eigen::Vector3d(1.0, 0.0, 0.0), Eigen::Vector3d::UnitZ());  // parallel to the z axis, off it
  CanonicalFrame axial;
  ASSERT_TRUE(CanonicalFrameAxialFinite(PluckerLine::FromPointAndDirection(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()), &axial));
  std::string error;
  GenericGridOptions options;
  options.class_tolerance = 1.0;  // only the parallel ray is at stake here
  EXPECT_FALSE(GenericGridModel::Create(2, 2, g, axial, options, &error));
  EXPECT_NE(error.find("node (row 1, col 1): ray is parallel to the axis"), std::string::npos) << error;
}

TEST(GenericGrid, DomainStatusesAndClone) {
  std::string error;
  PinholeParams ph;
  ph.width = ph.height = 101, ph.fx = ph.fy = 90, ph.cx = ph.cy = 50;
  const auto truth = PinholeModel::Create(ph, &error);
  auto grid = GridModel(*truth, 20.0);
  Ray ray;
  EXPECT_FALSE(grid->PixelToRay(Eigen::Vector2d(-0.5, 3), &ray));   // outside the node rectangle [0, 100]^2
  EXPECT_FALSE(grid->PixelToRay(Eigen::Vector2d(3, 100.01), &ray));
  EXPECT_TRUE(grid->PixelToRay(Eigen::Vector2d(100, 100), &ray));
  Eigen::Vector2d pixel;
  EXPECT_EQ(grid->Project(Eigen::Vector3d(0, 0, -2), &pixel), ProjectionStatus::kBehind);
  EXPECT_EQ(grid->Project(Eigen::Vector3d(5, 0, 1), &pixel), ProjectionStatus::kOutsideImage);
  EXPECT_EQ(grid->Project(Eigen::Vector3d(NAN, 0, 1), &pixel), ProjectionStatus::kNotSupported);
  ASSERT_EQ(grid->Project(Eigen::Vector3d(0.1, -0.2, 1), &pixel), ProjectionStatus::kOk);
  Eigen::Vector2d expected;
  ASSERT_EQ(truth->Project(Eigen::Vector3d(0.1, -0.2, 1), &expected), ProjectionStatus::kOk);
  EXPECT_LT((pixel - expected).norm(), 0.1);  // interpolation error at 20 px spacing (0.22 rad at f = 90)
  ASSERT_TRUE(grid->PixelToRay(pixel, &ray));
  EXPECT_LT(ray.ToPlucker().DistanceToPoint(Eigen::Vector3d(0.1, -0.2, 1)), 1e-10);
  EXPECT_TRUE(grid->Params().empty());
  EXPECT_TRUE(grid->SetParams({}, &error));
  EXPECT_FALSE(grid->SetParams({1.0}, &error));
  const auto clone = grid->Clone();
  EXPECT_EQ(clone->model_name(), "generic_grid");
  EXPECT_EQ(&static_cast<const GenericGridModel&>(*clone).grid(), &grid->grid());  // shared, immutable
  EXPECT_FALSE(GenericGridModel::Create(0, 10, SampleGrid(*truth, 20.0), CanonicalFrameNonCentral(),
                                        GenericGridOptions(), &error));
  EXPECT_NE(error.find("width"), std::string::npos);
}

}  // namespace
}  // namespace ncsfm
