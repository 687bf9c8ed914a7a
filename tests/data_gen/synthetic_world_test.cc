#include "data_gen/synthetic_world.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "data_gen_test_util.h"
#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/util/dense_decompositions.h"

namespace ncsfm {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing_data_gen::EpipolarResidual;
using testing_data_gen::Options;
using testing_data_gen::SameBits;
using testing_data_gen::SameRays;

// Exact (noise-free) data in scenes of ~10 m: round-off only.
constexpr double kExactTol = 1e-9;
// A wrong pose moves most residuals far above round-off.
constexpr double kWrongPoseMedian = 1e-3;

std::vector<std::string> FamilyNames() {
  std::vector<std::string> names;
  for (const WorldFamily& f : WorldFamilies()) names.push_back(f.name);
  return names;
}

SyntheticWorld Generate(const WorldOptions& o) {
  SyntheticWorld w;
  const Status s = GenerateWorld(o, &w);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return w;
}

// Residuals of the inliers' written rays under `pose` (local frames).
std::vector<double> InlierResiduals(const SyntheticWorld& w, const Rigid3d& pose) {
  std::vector<double> r;
  for (const int i : w.InlierIndices()) r.push_back(EpipolarResidual(pose, w.rays1[i], w.rays2[i]));
  return r;
}

double Max(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }
double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The local-frame pose whose canonical version is canonical_pose (MATH.md §6).
Rigid3d LocalPose(const SyntheticWorld& w, const Rigid3d& canonical_pose) {
  return w.canonical_from_local.Inverse() * canonical_pose * w.canonical_from_local;
}

class WorldTest : public ::testing::TestWithParam<std::string> {};

TEST_P(WorldTest, TruePoseSatisfiesTheConstraintAndRaysSeeThePoints) {
  WorldOptions o = Options(GetParam(), 1);
  o.random_local_frames = true;
  const SyntheticWorld w = Generate(o);
  ASSERT_EQ(w.rays1.size(), 200u);
  EXPECT_LT(Max(InlierResiduals(w, w.cam2_from_cam1)), kExactTol);
  for (std::size_t i = 0; i < w.rays1.size(); ++i) {
    const Eigen::Vector3d x2 = w.cam2_from_cam1 * w.points1[i];
    EXPECT_LT(w.clean_rays1[i].ToPlucker().Normalized().DistanceToPoint(w.points1[i]), kExactTol);
    EXPECT_LT(w.clean_rays2[i].ToPlucker().Normalized().DistanceToPoint(x2), kExactTol);
    // The scene lies along +d.
    EXPECT_GT(w.rays1[i].direction.dot(w.points1[i] - w.rays1[i].origin), 0.0);
    EXPECT_GT(w.rays2[i].direction.dot(x2 - w.rays2[i].origin), 0.0);
  }
  // The local pose is the canonical one seen through the local frame.
  const Rigid3d back = LocalPose(w, w.canonical_cam2_from_cam1);
  EXPECT_TRUE(SameBits(back.rotation, w.cam2_from_cam1.rotation));
  EXPECT_TRUE(SameBits(back.translation, w.cam2_from_cam1.translation));
  // A wrong pose does not fit.
  const Rigid3d wrong(w.cam2_from_cam1.rotation, w.cam2_from_cam1.translation + Eigen::Vector3d(0.3, -0.2, 0.1));
  const Rigid3d turned(Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, 2, 3).normalized()) * w.cam2_from_cam1.rotation,
                       w.cam2_from_cam1.translation);
  EXPECT_GT(Median(InlierResiduals(w, turned)), kWrongPoseMedian);
  if (w.camera_class.has_value() && IsScaleObservable(*w.camera_class)) {
    EXPECT_GT(Median(InlierResiduals(w, wrong)), kWrongPoseMedian);
  }
}

TEST_P(WorldTest, SameOptionsSameWorldBitForBit) {
  WorldOptions o = Options(GetParam(), 5);
  o.noise_rad = 2e-3;
  o.outlier_ratio = 0.2;
  o.random_local_frames = true;
  const SyntheticWorld a = Generate(o), b = Generate(o);
  EXPECT_TRUE(SameRays(a.rays1, b.rays1));
  EXPECT_TRUE(SameRays(a.rays2, b.rays2));
  EXPECT_TRUE(SameRays(a.clean_rays2, b.clean_rays2));
  EXPECT_EQ(a.is_outlier, b.is_outlier);
  EXPECT_TRUE(SameBits(a.cam2_from_cam1.rotation, b.cam2_from_cam1.rotation));
  EXPECT_TRUE(SameBits(a.cam2_from_cam1.translation, b.cam2_from_cam1.translation));
  EXPECT_TRUE(SameBits(a.rms_angular_noise_rad, b.rms_angular_noise_rad));
  o.seed = 6;
  const SyntheticWorld c = Generate(o);
  EXPECT_FALSE(SameRays(a.rays1, c.rays1));
  EXPECT_FALSE(SameBits(a.cam2_from_cam1.translation, c.cam2_from_cam1.translation));
}

