#ifndef NCSFM_BENCH_RUNNER_OPENGV_METHODS_H_
#define NCSFM_BENCH_RUNNER_OPENGV_METHODS_H_

#include <memory>
#include <string>
#include <vector>

#include "bench/runner/method.h"

namespace ncsfm {
namespace bench {

// OpenGV's non-central relative-pose methods (opengv/relative_pose/methods.hpp, OpenGV 1.0+git91f4b1), run on
// the Problem's rays through internal::OpenGVRays (one camera per ray; exact) and converted back to
// cam2_from_cam1 (OpenGV reports the inverse). What each method takes and returns:
//
//   opengv_17pt       seventeenpt(adapter) on all correspondences (Li et al.'s linear 17-point method, with
//                     OpenGV's choice between the two rotation branches). One pose. Needs N >= 17.
//   opengv_6pt        sixpt(adapter, {0..5}): Stewenius' minimal solver on the first 6 correspondences returns
//                     ROTATIONS ONLY (up to 64). For each, t12 is taken by linear least squares on the
//                     generalised epipolar constraint of all correspondences (TranslationGivenRotation). All
//                     candidates are returned; the runner scores the closest one.
//   opengv_ge         ge(adapter, output) on all correspondences: Kneip's generalised eigensolver. This OpenGV
//                     version starts its Levenberg-Marquardt search from the Arun rotation of the bearing
//                     vectors (it ignores the adapter's R12); the translation is output.translation (the
//                     homogeneous eigenvector, normalised so that its 4th coordinate is 1). One pose.
//   opengv_nonlinear  optimize_nonlinear(adapter) on all correspondences, started from opengv_17pt's pose
//                     (set as the adapter's R12, t12). One pose. Needs N >= 17.
//   opengv_ransac_{17pt,6pt,ge}
//                     sac::Ransac over NoncentralRelativePoseSacProblem with SEVENTEENPT / SIXPT / GE
//                     (samples of 17 / 9 / 6; SIXPT picks one of the 6pt solutions with 3 more correspondences
//                     and takes t from OpenGV's 4x4 eigenproblem on the sample; GE runs ge() on the sample).
//                     max_iterations_ = options.ransac_max_iterations, probability_ = options.ransac_confidence.
//                     Threshold: OpenGV scores a correspondence by (1 - cos e1) + (1 - cos e2), e_k the angle
//                     between bearing k and the reprojection of the triangulated point, so a ray angle threshold
//                     theta becomes threshold_ = 2 (1 - cos theta) (both views at theta).
//   opengv_ransac_{17pt,6pt,ge}_nl
//                     the same followed by OpenGV's own refinement, sac_model_->optimizeModelCoefficients
//                     (optimize_nonlinear over the RANSAC inliers, started from the RANSAC model).
//
// Determinism: OpenGV seeds its sample-consensus RNG from the time unless told not to, and then copies the
// engine into a std::bind at construction, so reseeding rng_alg_ afterwards has no effect. The RANSAC methods
// therefore construct the problem with randomSeed = false and replace its public rng_gen_ by a generator
// seeded from options.seed. No other OpenGV code on these paths draws random numbers, so every method is a
// deterministic function of (problem, options.seed).
//
// Time limit: RANSAC stops cooperatively once the call has used options.cpu_time_limit_us of CPU time (the
// sample-consensus problem refuses to fit further samples, so OpenGV's loop ends within its 10 x max_iterations
// skip budget, which costs no solver calls) and the call is reported as timed out. The non-iterative methods cannot be interrupted; the runner's
// watchdog (timed_call.h) covers them.
//
// Every method returns false (no pose) for too few correspondences, a non-finite result, or a timeout.
void AppendOpenGVMethods(std::vector<std::shared_ptr<const Method>>* methods);

}  // namespace bench
}  // namespace ncsfm

#endif  // NCSFM_BENCH_RUNNER_OPENGV_METHODS_H_
