#ifndef NCSFM_TWOVIEW_TWO_VIEW_INTERNAL_H_
#define NCSFM_TWOVIEW_TWO_VIEW_INTERNAL_H_

#include <vector>

#include "ncsfm/twoview/estimate_relative_pose.h"

namespace ncsfm {
namespace internal {

// Shared by the linear and the robust entry points. PrepareTwoView validates the input, classifies
// both views (or fits the forced class), checks the minimal count and returns the rays as unit lines
// in the canonical frames. FinishTwoView maps canonical candidates to the local frames, ranks them by
// residual and cheirality on the given rays, and fills the report's residuals.
Status PrepareTwoView(const RelativePoseOptions& options, const std::vector<Ray>& rays1, const std::vector<Ray>& rays2,
                      RelativePoseReport* report, std::vector<PluckerLine>* lines1, std::vector<PluckerLine>* lines2);
Status FinishTwoView(const RelativePoseOptions& options, const std::vector<Ray>& rays1, const std::vector<Ray>& rays2,
                     const std::vector<PluckerLine>& lines1, const std::vector<PluckerLine>& lines2,
                     std::vector<RelativePoseCandidate> candidates, RelativePoseReport* report);

}  // namespace internal
}  // namespace ncsfm

#endif  // NCSFM_TWOVIEW_TWO_VIEW_INTERNAL_H_