TEST_P(WorldTest, OutliersAreFlaggedAndMissTheirPoint) {
  WorldOptions o = Options(GetParam(), 2);
  o.outlier_ratio = 0.25;
  o.random_local_frames = true;
  const SyntheticWorld w = Generate(o);
  const std::vector<int> outliers = w.OutlierIndices(), inliers = w.InlierIndices();
  EXPECT_EQ(outliers.size(), 50u);
  EXPECT_EQ(inliers.size() + outliers.size(), w.rays1.size());
  for (const int i : inliers) {
    EXPECT_FALSE(w.is_outlier[i]);
    // Without noise an inlier is the clean ray itself.
    EXPECT_TRUE(SameRays({w.rays2[i]}, {w.clean_rays2[i]})) << "row " << i;
  }
  std::vector<double> outlier_residuals;
  for (const int i : outliers) {
    const Eigen::Vector3d x2 = w.cam2_from_cam1 * w.points1[i];
    EXPECT_GE(AngleBetweenVectors(w.rays2[i].direction, x2 - w.rays2[i].origin), kMinOutlierAngleRad) << "row " << i;
    outlier_residuals.push_back(EpipolarResidual(w.cam2_from_cam1, w.rays1[i], w.rays2[i]));
  }
  EXPECT_LT(Max(InlierResiduals(w, w.cam2_from_cam1)), kExactTol);
  if (!w.camera_class.has_value()) {
    // glc_epi under its in-plane motion: every ray of both views lies in the same plane and any two lines of
    // a plane meet, so even the outliers satisfy the constraint exactly: the degeneracy itself.
    EXPECT_LT(Max(outlier_residuals), kExactTol);
    return;
  }
  // Pure rotations of central cameras aside (E = 0), outliers break the constraint.
  EXPECT_GT(Median(outlier_residuals), kWrongPoseMedian);
}

