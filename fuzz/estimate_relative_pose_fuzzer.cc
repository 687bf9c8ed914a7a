// libFuzzer target: the two-view entry point (twoview/estimate_relative_pose.h) on decoded scenes.
//
// Input layout: an options byte (forced class or detection, x-slit parameters known or not, the
// detector's tolerance, one invalid), a flags byte (drop the last view-2 ray: sizes differ), the
// geometry of each view (fuzz/ray_decoder.h), the pose cam2_from_cam1 (a decoded quaternion and
// translation), then correspondences: per op byte a duplicate of an earlier pair, an outlier pair of free
// rays, or a decoded scene point X seen as RayThrough(view 1, X) and RayThrough(view 2, cam2_from_cam1 X).
//
// Contract checked on every input:
//  - the returned status is report.status; it is OK or one of the documented failures; invalid options,
//    rays1/rays2 of different sizes and non-finite numbers or zero directions give kInvalidArgument;
//  - OK: a valid class (the forced one if given) with its essential size and minimal count, n
//    correspondences reported, at least that many given, each view's classification of n rays, at least
//    one candidate, every candidate a finite rotation (orthonormal, det +1) and translation with a finite
//    residual >= 0 and 0 <= num_in_front <= num_tested <= n, one finite residual >= 0 per correspondence,
//    a finite reduced essential matrix of the class's size;
//  - determinism: a second call gives the same status and the same best pose, bit for bit.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "ncsfm/twoview/estimate_relative_pose.h"
#include "ray_decoder.h"

