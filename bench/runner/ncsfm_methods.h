#ifndef NCSFM_BENCH_RUNNER_NCSFM_METHODS_H_
#define NCSFM_BENCH_RUNNER_NCSFM_METHODS_H_

#include <memory>
#include <vector>

#include "bench/runner/method.h"

namespace ncsfm {
namespace bench {

// ncsfm's own methods, on the same Problem as OpenGV's. Each returns ONE pose (its best candidate, chosen by
// residual and cheirality), never a list for the scorer to pick from.
//   ncsfm_linear: EstimateRelativePose, the most specific linear essential matrix of the problem's class
//                 (the class is given, as a calibrated system knows it; its geometry is fitted to the rays).
//   ncsfm_ransac: EstimateRelativePoseRobust, LO-MSAC over that solver with angular residuals;
//                 options.inlier_threshold_rad, ransac_max_iterations, ransac_confidence and seed are used.
//   ncsfm_refined: EstimateRelativePoseRefined: ncsfm_ransac, then RefineRelativePose (gold standard, deletion
//     test) on its inliers, the inliers re-decided and refined again until they settle (no covariance).
void AppendNcsfmMethods(std::vector<std::shared_ptr<const Method>>* methods);

}  // namespace bench
}  // namespace ncsfm

#endif  // NCSFM_BENCH_RUNNER_NCSFM_METHODS_H_
