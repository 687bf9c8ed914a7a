#include "data_gen/families.h"

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "data_gen/synthetic_world.h"
#include "data_gen_test_util.h"
#include "ncsfm/classify/classify_rays.h"

namespace ncsfm {
namespace {

using ::testing::HasSubstr;
using testing_data_gen::Options;
using testing_data_gen::SameBits;

constexpr int kSeeds = 4;
constexpr double kNoiseRad = 1e-3;
constexpr double kGeometryTol = 1e-6;  // fitted x-slit W, Y against the family's exact values

std::vector<std::string> FamilyNames() {
  std::vector<std::string> names;
  for (const WorldFamily& f : WorldFamilies()) names.push_back(f.name);
  return names;
}

class FamilyTest : public ::testing::TestWithParam<std::string> {
 protected:
  const WorldFamily& family() const { return *FindWorldFamily(GetParam()); }

  SyntheticWorld World(uint64_t seed, double noise_rad) const {
    WorldOptions o = Options(GetParam(), seed);
    o.noise_rad = noise_rad;
    o.random_local_frames = true;
    o.verify_class = false;  // the test classifies on its own
    SyntheticWorld w;
    const Status s = GenerateWorld(o, &w);
    EXPECT_TRUE(s.ok()) << s.ToString();
    return w;
  }
};

TEST_P(FamilyTest, DetectedClassIsTheFamilysClass) {
  for (uint64_t seed = 0; seed < kSeeds; ++seed) {
    const SyntheticWorld w = World(seed, kNoiseRad);
    ASSERT_EQ(w.rays1.size(), 200u);
    EXPECT_EQ(w.camera_class, family().camera_class);
    for (const std::vector<Ray>* rays : {&w.rays1, &w.rays2}) {
      RayClassification c;
      const Status s = ClassifyRays(*rays, ClassifyOptions(), &c);
      if (!family().camera_class.has_value()) {
        // glc_epi: no class; the classifier names the coplanarity.
        EXPECT_EQ(s.code(), StatusCode::kDegenerate) << s.ToString();
        EXPECT_THAT(s.message(), HasSubstr("one plane"));
        continue;
      }
      ASSERT_TRUE(s.ok()) << s.ToString();
      EXPECT_EQ(c.camera_class, family().camera_class) << "seed " << seed << ": " << c.description;
    }
  }
}

TEST_P(FamilyTest, NoisyRaysStayExactlyInTheClass) {
  ClassifyOptions strict;
  strict.tolerance = kVerifyClassTolerance;
  const SyntheticWorld w = World(7, kNoiseRad);
  for (const std::vector<Ray>* rays : {&w.rays1, &w.rays2}) {
    RayClassification c;
    const Status s = ClassifyRays(*rays, strict, &c);
    if (!family().camera_class.has_value()) {
      // glc_epi: the noisy rays stay exactly in the camera's plane (y = 0 of the camera frame).
      EXPECT_EQ(s.code(), StatusCode::kDegenerate) << s.ToString();
      EXPECT_THAT(s.message(), HasSubstr("one plane"));
      continue;
    }
    ASSERT_TRUE(s.ok()) << s.ToString();
    EXPECT_EQ(c.camera_class, family().camera_class) << c.description;
    EXPECT_LT(c.fit_residual, kVerifyClassTolerance);
  }
}

TEST_P(FamilyTest, TheSeedFixesTheCamera) {
  WorldOptions o = Options(GetParam(), 0);
  family().fill_defaults(&o);
  std::string error;
  ASSERT_TRUE(family().check(o, &error)) << error;
  Random rng_a(11), rng_b(11);
  const std::vector<CameraParameter> a = family().make_camera(o, &rng_a)->Parameters();
  const std::vector<CameraParameter> b = family().make_camera(o, &rng_b)->Parameters();
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_TRUE(SameBits(a[i].value, b[i].value)) << a[i].name;
  }
}

INSTANTIATE_TEST_SUITE_P(AllFamilies, FamilyTest, ::testing::ValuesIn(FamilyNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(WorldFamilies, RegistryCoversEveryClassOnce) {
  std::set<std::string> names;
  std::set<CameraClass> classes;
  for (const WorldFamily& f : WorldFamilies()) {
    EXPECT_TRUE(names.insert(f.name).second) << "duplicate " << f.name;
    EXPECT_FALSE(std::string(f.description).empty());
    EXPECT_EQ(FindWorldFamily(f.name), &f);
    if (f.camera_class.has_value()) {
      classes.insert(*f.camera_class);
    } else {
      EXPECT_STREQ(f.name, "glc_epi");  // the only family without a Sturm class
    }
  }
  EXPECT_EQ(classes.size(), std::size(kAllCameraClasses));
  EXPECT_EQ(FindWorldFamily("no_such_family"), nullptr);
  EXPECT_EQ(FindWorldFamily(""), nullptr);
}

TEST(WorldFamilies, MotionsApplyToTheirClasses) {
  for (const CameraClass c : kAllCameraClasses) {
    EXPECT_TRUE(MotionAppliesTo(WorldMotion::kGeneric, c));
    EXPECT_TRUE(MotionAppliesTo(WorldMotion::kPureRotation, c));
    EXPECT_TRUE(MotionAppliesTo(WorldMotion::kPureTranslation, c));
    EXPECT_EQ(MotionAppliesTo(WorldMotion::kCoincidentAxes, c), c == CameraClass::kAxialFinite);
    EXPECT_EQ(MotionAppliesTo(WorldMotion::kSameInfiniteAxis, c), c == CameraClass::kAxialInfinite);
    EXPECT_FALSE(MotionAppliesTo(WorldMotion::kInPlane, c));
  }
  // No class (glc_epi, rays in one plane).
  EXPECT_TRUE(MotionAppliesTo(WorldMotion::kGeneric, std::nullopt));
  EXPECT_TRUE(MotionAppliesTo(WorldMotion::kPureRotation, std::nullopt));
  EXPECT_TRUE(MotionAppliesTo(WorldMotion::kInPlane, std::nullopt));
  EXPECT_FALSE(MotionAppliesTo(WorldMotion::kPureTranslation, std::nullopt));
  EXPECT_FALSE(MotionAppliesTo(WorldMotion::kCoincidentAxes, std::nullopt));
  EXPECT_FALSE(MotionAppliesTo(WorldMotion::kSameInfiniteAxis, std::nullopt));
  WorldOptions o = Options("glc_epi", 0);
  o.motion = WorldMotion::kPureTranslation;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("pure_translation moves that plane off itself"));
  o = Options("rig", 0);
  o.motion = WorldMotion::kInPlane;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("in_plane a family whose rays lie in one plane"));
}

TEST(WorldFamilies, FamilyParametersAreChecked) {
  struct Case {
    const char* family;
    int num_cameras;
    double view_angle;
    const char* message;
  };
  const Case cases[] = {
      {"rig", 2, 0.0, "axial camera"},
      {"rig_divergent", 2, 0.0, "axial camera"},
      {"rig_divergent", 4, 45.0, "do not overlap"},
      {"rig_divergent", 3, 61.0, "do not overlap"},
      {"stereo_bar", 1, 0.0, "one pinhole is central"},
      {"pinhole", 0, 90.0, "max_view_angle_deg must be in (0, 89]"},
      {"xslit", 3, 0.0, "num_cameras does not apply to family xslit"},
      {"spherical_mirror", 0, 30.0, "max_view_angle_deg does not apply"},
      {"rig", 65, 0.0, "num_cameras must be in [3, 64]"},
      {"glc_epi", 1, 0.0, "num_cameras does not apply to family glc_epi"},
  };
  for (const Case& c : cases) {
    WorldOptions o = Options(c.family, 0);
    o.num_cameras = c.num_cameras;
    o.max_view_angle_deg = c.view_angle;
    std::string error;
    EXPECT_FALSE(o.IsValid(&error)) << c.family;
    EXPECT_THAT(error, HasSubstr(c.message));
  }
  WorldOptions ok = Options("rig_divergent", 0);
  ok.num_cameras = 3;
  ok.max_view_angle_deg = 59.0;
  std::string error;
  EXPECT_TRUE(ok.IsValid(&error)) << error;
}

TEST(WorldFamilies, XSlitParametersMatchTheDetectedGeometry) {
  for (const char* name : {"xslit", "pushbroom", "pushbroom_perpendicular"}) {
    for (uint64_t seed = 0; seed < kSeeds; ++seed) {
      WorldOptions o = Options(name, seed);
      o.random_local_frames = true;
      SyntheticWorld w;
      ASSERT_TRUE(GenerateWorld(o, &w).ok());
      RayClassification c;
      ASSERT_TRUE(ClassifyRays(w.rays1, ClassifyOptions(), &c).ok());
      EXPECT_NEAR(c.frame.w, w.camera->xslit_w(), kGeometryTol) << name << " seed " << seed;
      EXPECT_NEAR(c.frame.y, w.camera->xslit_y(), kGeometryTol) << name << " seed " << seed;
      if (std::string(name) == "pushbroom") {
        EXPECT_LT(w.camera->xslit_w(), -0.2);
      } else if (std::string(name) == "pushbroom_perpendicular") {
        EXPECT_EQ(w.camera->xslit_w(), 0.0);
      } else {
        EXPECT_GT(w.camera->xslit_y(), 0.0);
      }
    }
  }
}

TEST(WorldFamilies, DivergentRigCamerasDoNotOverlap) {
  WorldOptions o = Options("rig_divergent", 2);
  o.num_correspondences = 400;
  o.min_rotation_deg = 20.0;  // seed 2: 28 deg about an axis 36 deg from z, across the cameras' 9-deg gaps
  SyntheticWorld w;
  ASSERT_TRUE(GenerateWorld(o, &w).ok());
  const auto* rig = dynamic_cast<const PinholeSetCamera*>(w.camera.get());
  ASSERT_NE(rig, nullptr);
  ASSERT_EQ(rig->elements().size(), 4u);
  auto seen_by = [&](const Eigen::Vector3d& x) {
    std::vector<int> k;
    for (int i = 0; i < 4; ++i) {
      const PinholeElement& e = rig->elements()[i];
      if (AngleBetweenVectors(x - e.centre, e.frame_from_pinhole.col(2)) <= e.max_view_angle_rad) k.push_back(i);
    }
    return k;
  };
  int cross_pairs = 0;
  for (std::size_t i = 0; i < w.rays1.size(); ++i) {
    const Eigen::Vector3d x1 = w.points1[i];  // local frame = camera frame
    const Eigen::Vector3d x2 = w.cam2_from_cam1 * x1;
    const std::vector<int> k1 = seen_by(x1), k2 = seen_by(x2);
    ASSERT_EQ(k1.size(), 1u) << "row " << i;
    ASSERT_EQ(k2.size(), 1u) << "row " << i;
    EXPECT_EQ(w.rays1[i].origin, rig->elements()[k1[0]].centre);
    EXPECT_EQ(w.clean_rays2[i].origin, rig->elements()[k2[0]].centre);
    if (k1[0] != k2[0]) ++cross_pairs;
  }
  // Correspondences between different cameras of the rig exist (the views are rotated).
  EXPECT_GT(cross_pairs, 0);
  EXPECT_LT(cross_pairs, static_cast<int>(w.rays1.size()));
}

TEST(WorldFamilies, StereoBarCentresAreCollinearOnTheZAxis) {
  WorldOptions o = Options("stereo_bar", 5);
  o.num_cameras = 5;
  SyntheticWorld w;
  ASSERT_TRUE(GenerateWorld(o, &w).ok());
  const auto* bar = dynamic_cast<const PinholeSetCamera*>(w.camera.get());
  ASSERT_NE(bar, nullptr);
  ASSERT_EQ(bar->elements().size(), 5u);
  std::set<double> heights;
  for (const PinholeElement& e : bar->elements()) {
    EXPECT_EQ(e.centre.x(), 0.0);
    EXPECT_EQ(e.centre.y(), 0.0);
    heights.insert(e.centre.z());
  }
  EXPECT_EQ(heights.size(), 5u);
}

}  // namespace
}  // namespace ncsfm