INSTANTIATE_TEST_SUITE_P(AllFamilies, WorldTest, ::testing::ValuesIn(FamilyNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(SyntheticWorld, StreamsAreIndependent) {
  WorldOptions o = Options("rig", 9);
  o.num_correspondences = 100;
  const SyntheticWorld base = Generate(o);
  // More rows: the same camera, pose and first rows.
  o.num_correspondences = 150;
  const SyntheticWorld more = Generate(o);
  EXPECT_TRUE(SameBits(base.cam2_from_cam1.translation, more.cam2_from_cam1.translation));
  EXPECT_TRUE(SameRays(base.rays1, std::vector<Ray>(more.rays1.begin(), more.rays1.begin() + 100)));
  // Noise and outliers: the same scene points and clean rays.
  o.num_correspondences = 100;
  o.noise_rad = 1e-3;
  o.outlier_ratio = 0.3;
  const SyntheticWorld noisy = Generate(o);
  ASSERT_EQ(noisy.points1.size(), base.points1.size());
  for (std::size_t i = 0; i < base.points1.size(); ++i) {
    EXPECT_TRUE(SameBits(noisy.points1[i], base.points1[i])) << "row " << i;
  }
  EXPECT_TRUE(SameRays(noisy.clean_rays1, base.clean_rays1));
  EXPECT_TRUE(SameRays(noisy.clean_rays2, base.clean_rays2));
  EXPECT_FALSE(SameRays(noisy.rays1, base.rays1));
}

TEST(SyntheticWorld, RmsNoiseIsTheNoiseDrawn) {
  constexpr double kNoise = 1e-3;
  constexpr double kRelTol = 0.05;  // 2 x 2000 angles: the RMS is within ~2% of sigma sqrt(2)
  WorldOptions o = Options("pinhole", 3);
  o.num_correspondences = 2000;
  o.noise_rad = kNoise;
  o.outlier_ratio = 0.1;
  const SyntheticWorld w = Generate(o);
  EXPECT_NEAR(w.rms_angular_noise_rad, kNoise * std::sqrt(2.0), kRelTol * kNoise * std::sqrt(2.0));
  // Recomputed from the rows.
  double sum = 0.0;
  for (const int i : w.InlierIndices()) {
    const double a1 = AngleBetweenVectors(w.rays1[i].direction, w.points1[i] - w.rays1[i].origin);
    const double a2 = AngleBetweenVectors(w.rays2[i].direction, w.cam2_from_cam1 * w.points1[i] - w.rays2[i].origin);
    sum += a1 * a1 + a2 * a2;
  }
  EXPECT_NEAR(std::sqrt(sum / (2.0 * w.InlierIndices().size())), w.rms_angular_noise_rad, 1e-12);
  o.noise_rad = 0.0;
  EXPECT_LT(Generate(o).rms_angular_noise_rad, 1e-14);
}

TEST(SyntheticWorld, PlanarScenesLieOnOnePlane) {
  for (const char* name : {"pinhole", "orthographic", "stereo_bar", "spherical_mirror", "xslit", "rig"}) {
    WorldOptions o = Options(name, 4);
    o.planar_scene = true;
    o.random_local_frames = true;
    const SyntheticWorld w = Generate(o);
    ASSERT_EQ(w.points1.size(), 200u) << name;
    Eigen::MatrixXd centred(w.points1.size(), 3);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& x : w.points1) mean += x / w.points1.size();
    for (std::size_t i = 0; i < w.points1.size(); ++i) centred.row(i) = (w.points1[i] - mean).transpose();
    const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::MatrixXd>(centred).singularValues();
    EXPECT_LT(sv(2), 1e-12 * sv(0)) << name;
    EXPECT_GT(sv(1), 0.1 * sv(0)) << name;  // a patch, not a line
  }
}

TEST(SyntheticWorld, CoincidentAxesKeepCorrespondingRaysCoplanarWithTheAxis) {
  for (const char* name : {"stereo_bar", "spherical_mirror"}) {
    WorldOptions o = Options(name, 8);
    o.motion = WorldMotion::kCoincidentAxes;
    o.random_local_frames = true;
    const SyntheticWorld w = Generate(o);
    const Rigid3d local_from_canonical = w.canonical_from_local.Inverse();
    const Eigen::Vector3d a = local_from_canonical.rotation.col(2);  // the axis: z in the camera frame
    const Eigen::Vector3d p = local_from_canonical.translation;
    const Rigid3d& pose = w.cam2_from_cam1;
    // The motion maps the axis onto itself.
    EXPECT_LT((pose.rotation * a - a).norm(), kExactTol) << name;
    EXPECT_LT((pose * p - p).cross(a).norm(), kExactTol) << name;
    EXPECT_GE(std::abs((pose * p - p).dot(a)), o.min_translation - kExactTol) << name;  // a real shift
    for (std::size_t i = 0; i < w.rays1.size(); ++i) {
      const Ray moved1 = w.rays1[i].Transformed(pose);
      const Eigen::Vector3d n = a.cross(pose * w.points1[i] - p).normalized();  // plane of axis and point
      EXPECT_LT(std::abs(n.dot(moved1.direction)) + std::abs(n.dot(moved1.origin - p)), kExactTol) << name << i;
      EXPECT_LT(std::abs(n.dot(w.rays2[i].direction)) + std::abs(n.dot(w.rays2[i].origin - p)), kExactTol)
          << name << i;
    }
    // Hence the shift along the axis is unobservable: any shift fits every correspondence ...
    for (const double s : {-2.0, 0.5, 3.0}) {
      EXPECT_LT(Max(InlierResiduals(w, Rigid3d(pose.rotation, pose.translation + s * a))), kExactTol) << name;
    }
    // ... while a shift across it does not, nor a change of the rotation about it (MATH.md §5: the
    // rotation stays observable).
    const Eigen::Vector3d across = a.unitOrthogonal();
    EXPECT_GT(Median(InlierResiduals(w, Rigid3d(pose.rotation, pose.translation + 0.5 * across))), kWrongPoseMedian);
    const Rigid3d& pc = w.canonical_cam2_from_cam1;
    const Eigen::Matrix3d rz = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    EXPECT_GT(Median(InlierResiduals(w, LocalPose(w, Rigid3d(rz * pc.rotation, pc.translation)))), kWrongPoseMedian)
        << name;
    // For a generic motion the shift along the axis is observable (MATH.md §5).
    o.motion = WorldMotion::kGeneric;
    const SyntheticWorld g = Generate(o);
    const Eigen::Vector3d ga = g.canonical_from_local.Inverse().rotation.col(2);
    EXPECT_GT(Median(InlierResiduals(g, Rigid3d(g.cam2_from_cam1.rotation, g.cam2_from_cam1.translation + 0.5 * ga))),
              kWrongPoseMedian)
        << name;
  }
}

TEST(SyntheticWorld, SameInfiniteAxisLosesTheTransverseTranslation) {
  for (const WorldMotion motion : {WorldMotion::kSameInfiniteAxis, WorldMotion::kPureTranslation}) {
    WorldOptions o = Options("axial_infinite", 3);
    o.motion = motion;
    o.random_local_frames = true;
    const SyntheticWorld w = Generate(o);
    const Eigen::Vector3d n = w.canonical_from_local.rotation.row(0).transpose();  // e1 in the local frame
    const Rigid3d& pose = w.cam2_from_cam1;
    EXPECT_LT((pose.rotation * n - n).norm(), kExactTol);
    for (std::size_t i = 0; i < w.rays1.size(); ++i) {
      EXPECT_LT(std::abs(n.dot(w.rays1[i].direction)), kExactTol);
      EXPECT_LT(std::abs(n.dot(w.rays2[i].direction)), kExactTol);
    }
    const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
    for (const Eigen::Vector3d& delta : {Eigen::Vector3d(0.7 * u), Eigen::Vector3d(-1.3 * v), Eigen::Vector3d(u + v)}) {
      EXPECT_LT(Max(InlierResiduals(w, Rigid3d(pose.rotation, pose.translation + delta))), kExactTol);
    }
    EXPECT_GT(Median(InlierResiduals(w, Rigid3d(pose.rotation, pose.translation + 0.5 * n))), kWrongPoseMedian);
    // The rotation about the infinite axis is lost too (canonical frame: R -> Rx(alpha) R).
    const Rigid3d& p = w.canonical_cam2_from_cam1;
    for (const double alpha : {0.05, -0.4}) {
      const Eigen::Matrix3d rx = Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()).toRotationMatrix();
      EXPECT_LT(Max(InlierResiduals(w, LocalPose(w, Rigid3d(rx * p.rotation, p.translation)))), kExactTol);
    }
    const Eigen::Matrix3d ry = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()).toRotationMatrix();
    EXPECT_GT(Median(InlierResiduals(w, LocalPose(w, Rigid3d(ry * p.rotation, p.translation)))), kWrongPoseMedian);
    if (motion == WorldMotion::kPureTranslation) {
      EXPECT_EQ(w.canonical_cam2_from_cam1.rotation, Eigen::Matrix3d::Identity());
      EXPECT_LT((pose.rotation - Eigen::Matrix3d::Identity()).norm(), kExactTol);
    }
  }
  // A generic motion changes the infinite axis, and the transverse translation is observable.
  WorldOptions o = Options("axial_infinite", 3);
  o.random_local_frames = true;
  const SyntheticWorld g = Generate(o);
  const Eigen::Vector3d u = g.canonical_from_local.rotation.row(1).transpose();
  EXPECT_GT(Median(InlierResiduals(g, Rigid3d(g.cam2_from_cam1.rotation, g.cam2_from_cam1.translation + 0.5 * u))),
            kWrongPoseMedian);
}

