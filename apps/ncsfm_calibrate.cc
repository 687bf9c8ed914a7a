// ncsfm_calibrate: relative pose of a generalised camera from ray correspondences.
//
//   ncsfm_calibrate --rays=FILE --out=RESULT.json
//   ncsfm_calibrate --matches=FILE --camera1=CAM.json [--camera2=CAM.json] --out=RESULT.json
//
// Reads the correspondences (a ray file, format 1 of shared/RAYFILE.md, or pixel matches through camera
// files: apps/calibrate_input.h), detects the camera class (or takes --camera_class), estimates the relative
// pose robustly (LO-MSAC over small-sample hypotheses, then least squares on the inliers), refines it on the
// inliers (Ceres: gold standard, pose + points, angular errors from each ray's origin, or pose-only Sampson
// errors for large inlier sets, with its covariance; correspondences the others contradict are set aside by
// the deletion test), re-decides the inliers under the refined pose and refines again until they settle, and
// writes RESULT.json atomically. The pose is cam2_from_cam1: X2 = R X1 + t.
//
// Large inputs: RANSAC runs on a seeded random subsample of --ransac_subsample correspondences (the class is
// detected there too); every correspondence is then scored under that pose, and the refinement uses every
// inlier. So the time is O(subsample x samples + N x refinement iterations) and the memory O(N).
//
// Exit codes: 0 success; 1 the data were read but no pose could be estimated (degenerate, too few
// inliers or correspondences), with the reason on stderr; 2 bad input or usage (unreadable file,
// format error as file:line: reason, bad camera file, bad flag value). On a non-zero exit no result file
// is written and an existing one is left untouched.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "apps/calibrate_input.h"
#include "apps/flag_check.h"
#include "ncsfm/io/result_json.h"
#include "ncsfm/pose/angular_error.h"
#include "ncsfm/refine/refine_relative_pose.h"
#include "ncsfm/twoview/estimate_relative_pose_refined.h"
#include "ncsfm/twoview/estimate_relative_pose_robust.h"
#include "ncsfm/util/random.h"

DEFINE_string(rays, "", "Input: ray-correspondence file (format 1, see RAYFILE.md). Give --rays or --matches.");
DEFINE_string(matches, "",
              "Input: pixel-match file, 'x1 y1 x2 y2' per line (io/match_file.h), turned into rays by the camera "
              "files --camera1 / --camera2. Every pixel must lie in its camera's image and have a ray there, "
              "else the input is refused (exit 2, file:line). Give --rays or --matches.");
DEFINE_string(camera1, "", "With --matches: camera file (JSON, camera/camera_file.h) of view 1. Required there.");
DEFINE_string(camera2, "", "With --matches: camera file of view 2 (default: --camera1, the same camera).");
DEFINE_string(out, "", "Result JSON to write (atomically; untouched on failure). Required.");
DEFINE_string(camera_class, "auto",
              "Camera class: auto (detect from the rays), central, axial, x-slit or non-central (the family; "
              "finite or infinite centre / axis is still detected), or a detailed class such as axial-finite.");
DEFINE_bool(ransac, true, "Robust estimation (LO-MSAC). false: linear least squares on all correspondences.");
DEFINE_int32(ransac_subsample, 20000,
             "RANSAC (and class detection) on a seeded random subsample of this many correspondences when there "
             "are more; all of them are then scored and refined. 0: always use every correspondence.");
DEFINE_bool(refine, true,
            "Refine the pose on the inliers (Ceres, Huber loss at threshold / 3), with the pose covariance in the "
            "result.");
DEFINE_string(refine_mode, "auto",
              "Refinement cost: gold_standard (pose + one point per correspondence, angular errors from each ray's "
              "origin: maximum likelihood), sampson (pose only, first-order angular errors: as accurate to first "
              "order, several times faster and smaller), or auto (gold_standard up to --gold_standard_max_inliers "
              "inliers, sampson beyond: there one refinement, without the deletion test or inlier rounds).");
DEFINE_int32(gold_standard_max_inliers, 100000, "With --refine_mode=auto: the largest inlier count refined by the "
             "gold standard.");
DEFINE_double(threshold_deg, 0.25,
              "Inlier threshold: angular error in degrees measured from each ray's origin. 0.25 deg is about "
              "3.5 px at f = 800 px (3 sigma at 1 px noise per axis), suiting 1-2 px on common cameras.");
