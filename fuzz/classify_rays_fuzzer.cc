// libFuzzer target: the camera-class detector (classify/classify_rays.h) on decoded rays.
//
// Input layout: an options byte (tolerance, length scale, minimum ray count, each from a small table
// that includes invalid values), a mode byte (bit 0: PluckerLine entry point instead of Ray; bit 1: every
// line rescaled by a decoded factor; bit 2: a raw decoded 6-vector appended), that factor and 6-vector
// when enabled, the camera geometry and the rays (fuzz/ray_decoder.h).
//
// Contract checked on every input:
//  - the status is OK, kInvalidArgument, kUnderdetermined or kDegenerate; invalid options or a
//    non-finite line give kInvalidArgument; valid options and clean lines fewer than min_num_rays give
//    kUnderdetermined; OK needs valid options, finite lines and at least min_num_rays of them;
//  - OK: one of the 7 classes, the frame of that class with a finite rotation (orthonormal, det +1) and
//    translation, finite class geometry (centre, unit direction, axes, W, Y > 0 for two slits, W <= 0 for
//    a finite + infinite slit), a finite fit residual within the tolerance (0 for non-central), the null
//    space dimension the header gives for the class, finite ascending singular values, a finite data
//    centre and a positive finite length scale, residuals per class that are NaN (not tried) or >= 0;
//  - failure: the result is reset (non-central, identity frame, zero residual) except num_rays, and the
//    description is the status message;
//  - determinism: a second call gives the same status and the same result, bit for bit;
//  - scale invariance: lines rescaled exactly (by a power of two, all coordinates staying normal) give the
//    same status and result, bit for bit, as the unscaled lines;
//  - at most two distinct lines are never OK (with a tolerance above round-off): one line or two lines
//    define no class.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "ncsfm/classify/classify_rays.h"
#include "ray_decoder.h"

