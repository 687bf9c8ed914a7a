#ifndef NCSFM_BENCH_RUNNER_CRB_H_
#define NCSFM_BENCH_RUNNER_CRB_H_

#include "bench/runner/families.h"

namespace ncsfm {
namespace bench {

// Cramér-Rao bound of the relative pose for the gold-standard problem of a trial: unknowns are the pose and
// every inlier's scene point; each inlier ray of each view is observed with the noise model of
// MakeSyntheticScene (the ray is rebuilt through the point displaced perpendicular to the clean ray by
// N(0, (noise_rad * range)^2) per axis). Whatever the class, a ray is a function of the point that is constant
// along the ray, so to first order one observation carries the information P_perp / (noise_rad * range)^2 about
// the point, P_perp = I - u u^T with u the ray direction and range the distance from the ray's origin. The
// points are marginalised out (Schur complement) and the 6x6 pose information inverted.
//
// Pose perturbation: R -> exp([dw]x) R, t -> t + dt (cam2_from_cam1, local frames). The bounds are stated in
// the units of the errors of scoring.h so that error / bound is the efficiency of an estimator:
//   rotation_rad: sqrt(trace Cov(dw)) >= RMS rotation error (radians);
//   translation:  kRelative: sqrt(trace Cov(dt)) / |t|;
//                 kDirectionDeg: the scale of t is not observable, so dt is restricted to the plane ⟂ t and the
//                 bound is sqrt(trace Cov(dt_perp)) / |t| converted to degrees, all in the canonical frame
//                 (centre at the origin; pose C P C^-1 with C = trial.canonical_from_local).
// For an unbiased efficient estimator with Gaussian errors, the median of error / bound is 0.67 (1-D) to 0.89
// (isotropic 3-D): ~0.8 is "at the bound", and larger ratios measure the loss of efficiency.
struct PoseCrb {
  double rotation_rad = 0.0;
  double translation = 0.0;
};

// Returns false (bound not computed) for central-infinite cameras (the scored quantities are not the pose),
// for noise_rad = 0, and when the pose information is singular (degenerate data).
bool ComputePoseCrb(const Trial& trial, PoseCrb* crb);

}  // namespace bench
}  // namespace ncsfm

#endif  // NCSFM_BENCH_RUNNER_CRB_H_
