#include "data_gen/model_camera.h"

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "ncsfm/camera/fisheye.h"
#include "ncsfm/camera/pinhole.h"
#include "ncsfm/camera/rig.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

constexpr double kRayTol = 1e-9;  // rad / m: closed-form and iterative projections, round-off
constexpr int kTrials = 300;

std::shared_ptr<const CameraModel> Fisheye() {
  FisheyeParams p;
  p.width = p.height = 801;
  p.fx = p.fy = 250;
  p.cx = p.cy = 400;
  p.k1 = 0.01;
  std::string error;
  return FisheyeModel::Create(p, &error);
}

std::unique_ptr<CameraModel> Pinhole() {
  PinholeParams p;
  p.width = p.height = 800;
  p.fx = p.fy = 400;
  p.cx = p.cy = 399.5;
  p.k1 = -0.01;
  std::string error;
  return PinholeModel::Create(p, &error);
}

// Pinholes at `centres`, all looking along +z.
std::shared_ptr<const CameraModel> Rig(const std::vector<Eigen::Vector3d>& centres) {
  std::vector<std::unique_ptr<CameraModel>> cameras;
  std::vector<Rigid3d> cams_from_rig;
  for (const Eigen::Vector3d& c : centres) {
    cameras.push_back(Pinhole());
    cams_from_rig.push_back(Rigid3d(Eigen::Matrix3d::Identity(), -c));
  }
  std::string error;
  std::shared_ptr<const CameraModel> rig =
      RigModel::Create(std::move(cameras), cams_from_rig, RigClassOptions(), &error);
  EXPECT_NE(rig, nullptr) << error;
  return rig;
}

void ExpectSameRay(const Ray& a, const Ray& b) {
  EXPECT_LT((a.origin - b.origin).norm(), kRayTol);
  EXPECT_LT((a.direction - b.direction).norm(), kRayTol);
}

TEST(ModelWorldCamera, RaysAreTheModelsRaysOfThePixels) {
  std::string error;
  const auto camera = ModelWorldCamera::Create(Fisheye(), {}, Eigen::Vector3d::UnitZ(), &error);
  ASSERT_NE(camera, nullptr) << error;
  EXPECT_EQ(camera->camera_class(), CameraClass::kCentralFinite);
  EXPECT_TRUE(camera->HasPixelModel());
  ASSERT_NE(camera->camera_model(), nullptr);
  Random rng(3);
  int seen = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const double point_scale = rng.Uniform(1.0, 9.0);  // one draw per statement
    const Eigen::Vector3d point = rng.UnitVector3() * point_scale;
    Ray ray;
    if (!camera->RayThrough(point, nullptr, &rng, &ray)) continue;
    ++seen;
    // The ray passes through the point, from the centre, towards it.
    EXPECT_LT(ray.direction.cross(point - ray.origin).norm(), kRayTol * point.norm());
    EXPECT_GT(ray.direction.dot(point - ray.origin), 0.0);
    Eigen::Vector2d pixel;
    ASSERT_TRUE(camera->Project(ray, &pixel));
    Ray back;
    ASSERT_TRUE(camera->camera_model()->PixelToRay(pixel, &back));
    ExpectSameRay(back, ray);
  }
  // The fisheye sees 97 deg off axis along the image axes: most of the sphere's front and some behind.
  EXPECT_GT(seen, kTrials / 3);
  EXPECT_LT(seen, kTrials);
  Ray ray;
  EXPECT_FALSE(camera->RayThrough(Eigen::Vector3d(0, 0, -5), nullptr, &rng, &ray));        // behind
  EXPECT_FALSE(camera->RayThrough(Eigen::Vector3d(0, 0, 0.1), nullptr, &rng, &ray));       // too close
  EXPECT_FALSE(camera->RayThrough(Eigen::Vector3d(NAN, 0, 1), nullptr, &rng, &ray));       // not finite
}

