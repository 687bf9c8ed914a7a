#include "bench/runner/scoring.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ncsfm {
namespace bench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRadToDeg = 180.0 / M_PI;

double WrapAngle(double a) { return std::remainder(a, 2.0 * M_PI); }

bool IsFinite(const Rigid3d& pose) { return pose.rotation.allFinite() && pose.translation.allFinite(); }

// Observable part of a central-infinite pose in the canonical frame: (alpha, gamma, t_perp).
struct OrthographicPose {
  double alpha, gamma, t_perp;
};

OrthographicPose Decompose(const Rigid3d& canonical_pose) {
  const Eigen::Matrix3d& r = canonical_pose.rotation;
  const Eigen::Vector3d& t = canonical_pose.translation;
  OrthographicPose p;
  p.alpha = std::atan2(r(1, 2), r(0, 2));
  p.gamma = std::atan2(r(2, 1), -r(2, 0));
  p.t_perp = t.y() * std::cos(p.alpha) - t.x() * std::sin(p.alpha);
  return p;
}

}  // namespace

TranslationErrorKind TranslationErrorKindFor(CameraClass camera_class) {
  if (camera_class == CameraClass::kCentralFinite) return TranslationErrorKind::kDirectionDeg;
  if (camera_class == CameraClass::kCentralInfinite) return TranslationErrorKind::kPerpendicularRelative;
  return TranslationErrorKind::kRelative;
}

const char* TranslationErrorUnit(TranslationErrorKind kind) {
  switch (kind) {
    case TranslationErrorKind::kRelative: return "rel";
    case TranslationErrorKind::kDirectionDeg: return "deg";
    case TranslationErrorKind::kPerpendicularRelative: return "rel_perp";
  }
  return "";
}

void ComputePoseError(CameraClass camera_class, const Rigid3d& truth, const Rigid3d& canonical_from_local,
                      const Rigid3d& estimate, double* rotation_deg, double* translation) {
  *rotation_deg = kInf;
  *translation = kInf;
  if (!IsFinite(estimate)) return;
  const double t_norm = truth.translation.norm();
  switch (TranslationErrorKindFor(camera_class)) {
    case TranslationErrorKind::kRelative:
      *rotation_deg = kRadToDeg * RotationAngleBetween(estimate.rotation, truth.rotation);
      *translation = (estimate.translation - truth.translation).norm() / t_norm;
      return;
    case TranslationErrorKind::kDirectionDeg: {
      // Only the direction of t in a frame centred on the camera's centre (the canonical frame) is observable.
      // A local frame whose origin is elsewhere gives t_loc = R_c^T ((R_can - I) t_c + t_can), which depends on
      // the lost scale of t_can, so the directions are compared in the canonical frame.
      const Rigid3d& c = canonical_from_local;
      const Eigen::Vector3d t_true = (c * truth * c.Inverse()).translation;
      const Eigen::Vector3d t_est = (c * estimate * c.Inverse()).translation;
      *rotation_deg = kRadToDeg * RotationAngleBetween(estimate.rotation, truth.rotation);
      *translation = t_est.norm() > 0.0 ? kRadToDeg * AngleBetweenVectors(t_est, t_true) : 180.0;
      return;
    }
    case TranslationErrorKind::kPerpendicularRelative: {
      const Rigid3d& c = canonical_from_local;
      const Rigid3d truth_canonical = c * truth * c.Inverse();
      const double t_can_norm = truth_canonical.translation.norm();
      const OrthographicPose g = Decompose(truth_canonical);
      const OrthographicPose e = Decompose(c * estimate * c.Inverse());
      // The estimate's (alpha, gamma, t_perp) and its equivalent (alpha + pi, gamma + pi, -t_perp).
      for (int flip = 0; flip < 2; ++flip) {
        const double shift = flip ? M_PI : 0.0, sign = flip ? -1.0 : 1.0;
        const double rot = kRadToDeg * std::max(std::abs(WrapAngle(e.alpha + shift - g.alpha)),
                                                std::abs(WrapAngle(e.gamma + shift - g.gamma)));
        const double trans = std::abs(sign * e.t_perp - g.t_perp) / t_can_norm;
        // One parametrisation is off by ~180 degrees in alpha and gamma; keep the other.
        if (rot < *rotation_deg) {
          *rotation_deg = rot;
          *translation = trans;
        }
      }
      return;
    }
  }
}

PoseError ScoreCandidates(CameraClass camera_class, const Rigid3d& truth, const Rigid3d& canonical_from_local,
                          const std::vector<Rigid3d>& candidates, const SuccessThresholds& thresholds) {
  const TranslationErrorKind kind = TranslationErrorKindFor(camera_class);
  const double trans_threshold =
      kind == TranslationErrorKind::kDirectionDeg ? thresholds.max_translation_dir_deg : thresholds.max_translation_rel;
  PoseError best;
  best.rotation_deg = kInf;
  best.translation = kInf;
  double best_score = kInf;
  for (size_t i = 0; i < candidates.size(); ++i) {
    double rot, trans;
    ComputePoseError(camera_class, truth, canonical_from_local, candidates[i], &rot, &trans);
    const double score = std::max(rot / thresholds.max_rotation_deg, trans / trans_threshold);
    if (best.candidate < 0 || score < best_score) {
      best_score = score;
      best.rotation_deg = rot;
      best.translation = trans;
      best.candidate = static_cast<int>(i);
    }
  }
  best.success = best.candidate >= 0 && best.rotation_deg < thresholds.max_rotation_deg &&
                 best.translation < trans_threshold;
  return best;
}

}  // namespace bench
}  // namespace ncsfm
