// A catalogue of degenerate two-view geometry through the public entry points (issue 8):
// EstimateRelativePose (linear) and EstimateRelativePoseRobust (LO-MSAC). Every case must end, in
// bounded time, with either
//  - OK and a best pose close to the truth in what the class observes (unobservable components are
//    flagged in RelativePoseCandidate::unobservable and not compared), or
//  - a failure status of an expected code whose message names what is degenerate.
// No case may return a pose far from the truth with an OK status. Data are noiseless, so "close" is tight.
//
// Pose convention: cam2_from_cam1, X2 = R X1 + t, in the local frames the rays are given in.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ncsfm/geometry/rigid3.h"
#include "ncsfm/testing/synthetic_scene.h"
#include "ncsfm/twoview/estimate_relative_pose.h"
#include "ncsfm/twoview/estimate_relative_pose_robust.h"

namespace ncsfm {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
// Noiseless data: a correct pose is exact up to round-off amplified by the conditioning.
constexpr double kMaxRotationErrorDeg = 1e-3;
constexpr double kMaxRelativeTranslationError = 1e-4;
// For t = 0 the translation error is measured against the scene's size (depth of the points).
constexpr double kMaxTranslationErrorPerDepth = 1e-5;
// Every call below is small; the robust one is bounded by max_iterations.
constexpr int kRobustMaxIterations = 2000;
constexpr double kMaxSecondsPerCall = 5.0;

struct Case {
  std::string name;
  std::vector<Ray> rays1, rays2;
  Rigid3d truth;            // cam2_from_cam1 in the local frames
  double scene_depth = 1.0; // typical distance of the scene points, for t = 0
  RelativePoseOptions options;
  // Failure codes allowed, and a phrase the failure message must contain (any of them).
  std::vector<StatusCode> allowed_failures;
  std::vector<std::string> failure_phrases;
  bool must_fail = false;   // no pose is defined at all (e.g. all rays identical)
};

// What a returned pose must satisfy, for the observable components of its class.
void ExpectCloseToTruth(const Case& c, const RelativePoseCandidate& best, const RelativePoseReport& report,
                        const std::string& who) {
  const CameraClass cls = report.camera_class;
  const Rigid3d& est = best.cam2_from_cam1;
  const double rot_deg = RotationAngleBetween(est.rotation, c.truth.rotation) * kRadToDeg;
  const bool central_infinite = cls == CameraClass::kCentralInfinite;
  if (!central_infinite && !(best.unobservable & kRotationAboutInfiniteAxis)) {
    EXPECT_LT(rot_deg, kMaxRotationErrorDeg) << who << ": OK with a wrong rotation";
  }
  const double t_norm = c.truth.translation.norm();
  if (t_norm == 0.0) {
    // Pure rotation: the only correct translation is (close to) zero; a unit-norm "direction" is wrong.
    EXPECT_LT(est.translation.norm(), kMaxTranslationErrorPerDepth * c.scene_depth)
        << who << ": OK with t = " << est.translation.transpose() << " for a pure rotation";
    return;
  }
  if (best.unobservable & kTranslationScale) {
    // Only the direction is observed, and only in the canonical frames (centre at the origin): in local
    // frames the unit translation is mixed with the centres' offsets.
    const CanonicalFrame& f1 = report.classification1.frame;
    const CanonicalFrame& f2 = report.classification2.frame;
    EXPECT_LT(AngleBetweenVectors(CanonicalPoseFromLocal(est, f1, f2).translation,
                                  CanonicalPoseFromLocal(c.truth, f1, f2).translation),
              kMaxRotationErrorDeg / kRadToDeg)
        << who << ": OK with a wrong translation direction";
    return;
  }
  if (best.unobservable & (kTranslationAlongAxis | kTranslationTransverse)) return;  // compared in the cases
  EXPECT_LT((est.translation - c.truth.translation).norm(), kMaxRelativeTranslationError * t_norm)
      << who << ": OK with t = " << est.translation.transpose() << ", truth " << c.truth.translation.transpose();
}

void ExpectFailureNamed(const Case& c, const Status& s, const std::string& who) {
  bool code_ok = false;
  for (StatusCode code : c.allowed_failures) code_ok = code_ok || s.code() == code;
  EXPECT_TRUE(code_ok) << who << ": unexpected failure " << s.ToString();
  bool named = c.failure_phrases.empty();
  for (const std::string& phrase : c.failure_phrases) named = named || s.message().find(phrase) != std::string::npos;
  EXPECT_TRUE(named) << who << ": the message does not say what is degenerate: " << s.ToString();
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Runs both entry points on the case; returns whether the linear one succeeded.
bool RunCase(const Case& c) {
  RelativePoseReport report;
  const auto start = std::chrono::steady_clock::now();
  const Status s = EstimateRelativePose(c.options, c.rays1, c.rays2, &report);
  EXPECT_LT(SecondsSince(start), kMaxSecondsPerCall) << c.name;
  const std::string who = c.name + " (linear)";
  std::printf("%s: %s\n", who.c_str(), s.ToString().c_str());
  if (s.ok()) {
    EXPECT_FALSE(c.must_fail) << who << ": OK where no pose is defined";
    if (report.best() == nullptr) {
      ADD_FAILURE() << who << ": OK without a candidate";
    } else {
      ExpectCloseToTruth(c, *report.best(), report, who);
    }
  } else {
    ExpectFailureNamed(c, s, who);
    EXPECT_TRUE(report.candidates.empty()) << who;
  }
  RobustRelativePoseOptions robust;
  robust.two_view = c.options;
  robust.ransac.max_iterations = kRobustMaxIterations;
  RobustRelativePoseReport robust_report;
  const auto robust_start = std::chrono::steady_clock::now();
  const Status rs = EstimateRelativePoseRobust(robust, c.rays1, c.rays2, &robust_report);
  EXPECT_LT(SecondsSince(robust_start), kMaxSecondsPerCall) << c.name;
  const std::string robust_who = c.name + " (robust)";
  std::printf("%s: %s\n", robust_who.c_str(), rs.ToString().c_str());
  if (rs.ok()) {
    EXPECT_FALSE(c.must_fail) << robust_who << ": OK where no pose is defined";
    if (robust_report.two_view.best() == nullptr) {
      ADD_FAILURE() << robust_who << ": OK without a candidate";
    } else {
      ExpectCloseToTruth(c, *robust_report.two_view.best(), robust_report.two_view, robust_who);
    }
  } else {
    ExpectFailureNamed(c, rs, robust_who);
    EXPECT_TRUE(robust_report.two_view.candidates.empty()) << robust_who;
  }
  return s.ok();
}

const std::vector<StatusCode> kDegenerateCodes = {StatusCode::kDegenerate, StatusCode::kNoSolution};

Case FromScene(const std::string& name, const SyntheticScene& scene) {
  Case c;
  c.name = name;
  c.rays1 = scene.rays1;
  c.rays2 = scene.rays2;
  c.truth = scene.cam2_from_cam1;
  double depth = 0.0;
  for (const Eigen::Vector3d& p : scene.points1) depth += p.norm() / scene.points1.size();
  c.scene_depth = depth;
  return c;
}

// ---------------------------------------------------------------------------------------------------------
// All rays identical: one line, seen N times in each view. Nothing is determined.

TEST(DegenerateCatalogue, AllRaysIdentical) {
  for (bool forced : {false, true}) {
    Case c;
    c.name = std::string("all rays identical") + (forced ? ", forced non-central" : "");
    const Ray r1(Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(0.2, 0.1, 1.0).normalized());
    const Ray r2(Eigen::Vector3d(-0.4, 0.0, 0.1), Eigen::Vector3d(-0.1, 0.3, 1.0).normalized());
    c.rays1.assign(40, r1);
    c.rays2.assign(40, r2);
    if (forced) c.options.camera_class = CameraClass::kNonCentral;
    c.must_fail = true;
    c.allowed_failures = kDegenerateCodes;
    c.failure_phrases = {"one line", "degenerate", "null space"};
    RunCase(c);
  }
}

// All rays through one point (a central camera), but the class forced to non-central: the 6x6 system
// has a null space of dimension > 1 (MATH.md §3), and |t| is not observable.
TEST(DegenerateCatalogue, ThroughOnePointForcedNonCentral) {
  for (int seed = 0; seed < 3; ++seed) {
    SyntheticSceneOptions o;
    o.camera_class = CameraClass::kCentralFinite;
    o.num_correspondences = 60;
    o.random_local_frames = true;
    o.seed = 100 + seed;
    Case c = FromScene("through one point, forced non-central, seed " + std::to_string(seed), MakeSyntheticScene(o));
    c.options.camera_class = CameraClass::kNonCentral;
    c.must_fail = true;  // the non-central pose includes |t|, which central rays do not observe
    c.allowed_failures = kDegenerateCodes;
    c.failure_phrases = {"degenerate", "null space"};
    RunCase(c);
  }
}

// Coplanar rays (an epipolar-plane image): every ray of both views lies in the plane z = 0 and the
// motion keeps that plane. Any two coplanar lines meet, so every pair satisfies the epipolar constraint
// under any motion mapping the plane to itself: the pose is not determined.
TEST(DegenerateCatalogue, CoplanarRaysEpi) {
  for (bool central : {false, true}) {
    for (bool forced : {false, true}) {
      Random rng(7 + central);
      const double angle = 0.4;
      const Rigid3d truth(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                          Eigen::Vector3d(0.7, -0.3, 0.0));
      Case c;
      c.name = std::string("coplanar rays (EPI), ") + (central ? "central" : "non-central") +
               (forced ? ", forced non-central" : "");
      c.truth = truth;
      for (int i = 0; i < 50; ++i) {
        const Eigen::Vector3d point(rng.Uniform(-3.0, 3.0), rng.Uniform(4.0, 9.0), 0.0);
        const Eigen::Vector3d o1 = central ? Eigen::Vector3d::Zero()
                                           : Eigen::Vector3d(rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5), 0.0);
        const Eigen::Vector3d o2 = central ? Eigen::Vector3d::Zero()
                                           : Eigen::Vector3d(rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5), 0.0);
        const Eigen::Vector3d point2 = truth * point;
        c.rays1.emplace_back(o1, (point - o1).normalized());
        c.rays2.emplace_back(o2, (point2 - o2).normalized());
      }
      if (forced) c.options.camera_class = CameraClass::kNonCentral;
      c.must_fail = true;
      c.allowed_failures = kDegenerateCodes;
      c.failure_phrases = {"plane", "degenerate", "null space"};
      RunCase(c);
    }
  }
}