TEST(ModelWorldCamera, RigChoosesAmongTheCamerasThatSeeAndReusesTheSameCamera) {
  const std::vector<Eigen::Vector3d> centres = {Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d(-0.3, 0.1, 0),
                                                Eigen::Vector3d(0, -0.2, 0.1)};
  std::string error;
  const auto camera = ModelWorldCamera::Create(Rig(centres), {}, std::nullopt, &error);
  ASSERT_NE(camera, nullptr) << error;
  EXPECT_EQ(camera->camera_class(), CameraClass::kNonCentral);
  Random rng(5);
  std::vector<int> used(centres.size(), 0);
  for (int trial = 0; trial < kTrials; ++trial) {
    const double z = rng.Uniform(4, 8), y = rng.Uniform(-2, 2), x = rng.Uniform(-2, 2);  // one draw each
    const Eigen::Vector3d point(x, y, z);
    Ray ray;
    ASSERT_TRUE(camera->RayThrough(point, nullptr, &rng, &ray)) << point.transpose();
    int k = -1;
    for (size_t i = 0; i < centres.size(); ++i) {
      if ((ray.origin - centres[i]).norm() < kRayTol) k = static_cast<int>(i);
    }
    ASSERT_GE(k, 0) << ray.origin.transpose();
    ++used[k];
    // A nearby point with this ray as `reuse` is seen by the same camera.
    Ray noisy;
    ASSERT_TRUE(camera->RayThrough(point + Eigen::Vector3d(0.01, -0.01, 0.0), &ray, &rng, &noisy));
    EXPECT_LT((noisy.origin - ray.origin).norm(), kRayTol);
    Eigen::Vector2d pixel;
    ASSERT_TRUE(camera->Project(ray, &pixel));
    Ray back;
    ASSERT_TRUE(camera->camera_model()->PixelToRay(pixel, &back));
    ExpectSameRay(back, ray);
  }
  for (int u : used) EXPECT_GT(u, kTrials / 10);  // every camera is drawn
  // A ray that is not one of the model's (another direction from a centre) has no pixel.
  Eigen::Vector2d pixel;
  EXPECT_FALSE(camera->Project(Ray(centres[0], Eigen::Vector3d(0, 0, -1)), &pixel));
}

// A model whose local frame is not its canonical frame (here an axial rig whose axis is the x axis)
// works in the canonical frame: the rays are the model's rays moved by canonical_from_local, the
// default local frame of the world is the model's, and Project inverts RayThrough.
TEST(ModelWorldCamera, AModelInItsOwnFrameIsSeenInItsCanonicalFrame) {
  const std::vector<Eigen::Vector3d> centres = {Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d(-0.3, 0, 0)};
  const std::shared_ptr<const CameraModel> model = Rig(centres);
  std::string error;
  const auto camera = ModelWorldCamera::Create(model, {}, std::nullopt, &error);
  ASSERT_NE(camera, nullptr) << error;
  EXPECT_EQ(camera->camera_class(), CameraClass::kAxialFinite);
  const Rigid3d c = camera->DefaultCanonicalFromLocal();
  EXPECT_GT((c.rotation - Eigen::Matrix3d::Identity()).norm(), 0.1);  // the axis is moved to z
  const Rigid3d local_from_canonical = c.Inverse();
  Random rng(7);
  int seen = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const double z = rng.Uniform(4, 8), y = rng.Uniform(-2, 2), x = rng.Uniform(-2, 2);  // one draw each
    const Eigen::Vector3d point_local(x, y, z);
    Ray ray;
    if (!camera->RayThrough(c * point_local, nullptr, &rng, &ray)) continue;
    ++seen;
    // Canonical axial frame: every ray starts on the z axis.
    EXPECT_LT(ray.origin.head<2>().norm(), kRayTol) << ray.origin.transpose();
    const Ray local = ray.Transformed(local_from_canonical);
    const bool at_a_centre =
        (local.origin - centres[0]).norm() < kRayTol || (local.origin - centres[1]).norm() < kRayTol;
    EXPECT_TRUE(at_a_centre) << local.origin.transpose();
    EXPECT_LT(local.direction.normalized().cross(point_local - local.origin).norm(), kRayTol * point_local.norm());
    Ray noisy;
    ASSERT_TRUE(camera->RayThrough(c * (point_local + Eigen::Vector3d(0.01, 0.01, 0.0)), &ray, &rng, &noisy));
    EXPECT_LT((noisy.origin - ray.origin).norm(), kRayTol);  // the same rig camera
    Eigen::Vector2d pixel;
    ASSERT_TRUE(camera->Project(ray, &pixel));
    Ray back;
    ASSERT_TRUE(model->PixelToRay(pixel, &back));
    ExpectSameRay(back, local);
  }
  EXPECT_GT(seen, kTrials / 2);
  EXPECT_EQ(ModelWorldCamera::Create(nullptr, {}, std::nullopt, &error), nullptr);
  EXPECT_EQ(error, "no camera model");
}

}  // namespace
}  // namespace ncsfm
