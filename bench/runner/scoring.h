#ifndef NCSFM_BENCH_RUNNER_SCORING_H_
#define NCSFM_BENCH_RUNNER_SCORING_H_

#include <vector>

#include "ncsfm/classify/camera_class.h"
#include "ncsfm/geometry/rigid3.h"

namespace ncsfm {
namespace bench {

// How the translation error is measured, by what the class can observe (MATH.md §5):
enum class TranslationErrorKind {
  kRelative,               // |t_est - t| / |t| (metric translation observable: non-central, axial, x-slit)
  kDirectionDeg,           // angle between t_est and t, degrees, in the canonical frame (central-finite: scale
                           // lost; sign kept)
  kPerpendicularRelative,  // |t_perp,est - t_perp| / |t|, all in the canonical frame (central-infinite, see below)
};

TranslationErrorKind TranslationErrorKindFor(CameraClass camera_class);
// "rel", "deg", "rel_perp": the unit column of the CSV.
const char* TranslationErrorUnit(TranslationErrorKind kind);

// Success thresholds (flags of ncsfm_bench). A trial succeeds if the best candidate has a rotation error below
// max_rotation_deg and a translation error below max_translation_dir_deg (kDirectionDeg) or
// max_translation_rel (kRelative, kPerpendicularRelative).
struct SuccessThresholds {
  double max_rotation_deg = 1.0;
  double max_translation_dir_deg = 5.0;
  double max_translation_rel = 0.1;
};

struct PoseError {
  double rotation_deg = 0.0;  // +inf if there was no candidate
  double translation = 0.0;   // in TranslationErrorKind's unit; +inf if there was no candidate
  bool success = false;
  int candidate = -1;         // index of the scored candidate, -1 if none
};

// Error of one pose against the truth, both cam2_from_cam1 in the local frames (X2 = R X1 + t), with
// canonical_from_local the camera's canonical frame C (the same in both views).
//   Rotation: the angle of R_est^T R in degrees, except for central-infinite, where only alpha and gamma of
//   R_can = Rz(alpha) Ry(beta) Rz(gamma) are observable (MATH.md §4-5): there it is max(|d alpha|, |d gamma|) in
//   the canonical frame, minimised over the equivalent parametrisation (alpha + pi, -beta, gamma + pi).
//   Translation: see TranslationErrorKind; central-infinite uses the metric t_perp = t2 cos(alpha) - t1 sin(alpha)
//   (its sign follows the parametrisation chosen for the rotation).
// Non-finite poses give +inf errors.
void ComputePoseError(CameraClass camera_class, const Rigid3d& truth, const Rigid3d& canonical_from_local,
                      const Rigid3d& estimate, double* rotation_deg, double* translation);

// Scores the candidate closest to the truth: the one minimising max(rotation / rotation threshold,
// translation / translation threshold); ties go to the earlier candidate.
PoseError ScoreCandidates(CameraClass camera_class, const Rigid3d& truth, const Rigid3d& canonical_from_local,
                          const std::vector<Rigid3d>& candidates, const SuccessThresholds& thresholds);

}  // namespace bench
}  // namespace ncsfm

#endif  // NCSFM_BENCH_RUNNER_SCORING_H_
