#include "ncsfm/twoview/estimate_relative_pose.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "ncsfm/geometry/generalized_essential.h"
#include "ncsfm/pose/axis_shift.h"
#include "ncsfm/pose/linear_relative_pose.h"
#include "ncsfm/twoview/two_view_internal.h"

namespace ncsfm {
namespace {

// Largest classifier tolerance tried when a class is forced (see ClassifyForced).
constexpr double kMaxForcedTolerance = 0.25;

Status ValidateRays(const std::vector<Ray>& rays, int view) {
  for (size_t i = 0; i < rays.size(); ++i) {
    const Ray& r = rays[i];
    if (!r.origin.allFinite() || !r.direction.allFinite()) {
      return Status(StatusCode::kInvalidArgument,
                    "view " + std::to_string(view) + ", correspondence " + std::to_string(i) + ": non-finite coordinate");
    }
    // As the ray-file reader (io/ray_file.h): a direction must be normalisable, i.e. its squared length
    // neither underflows nor overflows (found by fuzz/estimate_relative_pose: |d| ~ 1e300 passed and
    // reached the solvers as lines with infinite norms).
    const double squared_norm = r.direction.squaredNorm();
    if (!(squared_norm > 0.0) || !std::isfinite(squared_norm)) {
      const std::string what = r.direction.isZero(0.0) ? "zero direction"
                               : squared_norm == 0.0   ? "direction too short to normalise (squared length underflows)"
                                                       : "direction too long to normalise (squared length overflows)";
      return Status(StatusCode::kInvalidArgument,
                    "view " + std::to_string(view) + ", correspondence " + std::to_string(i) + ": " + what);
    }
  }
  return Status::Ok();
}

// Classifies one view's rays. With a forced class, the classifier's tolerance is widened (doubling, up
// to kMaxForcedTolerance) until it reports that class, so that the class's geometry is still FITTED
// to the rays (noise above the default tolerance is the usual reason a known class is not detected).
Status ClassifyView(const RelativePoseOptions& options, const std::vector<Ray>& rays, int view,
                    RayClassification* out) {
  if (options.camera_class == CameraClass::kNonCentral) {
    // Every ray set is non-central; the frame is the identity. Classification is still run for the report.
    const Status s = ClassifyRays(rays, options.classify, out);
    if (!s.ok() && s.code() != StatusCode::kDegenerate) return s;
    out->camera_class = CameraClass::kNonCentral;
    out->frame = CanonicalFrameNonCentral();
    return Status::Ok();
  }
  ClassifyOptions classify = options.classify;
  for (;;) {
    const Status s = ClassifyRays(rays, classify, out);
    if (!s.ok()) {
      return Status(s.code(), "view " + std::to_string(view) + ": " + s.message());
    }
    if (!options.camera_class || out->camera_class == *options.camera_class) return Status::Ok();
    if (classify.tolerance >= kMaxForcedTolerance) break;
    classify.tolerance = std::min(kMaxForcedTolerance, 2.0 * classify.tolerance);
  }
  std::ostringstream msg;
  msg << "view " << view << ": the rays do not fit class " << CameraClassName(*options.camera_class)
      << " (detected " << CameraClassName(out->camera_class) << " even at tolerance " << kMaxForcedTolerance << ")";
  return Status(StatusCode::kInvalidArgument, msg.str());
}

std::vector<PluckerLine> ToCanonical(const std::vector<Ray>& rays, const CanonicalFrame& frame) {
  std::vector<PluckerLine> lines;
  lines.reserve(rays.size());
  for (const Ray& r : rays) lines.push_back(r.ToPlucker().Normalized().Transformed(frame.canonical_from_local).Normalized());
  return lines;
}

}  // namespace

bool RelativePoseOptions::IsValid(std::string* error) const {
  std::string e;
  if (!classify.IsValid(&e)) {
    if (error) *error = "classify: " + e;
    return false;
  }
  if (ranking.residual_relative < 1.0 || !(ranking.residual_absolute >= 0.0)) {
    if (error) *error = "ranking: residual_relative must be >= 1 and residual_absolute >= 0";
    return false;
  }
  if (cheirality.max_tested < 0 || !(cheirality.parallel_tol >= 0.0)) {
    if (error) *error = "cheirality: max_tested and parallel_tol must be >= 0";
    return false;
  }
  return true;
}

namespace internal {

Status PrepareTwoView(const RelativePoseOptions& options, const std::vector<Ray>& rays1, const std::vector<Ray>& rays2,
                      RelativePoseReport* report, std::vector<PluckerLine>* lines1, std::vector<PluckerLine>* lines2) {
  std::string error;
  if (!options.IsValid(&error)) return Status(StatusCode::kInvalidArgument, "invalid options: " + error);
  if (rays1.size() != rays2.size()) {
    return Status(StatusCode::kInvalidArgument, "views have different numbers of rays: " +
                                                    std::to_string(rays1.size()) + " and " +
                                                    std::to_string(rays2.size()));
  }
  report->num_correspondences = static_cast<int>(rays1.size());
  for (const Status& s : {ValidateRays(rays1, 1), ValidateRays(rays2, 2)}) {
    if (!s.ok()) return s;
  }
  auto too_few = [report](CameraClass c) {
    return Status(StatusCode::kUnderdetermined,
                  std::string("too few correspondences for class ") + CameraClassName(c) + " (needs " +
                      std::to_string(MinimalCorrespondences(c)) + ", got " +
                      std::to_string(report->num_correspondences) + ")");
  };
  // A forced class is checked before classification, which needs rays of its own.
  if (options.camera_class && report->num_correspondences < MinimalCorrespondences(*options.camera_class)) {
    return too_few(*options.camera_class);
  }
  Status s = ClassifyView(options, rays1, 1, &report->classification1);
  if (!s.ok()) return s;
  s = ClassifyView(options, rays2, 2, &report->classification2);
  if (!s.ok()) return s;
  const CameraClass c1 = report->classification1.camera_class;
  const CameraClass c2 = report->classification2.camera_class;
  if (c1 != c2) {
    return Status(StatusCode::kInvalidArgument,
                  std::string("the two views are of different classes (view 1 ") + CameraClassName(c1) +
                      ", view 2 " + CameraClassName(c2) +
                      "); pass RelativePoseOptions::camera_class to force a common class");
  }
  report->camera_class = c1;
  report->essential_size = EssentialMatrixSize(c1);
  report->minimal_correspondences = MinimalCorrespondences(c1);
  if (report->num_correspondences < report->minimal_correspondences) return too_few(c1);
  *lines1 = ToCanonical(rays1, report->classification1.frame);
  *lines2 = ToCanonical(rays2, report->classification2.frame);
  return Status::Ok();
}

Status FinishTwoView(const RelativePoseOptions& options, const std::vector<Ray>& rays1, const std::vector<Ray>& rays2,
                     const std::vector<PluckerLine>& lines1, const std::vector<PluckerLine>& lines2,
                     std::vector<RelativePoseCandidate> candidates, RelativePoseReport* report) {
  const CanonicalFrame& f1 = report->classification1.frame;
  const CanonicalFrame& f2 = report->classification2.frame;
  for (RelativePoseCandidate& c : candidates) {
    c.cam2_from_cam1 = LocalPoseFromCanonical(c.cam2_from_cam1, f1, f2);
    // Coincident axes: the unobservable shift along the axis is chosen by cheirality (pose/axis_shift.h).
    if ((c.unobservable & kTranslationAlongAxis) != 0) {
      AxisShiftChoice choice;
      const Eigen::Vector3d axis = f2.canonical_from_local.rotation.transpose() * Eigen::Vector3d::UnitZ();
      if (ChooseShiftAlongAxis(c.cam2_from_cam1, axis, rays1, rays2, nullptr, &choice)) {
        c.cam2_from_cam1.translation += choice.shift * axis;
      }
    }
  }
  EvaluateCheirality(rays1, rays2, options.cheirality, &candidates);
  RankCandidates(options.ranking, &candidates);
  report->candidates = std::move(candidates);
  // Residuals of the best candidate in the canonical frames (where, for central cameras, they do not
  // depend on the unobservable scale of t).
  const Rigid3d best_canonical = CanonicalPoseFromLocal(report->candidates.front().cam2_from_cam1, f1, f2);
  const Matrix6d e_n = GeneralizedEssentialFromPose(best_canonical);
  report->residuals.resize(lines1.size());
  for (size_t i = 0; i < lines1.size(); ++i) {
    report->residuals[i] = std::abs(GeneralizedEpipolarResidual(e_n, lines1[i], lines2[i]));
  }
  report->status = Status::Ok();
  return report->status;
}

}  // namespace internal

Status EstimateRelativePose(const RelativePoseOptions& options, const std::vector<Ray>& rays1,
                            const std::vector<Ray>& rays2, RelativePoseReport* report) {
  *report = RelativePoseReport();
  std::vector<PluckerLine> lines1, lines2;
  Status s = internal::PrepareTwoView(options, rays1, rays2, report, &lines1, &lines2);
  std::vector<RelativePoseCandidate> candidates;
  if (s.ok()) {
    LinearRelativePoseOptions linear;
    linear.xslit_parameters_known = options.xslit_parameters_known;
    s = LinearRelativePoseInCanonicalFrames(report->camera_class, linear, lines1, lines2,
                                            report->classification1.frame, report->classification2.frame,
                                            &report->essential, &candidates);
  }
  if (!s.ok()) {
    report->status = s;
    report->candidates.clear();
    return s;
  }
  return internal::FinishTwoView(options, rays1, rays2, lines1, lines2, std::move(candidates), report);
}

}  // namespace ncsfm