DEFINE_bool(planar_scene, true,
            "With --ransac and gold-standard refinement: if a plane explains at least half of the refined inliers "
            "(a calibration board, a wall), refine again with the scene points confined to it; kept if it keeps "
            "90% as many inliers, fits them, and no points in depth fit its pose; the result then has "
            "\"scene_plane\" (twoview/estimate_relative_pose_refined.h, RefineOnScenePlane). The plane constrains "
            "each correspondence twice instead of once.");
DEFINE_uint64(seed, 0, "Seed of the RANSAC sampler and the subsample (fixed default: runs are reproducible).");
DEFINE_int32(max_iterations, 100000, "Maximum number of RANSAC samples.");

namespace {

constexpr int kExitNoPose = 1;
constexpr int kExitBadInput = 2;
constexpr double kRadToDeg = 180.0 / M_PI;
constexpr const char* kVersion = "ncsfm_calibrate 0.2.0";

double MillisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// The classes a --camera_class value allows, most specific first; empty = detect.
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
ncsfm::Status Estimate(const std::vector<ncsfm::Ray>& rays1, const std::vector<ncsfm::Ray>& rays2,
                       std::optional<ncsfm::CameraClass> forced, ncsfm::RobustRelativePoseReport* report) {
  ncsfm::RobustRelativePoseOptions options;
  options.two_view.camera_class = forced;
  options.ransac.max_error = FLAGS_threshold_deg / kRadToDeg;
  options.ransac.random_seed = FLAGS_seed;
  options.ransac.max_iterations = FLAGS_max_iterations;
  if (FLAGS_ransac) return ncsfm::EstimateRelativePoseRobust(options, rays1, rays2, report);
  // Linear least squares on everything; every correspondence counts as an inlier.
  *report = ncsfm::RobustRelativePoseReport();
  const ncsfm::Status s = ncsfm::EstimateRelativePose(options.two_view, rays1, rays2, &report->two_view);
  if (!s.ok()) return s;
  report->inlier_mask.assign(rays1.size(), 1);
  report->num_inliers = static_cast<int>(rays1.size());
  return s;
}

// A seeded uniform subsample of m of the n indices (partial Fisher-Yates), in increasing order.
std::vector<int> Subsample(int n, int m, uint64_t seed) {
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  ncsfm::Random rng(seed);
  for (int i = 0; i < m; ++i) std::swap(all[i], all[i + static_cast<int>(rng.UniformInt(n - i))]);
  all.resize(m);
  std::sort(all.begin(), all.end());
  return all;
}

// The flags' combinations and values; *classes from --camera_class (empty: detect).
bool CheckFlags(std::vector<ncsfm::CameraClass>* classes, std::string* error) {
  auto fail = [error](const std::string& message) {
    *error = message;
    return false;
  };
  if (FLAGS_rays.empty() == FLAGS_matches.empty()) {
    return fail("give exactly one input: --rays=FILE or --matches=FILE --camera1=CAM.json (see --help)");
  }
  if (!FLAGS_matches.empty() && FLAGS_camera1.empty()) return fail("--matches needs --camera1=CAM.json");
  if (FLAGS_matches.empty() && !(FLAGS_camera1.empty() && FLAGS_camera2.empty())) {
    return fail("--camera1 / --camera2 apply to --matches only");
  }
  if (FLAGS_out.empty()) return fail("--out=RESULT.json is required");
  if (!ParseClassFlag(FLAGS_camera_class, classes)) {
    return fail("--camera_class must be auto, central, axial, x-slit or non-central (or a detailed class such as "
                "axial-finite), got '" + FLAGS_camera_class + "'");
  }
  if (!(FLAGS_threshold_deg > 0.0) || !std::isfinite(FLAGS_threshold_deg) || FLAGS_threshold_deg >= 90.0) {
    return fail("--threshold_deg must be in (0, 90)");
  }
  if (FLAGS_max_iterations < 1) return fail("--max_iterations must be >= 1");
  if (FLAGS_ransac_subsample < 0) return fail("--ransac_subsample must be >= 0");
  if (FLAGS_refine_mode != "auto" && FLAGS_refine_mode != "gold_standard" && FLAGS_refine_mode != "sampson") {
    return fail("--refine_mode must be auto, gold_standard or sampson, got '" + FLAGS_refine_mode + "'");
  }
  if (FLAGS_gold_standard_max_inliers < 0) return fail("--gold_standard_max_inliers must be >= 0");
  return true;
}

struct Refinement {
  ncsfm::InlierRefinementReport report;
  std::string message;  // for the summary and the result file
  bool gold_standard = false;
};

// RefineRelativePoseOnInliers (twoview/estimate_relative_pose_refined.h): the deletion test sets aside
// correspondences the others contradict, and (with RANSAC) the inliers are re-decided under the refined pose
// and refined again until they settle. Gold standard, or Sampson for large inlier sets (--refine_mode).
Refinement RefineOnInliers(const ncsfm::internal::CalibrationInput& data, const std::vector<char>& inlier_mask,
                           ncsfm::CameraClass camera_class, const ncsfm::Rigid3d& pose) {
  const int num_in = static_cast<int>(std::count(inlier_mask.begin(), inlier_mask.end(), 1));
  ncsfm::InlierRefinementOptions options;
  const bool sampson =
      FLAGS_refine_mode == "sampson" || (FLAGS_refine_mode == "auto" && num_in > FLAGS_gold_standard_max_inliers);
  options.refine.mode = sampson ? ncsfm::RefineMode::kSampson : ncsfm::RefineMode::kGoldStandard;
  options.max_error = FLAGS_threshold_deg / kRadToDeg;
  // Without RANSAC every correspondence is used: one refinement, no re-decided inliers.
  if (!FLAGS_ransac) options.max_refinement_rounds = 1;
  // Large inlier sets (the Sampson path of auto): one refinement without the deletion test. With more than
  // --gold_standard_max_inliers correspondences no single one carries a noticeable share of the information,
  // while each rejection and each inlier round costs a full re-solve (measured at 10^6 rows, 30% outliers:
  // 3 rounds and 11 rejections took 77 s of the 79 s run).
  if (sampson && FLAGS_refine_mode == "auto") {
    options.max_refinement_rounds = 1;
    options.refine.deletion_test_alpha = 0.0;
  }
  Refinement r;
  r.gold_standard = !sampson;
  const ncsfm::Status status =
      ncsfm::RefineRelativePoseOnInliers(options, data.rays1, data.rays2, camera_class, pose, inlier_mask, &r.report);
  const char* mode_name = sampson ? "Sampson" : "gold standard";
  if (!status.ok() || !r.report.refined) {
    r.message = "refinement failed, linear estimate kept: " +
                (status.ok() ? r.report.refine_status.message() : status.message());
    LOG(WARNING) << r.message;
    return r;
  }
  const ncsfm::RefineResult& f = r.report.refinement;
  r.message = std::string("refined (") + f.termination_type + ", " + std::to_string(f.num_iterations) +
              " iterations, " + mode_name + ", " + std::to_string(r.report.num_refinement_rounds) + " rounds, " +
              std::to_string(r.report.num_inliers) + " inliers, " + std::to_string(r.report.rejected.size()) +
              " set aside by the deletion test)";
  if (!r.report.refine_status.ok()) r.message += "; a later refinement failed: " + r.report.refine_status.message();
  VLOG(1) << mode_name << " refinement on " << r.report.num_inliers << " inliers (last of "
          << r.report.num_refinement_rounds << " rounds): " << f.termination_type << " after " << f.num_iterations
          << " iterations, cost " << f.initial_cost << " -> " << f.final_cost << " rad^2, setup "
          << 1e3 * f.setup_time_s << " ms, solve " << 1e3 * f.solve_time_s << " ms, covariance "
          << 1e3 * f.covariance_time_s << " ms"
          << (f.has_covariance ? std::string() : " (no covariance: " + f.covariance_message + ")");
  return r;
}

// The short human summary on stdout.
void PrintSummary(const ncsfm::CalibrationResult& result, const ncsfm::RelativePoseReport& tv,
                  const std::string& how) {
  const ncsfm::Rigid3d pose = result.cam2_from_cam1();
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
  if (result.scene_plane) {
    const Eigen::Vector3d& n = result.scene_plane->normal;
    std::printf("scene plane (view 1, n . X = d): n = (%.6f, %.6f, %.6f), d = %.6f\n", n.x(), n.y(), n.z(),
                result.scene_plane->distance);
  }
  std::printf("RMS angular error over inliers: %.4f deg\n", result.rms_angular_error_deg);
  std::printf("%s\n", how.c_str());
  const auto ms = [&result](const char* stage) { return result.timings_ms.at(stage); };
  std::printf("time: %.1f ms (read %.1f, estimate %.1f, score %.1f, refine %.1f)\n", ms("total"), ms("read"),
              ms("estimate"), ms("score"), ms("refine"));
  std::printf("result written to %s\n", FLAGS_out.c_str());
}

bool HasArgument(int argc, char** argv, const std::string& flag) {
  for (int i = 1; i < argc; ++i) {
    if (argv[i] == flag || argv[i] == flag.substr(1)) return true;
  }
  return false;
}

void LogClassification(const char* view, const ncsfm::RayClassification& c) {
  VLOG(1) << view << ": " << ncsfm::CameraClassName(c.camera_class) << ", null space dimension "
          << c.null_space_dimension << ", singular values (RMS per ray) " << c.singular_values.transpose()
          << ", fit residual " << c.fit_residual;
}

}  // namespace