namespace ncsfm {
namespace fuzzing {
namespace {

constexpr std::size_t kMaxRays = 512;
// Orthonormality of the canonical rotation (it is built from normalised vectors, so round-off only).
constexpr double kRotationTolerance = 1e-9;
// |a.b| / (|a||b|) and |a| / |b| that are certainly accepted as a ray (the detector's own limits are 1e-6
// and 1e-12, classify_rays.cc).
constexpr double kCleanPlucker = 1e-9;
constexpr double kCleanDirectionRatio = 1e-9;
// Tolerances at least this large are well above the round-off of exact degeneracies (~1e-16 .. 1e-9).
constexpr double kRoundoffTolerance = 1e-6;

ClassifyOptions DecodeOptions(FuzzedDataReader* in) {
  const double kTolerances[8] = {1e-2, 1e-6, 1e-12, 0.5, 0.999, 1e-300, 0.0, std::nan("")};
  const double kLengthScales[8] = {0.0, 0.0, 1.0, 1e-300, 1e300, 1e-8, -1.0, HUGE_VAL};
  const int kMinNumRays[4] = {8, 6, 5, 100};
  const int byte = in->Byte();
  ClassifyOptions options;
  options.tolerance = kTolerances[byte & 7];
  options.length_scale = kLengthScales[(byte >> 3) & 7];
  options.min_num_rays = kMinNumRays[(byte >> 6) & 3];
  return options;
}

bool SameResult(const RayClassification& a, const RayClassification& b) {
  const auto same_line = [](const PluckerLine& x, const PluckerLine& y) {
    return SameBits(x.direction(), y.direction()) && SameBits(x.moment(), y.moment());
  };
  const auto same_frame = [&](const CanonicalFrame& x, const CanonicalFrame& y) {
    for (int i = 0; i < 9; ++i) {
      if (!SameBits(x.canonical_from_local.rotation.data()[i], y.canonical_from_local.rotation.data()[i])) return false;
    }
    return x.camera_class == y.camera_class && SameBits(x.canonical_from_local.translation, y.canonical_from_local.translation) &&
           SameBits(x.w, y.w) && SameBits(x.y, y.y) && SameBits(x.centre, y.centre) &&
           SameBits(x.direction, y.direction) && same_line(x.axis, y.axis) && same_line(x.second_axis, y.second_axis);
  };
  for (int j = 0; j < 6; ++j) {
    if (!SameBits(a.singular_values[j], b.singular_values[j])) return false;
  }
  for (int c = 0; c < 7; ++c) {
    if (!SameBits(a.class_residuals[c], b.class_residuals[c])) return false;
  }
  return a.camera_class == b.camera_class && same_frame(a.frame, b.frame) &&
         a.null_space_dimension == b.null_space_dimension && SameBits(a.fit_residual, b.fit_residual) &&
         SameBits(a.data_centre, b.data_centre) && SameBits(a.length_scale, b.length_scale) &&
         a.num_rays == b.num_rays && a.description == b.description;
}

bool IsFiniteLine(const PluckerLine& line) { return line.direction().allFinite() && line.moment().allFinite(); }

// Certainly a ray for the detector: a nonzero direction, not negligible against the moment, and the Plücker
// constraint well kept. Evaluated in long double (x86-64: 64-bit mantissa, 15-bit exponent), where the
// products of doubles neither overflow nor underflow, independently of how the detector scales.
bool IsCleanLine(const PluckerLine& line) {
  long double aa = 0, bb = 0, ab = 0;
  for (int k = 0; k < 3; ++k) {
    const long double a = line.direction()[k], b = line.moment()[k];
    aa += a * a;
    bb += b * b;
    ab += a * b;
  }
  const long double na = std::sqrt(aa), nb = std::sqrt(bb);
  return na > 0 && na >= kCleanDirectionRatio * nb && std::abs(ab) <= kCleanPlucker * na * nb;
}

void CheckClassified(const RayClassification& r, const ClassifyOptions& options, const std::string& context) {
  const CameraClass c = r.camera_class;
  const int index = static_cast<int>(c);
  NCSFM_FUZZ_CHECK(index >= 0 && index < 7, context + "class index " + std::to_string(index));
  const std::string detail = context + CameraClassName(c) + ": " + r.description;
  const CanonicalFrame& f = r.frame;
  NCSFM_FUZZ_CHECK(f.camera_class == c, detail + " (the frame is of another class)");
  NCSFM_FUZZ_CHECK(IsRotation(f.canonical_from_local.rotation, kRotationTolerance), detail + " (rotation)");
  NCSFM_FUZZ_CHECK(f.canonical_from_local.translation.allFinite(), detail + " (translation)");
  NCSFM_FUZZ_CHECK(std::isfinite(f.w) && std::isfinite(f.y), detail + " (W, Y)");
  NCSFM_FUZZ_CHECK(f.centre.allFinite() && f.direction.allFinite() && IsFiniteLine(f.axis) && IsFiniteLine(f.second_axis),
                   detail + " (geometry not finite)");
  NCSFM_FUZZ_CHECK(std::isfinite(r.fit_residual) && r.fit_residual >= 0.0 && r.fit_residual <= options.tolerance,
                   detail + " (fit residual " + std::to_string(r.fit_residual) + ")");
  int min_null = 0, max_null = 0;
  switch (c) {
    case CameraClass::kCentralFinite:
      min_null = max_null = 3;
      break;
    case CameraClass::kCentralInfinite:
      min_null = max_null = 3;
      NCSFM_FUZZ_CHECK(std::abs(f.direction.norm() - 1.0) <= 1e-12, detail + " (direction not unit)");
      break;
    case CameraClass::kAxialFinite:
      min_null = 1, max_null = 2;
      NCSFM_FUZZ_CHECK(f.axis.direction().norm() > 0.0, detail + " (finite axis without direction)");
      break;
    case CameraClass::kAxialInfinite:
      min_null = 1, max_null = 2;
      NCSFM_FUZZ_CHECK(f.axis.direction().isZero(0.0) && f.axis.moment().norm() > 0.0, detail + " (infinite axis)");
      break;
    case CameraClass::kXSlitFiniteFinite:
      min_null = max_null = 2;
      NCSFM_FUZZ_CHECK(f.y > 0.0, detail + " (Y <= 0)");
      NCSFM_FUZZ_CHECK(f.axis.direction().norm() > 0.0 && f.second_axis.direction().norm() > 0.0, detail + " (slits)");
      break;
    case CameraClass::kXSlitFiniteInfinite:
      min_null = max_null = 2;
      NCSFM_FUZZ_CHECK(f.w <= 0.0, detail + " (W > 0)");
      NCSFM_FUZZ_CHECK(f.axis.direction().norm() > 0.0 && f.second_axis.direction().isZero(0.0), detail + " (slits)");
      break;
    case CameraClass::kNonCentral:
      min_null = 0, max_null = 2;
      NCSFM_FUZZ_CHECK(r.fit_residual == 0.0, detail + " (non-central fit residual)");
      break;
  }
  NCSFM_FUZZ_CHECK(r.null_space_dimension >= min_null && r.null_space_dimension <= max_null,
                   detail + " (null space dimension " + std::to_string(r.null_space_dimension) + ")");
  for (int j = 0; j < 6; ++j) {
    NCSFM_FUZZ_CHECK(std::isfinite(r.singular_values[j]) && r.singular_values[j] >= 0.0, detail + " (singular values)");
    if (j > 0) NCSFM_FUZZ_CHECK(r.singular_values[j - 1] <= r.singular_values[j], detail + " (not ascending)");
  }
  for (int k = 0; k < 7; ++k) {
    NCSFM_FUZZ_CHECK(std::isnan(r.class_residuals[k]) || r.class_residuals[k] >= 0.0, detail + " (class residual)");
  }
  if (c != CameraClass::kNonCentral) {
    NCSFM_FUZZ_CHECK(!std::isnan(r.class_residuals[index]) && r.class_residuals[index] <= r.fit_residual,
                     detail + " (the accepted class has no residual of its own)");
  }
  NCSFM_FUZZ_CHECK(r.data_centre.allFinite(), detail + " (data centre " + ToText(r.data_centre) + ")");
  NCSFM_FUZZ_CHECK(std::isfinite(r.length_scale) && r.length_scale > 0.0,
                   detail + " (length scale " + std::to_string(r.length_scale) + ")");
  NCSFM_FUZZ_CHECK(!r.description.empty(), detail + " (no description)");
}

void FuzzClassifyRays(const uint8_t* data, std::size_t size) {
  FuzzedDataReader in(data, size);
  const ClassifyOptions options = DecodeOptions(&in);
  const int mode = in.Byte();
  const bool plucker_entry = (mode & 1) != 0;
  const bool rescale_lines = (mode & 2) != 0;
  const bool append_raw_line = (mode & 4) != 0;
  // Read before the rays, which take the rest of the input.
  const double scale = rescale_lines ? in.Double() : 1.0;  // (s a, s b) is the same line; s < 0 flips it
  const Eigen::Vector3d raw_a = append_raw_line ? in.Vector3() : Eigen::Vector3d::Zero();
  const Eigen::Vector3d raw_b = append_raw_line ? in.Vector3() : Eigen::Vector3d::Zero();
  const CameraGeometry geometry = DecodeGeometry(&in);
  const std::vector<Ray> rays = DecodeRays(geometry, kMaxRays, &in);

  std::vector<PluckerLine> lines;
  for (const Ray& ray : rays) lines.push_back(ray.ToPlucker());
  if (plucker_entry) {
    if (rescale_lines) {
      for (PluckerLine& line : lines) line = PluckerLine(scale * line.direction(), scale * line.moment());
    }
    if (append_raw_line) lines.emplace_back(raw_a, raw_b);
  }
  const int n = static_cast<int>(lines.size());
  // Whether the rescaling was exact: s = 2^k and every nonzero coordinate x normal with s x normal and
  // (s x) 2^-k == x, so s x had no rounding. (Normal before and after is not enough: s x can round UP to the
  // smallest normal number from a subnormal exact value, e.g. x = -(1 - 2^-53), s = 2^-1022: a reproducer
  // of 2026-12-20.) The detector divides each line by its largest coordinate, so it then sees the same
  // numbers, and the result must be the same bit for bit.
  int exponent = 0;
  bool exact_rescale = plucker_entry && rescale_lines && scale > 0.0 && std::isfinite(scale) &&
                       std::frexp(scale, &exponent) == 0.5;
  for (std::size_t i = 0; exact_rescale && i < rays.size(); ++i) {
    const Vector6d original = rays[i].ToPlucker().coordinates();
    for (int k = 0; k < 6; ++k) {
      const double scaled = scale * original[k];
      exact_rescale = exact_rescale && (original[k] == 0.0 || (std::isnormal(original[k]) && std::isnormal(scaled) &&
                                                               std::ldexp(scaled, 1 - exponent) == original[k]));
    }
  }
  // Bitwise distinct lines: at most two are always degenerate (one line: a 5-D null space; two: 4-D), unless
  // the tolerance is below round-off and nothing counts as zero.
  std::vector<Vector6d> distinct;
  for (const PluckerLine& line : lines) {
    bool seen = false;
    for (const Vector6d& d : distinct) seen = seen || std::memcmp(d.data(), line.coordinates().data(), sizeof(d)) == 0;
    if (!seen) distinct.push_back(line.coordinates());
  }

  if (Verbose()) {
    std::fprintf(stderr, "tolerance %.17g, length_scale %.17g, min_num_rays %d, %s entry, %d lines (a; b):\n",
                 options.tolerance, options.length_scale, options.min_num_rays, plucker_entry ? "PluckerLine" : "Ray", n);
    for (const PluckerLine& line : lines) {
      std::fprintf(stderr, "  %s; %s\n", ToText(line.direction()).c_str(), ToText(line.moment()).c_str());
    }
  }
  RayClassification result, repeat;
  const Status status = plucker_entry ? ClassifyRays(lines, options, &result) : ClassifyRays(rays, options, &result);
  const Status again = plucker_entry ? ClassifyRays(lines, options, &repeat) : ClassifyRays(rays, options, &repeat);
  NCSFM_FUZZ_CHECK(status.code() == again.code() && status.message() == again.message() && SameResult(result, repeat),
                   "two calls on the same rays differ: " + status.ToString() + " / " + again.ToString());

  if (Verbose()) {
    const CanonicalFrame& f = result.frame;
    std::fprintf(stderr, "%s\nclass %s, null space %d, fit %.17g, length scale %.17g, centre %s\n"
                 "canonical_from_local R =\n", status.ToString().c_str(), CameraClassName(result.camera_class),
                 result.null_space_dimension, result.fit_residual, result.length_scale, ToText(result.data_centre).c_str());
    for (int i = 0; i < 3; ++i) {
      std::fprintf(stderr, "  %s\n", ToText(f.canonical_from_local.rotation.row(i).transpose()).c_str());
    }
    std::fprintf(stderr, "t = %s, w %.17g, y %.17g\naxis %s; %s\nsecond %s; %s\n",
                 ToText(f.canonical_from_local.translation).c_str(), f.w, f.y, ToText(f.axis.direction()).c_str(),
                 ToText(f.axis.moment()).c_str(), ToText(f.second_axis.direction()).c_str(),
                 ToText(f.second_axis.moment()).c_str());
  }
  if (exact_rescale) {
    std::vector<PluckerLine> unscaled;
    for (const Ray& ray : rays) unscaled.push_back(ray.ToPlucker());
    if (append_raw_line) unscaled.push_back(lines.back());
    RayClassification reference;
    const Status reference_status = ClassifyRays(unscaled, options, &reference);
    NCSFM_FUZZ_CHECK(reference_status.code() == status.code() && reference_status.message() == status.message() &&
                         SameResult(reference, result),
                     "lines rescaled by 2^" + std::to_string(exponent - 1) + " give " + status.ToString() + " (" +
                         CameraClassName(result.camera_class) + "), unscaled " + reference_status.ToString() + " (" +
                         CameraClassName(reference.camera_class) + ")");
  }
  bool all_finite = true, all_clean = true;
  for (const PluckerLine& line : lines) {
    all_finite = all_finite && IsFiniteLine(line);
    all_clean = all_clean && all_finite && IsCleanLine(line);
  }
  const bool valid_options = options.IsValid(nullptr);
  const std::string context = std::to_string(n) + " rays, tolerance " + std::to_string(options.tolerance) + ": ";
  NCSFM_FUZZ_CHECK(result.num_rays == n, context + "num_rays " + std::to_string(result.num_rays));

  switch (status.code()) {
    case StatusCode::kOk:
      NCSFM_FUZZ_CHECK(valid_options && all_finite && n >= options.min_num_rays,
                       context + "OK for invalid options, non-finite rays or too few rays");
      CheckClassified(result, options, context);
      NCSFM_FUZZ_CHECK(distinct.size() > 2 || options.tolerance < kRoundoffTolerance,
                       context + std::to_string(distinct.size()) + " distinct lines classified as " +
                           CameraClassName(result.camera_class) + ": " + result.description);
      return;
    case StatusCode::kInvalidArgument:
    case StatusCode::kUnderdetermined:
    case StatusCode::kDegenerate:
      break;
    default:
      NCSFM_FUZZ_CHECK(false, context + "undocumented status " + status.ToString());
  }
  if (!valid_options || !all_finite) {
    NCSFM_FUZZ_CHECK(status.code() == StatusCode::kInvalidArgument, context + status.ToString());
  } else if (all_clean && n < options.min_num_rays) {
    NCSFM_FUZZ_CHECK(status.code() == StatusCode::kUnderdetermined, context + status.ToString());
  }
  NCSFM_FUZZ_CHECK(!status.message().empty() && result.description == status.message(),
                   context + "description '" + result.description + "' vs " + status.ToString());
  const RayClassification reset;
  NCSFM_FUZZ_CHECK(result.camera_class == CameraClass::kNonCentral && result.fit_residual == 0.0 &&
                       result.frame.camera_class == CameraClass::kNonCentral &&
                       result.frame.canonical_from_local.rotation == Eigen::Matrix3d::Identity() &&
                       result.frame.canonical_from_local.translation.isZero(0.0) &&
                       SameBits(result.data_centre, reset.data_centre) && result.length_scale == 0.0,
                   context + "the result is not reset on failure: " + status.ToString());
}

}  // namespace
}  // namespace fuzzing
}  // namespace ncsfm

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  ncsfm::fuzzing::FuzzClassifyRays(data, size);
  return 0;
}
