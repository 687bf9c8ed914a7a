// ncsfm_calibrate: relative pose of a generalised camera from a ray-correspondence file.
//
//   ncsfm_calibrate --rays=FILE --out=RESULT.json
//
// Reads FILE (format 1, shared/RAYFILE.md), detects the camera class (or takes --camera_class),
// estimates the relative pose robustly (LO-MSAC over the class's linear solver, then least squares on
// the inliers), refines it on the inliers (gold standard: pose + points, angular errors from each ray's
// origin, with its covariance; correspondences the others contradict are set aside by the deletion test),
// re-decides the inliers under the refined pose and refines again until they settle, and writes RESULT.json
// atomically. The pose is cam2_from_cam1: X2 = R X1 + t.
//
// Exit codes: 0 success; 1 the data were read but no pose could be estimated (degenerate, too few
// inliers or correspondences), with the reason on stderr; 2 bad input or usage (unreadable file,
// format error as file:line: reason, bad flag value). On a non-zero exit no result file is written and
// an existing one is left untouched.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "ncsfm/io/ray_file.h"
#include "ncsfm/io/result_json.h"
#include "ncsfm/pose/angular_error.h"
#include "ncsfm/refine/refine_relative_pose.h"
#include "ncsfm/twoview/estimate_relative_pose_refined.h"
#include "ncsfm/twoview/estimate_relative_pose_robust.h"

DEFINE_string(rays, "", "Ray-correspondence file (format 1, see RAYFILE.md). Required.");
DEFINE_string(out, "", "Result JSON to write (atomically). Required.");
DEFINE_string(camera_class, "auto",
              "Camera class: auto (detect from the rays), central, axial, x-slit or non-central (the family; "
              "finite or infinite centre / axis is still detected), or a detailed class such as axial-finite.");
DEFINE_bool(ransac, true, "Robust estimation (LO-MSAC). false: linear least squares on all correspondences.");
DEFINE_bool(refine, true,
            "Refine the pose on the inliers: Ceres gold standard (pose + one point per correspondence, angular "
            "errors from each ray's origin), with the pose covariance in the result.");
DEFINE_double(threshold_deg, 0.25,
              "Inlier threshold: angular error in degrees measured from each ray's origin. 0.25 deg is about "
              "3.5 px at f = 800 px (3 sigma at 1 px noise per axis), suiting 1-2 px on common cameras.");
DEFINE_uint64(seed, 0, "Seed of the RANSAC sampler (fixed default: runs are reproducible).");
DEFINE_int32(max_iterations, 100000, "Maximum number of RANSAC samples.");