int main(int argc, char** argv) {
  gflags::SetUsageMessage(
      "relative pose of a generalised camera from ray correspondences or pixel matches\n"
      "  ncsfm_calibrate --rays=FILE --out=RESULT.json [flags]\n"
      "  ncsfm_calibrate --matches=FILE --camera1=CAM.json [--camera2=CAM.json] --out=RESULT.json [flags]\n"
      "Writes RESULT.json (shared/RAYFILE.md: class, cam2_from_cam1 with X2 = R X1 + t, inliers, RMS angular\n"
      "error, covariance, timings) and a short summary on stdout; --v=1 logs each stage on stderr.\n"
      "Exit codes: 0 success, 1 no pose could be estimated, 2 bad input or usage.");
  gflags::SetVersionString(kVersion);
  auto usage_error = [](const std::string& message) {
    std::fprintf(stderr, "ncsfm_calibrate: %s\n", message.c_str());
    return kExitBadInput;
  };
  bool help = false;
  std::string error;
  if (!ncsfm::internal::CheckCommandLine(argc, argv, &help, &error)) return usage_error(error + " (see --help)");
  if (help && !HasArgument(argc, argv, "--helpfull")) {
    gflags::ShowUsageWithFlagsRestrict(argv[0], "apps/ncsfm_calibrate");
    std::printf("\n  Logging (glog): --v=1 logs the classification of each view (singular values, null space\n"
                "    dimension), the RANSAC samples and local optimisations, the refinement and the time of each\n"
                "    stage on stderr; --v=2 adds the libraries' level-1 logs (Ceres). --helpfull lists every library\n"
                "    flag.\n");
    return 0;
  }
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  // --v=N: this tool's detail at N >= 1; the libraries' (Ceres' solver internals) only from N >= 2, at N - 1.
  const int verbosity = FLAGS_v;
  FLAGS_v = std::max(0, verbosity - 1);
  google::SetVLOGLevel("ncsfm_calibrate", verbosity);
  const auto start = std::chrono::steady_clock::now();

  if (argc > 1) return usage_error(std::string("unexpected argument '") + argv[1] + "'");
  std::vector<ncsfm::CameraClass> classes;
  if (!CheckFlags(&classes, &error)) return usage_error(error);

  const std::string& input_name = FLAGS_rays.empty() ? FLAGS_matches : FLAGS_rays;
  ncsfm::internal::CalibrationInput data;
  const bool read_ok = FLAGS_rays.empty()
                           ? ncsfm::internal::LoadMatchInput(FLAGS_matches, FLAGS_camera1, FLAGS_camera2, &data, &error)
                           : ncsfm::internal::LoadRayInput(FLAGS_rays, &data, &error);
  if (!read_ok) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitBadInput;
  }
  const double read_ms = MillisecondsSince(start);
  const int n = static_cast<int>(data.rays1.size());
  VLOG(1) << "read " << n << " correspondences from " << data.description
          << (data.camera_hint ? " (class hint: " + *data.camera_hint + ")" : std::string()) << " in " << read_ms
          << " ms";

  // Too few rays to detect the class: the input's hint, if any, names it instead.
  const int min_rays_to_detect = ncsfm::ClassifyOptions().min_num_rays;
  if (classes.empty() && n < min_rays_to_detect) {
    if (data.camera_hint && ParseClassFlag(*data.camera_hint, &classes) && !classes.empty()) {
      VLOG(1) << "too few rays to detect the class; using the input's hint " << *data.camera_hint;
    } else {
      std::fprintf(stderr,
                   "ncsfm_calibrate: %s: no pose: too few correspondences to detect the camera class (needs %d, "
                   "got %d; or give --camera_class)\n",
                   input_name.c_str(), min_rays_to_detect, n);
      return kExitNoPose;
    }
  }

  // RANSAC (and detection) on a subsample of a large input.
  const bool subsampled = FLAGS_ransac && FLAGS_ransac_subsample > 0 && n > FLAGS_ransac_subsample;
  std::vector<ncsfm::Ray> sub1, sub2;
  if (subsampled) {
    for (int i : Subsample(n, FLAGS_ransac_subsample, FLAGS_seed)) {
      sub1.push_back(data.rays1[i]);
      sub2.push_back(data.rays2[i]);
    }
    VLOG(1) << "RANSAC on a random subsample of " << sub1.size() << " of " << n << " correspondences";
  }
  const std::vector<ncsfm::Ray>& est1 = subsampled ? sub1 : data.rays1;
  const std::vector<ncsfm::Ray>& est2 = subsampled ? sub2 : data.rays2;
  const auto estimate_start = std::chrono::steady_clock::now();
  ncsfm::RobustRelativePoseReport report;
  ncsfm::Status status;
  if (classes.empty()) {
    status = Estimate(est1, est2, std::nullopt, &report);
  } else {
    for (ncsfm::CameraClass c : classes) {
      status = Estimate(est1, est2, c, &report);
      VLOG(1) << "class " << ncsfm::CameraClassName(c) << ": " << status.ToString();
      if (status.ok() || status.code() == ncsfm::StatusCode::kUnderdetermined) break;
    }
  }
  const double estimate_ms = MillisecondsSince(estimate_start);
  if (!status.ok()) {
    std::fprintf(stderr, "ncsfm_calibrate: %s: no pose: %s\n", input_name.c_str(), status.message().c_str());
    return status.code() == ncsfm::StatusCode::kInvalidArgument ? kExitBadInput : kExitNoPose;
  }
  const ncsfm::RelativePoseReport& tv = report.two_view;
  const ncsfm::RelativePoseCandidate& best = *tv.best();
  ncsfm::Rigid3d pose = best.cam2_from_cam1;
  LogClassification("view 1", tv.classification1);
  LogClassification("view 2", tv.classification2);
  VLOG(1) << "class " << ncsfm::CameraClassName(tv.camera_class) << " (" << tv.essential_size << "x"
          << tv.essential_size << " essential matrix), " << tv.candidates.size() << " pose candidate(s); "
          << (FLAGS_ransac ? "LO-MSAC: " + std::to_string(report.num_trials) + " samples, " +
                                 std::to_string(report.num_local_optimizations) + " local optimisations, " +
                                 std::to_string(report.num_inliers) + " of " + std::to_string(est1.size()) +
                                 " inliers"
                           : std::string("linear least squares on all correspondences"))
          << " in " << estimate_ms << " ms";

  // Angular error of every correspondence under a pose (orthographic cameras observe no depth: there
  // the unsigned angular gap between the rays, as in RANSAC).
  const double threshold_rad = FLAGS_threshold_deg / kRadToDeg;
  std::vector<double> errors_rad(n);
  std::vector<char> inlier_mask(n);
  auto score = [&](const ncsfm::Rigid3d& p) {
    int count = 0;
    for (int i = 0; i < n; ++i) {
      errors_rad[i] = tv.camera_class == ncsfm::CameraClass::kCentralInfinite
                          ? ncsfm::UnsignedAngularGap(p, data.rays1[i], data.rays2[i])
                          : ncsfm::AngularError(p, data.rays1[i], data.rays2[i]);
      inlier_mask[i] = errors_rad[i] < threshold_rad;
      count += inlier_mask[i];
    }
    return count;
  };
  const auto score_start = std::chrono::steady_clock::now();
  if (FLAGS_ransac) {
    const int count = score(pose);
    VLOG(1) << "scored all " << n << " correspondences: " << count << " inliers";
  } else {
    score(pose);
    inlier_mask.assign(n, 1);  // least squares on everything: every correspondence is an inlier
  }
  const double score_ms = MillisecondsSince(score_start);

  double refine_ms = 0.0;
  std::string refine_message = "not refined";
  std::optional<Eigen::Matrix<double, 6, 6>> covariance;
  unsigned unobservable = best.unobservable;
  std::optional<ncsfm::CalibrationResult::Plane> scene_plane;
  if (FLAGS_refine) {
    const auto refine_start = std::chrono::steady_clock::now();
    Refinement refined = RefineOnInliers(data, inlier_mask, tv.camera_class, pose);
    refine_message = refined.message;
    // Pushbroom data: a refinement that ended in the coincident-planes valley, from a start that is not in it, is
    // not kept (estimate_relative_pose_refined.h).
    if (refined.report.refined &&
        ncsfm::RefinedIntoCoincidentPlanesValley(tv.classification1.frame, tv.classification2.frame, data.rays1,
                                                 data.rays2, FLAGS_threshold_deg / kRadToDeg, pose,
                                                 refined.report.cam2_from_cam1)) {
      refined.report.refined = false;
      refine_message = ncsfm::CoincidentPlanesValleyMessage(pose, refined.report.cam2_from_cam1, "linear estimate");
      LOG(WARNING) << refine_message;
    }
    // A planar scene: refined again with its points on the plane (RefineOnScenePlane).
    if (refined.report.refined && FLAGS_ransac && FLAGS_planar_scene && refined.gold_standard) {
      ncsfm::ScenePlaneRefinementOptions planar_options;
      planar_options.max_error = threshold_rad;
      planar_options.seed = FLAGS_seed;
      ncsfm::ScenePlane plane;
      if (ncsfm::RefineOnScenePlane(planar_options, data.rays1, data.rays2, tv.camera_class, &refined.report,
                                    &plane)) {
        scene_plane = ncsfm::CalibrationResult::Plane{plane.normal, plane.distance};
        refine_message += "; refined again on the scene plane (" + std::to_string(refined.report.num_inliers) +
                          " inliers, " + refined.report.refinement.termination_type + ")";
        VLOG(1) << "planar scene: n = " << plane.normal.transpose() << ", d = " << plane.distance << ", "
                << refined.report.num_inliers << " inliers";
      }
    }
    if (refined.report.refined) {
      pose = refined.report.cam2_from_cam1;
      unobservable |= refined.report.refinement.unobservable;
      if (refined.report.refinement.has_covariance) covariance = refined.report.refinement.covariance.covariance;
      errors_rad = refined.report.angular_errors_rad;
      if (FLAGS_ransac) {
        inlier_mask = refined.report.inlier_mask;  // re-decided under the refined pose
      } else {
        for (int i : refined.report.rejected) inlier_mask[i] = 0;  // all but those the deletion test set aside
      }
      VLOG(1) << "inliers under the refined pose: " << std::count(inlier_mask.begin(), inlier_mask.end(), 1);
    }
    refine_ms = MillisecondsSince(refine_start);
  }

  ncsfm::CalibrationResult result;
  result.SetCameraClass(tv.camera_class);
  result.set_cam2_from_cam1(pose);
  result.num_correspondences = n;
  double sum_sq = 0.0;
  for (int i = 0; i < n; ++i) {
    if (!inlier_mask[i]) continue;
    result.inliers.push_back(i);
    sum_sq += errors_rad[i] * errors_rad[i];
  }
  result.num_inliers = static_cast<int>(result.inliers.size());
  result.rms_angular_error_deg = result.num_inliers > 0 ? std::sqrt(sum_sq / result.num_inliers) * kRadToDeg : 0.0;
  result.translation_scale_observable = ncsfm::IsScaleObservable(tv.camera_class);
  result.unobservable = UnobservableNames(unobservable);
  result.covariance = covariance;
  result.scene_plane = scene_plane;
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
  result.timings_ms["score"] = score_ms;
  result.timings_ms["refine"] = refine_ms;
  result.timings_ms["total"] = MillisecondsSince(start);
  result.version = kVersion;
  std::string estimate_message =
      FLAGS_ransac ? "robust estimate (" + std::to_string(report.num_trials) + " samples" +
                         (subsampled ? " on a subsample of " + std::to_string(est1.size()) : std::string()) + ")"
                   : std::string("linear least-squares estimate");
  result.message = estimate_message + ", " + refine_message + "; input: " + data.description;
  if (!ncsfm::WriteCalibrationResult(FLAGS_out, result, &error)) {
    std::fprintf(stderr, "ncsfm_calibrate: cannot write result: %s\n", error.c_str());
    return kExitBadInput;
  }
  VLOG(1) << "timings (ms): read " << read_ms << ", estimate " << estimate_ms << ", score " << score_ms
          << ", refine " << refine_ms << ", total " << result.timings_ms["total"];

  PrintSummary(result, tv, estimate_message + ", " + refine_message);
  return 0;
}
