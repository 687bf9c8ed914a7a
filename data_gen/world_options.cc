#include "data_gen/world_options.h"

#include <cmath>

#include "data_gen/families.h"
#include "data_gen/number_text.h"

namespace ncsfm {
namespace {

constexpr int kMaxCorrespondences = 10000000;
constexpr double kMaxNoiseRad = 0.5;

using internal::ShortestDouble;

bool Fail(const std::string& what, std::string* error) {
  if (error != nullptr) *error = what;
  return false;
}

bool CheckRange(const char* lo_name, double lo, const char* hi_name, double hi, double min_allowed, bool strict_min,
                double max_allowed, std::string* error) {
  const bool lo_ok = std::isfinite(lo) && (strict_min ? lo > min_allowed : lo >= min_allowed);
  if (!lo_ok) {
    return Fail(std::string(lo_name) + " must be " + (strict_min ? "> " : ">= ") + ShortestDouble(min_allowed) +
                    ", got " + ShortestDouble(lo),
                error);
  }
  if (!(std::isfinite(hi) && hi >= lo && hi <= max_allowed)) {
    return Fail(std::string(hi_name) + " must be in [" + lo_name + " = " + ShortestDouble(lo) + ", " +
                    ShortestDouble(max_allowed) + "], got " + ShortestDouble(hi),
                error);
  }
  return true;
}

}  // namespace

const char* WorldMotionName(WorldMotion motion) {
  switch (motion) {
    case WorldMotion::kGeneric: return "generic";
    case WorldMotion::kCoincidentAxes: return "coincident_axes";
    case WorldMotion::kSameInfiniteAxis: return "same_infinite_axis";
    case WorldMotion::kPureRotation: return "pure_rotation";
    case WorldMotion::kPureTranslation: return "pure_translation";
    case WorldMotion::kInPlane: return "in_plane";
  }
  return "unknown";
}

std::optional<WorldMotion> WorldMotionFromName(const std::string& name) {
  for (const WorldMotion m : {WorldMotion::kGeneric, WorldMotion::kCoincidentAxes, WorldMotion::kSameInfiniteAxis,
                              WorldMotion::kPureRotation, WorldMotion::kPureTranslation, WorldMotion::kInPlane}) {
    if (name == WorldMotionName(m)) return m;
  }
  return std::nullopt;
}

bool WorldOptions::IsValid(std::string* error) const {
  const WorldFamily* f = FindWorldFamily(family);
  if (f == nullptr) {
    std::string names;
    for (const WorldFamily& g : WorldFamilies()) names += (names.empty() ? "" : ", ") + std::string(g.name);
    return Fail("unknown family '" + family + "' (families: " + names + ")", error);
  }
  if (!MotionAppliesTo(motion, f->camera_class)) {
    return Fail(std::string("motion ") + WorldMotionName(motion) + " does not apply to family " + f->name + " (" +
                    WorldClassName(f->camera_class) + "): coincident_axes needs an axial-finite family, "
                    "same_infinite_axis an axial-infinite one, in_plane a family whose rays lie in one plane "
                    "(glc_epi), and pure_translation moves that plane off itself",
                error);
  }
  if (num_correspondences < 1 || num_correspondences > kMaxCorrespondences) {
    return Fail("num_correspondences must be in [1, " + std::to_string(kMaxCorrespondences) + "], got " +
                    std::to_string(num_correspondences),
                error);
  }
  if (!(noise_rad >= 0.0 && noise_rad <= kMaxNoiseRad)) {
    return Fail("noise_rad must be in [0, " + ShortestDouble(kMaxNoiseRad) + "], got " + ShortestDouble(noise_rad),
                error);
  }
  if (!(outlier_ratio >= 0.0 && outlier_ratio <= 1.0)) {
    return Fail("outlier_ratio must be in [0, 1], got " + ShortestDouble(outlier_ratio), error);
  }
  if (!CheckRange("min_rotation_deg", min_rotation_deg, "max_rotation_deg", max_rotation_deg, 0.0, false, 180.0,
                  error) ||
      !CheckRange("min_translation", min_translation, "max_translation", max_translation, 0.0, false, 1e6, error) ||
      !CheckRange("min_depth", min_depth, "max_depth", max_depth, 0.0, true, 1e6, error)) {
    return false;
  }
  if (!(std::isfinite(focal_px) && focal_px > 0.0)) {
    return Fail("focal_px must be > 0, got " + ShortestDouble(focal_px), error);
  }
  if (num_cameras < 0) return Fail("num_cameras must be >= 0 (0 = the family's default)", error);
  if (!(std::isfinite(max_view_angle_deg) && max_view_angle_deg >= 0.0)) {
    return Fail("max_view_angle_deg must be >= 0 (0 = the family's default), got " +
                    ShortestDouble(max_view_angle_deg),
                error);
  }
  if (num_cameras != 0 && !f->uses_num_cameras) {
    return Fail(std::string("num_cameras does not apply to family ") + f->name + " (leave it at 0), got " +
                    std::to_string(num_cameras),
                error);
  }
  if (max_view_angle_deg != 0.0 && !f->uses_view_angle) {
    return Fail(std::string("max_view_angle_deg does not apply to family ") + f->name + " (leave it at 0), got " +
                    ShortestDouble(max_view_angle_deg),
                error);
  }
  WorldOptions filled = *this;
  f->fill_defaults(&filled);
  std::string family_error;
  if (!f->check(filled, &family_error)) return Fail(family_error, error);
  return true;
}

}  // namespace ncsfm
