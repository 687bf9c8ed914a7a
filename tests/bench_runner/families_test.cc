#include "bench/runner/families.h"

#include "data_gen/families.h"

#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

namespace ncsfm {
namespace bench {
namespace {

constexpr double kTol = 1e-9;

TEST(Families, NamesRoundTrip) {
  std::set<std::string> names;
  for (Family f : AllFamilies()) {
    names.insert(FamilyName(f));
    ASSERT_TRUE(FamilyFromName(FamilyName(f)).has_value());
    EXPECT_EQ(*FamilyFromName(FamilyName(f)), f);
  }
  EXPECT_EQ(names.size(), 18u);
  EXPECT_FALSE(FamilyFromName("fisheye").has_value());
  EXPECT_EQ(FamilyCameraClass(Family::kStereoBar), CameraClass::kAxialFinite);
  EXPECT_EQ(FamilyCameraClass(Family::kPlanarStereo), CameraClass::kAxialFinite);
  EXPECT_EQ(FamilyCameraClass(Family::kPushbroomPerpendicular), CameraClass::kXSlitFiniteInfinite);
  EXPECT_EQ(FamilyCameraClass(Family::kRandomRays), CameraClass::kNonCentral);
}

TEST(Families, TrialsAreReproducibleAndSeedsDependOnEveryKey) {
  SceneParameters p;
  p.num_correspondences = 30;
  p.noise_px = 1.0;
  Trial a, b, c;
  std::string error;
  ASSERT_TRUE(MakeTrial(Family::kRig, p, 7, &a, &error)) << error;
  ASSERT_TRUE(MakeTrial(Family::kRig, p, 7, &b, &error)) << error;
  ASSERT_TRUE(MakeTrial(Family::kRig, p, 8, &c, &error)) << error;
  ASSERT_EQ(a.problem.rays1.size(), 30u);
  for (size_t i = 0; i < a.problem.rays1.size(); ++i) {
    EXPECT_EQ(a.problem.rays1[i].origin, b.problem.rays1[i].origin);
    EXPECT_EQ(a.problem.rays2[i].direction, b.problem.rays2[i].direction);
  }
  EXPECT_EQ(a.cam2_from_cam1.ToMatrix(), b.cam2_from_cam1.ToMatrix());
  EXPECT_NE(a.cam2_from_cam1.ToMatrix(), c.cam2_from_cam1.ToMatrix());
  EXPECT_DOUBLE_EQ(a.noise_rad, 1.0 / 800.0);

  const uint64_t s = TrialSeed(0, Family::kRig, 100, 0.5, 0.1, 3);
  EXPECT_EQ(s, TrialSeed(0, Family::kRig, 100, 0.5, 0.1, 3));
  const std::set<uint64_t> seeds = {s,
                                    TrialSeed(1, Family::kRig, 100, 0.5, 0.1, 3),
                                    TrialSeed(0, Family::kPinhole, 100, 0.5, 0.1, 3),
                                    TrialSeed(0, Family::kRig, 101, 0.5, 0.1, 3),
                                    TrialSeed(0, Family::kRig, 100, 0.25, 0.1, 3),
                                    TrialSeed(0, Family::kRig, 100, 0.5, 0.2, 3),
                                    TrialSeed(0, Family::kRig, 100, 0.5, 0.1, 4)};
  EXPECT_EQ(seeds.size(), 7u);
  EXPECT_NE(MethodSeed(s, "opengv_ransac_17pt"), MethodSeed(s, "opengv_ransac_6pt"));
}

// The data_gen families (GLCs, generic grids) are reproducible bit for bit from the trial seed too.
TEST(Families, WorldFamilyTrialsAreReproducible) {
  for (Family family : {Family::kGlcXSlit, Family::kGlcPencil, Family::kGridNonCentral}) {
    SCOPED_TRACE(FamilyName(family));
    SceneParameters p;
    p.num_correspondences = 30;
    p.noise_px = 1.0;
    p.outlier_ratio = 0.2;
    Trial a, b, c;
    std::string error;
    ASSERT_TRUE(MakeTrial(family, p, 7, &a, &error)) << error;
    ASSERT_TRUE(MakeTrial(family, p, 7, &b, &error)) << error;
    ASSERT_TRUE(MakeTrial(family, p, 8, &c, &error)) << error;
    ASSERT_EQ(a.problem.rays1.size(), 30u);
    EXPECT_EQ(a.problem.camera_class, FamilyCameraClass(family));
    for (size_t i = 0; i < a.problem.rays1.size(); ++i) {
      EXPECT_EQ(a.problem.rays1[i].origin, b.problem.rays1[i].origin);
      EXPECT_EQ(a.problem.rays2[i].direction, b.problem.rays2[i].direction);
      EXPECT_EQ(a.points1[i], b.points1[i]);
    }
    EXPECT_EQ(a.is_outlier, b.is_outlier);
    EXPECT_EQ(a.cam2_from_cam1.ToMatrix(), b.cam2_from_cam1.ToMatrix());
    EXPECT_NE(a.cam2_from_cam1.ToMatrix(), c.cam2_from_cam1.ToMatrix());
    EXPECT_DOUBLE_EQ(a.noise_rad, 1.0 / 800.0);
  }
}

// The Problem's canonical frame puts every ray of the family in its class's reduced form (MATH.md §2, §6),
// with noise too (the synthetic noise keeps rays in their class).
TEST(Families, CanonicalFrameGivesTheReducedForm) {
  for (Family family : AllFamilies()) {
    SCOPED_TRACE(FamilyName(family));
    for (double noise_px : {0.0, 1.0}) {
      SceneParameters p;
      p.num_correspondences = 40;
      p.noise_px = noise_px;
      p.random_local_frames = true;
      Trial trial;
      std::string error;
      ASSERT_TRUE(MakeTrial(family, p, 11, &trial, &error)) << error;
      const CanonicalFrame& f = trial.problem.frame;
      EXPECT_EQ(f.camera_class, FamilyCameraClass(family));
      for (const std::vector<Ray>* rays : {&trial.problem.rays1, &trial.problem.rays2}) {
        for (const Ray& ray : *rays) {
          const PluckerLine l = ray.ToPlucker().Transformed(f.canonical_from_local).Normalized();
          const Eigen::Vector3d& a = l.direction();
          const Eigen::Vector3d& b = l.moment();
          switch (f.camera_class) {
            case CameraClass::kCentralFinite: EXPECT_LT(b.norm(), kTol); break;
            case CameraClass::kCentralInfinite: EXPECT_LT(a.head<2>().norm(), kTol); break;
            case CameraClass::kAxialFinite: EXPECT_LT(std::abs(b.z()), kTol); break;
            case CameraClass::kAxialInfinite: EXPECT_LT(std::abs(a.x()), kTol); break;
            case CameraClass::kXSlitFiniteFinite:
              EXPECT_LT(std::abs(b.z()), kTol);
              EXPECT_LT(std::abs(b.x() - (f.w * a.x() - f.y * a.z())), kTol);
              break;
            case CameraClass::kXSlitFiniteInfinite:
              EXPECT_LT(std::abs(b.z()), kTol);
              EXPECT_LT(std::abs(a.z() - f.w * a.y()), kTol);
              break;
            case CameraClass::kNonCentral: break;
          }
        }
      }
      if (family == Family::kPushbroomPerpendicular) {
        EXPECT_NEAR(f.w, 0.0, kTol);
      }
    }
  }
}

// The GLC types left out of the benchmark are refused by name with the reason; the EPI because its pose is
// not estimable. No benchmark family is among them.
TEST(BenchFamilies, ExcludedFamiliesSayWhy) {
  for (const char* name : {"glc-epi", "glc_epi"}) {
    const std::optional<std::string> reason = ExcludedFamilyReason(name);
    ASSERT_TRUE(reason.has_value()) << name;
    EXPECT_NE(reason->find("not estimable"), std::string::npos) << *reason;
    EXPECT_FALSE(FamilyFromName(name).has_value());
  }
  EXPECT_TRUE(ExcludedFamilyReason("glc-bilinear").has_value());
  EXPECT_TRUE(ExcludedFamilyReason("glc-orthographic").has_value());
  EXPECT_FALSE(ExcludedFamilyReason("no-such-family").has_value());
  for (Family family : AllFamilies()) EXPECT_FALSE(ExcludedFamilyReason(FamilyName(family)).has_value());
  // glc_epi is a data_gen family without a Sturm class.
  const WorldFamily* epi = FindWorldFamily("glc_epi");
  ASSERT_NE(epi, nullptr);
  EXPECT_FALSE(epi->camera_class.has_value());
}

}  // namespace
}  // namespace bench
}  // namespace ncsfm
