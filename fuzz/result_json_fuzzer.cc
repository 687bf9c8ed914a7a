// libFuzzer target: the calibration-result parser (io/result_json.h) on arbitrary bytes.
//
// Contract checked on every input:
//  - nothing escapes (no exception, no abort); a failure resets the output to a default
//    CalibrationResult and reports "<name>: <reason>";
//  - a success satisfies ValidateCalibrationResult (so: a known family with its essential size, a finite
//    rotation, finite numbers, inliers strictly increasing in [0, N), ...);
//  - whatever the parser accepts the formatter writes; parsing that text gives the same result bit for
//    bit, and formatting it again gives the same text (the format is a fixed point).

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "ncsfm/io/result_json.h"

namespace ncsfm {
namespace fuzzing {
namespace {

bool SameMatrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (!SameBits(a.data()[i], b.data()[i])) return false;
  }
  return true;
}

void CheckSame(const CalibrationResult& a, const CalibrationResult& b, const std::string& what) {
  const auto check = [&what](bool same, const char* field) {
    NCSFM_FUZZ_CHECK(same, what + ": '" + field + "' differs");
  };
  check(a.format == b.format, "format");
  check(a.camera_class == b.camera_class, "camera_class");
  check(a.camera_class_detail == b.camera_class_detail, "camera_class_detail");
  check(a.essential_size == b.essential_size, "essential_size");
  check(SameMatrix(a.rotation, b.rotation), "rotation");
  check(SameBits(a.translation, b.translation), "translation");
  check(a.num_correspondences == b.num_correspondences, "num_correspondences");
  check(a.num_inliers == b.num_inliers, "num_inliers");
  check(a.inliers == b.inliers, "inliers");
  check(SameBits(a.rms_angular_error_deg, b.rms_angular_error_deg), "rms_angular_error_deg");
  check(a.translation_scale_observable == b.translation_scale_observable, "translation_scale_observable");
  check(a.unobservable == b.unobservable, "unobservable");
  check(a.covariance.has_value() == b.covariance.has_value() &&
            (!a.covariance.has_value() || SameMatrix(*a.covariance, *b.covariance)),
        "covariance");
  check(a.reduced_essential.has_value() == b.reduced_essential.has_value() &&
            (!a.reduced_essential.has_value() || SameMatrix(*a.reduced_essential, *b.reduced_essential)),
        "reduced_essential");
  check(a.xslit.has_value() == b.xslit.has_value() &&
            (!a.xslit.has_value() || (SameBits(a.xslit->w1, b.xslit->w1) && SameBits(a.xslit->y1, b.xslit->y1) &&
                                      SameBits(a.xslit->w2, b.xslit->w2) && SameBits(a.xslit->y2, b.xslit->y2))),
        "xslit");
  bool same_timings = a.timings_ms.size() == b.timings_ms.size();
  for (auto ia = a.timings_ms.begin(), ib = b.timings_ms.begin(); same_timings && ia != a.timings_ms.end(); ++ia, ++ib) {
    same_timings = ia->first == ib->first && SameBits(ia->second, ib->second);
  }
  check(same_timings, "timings_ms");
  check(a.version == b.version, "version");
  check(a.message == b.message, "message");
}

void FuzzResultJson(const uint8_t* data, std::size_t size) {
  const std::string name = "fuzz.json";
  const std::string json(reinterpret_cast<const char*>(data), size);
  CalibrationResult result;
  result.message = "stale";
  std::string error;
  if (!ParseCalibrationResult(json, name, &result, &error)) {
    CheckSame(result, CalibrationResult(), "a failed parse must reset the output");
    NCSFM_FUZZ_CHECK(error.compare(0, name.size() + 2, name + ": ") == 0 && error.size() > name.size() + 2,
                     "message: " + error);
    return;
  }
  std::string reason;
  NCSFM_FUZZ_CHECK(ValidateCalibrationResult(result, &reason), "accepted an invalid result: " + reason);
  NCSFM_FUZZ_CHECK(IsRotation(result.rotation, 2.0 * kRotationTolerance), "rotation");

  std::string formatted;
  NCSFM_FUZZ_CHECK(FormatCalibrationResult(result, &formatted, &error), "the formatter refuses: " + error);
  CalibrationResult again;
  NCSFM_FUZZ_CHECK(ParseCalibrationResult(formatted, "formatted.json", &again, &error),
                   "the formatted text does not parse: " + error + "\n" + formatted);
  CheckSame(result, again, "round trip");
  std::string reformatted;
  NCSFM_FUZZ_CHECK(FormatCalibrationResult(again, &reformatted, &error), "the formatter refuses: " + error);
  NCSFM_FUZZ_CHECK(reformatted == formatted, "formatting is not a fixed point:\n" + formatted + "\n" + reformatted);
}

}  // namespace
}  // namespace fuzzing
}  // namespace ncsfm

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ncsfm::fuzzing::FuzzResultJson(data, size);
  return 0;
}
