#include "ncsfm/camera/rig.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "camera_test_util.h"
#include "ncsfm/camera/fisheye.h"
#include "ncsfm/camera/orthographic.h"
#include "ncsfm/camera/pinhole.h"
#include "ncsfm/camera/xslit.h"
#include "ncsfm/util/random.h"

namespace ncsfm {
namespace {

constexpr double kPixelTol = 1e-6;  // the pinholes are distorted: iterative undistortion
constexpr double kClassTol = 1e-9;

std::unique_ptr<CameraModel> Pinhole(int width = 320, int height = 240) {
  PinholeParams p;
  p.width = width, p.height = height;
  p.fx = p.fy = 250, p.cx = width / 2.0 - 0.5, p.cy = height / 2.0 - 0.5;
  p.k1 = -0.1, p.k2 = 0.01;
  std::string error;
  return PinholeModel::Create(p, &error);
}

std::unique_ptr<CameraModel> Fisheye() {
  FisheyeParams p;
  p.width = 400, p.height = 300;
  p.fx = p.fy = 150, p.cx = 199.5, p.cy = 149.5;
  p.k1 = 0.01;
  std::string error;
  return FisheyeModel::Create(p, &error);
}

std::unique_ptr<CameraModel> Orthographic() {
  OrthographicParams p;
  p.width = 200, p.height = 100;
  p.fx = p.fy = 50, p.cx = 99.5, p.cy = 49.5;
  std::string error;
  return OrthographicModel::Create(p, &error);
}

// cam_from_rig with the camera centre at `centre` (rig frame): t = -R c.
Rigid3d PoseWithCentre(const Eigen::Matrix3d& r, const Eigen::Vector3d& centre) { return Rigid3d(r, -r * centre); }

std::unique_ptr<RigModel> MakeRig(std::vector<std::unique_ptr<CameraModel>> cameras, const std::vector<Rigid3d>& poses,
                                  double tolerance = 1e-9) {
  RigClassOptions options;
  options.relative_tolerance = tolerance;
  std::string error;
  auto rig = RigModel::Create(std::move(cameras), poses, options, &error);
  EXPECT_TRUE(rig) << error;
  return rig;
}

// Every camera's rays, through the rig API, satisfy the rig's class in its canonical frame and round-trip.
void ExpectRaysInClassAndRoundTrip(const RigModel& rig) {
  const CanonicalFrame frame = rig.canonical_frame();
  int checked = 0;
  for (int c = 0; c < rig.num_cameras(); ++c) {
    const CameraModel& cam = rig.camera(c);
    for (int i = 0; i < 8; ++i) {
      for (int j = 0; j < 8; ++j) {
        const Eigen::Vector2d pixel((cam.width() - 1) * (j + 0.5) / 8, (cam.height() - 1) * (i + 0.5) / 8);
        Ray ray;
        ASSERT_TRUE(rig.PixelToRay(c, pixel, &ray));
        EXPECT_LT(testing_util::ReducedFormResidual(frame, ray), kClassTol);
        Eigen::Vector2d back;
        ASSERT_EQ(rig.Project(c, ray.origin + 4.0 * ray.direction, &back), ProjectionStatus::kOk);
        EXPECT_LT((back - pixel).norm(), kPixelTol);
        // The stacked rig image gives the same ray.
        Ray stacked;
        ASSERT_TRUE(rig.PixelToRay(rig.RigPixel(c, pixel), &stacked));
        EXPECT_LT((stacked.origin - ray.origin).norm() + (stacked.direction - ray.direction).norm(), 1e-15);
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 64 * rig.num_cameras());
}

TEST(Rig, CoincidentCentresAreCentral) {
  Random rng(1);
  const Eigen::Vector3d centre(0.2, -0.1, 0.4);
  std::vector<std::unique_ptr<CameraModel>> cams;
  std::vector<Rigid3d> poses;
  for (int i = 0; i < 3; ++i) {
    cams.push_back(i == 1 ? Fisheye() : Pinhole());
    poses.push_back(PoseWithCentre(rng.UniformRotation(), centre));
  }
  const auto rig = MakeRig(std::move(cams), poses);
  ASSERT_TRUE(rig);
  EXPECT_EQ(rig->camera_class(), CameraClass::kCentralFinite);
  EXPECT_LT((rig->canonical_frame().centre - centre).norm(), 1e-15);
  ExpectRaysInClassAndRoundTrip(*rig);
}

TEST(Rig, CollinearCentresAreAxial) {
  Random rng(2);
  const Eigen::Vector3d p(0.1, 0.2, 0.0), u = Eigen::Vector3d(1, 2, -0.5).normalized();
  std::vector<std::unique_ptr<CameraModel>> cams;
  std::vector<Rigid3d> poses;
  for (double s : {0.0, 0.35, -0.5, 0.8}) {
    cams.push_back(Pinhole());
    poses.push_back(PoseWithCentre(rng.UniformRotation(), p + s * u));
  }
  const auto rig = MakeRig(std::move(cams), poses);
  ASSERT_TRUE(rig);
  EXPECT_EQ(rig->camera_class(), CameraClass::kAxialFinite);
  const PluckerLine axis = rig->canonical_frame().axis;
  EXPECT_LT(axis.direction().cross(u).norm(), 1e-12);
  EXPECT_LT(axis.DistanceToPoint(p), 1e-12);
  ExpectRaysInClassAndRoundTrip(*rig);
}

TEST(Rig, GeneralCentresAreNonCentral) {
  Random rng(3);
  std::vector<std::unique_ptr<CameraModel>> cams;
  std::vector<Rigid3d> poses;
  for (int i = 0; i < 4; ++i) {
    cams.push_back(Pinhole());
    const Eigen::Vector3d centre = rng.NormalVector3(0.4);  // one draw per statement
    poses.push_back(PoseWithCentre(rng.UniformRotation(), centre));
  }
  const auto rig = MakeRig(std::move(cams), poses);
  ASSERT_TRUE(rig);
  EXPECT_EQ(rig->camera_class(), CameraClass::kNonCentral);
  ExpectRaysInClassAndRoundTrip(*rig);
}

TEST(Rig, OrthographicCentresAtInfinity) {
  Random rng(4);
  const Eigen::Matrix3d r1 = rng.UniformRotation(), r2 = rng.UniformRotation(), r3 = rng.UniformRotation();
  {
    std::vector<std::unique_ptr<CameraModel>> cams;
    cams.push_back(Orthographic());
    cams.push_back(Orthographic());
    // Same viewing direction, different positions: one centre at infinity.
    const auto rig = MakeRig(std::move(cams), {Rigid3d(r1, Eigen::Vector3d(0, 0, 0)), Rigid3d(r1, Eigen::Vector3d(1, 2, 3))});
    EXPECT_EQ(rig->camera_class(), CameraClass::kCentralInfinite);
    ExpectRaysInClassAndRoundTrip(*rig);
  }
  {
    std::vector<std::unique_ptr<CameraModel>> cams;
    cams.push_back(Orthographic());
    cams.push_back(Orthographic());
    const auto rig = MakeRig(std::move(cams), {Rigid3d(r1, Eigen::Vector3d::Zero()), Rigid3d(r2, Eigen::Vector3d(1, 0, 0))});
    EXPECT_EQ(rig->camera_class(), CameraClass::kAxialInfinite);
    ExpectRaysInClassAndRoundTrip(*rig);
  }
  {
    std::vector<std::unique_ptr<CameraModel>> cams;
    for (int i = 0; i < 3; ++i) cams.push_back(Orthographic());
    const auto rig = MakeRig(std::move(cams), {Rigid3d(r1, Eigen::Vector3d::Zero()), Rigid3d(r2, Eigen::Vector3d::Zero()),
                                               Rigid3d(r3, Eigen::Vector3d::Zero())});
    EXPECT_EQ(rig->camera_class(), CameraClass::kNonCentral);
  }
}

TEST(Rig, MixedFiniteAndInfiniteCentres) {
  Random rng(5);
  const Eigen::Matrix3d r_ortho = rng.UniformRotation();
  const Eigen::Vector3d d = r_ortho.transpose() * Eigen::Vector3d::UnitZ();  // orthographic direction, rig frame
  const Eigen::Vector3d c(0.3, -0.2, 0.1);
  {
    // One pinhole + one orthographic camera: axial about the line through the centre along d.
    std::vector<std::unique_ptr<CameraModel>> cams;
    cams.push_back(Pinhole());
    cams.push_back(Orthographic());
    const auto rig = MakeRig(std::move(cams), {PoseWithCentre(rng.UniformRotation(), c), Rigid3d(r_ortho, Eigen::Vector3d(0.5, 0, 0))});
    EXPECT_EQ(rig->camera_class(), CameraClass::kAxialFinite);
    EXPECT_LT(rig->canonical_frame().axis.direction().cross(d).norm(), 1e-12);
    EXPECT_LT(rig->canonical_frame().axis.DistanceToPoint(c), 1e-12);
    ExpectRaysInClassAndRoundTrip(*rig);
  }
  {
    // Two pinholes on a line along d + the orthographic camera: axial; off that line: non-central.
    for (const bool along : {true, false}) {
      std::vector<std::unique_ptr<CameraModel>> cams;
      cams.push_back(Pinhole());
      cams.push_back(Pinhole());
      cams.push_back(Orthographic());
      const Eigen::Vector3d c2 = c + 0.4 * (along ? d : d.unitOrthogonal());
      const auto rig = MakeRig(std::move(cams), {PoseWithCentre(rng.UniformRotation(), c),
                                                 PoseWithCentre(rng.UniformRotation(), c2), Rigid3d(r_ortho, Eigen::Vector3d::Zero())});
      EXPECT_EQ(rig->camera_class(), along ? CameraClass::kAxialFinite : CameraClass::kNonCentral);
      ExpectRaysInClassAndRoundTrip(*rig);
    }
  }
}

TEST(Rig, ClassToleranceIsRelative) {
  Random rng(6);
  const Eigen::Vector3d c(1.0, 2.0, -1.0);  // |c| ~ 2.4
  const Eigen::Vector3d offset = rng.UnitVector3();
  for (const auto& [shift, expected] : {std::pair<double, CameraClass>{1e-12, CameraClass::kCentralFinite},
                                        std::pair<double, CameraClass>{1e-6, CameraClass::kAxialFinite}}) {
    std::vector<std::unique_ptr<CameraModel>> cams;
    cams.push_back(Pinhole());
    cams.push_back(Pinhole());
    const auto rig = MakeRig(std::move(cams), {PoseWithCentre(rng.UniformRotation(), c),
                                               PoseWithCentre(rng.UniformRotation(), c + shift * offset)});
    EXPECT_EQ(rig->camera_class(), expected) << shift;
  }
  // Collinearity relative to the baseline: 1e-12 off the line is axial, 1e-6 is not.
  for (const auto& [off, expected] : {std::pair<double, CameraClass>{1e-12, CameraClass::kAxialFinite},
                                      std::pair<double, CameraClass>{1e-6, CameraClass::kNonCentral}}) {
    const Eigen::Vector3d u(1, 0, 0);
    std::vector<std::unique_ptr<CameraModel>> cams;
    for (int i = 0; i < 3; ++i) cams.push_back(Pinhole());
    const auto rig = MakeRig(std::move(cams), {PoseWithCentre(rng.UniformRotation(), c),
                                               PoseWithCentre(rng.UniformRotation(), c + u),
                                               PoseWithCentre(rng.UniformRotation(), c + 0.5 * u + off * Eigen::Vector3d::UnitY())});
    EXPECT_EQ(rig->camera_class(), expected) << off;
  }
}

TEST(Rig, StackedImageAndProjection) {
  std::vector<std::unique_ptr<CameraModel>> cams;
  cams.push_back(Pinhole(320, 240));
  cams.push_back(Pinhole(200, 100));
  // Camera 1 looks backwards (rotation by pi about y), 0.2 to the right.
  const Eigen::Matrix3d back = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const auto rig = MakeRig(std::move(cams), {Rigid3d(), PoseWithCentre(back, Eigen::Vector3d(0.2, 0, 0))});
  ASSERT_TRUE(rig);
  EXPECT_EQ(rig->width(), 320);
  EXPECT_EQ(rig->height(), 340);
  EXPECT_EQ(rig->row_offset(1), 240);
  int camera = -1;
  Eigen::Vector2d local;
  ASSERT_TRUE(rig->CameraPixel(Eigen::Vector2d(10, 250), &camera, &local));
  EXPECT_EQ(camera, 1);
  EXPECT_EQ(local, Eigen::Vector2d(10, 10));
  ASSERT_TRUE(rig->CameraPixel(Eigen::Vector2d(10, 239.4), &camera, &local));
  EXPECT_EQ(camera, 0);
  EXPECT_FALSE(rig->CameraPixel(Eigen::Vector2d(250, 250), &camera, &local));  // right of camera 1's image
  EXPECT_FALSE(rig->CameraPixel(Eigen::Vector2d(10, 400), &camera, &local));
  Ray ray;
  EXPECT_FALSE(rig->PixelToRay(Eigen::Vector2d(250, 250), &ray));
  EXPECT_FALSE(rig->PixelToRay(5, Eigen::Vector2d(1, 1), &ray));
  // A point in front is seen by camera 0, one behind by camera 1 (rig pixel in its rows).
  Eigen::Vector2d pixel;
  ASSERT_EQ(rig->Project(Eigen::Vector3d(0.1, 0.05, 3.0), &pixel), ProjectionStatus::kOk);
  EXPECT_LT(pixel.y(), 240);
  ASSERT_EQ(rig->Project(Eigen::Vector3d(0.2, 0.05, -3.0), &pixel), ProjectionStatus::kOk);
  EXPECT_GE(pixel.y(), 240);
  ASSERT_TRUE(rig->PixelToRay(pixel, &ray));
  EXPECT_LT(ray.ToPlucker().DistanceToPoint(Eigen::Vector3d(0.2, 0.05, -3.0)), 1e-9);
  // Sideways: neither camera sees it in its image.
  EXPECT_EQ(rig->Project(Eigen::Vector3d(5.0, 0.0, 0.1), &pixel), ProjectionStatus::kOutsideImage);
  EXPECT_EQ(rig->Project(1, Eigen::Vector3d(0, 0, 1), &pixel), ProjectionStatus::kBehind);
  EXPECT_EQ(rig->Project(7, Eigen::Vector3d(0, 0, 1), &pixel), ProjectionStatus::kNotSupported);
}

TEST(Rig, ParamsAndClone) {
  std::vector<std::unique_ptr<CameraModel>> cams;
  cams.push_back(Pinhole());
  cams.push_back(Orthographic());
  auto rig = MakeRig(std::move(cams), {Rigid3d(), Rigid3d()});
  ASSERT_TRUE(rig);
  ASSERT_EQ(rig->Params().size(), 13u);
  EXPECT_EQ(rig->ParamNames()[9], "camera1.fx");
  std::vector<double> v = rig->Params();
  v[9] = 77.0;
  std::string error;
  ASSERT_TRUE(rig->SetParams(v, &error)) << error;
  EXPECT_EQ(rig->camera(1).Params()[0], 77.0);
  v[10] = -1.0;
  EXPECT_FALSE(rig->SetParams(v, &error));
  EXPECT_NE(error.find("camera1.fy"), std::string::npos) << error;
  EXPECT_EQ(rig->camera(1).Params()[1], 50.0);
  const auto clone = rig->Clone();
  EXPECT_EQ(clone->Params(), rig->Params());
  EXPECT_EQ(clone->camera_class(), rig->camera_class());
}

TEST(Rig, CreateRejectsBadInput) {
  std::string error;
  RigClassOptions options;
  EXPECT_FALSE(RigModel::Create({}, {}, options, &error));
  EXPECT_NE(error.find("at least one"), std::string::npos);
  {
    std::vector<std::unique_ptr<CameraModel>> cams;
    cams.push_back(Pinhole());
    EXPECT_FALSE(RigModel::Create(std::move(cams), {Rigid3d(), Rigid3d()}, options, &error));
    EXPECT_NE(error.find("cams_from_rig"), std::string::npos);
  }
  {
    std::vector<std::unique_ptr<CameraModel>> cams;
    XSlitParams x;
    x.width = x.height = 10, x.fx = x.fy = 1, x.slit_a_depth = 1, x.slit_b_depth = 2, x.slit_b_angle = 1.0;
    cams.push_back(XSlitModel::Create(x, &error));
    EXPECT_FALSE(RigModel::Create(std::move(cams), {Rigid3d()}, options, &error));
    EXPECT_NE(error.find("must be central"), std::string::npos) << error;
  }
  {
    std::vector<std::unique_ptr<CameraModel>> cams;
    cams.push_back(Pinhole());
    Rigid3d bad;
    bad.rotation(0, 0) = 2.0;
    EXPECT_FALSE(RigModel::Create(std::move(cams), {bad}, options, &error));
    EXPECT_NE(error.find("cameras[0].cam_from_rig.rotation"), std::string::npos) << error;
  }
  options.relative_tolerance = -1;
  std::vector<std::unique_ptr<CameraModel>> cams;
  cams.push_back(Pinhole());
  EXPECT_FALSE(RigModel::Create(std::move(cams), {Rigid3d()}, options, &error));
}

}  // namespace
}  // namespace ncsfm