namespace {

constexpr int kExitNoPose = 1;
constexpr int kExitBadInput = 2;
constexpr double kRadToDeg = 180.0 / M_PI;
constexpr const char* kVersion = "ncsfm_calibrate 0.1.0";

double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// The classes a --camera_class value allows, most specific first; empty optional = detect.
bool ParseClassFlag(const std::string& value, std::vector<ncsfm::CameraClass>* classes) {
  using ncsfm::CameraClass;
  classes->clear();
  if (value == "auto") return true;
  if (value == "central") {
    *classes = {CameraClass::kCentralFinite, CameraClass::kCentralInfinite};
  } else if (value == "axial") {
    *classes = {CameraClass::kAxialFinite, CameraClass::kAxialInfinite};
  } else if (value == "x-slit") {
    *classes = {CameraClass::kXSlitFiniteFinite, CameraClass::kXSlitFiniteInfinite};
  } else if (value == "non-central") {
    *classes = {CameraClass::kNonCentral};
  } else if (const auto c = ncsfm::CameraClassFromName(value)) {
    *classes = {*c};
  } else {
    return false;
  }
  return true;
}

std::vector<std::string> UnobservableNames(unsigned flags) {
  std::vector<std::string> names;
  if (flags & ncsfm::kTranslationScale) names.push_back("translation_scale");
  if (flags & ncsfm::kTranslationAlongAxis) names.push_back("translation_along_axis");
  if (flags & ncsfm::kRotationAboutInfiniteAxis) names.push_back("rotation_about_infinite_axis");
  if (flags & ncsfm::kTranslationTransverse) names.push_back("translation_transverse");
  if (flags & ncsfm::kRotationTwofold) names.push_back("rotation_twofold");
  return names;
}

// Runs the estimation for one class choice (or detection when `forced` is empty).
ncsfm::Status Estimate(const ncsfm::RayCorrespondences& data, std::optional<ncsfm::CameraClass> forced,
                       ncsfm::RobustRelativePoseReport* report) {
  ncsfm::RobustRelativePoseOptions options;
  options.two_view.camera_class = forced;
  options.ransac.max_error = FLAGS_threshold_deg / kRadToDeg;
  options.ransac.random_seed = FLAGS_seed;
  options.ransac.max_iterations = FLAGS_max_iterations;
  if (FLAGS_ransac) return ncsfm::EstimateRelativePoseRobust(options, data.rays1, data.rays2, report);
  // Linear least squares on everything; every correspondence counts as an inlier.
  *report = ncsfm::RobustRelativePoseReport();
  const ncsfm::Status s = ncsfm::EstimateRelativePose(options.two_view, data.rays1, data.rays2, &report->two_view);
  if (!s.ok()) return s;
  report->inlier_mask.assign(data.rays1.size(), 1);
  report->num_inliers = static_cast<int>(data.rays1.size());
  // RANSAC's residual (orthographic cameras observe no depth: there the unsigned angular gap).
  const ncsfm::Rigid3d& pose = report->two_view.best()->cam2_from_cam1;
  for (size_t i = 0; i < data.rays1.size(); ++i) {
    report->angular_errors_rad.push_back(report->two_view.camera_class == ncsfm::CameraClass::kCentralInfinite
                                             ? ncsfm::UnsignedAngularGap(pose, data.rays1[i], data.rays2[i])
                                             : ncsfm::AngularError(pose, data.rays1[i], data.rays2[i]));
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  gflags::SetUsageMessage(
      "relative pose of a generalised camera from ray correspondences\n"
      "  ncsfm_calibrate --rays=FILE --out=RESULT.json [--camera_class=auto] [--ransac=true|false] "
      "[--refine=true|false]\n"
      "Exit codes: 0 success, 1 no pose could be estimated, 2 bad input or usage.");
  gflags::SetVersionString(kVersion);
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  const auto start = std::chrono::steady_clock::now();

  auto usage_error = [](const std::string& message) {
    std::fprintf(stderr, "ncsfm_calibrate: %s\n", message.c_str());
    return kExitBadInput;
  };
  if (argc > 1) return usage_error(std::string("unexpected argument '") + argv[1] + "'");
  if (FLAGS_rays.empty()) return usage_error("--rays=FILE is required (see --help)");
  if (FLAGS_out.empty()) return usage_error("--out=RESULT.json is required");
  std::vector<ncsfm::CameraClass> classes;
  if (!ParseClassFlag(FLAGS_camera_class, &classes)) {
    return usage_error("--camera_class must be auto, central, axial, x-slit or non-central (or a detailed "
                       "class such as axial-finite), got '" + FLAGS_camera_class + "'");
  }
  if (!(FLAGS_threshold_deg > 0.0) || !std::isfinite(FLAGS_threshold_deg) || FLAGS_threshold_deg >= 90.0) {
    return usage_error("--threshold_deg must be in (0, 90)");
  }
  if (FLAGS_max_iterations < 1) return usage_error("--max_iterations must be >= 1");

  ncsfm::RayCorrespondences data;
  std::string error;
  if (!ncsfm::ReadRayFile(FLAGS_rays, &data, &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitBadInput;
  }
  const double read_ms = MillisecondsSince(start);
  VLOG(1) << "read " << data.rays1.size() << " correspondences from " << FLAGS_rays
          << (data.camera_hint() ? " (file hint: " + *data.camera_hint() + ")" : std::string());

  // Too few rays to detect the class: the file's "# camera:" hint, if any, names it instead.
  const int min_rays_to_detect = ncsfm::ClassifyOptions().min_num_rays;
  if (classes.empty() && static_cast<int>(data.rays1.size()) < min_rays_to_detect) {
    if (data.camera_hint() && ParseClassFlag(*data.camera_hint(), &classes) && !classes.empty()) {
      VLOG(1) << "too few rays to detect the class; using the file's hint " << *data.camera_hint();
    } else {
      std::fprintf(stderr,
                   "ncsfm_calibrate: %s: no pose: too few correspondences to detect the camera class (needs %d, "
                   "got %zu; or give --camera_class)\n",
                   FLAGS_rays.c_str(), min_rays_to_detect, data.rays1.size());
      return kExitNoPose;
    }
  }
  const auto estimate_start = std::chrono::steady_clock::now();
  ncsfm::RobustRelativePoseReport report;
  ncsfm::Status status;
  if (classes.empty()) {
    status = Estimate(data, std::nullopt, &report);
  } else {
    for (ncsfm::CameraClass c : classes) {
      status = Estimate(data, c, &report);
      if (status.ok() || status.code() == ncsfm::StatusCode::kUnderdetermined) break;
    }
  }
  const double estimate_ms = MillisecondsSince(estimate_start);
  if (!status.ok()) {
    std::fprintf(stderr, "ncsfm_calibrate: %s: no pose: %s\n", FLAGS_rays.c_str(), status.message().c_str());
    return status.code() == ncsfm::StatusCode::kInvalidArgument ? kExitBadInput : kExitNoPose;
  }
  const ncsfm::RelativePoseReport& tv = report.two_view;
  const ncsfm::RelativePoseCandidate& best = *tv.best();
  ncsfm::Rigid3d pose = best.cam2_from_cam1;

  std::vector<char> inlier_mask = report.inlier_mask;
  std::vector<double> errors_rad = report.angular_errors_rad;
  double refine_ms = 0.0;
  std::string refine_message = "not refined";
  std::optional<Eigen::Matrix<double, 6, 6>> covariance;
  unsigned unobservable = best.unobservable;
  if (FLAGS_refine) {
    const auto refine_start = std::chrono::steady_clock::now();
    // Gold standard on the inliers, with the deletion test (a mismatch that fits the pose but alone fixes a
    // weakly observed direction is set aside), the inliers re-decided under the refined pose and refined again.
    ncsfm::InlierRefinementOptions refine_options;
    refine_options.max_error = FLAGS_threshold_deg / kRadToDeg;
    ncsfm::InlierRefinementReport refined;
    ncsfm::RefineRelativePoseOnInliers(refine_options, data.rays1, data.rays2, tv.camera_class, pose, inlier_mask,
                                       &refined);
    if (refined.refined) {
      pose = refined.cam2_from_cam1;
      unobservable |= refined.refinement.unobservable;
      if (refined.refinement.has_covariance) covariance = refined.refinement.covariance.covariance;
      inlier_mask = refined.inlier_mask;
      errors_rad = refined.angular_errors_rad;
      refine_message = "refined (" + refined.refinement.termination_type + ", " +
                       std::to_string(refined.refinement.num_iterations) + " iterations, " +
                       std::to_string(refined.num_refinement_rounds) + " rounds, " +
                       std::to_string(refined.rejected.size()) + " set aside by the deletion test)";
    }
    if (!refined.refine_status.ok()) {
      refine_message = (refined.refined ? refine_message + "; a later refinement failed: "
                                        : std::string("refinement failed, linear estimate kept: ")) +
                       refined.refine_status.message();
      LOG(WARNING) << refine_message;
    }
    refine_ms = MillisecondsSince(refine_start);
  }

  ncsfm::CalibrationResult result;
  result.SetCameraClass(tv.camera_class);
  result.set_cam2_from_cam1(pose);
  result.num_correspondences = static_cast<int>(data.rays1.size());
  double sum_sq = 0.0;
  for (size_t i = 0; i < inlier_mask.size(); ++i) {
    if (!inlier_mask[i]) continue;
    result.inliers.push_back(static_cast<int>(i));
    sum_sq += errors_rad[i] * errors_rad[i];
  }
  result.num_inliers = static_cast<int>(result.inliers.size());
  result.rms_angular_error_deg =
      result.num_inliers > 0 ? std::sqrt(sum_sq / result.num_inliers) * kRadToDeg : 0.0;
  result.translation_scale_observable = ncsfm::IsScaleObservable(tv.camera_class);
  result.unobservable = UnobservableNames(unobservable);
  result.covariance = covariance;
  if (tv.essential.matrix.size() > 0 && tv.essential.matrix.allFinite()) result.reduced_essential = tv.essential.matrix;
  if (tv.camera_class == ncsfm::CameraClass::kXSlitFiniteFinite ||
      tv.camera_class == ncsfm::CameraClass::kXSlitFiniteInfinite) {
    ncsfm::CalibrationResult::XSlit x;
    x.w1 = tv.classification1.frame.w;
    x.y1 = tv.classification1.frame.y;
    x.w2 = tv.classification2.frame.w;
    x.y2 = tv.classification2.frame.y;
    result.xslit = x;
  }
  result.timings_ms["read"] = read_ms;
  result.timings_ms["estimate"] = estimate_ms;
  result.timings_ms["refine"] = refine_ms;
  result.timings_ms["total"] = MillisecondsSince(start);
  result.version = kVersion;
  result.message = (FLAGS_ransac ? "robust estimate (" + std::to_string(report.num_trials) + " samples)"
                                 : std::string("linear least-squares estimate")) +
                   ", " + refine_message;
  if (!ncsfm::WriteCalibrationResult(FLAGS_out, result, &error)) {
    std::fprintf(stderr, "ncsfm_calibrate: cannot write result: %s\n", error.c_str());
    return kExitBadInput;
  }

  std::printf("class: %s (%dx%d essential matrix)\n", ncsfm::CameraClassName(tv.camera_class), tv.essential_size,
              tv.essential_size);
  std::printf("inliers: %d of %d\n", result.num_inliers, result.num_correspondences);
  std::printf("rotation (cam2_from_cam1, X2 = R X1 + t):\n");
  for (int r = 0; r < 3; ++r) {
    std::printf("  [% .6f % .6f % .6f]   t%c = % .6f\n", pose.rotation(r, 0), pose.rotation(r, 1),
                pose.rotation(r, 2), "xyz"[r], pose.translation(r));
  }
  if (!result.unobservable.empty()) {
    std::printf("not observable:");
    for (const std::string& u : result.unobservable) std::printf(" %s", u.c_str());
    std::printf("\n");
  }
  std::printf("RMS angular error over inliers: %.4f deg\n", result.rms_angular_error_deg);
  std::printf("%s\n", refine_message.c_str());
  std::printf("time: %.1f ms (read %.1f, estimate %.1f, refine %.1f)\n", result.timings_ms["total"], read_ms,
              estimate_ms, refine_ms);
  std::printf("result written to %s\n", FLAGS_out.c_str());
  return 0;
}
