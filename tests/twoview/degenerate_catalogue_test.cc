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
#include "ncsfm/pose/pose_from_central_essential.h"
#include "ncsfm/testing/sanitizers.h"
#include "ncsfm/testing/synthetic_scene.h"
#include "ncsfm/twoview/estimate_relative_pose.h"
#include "ncsfm/twoview/estimate_relative_pose_robust.h"
#include "degenerate_scenes.h"

namespace ncsfm {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
// Noiseless data: a correct pose is exact up to round-off amplified by the conditioning.
constexpr double kMaxRotationErrorDeg = 1e-3;
constexpr double kMaxRelativeTranslationError = 1e-4;
// For t = 0 the translation error is measured against the scene's size (depth of the points).
constexpr double kMaxTranslationErrorPerDepth = 1e-5;
// The robust calls' work is bounded by max_iterations (checked); the wall-clock bound only catches hangs,
// generous enough for sanitizer builds on a loaded machine (a call takes < 1 s in Release).
constexpr int kRobustMaxIterations = 2000;
constexpr double kMaxSecondsPerCall = 60.0;

struct Case : testing_util::DegenerateScene {
  explicit Case(const testing_util::DegenerateScene& scene) : DegenerateScene(scene) {}
  RelativePoseOptions options;
  // Failure codes allowed, and a phrase the failure message must contain (any of them).
  std::vector<StatusCode> allowed_failures = {StatusCode::kDegenerate, StatusCode::kNoSolution};
  std::vector<std::string> failure_phrases;
  bool must_fail = false;   // no pose is defined at all (e.g. all rays identical)
};

// What a returned pose must satisfy, for the observable components of its class.
void ExpectCloseToTruth(const Case& c, const RelativePoseCandidate& best, const RelativePoseReport& report,
                        const std::string& who) {
  const Rigid3d& est = best.cam2_from_cam1;
  const CanonicalFrame& f1 = report.classification1.frame;
  const CanonicalFrame& f2 = report.classification2.frame;
  if (report.camera_class == CameraClass::kCentralInfinite) {
    // Orthographic: only (alpha, gamma, t_perp) are observable, up to the depth-reversal mirror
    // (alpha + pi, gamma + pi, -t_perp); compared in the canonical frames.
    CentralInfiniteObservables o_est, o_true;
    ASSERT_TRUE(CentralInfiniteObservablesFromPose(CanonicalPoseFromLocal(est, f1, f2), &o_est)) << who;
    ASSERT_TRUE(CentralInfiniteObservablesFromPose(CanonicalPoseFromLocal(c.truth, f1, f2), &o_true)) << who;
    auto wrap = [](double a) { return std::abs(std::remainder(a, 2.0 * M_PI)); };
    const double same = std::max(wrap(o_est.alpha - o_true.alpha), wrap(o_est.gamma - o_true.gamma));
    const double mirror = std::max(wrap(o_est.alpha - o_true.alpha - M_PI), wrap(o_est.gamma - o_true.gamma - M_PI));
    EXPECT_LT(std::min(same, mirror) * kRadToDeg, kMaxRotationErrorDeg) << who << ": OK with wrong alpha, gamma";
    const double t_perp_error =
        same <= mirror ? std::abs(o_est.t_perp - o_true.t_perp) : std::abs(o_est.t_perp + o_true.t_perp);
    EXPECT_LT(t_perp_error, kMaxRelativeTranslationError * c.truth.translation.norm()) << who << ": wrong t_perp";
    return;
  }
  EXPECT_LT(RotationAngleBetween(est.rotation, c.truth.rotation) * kRadToDeg, kMaxRotationErrorDeg)
      << who << ": OK with a wrong rotation";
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
    EXPECT_LT(AngleBetweenVectors(CanonicalPoseFromLocal(est, f1, f2).translation,
                                  CanonicalPoseFromLocal(c.truth, f1, f2).translation),
              kMaxRotationErrorDeg / kRadToDeg)
        << who << ": OK with a wrong translation direction";
    return;
  }
  if (best.unobservable & kTranslationAlongAxis) return;  // compared in CoincidentAxes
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
  EXPECT_LE(robust_report.num_trials, kRobustMaxIterations) << c.name;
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

// ---------------------------------------------------------------------------------------------------------

using testing_util::CoincidentAxesScene;
using testing_util::CoplanarRaysScene;
using testing_util::FewCorrespondencesScene;
using testing_util::IdenticalRaysScene;
using testing_util::PureRotationScene;
using testing_util::ScaledScene;
using testing_util::ThroughOnePointScene;

// All rays identical: one line, seen 40 times in each view. Nothing is determined.
TEST(DegenerateCatalogue, AllRaysIdentical) {
  for (bool forced : {false, true}) {
    Case c(IdenticalRaysScene(40));
    if (forced) {
      c.name += ", forced non-central";
      c.options.camera_class = CameraClass::kNonCentral;
    }
    c.must_fail = true;
    c.failure_phrases = {"one line", "null space"};
    RunCase(c);
  }
}

// All rays through one point (a central camera), but the class forced to non-central: the 6x6 system
// has a null space of dimension 10 (MATH.md §3), and |t| is not observable.
TEST(DegenerateCatalogue, ThroughOnePointForcedNonCentral) {
  for (int seed = 0; seed < 3; ++seed) {
    Case c(ThroughOnePointScene(60, seed));
    c.name += ", forced non-central";
    c.options.camera_class = CameraClass::kNonCentral;
    c.must_fail = true;  // the non-central pose includes |t|, which central rays do not observe
    c.failure_phrases = {"null space of dimension 10"};
    RunCase(c);
  }
}

// Coplanar rays (EPI), detected and forced to non-central, with origins spread in the plane or at one point.
TEST(DegenerateCatalogue, CoplanarRaysEpi) {
  for (bool central : {false, true}) {
    for (bool forced : {false, true}) {
      Case c(CoplanarRaysScene(central, 50, /*seed=*/0));
      if (forced) {
        c.name += ", forced non-central";
        c.options.camera_class = CameraClass::kNonCentral;
      }
      c.must_fail = true;
        c.failure_phrases = {"one plane", "null space"};
      RunCase(c);
    }
  }
}

// Pure rotation (t = 0). Non-central and axial: E = 0 but R is still determined by the reduced matrix,
// so a correct pose (R, t = 0) or a degenerate status. Central: E = 0 leaves the translation direction
// undefined, so a pose with a unit "direction" would be wrong: a status.
TEST(DegenerateCatalogue, PureRotation) {
  for (CameraClass cls : {CameraClass::kNonCentral, CameraClass::kAxialFinite, CameraClass::kCentralFinite}) {
    for (int seed = 0; seed < 3; ++seed) {
      Case c(PureRotationScene(cls, 80, seed));
      ASSERT_EQ(c.truth.translation.norm(), 0.0);
        c.failure_phrases = {"no translation", "null space"};
      const bool ok = RunCase(c);
      if (cls == CameraClass::kCentralFinite) {
        EXPECT_FALSE(ok) << c.name;
      }
    }
  }
}

// Coincident axes: the shift along the axis is unobservable (kTranslationAlongAxis); R and the transverse
// translation (zero) are observable and must be right.
TEST(DegenerateCatalogue, CoincidentAxes) {
  for (int seed = 0; seed < 3; ++seed) {
    Case c(CoincidentAxesScene(60, seed));
    c.failure_phrases = {"axis", "null space"};
    RelativePoseReport report;
    const Status s = EstimateRelativePose(c.options, c.rays1, c.rays2, &report);
    if (s.ok()) {
      const RelativePoseCandidate& best = *report.best();
      EXPECT_TRUE(best.unobservable & kTranslationAlongAxis) << c.name << ": along-axis shift not flagged";
      EXPECT_LT(RotationAngleBetween(best.cam2_from_cam1.rotation, c.truth.rotation) * kRadToDeg,
                kMaxRotationErrorDeg)
          << c.name;
      const Eigen::Vector3d axis = report.classification1.frame.canonical_from_local.rotation.row(2).transpose();
      const Eigen::Vector3d dt = best.cam2_from_cam1.translation - c.truth.translation;
      EXPECT_LT((dt - dt.dot(axis) * axis).norm(), kMaxRelativeTranslationError * c.truth.translation.norm())
          << c.name << ": transverse translation wrong";
      // The unobservable shift is chosen by cheirality (pose/axis_shift.h): every point in front.
      EXPECT_EQ(best.num_in_front, best.num_tested) << c.name;
    }
    // RANSAC scores hypotheses with angular errors, which see the shift through cheirality: with the shift
    // chosen by cheirality every noiseless correspondence is an inlier, and the consensus stops the sampling.
    RobustRelativePoseOptions robust;
    robust.two_view = c.options;
    RobustRelativePoseReport robust_report;
    const Status rs = EstimateRelativePoseRobust(robust, c.rays1, c.rays2, &robust_report);
    if (rs.ok()) {
      EXPECT_EQ(robust_report.num_inliers, 60) << c.name;
      EXPECT_LT(robust_report.num_trials, 1000) << c.name;
    }
    RunCase(c);
  }
}

// Fewer than the minimal number of correspondences (0, 1, minimal - 1), for every class, detected and forced.
TEST(DegenerateCatalogue, FewerThanMinimal) {
  for (CameraClass cls : kAllCameraClasses) {
    for (bool forced : {false, true}) {
      for (int n : {0, 1, MinimalCorrespondences(cls) - 1}) {
        Case c(FewCorrespondencesScene(cls, n));
        c.name = "fewer than minimal, " + c.name + (forced ? " (forced)" : "");
        if (forced) c.options.camera_class = cls;
        c.must_fail = true;
        // Detection needs ClassifyOptions::min_num_rays (8) rays itself; then the class's minimal count.
        c.allowed_failures = {StatusCode::kUnderdetermined};
        c.failure_phrases = {"too few"};
        RunCase(c);
      }
    }
  }
}

// The whole scene (ray origins, points, translation) scaled by 1e9 and by 1e-9: rotations are
// unchanged, translations scale; nothing may over- or underflow into a wrong pose or a wrong class.
TEST(DegenerateCatalogue, ExtremeScales) {
  for (double scale : {1e9, 1e-9}) {
    for (CameraClass cls : {CameraClass::kNonCentral, CameraClass::kAxialFinite, CameraClass::kXSlitFiniteFinite,
                            CameraClass::kCentralFinite, CameraClass::kCentralInfinite}) {
      Case c(ScaledScene(cls, scale, 3 * MinimalCorrespondences(cls) + 10));
        c.failure_phrases = {"null space"};
      // These scenes are well posed: the scale alone must not make them fail.
      EXPECT_TRUE(RunCase(c)) << c.name;
    }
  }
}

// 1e6 correspondences through the linear path: bounded time and memory, and the exact pose (1e5 under the
// sanitizers, where this size alone took 61 s: the same code paths, a tenth of the data).
TEST(DegenerateCatalogue, MillionCorrespondencesLinear) {
  const int n = testing_sanitizers::kUnderSanitizers ? 100000 : 1000000;
  SyntheticSceneOptions o;
  o.camera_class = CameraClass::kNonCentral;
  o.num_correspondences = n;
  o.seed = 600;
  const SyntheticScene scene = MakeSyntheticScene(o);
  RelativePoseReport report;
  const auto start = std::chrono::steady_clock::now();
  const Status s = EstimateRelativePose(RelativePoseOptions(), scene.rays1, scene.rays2, &report);
  const double seconds = SecondsSince(start);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_EQ(report.num_correspondences, n);
  EXPECT_EQ(report.residuals.size(), static_cast<size_t>(n));
  EXPECT_LT(RotationAngleBetween(report.best()->cam2_from_cam1.rotation, scene.cam2_from_cam1.rotation) * kRadToDeg,
            kMaxRotationErrorDeg);
  EXPECT_LT((report.best()->cam2_from_cam1.translation - scene.cam2_from_cam1.translation).norm(),
            kMaxRelativeTranslationError * scene.cam2_from_cam1.translation.norm());
  std::printf("%d correspondences, linear non-central: %.2f s\n", n, seconds);
}

}  // namespace
}  // namespace ncsfm