// Pure rotation (t = 0). Non-central: E = 0 but R is still determined by the 6x6 matrix, so a correct
// pose (R, t = 0) or a degenerate status. Central: E = 0 leaves the translation direction undefined, so
// a pose with a unit "direction" is wrong; rotation-only output is not part of the API: a status.
TEST(DegenerateCatalogue, PureRotation) {
  for (CameraClass cls : {CameraClass::kNonCentral, CameraClass::kAxialFinite, CameraClass::kCentralFinite}) {
    for (int seed = 0; seed < 3; ++seed) {
      SyntheticSceneOptions o;
      o.camera_class = cls;
      o.num_correspondences = 80;
      o.pure_rotation = true;  // t = 0 in the canonical frame, which is the local one here
      o.min_rotation_rad = 0.2;
      o.max_rotation_rad = 1.0;
      o.seed = 200 + seed;
      Case c = FromScene(std::string("pure rotation, ") + CameraClassName(cls) + ", seed " + std::to_string(seed),
                         MakeSyntheticScene(o));
      ASSERT_LT(c.truth.translation.norm(), 1e-12);
      c.allowed_failures = kDegenerateCodes;
      c.failure_phrases = {"pure rotation", "degenerate", "null space"};
      RunCase(c);
    }
  }
}

// Coincident axes: an axial camera moved along and about its own axis. The shift along the axis is
// unobservable (kTranslationAlongAxis); R and the transverse translation (zero) are.
TEST(DegenerateCatalogue, CoincidentAxes) {
  for (int seed = 0; seed < 3; ++seed) {
    Random rng(300 + seed);
    const SyntheticCamera camera = SyntheticCamera::Random(CameraClass::kAxialFinite, &rng);
    // Canonical frames: the axis is the z axis in both views.
    const Rigid3d truth(Eigen::AngleAxisd(rng.Uniform(0.3, 2.5), Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                        Eigen::Vector3d(0.0, 0.0, rng.Uniform(0.3, 1.0)));
    Case c;
    c.name = "coincident axes, seed " + std::to_string(seed);
    c.truth = truth;
    c.scene_depth = 6.0;
    while (c.rays1.size() < 60) {
      const Eigen::Vector3d point = rng.UnitVector3() * rng.Uniform(4.0, 9.0);
      Ray r1, r2;
      if (!camera.RayThrough(point, nullptr, &rng, &r1) || !camera.RayThrough(truth * point, nullptr, &rng, &r2)) {
        continue;
      }
      c.rays1.push_back(r1);
      c.rays2.push_back(r2);
    }
    c.allowed_failures = kDegenerateCodes;
    c.failure_phrases = {"axis", "degenerate", "null space"};
    RelativePoseReport report;
    const Status s = EstimateRelativePose(c.options, c.rays1, c.rays2, &report);
    if (s.ok()) {
      // The along-axis shift must be flagged, and what is observable must be right.
      const RelativePoseCandidate& best = *report.best();
      EXPECT_TRUE(best.unobservable & kTranslationAlongAxis) << c.name << ": along-axis shift not flagged";
      EXPECT_LT(RotationAngleBetween(best.cam2_from_cam1.rotation, truth.rotation) * kRadToDeg, kMaxRotationErrorDeg)
          << c.name;
      const Eigen::Vector3d axis = report.classification1.frame.canonical_from_local.rotation.row(2).transpose();
      const Eigen::Vector3d dt = best.cam2_from_cam1.translation - truth.translation;
      EXPECT_LT((dt - dt.dot(axis) * axis).norm(), kMaxRelativeTranslationError * truth.translation.norm())
          << c.name << ": transverse translation wrong";
    }
    RunCase(c);
  }
}

// Fewer than the minimal number of correspondences, for every class, detected and forced.
TEST(DegenerateCatalogue, FewerThanMinimal) {
  for (CameraClass cls : kAllCameraClasses) {
    for (bool forced : {false, true}) {
      for (int n : {0, 1, MinimalCorrespondences(cls) - 1}) {
        if (n < 0) continue;
        SyntheticSceneOptions o;
        o.camera_class = cls;
        o.num_correspondences = std::max(n, 1);
        o.seed = 400;
        const SyntheticScene scene = MakeSyntheticScene(o);
        Case c = FromScene(std::string("fewer than minimal, ") + CameraClassName(cls) + (forced ? " (forced)" : "") +
                               ", n = " + std::to_string(n),
                           scene);
        c.rays1.resize(n);
        c.rays2.resize(n);
        if (forced) c.options.camera_class = cls;
        c.must_fail = true;
        // Detection sees too few rays itself (underdetermined), or a very small set it calls degenerate.
        c.allowed_failures = {StatusCode::kUnderdetermined, StatusCode::kDegenerate};
        c.failure_phrases = {"too few", "degenerate"};
        RunCase(c);
      }
    }
  }
}

// The whole scene (ray origins, points, translation) scaled by 1e9 and by 1e-9: rotations are
// unchanged, translations scale; nothing may over- or underflow into a wrong pose.
TEST(DegenerateCatalogue, ExtremeScales) {
  for (double scale : {1e9, 1e-9}) {
    for (CameraClass cls : {CameraClass::kNonCentral, CameraClass::kAxialFinite, CameraClass::kXSlitFiniteFinite,
                            CameraClass::kCentralFinite, CameraClass::kCentralInfinite}) {
      SyntheticSceneOptions o;
      o.camera_class = cls;
      o.num_correspondences = 3 * MinimalCorrespondences(cls) + 10;
      o.random_local_frames = true;
      o.seed = 500;
      SyntheticScene scene = MakeSyntheticScene(o);
      for (Ray& r : scene.rays1) r.origin *= scale;
      for (Ray& r : scene.rays2) r.origin *= scale;
      for (Eigen::Vector3d& p : scene.points1) p *= scale;
      scene.cam2_from_cam1.translation *= scale;
      char tag[32];
      std::snprintf(tag, sizeof(tag), "%g", scale);
      Case c = FromScene(std::string("scale ") + tag + ", " + CameraClassName(cls), scene);
      c.allowed_failures = kDegenerateCodes;
      c.failure_phrases = {"degenerate", "null space", "scale"};
      const bool ok = RunCase(c);
      // These scenes are well posed: the scale alone must not make them fail.
      EXPECT_TRUE(ok) << c.name;
    }
  }
}

// 1e6 correspondences through the linear path: bounded time and memory, and the exact pose.
TEST(DegenerateCatalogue, MillionCorrespondencesLinear) {
  SyntheticSceneOptions o;
  o.camera_class = CameraClass::kNonCentral;
  o.num_correspondences = 1000000;
  o.seed = 600;
  const SyntheticScene scene = MakeSyntheticScene(o);
  RelativePoseReport report;
  const auto start = std::chrono::steady_clock::now();
  const Status s = EstimateRelativePose(RelativePoseOptions(), scene.rays1, scene.rays2, &report);
  const double seconds = SecondsSince(start);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(report.num_correspondences, 1000000);
  EXPECT_EQ(report.residuals.size(), 1000000u);
  EXPECT_LT(RotationAngleBetween(report.best()->cam2_from_cam1.rotation, scene.cam2_from_cam1.rotation) * kRadToDeg,
            kMaxRotationErrorDeg);
  EXPECT_LT((report.best()->cam2_from_cam1.translation - scene.cam2_from_cam1.translation).norm(),
            kMaxRelativeTranslationError * scene.cam2_from_cam1.translation.norm());
  std::printf("1e6 correspondences, linear non-central: %.2f s\n", seconds);
}

}  // namespace
}  // namespace ncsfm