TEST(SyntheticWorld, PureRotationFixesTheCentre) {
  WorldOptions o = Options("pinhole", 4);
  o.motion = WorldMotion::kPureRotation;
  o.random_local_frames = true;
  o.min_rotation_deg = 10.0;
  const SyntheticWorld w = Generate(o);
  EXPECT_EQ(w.canonical_cam2_from_cam1.translation, Eigen::Vector3d::Zero());
  EXPECT_GT(w.cam2_from_cam1.translation.norm(), 0.0);  // not zero in a moved local frame ...
  const Eigen::Vector3d centre = w.rays1[0].origin;     // ... but the centre stays where it is
  EXPECT_LT((w.cam2_from_cam1 * centre - centre).norm(), kExactTol);
  for (std::size_t i = 0; i < w.rays1.size(); ++i) {
    EXPECT_LT((w.rays1[i].origin - centre).norm(), kExactTol);
    EXPECT_LT((w.rays2[i].origin - centre).norm(), kExactTol);
  }
  // E = 0 about the centre: every translation fits (corresponding rays become parallel lines), so
  // neither the direction nor the scale of t is observable.
  EXPECT_EQ(EssentialFromPose(w.canonical_cam2_from_cam1).norm(), 0.0);
  for (const Eigen::Vector3d& delta : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-0.3, 2.0, 0.5)}) {
    const Rigid3d moved(w.cam2_from_cam1.rotation, w.cam2_from_cam1.translation + delta);
    EXPECT_LT(Max(InlierResiduals(w, moved)), kExactTol);
  }
  // The rotation still matters.
  const Rigid3d turned(Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()) * w.cam2_from_cam1.rotation,
                       w.cam2_from_cam1.translation);
  EXPECT_GT(Median(InlierResiduals(w, turned)), kWrongPoseMedian);
}