namespace ncsfm {
namespace fuzzing {
namespace {

constexpr std::size_t kMaxCorrespondences = 256;
constexpr double kRotationTolerance = 1e-6;

RelativePoseOptions DecodeOptions(FuzzedDataReader* in) {
  const double kTolerances[4] = {1e-2, 1e-6, 0.5, 0.0 /* invalid */};
  const int byte = in->Byte();
  RelativePoseOptions options;
  if ((byte & 7) < 7) options.camera_class = kAllCameraClasses[byte & 7];
  options.xslit_parameters_known = (byte & 8) == 0;
  options.classify.tolerance = kTolerances[(byte >> 4) & 3];
  return options;
}

bool ValidRay(const Ray& ray) {
  return ray.origin.allFinite() && ray.direction.allFinite() && ray.direction.squaredNorm() > 0.0 &&
         std::isfinite(ray.direction.squaredNorm());
}

bool SamePose(const Rigid3d& a, const Rigid3d& b) {
  for (int i = 0; i < 9; ++i) {
    if (!SameBits(a.rotation.data()[i], b.rotation.data()[i])) return false;
  }
  return SameBits(a.translation, b.translation);
}

void CheckSolved(const RelativePoseReport& report, const RelativePoseOptions& options, int n,
                 const std::string& context) {
  const int index = static_cast<int>(report.camera_class);
  NCSFM_FUZZ_CHECK(index >= 0 && index < 7, context + "class index " + std::to_string(index));
  const std::string detail = context + CameraClassName(report.camera_class) + ": ";
  if (options.camera_class.has_value()) {
    NCSFM_FUZZ_CHECK(report.camera_class == *options.camera_class, detail + "not the forced class");
  }
  NCSFM_FUZZ_CHECK(report.essential_size == EssentialMatrixSize(report.camera_class), detail + "essential size");
  NCSFM_FUZZ_CHECK(report.minimal_correspondences == MinimalCorrespondences(report.camera_class),
                   detail + "minimal count " + std::to_string(report.minimal_correspondences));
  NCSFM_FUZZ_CHECK(report.num_correspondences == n, detail + "num_correspondences " +
                                                        std::to_string(report.num_correspondences));
  NCSFM_FUZZ_CHECK(n >= report.minimal_correspondences, detail + "solved from fewer than the minimal count");
  NCSFM_FUZZ_CHECK(report.classification1.num_rays == n && report.classification2.num_rays == n,
                   detail + "classifications of the wrong number of rays");
  NCSFM_FUZZ_CHECK(!report.candidates.empty() && report.best() == &report.candidates.front(), detail + "no candidate");
  for (std::size_t i = 0; i < report.candidates.size(); ++i) {
    const RelativePoseCandidate& c = report.candidates[i];
    const std::string which = detail + "candidate " + std::to_string(i) + ": ";
    NCSFM_FUZZ_CHECK(IsRotation(c.cam2_from_cam1.rotation, kRotationTolerance), which + "rotation");
    NCSFM_FUZZ_CHECK(c.cam2_from_cam1.translation.allFinite(), which + "translation " + ToText(c.cam2_from_cam1.translation));
    NCSFM_FUZZ_CHECK(std::isfinite(c.algebraic_residual) && c.algebraic_residual >= 0.0, which + "residual");
    NCSFM_FUZZ_CHECK(c.num_tested >= 0 && c.num_tested <= n && c.num_in_front >= 0 && c.num_in_front <= c.num_tested,
                     which + "cheirality counts");
    NCSFM_FUZZ_CHECK(std::isfinite(c.w1) && std::isfinite(c.y1) && std::isfinite(c.w2) && std::isfinite(c.y2),
                     which + "x-slit parameters");
  }
  NCSFM_FUZZ_CHECK(report.residuals.size() == static_cast<std::size_t>(n), detail + "residual count");
  for (const double r : report.residuals) NCSFM_FUZZ_CHECK(std::isfinite(r) && r >= 0.0, detail + "residual value");
  const int k = report.essential_size;
  NCSFM_FUZZ_CHECK(report.essential.matrix.rows() == k && report.essential.matrix.cols() == k &&
                       report.essential.matrix.allFinite(),
                   detail + "reduced essential matrix");
}

void FuzzEstimateRelativePose(const uint8_t* data, std::size_t size) {
  FuzzedDataReader in(data, size);
  const RelativePoseOptions options = DecodeOptions(&in);
  const int flags = in.Byte();
  const CameraGeometry view1 = DecodeGeometry(&in);
  const CameraGeometry view2 = DecodeGeometry(&in);
  const Rigid3d cam2_from_cam1 = in.Pose();
  std::vector<Ray> rays1, rays2;
  while (!in.empty() && rays1.size() < kMaxCorrespondences) {
    const int op = in.Below(16);
    if (op == 0 && !rays1.empty()) {
      const std::size_t j = static_cast<std::size_t>(in.Byte()) % rays1.size();
      rays1.push_back(rays1[j]);
      rays2.push_back(rays2[j]);
    } else if (op == 1) {
      const Eigen::Vector3d o1 = in.Vector3(), d1 = in.Vector3(), o2 = in.Vector3(), d2 = in.Vector3();
      rays1.emplace_back(o1, d1);
      rays2.emplace_back(o2, d2);
    } else {
      const Eigen::Vector3d x = in.Vector3();
      rays1.push_back(RayThrough(view1, x, &in));
      rays2.push_back(RayThrough(view2, cam2_from_cam1 * x, &in));
    }
  }
  if ((flags & 1) != 0 && !rays2.empty()) rays2.pop_back();
  const int n = static_cast<int>(rays1.size());

  RelativePoseReport report, repeat;
  const Status status = EstimateRelativePose(options, rays1, rays2, &report);
  const Status again = EstimateRelativePose(options, rays1, rays2, &repeat);
  const std::string context = std::to_string(n) + " correspondences, " + status.ToString() + ": ";
  NCSFM_FUZZ_CHECK(report.status.code() == status.code() && report.status.message() == status.message(),
                   context + "report.status is " + report.status.ToString());
  NCSFM_FUZZ_CHECK(again.code() == status.code() && again.message() == status.message() &&
                       report.candidates.size() == repeat.candidates.size() &&
                       (report.candidates.empty() ||
                        SamePose(report.candidates[0].cam2_from_cam1, repeat.candidates[0].cam2_from_cam1)),
                   context + "two calls on the same rays differ: " + again.ToString());

  bool valid_rays = rays1.size() == rays2.size();
  for (const Ray& r : rays1) valid_rays = valid_rays && ValidRay(r);
  for (const Ray& r : rays2) valid_rays = valid_rays && ValidRay(r);
  std::string options_error;
  if (!options.IsValid(&options_error) || !valid_rays) {
    NCSFM_FUZZ_CHECK(status.code() == StatusCode::kInvalidArgument,
                     context + "expected kInvalidArgument for invalid options or rays");
    return;
  }
  switch (status.code()) {
    case StatusCode::kOk:
      CheckSolved(report, options, n, context);
      return;
    case StatusCode::kInvalidArgument:
    case StatusCode::kUnderdetermined:
    case StatusCode::kDegenerate:
    case StatusCode::kNoSolution:
      NCSFM_FUZZ_CHECK(!status.message().empty(), context + "failure without a message");
      return;
    default:
      NCSFM_FUZZ_CHECK(false, context + "undocumented status");
  }
}

}  // namespace
}  // namespace fuzzing
}  // namespace ncsfm

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ncsfm::fuzzing::FuzzEstimateRelativePose(data, size);
  return 0;
}