TEST(SyntheticWorld, PerpendicularPushbroomHasATwofoldPose) {
  const Eigen::Matrix3d rz_pi = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (const char* name : {"pushbroom_perpendicular", "pushbroom"}) {
    WorldOptions o = Options(name, 6);
    o.random_local_frames = true;
    const SyntheticWorld w = Generate(o);
    const Rigid3d& p = w.canonical_cam2_from_cam1;
    const Rigid3d twin = LocalPose(w, Rigid3d(p.rotation * rz_pi, p.translation));
    if (std::string(name) == "pushbroom_perpendicular") {
      EXPECT_LT(Max(InlierResiduals(w, twin)), kExactTol);
    } else {
      EXPECT_GT(Median(InlierResiduals(w, twin)), kWrongPoseMedian);  // W != 0: no twin
    }
  }
}

TEST(SyntheticWorld, FailuresAreReportedAndResetTheWorld) {
  SyntheticWorld w;
  WorldOptions o = Options("pinhole", 0);
  o.max_view_angle_deg = 2.0;
  o.min_rotation_deg = 170.0;
  o.max_rotation_deg = 180.0;
  o.num_correspondences = 10;
  Status s = GenerateWorld(o, &w);
  EXPECT_EQ(s.code(), StatusCode::kNoSolution);
  EXPECT_THAT(s.message(), HasSubstr("could place only 0 of 10"));
  EXPECT_TRUE(w.rays1.empty());
  EXPECT_EQ(w.camera, nullptr);

  o = Options("rig", 0);
  o.motion = WorldMotion::kCoincidentAxes;
  s = GenerateWorld(o, &w);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("motion coincident_axes does not apply to family rig"));

  o = Options("pinhole", 0);
  o.max_depth = 1.0;
  EXPECT_EQ(GenerateWorld(o, &w).code(), StatusCode::kInvalidArgument);
  o = Options("nope", 0);
  EXPECT_THAT(GenerateWorld(o, &w).message(), HasSubstr("unknown family 'nope'"));

  // Two divergent rig cameras see a planar patch at most: the rays are axial (or central), and
  // verify_class refuses to call them non-central.
  for (const uint64_t seed : {0, 3}) {
    o = Options("rig_divergent", seed);
    o.planar_scene = true;
    s = GenerateWorld(o, &w);
    EXPECT_EQ(s.code(), StatusCode::kDegenerate) << s.ToString();
    EXPECT_THAT(s.message(), HasSubstr(seed == 0 ? "rays are of class axial-finite, not non-central"
                                                 : "rays are of class central-finite, not non-central"));
    EXPECT_TRUE(w.rays1.empty());
    o.verify_class = false;
    EXPECT_TRUE(GenerateWorld(o, &w).ok());
  }
}

TEST(SyntheticWorld, UnobservableComponentsFollowMathSection5) {
  using C = CameraClass;
  using M = WorldMotion;
  EXPECT_THAT(UnobservableComponents(C::kCentralFinite, M::kGeneric, 0), ElementsAre("translation_scale"));
  EXPECT_THAT(UnobservableComponents(C::kCentralFinite, M::kPureRotation, 0),
              ElementsAre("translation_scale", "translation_direction"));
  EXPECT_THAT(UnobservableComponents(C::kCentralInfinite, M::kGeneric, 0),
              ElementsAre("rotation_about_infinite_axis", "translation_transverse"));
  EXPECT_TRUE(UnobservableComponents(C::kAxialFinite, M::kGeneric, 0).empty());
  EXPECT_THAT(UnobservableComponents(C::kAxialFinite, M::kCoincidentAxes, 0), ElementsAre("translation_along_axis"));
  EXPECT_TRUE(UnobservableComponents(C::kAxialInfinite, M::kGeneric, 0).empty());
  EXPECT_THAT(UnobservableComponents(C::kAxialInfinite, M::kSameInfiniteAxis, 0),
              ElementsAre("rotation_about_infinite_axis", "translation_transverse"));
  EXPECT_THAT(UnobservableComponents(C::kXSlitFiniteInfinite, M::kGeneric, 0.0), ElementsAre("rotation_twofold"));
  EXPECT_TRUE(UnobservableComponents(C::kXSlitFiniteInfinite, M::kGeneric, -0.5).empty());
  EXPECT_TRUE(UnobservableComponents(C::kXSlitFiniteFinite, M::kGeneric, 0.0).empty());
  EXPECT_TRUE(UnobservableComponents(C::kNonCentral, M::kPureRotation, 0.0).empty());
}

}  // namespace
}  // namespace ncsfm
